"""Replay a Panda plan from ``tamp solve --json`` with PyBullet alone: no tamp import.

    tamp solve domains/panda_kitchen --problem mug --json > plan.json
    python examples/replay_json.py plan.json
    python examples/replay_json.py runs.jsonl    # every solved run of a `tamp batch --out` file

What another tool needs to run a plan is in the JSON document: ``scene`` (every body with its
geometry and start pose, the regions, the robot's base, start conf and limits), ``goal`` and
``plan`` (each action's confs, grasps, poses and timed trajectories). This script rebuilds the
scene in a fresh PyBullet world from that document and nothing else, runs the plan (actions
named ``pick`` and ``place``, and motions: any other action with a trajectory, as in
panda_kitchen's domain and PDDLStream's kuka domain) and reports:

- a conf outside Franka's datasheet joint limits (written here, not read from the document);
- a trajectory that does not start where the arm is, or end at its action's conf;
- a waypoint reached faster than the datasheet's joint velocities allow (``time_from_start``), or
  a speed change above its accelerations (10% slack for the finite differences);
- a collision (deeper than 0.5 mm) of the arm or the held object with any other body, of the held
  object with the arm's links 1-6, or of the arm with itself, at every 0.01 rad of every motion;
- a grasp where the hand is not at the object, a place away from the pose the plan says;
- a goal ``(On obj region)`` that does not hold at the end (the object's centre over the region,
  resting on its surface), or a goal conf (``(AtConf q)``) the arm does not end at; other goal
  atoms (PDDLStream kuka's ``Cooked``) have no geometry and are left to the plan.

It prints one line per problem and exits 1 if there is any, 0 otherwise. Its check is written
apart from tamp's own replay (``tamp.check_plan``), so the two catch each other's mistakes.
"""
from __future__ import annotations

import json
import math
import os
import sys
from typing import Any, Sequence

import numpy as np
import pybullet as p
import pybullet_data

# Franka Emika Panda datasheet: joint position, velocity and acceleration limits
LOWER = (-2.8973, -1.7628, -2.8973, -3.0718, -2.8973, -0.0175, -2.8973)
UPPER = (2.8973, 1.7628, 2.8973, -0.0698, 2.8973, 3.7525, 2.8973)
VELOCITY = (2.175, 2.175, 2.175, 2.175, 2.61, 2.61, 2.61)
ACCELERATION = (15.0, 7.5, 10.0, 12.5, 15.0, 20.0, 20.0)
STEP = 0.01  # rad between checked confs
PENETRATION = 0.0005  # metres: deeper contact is a collision
POSE_TOLERANCE = 0.001  # metres
REST_TOLERANCE = 0.003  # metres between a goal object's underside and its region's surface
HAND = ("panda_link7", "panda_link8", "panda_hand", "panda_leftfinger", "panda_rightfinger", "panda_grasptarget")


def _file(entry: dict, key: str) -> str:
    path = entry[key]
    return os.path.join(pybullet_data.getDataPath(), path) if entry.get("pybullet_data") else path


class Scene:
    """The document's scene rebuilt in a PyBullet DIRECT client."""

    def __init__(self, scene: dict) -> None:
        self.client = p.connect(p.DIRECT)
        self.ids: dict[str, int] = {}
        self.to_base: dict[str, tuple[Any, Any]] = {}  # PyBullet's base (centre of mass) frame in the plan's frame
        for body in scene["bodies"]:
            uid = self.ids[body["name"]] = self._build(body)
            frame = (0, 0, 0), (0, 0, 0, 1)  # the files' frame in the plan's
            if body["kind"] == "urdf":
                frame = _pose(body.get("frame", {"position": [0, 0, 0], "quaternion": [0, 0, 0, 1]}))
            inertial = p.getDynamicsInfo(uid, -1, physicsClientId=self.client)[3:5]
            self.to_base[body["name"]] = p.multiplyTransforms(*frame, *inertial)
        self.regions = {r["name"]: r for r in scene["regions"]}
        robot = scene["robot"]
        self.robot = self.ids[robot["name"]]
        joints = [p.getJointInfo(self.robot, j, physicsClientId=self.client)
                  for j in range(p.getNumJoints(self.robot, physicsClientId=self.client))]
        names = {info[1].decode(): info[0] for info in joints}
        links = {info[12].decode(): info[0] for info in joints}  # a link's index is its joint's
        parents = {info[0]: info[16] for info in joints}
        self.arm = [names[f"panda_joint{i}"] for i in range(1, 8)]
        self.tool = links["panda_grasptarget"]
        self.links = links
        hand = {links[n] for n in HAND}
        self.self_pairs = [(a, b) for a in links.values() for b in links.values()
                           if a < b and parents[b] != a and parents[a] != b and not (a in hand and b in hand)]
        self.set_conf(robot["start"])

    def _build(self, body: dict) -> int:
        c = self.client
        pos, quat = body["pose"]["position"], body["pose"]["quaternion"]
        kind = body["kind"]
        if kind == "urdf":
            uid = p.loadURDF(_file(body, "path"), basePosition=pos, baseOrientation=quat, useFixedBase=True,
                             globalScaling=body.get("scale", 1.0), physicsClientId=c)
            for j, value in enumerate(body.get("joints", [])):
                p.resetJointState(uid, j, value, physicsClientId=c)
            return uid
        if kind == "box":
            col = p.createCollisionShape(p.GEOM_BOX, halfExtents=[s / 2 for s in body["size"]], physicsClientId=c)
        elif kind == "cylinder":
            col = p.createCollisionShape(p.GEOM_CYLINDER, radius=body["radius"], height=body["height"],
                                         physicsClientId=c)
        elif kind == "mesh":
            frame = body["frame"]
            col = p.createCollisionShape(p.GEOM_MESH, fileName=_file(body, "collision"), meshScale=[body["scale"]] * 3,
                                         collisionFramePosition=frame["position"],
                                         collisionFrameOrientation=frame["quaternion"], physicsClientId=c)
        else:
            raise ValueError(f"body {body['name']}: unknown kind {kind!r}")
        return p.createMultiBody(baseMass=0.0, baseCollisionShapeIndex=col, basePosition=pos,
                                 baseOrientation=quat, physicsClientId=c)

    def close(self) -> None:
        p.disconnect(self.client)

    def set_conf(self, q: Sequence[float]) -> None:
        for j, value in zip(self.arm, q):
            p.resetJointState(self.robot, j, value, physicsClientId=self.client)

    def tool_pose(self) -> tuple[Any, Any]:
        state = p.getLinkState(self.robot, self.tool, computeForwardKinematics=True, physicsClientId=self.client)
        return state[4], state[5]

    def pose(self, name: str) -> tuple[Any, Any]:
        """A body's pose in the frame the plan's poses use."""
        base = p.getBasePositionAndOrientation(self.ids[name], physicsClientId=self.client)
        return p.multiplyTransforms(*base, *p.invertTransform(*self.to_base[name]))

    def set_pose(self, name: str, pose: tuple[Any, Any]) -> None:
        base = p.multiplyTransforms(*pose, *self.to_base[name])
        p.resetBasePositionAndOrientation(self.ids[name], base[0], base[1], physicsClientId=self.client)

    def deepest(self, a: int, b: int, link_a: int | None = None, link_b: int | None = None) -> float:
        """The deepest penetration between two bodies (or links), 0 when apart."""
        kwargs = {}
        if link_a is not None:
            kwargs["linkIndexA"] = link_a
        if link_b is not None:
            kwargs["linkIndexB"] = link_b
        points = p.getClosestPoints(a, b, 0.0, physicsClientId=self.client, **kwargs)
        return max([-pt[8] for pt in points] + [0.0])


def _pose(doc: dict) -> tuple[list, list]:
    return doc["position"], doc["quaternion"]


def _distance(a: tuple[Any, Any], b: tuple[Any, Any]) -> tuple[float, float]:
    dp = float(np.linalg.norm(np.subtract(a[0], b[0])))
    dot = min(1.0, abs(float(np.dot(a[1], b[1]))))
    return dp, 2 * math.acos(dot)


def _dense(positions: Sequence[Sequence[float]]) -> list[np.ndarray]:
    qs = [np.asarray(positions[0], float)]
    for a, b in zip(positions, positions[1:]):
        a, b = np.asarray(a, float), np.asarray(b, float)
        n = max(1, int(math.ceil(float(np.max(np.abs(b - a))) / STEP)))
        qs.extend(a + (b - a) * k / n for k in range(1, n + 1))
    return qs


def timing_problems(trajectory: dict) -> list[str]:
    """Velocities and accelerations of the timed waypoints against the datasheet's."""
    q = np.asarray(trajectory["positions"], float)
    t = np.asarray(trajectory["time_from_start"], float)
    if len(q) != len(t) or t[0] != 0.0 or np.any(np.diff(t) <= 0):
        return ["time_from_start does not start at 0 and increase with the waypoints"]
    found = []
    v = np.diff(q, axis=0) / np.diff(t)[:, None]
    over = np.abs(v) / np.asarray(VELOCITY)
    if over.max() > 1.001:
        k, j = np.unravel_index(int(over.argmax()), over.shape)
        found.append(f"joint {j + 1} at {abs(v[k, j]):.3f} rad/s, over its {VELOCITY[j]} rad/s")
    if len(q) > 2:
        mid = (t[:-1] + t[1:]) / 2
        a = np.diff(v, axis=0) / np.diff(mid)[:, None]
        over = np.abs(a) / np.asarray(ACCELERATION)
        if over.max() > 1.1:
            k, j = np.unravel_index(int(over.argmax()), over.shape)
            found.append(f"joint {j + 1} at {abs(a[k, j]):.2f} rad/s^2, over its {ACCELERATION[j]} rad/s^2")
    return found


class Replay:
    """One run of a plan in a rebuilt scene; ``problems`` lists what went wrong."""

    def __init__(self, doc: dict) -> None:
        self.doc = doc
        self.scene = Scene(doc["scene"])
        self.conf = np.asarray(doc["scene"]["robot"]["start"], float)
        self.held: tuple[str, tuple[Any, Any]] | None = None  # body, tool_from_object
        self.problems: list[str] = []
        self.unchecked: list[Any] = []  # goal atoms with no geometry to check

    def run(self) -> list[str]:
        try:
            for i, step in enumerate(self.doc["plan"] or []):
                self._step(i + 1, step["action"], step["args"])
            self._goal(self.doc.get("goal"))
        finally:
            self.scene.close()
        return self.problems

    def _step(self, n: int, action: str, args: list) -> None:
        """One action, its arguments read by what they are: confs (7 numbers, in order), the
        trajectory (``positions``), a grasp (``tool_from_object``), a pose, a body's name. An
        action named ``pick``/``place`` picks or places; any other action with a trajectory moves
        along it; one without (PDDLStream kuka's ``clean``, ``cook``) moves nothing."""
        where = f"step {n} ({action})"
        confs = [a for a in args if isinstance(a, list) and len(a) == 7 and all(isinstance(v, float) for v in a)]
        trajs = [a for a in args if isinstance(a, dict) and "positions" in a]
        grasps = [a for a in args if isinstance(a, dict) and "tool_from_object" in a]
        poses = [a for a in args if isinstance(a, dict) and "quaternion" in a and "position" in a]
        bodies = [a for a in args if isinstance(a, str) and a in self.scene.ids]
        kind = "pick" if "pick" in action else "place" if "place" in action else "move"
        if not trajs:
            if kind != "move":
                self.problems.append(f"{where}: no trajectory among its arguments")
            return
        traj = trajs[0]
        if kind == "move":
            holding = traj.get("holding")
            if holding != (self.held and self.held[0]) or (bodies and bodies[0] != holding):
                self.problems.append(f"{where}: the motion holds {holding}, the hand holds {self.held and self.held[0]}")
            self._follow(where, traj, confs[0] if confs else None, forward=True)
            if len(confs) > 1:
                self._expect(where, confs[-1])
            return
        if not (bodies and grasps and poses and confs):
            self.problems.append(f"{where}: a {kind} needs a body, a pose, a grasp, a conf and a trajectory")
            return
        body, pose, q = bodies[0], poses[0], confs[0]
        self._expect(where, q)
        self._follow(where, traj, q, forward=True)
        tool_from_object = _pose(grasps[0]["tool_from_object"])
        at = p.multiplyTransforms(*self.scene.tool_pose(), *tool_from_object)
        if kind == "pick":
            if self.held is not None:
                self.problems.append(f"{where}: the hand already holds {self.held[0]}")
            dp, da = _distance(at, self.scene.pose(body))
            if dp > POSE_TOLERANCE or da > 0.01:
                self.problems.append(f"{where}: the hand is {dp * 1000:.1f} mm, {da:.3f} rad from {body}'s grasp")
            self.held = (body, tool_from_object)
        else:
            if self.held is None or self.held[0] != body:
                self.problems.append(f"{where}: place {body}, but the hand holds {self.held and self.held[0]}")
            dp, da = _distance(at, _pose(pose))
            if dp > POSE_TOLERANCE or da > 0.01:
                self.problems.append(f"{where}: {body} is released {dp * 1000:.1f} mm from its planned pose")
            self.scene.set_pose(body, _pose(pose))
            self.held = None
        self._follow(where, traj, None, forward=False)

    def _expect(self, where: str, q: Sequence[float]) -> None:
        gap = float(np.max(np.abs(np.asarray(q, float) - self.conf)))
        if gap > 1e-6:
            self.problems.append(f"{where}: the arm is {gap:.2e} rad from the action's conf")

    def _follow(self, where: str, traj: dict, start: Sequence[float] | None, forward: bool) -> None:
        positions = traj["positions"] if forward else traj["positions"][::-1]
        self._expect(where, positions[0])
        for found in timing_problems(traj):
            self.problems.append(f"{where}: timing: {found}")
        if start is not None and float(np.max(np.abs(np.asarray(positions[0]) - np.asarray(start)))) > 1e-6:
            self.problems.append(f"{where}: the trajectory does not start at the action's conf")
        reported: set[str] = set()
        for q in _dense(positions):
            for found in self._check(q):
                if found not in reported:  # one line per kind of fault and motion
                    reported.add(found)
                    self.problems.append(f"{where}: {found} at {np.round(q, 4).tolist()}")
        self.conf = np.asarray(positions[-1], float)

    def _check(self, q: np.ndarray) -> list[str]:
        s = self.scene
        found = []
        outside = [i + 1 for i in range(7) if not LOWER[i] - 1e-9 <= q[i] <= UPPER[i] + 1e-9]
        if outside:
            found.append(f"joints {outside} outside the datasheet limits")
        s.set_conf(q)
        held = None
        if self.held is not None:
            held = s.ids[self.held[0]]
            s.set_pose(self.held[0], p.multiplyTransforms(*s.tool_pose(), *self.held[1]))
        for name, uid in s.ids.items():
            if uid in (s.robot, held):
                continue
            if any(s.deepest(s.robot, uid, link) > PENETRATION for link in s.links.values()):
                found.append(f"the arm hits {name}")  # its links: the base stands on its mount
            if held is not None and s.deepest(held, uid) > PENETRATION:
                found.append(f"{self.held[0]} hits {name}")
        if held is not None:
            for link in range(s.links["panda_link7"]):
                if s.deepest(held, s.robot, link_b=link) > PENETRATION:
                    found.append(f"{self.held[0]} hits the arm")
                    break
        for a, b in s.self_pairs:
            if s.deepest(s.robot, s.robot, a, b) > PENETRATION:
                found.append("the arm hits itself")
                break
        return found

    def _goal(self, goal: Any) -> None:
        if goal is None:
            return
        atoms = goal[1:] if goal[0] == "and" else [goal]
        s = self.scene
        for atom in atoms:
            confs = [a for a in atom[1:] if isinstance(a, list) and len(a) == 7]
            if confs:  # (AtConf q): the arm ends there
                self._expect(f"goal {atom[0]}", confs[0])
                continue
            if atom[0].lower() != "on" or len(atom) != 3 or atom[2] not in s.regions:
                self.unchecked.append(atom)  # symbolic (PDDLStream kuka's Cooked): the plan's business
                continue
            _, body, region = atom
            r = s.regions[region]
            (x, y, _), _ = s.pose(body)
            lo, hi = p.getAABB(s.ids[body], physicsClientId=s.client)
            inside = r["lower"][0] <= x <= r["upper"][0] and r["lower"][1] <= y <= r["upper"][1]
            if not inside or abs(lo[2] - r["height"]) > REST_TOLERANCE:
                self.problems.append(f"goal (On {body} {region}) does not hold: {body} at ({x:.3f}, {y:.3f}), "
                                     f"underside {lo[2]:.4f}, region height {r['height']:.4f}")


def replay(doc: dict) -> list[str]:
    """The problems found replaying ``doc`` (a ``tamp solve --json`` document); empty when none."""
    if doc.get("status") != "solved":
        return [f"no plan: {doc.get('status')}"]
    return Replay(doc).run()


def main(argv: list[str]) -> int:
    if len(argv) != 1:
        print(__doc__.split("\n\n")[1], file=sys.stderr)
        return 2
    with open(argv[0]) as f:
        text = f.read()
    try:
        docs = [json.loads(text)]
    except json.JSONDecodeError:  # a `tamp batch --out` file: one record per line
        docs = [json.loads(line) for line in text.splitlines() if line.strip()]
    faulty = 0
    for doc in docs:
        label = f"{doc['problem']} seed {doc['seed']}: " if "problem" in doc and len(docs) > 1 else ""
        if len(docs) > 1 and doc.get("status") != "solved":
            print(f"{label}not solved ({doc.get('status')}), not replayed")
            continue
        problems = replay(doc)
        faulty += bool(problems)
        for line in problems:
            print(label + line)
        steps = len(doc.get("plan") or [])
        print(f"{label}{steps} steps replayed: {'ok' if not problems else f'{len(problems)} problem(s)'}")
    return 1 if faulty else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
