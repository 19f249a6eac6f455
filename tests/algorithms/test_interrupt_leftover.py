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


def test_a_signal_pending_as_the_limit_ends_leaves_the_cleanup_whole(monkeypatch) -> None:
    """``signal.signal`` runs pending signal handlers before it swaps the handler: a SIGALRM that
    came as the block ended ran the limit's handler there, which raised, and the cleanup stopped
    half done (this limit's handler left installed, the enclosing limit's timer off)."""
    import signal as real_signal

    from tamp.algorithms import interrupt

    calls = [0]
    swap = real_signal.signal

    def signal_with_one_pending(signum, handler):  # the second call restores the previous handler
        calls[0] += 1
        if calls[0] == 2:
            current = real_signal.getsignal(signum)
            current(signum, sys._getframe())  # the pending SIGALRM, handled first
        return swap(signum, handler)

    monkeypatch.setattr(interrupt.signal, "signal", signal_with_one_pending)
    before = real_signal.getsignal(real_signal.SIGALRM)
    with time_limit(100.0) as limit:
        x = 1  # noqa: F841
    assert real_signal.getsignal(real_signal.SIGALRM) is before
    assert limit.fired == 0
    assert not interrupt.armed_since((None, None))  # no tracer left behind
