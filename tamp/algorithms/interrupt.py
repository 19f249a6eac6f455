"""Interrupting a running block of code when its time is up (SIGALRM, main thread only)."""
from __future__ import annotations

import math
import signal
import threading
import time
from contextlib import contextmanager
from typing import Any, Iterator

#: time limits longer than this (about 3 years) are no limit: setitimer cannot take them
MAX_TIMER = 1e8


class StreamTimeout(BaseException):
    """Raised inside a stream call that ran past its time limit (a BaseException, so that the
    user's own ``except Exception`` cannot swallow it)."""


class SolveTimeout(BaseException):
    """Raised wherever a solve is when its whole time budget (plus slack) has run out."""


@contextmanager
def time_limit(seconds: float, error: type[BaseException] = StreamTimeout) -> Iterator[None]:
    """Interrupt the block after ``seconds`` by raising ``error`` (SIGALRM; main thread only).

    Limits nest: an inner limit (one stream call) restores the outer one (the whole solve) when
    it ends. Python code is interrupted between bytecodes; a C extension that holds the
    interpreter (one OMPL solve, say) is interrupted when it returns.
    """
    seconds = min(seconds, MAX_TIMER) if math.isfinite(seconds) else seconds  # setitimer overflows beyond
    usable = (math.isfinite(seconds) and seconds < MAX_TIMER and hasattr(signal, "setitimer")
              and threading.current_thread() is threading.main_thread())
    if not usable:
        yield
        return

    def expire(signum: int, frame: Any) -> None:
        raise error()

    began = time.perf_counter()
    previous = signal.signal(signal.SIGALRM, expire)
    outer, _ = signal.setitimer(signal.ITIMER_REAL, max(seconds, 1e-3))
    try:
        yield
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, previous)
        if outer > 0:  # give the enclosing limit back what is left of it
            signal.setitimer(signal.ITIMER_REAL, max(outer - (time.perf_counter() - began), 1e-3))
