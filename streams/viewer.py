"""A robot plan as one self-contained HTML page, drawn by MeshCat's three.js viewer.

The page holds MeshCat's viewer (read from the installed ``meshcat`` package),
the scene's geometry (boxes, cylinders, spheres and the meshes of URDF links, as
PyBullet reports their visual shapes) and the plan's motion (the pose of every
link at every frame), compressed. Play, pause, a scrubber and a speed choice sit
under the picture; the current step's action and arguments are shown above it.
It opens offline in any current browser: it makes no network request.

``#frame=N`` in the page's address opens it at frame N (paused).
"""
from __future__ import annotations

import base64
import gzip
import json
import math
from importlib.util import find_spec
from pathlib import Path
from typing import Any, Sequence

import numpy as np
import pybullet as p

from tamp.errors import TampError
from tamp.streams.camera import Camera
from tamp.streams.render import Recording, replay_at
from tamp.streams.execution import Command
from tamp.streams.robot import Panda
from tamp.streams.world import World

MAX_FRAMES = 900
MESH_FORMATS = {".obj": "obj", ".dae": "dae"}
GEOM_SPHERE, GEOM_BOX, GEOM_CYLINDER, GEOM_MESH, GEOM_CAPSULE = 2, 3, 4, 5, 7
PAGE = Path(__file__).with_name("viewer_page.html")


def meshcat_script() -> str:
    """MeshCat's viewer bundle, from the installed ``meshcat`` package."""
    spec = find_spec("meshcat")
    if spec is None or not spec.submodule_search_locations:
        raise TampError("the HTML viewer needs the 'meshcat' package", expected="pip install meshcat")
    bundle = Path(list(spec.submodule_search_locations)[0]) / "viewer" / "dist" / "main.min.js"
    if not bundle.is_file():
        raise TampError(f"meshcat's viewer bundle is missing: {bundle}")
    return bundle.read_text(encoding="utf-8")


def obj_positions_only(text: str) -> str:
    """An OBJ mesh with its vertices and faces only: no normals, texture coordinates or materials
    (three.js cannot merge a mesh's groups when only some carry them; the viewer computes normals)."""
    lines = []
    for line in text.splitlines():
        head = line[:2]
        if head == "v ":
            lines.append(line)
        elif head == "f ":
            lines.append("f " + " ".join(token.split("/")[0] for token in line[2:].split()))
    return "\n".join(lines)


def _column_major(position: Sequence[float], quaternion: Sequence[float], scale=(1.0, 1.0, 1.0)) -> list[float]:
    m = np.eye(4)
    x, y, z, w = quaternion
    m[:3, :3] = np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                          [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                          [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]]) * np.asarray(scale)
    m[:3, 3] = position
    return [round(float(v), 6) for v in m.flatten(order="F")]


class _Scene:
    """The geometry of every body of a world, as the page's shape table."""

    def __init__(self, world: World) -> None:
        self.world = world
        self.shapes: list[dict[str, Any]] = []
        self.meshes: list[str] = []
        self.skipped: list[str] = []
        self._mesh_index: dict[str, int] = {}
        self.links: list[tuple[int, int, str]] = []  # (uid, link, group path)
        client = world.client
        for k in range(p.getNumBodies(physicsClientId=client)):
            uid = p.getBodyUniqueId(k, physicsClientId=client)
            name = world.name_of(uid, f"body{uid}")
            seen = set()
            for shape in p.getVisualShapeData(uid, physicsClientId=client):
                link = shape[1]
                group = f"tamp/{name}/{link + 1}"
                if link not in seen:
                    seen.add(link)
                    self.links.append((uid, link, group))
                self._add(shape, group)

    def _mesh(self, filename: str) -> int | None:
        if filename not in self._mesh_index:
            fmt = MESH_FORMATS.get(Path(filename).suffix.lower())
            if fmt is None or not Path(filename).is_file():
                self.skipped.append(filename)
                return None
            self._mesh_index[filename] = len(self.meshes)
            text = Path(filename).read_text(encoding="utf-8", errors="replace")
            self.meshes.append(obj_positions_only(text) if fmt == "obj" else text)
        return self._mesh_index[filename]

    def _add(self, shape: tuple, group: str) -> None:
        kind, dims, filename, position, quaternion, rgba = shape[2], shape[3], shape[4], shape[5], shape[6], shape[7]
        entry: dict[str, Any] = {"path": f"{group}/{len(self.shapes)}", "color": [round(c, 4) for c in rgba]}
        scale = (1.0, 1.0, 1.0)
        if kind == GEOM_BOX:
            entry.update(kind="box", size=list(dims))
        elif kind == GEOM_SPHERE:
            entry.update(kind="sphere", radius=dims[0])
        elif kind in (GEOM_CYLINDER, GEOM_CAPSULE):  # three.js cylinders stand along y; PyBullet's along z
            entry.update(kind="cylinder", height=dims[0], radius=dims[1])
            quaternion = _quat_mul(quaternion, (math.sin(math.pi / 4), 0.0, 0.0, math.cos(math.pi / 4)))
        elif kind == GEOM_MESH:
            path = filename.decode("utf-8", errors="replace")
            index = self._mesh(path)
            if index is None:
                return
            entry.update(kind="mesh", mesh=index, format=MESH_FORMATS[Path(path).suffix.lower()])
            scale = tuple(dims)
            if tuple(rgba[:3]) == (1.0, 1.0, 1.0):  # untinted URDF meshes: a light grey, seen against the sky
                entry["color"] = [0.86, 0.86, 0.88, rgba[3]]
        else:
            self.skipped.append(f"shape type {kind}")
            return
        entry["local"] = _column_major(position, quaternion, scale)
        self.shapes.append(entry)

    def link_matrices(self) -> list[list[float]]:
        """The world transform of every link group now."""
        out = []
        client = self.world.client
        for uid, link, _ in self.links:
            if link < 0:
                if self.world.named(uid):
                    pose = self.world.pose(self.world.name_of(uid))
                    position, quaternion = pose.position, pose.quaternion
                else:
                    position, quaternion = p.getBasePositionAndOrientation(uid, physicsClientId=client)
            else:
                state = p.getLinkState(uid, link, computeForwardKinematics=True, physicsClientId=client)
                position, quaternion = state[4], state[5]
            out.append(_column_major(position, quaternion))
        return out


def _quat_mul(a: Sequence[float], b: Sequence[float]) -> tuple[float, float, float, float]:
    ax, ay, az, aw = a
    bx, by, bz, bw = b
    return (aw * bx + ax * bw + ay * bz - az * by, aw * by - ax * bz + ay * bw + az * bx,
            aw * bz + ax * by - ay * bx + az * bw, aw * bw - ax * bx - ay * by - az * bz)


def plan_data(robot: Panda, commands: Sequence[Command], recording: Recording, camera: Camera,
              captions: Sequence[str]) -> dict[str, Any]:
    """Everything the page shows, as JSON-ready data."""
    scene = _Scene(robot.world)
    frames, steps = [], []
    for s in replay_at(robot, commands, recording.frames(MAX_FRAMES)):
        frames.append(scene.link_matrices())
        steps.append(s.index)
    groups = [g for _, _, g in scene.links]
    moving = [k for k in range(len(groups)) if any(f[k] != frames[0][k] for f in frames)]
    return {
        "shapes": scene.shapes, "meshes": scene.meshes, "skipped": scene.skipped,
        "static": {groups[k]: frames[0][k] for k in range(len(groups)) if k not in moving},
        "moving": [groups[k] for k in moving],
        "frames": [[f[k] for k in moving] for f in frames],
        "steps": steps, "captions": list(captions),
        "camera": {"eye": [round(float(v), 5) for v in camera.eye()], "target": list(camera.target),
                   "fov": camera.fov},
        "bodies": sorted(robot.world.bodies),
    }


def write_viewer(robot: Panda, commands: Sequence[Command], recording: Recording, camera: Camera,
                 captions: Sequence[str], out: Path) -> None:
    """Write the page for ``commands`` to ``out``."""
    data = plan_data(robot, commands, recording, camera, captions)
    packed = base64.b64encode(gzip.compress(json.dumps(data, separators=(",", ":")).encode(), mtime=0)).decode()
    page = PAGE.read_text(encoding="utf-8")
    page = page.replace("PLAN_DATA", packed, 1)  # base64 holds no '*': the bundle's slot stays intact
    page = page.replace("/*MESHCAT*/", meshcat_script().replace("</script", "<\\/script"), 1)
    out.write_text(page, encoding="utf-8")
