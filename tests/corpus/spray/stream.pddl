(define (stream spray)
  ; an aim conf for a nozzle over a spot (its outputs may cover other spots too)
  (:stream s-aim
    :inputs (?n ?s)
    :domain (and (Nozzle ?n) (Target ?s))
    :outputs (?q)
    :certified (and (Conf ?q) (Aim ?q ?n)))
  ; which spots a nozzle aimed from ?q covers: evaluated by Python, never sampled
  (:predicate (Covers ?q ?n ?s) (and (Aim ?q ?n) (Target ?s)))
  (:function (Travel ?q1 ?q2) (and (Conf ?q1) (Conf ?q2))))
