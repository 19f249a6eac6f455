"""examples/tray: pybullet_data's table and tray, the goal region on the tray's floor; solved on
panda_kitchen's domain and replayed."""
from __future__ import annotations

from pathlib import Path

import pytest

import tamp
from tamp.streams.placement import GAP

EXAMPLE = Path(__file__).resolve().parents[2] / "examples" / "tray"  # it names panda_kitchen's files


def _load(name: str) -> tamp.TampProblem:
    return tamp.load(EXAMPLE, name=name, seed=0)


def test_the_tray_region_is_its_floor_and_the_table_region_its_top() -> None:
    scene = _load("two").hooks["scene"]()
    regions = {r["name"]: r for r in scene["regions"]}
    assert regions["top"]["height"] == pytest.approx(0.625, abs=1e-4)  # the mesh top, not its box (0.626)
    tray = next(b for b in scene["bodies"] if b["name"] == "tray")
    assert tray["path"] == "tray/traybox.urdf" and tray["scale"] == 0.5
    # the floor: 7.5 mm (half the full tray's 1.5 cm) over the tray's frame, which stands 5 mm up
    # so that its bottom touches the table; well below its rim, 6.9 cm over its frame
    assert regions["tray"]["height"] == pytest.approx(0.625 + 0.005 + 0.0075, abs=1e-3)


def test_the_cube_and_the_can_are_set_on_the_trays_floor_and_the_plan_replays() -> None:
    problem = _load("two")
    s = tamp.solve(problem, seed=0, max_time=60)
    assert s.plan is not None, s.message
    assert tamp.check_plan(problem, s) == []  # limits, collisions with the walls, clearance, timing
    floor = next(r for r in problem.hooks["scene"]()["regions"] if r["name"] == "tray")
    heights = {"cube": 0.05, "can": 0.11}
    last = {step.args[0]: step.args[1] for step in s.plan if step.action == "place"}
    assert sorted(last) == ["can", "cube"]
    for body, pose in last.items():
        x, y, z = pose.position
        assert floor["lower"][0] <= x <= floor["upper"][0] and floor["lower"][1] <= y <= floor["upper"][1]
        assert z == pytest.approx(floor["height"] + heights[body] / 2 + GAP, abs=1e-6), body
