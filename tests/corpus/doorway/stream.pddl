; doorway's streams: a straight track between two configurations (fails if longer than one
; step or through a wall), a configuration in reach of a crate, and whether a track keeps clear
; of a crate; a drive costs the distance it covers.
(define (stream doorway)
  (:stream edge
    :inputs (?q1 ?q2)
    :domain (and (Conf ?q1) (Conf ?q2))
    :outputs (?t)
    :certified (and (Edge ?q1 ?q2 ?t) (Track ?t)))
  (:stream reach
    :inputs (?c ?p)
    :domain (Spot ?c ?p)
    :outputs (?q)
    :certified (and (Reach ?c ?q ?p) (Conf ?q)))
  (:stream clear
    :inputs (?t ?c ?p)
    :domain (and (Track ?t) (Spot ?c ?p))
    :certified (Clear ?c ?t ?p))
  (:function (Length ?q1 ?q2) (and (Conf ?q1) (Conf ?q2))))
