"""Interrupting a running block of code when its time is up.

The first interruption raises the limit's error in the block (SIGALRM in the main thread, an
asynchronous exception in any other). User code that swallows it (``except BaseException:
pass`` in a loop) is interrupted again every :data:`REPEAT` seconds, now *armed*: a trace
function raises the error again on every line of code outside tamp, so that the error also
escapes the ``except`` clauses that caught it, however deeply they nest. Arming costs a
traced interpreter, so it happens only to a block that already ignored one interruption;
:attr:`Limit.escalated` says it did. A call blocked inside C code (``time.sleep`` off the main
thread, a C extension's loop) cannot be interrupted in-process at all: that is what a worker
process (isolation.py) is for.
"""
from __future__ import annotations

import ctypes
import math
import os
import signal
import sys
import threading
import time
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from types import FrameType
from typing import Any, Callable, Iterator

#: time limits longer than this (about 3 years) are no limit: setitimer cannot take them
MAX_TIMER = 1e8
#: seconds between the interruptions of a block that ignored the first one
REPEAT = 0.1

#: code that is never interrupted once armed: tamp's own and the standard library's (contextlib's
#: ``__exit__`` must run for a limit to end cleanly)
_SPARED = (str(Path(__file__).resolve().parent.parent) + os.sep, str(Path(os.__file__).resolve().parent) + os.sep)


def in_user_code(frame: FrameType | None) -> bool:
    """True if ``frame`` runs code that is neither tamp's nor the standard library's."""
    return frame is not None and not frame.f_code.co_filename.startswith(_SPARED)


class StreamTimeout(BaseException):
    """Raised inside a stream call that ran past its time limit (a BaseException, so that the
    user's own ``except Exception`` cannot swallow it)."""


class SolveTimeout(BaseException):
    """Raised wherever a solve is when its whole time budget (plus slack) has run out."""


#: what may pass through user code's error handling: the user's Ctrl-C and tamp's own limits;
#: anything else user code raises (BaseException subclasses included) is user code's failure
PASS_THROUGH = (KeyboardInterrupt, SolveTimeout, StreamTimeout)


@dataclass
class Limit:
    """What happened to one limited block: how often it was interrupted, whether it was armed."""

    fired: int = 0

    @property
    def escalated(self) -> bool:
        """True if the block ignored an interruption (it was interrupted more than once)."""
        return self.fired > 1


@contextmanager
def time_limit(seconds: float, error: type[BaseException] = StreamTimeout) -> Iterator[Limit]:
    """Interrupt the block after ``seconds`` by raising ``error`` in it, again and again (armed
    from the second time on) until it ends.

    In the main thread by SIGALRM; in any other thread by an asynchronous exception set on that
    thread from a timer. Limits nest: an inner limit (one stream call) restores the outer one (the
    whole solve) when it ends. Python code is interrupted between bytecodes; a C extension that
    holds the interpreter (one OMPL solve, say) is interrupted when it returns (in the main thread,
    a blocking call such as ``time.sleep`` is cut short by the signal; in another thread it is not).
    """
    limit = Limit()
    seconds = min(seconds, MAX_TIMER) if math.isfinite(seconds) else seconds  # setitimer overflows beyond
    if not math.isfinite(seconds) or seconds >= MAX_TIMER:
        yield limit
        return
    if threading.current_thread() is not threading.main_thread() or not hasattr(signal, "setitimer"):
        with thread_limit(seconds, error, limit):
            yield limit
        return

    over = [False]  # the block has ended: a signal still pending is dropped (see below)

    def expire(signum: int, frame: FrameType | None) -> None:
        if over[0]:
            return
        limit.fired += 1
        if limit.fired == 1:
            raise error()
        arm(frame, error)
        if in_user_code(frame):  # elsewhere (leaving the block, say) the tracer raises at the next user line
            raise error()

    began = time.perf_counter()
    tracing = sys.gettrace(), sys.getprofile()
    previous = signal.signal(signal.SIGALRM, expire)
    outer, outer_repeat = signal.setitimer(signal.ITIMER_REAL, max(seconds, 1e-3), REPEAT)
    try:
        yield limit
    finally:
        # a SIGALRM that came as the block ended is handled at the next check for signals, which
        # signal.signal itself makes before it swaps the handler: raising there skipped the rest
        # of this cleanup, left this handler installed and the solve's own timer off, and a later
        # interruption armed the tracer for good (a relay solve at its deadline on a loaded
        # machine then raised StreamTimeout in numpy code that tamp called: "a tamp bug")
        over[0] = True
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, previous)
        # only now, with our handler gone: a SIGALRM delivered just before the timer stopped runs
        # its handler at a later bytecode, which may arm the tracer after an earlier check (a
        # roadmap-like solve at its deadline once raised StreamTimeout in tamp's own code)
        if limit.escalated or armed_since(tracing):
            disarm(tracing)
        if outer > 0:  # give the enclosing limit back what is left of it
            signal.setitimer(signal.ITIMER_REAL, max(outer - (time.perf_counter() - began), 1e-3), outer_repeat)


@contextmanager
def thread_limit(seconds: float, error: type[BaseException], limit: Limit) -> Iterator[None]:
    """``time_limit`` off the main thread: a timer sets ``error`` as the thread's pending
    asynchronous exception, then an armed one (see :func:`armed_error`) every :data:`REPEAT`
    seconds; leaving the block first cancels it (and clears one not yet raised)."""
    target = ctypes.c_ulong(threading.get_ident())
    guard = threading.Lock()
    active = [True]
    stop = threading.Event()
    tracing = sys.gettrace(), sys.getprofile()

    def expire() -> None:
        wait = max(seconds, 1e-3)
        while not stop.wait(wait):
            with guard:
                if not active[0]:
                    return
                if limit.fired and not in_user_code(sys._current_frames().get(target.value)):
                    wait = REPEAT  # leaving the block, or in the standard library: try again soon
                    continue
                limit.fired += 1
                raised = error if limit.fired == 1 else armed_error(error)
                ctypes.pythonapi.PyThreadState_SetAsyncExc(target, ctypes.py_object(raised))
            wait = REPEAT

    timer = threading.Thread(target=expire, name="tamp-time-limit", daemon=True)
    timer.start()
    try:
        yield
    finally:
        with guard:
            active[0] = False
            if limit.fired:  # ours was set but may not be raised yet: clear it (an outer limit's is kept)
                ctypes.pythonapi.PyThreadState_SetAsyncExc(target, None)
        stop.set()
        if limit.escalated or armed_since(tracing):
            disarm(tracing)


def armed_error(error: type[BaseException]) -> type[BaseException]:
    """A subclass of ``error`` that arms the thread it is raised in when it is created there
    (an asynchronous exception is created in its target thread, when a handler catches it)."""

    def __init__(self: BaseException, *args: Any) -> None:
        error.__init__(self, *args)
        arm(sys._getframe(1), error)

    return type(error.__name__, (error,), {"__init__": __init__, "__module__": error.__module__})


def arm(frame: FrameType | None, error: type[BaseException]) -> None:
    """Trace the running thread so that every line of code outside tamp raises ``error``.

    A trace function that raises is removed by Python, so a profile function (called at every
    call, C calls included) puts it back each time."""

    def tracer(frame: FrameType, event: str, arg: Any) -> Callable[..., Any] | None:
        if event == "line" and in_user_code(frame):
            raise error()
        return tracer

    def profiler(frame: FrameType, event: str, arg: Any) -> None:
        if sys.gettrace() is None:
            sys.settrace(tracer)
            set_frames(frame, tracer)

    sys.settrace(tracer)
    sys.setprofile(profiler)
    set_frames(frame, tracer)


def armed_since(tracing: tuple[Any, Any]) -> bool:
    """Whether :func:`arm`'s tracer runs now but did not when ``tracing`` (the trace and
    profile functions then) was taken: an interruption raised late, as the block ended, armed it
    (the limit may not count as escalated). Left so, it would raise in user code after the limit
    (a generator closed as the process exits printed its traceback)."""
    return _is_tracer(sys.gettrace()) and not _is_tracer(tracing[0])


def _is_tracer(fn: Any) -> bool:
    return getattr(fn, "__qualname__", "") == "arm.<locals>.tracer" and getattr(fn, "__module__", "") == __name__


def set_frames(frame: FrameType | None, tracer: Callable[..., Any] | None) -> None:
    while frame is not None:
        frame.f_trace = tracer
        frame = frame.f_back


def disarm(tracing: tuple[Any, Any]) -> None:
    """Stop :func:`arm`'s tracing (the profile function first: it would put the tracer back)
    and give back the trace and profile functions that ran before (a debugger's, coverage's)."""
    sys.setprofile(None)
    sys.settrace(None)
    set_frames(sys._getframe(1), None)
    trace, profile = tracing
    if trace is not None:
        sys.settrace(trace)
    if profile is not None:
        sys.setprofile(profile)


@contextmanager
def ctrl_c_escalates() -> Iterator[None]:
    """Ctrl-C raises KeyboardInterrupt as usual; a further Ctrl-C, if the block did not stop,
    also arms (see :func:`arm`), so that user code that swallowed the first cannot go on.

    Main thread only, and only over Python's default handler (``tamp solve`` has its own: a
    second Ctrl-C ends the process)."""
    if (threading.current_thread() is not threading.main_thread()
            or signal.getsignal(signal.SIGINT) is not signal.default_int_handler):
        yield
        return
    presses = [0]
    tracing = sys.gettrace(), sys.getprofile()

    def handler(signum: int, frame: FrameType | None) -> None:
        presses[0] += 1
        if presses[0] > 1:
            arm(frame, KeyboardInterrupt)
        raise KeyboardInterrupt

    previous = signal.signal(signal.SIGINT, handler)
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, previous)
        if presses[0] > 1:
            disarm(tracing)
