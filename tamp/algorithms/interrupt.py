"""Interrupting a running block of code when its time is up (SIGALRM, main thread only)."""
from __future__ import annotations

import ctypes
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


#: what may pass through user code's error handling: the user's Ctrl-C and tamp's own limits;
#: anything else user code raises (BaseException subclasses included) is user code's failure
PASS_THROUGH = (KeyboardInterrupt, SolveTimeout, StreamTimeout)


@contextmanager
def time_limit(seconds: float, error: type[BaseException] = StreamTimeout) -> Iterator[None]:
    """Interrupt the block after ``seconds`` by raising ``error`` in it.

    In the main thread by SIGALRM; in any other thread by an asynchronous exception set on that
    thread from a timer. Limits nest: an inner limit (one stream call) restores the outer one (the
    whole solve) when it ends. Python code is interrupted between bytecodes; a C extension that
    holds the interpreter (one OMPL solve, say) is interrupted when it returns (in the main thread,
    a blocking call such as ``time.sleep`` is cut short by the signal; in another thread it is not).
    """
    seconds = min(seconds, MAX_TIMER) if math.isfinite(seconds) else seconds  # setitimer overflows beyond
    if not math.isfinite(seconds) or seconds >= MAX_TIMER:
        yield
        return
    if threading.current_thread() is not threading.main_thread() or not hasattr(signal, "setitimer"):
        with thread_limit(seconds, error):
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


@contextmanager
def thread_limit(seconds: float, error: type[BaseException]) -> Iterator[None]:
    """``time_limit`` off the main thread: a timer sets ``error`` as the thread's pending
    asynchronous exception; leaving the block first cancels it (and clears one not yet raised)."""
    target = ctypes.c_ulong(threading.get_ident())
    guard = threading.Lock()
    active, fired = [True], [False]

    def expire() -> None:
        with guard:
            if active[0]:
                fired[0] = True
                ctypes.pythonapi.PyThreadState_SetAsyncExc(target, ctypes.py_object(error))

    timer = threading.Timer(max(seconds, 1e-3), expire)
    timer.daemon = True
    timer.start()
    try:
        yield
    finally:
        with guard:
            active[0] = False
            if fired[0]:  # ours was set but may not be raised yet: clear it (an outer limit's is kept)
                ctypes.pythonapi.PyThreadState_SetAsyncExc(target, None)
        timer.cancel()
