(define (domain tiny)
  (:requirements :strips)
  (:predicates (at ?r)
  (:action go
    :parameters (?a ?b)
    :precondition (at ?a)
    :effect (and (not (at ?a)) (at ?b))))
