(define (stream refuel)
  ; how much to pour: drawn at random, no inputs
  (:stream s-amount
    :outputs (?a)
    :certified (Amount ?a))
  ; pouring ?a from a pump holding ?s1 into a tank at ?l1 (fails past the tank's capacity or
  ; the pump's stock); its domain pairs any level with any stock
  (:stream pour
    :inputs (?a ?l1 ?s1)
    :domain (and (Amount ?a) (Level ?l1) (Stock ?s1))
    :outputs (?l2 ?s2)
    :certified (and (Level ?l2) (Stock ?s2) (Fill ?a ?l1 ?l2 ?s1 ?s2)))
  (:stream t-enough
    :inputs (?l ?n)
    :domain (and (Level ?l) (Need ?n))
    :certified (Enough ?l ?n))
  (:function (Price ?a) (Amount ?a)))
