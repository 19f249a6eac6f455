; handoff: two grippers over a 1D table, each reaching only its own side; an item crosses over
; by being put down in the middle by one gripper and taken by the other. Written unlike
; blocks2d: two grippers as typed objects, constant costs on every action, collisions as a test
; that is TRUE on a collision and used under (not (exists ...)), a goal that quantifies over
; the grippers.
(define (domain handoff)
  (:requirements :strips :typing :negative-preconditions :existential-preconditions
                 :universal-preconditions :action-costs)
  (:types gripper item region)
  (:predicates
    (Pose ?i - item ?p) (Within ?i - item ?p ?r - region) (Reach ?g - gripper ?i - item ?p)
    (Overlap ?i - item ?p ?j - item ?q)
    (On ?i - item ?p) (Holding ?g - gripper ?i - item) (Empty ?g - gripper))
  (:functions (total-cost))
  (:action pick
    :parameters (?g - gripper ?i - item ?p)
    :precondition (and (Empty ?g) (On ?i ?p) (Reach ?g ?i ?p))
    :effect (and (Holding ?g ?i) (not (Empty ?g)) (not (On ?i ?p)) (increase (total-cost) 3)))
  (:action put
    :parameters (?g - gripper ?i - item ?p)
    :precondition (and (Holding ?g ?i) (Reach ?g ?i ?p)
                       (not (exists (?j - item ?q) (and (On ?j ?q) (Overlap ?i ?p ?j ?q)))))
    :effect (and (On ?i ?p) (Empty ?g) (not (Holding ?g ?i)) (increase (total-cost) 2))))
