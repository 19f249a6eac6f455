; rooms: a mobile robot on a corridor of overlapping rooms carries parcels between them.
; Written in a style unlike blocks2d: every action has its own cost, the goal is quantified
; (every parcel delivered), and the motion stream may only plan inside one room: which room a
; configuration lies in is a test (t-inroom) that only s-motion's :domain uses, no action.
(define (domain rooms)
  (:requirements :strips :typing :negative-preconditions :derived-predicates :action-costs
                 :existential-preconditions :universal-preconditions)
  (:types room parcel)
  (:predicates
    (Conf ?q) (Traj ?t) (Pose ?o - parcel ?p) (Reach ?o - parcel ?p ?q) (InRoom ?q ?r - room)
    (Contain ?o - parcel ?p ?r - room) (Motion ?q1 ?t ?q2)
    (At ?q) (AtPose ?o - parcel ?p) (Holding ?o - parcel) (Free)
    (Delivered ?o - parcel) (Target ?o - parcel ?r - room))
  (:functions (total-cost) (Length ?t) (PickCost) (PlaceCost))
  (:derived (Delivered ?o - parcel)
    (exists (?p ?r) (and (Target ?o ?r) (Contain ?o ?p ?r) (AtPose ?o ?p))))
  (:action drive
    :parameters (?q1 ?t ?q2)
    :precondition (and (At ?q1) (Motion ?q1 ?t ?q2))
    :effect (and (not (At ?q1)) (At ?q2) (increase (total-cost) (Length ?t))))
  (:action pick
    :parameters (?o - parcel ?p ?q)
    :precondition (and (At ?q) (Free) (AtPose ?o ?p) (Reach ?o ?p ?q))
    :effect (and (Holding ?o) (not (Free)) (not (AtPose ?o ?p)) (increase (total-cost) (PickCost))))
  (:action place
    :parameters (?o - parcel ?p ?q)
    :precondition (and (At ?q) (Holding ?o) (Reach ?o ?p ?q))
    :effect (and (AtPose ?o ?p) (Free) (not (Holding ?o)) (increase (total-cost) (PlaceCost)))))
