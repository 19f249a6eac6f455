(define (domain tiny)
  (:requirements :strips)
  (:predicates (at ?r))
  (:action go
    :parameters (?a)
    :pre (at ?a)
    :effect (at ?a)))
