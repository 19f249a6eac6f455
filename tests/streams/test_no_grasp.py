"""An object no grasp fits is said so, once, with its size (a solve that must move it is then
proven unsolvable: tests/algorithms/test_relaxed_proof.py)."""
from __future__ import annotations

import logging

from tamp.streams import Conf, Panda, PickPlaceStreams, Pose, World

READY = Conf((0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785))


def test_a_box_wider_than_the_hand_opens_and_too_flat_to_hold_from_the_side_is_named(caplog) -> None:
    world = World()
    try:
        world.add_box("counter", (1.0, 1.0, 0.05), Pose.of((0.6, 0.0, -0.025)), movable=False)
        world.add_box("tile", (0.12, 0.12, 0.02), Pose.of((0.5, 0.0, 0.011)))
        world.add_box("cube", (0.05, 0.05, 0.05), Pose.of((0.5, 0.2, 0.026)))
        streams = PickPlaceStreams(world, Panda(world), seed=0, start=READY)
        with caplog.at_level(logging.WARNING, logger="tamp.streams"):
            assert list(streams.sample_grasp("tile")) == []
            assert len(list(streams.sample_grasp("cube"))) >= 4
        warnings = [r.getMessage() for r in caplog.records if r.levelno == logging.WARNING]
        assert warnings == ["no grasp of 'tile' (12.0 x 12.0 x 2.0 cm, top or side grasps) fits the Panda's "
                            "hand: the hand opens 80 mm"]
    finally:
        world.close()
