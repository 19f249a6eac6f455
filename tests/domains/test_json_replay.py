"""Plans replayed from ``tamp solve --json`` alone, by examples/replay_json.py (PyBullet, no tamp).

The replayer rebuilds the exported scene and checks datasheet limits, timing, collisions, grasps,
places and the goal with code written apart from tamp's own replay: a scene the export gets wrong
(a mesh's or a URDF's frame, a region's height) or a plan that breaks a limit fails here even
when tamp's replay agrees with itself.
"""
from __future__ import annotations

import copy
import importlib.util
import json
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[2]
KITCHEN = ROOT / "domains" / "panda_kitchen"


def _replayer():
    spec = importlib.util.spec_from_file_location("replay_json", ROOT / "examples" / "replay_json.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


replayer = _replayer()


def _solve(folder: Path, problem: str, seed: int) -> dict:
    r = subprocess.run([sys.executable, "-m", "tamp", "solve", str(folder), "--problem", problem,
                        "--seed", str(seed), "--json", "--max-time", "90"],
                       capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr[-2000:]
    return json.loads(r.stdout)


@pytest.fixture(scope="module")
def kitchen() -> dict:
    return _solve(KITCHEN, "kitchen", 1)


@pytest.mark.parametrize("folder, problem, seed", [
    (KITCHEN, "mug", 0),  # a mesh and a cylinder
    (KITCHEN, "nursery", 1),  # URDF meshes off their link frames: the duck and the bear
    (KITCHEN, "toys", 2),  # one-box URDFs and a Lego brick
    (ROOT / "examples" / "tray", "two", 0),  # pybullet_data's table and tray as surfaces
    (ROOT / "examples" / "pedestal", "three", 0),  # the base on a pedestal, turned; a side table higher
    (ROOT / "examples" / "pedestal", "back", 1),  # the tables behind the robot
])
def test_a_plan_replays_from_its_json_alone(folder: Path, problem: str, seed: int) -> None:
    doc = _solve(folder, problem, seed)
    assert doc["goal"][0] == "and" and all(atom[0] == "On" for atom in doc["goal"][1:])
    assert replayer.replay(doc) == []
    placed = {s["args"][0] for s in doc["plan"] if s["action"] == "place"}
    assert placed >= {atom[1] for atom in doc["goal"][1:]}
    kinds = {b["kind"] for b in doc["scene"]["bodies"] if b["movable"]}
    assert kinds & {"mesh", "urdf", "cylinder"}


def test_the_kitchen_plan_replays_and_its_moves_are_timed(kitchen) -> None:
    assert replayer.replay(kitchen) == []
    moves = [s for s in kitchen["plan"] if s["action"].startswith("move")]
    assert all(m["args"][1]["time_from_start"][-1] == m["args"][1]["duration"] > 0 for m in moves)


def _first_move(doc: dict) -> dict:
    return next(s for s in doc["plan"] if s["action"] == "move_free")["args"][1]


def test_a_trajectory_run_too_fast_is_reported(kitchen) -> None:
    doc = copy.deepcopy(kitchen)
    traj = _first_move(doc)
    traj["time_from_start"] = [t / 2 for t in traj["time_from_start"]]
    problems = replayer.replay(doc)
    assert any("step 1 (move_free): timing: joint" in p and "rad/s, over its" in p for p in problems), problems


def test_a_conf_past_the_datasheet_limit_is_reported(kitchen) -> None:
    doc = copy.deepcopy(kitchen)
    traj = _first_move(doc)
    middle = len(traj["positions"]) // 2
    traj["positions"][middle][1] = 1.80  # inside the URDF's <limit> (1.8326), past the datasheet's 1.7628
    problems = replayer.replay(doc)
    assert any("joints [2] outside the datasheet limits" in p for p in problems), problems


def test_a_place_away_from_its_pose_and_a_goal_not_met_are_reported(kitchen) -> None:
    doc = copy.deepcopy(kitchen)
    place = [s for s in doc["plan"] if s["action"] == "place"][-1]
    place["args"][1]["position"][0] += 0.05
    problems = replayer.replay(doc)
    assert any("(place): mustard is released 50.0 mm from its planned pose" in p for p in problems), problems
    doc = copy.deepcopy(kitchen)
    doc["goal"] = ["and", ["On", "mustard", "table"], ["On", "cracker", "blue"]]
    problems = replayer.replay(doc)
    assert problems and all(p.startswith("goal (On cracker blue) does not hold") for p in problems), problems


def test_an_obstacle_on_the_way_is_hit(kitchen) -> None:
    doc = copy.deepcopy(kitchen)
    scene = replayer.Scene(doc["scene"])  # where the hand is halfway along the first move
    positions = _first_move(doc)["positions"]
    scene.set_conf(positions[len(positions) // 2])
    hand = list(scene.tool_pose()[0])
    scene.close()
    doc["scene"]["bodies"].append({"name": "post", "kind": "box", "size": [0.05, 0.05, 0.05], "movable": False,
                                   "pose": {"position": hand, "quaternion": [0, 0, 0, 1]}})
    problems = replayer.replay(doc)
    assert any(p.startswith("step 1 (move_free): the arm hits post") for p in problems), problems


def test_a_rebuilt_scene_puts_meshes_and_urdf_objects_where_the_world_has_them() -> None:
    import pybullet as p

    from tamp.streams import Pose, World
    from tamp.streams.geometry import quat_from_euler

    world = World()
    world.add_box("table", (1.0, 1.0, 0.05), Pose.of((0.5, 0.0, -0.025)), movable=False)
    world.add_mesh("mug", "objects/mug.obj", Pose.of((0.3, 0.2, 0.1)), collision="objects/mug_col.obj", scale=0.6)
    world.load_urdf("duck", "duck_vhacd.urdf", Pose.of((0.5, -0.1, 0.05), quat_from_euler(roll=math.pi / 2)),
                    fixed=False)
    world.set_pose("duck", Pose.from_xyz_yaw(0.45, -0.15, 0.04, 0.7))
    world.load_urdf("table2", "table/table.urdf", Pose.of((1.4, 0.0, 0.0)))
    world.add_cylinder("can", 0.03, 0.1, Pose.of((0.2, -0.3, 0.05)))
    scene = replayer.Scene(_with_robot(world))
    try:
        for name in ("table", "mug", "duck", "table2", "can"):
            ours = [np.asarray(v) for v in p.getAABB(world.uid(name), physicsClientId=world.client)]
            theirs = [np.asarray(v) for v in p.getAABB(scene.ids[name], physicsClientId=scene.client)]
            assert np.allclose(ours, theirs, atol=1e-5), name
            position, quaternion = scene.pose(name)  # in the frame plans' poses use
            assert np.allclose(position, world.pose(name).position, atol=1e-6), name
            assert abs(abs(float(np.dot(quaternion, world.pose(name).quaternion))) - 1) < 1e-6, name
    finally:
        scene.close()
        world.close()


def _with_robot(world) -> dict:
    from tamp.streams import Panda, Pose
    from tamp.streams.execution import describe_scene

    robot = Panda(world, "panda", Pose.of((0.0, 0.0, 0.0)))
    return describe_scene(world, robot, robot.conf())


@pytest.mark.skipif(not (ROOT.parent / "shared" / "pddlstream" / "pybullet_kuka").exists(),
                    reason="shared/pddlstream not present")
def test_a_plan_on_pddlstreams_kuka_domain_replays_with_its_symbolic_goal_left_to_it() -> None:
    doc = _solve(ROOT / "examples" / "kuka_panda", "occupied", 0)  # motions are (move_free ?q1 ?q2 ?t) there
    run = replayer.Replay(doc)
    assert run.run() == []
    assert run.unchecked == [["Cooked", "cabbage"]]  # the arm's end conf (AtConf) is checked
    moved = [s for s in doc["plan"] if s["action"] in ("pick", "place")]
    assert {s["args"][0] for s in moved} >= {"cabbage", "pot"}
