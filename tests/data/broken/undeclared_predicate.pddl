(define (domain tiny)
  (:requirements :strips)
  (:predicates (at ?r))
  (:action go
    :parameters (?a ?b)
    :precondition (and (at ?a) (door ?a ?b))
    :effect (and (not (at ?a)) (at ?b))))
