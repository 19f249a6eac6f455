; Robots in a narrow corridor with side bays, sharing it one move at a time. Written after
; PDDLStream's pybullet/turtlebots (whose temporal, numeric domain tamp does not take) in a
; style unlike tamp's own domains: collisions are external predicates (:predicate in the stream
; file, evaluated by Python, never sampled) read positively inside derived predicates with
; an existential over the other robots and a disjunction with equality, and used only negated
; by the action; robots are typed, motions cost their length.
(define (domain fleet)
  (:requirements :strips :typing :equality :negative-preconditions :derived-predicates
                 :existential-preconditions :disjunctive-preconditions :action-costs)
  (:types robot)
  (:predicates (Zone ?z) (InZone ?q ?z) (Conf ?q) (Traj ?t) (Motion ?q1 ?t ?q2) (AtConf ?r - robot ?q)
               (ConfConfCollision ?q1 ?q2) (TrajConfCollision ?t ?q)
               (UnsafeConf ?r - robot ?q) (UnsafeTraj ?r - robot ?t))
  (:functions (total-cost) (Length ?t))
  ; ?q is taken by another robot, or too close to one
  (:derived (UnsafeConf ?r - robot ?q)
    (and (Conf ?q)
         (exists (?r2 - robot ?q2)
           (and (not (= ?r ?r2)) (AtConf ?r2 ?q2)
                (or (= ?q ?q2) (ConfConfCollision ?q ?q2))))))
  ; ?t passes too close to another robot
  (:derived (UnsafeTraj ?r - robot ?t)
    (and (Traj ?t)
         (exists (?r2 - robot ?q2)
           (and (not (= ?r ?r2)) (AtConf ?r2 ?q2) (TrajConfCollision ?t ?q2)))))
  (:action move
    :parameters (?r - robot ?q1 ?t ?q2)
    :precondition (and (AtConf ?r ?q1) (Motion ?q1 ?t ?q2)
                       (not (UnsafeTraj ?r ?t)) (not (UnsafeConf ?r ?q2)))
    :effect (and (AtConf ?r ?q2) (not (AtConf ?r ?q1))
                 (increase (total-cost) (Length ?t)))))
