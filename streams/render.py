"""Pictures of an executed plan: an animated GIF, a storyboard PNG or an interactive HTML viewer.

``render_plan(robot, commands, "plan.gif", captions)`` executes the commands in
the robot's world (the world is put back afterwards) and writes, by the file's
suffix:

- ``.gif``: the motion, 640x480, each frame captioned with its step
  ("step 3/8: pick cracker"), the last frame held;
- ``.png``: a storyboard, the start and then one panel per action, each captioned;
- ``.html``: one self-contained page with a 3D viewer of the plan (see :mod:`tamp.streams.viewer`).

All three use one camera (:func:`tamp.streams.camera.frame_plan`) that keeps the
arm and every object of the plan in view and shows the plan's objects at the
start and at the end as unhidden as it can.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any, Iterator, Sequence

import numpy as np
import pybullet as p
from PIL import Image, ImageDraw, ImageFont

from tamp.errors import TampError
from tamp.streams.camera import Camera, frame_plan
from tamp.streams.execution import Command, Pick, Place, Step, execute
from tamp.streams.geometry import Pose
from tamp.streams.robot import Panda
from tamp.streams.world import World, WorldState

SUFFIXES = (".gif", ".png", ".html")
FRAME_MS = 80
HOLD_MS = 1500  # the last frame of the GIF stays this long
POINT_EVERY = 4  # framing looks at every 4th fine step of the execution


def step_caption(action: str, args: Sequence[Any]) -> str:
    """A plan step in words: the action, its symbolic arguments, and where a pose puts an object."""
    words = [action]
    for value in args:
        if isinstance(value, str):
            words.append(value)
        elif isinstance(value, Pose):
            words.append(f"at ({value.position[0]:.2f}, {value.position[1]:.2f})")
    return " ".join(words)


@dataclass(frozen=True)
class Recording:
    """One execution of a plan: the command of every fine step, the points the camera must see,
    and the world at the start and at the end."""

    steps: tuple[int, ...]
    points: np.ndarray
    start: WorldState
    end: WorldState
    bodies: tuple[str, ...]

    def ends(self) -> list[int]:
        """The last fine step of every command (the start's only step first)."""
        last: dict[int, int] = {}
        for i, command in enumerate(self.steps):
            last[command] = i
        return [last[c] for c in sorted(last)]

    def frames(self, most: int) -> list[int]:
        """About ``most`` fine steps spread evenly over the plan, and the end of every command."""
        count = len(self.steps)
        chosen = set(np.linspace(0, count - 1, num=min(most, count), dtype=int).tolist())
        return sorted(chosen | set(self.ends()))


def replay_at(robot: Panda, commands: Sequence[Command], steps: Sequence[int]) -> Iterator[Step]:
    """Execute ``commands`` in the robot's world, stopping at each of the fine ``steps`` (their
    indices) with the world in that moment's state; the world is put back afterwards."""
    wanted = set(steps)
    with robot.world.saved():
        for i, s in enumerate(execute(robot, commands)):
            if i in wanted:
                yield s


def plan_bodies(world: World, commands: Sequence[Command]) -> tuple[str, ...]:
    """The objects the plan picks or places (every movable body if it touches none)."""
    named = [c.body for c in commands if isinstance(c, (Pick, Place))]
    return tuple(dict.fromkeys(named)) or tuple(b for b in world.movable())


def _points(robot: Panda, bodies: Sequence[str]) -> list[np.ndarray]:
    client, uid = robot.world.client, robot.uid
    out = [np.asarray(p.getLinkState(uid, j, computeForwardKinematics=True, physicsClientId=client)[4])
           for j in range(p.getNumJoints(uid, physicsClientId=client))]
    for body in bodies:
        lo, hi = (np.asarray(v) for v in p.getAABB(robot.world.uid(body), physicsClientId=client))
        out += [np.array([x, y, z]) for x in (lo[0], hi[0]) for y in (lo[1], hi[1]) for z in (lo[2], hi[2])]
    return out


def record(robot: Panda, commands: Sequence[Command]) -> Recording:
    """Execute ``commands`` once (the world is put back) and note what the pictures need."""
    world = robot.world
    bodies = plan_bodies(world, commands)
    steps, points = [], []
    with world.saved():
        start = world.save()
        for i, s in enumerate(execute(robot, commands)):
            steps.append(s.index)
            if i % POINT_EVERY == 0:
                points += _points(robot, bodies)
        points += _points(robot, bodies)
        end = world.save()
    return Recording(tuple(steps), np.array(points), start, end, bodies)


def choose_camera(robot: Panda, recording: Recording, camera: Camera | None) -> Camera:
    """``camera`` if given, else the framing of the recording."""
    if camera is not None:
        return camera
    world = robot.world
    return frame_plan(world, recording.points, [lambda: world.restore(recording.start),
                                                lambda: world.restore(recording.end)], recording.bodies)


def _font(size: int) -> ImageFont.ImageFont:
    return ImageFont.load_default(size=size)


def captioned(picture: Image.Image, text: str) -> Image.Image:
    """``picture`` with ``text`` on a dark band along its top."""
    out = picture.copy()
    size = max(12, out.height // 22)
    draw = ImageDraw.Draw(out, "RGBA")
    draw.rectangle((0, 0, out.width, size + 10), fill=(20, 20, 30, 190))
    draw.text((8, 4), text, fill=(255, 255, 255, 255), font=_font(size))
    return out


def _caption(captions: Sequence[str], command: int) -> str:
    total = len(captions)
    if command < 0:
        return f"start ({total} steps)"
    words = captions[command] if command < len(captions) else ""
    return f"step {command + 1}/{total}: {words}".rstrip(": ")


def write_gif(robot: Panda, commands: Sequence[Command], recording: Recording, camera: Camera,
              captions: Sequence[str], out: Path, frames: int) -> None:
    pictures = [captioned(camera.image(robot.world), _caption(captions, s.index))
                for s in replay_at(robot, commands, recording.frames(frames))]
    durations = [FRAME_MS] * (len(pictures) - 1) + [HOLD_MS]
    palette = pictures[0].quantize(colors=255, method=Image.Quantize.FASTOCTREE)  # one palette: no flicker
    pictures = [im.quantize(palette=palette, dither=Image.Dither.NONE) for im in pictures]
    pictures[0].save(out, save_all=True, append_images=pictures[1:], duration=durations, loop=0)


def write_storyboard(robot: Panda, commands: Sequence[Command], recording: Recording, camera: Camera,
                     captions: Sequence[str], out: Path, columns: int | None = None) -> None:
    panel = replace(camera, width=camera.width // 2, height=camera.height // 2)
    panels = [captioned(panel.image(robot.world), _caption(captions, s.index))
              for s in replay_at(robot, commands, recording.ends())]
    columns = columns or math.ceil(math.sqrt(len(panels)))
    columns = max(1, min(columns, len(panels)))
    rows = -(-len(panels) // columns)
    sheet = Image.new("RGB", (panel.width * columns, panel.height * rows), "white")
    for k, picture in enumerate(panels):
        sheet.paste(picture, ((k % columns) * panel.width, (k // columns) * panel.height))
    sheet.save(out)


def render_plan(robot: Panda, commands: Sequence[Command], path: str | Path, captions: Sequence[str] = (),
                camera: Camera | None = None, frames: int = 60) -> Path:
    """Execute ``commands`` in ``robot``'s world and draw them to ``path`` (.gif, .png or .html).

    ``captions`` (one per command, e.g. :func:`step_caption` of the plan's steps)
    label the frames; ``camera`` (default: :func:`~tamp.streams.camera.frame_plan`)
    is where every picture is taken from. Returns the path written."""
    out = Path(path)
    suffix = out.suffix.lower()
    if suffix not in SUFFIXES:
        raise TampError(f"cannot render to '{out}'", expected="a .gif, .png or .html file name")
    captions = list(captions) or [type(c).__name__.lower() for c in commands]
    recording = record(robot, commands)
    chosen = choose_camera(robot, recording, camera)
    out.parent.mkdir(parents=True, exist_ok=True)
    if suffix == ".gif":
        write_gif(robot, commands, recording, chosen, captions, out, frames)
    elif suffix == ".png":
        write_storyboard(robot, commands, recording, chosen, captions, out)
    else:
        from tamp.streams.viewer import write_viewer
        write_viewer(robot, commands, recording, chosen, captions, out)
    return out
