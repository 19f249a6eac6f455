; panda_kitchen: a Franka Panda at a kitchen counter picks and places boxes.
; Poses, grasps, configurations and trajectories are continuous values from
; the streams of stream.pddl. Moves carry a trajectory; pick and place carry
; the approach (the vertical lift to and from the grasp). Collisions with
; objects that can move are facts of tests, used under `not`. A place never puts an object
; back where its pick took it from: that pair would undo itself, and it would only serve to
; re-arm CanMove for a second move in a row. A move costs the joint-space length of its path
; (radians); a pick or a place costs 2: its approach down and back up (about 0.7 rad and 0.7 s,
; timed) and the hand closing or opening, against about 0.43 s per radian of a move. At 1, a plan
; that set a box down and picked it up again, to join two short holding motions instead of one
; long one, came out cheaper (boxed mirrored, seed 17: 19 steps at 36.3 against 16 at 37.4).
(define (domain panda_kitchen)
  (:requirements :strips :typing :equality :negative-preconditions :derived-predicates
                 :existential-preconditions :conditional-effects :action-costs)
  (:types item region)
  (:predicates
    ; static facts, certified by streams
    (Stackable ?o - item ?r - region) (Pose ?o - item ?p) (Grasp ?o - item ?g)
    (Conf ?q) (Traj ?t) (Kin ?o - item ?p ?g ?q ?t)
    (FreeMotion ?q1 ?t ?q2) (HoldingMotion ?q1 ?t ?q2 - object ?o - item ?g)
    (Supported ?o - item ?p ?r - region)
    (CFreePosePose ?o - item ?p - object ?o2 - item ?p2) (CFreeTrajPose ?t - object ?o2 - item ?p2)
    (GraspConf ?o - item ?g ?q) ; the arm at ?q can hold ?o with grasp ?g
    ; fluents
    (AtPose ?o - item ?p) (AtGrasp ?o - item ?g) (HandEmpty) (AtConf ?q) (CanMove)
    (PickedFrom ?o - item ?p) ; ?o is held, taken from ?p: it is not put back there
    ; derived
    (On ?o - item ?r - region) (UnsafePose ?o - item ?p) (UnsafeTraj ?t))
  (:functions (total-cost) - number (Distance ?q1 ?q2) - number (Detour ?t) - number)

  (:derived (On ?o - item ?r - region)
    (exists (?p) (and (Supported ?o ?p ?r) (AtPose ?o ?p))))
  ; placing ?o at ?p would overlap an object at rest
  (:derived (UnsafePose ?o - item ?p)
    (and (Pose ?o ?p)
         (exists (?o2 - item ?p2) (and (Pose ?o2 ?p2) (AtPose ?o2 ?p2) (not (CFreePosePose ?o ?p ?o2 ?p2))))))
  ; the arm (or what it holds) along ?t would hit an object at rest
  (:derived (UnsafeTraj ?t)
    (and (Traj ?t)
         (exists (?o2 - item ?p2) (and (Pose ?o2 ?p2) (AtPose ?o2 ?p2) (not (CFreeTrajPose ?t ?o2 ?p2))))))

  (:action move_free
    :parameters (?q1 ?t ?q2)
    :precondition (and (FreeMotion ?q1 ?t ?q2) (AtConf ?q1) (HandEmpty) (CanMove) (not (UnsafeTraj ?t)))
    :effect (and (AtConf ?q2) (not (AtConf ?q1)) (not (CanMove))
                 (increase (total-cost) (Distance ?q1 ?q2)) (increase (total-cost) (Detour ?t))))
  (:action move_holding
    :parameters (?q1 ?t ?q2 - object ?o - item ?g)
    :precondition (and (HoldingMotion ?q1 ?t ?q2 ?o ?g) (AtConf ?q1) (AtGrasp ?o ?g) (CanMove)
                       (not (UnsafeTraj ?t)))
    :effect (and (AtConf ?q2) (not (AtConf ?q1)) (not (CanMove))
                 (increase (total-cost) (Distance ?q1 ?q2)) (increase (total-cost) (Detour ?t))))
  (:action pick
    :parameters (?o - item ?p ?g ?q ?t)
    :precondition (and (Kin ?o ?p ?g ?q ?t) (AtPose ?o ?p) (HandEmpty) (AtConf ?q) (not (UnsafeTraj ?t)))
    :effect (and (AtGrasp ?o ?g) (CanMove) (PickedFrom ?o ?p) (not (AtPose ?o ?p)) (not (HandEmpty))
                 (increase (total-cost) 2)))
  (:action place
    :parameters (?o - item ?p ?g ?q ?t)
    :precondition (and (Kin ?o ?p ?g ?q ?t) (AtGrasp ?o ?g) (AtConf ?q) (not (PickedFrom ?o ?p))
                       (not (UnsafePose ?o ?p)) (not (UnsafeTraj ?t)))
    :effect (and (AtPose ?o ?p) (HandEmpty) (CanMove) (not (AtGrasp ?o ?g))
                 (forall (?p2) (when (Pose ?o ?p2) (not (PickedFrom ?o ?p2))))
                 (increase (total-cost) 2))))
