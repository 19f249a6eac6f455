"""Binding a skeleton: which values are sampled afresh when the values just made fail a test."""
from __future__ import annotations

from tamp import TampProblem, solve
from tamp.algorithms.binding import fresh_blame

DOMAIN = """
(define (domain reach)
  (:requirements :strips)
  (:predicates (Pose ?p) (Conf ?q) (Traj ?t) (Kin ?p ?q) (Motion ?q ?t) (CFree ?t ?p) (Done))
  (:action go :parameters (?p ?q ?t)
    :precondition (and (Kin ?p ?q) (Motion ?q ?t) (CFree ?t ?p))
    :effect (Done)))
"""

STREAMS = """
(define (stream reach)
  (:stream sample-pose :outputs (?p) :certified (Pose ?p))
  (:stream ik :inputs (?p) :domain (Pose ?p) :outputs (?q) :certified (and (Conf ?q) (Kin ?p ?q)))
  (:stream motion :inputs (?q) :domain (Conf ?q) :outputs (?t) :certified (and (Traj ?t) (Motion ?q ?t)))
  (:stream test-cfree :inputs (?t ?p) :domain (and (Traj ?t) (Pose ?p)) :certified (CFree ?t ?p)))
"""


def reach(calls: dict[str, int]) -> TampProblem:
    """A pose, a conf from it, and a motion from that conf that must clear the pose: the first
    motion from every conf hits it (a planner that did not know of the pose), the second clears it."""

    def counted(name, gen):
        def stream(*args):
            for out in gen(*args):
                calls[name] = calls.get(name, 0) + 1
                yield out
        return stream

    def poses():
        k = 0
        while True:
            k += 1
            yield (f"p{k}",)

    def motions(q):
        k = 0
        while True:
            k += 1
            yield (f"t{k}({q})",)

    return TampProblem.from_python(DOMAIN, STREAMS, [], ("Done",), {
        "sample-pose": counted("sample-pose", poses),
        "ik": counted("ik", lambda p: iter([(f"q({p})",)])),
        "motion": counted("motion", motions),
        "test-cfree": lambda t, p: not t.startswith("t1("),
    })


def test_a_motion_that_hits_the_pose_it_was_tested_against_is_replanned_and_the_pose_kept() -> None:
    calls: dict[str, int] = {}
    s = solve(reach(calls), algorithm="adaptive", seed=0, max_time=20)
    assert s.plan is not None and [step.action for step in s.plan] == ["go"]
    p, q, t = s.plan[0].args
    assert (p, q, t) == ("p1", "q(p1)", "t2(q(p1))")
    # one pose and one conf: the failed test resampled only the motion made just before it
    assert calls == {"sample-pose": 1, "ik": 1, "motion": 2}


def test_fresh_blame_keeps_the_values_bound_before() -> None:
    assert fresh_blame({"@t", "@p"}, {"@t"}) == {"@t"}
    assert fresh_blame({"@p"}, {"@t"}) == {"@p"}  # the fresh values are not in the failed test
    assert fresh_blame({"@t", "@p"}, {"@t", "@u"}) == {"@t"}


def _carry_state():
    """The blame test's carry problem: the grasp "short" reaches no far pose, "long" reaches all."""
    from tamp.algorithms.focused import Optimistic
    from tamp.settings import Settings
    from tests.algorithms.test_blame import carry

    state = Optimistic(carry(), Settings(seed=0))
    return state, state.runtime


def test_a_skeleton_fixed_on_a_sampled_value_that_keeps_failing_is_given_up_after_eight_failures() -> None:
    """A stream plan on the real grasp "short" (made by an earlier call) samples one far pose after
    another, and IK fails on every one: the eighth failure gives the skeleton up (the search may
    propose it again) instead of drawing poses until the budget ends."""
    from tamp.algorithms.binding import GIVE_UP_AFTER, Binder, BindStatus
    from tamp.algorithms.skeletons import Skeleton

    state, runtime = _carry_state()
    grasps = runtime.get_instance(state.decls["sample-grasp"], ())
    runtime.call(grasps)
    short = grasps.outputs[0][0]
    assert runtime.table.value(short) == "short" and runtime.complexity[short] > 0
    p = state.stand_ins.name(("sample-far", (), 0))
    state.stand_ins.name(("ik", (p, short), 0))
    sk = Skeleton(key=("carry",), steps=[("sample-far", ()), ("ik", (p, short))])
    binder = Binder(state)
    statuses = []
    for _ in range(20):
        result = binder.bind(sk)
        statuses.append(result.status)
        if result.status is not BindStatus.FAILED:
            break
    assert GIVE_UP_AFTER == 8 and statuses == [BindStatus.FAILED] * 7 + [BindStatus.GIVEN_UP]
    assert "8 times on a value it did not sample" in result.reason and "returned nothing" in result.reason


def test_a_skeleton_that_samples_the_failing_value_itself_is_not_given_up() -> None:
    """The same plan with the grasp a stand-in: the binder resamples the grasp, gets "long", and
    binds; nothing fixed was made by a stream, so the failures never give it up."""
    from tamp.algorithms.binding import Binder, BindStatus
    from tamp.algorithms.skeletons import Skeleton

    state, runtime = _carry_state()
    g = state.stand_ins.name(("sample-grasp", (), 0))
    p = state.stand_ins.name(("sample-far", (), 0))
    state.stand_ins.name(("ik", (p, g), 0))
    sk = Skeleton(key=("carry",), steps=[("sample-grasp", ()), ("sample-far", ()), ("ik", (p, g))])
    binder = Binder(state)
    statuses = [binder.bind(sk).status for _ in range(3)]
    assert statuses[-1] is BindStatus.BOUND and BindStatus.GIVEN_UP not in statuses
    assert runtime.table.value(sk.binding[g]) == "long"


def test_a_skeleton_fixed_on_a_value_whose_sampler_ends_at_once_is_given_up_too() -> None:
    """As above, but IK with "short" at a far pose ends at once, without output (the Panda's IK
    stream gives a grasp up so when the hand's way down meets a roof): its instance is out of
    outputs on every new pose. Counted as a sampler that returns nothing: given up at the eighth
    (a cupboard's bay, examples/bays seed 9, drew 679 poses against one top grasp and timed out)."""
    from tamp.algorithms.binding import GIVE_UP_AFTER, Binder, BindStatus
    from tamp.algorithms.focused import Optimistic
    from tamp.algorithms.skeletons import Skeleton
    from tamp.settings import Settings
    from tests.algorithms import test_blame

    def ik(p, g):
        if g == "short" and p != "start":
            return  # out of reach for good: no output, the stream ends
        yield (f"q({p},{g})",)

    base = test_blame.carry()
    problem = TampProblem.from_python(test_blame.DOMAIN, test_blame.STREAMS, list(base.init), base.goal,
                                      {**base.implementations, "ik": ik})
    state = Optimistic(problem, Settings(seed=0))
    runtime = state.runtime
    grasps = runtime.get_instance(state.decls["sample-grasp"], ())
    runtime.call(grasps)
    short = grasps.outputs[0][0]
    assert runtime.table.value(short) == "short"
    p = state.stand_ins.name(("sample-far", (), 0))
    state.stand_ins.name(("ik", (p, short), 0))
    sk = Skeleton(key=("carry",), steps=[("sample-far", ()), ("ik", (p, short))])
    binder = Binder(state)
    statuses, reasons = [], []
    for _ in range(20):
        result = binder.bind(sk)
        statuses.append(result.status)
        reasons.append(result.reason)
        if result.status is not BindStatus.FAILED:
            break
    assert statuses == [BindStatus.FAILED] * (GIVE_UP_AFTER - 1) + [BindStatus.GIVEN_UP]
    assert all("is out of outputs" in why for why in reasons)
    assert f"{GIVE_UP_AFTER} times on a value it did not sample" in reasons[-1]


FAIL_FIRST_DOMAIN = """
(define (domain fetch)
  (:requirements :strips)
  (:predicates (Obj ?o) (Conf ?q) (Motion ?o ?q ?t) (Spot ?o ?p) (Held ?o ?g) (Done))
  (:action go :parameters (?o ?q ?t ?p ?g)
    :precondition (and (Obj ?o) (Conf ?q) (Motion ?o ?q ?t) (Spot ?o ?p) (Held ?o ?g))
    :effect (Done)))
"""

FAIL_FIRST_STREAMS = """
(define (stream fetch)
  (:stream motion :inputs (?o ?q) :domain (and (Obj ?o) (Conf ?q)) :outputs (?t) :certified (Motion ?o ?q ?t))
  (:stream spot :inputs (?o) :domain (Obj ?o) :outputs (?p) :certified (Spot ?o ?p))
  (:stream grasp :inputs (?o) :domain (Obj ?o) :outputs (?g) :certified (Held ?o ?g)))
"""


def fetch(calls: dict[str, list], mark_costly: bool) -> TampProblem:
    """Five objects, only the last of which has a grasp; a plan needs a motion and a spot (both
    always found) and a grasp of one object, in that order in the plan."""
    from tamp import costly

    def motion(o, q):
        calls["motion"].append(o)
        yield (f"t({o})",)

    def spot(o):
        calls["spot"].append(o)
        yield (f"p({o})",)

    def grasp(o):
        calls["grasp"].append(o)
        if o == "o5":
            yield (f"g({o})",)

    objects = [f"o{i}" for i in range(1, 6)]
    return TampProblem.from_python(FAIL_FIRST_DOMAIN, FAIL_FIRST_STREAMS,
                                   [("Conf", "q0")] + [("Obj", o) for o in objects], ("Done",),
                                   {"motion": costly(motion) if mark_costly else motion, "spot": spot, "grasp": grasp})


def test_a_costly_stream_is_bound_after_the_steps_ready_with_it() -> None:
    """With the motion marked costly, a skeleton asks for its motion last, and once grasps have
    failed more often than spots, for its grasp before its spot (likeliest to fail first): a
    motion is planned only for the object that has a grasp, a spot drawn only for the first
    object tried (no counts yet: the plan's order) and for that one. Unmarked, the plan's order
    plans a motion and draws a spot for every object tried: o1, o3 and o5, as the grasp (a
    sampler no sampler takes the outputs of) is swept after each death, once, then twice: o2,
    then o4 and o5, whose grasp the third search uses."""
    objects = [f"o{i}" for i in range(1, 6)]
    for mark in (True, False):
        calls: dict[str, list] = {"motion": [], "spot": [], "grasp": []}
        s = solve(fetch(calls, mark), algorithm="adaptive", seed=0, max_time=20)
        assert s.plan is not None
        assert [(st.action, st.args) for st in s.plan] == [("go", ("o5", "q0", "t(o5)", "p(o5)", "g(o5)"))]
        assert sorted(calls["grasp"]) == objects
        if mark:
            assert sorted(calls["motion"]) == ["o5"]
            assert len(calls["spot"]) == 2 and calls["spot"][-1] == "o5"
        else:
            assert sorted(calls["motion"]) == ["o1", "o3", "o5"]
            assert sorted(calls["spot"]) == ["o1", "o3", "o5"]
        assert s.stats["swept"] == 4 and s.stats["optimistic_searches"] == 3


def test_costly_keeps_a_function_and_wraps_a_bound_method() -> None:
    import inspect

    from tamp import costly

    def f(a, b):
        return a + b

    class Planner:
        def plan(self, q1, q2):
            return (q1, q2)

    assert costly(f) is f and f.tamp_costly
    wrapped = costly(Planner().plan)
    assert wrapped.tamp_costly and wrapped(1, 2) == (1, 2)
    assert list(inspect.signature(wrapped).parameters) == ["q1", "q2"]


SWEEP_DOMAIN = """
(define (domain pick-any)
  (:requirements :strips)
  (:predicates (Pose ?o ?p) (Kin ?o ?p ?q) (Picked))
  (:action pick :parameters (?o ?p ?q) :precondition (Kin ?o ?p ?q) :effect (Picked)))
"""

SWEEP_STREAMS = """
(define (stream pick-any)
  (:stream ik :inputs (?o ?p) :domain (Pose ?o ?p) :outputs (?q) :certified (Kin ?o ?p ?q)))
"""


def pick_any(calls: list[str], reachable: str) -> TampProblem:
    """Twelve objects at known poses; the IK of every one but ``reachable`` ends at once with
    no solution (out of reach), so each skeleton on another object dies on its first call."""

    def ik(o, p):
        calls.append(o)
        if o == reachable:
            yield (f"q({o})",)

    init = [("Pose", f"o{i}", f"p{i}") for i in range(1, 13)]
    return TampProblem.from_python(SWEEP_DOMAIN, SWEEP_STREAMS, init, ("Picked",), {"ik": ik})


def test_a_skeleton_dead_on_a_sampler_over_known_values_calls_its_untried_instances(monkeypatch) -> None:
    """When a skeleton dies on an instance over known values (an IK at an object's own pose),
    other instances of that sampler over known values are called before the next search, up to
    the last search's work (operators + expansions) / WORK_PER_ATTEMPT: the next search then
    knows which of them fail, instead of proposing them one per search. Here the work is below
    one unit, but the IK's outputs feed no sampler, so it is swept once after its first death,
    then twice, four times, ... (1 + 2 + 4 + the 2 left: 9 calls; 5 searches, not the 10 of one
    object per search); with one call per unit of work, the first dead skeleton has all eleven
    others called at once (and o7's, which gave a conf, once more)."""
    from tamp.algorithms import focused

    for per_call in (focused.WORK_PER_ATTEMPT, 1):
        monkeypatch.setattr(focused, "WORK_PER_ATTEMPT", per_call)
        calls: list[str] = []
        s = solve(pick_any(calls, "o7"), algorithm="adaptive", seed=0, max_time=20)
        assert s.plan is not None and [(st.action, st.args) for st in s.plan] == [("pick", ("o7", "p7", "q(o7)"))]
        assert sorted(calls) == sorted(set(calls))  # each IK called once
        if per_call == 1:
            assert s.stats["swept"] == 12 and len(calls) == 12  # o7's IK a second time: done
            assert s.stats["optimistic_searches"] == 2  # the first proposes a dead object, the second o7
        else:
            assert s.stats["swept"] == 9 and len(calls) == 12
            assert s.stats["optimistic_searches"] == 5


def test_a_step_whose_instance_a_sweep_exhausted_binds_the_sweeps_output() -> None:
    """A skeleton planned with a stand-in for an instance that a sweep then called until it
    ended binds the sweep's output, which it has not tried, instead of dying (the search had
    planned with the stand-in because its optimistic values, a motion's length 0, were cheaper
    than the real ones). An output another skeleton made is not bound so: the step dies."""
    from tamp.algorithms.binding import Binder, BindStatus
    from tamp.algorithms.focused import Optimistic
    from tamp.algorithms.skeletons import skeleton_of
    from tamp.settings import Settings

    domain = """(define (domain one-motion) (:requirements :strips)
      (:predicates (Conf ?q) (Motion ?q ?t) (Done))
      (:action go :parameters (?q ?t) :precondition (Motion ?q ?t) :effect (Done)))"""
    streams = """(define (stream one-motion)
      (:stream motion :inputs (?q) :domain (Conf ?q) :outputs (?t) :certified (Motion ?q ?t)))"""
    for by_sweep in (True, False):
        problem = TampProblem.from_python(domain, streams, [("Conf", "q0")], ("Done",),
                                          {"motion": lambda q: iter([(f"t({q})",)])})
        state = Optimistic(problem, Settings(seed=0))
        state.evaluate()
        outcome, closure = state.search(optimistic=True)
        sk = skeleton_of(state, outcome.operators, closure, state.last_problem)
        assert sk is not None and sk.steps == [("motion", ("q0",))]
        inst = state.runtime.get_instance(state.decls["motion"], ("q0",))
        if by_sweep:  # a sampler no sampler takes: called again after its output, and found done
            state.sweep(inst, 10)
            assert state.counts["swept"] == 2 and state.swept == {("motion", ("q0",)): [0]}
        else:
            state.runtime.call(inst)
            state.runtime.call(inst)  # the generator ends: no more outputs
        assert inst.exhausted and len(inst.outputs) == 1
        result = Binder(state).bind(sk)
        if not by_sweep:
            assert result.status is BindStatus.DEAD and "is out of outputs" in result.reason
            continue
        assert result.status is BindStatus.BOUND
        stand_in = state.stand_ins.names[("motion", ("q0",), 0)]
        assert state.runtime.table.value(sk.binding[stand_in]) == "t(q0)"
        sk.reset()  # the sweep's output tried once: now the step is out of outputs
        sk.used[("motion", ("q0",), None)] = 1
        assert Binder(state).bind(sk).status is BindStatus.DEAD


PUT_DOMAIN = """
(define (domain put)
  (:requirements :strips)
  (:predicates (Pose ?p) (Traj ?t) (CFree ?t ?p) (Done))
  (:action put :parameters (?p ?t) :precondition (and (Pose ?p) (Traj ?t) (CFree ?t ?p)) :effect (Done)))
"""
PUT_STREAMS = """
(define (stream put)
  (:stream sample-pose :outputs (?p) :certified (Pose ?p))
  (:stream test-cfree :inputs (?t ?p) :domain (and (Traj ?t) (Pose ?p)) :certified (CFree ?t ?p)))
"""


def test_a_value_given_again_that_a_test_refused_already_is_drawn_again_in_the_same_attempt(monkeypatch) -> None:
    """A placement sampler that gives one corner three times (a packed corner of a small region)
    before another pose: the corner is tested once; given again, it is drawn again at once."""
    from tamp.algorithms import binding

    def run(redraws: int) -> tuple:
        monkeypatch.setattr(binding, "REDRAWS", redraws)
        given: list[str] = []

        def poses():
            for p in ["corner", "corner", "corner", "middle"] + [f"p{k}" for k in range(100)]:
                given.append(p)
                yield (p,)

        problem = TampProblem.from_python(PUT_DOMAIN, PUT_STREAMS, [("Traj", "t0")], ("Done",), {
            "sample-pose": poses, "test-cfree": lambda t, p: p != "corner"})
        s = solve(problem, seed=0, max_time=10)
        assert s.solved and [step.args for step in s.plan] == [("middle", "t0")]
        assert given == ["corner", "corner", "corner", "middle"]
        assert s.stats["streams"]["test-cfree"]["calls"] == 2  # the corner's refusal is asked once
        return s.stats["iterations"], s.stats["optimistic_searches"]

    assert run(3) == (4, 2)
    assert run(0) == (8, 4)  # an attempt, and a search, spent on each known refusal


GRASP_DOMAIN = """
(define (domain hold)
  (:requirements :strips)
  (:predicates (Block ?b) (Grasp ?b ?g) (Pose ?b ?p) (Fits ?b ?g ?p) (Done))
  (:action take :parameters (?b ?g ?p) :precondition (and (Grasp ?b ?g) (Pose ?b ?p) (Fits ?b ?g ?p)) :effect (Done)))
"""
GRASP_STREAMS = """
(define (stream hold)
  (:stream sample-grasp :inputs (?b) :domain (Block ?b) :outputs (?g) :certified (Grasp ?b ?g))
  (:stream sample-pose :inputs (?b) :domain (Block ?b) :outputs (?p) :certified (Pose ?b ?p))
  (:stream test-fits :inputs (?b ?g ?p) :domain (and (Grasp ?b ?g) (Pose ?b ?p)) :certified (Fits ?b ?g ?p)))
"""


def grasp_problem(fits, calls: dict) -> TampProblem:
    """Two grasps of a block, then none; poses (k,) for k = 0, 1, ...; ``fits(b, g, p)`` the test."""
    def grasps(b):
        calls["grasp"] = calls.get("grasp", 0) + 1
        yield ("top",)
        yield ("side",)

    def poses(b):
        k = 0
        while True:
            calls["pose"] = calls.get("pose", 0) + 1
            yield ((k,),)
            k += 1
    return TampProblem.from_python(GRASP_DOMAIN, GRASP_STREAMS, [("Block", "b")], ("Done",),
                                   {"sample-grasp": grasps, "sample-pose": poses, "test-fits": fits})


def test_a_finite_list_of_grasps_is_taken_round_again_with_new_poses(monkeypatch) -> None:
    """Two grasps, and only the fifth pose fits (with either): once both grasps were taken, the
    skeleton takes them again with new poses instead of dying; dying, each grasp became a real
    value that the next search planned with, one search after another."""
    from tamp.algorithms import binding

    monkeypatch.setattr(binding, "TEST_REDRAWS", 0)  # one pose per attempt: the grasp runs out
    results = {}
    for wrap in (True, False):
        if not wrap:
            monkeypatch.setattr(binding.Binder, "_again", lambda self, *args: None)
        calls: dict = {}
        s = solve(grasp_problem(lambda b, g, p: p == (4,), calls), seed=0, max_time=10)
        assert s.solved and s.plan[0].args[2] == (4,) and s.plan[0].args[1] in ("top", "side")
        results[wrap] = s.stats["optimistic_searches"]
    assert results[True] < results[False], results


def test_a_pose_refused_against_another_value_is_drawn_again_in_the_same_attempt(monkeypatch) -> None:
    """A pose that fails a test against the grasp (another value) is drawn again at once, up to
    TEST_REDRAWS times, within the attempt (from a skeleton's REDRAW_AFTER-th attempt on)."""
    from tamp.algorithms import binding

    monkeypatch.setattr(binding, "REDRAW_AFTER", 0)  # from a skeleton's first attempt on

    def run(fits, redraws: int) -> tuple:
        monkeypatch.setattr(binding, "TEST_REDRAWS", redraws)
        calls: dict = {}
        s = solve(grasp_problem(fits, calls), seed=0, max_time=10)
        assert s.solved and s.plan[0].args[2] == (3,)
        return s.stats["iterations"], calls["pose"]

    against_grasp = lambda b, g, p: p == (3,)  # noqa: E731 - refuses (g, p) with g a sampled value
    with_redraws, without = run(against_grasp, 4), run(against_grasp, 0)
    assert with_redraws[0] < without[0], (with_redraws, without)  # fewer attempts
    assert with_redraws[1] == 4  # the poses (0,)-(3,), drawn in one attempt


def test_the_focused_algorithm_redraws_from_a_skeletons_first_attempt(monkeypatch) -> None:
    """A focused skeleton gets one binding attempt, so its redraws come at once, whatever
    REDRAW_AFTER says for the adaptive algorithm's (which redraws from its third)."""
    from tamp.algorithms import binding

    def run(redraws: int) -> int:
        monkeypatch.setattr(binding, "TEST_REDRAWS", redraws)
        calls: dict = {}
        s = solve(grasp_problem(lambda b, g, p: p == (3,), calls), algorithm="focused", seed=0, max_time=10)
        assert s.solved and s.plan[0].args[2] == (3,)
        return s.stats["iterations"]

    assert binding.REDRAW_AFTER == 2
    assert run(4) < run(0)


TOOL_DOMAIN = """
(define (domain tool)
  (:requirements :strips)
  (:predicates (Tool ?o) (Grasp ?o ?g) (ScoopGrasp ?o ?g) (StirGrasp ?o ?g) (Ctrl ?o ?g ?c) (Scooped) (Stirred))
  (:action scoop :parameters (?o ?g ?c) :precondition (and (ScoopGrasp ?o ?g) (Ctrl ?o ?g ?c)) :effect (Scooped))
  (:action stir :parameters (?o ?g ?c) :precondition (and (StirGrasp ?o ?g) (Ctrl ?o ?g ?c)) :effect (Stirred)))
"""
TOOL_STREAMS = """
(define (stream tool)
  (:stream grasp-scoop :inputs (?o) :domain (Tool ?o) :outputs (?g) :certified (and (Grasp ?o ?g) (ScoopGrasp ?o ?g)))
  (:stream grasp-stir :inputs (?o) :domain (Tool ?o) :outputs (?g) :certified (and (Grasp ?o ?g) (StirGrasp ?o ?g)))
  (:stream ctrl :inputs (?o ?g) :domain (Grasp ?o ?g) :outputs (?c) :certified (Ctrl ?o ?g ?c)))
"""


def test_two_steps_bound_to_one_instance_share_its_output() -> None:
    """PDDLStream's kitchen in small: the search plans a scoop and a stir, each with a control
    made from its own grasp stand-in; both grasp samplers give the same grasp, so the two
    control steps are one instance, which has one output. The second step takes the first's
    output: the first skeleton binds. (It called the instance again, found it out of outputs,
    and failed the skeleton on every attempt until it died.)"""
    from tamp.algorithms.binding import Binder, BindStatus
    from tamp.algorithms.focused import Optimistic
    from tamp.algorithms.skeletons import skeleton_of
    from tamp.settings import Settings

    calls: list[tuple] = []

    def ctrl(o, g):
        calls.append((o, g))
        yield (f"ctrl({o},{g})",)

    impls = {"grasp-scoop": lambda o: iter([("handle",)]), "grasp-stir": lambda o: iter([("handle",)]),
             "ctrl": ctrl}
    problem = TampProblem.from_python(TOOL_DOMAIN, TOOL_STREAMS, [("Tool", "spoon")], ("and", ("Scooped",), ("Stirred",)),
                                      impls)
    state = Optimistic(problem, Settings(seed=0))
    state.evaluate()
    state.limit = 2  # a control on a grasp stand-in
    outcome, closure = state.search(optimistic=True)
    sk = skeleton_of(state, outcome.operators, closure, state.last_problem)
    assert sk is not None and sorted(d for d, _ in sk.steps) == ["ctrl", "ctrl", "grasp-scoop", "grasp-stir"]
    result = Binder(state).bind(sk)
    assert result.status is BindStatus.BOUND, result.reason
    ctrl_outs = {state.runtime.table.value(sk.binding[state.stand_ins.names[(d, i, 0)]])
                 for d, i in sk.steps if d == "ctrl"}
    assert ctrl_outs == {"ctrl(spoon,handle)"} and calls == [("spoon", "handle")]
    s = solve(TampProblem.from_python(TOOL_DOMAIN, TOOL_STREAMS, [("Tool", "spoon")],
                                      ("and", ("Scooped",), ("Stirred",)), impls), seed=0)
    assert s.status.value == "solved" and [st.action for st in s.plan] in (["scoop", "stir"], ["stir", "scoop"])
    assert s.stats["stream_calls"] == 3, s.stats  # each instance once (4 before: ctrl again, for nothing)


CHAIN_DOMAIN = """
(define (domain chain)
  (:requirements :strips)
  (:predicates (Item ?x) (Cand ?x ?q) (Next ?q ?r) (Res ?r) (Ok ?r) (Done))
  (:action finish :parameters (?x ?q ?r)
    :precondition (and (Cand ?x ?q) (Next ?q ?r) (Ok ?r))
    :effect (Done)))
"""

CHAIN_STREAMS = """
(define (stream chain)
  (:stream s-cand :inputs (?x) :domain (Item ?x) :outputs (?q) :certified (Cand ?x ?q))
  (:stream s-next :inputs (?x ?q) :domain (Cand ?x ?q) :outputs (?r) :certified (and (Next ?q ?r) (Res ?r)))
  (:stream t-ok :inputs (?r) :domain (Res ?r) :certified (Ok ?r)))
"""


def chain(items: str) -> TampProblem:
    """Each item has one candidate (a function); item a's candidate has no successor."""

    def cand(x):
        yield (("c", x),)

    def nxt(x, q):
        if x != "a":
            yield (("n", q),)

    return TampProblem.from_python(CHAIN_DOMAIN, CHAIN_STREAMS, [("Item", x) for x in items], ("Done",), {
        "s-cand": cand, "s-next": nxt, "t-ok": lambda r: True})


def test_a_skeleton_on_values_made_only_one_way_dies_at_once() -> None:
    """s-next fails on the only candidate s-cand gives for a (s-cand is out of outputs): no
    binding attempt can change that value, so the skeleton is dead at its second attempt, not
    bound again between searches until the complexity limit had grown by six (PDDLStream's
    continuous_tamp/unfactored bound one such pick 16 times)."""
    s = solve(chain("a"), algorithm="adaptive", seed=0, max_time=20)
    assert s.status.value == "unsolvable", s.message
    assert s.stats["iterations"] <= 6 and s.stats["bindings"] <= 3, s.stats
    s = solve(chain("ab"), algorithm="adaptive", seed=0, max_time=20)
    assert s.plan is not None and s.plan[0].args[0] == "b"
