(define (stream walk)
  (:stream next :inputs (?x) :domain (Num ?x) :outputs (?y) :certified (and (Num ?y) (Step ?x ?y)))
  (:predicate (Bad ?x) (Num ?x))
  (:function (Len ?x ?y) (Step ?x ?y)))
