(define (domain tiny)
  (:requirements :strips)
  (:predicates (at ?r))
  (:action go
    :parameters (?a)
    :precondition (at kitchen)
    :effect (at ?a)))
