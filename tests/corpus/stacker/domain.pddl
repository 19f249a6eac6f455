; Towers of blocks of different widths on a table, seen from the side. Written in a style unlike
; tamp's own domains: a support is (either block table); Clear and Above are derived (Above is
; recursive, Clear a negated existential over a fluent); place has one disjunctive precondition
; (onto the table, or onto a clear block through an existential over its pose) and a negated
; existential collision check; a place costs a stream-file function of the height it is set at.
(define (domain stacker)
  (:requirements :strips :typing :negative-preconditions :disjunctive-preconditions
                 :existential-preconditions :derived-predicates :action-costs :equality)
  (:types block table - object)
  (:constants floor - table)
  (:predicates (Pose ?b - block ?p) (AtPose ?b - block ?p) (OnTable ?b - block ?p)
               (Rests ?b - block ?p ?s - block ?q) (On ?b - block ?s - (either block table))
               (Holding ?b - block) (HandEmpty) (Clear ?s - block)
               (Above ?b - block ?s - (either block table)) (CFree ?b - block ?p ?c - block ?q))
  (:functions (total-cost) (Lift ?b - block ?p))
  (:derived (Clear ?s - block) (not (exists (?x - block) (On ?x ?s))))
  (:derived (Above ?b - block ?s - (either block table))
    (or (On ?b ?s) (exists (?c - block) (and (On ?b ?c) (Above ?c ?s)))))
  (:action pick
    :parameters (?b - block ?p - object ?s - (either block table))
    :precondition (and (HandEmpty) (AtPose ?b ?p) (On ?b ?s) (Clear ?b))
    :effect (and (Holding ?b) (not (HandEmpty)) (not (AtPose ?b ?p)) (not (On ?b ?s))
                 (increase (total-cost) 1)))
  (:action place
    :parameters (?b - block ?p - object ?s - (either block table))
    :precondition (and (Holding ?b) (Pose ?b ?p)
                       (or (and (= ?s floor) (OnTable ?b ?p))
                           (and (Clear ?s) (exists (?q) (and (Rests ?b ?p ?s ?q) (AtPose ?s ?q)))))
                       (not (exists (?c - block ?r) (and (AtPose ?c ?r) (not (CFree ?b ?p ?c ?r))))))
    :effect (and (AtPose ?b ?p) (On ?b ?s) (HandEmpty) (not (Holding ?b))
                 (increase (total-cost) (Lift ?b ?p)))))
