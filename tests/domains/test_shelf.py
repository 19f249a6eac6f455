"""examples/shelf: a cupboard with a roof, open towards the robot; objects go in and come out
held from the side, the arm reaching in under the roof. Solved on panda_kitchen's domain and
replayed."""
from __future__ import annotations

from pathlib import Path

import pytest

import tamp
from tamp.streams import Conf

EXAMPLE = Path(__file__).resolve().parents[2] / "examples" / "shelf"  # it names panda_kitchen's files
INSIDE = ((0.5, -0.15), (0.68, 0.15))


def _load(name: str) -> tamp.TampProblem:
    return tamp.load(EXAMPLE, name=name, seed=0)


def _inside(pose) -> bool:
    (x0, y0), (x1, y1) = INSIDE
    x, y, _ = pose.position
    return x0 <= x <= x1 and y0 <= y <= y1


def test_the_box_goes_under_the_roof_held_from_the_side_and_the_plan_replays() -> None:
    problem = _load("one")
    s = tamp.solve(problem, seed=0, max_time=60)
    assert s.plan is not None, s.message
    assert tamp.check_plan(problem, s) == []  # the boards and roof, limits, clearance, timing
    last = {step.args[0]: step for step in s.plan if step.action == "place"}
    assert "box" in last
    for body, step in last.items():
        if _inside(step.args[1]):
            assert step.args[2].kind == "side", (body, step.args[2])  # no top grasp fits under the roof
    assert _inside(last["box"].args[1])


def test_no_top_grasp_is_offered_an_ik_solution_under_the_roof() -> None:
    problem = _load("store")
    pick_place = problem.implementations["inverse-kinematics"].__self__
    pose = next(out[0] for out in pick_place.sample_pose("box", "inside") if out is not None)
    tops = [g for (g,) in pick_place.sample_grasp("box") if g.kind == "top"]
    assert tops
    for grasp in tops:  # the hand's way down meets the roof: given up at once, no output
        assert list(pick_place.inverse_kinematics("box", pose, grasp)) == []


def test_ik_passes_over_a_solution_the_caller_turns_down() -> None:
    problem = _load("store")
    ik = problem.implementations["inverse-kinematics"].__self__.ik
    target = ik.forward(Conf((0.0, -0.3, 0.0, -2.2, 0.0, 2.0, 0.785)))
    first = ik.solve(target, restarts=20)
    assert first is not None and ik.rejected == 0
    assert ik.solve(target, restarts=5, accept=lambda q: False) is None
    assert ik.rejected >= 1  # solutions were found and turned down, not missed
    seen: list[Conf] = []

    def third(q: Conf) -> bool:  # turns down the first two solutions
        seen.append(q)
        return len(seen) >= 3

    taken = ik.solve(target, restarts=20, accept=third)
    assert taken == seen[2] and ik.rejected == 2
    assert ik.forward(taken).position == pytest.approx(target.position, abs=1e-3)


def test_the_box_in_front_is_taken_out_before_the_bottle_behind_it_and_the_plan_replays() -> None:
    problem = _load("fetch")
    s = tamp.solve(problem, seed=0, max_time=60)
    assert s.plan is not None, s.message
    assert tamp.check_plan(problem, s) == []
    picks = [step.args[0] for step in s.plan if step.action == "pick"]
    assert "box" in picks and "bottle" in picks
    assert picks.index("box") < picks.index("bottle")  # every way to the bottle's side grasps is past the box
    box_place = next(step for step in s.plan if step.action == "place" and step.args[0] == "box")
    assert not _inside(box_place.args[1])  # set down on the counter, out of the way
    bottle = [step for step in s.plan if step.action in ("pick", "place") and step.args[0] == "bottle"]
    assert bottle[0].args[2].kind == "side"  # held from the side under the roof


def test_the_box_in_front_of_the_bottle_has_a_grasp_the_arm_reaches_under_the_roof() -> None:
    """Its front face is 6 cm wide: held across it, from the front. (With the 8 cm face the
    hand opens no wider than, the only grasps were across its 5 cm depth, from the side
    boards' side, which no arm conf reaches: fetch had no plan.)"""
    problem = _load("fetch")
    pick_place = problem.implementations["inverse-kinematics"].__self__
    pose = pick_place.world.pose("box")
    reached = [g for (g,) in pick_place.sample_grasp("box")
               if any(isinstance(out, tuple) for out in pick_place.inverse_kinematics("box", pose, g))]
    assert reached and all(g.kind == "side" for g in reached)


def test_both_objects_go_into_the_cupboard_placed_clear_of_its_side_boards_and_the_plan_replays() -> None:
    """``store``, seed 8: the box and the can both inside, in 38 iterations (seed 7 took 21 until
    a skeleton with motions was bound likeliest-to-fail first; 123 since). Before packed
    placements kept off the side boards (streams/placement.py, walled_sides), 7 of 8 of a seed's
    placements inside went against a board, where no arm conf reaches a grasp, and ``store``
    solved 1 of 10 seeds at 90 s. Counted, not timed: the iteration budget bounds the test."""
    problem = tamp.load(EXAMPLE, name="store", seed=8)
    s = tamp.solve(problem, seed=8, max_time=120, max_iterations=60)
    assert s.plan is not None, s.message
    assert tamp.check_plan(problem, s) == []
    last = {step.args[0]: step.args[1] for step in s.plan if step.action == "place"}
    assert sorted(last) == ["box", "can"] and all(_inside(pose) for pose in last.values())
