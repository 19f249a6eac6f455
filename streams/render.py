"""Pictures of a world and of an executed plan, with PyBullet's tiny renderer (no display needed).

``render_plan(robot, commands, "plan.gif")`` writes an animated GIF;
a ``.png`` path gets the start and the end side by side.
"""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Sequence

import numpy as np
import pybullet as p
from PIL import Image

from tamp.errors import TampError
from tamp.streams.execution import Command, execute
from tamp.streams.robot import Panda
from tamp.streams.world import World


@dataclass(frozen=True)
class Camera:
    """A camera looking at ``target`` from ``distance`` metres at ``yaw`` and ``pitch`` (degrees)."""

    target: tuple[float, float, float] = (0.5, 0.0, 0.1)
    distance: float = 1.5
    yaw: float = 240.0
    pitch: float = -40.0
    width: int = 320
    height: int = 240

    def image(self, world: World) -> Image.Image:
        """An RGB picture of ``world`` now."""
        view = p.computeViewMatrixFromYawPitchRoll(self.target, self.distance, self.yaw, self.pitch, 0, 2,
                                                   physicsClientId=world.client)
        proj = p.computeProjectionMatrixFOV(60, self.width / self.height, 0.05, 10, physicsClientId=world.client)
        _, _, rgba, _, _ = p.getCameraImage(self.width, self.height, view, proj, renderer=p.ER_TINY_RENDERER,
                                            physicsClientId=world.client)
        pixels = np.reshape(np.asarray(rgba, dtype=np.uint8), (self.height, self.width, 4))
        return Image.fromarray(pixels[:, :, :3])


def render_plan(robot: Panda, commands: Sequence[Command], path: str | Path, camera: Camera = Camera(),
                frames: int = 60, duration_ms: int = 80) -> Path:
    """Execute ``commands`` in ``robot``'s world and write the pictures to ``path`` (.gif or .png)."""
    out = Path(path)
    suffix = out.suffix.lower()
    if suffix not in (".gif", ".png"):
        raise TampError(f"cannot render to '{out}'", expected="a .gif or .png file name")
    world = robot.world
    with world.saved():  # count the steps first (execution is cheap: it only sets joints)
        count = sum(1 for _ in execute(robot, commands))
    keep = set(np.linspace(0, count - 1, num=min(frames, count), dtype=int).tolist())
    if suffix == ".png":
        keep = {0, count - 1}
    pictures = []
    with world.saved():
        for i, _ in enumerate(execute(robot, commands)):
            if i in keep:
                pictures.append(camera.image(world))
    out.parent.mkdir(parents=True, exist_ok=True)
    if suffix == ".gif":
        pictures[0].save(out, save_all=True, append_images=pictures[1:], duration=duration_ms, loop=0)
    else:
        sheet = Image.new("RGB", (camera.width * 2, camera.height), "white")
        sheet.paste(pictures[0], (0, 0))
        sheet.paste(pictures[-1], (camera.width, 0))
        sheet.save(out)
    return out
