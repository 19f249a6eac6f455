(define (domain tiny)
  (:requirements :strips)
  (:predicates (at ?r))
  (:functions (fuel))
  (:action go
    :parameters (?a)
    :precondition (at ?a)
    :effect (decrease (fuel) 1)))
