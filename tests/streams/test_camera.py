"""The camera: its projection agrees with PyBullet's pictures, fitting keeps points in view, and the
framing finds the side from which a hidden object is seen."""
from __future__ import annotations

import numpy as np
import pytest

from tamp.streams import Pose, World
from tamp.streams.camera import MARGIN, Camera, fit, frame_plan

RED, BLUE = (0.9, 0.1, 0.1, 1.0), (0.1, 0.2, 0.9, 1.0)


@pytest.fixture()
def world():
    w = World()
    w.add_box("floor", (2.0, 2.0, 0.02), Pose.of((0.0, 0.0, -0.01)), (0.8, 0.8, 0.8, 1.0), movable=False)
    yield w
    w.close()


def test_projection_matches_pybullets_picture(world) -> None:
    world.add_box("red", (0.1, 0.1, 0.1), Pose.of((0.3, 0.2, 0.05)), RED)
    world.add_box("blue", (0.1, 0.1, 0.1), Pose.of((-0.3, -0.25, 0.05)), BLUE)
    camera = Camera(target=(0.0, 0.0, 0.0), distance=1.5, azimuth=20.0, elevation=40.0)
    picture = np.asarray(camera.image(world)).astype(int)
    for name, color in (("red", RED), ("blue", BLUE)):
        (col, row), = camera.project([world.pose(name).position])
        pixel = picture[int(round(row)), int(round(col))]
        expected = np.array(color[:3])
        cosine = pixel @ expected / (np.linalg.norm(pixel) * np.linalg.norm(expected))
        assert cosine > 0.97, (name, pixel)  # the body's hue (the shading darkens it)


def test_fit_puts_every_point_inside_the_picture_and_centres_them() -> None:
    rng = np.random.default_rng(0)
    points = rng.uniform([-0.4, -0.8, 0.0], [0.9, 0.5, 1.1], size=(200, 3))
    for azimuth in (0.0, 75.0, 200.0):
        camera = fit(Camera(azimuth=azimuth, elevation=30.0), points)
        pixels = camera.project(points)
        assert pixels[:, 0].min() >= 0 and pixels[:, 0].max() <= camera.width
        assert pixels[:, 1].min() >= 0 and pixels[:, 1].max() <= camera.height
        # tight: the points reach the margin on one axis, and are centred on both
        half = np.array([camera.width, camera.height]) / 2
        reach = np.abs(pixels - half).max(axis=0) / half
        assert reach.max() == pytest.approx(MARGIN, abs=0.03)
        middle = (pixels.min(axis=0) + pixels.max(axis=0)) / 2
        assert np.abs(middle - half).max() < 0.05 * half.max()


def test_framing_looks_from_the_side_where_the_hidden_object_is_seen(world) -> None:
    world.add_box("wall", (0.04, 1.0, 0.6), Pose.of((0.6, 0.0, 0.3)), movable=False)
    world.add_box("bottle", (0.06, 0.06, 0.2), Pose.of((0.55, 0.0, 0.1)), (0.95, 0.8, 0.1, 1.0))
    world.add_box("box", (0.06, 0.3, 0.3), Pose.of((0.45, 0.0, 0.15)), RED)  # hides the bottle from the front
    points = np.array([[0.0, -0.3, 0.0], [0.7, 0.3, 0.5]])
    front = fit(Camera(azimuth=180.0, elevation=10.0), points)
    bottle = world.uid("bottle")
    assert front.visible_fraction(world, [bottle])[bottle] < 0.2
    chosen = frame_plan(world, points, [lambda: None], ["bottle"])
    assert chosen.visible_fraction(world, [bottle])[bottle] > 0.5
    assert frame_plan(world, points, [lambda: None], ["bottle"]) == chosen  # no time, no randomness
