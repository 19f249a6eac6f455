"""examples/deep_bin: a bin whose walls leave the hand room only near its middle."""
from __future__ import annotations

import random
from pathlib import Path

import tamp

EXAMPLE = Path(__file__).resolve().parents[2] / "examples" / "deep_bin"


def test_poses_in_the_bin_are_those_some_grasp_can_come_down_onto() -> None:
    random.seed(3)
    problem = tamp.load(EXAMPLE, name="box", seed=3)
    streams = problem.implementations["sample-pose"].__self__  # the problem's PickPlaceStreams
    draws = streams.sample_pose("box", "bin")
    poses = [next(draws) for _ in range(20)]
    found = [out[0] for out in poses if out is not None]
    assert len(found) >= 15
    assert all(streams._graspable("box", pose) for pose in found)
    assert streams.hand_blocked_placements > len(found)  # most of the bin's floor is out of the hand's reach
    # the hand is 20 cm across its opening axis in a 22 cm bin: along that axis the box stands near
    # the middle (a uniform draw would be this near along one axis or the other half the time)
    centre = (0.5, 0.25)
    assert all(min(abs(pose.position[0] - centre[0]), abs(pose.position[1] - centre[1])) < 0.03 for pose in found)


def test_two_objects_go_into_the_deep_bin_and_the_plan_replays() -> None:
    problem = tamp.load(EXAMPLE, name="two", seed=1)
    s = tamp.solve(problem, seed=1, max_time=60)
    assert s.solved, s.message
    assert tamp.check_plan(problem, s) == []
    placed = [st.args[0] for st in s.plan if st.action == "place"]
    assert set(placed) == {"box", "can"}
    assert s.stats["domain"]["hand_blocked_placements"] > 0
