; fluent2d: a gripper carries blocks low over a 1D table, so a carried block hits any block that
; stands between where the gripper leaves and where it arrives. Whether a motion is free depends
; on where the blocks stand *now*: the motion stream is a fluent stream (:fluents in
; stream.pddl), called with the state's AtPose and AtGrasp facts, as PDDLStream's kitchen does.
(define (domain fluent2d)
  (:requirements :strips :typing :negative-preconditions :derived-predicates :action-costs)
  (:types block region)
  (:predicates
    (Pose ?b - block ?p) (Grasp ?b - block ?g) (Conf ?q) (Traj ?t) (Kin ?b - block ?q ?p ?g)
    (Motion ?q1 ?t ?q2) (CFree ?b1 - block ?p1 ?b2 - block ?p2) (Contain ?b - block ?p ?r - region)
    (AtPose ?b - block ?p) (AtGrasp ?b - block ?g) (AtConf ?q) (HandEmpty) (CanMove)
    (In ?b - block ?r - region) (Unsafe ?b - block ?p))
  (:functions (total-cost) (Dist ?q1 ?q2))
  (:derived (In ?b - block ?r - region) (exists (?p) (and (Contain ?b ?p ?r) (AtPose ?b ?p))))
  (:derived (Unsafe ?b - block ?p)
    (exists (?b2 - block ?p2) (and (Pose ?b ?p) (AtPose ?b2 ?p2) (not (CFree ?b ?p ?b2 ?p2)))))
  (:action move
    :parameters (?q1 ?t ?q2)
    :precondition (and (AtConf ?q1) (CanMove) (Motion ?q1 ?t ?q2))
    :effect (and (AtConf ?q2) (not (AtConf ?q1)) (not (CanMove)) (increase (total-cost) (Dist ?q1 ?q2))))
  (:action pick
    :parameters (?b - block ?p ?g ?q)
    :precondition (and (Kin ?b ?q ?p ?g) (AtPose ?b ?p) (HandEmpty) (AtConf ?q))
    :effect (and (AtGrasp ?b ?g) (CanMove) (not (AtPose ?b ?p)) (not (HandEmpty)) (increase (total-cost) 1)))
  (:action place
    :parameters (?b - block ?p ?g ?q)
    :precondition (and (Kin ?b ?q ?p ?g) (AtGrasp ?b ?g) (AtConf ?q) (not (Unsafe ?b ?p)))
    :effect (and (AtPose ?b ?p) (HandEmpty) (CanMove) (not (AtGrasp ?b ?g)) (increase (total-cost) 1))))
