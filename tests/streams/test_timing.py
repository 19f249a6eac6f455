"""Timing a path with TOPP-RA: within the velocity and acceleration limits, on the planned segments,
no faster than physics allows, and checked independently."""
from __future__ import annotations

import numpy as np
import pytest

from tamp.streams import Conf, Trajectory
from tamp.streams.robot import datasheet_limits
from tamp.streams.timing import TimedPath, time_path, timing_problems

START = Conf((0.0, -0.6, 0.0, -2.4, 0.0, 1.9, 0.785))
MIDDLE = Conf((0.46, 0.17, -0.75, -2.03, 0.14, 2.15, -1.14))
END = Conf((-0.11, -0.75, 0.37, -2.83, 0.29, 2.10, 2.14))


def _on_polyline(q: np.ndarray, corners: list[np.ndarray]) -> bool:
    for a, b in zip(corners[:-1], corners[1:]):
        d = b - a
        s = float(np.clip((q - a) @ d / (d @ d), 0.0, 1.0))
        if np.abs(a + s * d - q).max() < 1e-9:
            return True
    return False


def test_a_timed_path_keeps_the_limits_and_the_planned_segments() -> None:
    limits = datasheet_limits()
    timed = time_path([START, MIDDLE, END], limits)
    assert timing_problems(timed, limits) == []
    assert timed.times[0] == 0.0 and all(b > a for a, b in zip(timed.times, timed.times[1:]))
    corners = [np.array(q.values) for q in (START, MIDDLE, END)]
    assert all(_on_polyline(np.array(w.values), corners) for w in timed.waypoints)
    assert timed.waypoints[0] == START and timed.waypoints[-1] == END
    # no faster than the slowest joint at full speed, and not absurdly slower (time-optimal)
    floor = sum(max(abs(b - a) / v for a, b, v in zip(p.values, q.values, limits.velocity))
                for p, q in ((START, MIDDLE), (MIDDLE, END)))
    assert floor < timed.duration < 3 * floor


def test_short_and_degenerate_paths_are_timed() -> None:
    limits = datasheet_limits()
    nudge = Conf(tuple(v + 0.001 for v in START.values))
    short = time_path([START, nudge], limits)
    assert 0.0 < short.duration < 0.1 and timing_problems(short, limits) == []
    assert time_path([START], limits).duration == 0.0
    assert time_path([START, START], limits).duration == 0.0


def test_the_check_catches_a_timing_that_is_too_fast() -> None:
    limits = datasheet_limits()
    timed = time_path([START, END], limits)
    rushed = TimedPath(timed.waypoints, tuple(t / 2 for t in timed.times))
    problems = timing_problems(rushed, limits)
    assert any("over its limit" in p and "rad/s " in p for p in problems)
    assert any("accelerates" in p for p in problems)
    backwards = TimedPath(timed.waypoints, tuple(reversed(timed.times)))
    assert timing_problems(backwards, limits) == ["time_from_start does not start at 0 and increase"]


def test_a_trajectory_carries_its_timing_in_its_json() -> None:
    doc = Trajectory((START, MIDDLE)).to_json()
    assert len(doc["positions"]) == len(doc["time_from_start"]) > 2
    assert doc["duration"] == pytest.approx(doc["time_from_start"][-1])
    assert doc["path"] == [list(START.values), list(MIDDLE.values)]
