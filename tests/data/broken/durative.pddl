(define (domain tiny)
  (:requirements :strips :durative-actions)
  (:predicates (at ?r)))
