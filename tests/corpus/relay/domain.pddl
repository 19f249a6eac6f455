; Parcels relayed along a road: a cart drives a parcel a short way, a drone flies it further,
; then a cart again. Written in a style unlike tamp's own domains: two samplers that feed each
; other (a cart's stop is sampled from where a drone landed, a landing from where a cart
; stopped; one value may be both, so the state says whose turn it is), carriers as typed
; objects, a goal over all parcels through a forall and a derived predicate with an
; existential, a landing test used positively, costs from a stream-file function of two
; sampled values.
(define (domain relay)
  (:requirements :strips :typing :negative-preconditions :derived-predicates
                 :universal-preconditions :existential-preconditions :action-costs)
  (:types parcel cart drone - object)
  (:predicates (At ?x - parcel ?p) (Landed ?x - parcel ?p) (Parked ?x - parcel ?p)
               (Drive ?x - parcel ?c - cart ?p ?q) (Fly ?x - parcel ?d - drone ?p ?q)
               (Stop ?x - parcel ?p) (Spot ?p) (Dry ?p) (Far ?p) (Delivered ?x - parcel)
               (Busy ?d - drone) (Carted ?x - parcel))
  (:functions (total-cost) (Gap ?p ?q))
  (:derived (Delivered ?x - parcel) (exists (?p) (and (At ?x ?p) (Far ?p))))
  (:action drive
    :parameters (?x - parcel ?c - cart ?p ?q)
    :precondition (and (At ?x ?p) (Drive ?x ?c ?p ?q) (not (Carted ?x)))
    :effect (and (At ?x ?q) (not (At ?x ?p)) (Carted ?x) (increase (total-cost) (Gap ?p ?q))))
  (:action fly
    :parameters (?x - parcel ?d - drone ?p ?q)
    :precondition (and (At ?x ?p) (Carted ?x) (Fly ?x ?d ?p ?q) (Dry ?q) (not (Busy ?d)))
    :effect (and (At ?x ?q) (not (At ?x ?p)) (not (Carted ?x)) (Busy ?d) (increase (total-cost) (Gap ?p ?q))))
  (:action recharge
    :parameters (?d - drone)
    :precondition (Busy ?d)
    :effect (and (not (Busy ?d)) (increase (total-cost) 1))))
