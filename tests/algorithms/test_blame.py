"""Input blame: a sampler that keeps failing on one input makes the planner try other values of it."""
from __future__ import annotations

from tamp import TampProblem
from tamp.algorithms.blame import InputBlame

DOMAIN = """
(define (domain carry)
  (:requirements :strips)
  (:predicates (Pose ?p) (Far ?p) (Grasp ?g) (Kin ?p ?g ?q) (AtPose ?p) (HandEmpty) (Holding ?g) (Done))
  (:action pick :parameters (?p ?g ?q)
    :precondition (and (Kin ?p ?g ?q) (AtPose ?p) (HandEmpty))
    :effect (and (Holding ?g) (not (AtPose ?p)) (not (HandEmpty))))
  (:action place :parameters (?p ?g ?q)
    :precondition (and (Kin ?p ?g ?q) (Holding ?g) (Far ?p))
    :effect (and (AtPose ?p) (HandEmpty) (Done) (not (Holding ?g)))))
"""

STREAMS = """
(define (stream carry)
  (:stream sample-grasp :outputs (?g) :certified (Grasp ?g))
  (:stream sample-far :outputs (?p) :certified (and (Pose ?p) (Far ?p)))
  (:stream ik :inputs (?p ?g) :domain (and (Pose ?p) (Grasp ?g)) :outputs (?q) :certified (Kin ?p ?g ?q)))
"""


def carry() -> TampProblem:
    """One object at pose "start" must go to a far pose. The "short" grasp reaches the start but
    no far pose; "long" reaches everything."""

    def grasps():
        yield ("short",)
        yield ("long",)

    def far_poses():
        k = 0
        while True:
            k += 1
            yield (f"far{k}",)

    def ik(p, g):
        for _ in range(3):  # three attempts, as an IK stream with restarts
            yield None if (g == "short" and p != "start") else (f"q({p},{g})",)

    init = [("Pose", "start"), ("AtPose", "start"), ("HandEmpty",)]
    return TampProblem.from_python(DOMAIN, STREAMS, init, ("Done",),
                                   {"sample-grasp": grasps, "sample-far": far_poses, "ik": ik})


def test_ik_that_failed_for_a_grasp_at_two_far_poses_defers_that_grasp_at_the_next() -> None:
    """After IK with the short grasp failed at two sampled far poses, the optimistic closure
    defers IK with that grasp at a stand-in far pose by two levels: at a limit that admits it
    otherwise, the planner is not offered the short grasp again, and is offered the long one."""
    from tamp.algorithms.optimistic import StandIns, optimistic_closure
    from tamp.algorithms.runtime import StreamRuntime

    runtime = StreamRuntime(carry())
    try:
        decl = {d.name: d for d in runtime.decls}
        grasps = runtime.get_instance(decl["sample-grasp"], ())
        runtime.call(grasps)
        runtime.call(grasps)
        (short,), (long_,) = grasps.outputs
        far = runtime.get_instance(decl["sample-far"], ())
        runtime.call(far)
        runtime.call(far)
        for (pose,) in far.outputs:
            assert runtime.call(runtime.get_instance(decl["ik"], (pose, short))) == []  # failed

        def offered(limit: int) -> set[str]:
            closure = optimistic_closure(runtime, StandIns(), limit, {})
            # the real grasps IK is assumed to reach a stand-in far pose with
            return {f[2] for f in closure.facts if f[0] == "kin" and f[1].startswith("@") and f[2] in (short, long_)}

        # a stand-in far pose is level 3 (its instance was called twice); IK on it level 4,
        # and 4 + 2 (the short grasp's two failures) = 6 with the short grasp
        assert offered(4) == offered(5) == {long_}
        assert offered(6) == {short, long_}
        runtime.blame.counts.clear()
        assert offered(4) == {short, long_}  # without the blame, both at once
    finally:
        runtime.close()


def test_only_sampled_inputs_are_blamed_one_level_per_failed_instance() -> None:
    blame = InputBlame()
    sampled = {"#1", "#2", "#3"}.__contains__
    blame.record("ik", ("p0", "#1"), sampled)  # p0 is an initial object: never blamed
    blame.record("ik", ("#2", "#1"), sampled)
    assert blame.backoff("ik", ("#3", "#1")) == 2  # #1 at input 2 failed twice
    assert blame.backoff("ik", ("p0", "#3")) == 0
    assert blame.backoff("ik", ("#2", "#3")) == 1
    assert blame.backoff("ik", ("#1", "#3")) == 0  # another position: not the same evidence
    assert blame.backoff("motion", ("#3", "#1")) == 0  # another stream
