"""examples/hand_placed: a problem written from the public API alone, with its objects set by
hand exactly on the table (touching it), solved on panda_kitchen's domain and replayed."""
from __future__ import annotations

from pathlib import Path

import pytest

import tamp

EXAMPLE = Path(__file__).resolve().parents[2] / "examples" / "hand_placed"  # it names panda_kitchen's files


def _load(name: str) -> tamp.TampProblem:
    return tamp.load(EXAMPLE, name=name, seed=0)


def test_the_objects_stand_exactly_on_the_table() -> None:
    problem = _load("two")
    duck = next(b for b in problem.hooks["scene"]()["bodies"] if b["name"] == "duck")
    heights = {"box": 0.12, "can": 0.11, "duck": duck["size"][2]}
    start = {f[1]: f[2] for f in problem.init if f[0] == "AtPose"}
    for name, height in heights.items():  # the centre of its bounding box at half its height: no gap
        assert start[name].position[2] == pytest.approx(height / 2, abs=1e-9), name


def test_hand_placed_objects_are_picked_and_the_plan_replays() -> None:
    """The duck and the box go into the bin: the plan replays (limits, collisions, clearance,
    timing: tamp.check_plan), each is picked where it was set down and placed last in the bin."""
    problem = _load("two")
    s = tamp.solve(problem, seed=0, max_time=60)
    assert s.plan is not None, s.message
    assert tamp.check_plan(problem, s) == []
    start = {f[1]: f[2] for f in problem.init if f[0] == "AtPose"}
    picks = [step for step in s.plan if step.action == "pick"]
    assert {step.args[0] for step in picks} >= {"box", "duck"}
    first: dict = {}
    for step in picks:
        first.setdefault(step.args[0], step.args[1])
    assert all(pose == start[body] for body, pose in first.items())  # each first picked where it stood
    bin_ = next(r for r in problem.hooks["scene"]()["regions"] if r["name"] == "bin")
    last = {step.args[0]: step.args[1] for step in s.plan if step.action == "place"}
    for body in ("box", "duck"):
        x, y = last[body].position[:2]
        assert bin_["lower"][0] <= x <= bin_["upper"][0] and bin_["lower"][1] <= y <= bin_["upper"][1]


def test_three_hand_placed_objects_go_into_one_bin_without_being_put_back() -> None:
    """``tidy``: the box, the can and the duck all end in the bin, 22 cm square; the plan replays
    and no object is set down where it stood before (a regrasp on the table is allowed)."""
    problem = _load("tidy")
    s = tamp.solve(problem, seed=0, max_time=120)
    assert s.plan is not None, s.message
    assert tamp.check_plan(problem, s) == []
    bin_ = next(r for r in problem.hooks["scene"]()["regions"] if r["name"] == "bin")
    stood = {f[1]: [f[2]] for f in problem.init if f[0] == "AtPose"}
    last = {}
    for step in s.plan:
        if step.action == "place":
            body, pose = step.args[0], step.args[1]
            assert all(pose != before for before in stood[body]), f"{body} put back"
            stood[body].append(pose)
            last[body] = pose
    assert sorted(last) == ["box", "can", "duck"]
    for pose in last.values():
        x, y = pose.position[:2]
        assert bin_["lower"][0] <= x <= bin_["upper"][0] and bin_["lower"][1] <= y <= bin_["upper"][1]
