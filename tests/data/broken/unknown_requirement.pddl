(define (domain tiny)
  (:requirements :strips :teleportation)
  (:predicates (at ?r)))
