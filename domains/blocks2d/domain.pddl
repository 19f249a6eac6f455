; blocks2d: a robot with a vacuum gripper moves in the plane above a 1D table
; and picks and places blocks. Poses, grasps, configurations and trajectories
; are continuous values produced by the streams of stream.pddl.
(define (domain blocks2d)
  (:requirements :strips :typing :equality :negative-preconditions :derived-predicates
                 :existential-preconditions :action-costs)
  (:types block region)
  (:predicates
    ; static facts, certified by streams
    (Pose ?b - block ?p) (Grasp ?b - block ?g) (Conf ?q) (Traj ?t)
    (Kin ?b - block ?q ?p ?g) (Motion ?q1 ?t ?q2)
    (CFree ?b1 - block ?p1 - object ?b2 - block ?p2) (Contain ?b - block ?p ?r - region)
    ; fluents
    (AtPose ?b - block ?p) (AtGrasp ?b - block ?g) (AtConf ?q) (HandEmpty) (CanMove)
    ; derived
    (In ?b - block ?r - region) (UnsafePose ?b - block ?p))
  (:functions (total-cost) - number (Dist ?q1 ?q2) - number)

  (:derived (In ?b - block ?r - region)
    (exists (?p) (and (Contain ?b ?p ?r) (AtPose ?b ?p))))
  ; a placement is unsafe when it overlaps a block at rest
  (:derived (UnsafePose ?b - block ?p)
    (and (Pose ?b ?p)
         (exists (?b2 - block ?p2) (and (Pose ?b2 ?p2) (AtPose ?b2 ?p2) (not (CFree ?b ?p ?b2 ?p2))))))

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
    :precondition (and (Kin ?b ?q ?p ?g) (AtGrasp ?b ?g) (AtConf ?q) (not (UnsafePose ?b ?p)))
    :effect (and (AtPose ?b ?p) (HandEmpty) (CanMove) (not (AtGrasp ?b ?g))
                 (increase (total-cost) 1))))
