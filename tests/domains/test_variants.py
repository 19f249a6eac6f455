"""examples/variants: random variants of the rack, boxed and swap problems, built as the
docstring says, solved and replayed."""
from __future__ import annotations

from pathlib import Path

import pytest

import tamp

from .goal_places import assert_goal_objects_end_in_their_regions

EXAMPLE = Path(__file__).resolve().parents[2] / "examples" / "variants"  # it names panda_kitchen's files


def _scene(name: str) -> dict:
    return tamp.load(EXAMPLE, name=name, seed=0).hooks["scene"]()


def _bodies(scene: dict) -> dict[str, dict]:
    return {b["name"]: b for b in scene["bodies"]}


def _footprint(body: dict) -> tuple[float, float, float, float]:
    x, y = body["pose"]["position"][:2]
    hx, hy = (body["radius"], body["radius"]) if body["kind"] == "cylinder" else (body["size"][0] / 2, body["size"][1] / 2)
    return x - hx, y - hy, x + hx, y + hy


def test_a_variant_is_the_same_every_time_and_variants_differ() -> None:
    assert _scene("boxed3") == _scene("boxed3")
    assert _scene("boxed3") != _scene("boxed4") and _scene("rack0") != _scene("rack1")


@pytest.mark.parametrize("n", range(0, 20, 4))
def test_the_bottle_stands_5_to_7_cm_behind_one_box_and_beside_another(n: int) -> None:
    bodies = _bodies(_scene(f"boxed{n}"))
    bottle, front, side = (_footprint(bodies[k]) for k in ("bottle", "front", "side"))
    assert 0.05 - 1e-9 <= bottle[0] - front[2] <= 0.07 + 1e-9  # the front box is between the robot and the bottle
    gap = max(side[1] - bottle[3], bottle[1] - side[3])  # the other box is beside it, left or right
    assert 0.05 - 1e-9 <= gap <= 0.07 + 1e-9


@pytest.mark.parametrize("n", range(0, 20, 4))
def test_the_far_pad_lies_behind_the_rack_and_the_objects_before_it(n: int) -> None:
    scene = _scene(f"rack{n}")
    bodies = _bodies(scene)
    bar = bodies["bar"]
    bar_x, bar_top = bar["pose"]["position"][0], bar["pose"]["position"][2] + bar["size"][2] / 2
    assert 0.10 - 1e-9 <= bar_top <= 0.17 + 1e-9
    (far,) = [r for r in scene["regions"] if r["name"] == "far"]
    assert far["lower"][0] > bar_x + bar["size"][0] / 2
    for name in ("box", "can"):
        assert _footprint(bodies[name])[2] < bar_x - 0.05


@pytest.mark.parametrize("n", range(0, 20, 4))
def test_each_object_stands_on_the_pad_the_other_one_goes_to(n: int) -> None:
    problem = tamp.load(EXAMPLE, name=f"swap{n}", seed=0)
    scene = problem.hooks["scene"]()
    bodies = _bodies(scene)
    regions = {r["name"]: r for r in scene["regions"]}
    for body, start, goal in (("left", "pad_a", "pad_b"), ("right", "pad_b", "pad_a")):
        x, y = bodies[body]["pose"]["position"][:2]
        assert regions[start]["lower"][0] <= x <= regions[start]["upper"][0]
        assert regions[start]["lower"][1] <= y <= regions[start]["upper"][1]
        assert ("On", body, goal) in problem.goal[1:]


@pytest.mark.parametrize("name", ["rack0", "boxed0", "swap0"])
def test_a_variant_is_solved_and_its_plan_replays_within_the_limits(name: str) -> None:
    problem = tamp.load(EXAMPLE, name=name, seed=0)
    s = tamp.solve(problem, seed=0, max_time=60)
    assert s.plan is not None, s.message
    assert tamp.check_plan(problem, s) == []  # the replay: collisions, clearance, joint limits, timing
    assert_goal_objects_end_in_their_regions(problem, s)
    quality = s.stats["plan"]
    assert quality["duration_s"] > 0 and quality["path_length_rad"] > 0
