; The samplers and tests of panda_kitchen; problem.py maps them to
; tamp.streams.PickPlaceStreams (PyBullet, Pinocchio IK, OMPL motion).
(define (stream panda_kitchen)
  ; a resting pose of ?o inside region ?r (infinite)
  (:stream sample-pose
    :inputs (?o - item ?r - region)
    :domain (Stackable ?o ?r)
    :outputs (?p)
    :certified (and (Pose ?o ?p) (Supported ?o ?p ?r)))
  ; the grasps of ?o (finite: top and side grasps of a box)
  (:stream sample-grasp
    :inputs (?o - item)
    :outputs (?g)
    :certified (Grasp ?o ?g))
  ; IK: the conf above the grasp and the vertical approach to it; GraspConf says that the arm
  ; at ?q can hold ?o with ?g (the ends of every holding motion)
  (:stream inverse-kinematics
    :inputs (?o ?p ?g)
    :domain (and (Pose ?o ?p) (Grasp ?o ?g))
    :outputs (?q ?t)
    :certified (and (Conf ?q) (Traj ?t) (Kin ?o ?p ?g ?q ?t) (GraspConf ?o ?g ?q)))
  ; motions (OMPL) around the fixed scene, avoiding the objects where they started or last blocked
  ; a motion. With `:fluents (AtPose)` added to both motion streams, PickPlaceStreams plans around
  ; the objects where the plan's state puts them: boxed solved 20 seeds in a median 1.9 s (max
  ; 10.6) against 4.1 s (20.9), but sort, rack and swap each had a seed 3-10x slower (sort seed 8
  ; timed out at 60 s: 55 s in the optimistic closure, grounding and validation, 1.3 s in streams)
  (:stream plan-free-motion
    :inputs (?q1 ?q2)
    :domain (and (Conf ?q1) (Conf ?q2))
    :outputs (?t)
    :certified (and (Traj ?t) (FreeMotion ?q1 ?t ?q2)))
  ; a holding motion goes from a pick's conf to a place's, both with the same grasp: only those
  ; pairs of confs are asked for (with (Conf ?q1) (Conf ?q2) (Grasp ?o ?g), every pair of confs
  ; with every grasp was: on one kitchen seed the optimistic closure reached 50,800 facts, 8,600 so)
  (:stream plan-holding-motion
    :inputs (?q1 ?q2 ?o ?g)
    :domain (and (GraspConf ?o ?g ?q1) (GraspConf ?o ?g ?q2))
    :outputs (?t)
    :certified (and (Traj ?t) (HoldingMotion ?q1 ?t ?q2 ?o ?g)))
  ; tests
  (:stream test-supported
    :inputs (?o - item ?p - object ?r - region)
    :domain (and (Pose ?o ?p) (Stackable ?o ?r))
    :certified (Supported ?o ?p ?r))
  (:stream test-cfree-pose-pose
    :inputs (?o ?p ?o2 ?p2)
    :domain (and (Pose ?o ?p) (Pose ?o2 ?p2))
    :certified (CFreePosePose ?o ?p ?o2 ?p2))
  (:stream test-cfree-traj-pose
    :inputs (?t ?o2 ?p2)
    :domain (and (Traj ?t) (Pose ?o2 ?p2))
    :certified (CFreeTrajPose ?t ?o2 ?p2))
  ; the cost of a move: the joint-space distance between its confs, plus how much longer the
  ; planned path is than that straight line (0 until a path is planned: an optimistic estimate)
  (:function (Distance ?q1 ?q2) (and (Conf ?q1) (Conf ?q2)))
  (:function (Detour ?t) (Traj ?t)))
