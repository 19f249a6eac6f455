(define (domain tiny)
  (:requirements :strips :action-costs)
  (:predicates (at ?r))
  (:functions (total-cost) (dist ?a))
  (:action go
    :parameters (?a)
    :precondition (at ?a)
    :effect (increase (total-cost) (* 2 (dist ?a)))))
