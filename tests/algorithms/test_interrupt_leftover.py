"""A limit's tracer never outlives the limit: an interruption raised as the block ends may arm
the tracer without the limit counting as escalated; left armed, every later line of user code
raised the limit's error (a solve's generators, closed as the process exited, printed
``StreamTimeout`` tracebacks)."""
from __future__ import annotations

import sys
import threading

import pytest

from tamp.algorithms.interrupt import StreamTimeout, arm, time_limit


def leftover(frame) -> None:
    """What a late interruption does: arm the running thread (the block has not ignored one)."""
    arm(frame, StreamTimeout)


def test_a_tracer_armed_late_in_the_main_thread_is_removed_when_the_limit_ends() -> None:
    before = sys.gettrace(), sys.getprofile()
    with pytest.raises(StreamTimeout):
        with time_limit(100.0) as limit:
            leftover(sys._getframe())
            x = 1  # user code: the armed tracer raises here  # noqa: F841
    assert limit.fired == 0  # not escalated: no interruption of its own
    assert (sys.gettrace(), sys.getprofile()) == before
    y = [i for i in range(3)]  # user code runs on, unharmed
    assert y == [0, 1, 2]


def test_a_tracer_armed_late_off_the_main_thread_is_removed_when_the_limit_ends() -> None:
    found: list = []

    def run() -> None:
        try:
            with time_limit(100.0):
                leftover(sys._getframe())
                x = 1  # noqa: F841
        except StreamTimeout:
            found.append("raised")
        found.append(sys.gettrace())
        found.append(sum(range(4)))

    worker = threading.Thread(target=run)
    worker.start()
    worker.join(10)
    assert found == ["raised", None, 6]
