(define (domain tiny)
  (:requirements :strips :typing)
  (:types room)
  (:predicates (at ?r - location)))
