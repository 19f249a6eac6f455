"""Guards of a ``tamp solve`` process for user code that swallows interruptions.

The solve's own limits raise an exception in the running code (SIGALRM, Ctrl-C). A stream that
catches every exception and goes on (``except BaseException: pass`` in a loop) defeats them;
these guards then end the process itself, saying which user code held it:

- :func:`hard_deadline`: past ``max_time`` x 1.1 + 1 s, a watchdog thread reports the user
  frame the solve is stuck in, emits the one JSON object if asked, and exits with the timeout code
  (through the Python API, it only logs the error: a library does not end its caller's process);
- :func:`second_interrupt_exits`: a second Ctrl-C ends the process at once (exit 130).
"""
from __future__ import annotations

import math
import os
import signal
import sys
import threading
from contextlib import contextmanager
from pathlib import Path
from types import FrameType
from typing import Callable, Iterator

from tamp.status import Status

OURS = (Path(__file__).resolve().parent, Path(__file__).resolve().parent.parent / "planners",
        Path(__file__).resolve().parent.parent / "streams")


def hard_stop(max_time: float) -> float:
    """Seconds after which a solve that ignored its budget is stopped: 10% + 1 s past it."""
    return max_time * 1.1 + 0.9  # 0.1 s left to report and exit


#: tamp's own code, as against the robot streams, which run user code and C extensions
CORE = OURS[:2]


def user_frame(frame: FrameType | None) -> str:
    """The innermost frame of user code (not tamp's, not the standard library's) as ``name at
    file:line``; 'user code' if none is found. Where the innermost frame outside the standard
    library is tamp's core (its solver, not a stream), the core is what holds the solve:
    ``tamp's own name() at file:line (a tamp bug: please report it)``. (It once named the
    ``tamp`` console script, the outermost frame, as the user code that ignored the budget,
    while the lifted validator was still checking a plan.)"""
    stdlib = Path(os.__file__).resolve().parent
    innermost = True
    while frame is not None:
        path = Path(frame.f_code.co_filename).resolve()
        if innermost and not path.is_relative_to(stdlib):
            innermost = False
            if any(path.is_relative_to(p) for p in CORE):
                return f"tamp's own {frame.f_code.co_name}() at {path}:{frame.f_lineno} (a tamp bug: please report it)"
        if not any(path.is_relative_to(p) for p in (*OURS, stdlib)):
            return f"{frame.f_code.co_name}() at {path}:{frame.f_lineno}"
        frame = frame.f_back
    return "user code"


@contextmanager
def hard_deadline(max_time: float, on_stop: Callable[[Status, str], None], *, stop_process: bool = True,
                  after: float = 0.0) -> Iterator[None]:
    """Stop the process if the block runs past :func:`hard_stop` + ``after`` (``on_stop`` reports
    first); with ``stop_process=False`` (a library cannot end its caller's process) only report."""
    if not math.isfinite(max_time):
        yield
        return
    limit = hard_stop(max_time) + after
    done = threading.Event()
    main = threading.current_thread().ident

    def watch() -> None:
        if done.wait(limit):
            return
        where = user_frame(sys._current_frames().get(main))
        if not stop_process:
            on_stop(Status.TIMEOUT, f"the solve did not stop at its time budget ({max_time:g}s): {where} "
                                    f"ignores interruptions (isolation='process' would stop it)")
            return
        on_stop(Status.TIMEOUT, f"the solve did not stop at its time budget ({max_time:g}s): {where} ignores "
                                f"interruptions; the process was stopped after {limit:.3g}s")
        os._exit(Status.TIMEOUT.exit_code)

    watcher = threading.Thread(target=watch, name="tamp-watchdog", daemon=True)
    watcher.start()
    try:
        yield
    finally:
        done.set()


@contextmanager
def second_interrupt_exits(on_stop: Callable[[Status, str], None]) -> Iterator[None]:
    """The first Ctrl-C interrupts the solve as usual; a second one ends the process at once."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    presses = [0]

    def handler(signum: int, frame: FrameType | None) -> None:
        presses[0] += 1
        if presses[0] == 1:
            raise KeyboardInterrupt
        on_stop(Status.INTERRUPTED, f"interrupted twice; {user_frame(frame)} did not stop at the first Ctrl-C")
        os._exit(Status.INTERRUPTED.exit_code)

    previous = signal.signal(signal.SIGINT, handler)
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, previous)
