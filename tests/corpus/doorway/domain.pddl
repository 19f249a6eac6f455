; A cleaning robot drives a roadmap of sampled configurations to its dock; crates standing in
; a doorway block the way until the robot lifts them into its bin. Written after PDDLStream's
; pybullet/namo (a roadmap given in the initial state, motions between any two of its
; configurations computed by a stream that fails for most pairs, an obstacle taken away) in a
; style unlike tamp's own domains: objects typed, values not (every untyped parameter after
; the typed ones: in a typed list a name before '- crate' is a crate); one derived predicate reads a
; collision test negated, over every crate still standing; a drive costs its length.
(define (domain doorway)
  (:requirements :strips :typing :negative-preconditions :derived-predicates
                 :existential-preconditions :action-costs)
  (:types robot crate)
  (:predicates (Conf ?q) (Track ?t) (Edge ?q1 ?q2 ?t) (At ?r - robot ?q)
               (Spot ?c - crate ?p) (Standing ?c - crate ?p) (Reach ?c - crate ?q ?p)
               (InBin ?r - robot ?c - crate) (Clear ?c - crate ?t ?p) (Blocked ?t))
  (:functions (total-cost) (Length ?q1 ?q2))
  ; some crate still standing is in the way of ?t
  (:derived (Blocked ?t)
    (exists (?c - crate ?p)
      (and (Track ?t) (Spot ?c ?p) (Standing ?c ?p) (not (Clear ?c ?t ?p)))))
  (:action drive
    :parameters (?r - robot ?q1 ?q2 ?t)
    :precondition (and (At ?r ?q1) (Edge ?q1 ?q2 ?t) (not (Blocked ?t)))
    :effect (and (At ?r ?q2) (not (At ?r ?q1)) (increase (total-cost) (Length ?q1 ?q2))))
  (:action lift
    :parameters (?r - robot ?c - crate ?q ?p)
    :precondition (and (At ?r ?q) (Reach ?c ?q ?p) (Standing ?c ?p))
    :effect (and (InBin ?r ?c) (not (Standing ?c ?p)) (increase (total-cost) 1))))
