"""PDDLStream examples whose domain and stream files are not in ``../shared/pddlstream``
(pybullet ``namo``, ``turtlebot_rovers`` and ``pr2_belief``; ``continuous_tamp/strips_domain.pddl``): solved with tamp's problem.py files when
``TAMP_PDDLSTREAM`` names a PDDLStream checkout (its files are read from there, never copied),
skipped otherwise. Each plan is replayed here from the geometry."""
from __future__ import annotations

import math
import os
from pathlib import Path

import pytest

from tamp.api import solve
from tamp.loading import import_problem, load
from tamp.status import Status

HERE = Path(__file__).resolve().parent
CHECKOUT = os.environ.get("TAMP_PDDLSTREAM")
pytestmark = pytest.mark.skipif(not CHECKOUT, reason="TAMP_PDDLSTREAM (a PDDLStream checkout) is not set")


def files(example: str) -> dict[str, Path]:
    folder = Path(CHECKOUT or ".") / "examples" / "pybullet" / example
    return {"domain": folder / "domain.pddl", "stream": folder / "stream.pddl"}


@pytest.mark.parametrize("algorithm", ["adaptive", "focused", "incremental"])
@pytest.mark.parametrize("seed", [0, 1])
def test_namo_drives_through_the_door_once_the_block_is_picked(algorithm: str, seed: int) -> None:
    module = import_problem(str(HERE / "namo" / "problem.py"))
    problem = load(HERE / "namo", **files("namo"), seed=seed)
    solution = solve(problem, algorithm=algorithm, max_time=60, seed=seed)
    assert solution.status is Status.SOLVED, solution.message
    at, block, driven = module.START, True, 0.0
    for step in solution.plan:
        if step.action == "pick":
            _, q, b, p, _ = step.args
            assert q == at and math.dist(q, p) == pytest.approx(module.HOLD, abs=2e-3)
            block = False
        else:
            assert step.action == "move"
            _, q1, q2, t = step.args
            assert q1 == at and t == (q1, q2) and math.dist(q1, q2) <= module.REACH
            for x in module.points(q1, q2):
                assert module.free(x), f"{step}: {x} in the wall"
                assert not block or math.dist(x, module.BLOCK_AT) >= module.ROBOT + module.BLOCK, f"{step}: hits b1"
            driven += math.dist(q1, q2)
            at = q2
    assert at == module.GOAL and not block  # the door is only passable once b1 is gone
    assert solution.cost == pytest.approx(driven + 1, abs=1e-2)


@pytest.mark.parametrize("name", ["images", "survey"])
@pytest.mark.parametrize("algorithm", ["adaptive", "focused"])
def test_turtlebot_rovers_send_every_image_and_analysis_over_clear_rays(name: str, algorithm: str) -> None:
    module = import_problem(str(HERE / "turtlebot_rovers" / "problem.py"))
    problem = load(HERE / "turtlebot_rovers", **files("turtlebot_rovers"), name=name, seed=0)
    solution = solve(problem, algorithm=algorithm, max_time=60, seed=0)
    assert solution.status is Status.SOLVED, solution.message
    at = dict(module.START)
    sent = set()
    for step in solution.plan:
        v = step.args[0]
        if step.action == "move":
            _, q1, t, q2 = step.args
            assert q1 == at[v] and t[0] == q1 and t[-1] == q2
            assert all(module.passable(a, b) for a, b in zip(t, t[1:]))
            at[v] = q2
            continue
        if step.action in ("take_image", "calibrate", "send_image", "send_analysis"):
            q, ray = step.args[1], step.args[2]
            assert q == at[v] and ray[0] == q and module.seen(*ray)
            for other, q_other in at.items():
                if other != v:
                    assert module.cfree_ray_conf(ray, other, q_other), f"{step}: {other} blocks the ray"
            target = {"send_image": "lander", "send_analysis": "lander"}.get(step.action, step.args[3])
            assert ray[1] == module.TARGETS[target]
            if step.action.startswith("send"):
                sent.add(step.args[4])
        if step.action == "sample_rock":
            assert math.dist(at[v], module.TARGETS[step.args[2]]) <= module.ABOVE + 1e-3
    expected = {"images": {"o1", "o2"}, "survey": {"o1", "o2", "r1"}}[name]
    assert sent == expected


@pytest.mark.parametrize("name", ["hold", "registered", "sink"])
@pytest.mark.parametrize("algorithm", ["adaptive", "focused", "incremental"])
def test_pr2_belief_scans_localizes_and_registers_before_it_picks(name: str, algorithm: str) -> None:
    """Each plan replayed in belief: a body is scanned only once localized and in view from the
    base (a room from anywhere), localized on a scanned surface it is believed on, registered
    from within range, picked only once registered; every base motion starts where the base
    stands and keeps off the tables."""
    module = import_problem(str(HERE / "pr2_belief" / "problem.py"))
    world = module.world
    problem = load(HERE / "pr2_belief", **files("pr2_belief"), name=name, seed=0)
    solution = solve(problem, algorithm=algorithm, max_time=60, seed=0)
    assert solution.status is Status.SOLVED, solution.message
    scene = world.kitchen()
    base, localized, scanned, registered, held = scene.base, {module.ROOM}, set(), set(), None
    supported = {}
    for step in solution.plan:
        a = step.args
        if step.action == "move_base":
            q1, q2, (_, path) = a
            assert q1 == base and path[0] == q1[:2] and path[-1] == q2[:2]
            assert all(scene.sweep_free(u, v) for u, v in zip(path, path[1:]))
            base = q2
        elif step.action in ("scan", "register"):
            o, p, bq = a[0], a[1], a[2]
            limits = module.VIS_RANGE if step.action == "scan" else module.REG_RANGE
            assert bq == base and o in localized
            assert o == module.ROOM or limits[0] <= math.dist(p, bq[:2]) <= limits[1]
            (scanned if step.action == "scan" else registered).add(o)
        elif step.action == "localize":
            r, _, o, p2 = a
            assert r in scanned and o not in localized
            localized.add(o)
            supported[o] = r
        elif step.action == "pick":
            _, o, p, _, bq, _ = a
            assert o in registered and bq == base and held is None
            held = o
        elif step.action == "place":
            _, o, p, _, bq, _ = a
            assert held == o and bq == base
            held, supported[o] = None, next(r for r, reg in scene.surfaces.items()
                                            if world.inside(scene.footprint(o, p), reg))
    if name == "hold":
        assert held == "cabbage"
    elif name == "registered":
        assert "cabbage" in registered
    else:
        assert held is None and supported.get("cabbage") == "sink"


@pytest.mark.parametrize("name", ["tight", "blocked", "dual", "mirror", "blocked_cost"])
@pytest.mark.parametrize("algorithm", ["adaptive", "focused", "incremental"])
def test_continuous_tamp_strips_domain_moves_only_once_every_pose_is_proven_safe(name: str, algorithm: str) -> None:
    """PDDLStream's ``continuous_tamp/strips_domain.pddl`` (not in ``../shared/pddlstream``): the
    derived ``UnsafePose`` of the domain.pddl there becomes a fluent that each place sets for
    every other block, a ``prove-safe`` action (a CFree test) clears, and a move needs clear for
    every pose, ``(forall (?b1 ?p1 ?b2) (imply (and (Pose ?b1 ?p1) (Block ?b2)) (not (UnsafePose
    ...))))``. With the streams of ``../shared/pddlstream`` and tamp's continuous_tamp problem.py;
    each plan replayed by the 2D simulator (its ``prove-safe`` steps change nothing there and cost
    nothing; its place names the region too): every move, pick and place as the geometry allows,
    every place clear of the blocks standing, the robot back at its start, the cost. This domain's
    pick does not delete ``In``: a block placed in its goal region once counts as in it, and a
    plan may take it out again (focused and incremental on ``tight`` seed 0 do), so the goal is
    checked as the domain states it: each goal block placed in its region at some step."""
    from dataclasses import replace

    from tests.corpus.continuous_tamp_sim import inside, simulate
    from tests.corpus.test_continuous_tamp import GOALS, PDDLSTREAM as SHARED, PROBLEM

    domain = Path(CHECKOUT or ".") / "examples" / "continuous_tamp" / "strips_domain.pddl"
    problem = load(domain=domain, stream=SHARED / "stream.pddl", problem=PROBLEM, name=name, seed=0)
    solution = solve(problem, algorithm=algorithm, max_time=60, seed=0)
    assert solution.status is Status.SOLVED, solution.message
    assert all(len(s.args) == 6 for s in solution.plan if s.action == "place")
    proofs = [s for s in solution.plan if s.action == "prove-safe"]
    assert proofs and all(s.cost == 0 for s in proofs)
    steps = [replace(s, args=s.args[:5]) if s.action == "place" else s
             for s in solution.plan if s.action != "prove-safe"]
    init_poses = {f[1]: f[2] for f in problem.init if f[0] == "AtPose"}
    init_confs = {f[1]: f[2] for f in problem.init if f[0] == "AtConf"}
    poses, confs, held = simulate(steps, init_poses, init_confs)  # raises PlanError on a bad step
    assert not held
    regions, goal_poses = GOALS[name]
    placed = [(s.args[1].lower(), s.args[2]) for s in steps if s.action == "place"]
    for block, allowed in regions.items():
        assert any(b == block and any(inside(p, r) for r in allowed) for b, p in placed), f"{block} never in {allowed}"
    for block, pose in goal_poses.items():
        assert math.dist(poses[block], pose) < 1e-9
    for robot, q in init_confs.items():
        assert math.dist(confs[robot.lower()], q) < 1e-9
    expected = sum(10 + sum(abs(a - b) for a, b in zip(s.args[3], s.args[1])) if s.action == "move" else 1.0
                   for s in steps)
    assert solution.cost == pytest.approx(expected)
