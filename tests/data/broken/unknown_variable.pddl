(define (domain tiny)
  (:requirements :strips)
  (:predicates (at ?r))
  (:action go
    :parameters (?a)
    :precondition (at ?a)
    :effect (at ?b)))
