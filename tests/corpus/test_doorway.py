"""doorway: a domain in the style of PDDLStream's pybullet ``namo`` (a roadmap given in the
initial state, a track between any two of its configurations computed by a stream that fails
for most pairs, crates in doorways taken away). Plans are replayed here from the geometry: each
drive starts where the robot stands, is one step at most, keeps off the walls and off every crate
still standing; each lift is made from within reach of a standing crate; the robot ends at its
dock, and the cost is the distance driven plus one per lift."""
from __future__ import annotations

import math
from pathlib import Path

import pytest

from tamp import eager
from tamp.api import solve
from tamp.loading import import_problem, load
from tamp.problem import TampProblem
from tamp.status import Status

FOLDER = Path(__file__).resolve().parent / "doorway"
MODULE = import_problem(str(FOLDER / "problem.py"))


def replay(plan, name: str) -> float:
    """The plan's cost, after checking every step against the problem's geometry."""
    rooms, crates, _ = MODULE.PROBLEMS[name]
    width = 2.0 * rooms
    walls = MODULE.walls(rooms)
    standing = {f"crate{k + 1}": p for k, p in enumerate(crates)}
    at, cost = (0.5, 1.0), 0.0

    def off_walls(p) -> bool:
        inside = MODULE.ROBOT - 1e-9 <= p[0] <= width - MODULE.ROBOT + 1e-9 \
            and MODULE.ROBOT - 1e-9 <= p[1] <= MODULE.HEIGHT - MODULE.ROBOT + 1e-9
        return inside and all(math.hypot(max(x0 - p[0], 0.0, p[0] - x1), max(y0 - p[1], 0.0, p[1] - y1))
                              >= MODULE.ROBOT - 1e-9 for x0, y0, x1, y1 in walls)

    for i, step in enumerate(plan):
        where = f"step {i + 1} {step.action}{step.args}"
        if step.action == "drive":
            robot, q1, q2, track = step.args
            assert q1 == at and tuple(track) == (q1, q2), f"{where}: not from where the robot stands"
            length = math.dist(q1, q2)
            assert 0 < length <= MODULE.STEP + 1e-9, f"{where}: longer than one step"
            n = max(1, math.ceil(length / 0.005))
            points = [(q1[0] + (q2[0] - q1[0]) * k / n, q1[1] + (q2[1] - q1[1]) * k / n) for k in range(n + 1)]
            assert all(off_walls(p) for p in points), f"{where}: through a wall"
            for c, p in standing.items():
                gap = min(math.dist(x, p) for x in points)
                assert gap >= MODULE.ROBOT + MODULE.CRATE - 0.01, f"{where}: {gap:.3f} from {c}"
            at, cost = q2, cost + length
        else:
            assert step.action == "lift", where
            robot, c, q, p = step.args
            assert q == at and standing.get(c) == p, f"{where}: not a standing crate where the robot is"
            assert math.dist(q, p) == pytest.approx(MODULE.REACH, abs=2e-3), f"{where}: out of reach"
            del standing[c]
            cost += 1
    assert at == (width - 0.5, 1.0), "not at the dock"
    return cost


def lifted(plan) -> set[str]:
    return {step.args[1] for step in plan if step.action == "lift"}


@pytest.mark.parametrize("name", sorted(MODULE.PROBLEMS))
@pytest.mark.parametrize("algorithm", ["adaptive", "focused", "incremental"])
@pytest.mark.parametrize("seed", [0, 1])
def test_doorway_plans_drive_to_the_dock_past_the_crates(name: str, algorithm: str, seed: int) -> None:
    solution = solve(load(FOLDER, name=name, seed=seed), algorithm=algorithm, max_time=60, seed=seed)
    assert solution.status is Status.SOLVED, solution.message
    assert solution.cost == pytest.approx(replay(solution.plan, name), abs=1e-3)
    expected = {"doorway": {"crate1"}, "two-doors": {"crate1", "crate2"}, "aside": set()}[name]
    assert lifted(solution.plan) == expected  # the crate out of the way stays where it is


def test_an_eager_track_is_computed_for_every_pair_before_the_first_search() -> None:
    """``edge`` is marked tamp.eager: every pair of the roadmap's configurations gets its track
    (or its refusal) before the first optimistic search, each instance that gave a track is
    called once more and found done, and so no search proposes a track that no call made. Left
    lazy, the adaptive algorithm learns which pairs fail from skeletons that die on them (and
    the sweeps after each)."""
    problem = load(FOLDER, name="doorway", seed=0)
    confs = sum(1 for f in problem.init if f[0] == "conf")
    marked = solve(problem, algorithm="adaptive", max_time=60, seed=0)
    assert marked.status is Status.SOLVED
    replay(marked.plan, "doorway")
    edge = marked.stats["streams"]["edge"]
    assert edge["calls"] == edge["successes"] + edge["failures"]
    assert edge["calls"] >= confs * confs  # every ordered pair, the first time round
    lazy = MODULE.build("doorway", eager=False)
    plain = TampProblem.from_python((FOLDER / "domain.pddl").read_text(), (FOLDER / "stream.pddl").read_text(),
                                    lazy["init"], lazy["goal"], lazy["streams"], objects=lazy["objects"])
    unmarked = solve(plain, algorithm="adaptive", max_time=60, seed=0)
    assert unmarked.status is Status.SOLVED
    replay(unmarked.plan, "doorway")
    assert marked.stats["optimistic_searches"] * 2 < unmarked.stats["optimistic_searches"]  # 11 and 33


EAGER_DOMAIN = """
(define (domain hops)
  (:requirements :strips)
  (:predicates (Spot ?q) (Hop ?a ?b ?t) (At ?q) (Goal ?q))
  (:action hop :parameters (?a ?b ?t) :precondition (and (At ?a) (Hop ?a ?b ?t)) :effect (and (At ?b) (not (At ?a)))))
"""
EAGER_STREAMS = """
(define (stream hops)
  (:stream hop :inputs (?a ?b) :domain (and (Spot ?a) (Spot ?b)) :outputs (?t) :certified (Hop ?a ?b ?t)))
"""


@pytest.mark.parametrize("algorithm", ["adaptive", "focused"])
def test_an_eager_stream_is_called_on_every_pair_and_again_after_an_output(algorithm: str) -> None:
    """Four spots in a row, a hop only between neighbours: marked eager, every ordered pair is
    called before the first search, a pair that gave a hop once more (and found done), a
    refused pair once; the plan hops along the row."""
    calls: list[tuple[int, int]] = []

    @eager
    def hop(a, b):
        calls.append((a, b))
        if abs(a - b) == 1:
            yield (f"{a}-{b}",)

    spots = [0, 1, 2, 3]
    problem = TampProblem.from_python(EAGER_DOMAIN, EAGER_STREAMS, [("Spot", q) for q in spots] + [("At", 0)],
                                      ("At", 3), {"hop": hop})
    solution = solve(problem, algorithm=algorithm, max_time=20, seed=0)
    assert solution.status is Status.SOLVED
    assert [step.args for step in solution.plan] == [(0, 1, "0-1"), (1, 2, "1-2"), (2, 3, "2-3")]
    assert sorted(calls) == [(a, b) for a in spots for b in spots]  # each generator made once
    hops = solution.stats["streams"]["hop"]
    assert hops["calls"] == 16 + 6 and hops["outputs"] == 6  # the 6 neighbour pairs twice
    assert solution.stats["optimistic_searches"] == 1


def test_eager_combines_with_costly_and_wraps_a_bound_method() -> None:
    from tamp import costly
    from tamp.problem import is_costly, is_eager

    class Planner:
        def plan(self, q1, q2):
            return (q1, q2)

    wrapped = eager(costly(Planner().plan))
    assert is_eager(wrapped) and is_costly(wrapped) and wrapped(1, 2) == (1, 2)
    assert not is_eager(Planner().plan)


def test_an_eager_test_is_evaluated_on_every_track_and_crate() -> None:
    """With ``clear`` marked eager too, it is evaluated on every track a call made and every crate
    before the searches need it (lazily only the tracks of candidate plans are): fewer searches."""
    lazy = MODULE.build("doorway")
    streams = dict(lazy["streams"], clear=eager(lazy["streams"]["clear"]))
    problem = TampProblem.from_python((FOLDER / "domain.pddl").read_text(), (FOLDER / "stream.pddl").read_text(),
                                      lazy["init"], lazy["goal"], streams, objects=lazy["objects"])
    solution = solve(problem, algorithm="adaptive", max_time=60, seed=0)
    assert solution.status is Status.SOLVED
    replay(solution.plan, "doorway")
    stats = solution.stats["streams"]
    assert stats["clear"]["calls"] == stats["edge"]["outputs"]  # one crate: every track once
    plain = solve(load(FOLDER, name="doorway", seed=0), algorithm="adaptive", max_time=60, seed=0)
    assert plain.stats["streams"]["clear"]["calls"] < stats["clear"]["calls"] / 4
    assert solution.stats["optimistic_searches"] < plain.stats["optimistic_searches"]
