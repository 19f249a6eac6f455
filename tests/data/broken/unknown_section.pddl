(define (domain tiny)
  (:requirements :strips)
  (:predicate (at ?r)))
