(define (domain tiny)
  (:requirements :strips :typing)
  (:types room)
  (:predicates (at ?r - room) (door ?a - room ?b - room))
  (:action go
    :parameters (?a - room ?b - room)
    :precondition (and (at ?a) (door ?a ?b))
    :effect (and (not (at ?a)) (at ?b))))
