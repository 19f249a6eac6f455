"""A pinhole camera for pictures of a world, and the framing that keeps a plan in view.

:class:`Camera` looks at ``target`` from ``distance`` metres at an azimuth and an
elevation (degrees; azimuth 0 looks from +x towards -x). The GIF, the storyboard
and the HTML viewer share it, so every picture of a plan is taken from the same
place. :func:`frame_plan` chooses that place: the camera sees every point of the
plan (the arm's links and the moved objects, at every sampled moment) and, among
the views that do, the one where the plan's objects are least hidden in the first
and the last picture (e.g. a bottle behind a box is seen from the side).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, replace
from typing import Iterable, Sequence

import numpy as np
import pybullet as p
from PIL import Image

from tamp.streams.world import World

UP = np.array([0.0, 0.0, 1.0])
MARGIN = 0.85  # the plan's points stay inside this fraction of the picture's half-width and half-height


@dataclass(frozen=True)
class Camera:
    """A camera looking at ``target`` from ``distance`` metres, at ``azimuth`` round the vertical
    and ``elevation`` above the horizon (degrees); ``fov`` is the vertical field of view."""

    target: tuple[float, float, float] = (0.45, 0.0, 0.15)
    distance: float = 1.6
    azimuth: float = 30.0
    elevation: float = 35.0
    width: int = 640
    height: int = 480
    fov: float = 60.0

    def direction(self) -> np.ndarray:
        """The unit vector from the target towards the eye."""
        az, el = math.radians(self.azimuth), math.radians(self.elevation)
        return np.array([math.cos(el) * math.cos(az), math.cos(el) * math.sin(az), math.sin(el)])

    def eye(self) -> np.ndarray:
        """Where the camera is."""
        return np.asarray(self.target) + self.distance * self.direction()

    def basis(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The camera's right, up and forward unit vectors in the world."""
        forward = -self.direction()
        right = np.cross(forward, UP)
        right /= np.linalg.norm(right)
        return right, np.cross(right, forward), forward

    def project(self, points: Iterable[Sequence[float]]) -> np.ndarray:
        """Pixel coordinates (column, row) of world points; rows count from the top."""
        right, up, forward = self.basis()
        rel = np.asarray(list(points), dtype=float).reshape(-1, 3) - self.eye()
        depth = np.maximum(rel @ forward, 1e-9)
        tan_v = math.tan(math.radians(self.fov) / 2)
        x = (rel @ right) / depth / (tan_v * self.width / self.height)
        y = (rel @ up) / depth / tan_v
        return np.stack([(x + 1) / 2 * self.width, (1 - y) / 2 * self.height], axis=1)

    def _matrices(self, client: int, width: int, height: int) -> tuple[list, list]:
        view = p.computeViewMatrix(self.eye().tolist(), list(self.target), UP.tolist(), physicsClientId=client)
        proj = p.computeProjectionMatrixFOV(self.fov, width / height, 0.02, 20, physicsClientId=client)
        return view, proj

    def image(self, world: World) -> Image.Image:
        """An RGB picture of ``world`` now (PyBullet's tiny renderer)."""
        view, proj = self._matrices(world.client, self.width, self.height)
        _, _, rgba, _, _ = p.getCameraImage(self.width, self.height, view, proj, renderer=p.ER_TINY_RENDERER,
                                            physicsClientId=world.client)
        pixels = np.reshape(np.asarray(rgba, dtype=np.uint8), (self.height, self.width, 4))
        return Image.fromarray(pixels[:, :, :3])

    def visible_fraction(self, world: World, uids: Sequence[int], grid: int = 3) -> dict[int, float]:
        """For each body in ``uids``, the share of rays from the eye to points inside it (a
        ``grid``-cubed lattice in its bounding box) that meet that body first: 1.0 when nothing
        hides it (PyBullet's ray test, on the collision shapes)."""
        targets, owners = [], []
        steps = (np.arange(grid) + 0.5) / grid
        for uid in uids:
            lo, hi = (np.asarray(v) for v in p.getAABB(uid, physicsClientId=world.client))
            inner_lo, inner_hi = lo + 0.15 * (hi - lo), hi - 0.15 * (hi - lo)
            for fx in steps:
                for fy in steps:
                    for fz in steps:
                        targets.append((inner_lo + (inner_hi - inner_lo) * np.array([fx, fy, fz])).tolist())
                        owners.append(uid)
        if not targets:
            return {}
        eye = self.eye().tolist()
        hits = p.rayTestBatch([eye] * len(targets), targets, physicsClientId=world.client)
        seen = {uid: 0 for uid in uids}
        for owner, hit in zip(owners, hits):
            seen[owner] += hit[0] == owner
        per_body = grid ** 3
        return {uid: seen[uid] / per_body for uid in uids}


def _fitted_distance(camera: Camera, rel: np.ndarray) -> float:
    """The least distance from ``camera.target`` at which the points ``rel`` (relative to the
    target) are all inside the picture with :data:`MARGIN`."""
    right, up, _ = camera.basis()
    tan_v = math.tan(math.radians(camera.fov) / 2) * MARGIN
    tan_h = tan_v * camera.width / camera.height
    along = rel @ camera.direction()
    need = np.maximum(along + np.abs(rel @ right) / tan_h, along + np.abs(rel @ up) / tan_v)
    return float(max(need.max(initial=0.0), 0.3))


def fit(camera: Camera, points: np.ndarray, rounds: int = 3) -> Camera:
    """``camera`` aimed at the middle of ``points`` as the camera sees them and moved along its line
    of sight until every point is inside the picture (with :data:`MARGIN`), as close as that allows."""
    pts = np.asarray(points, dtype=float).reshape(-1, 3)
    right, up, _ = camera.basis()
    for _ in range(rounds):
        rel = pts - np.asarray(camera.target)
        camera = replace(camera, distance=_fitted_distance(camera, rel))
        depth = camera.distance - rel @ camera.direction()  # centre the points' angular extent, then fit again
        h, v = (rel @ right) / depth, (rel @ up) / depth
        shift = (h.max() + h.min()) / 2 * right + (v.max() + v.min()) / 2 * up
        camera = replace(camera, target=tuple(float(x) for x in np.asarray(camera.target) + shift * camera.distance))
    return replace(camera, distance=_fitted_distance(camera, pts - np.asarray(camera.target)))


def frame_plan(world: World, points: np.ndarray, views: Sequence, bodies: Sequence[str],
               base: Camera = Camera(), azimuths: Sequence[float] = tuple(range(0, 360, 30)),
               elevations: Sequence[float] = (25.0, 40.0, 55.0)) -> Camera:
    """The camera for pictures of a plan.

    ``points`` must all be in the picture (the arm and the moved objects over the
    plan); ``views`` are callables that put ``world`` into a moment worth seeing
    (the start, the end) and ``bodies`` the objects that should be seen then. Every
    azimuth and elevation is tried, fitted to the points; the one that shows the
    most-hidden body of any view best wins (ties: the nearer, then the first tried).
    Visibility is PyBullet's ray test, so no decision here depends on time.
    """
    lo, hi = points.min(axis=0), points.max(axis=0)
    target = tuple(float(v) for v in (lo + hi) / 2)
    uids = [world.uid(b) for b in bodies]
    best, best_key = None, None
    candidates = [fit(replace(base, target=target, azimuth=float(az), elevation=float(el)), points)
                  for el in elevations for az in azimuths]
    seen = {i: [] for i in range(len(candidates))}
    with world.saved():
        for view in views:
            view()
            for i, cam in enumerate(candidates):
                shares = cam.visible_fraction(world, uids)
                seen[i].append(min(shares.values(), default=0.0))
    for i, cam in enumerate(candidates):
        key = (round(min(seen[i], default=0.0), 6), -round(cam.distance, 6))
        if best_key is None or key > best_key:
            best, best_key = cam, key
    return best
