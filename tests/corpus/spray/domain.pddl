; A sprayer paints every target spot its nozzle covers in one pass (a universal, conditional
; effect), but never a masked spot (masking is a state the robot changes). Written in a style
; unlike tamp's own domains: typed, with conditional effects, an external predicate and a
; forall/imply goal.
(define (domain spray)
  (:requirements :strips :typing :negative-preconditions :conditional-effects
                 :universal-preconditions :disjunctive-preconditions :action-costs)
  (:types spot nozzle - object)
  (:predicates
    (Target ?s - spot) (Masked ?s - spot) (Painted ?s - spot)
    (Nozzle ?n - nozzle) (Mounted ?n - nozzle)
    (Conf ?q) (AtConf ?q) (Aim ?q - object ?n - nozzle) (Covers ?q - object ?n - nozzle ?s - spot))
  (:functions (total-cost) (Travel ?q1 ?q2))
  (:action travel
    :parameters (?q1 ?q2)
    :precondition (and (AtConf ?q1) (Conf ?q2))
    :effect (and (AtConf ?q2) (not (AtConf ?q1)) (increase (total-cost) (Travel ?q1 ?q2))))
  (:action mount
    :parameters (?n - nozzle)
    :precondition (and (Nozzle ?n) (forall (?m - nozzle) (not (Mounted ?m))))
    :effect (and (Mounted ?n) (increase (total-cost) 1)))
  (:action unmount
    :parameters (?n - nozzle)
    :precondition (Mounted ?n)
    :effect (and (not (Mounted ?n)) (increase (total-cost) 1)))
  (:action unmask
    :parameters (?s - spot)
    :precondition (Masked ?s)
    :effect (and (not (Masked ?s)) (increase (total-cost) 2)))
  (:action spray
    :parameters (?q - object ?n - nozzle)
    :precondition (and (AtConf ?q) (Mounted ?n) (Aim ?q ?n))
    :effect (and (increase (total-cost) 1)
                 (forall (?s - spot) (when (and (Covers ?q ?n ?s) (not (Masked ?s))) (Painted ?s))))))
