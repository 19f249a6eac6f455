(define (problem tiny-1)
  (:domain tiny)
  (:objects r1 r2 - room)
  (:init (at r1) (door r1 r2)))
