; refuel: a tanker fills up at pumps until it carries what a depot needs, then delivers it.
; Every quantity is a number that streams compute: a sampled amount, the tank level and the
; pump's stock after a fill (one stream with two outputs), and a test that the level is enough.
(define (domain refuel)
  (:requirements :strips :typing :action-costs)
  (:types truck pump)
  (:predicates
    (Amount ?a) (Level ?l) (Stock ?s) (Need ?n)
    (Fill ?a ?l1 ?l2 ?s1 ?s2)   ; ?a poured: the tank ?l1 -> ?l2, the pump ?s1 -> ?s2
    (Enough ?l ?n)
    (TankAt ?t - truck ?l) (PumpAt ?p - pump ?s)
    (Delivered ?t - truck))
  (:functions (total-cost) (Price ?a))

  (:action fill
    :parameters (?t - truck ?p - pump ?a ?l1 ?l2 ?s1 ?s2)
    :precondition (and (Fill ?a ?l1 ?l2 ?s1 ?s2) (TankAt ?t ?l1) (PumpAt ?p ?s1))
    :effect (and (TankAt ?t ?l2) (not (TankAt ?t ?l1))
                 (PumpAt ?p ?s2) (not (PumpAt ?p ?s1))
                 (increase (total-cost) (Price ?a))))

  (:action deliver
    :parameters (?t - truck ?l ?n)
    :precondition (and (Need ?n) (TankAt ?t ?l) (Enough ?l ?n))
    :effect (Delivered ?t)))
