(define (domain tiny)
  (:requirements :strips)
  (:predicates (at ?r)))
  )
