; blocks2d written the other way: the place precondition says "no collision" with a universal
; (forall ... (imply ... (CFree ...))), as PDDLStream's continuous_tamp does, instead of the
; derived UnsafePose of domain.pddl. Same streams, same problems:
;   tamp solve domains/blocks2d/domain_forall.pddl domains/blocks2d/stream.pddl domains/blocks2d/problem.py
(define (domain blocks2d)
  (:requirements :strips :typing :equality :negative-preconditions :derived-predicates
                 :universal-preconditions :existential-preconditions :action-costs)
  (:types block region)
  (:predicates
    (Pose ?b - block ?p) (Grasp ?b - block ?g) (Conf ?q) (Traj ?t)
    (Kin ?b - block ?q ?p ?g) (Motion ?q1 ?t ?q2)
    (CFree ?b1 - block ?p1 - object ?b2 - block ?p2) (Contain ?b - block ?p ?r - region)
    (AtPose ?b - block ?p) (AtGrasp ?b - block ?g) (AtConf ?q) (HandEmpty) (CanMove)
    (In ?b - block ?r - region))
  (:functions (total-cost) - number (Dist ?q1 ?q2) - number)

  (:derived (In ?b - block ?r - region)
    (exists (?p) (and (Contain ?b ?p ?r) (AtPose ?b ?p))))

  (:action move
    :parameters (?q1 ?t ?q2)
    :precondition (and (Motion ?q1 ?t ?q2) (AtConf ?q1) (CanMove))
    :effect (and (AtConf ?q2) (not (AtConf ?q1)) (not (CanMove))
                 (increase (total-cost) (Dist ?q1 ?q2))))
  (:action pick
    :parameters (?b - block ?p ?g ?q)
    :precondition (and (Kin ?b ?q ?p ?g) (AtPose ?b ?p) (HandEmpty) (AtConf ?q))
    :effect (and (AtGrasp ?b ?g) (CanMove) (not (AtPose ?b ?p)) (not (HandEmpty))
                 (increase (total-cost) 1)))
  (:action place
    :parameters (?b - block ?p ?g ?q)
    :precondition (and (Kin ?b ?q ?p ?g) (AtGrasp ?b ?g) (AtConf ?q)
                       (forall (?b2 - block ?p2)
                         (imply (and (Pose ?b2 ?p2) (AtPose ?b2 ?p2)) (CFree ?b ?p ?b2 ?p2))))
    :effect (and (AtPose ?b ?p) (HandEmpty) (CanMove) (not (AtGrasp ?b ?g))
                 (increase (total-cost) 1))))
