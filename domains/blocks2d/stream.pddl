; The samplers and tests behind blocks2d; their Python code is in problem.py.
(define (stream blocks2d)
  ; poses of block ?b inside region ?r (an infinite sampler)
  (:stream s-pose
    :inputs (?b - block ?r - region)
    :outputs (?p)
    :certified (and (Pose ?b ?p) (Contain ?b ?p ?r)))
  ; the grasps of a block (the vacuum gripper holds it from the top)
  (:stream s-grasp
    :inputs (?b - block)
    :outputs (?g)
    :certified (Grasp ?b ?g))
  ; inverse kinematics: the conf of the gripper holding ?b at ?p with ?g
  (:stream s-ik
    :inputs (?b ?p ?g)
    :domain (and (Pose ?b ?p) (Grasp ?b ?g))
    :outputs (?q)
    :certified (and (Conf ?q) (Kin ?b ?q ?p ?g)))
  ; a trajectory between two confs
  (:stream s-motion
    :inputs (?q1 ?q2)
    :domain (and (Conf ?q1) (Conf ?q2))
    :outputs (?t)
    :certified (and (Traj ?t) (Motion ?q1 ?t ?q2)))
  ; tests (no outputs)
  (:stream t-cfree
    :inputs (?b1 ?p1 ?b2 ?p2)
    :domain (and (Pose ?b1 ?p1) (Pose ?b2 ?p2))
    :certified (CFree ?b1 ?p1 ?b2 ?p2))
  (:stream t-region
    :inputs (?b - block ?p - object ?r - region)
    :domain (Pose ?b ?p)
    :certified (Contain ?b ?p ?r))
  ; the cost of a move: the length of the path
  (:function (Dist ?q1 ?q2) (and (Conf ?q1) (Conf ?q2))))
