"""Stream calls in a worker process, which is killed when a call runs past its limit.

A call interrupted in-process (interrupt.py) stops between two bytecodes; one blocked inside C
code, or one that defeats even an armed interruption, does not stop at all. Run in a
:class:`Worker` (a child forked from the solving process, so it has the user's functions and
their state as they were at the fork), such a call is ended by killing the child: the solve goes
on at once, and a new child is forked for the next isolated call. Generators live in the child;
those of a killed child are gone, and their instances end (a :class:`RemoteIterator` of an older
child is exhausted). Arguments and results cross by pickle: what a stream takes or yields must
pickle. Side effects of user code (counters a ``statistics()`` hook reads, say) stay in the child.

Linux and macOS (``os.fork``); the child dies with its parent (``PR_SET_PDEATHSIG`` on Linux, and
an end-of-file on its pipe everywhere).
"""
from __future__ import annotations

import ctypes
import io
import itertools
import logging
import os
import pickle
import random
import select
import signal
import struct
import sys
import time
from typing import Any, Callable, Iterator

from tamp.algorithms.interrupt import StreamTimeout
from tamp.settings import ISOLATION_MODES

log = logging.getLogger("tamp.streams")

#: seconds between two looks at the clock while a call runs (an interruption lands between them)
POLL = 0.05
_HEADER = struct.Struct("!Q")


class WorkerDied(Exception):
    """The worker process ended during a call (the user's code crashed it or called ``os._exit``)."""


class Unpicklable(Exception):
    """A call's arguments or result could not cross to or from the worker process."""


class Codec:
    """Pickling both ways, with the classes and functions of problem.py (run by ``runpy``, so not
    importable by name) sent by name: the child, a fork, has the very same ones."""

    def __init__(self, functions: dict[str, Callable[..., Any]]) -> None:
        self.by_name: dict[str, Any] = {}
        for fn in functions.values():
            namespace = getattr(getattr(fn, "__func__", fn), "__globals__", {})
            for value in namespace.values():
                if isinstance(value, type) or callable(value):
                    module = getattr(value, "__module__", None)
                    if module and module not in sys.modules:
                        self.by_name[f"{module}:{getattr(value, '__qualname__', '')}"] = value
        self.names = {id(v): k for k, v in self.by_name.items()}

    def dumps(self, value: Any) -> bytes:
        buffer = io.BytesIO()
        pickler = pickle.Pickler(buffer, protocol=pickle.HIGHEST_PROTOCOL)
        pickler.persistent_id = lambda obj: self.names.get(id(obj))  # type: ignore[method-assign]
        pickler.dump(value)
        return buffer.getvalue()

    def loads(self, data: bytes) -> Any:
        unpickler = pickle.Unpickler(io.BytesIO(data))
        unpickler.persistent_load = self.by_name.__getitem__  # type: ignore[method-assign]
        return unpickler.load()


def remote_error(name: str, message: str) -> Exception:
    """An exception in the parent standing for one the user's code raised in the worker,
    with the same class name (error messages name it)."""
    return type(name, (Exception,), {"__module__": "worker"})(message)


class Worker:
    """A forked process that runs user functions by name: ``call`` a function for a value or
    start a generator, ``next`` a generator; :meth:`close` (or a timeout) kills it."""

    def __init__(self, functions: dict[str, Callable[..., Any]]) -> None:
        self.functions = functions
        self.codec = Codec(functions)
        self.deadline = float("inf")  # of the call under way (perf_counter seconds), set by the caller
        self.forks = 0  # children forked so far: a RemoteIterator of an older one is over
        self.pid = 0
        self._to = self._from = -1

    # -- the parent's side ------------------------------------------------------------
    def function(self, name: str) -> Callable[..., Any]:
        """A stand-in for the user's function ``name`` that runs it in the worker."""
        return lambda *args, **kwargs: self.call(name, list(args), kwargs)

    def call(self, name: str, args: list[Any], kwargs: dict[str, Any]) -> Any:
        """``functions[name](*args, **kwargs)``; a generator comes back as a
        :class:`RemoteIterator`, anything else as a (pickled) value."""
        kind, value = self._request(("call", name, args, kwargs))
        if kind == "iterator":
            return RemoteIterator(self, value, self.forks)
        return value

    def next(self, key: int, generation: int) -> Any:
        if generation != self.forks or not self.pid:
            raise StopIteration
        kind, value = self._request(("next", key))
        if kind == "stop":
            raise StopIteration
        return value

    def _request(self, message: tuple[Any, ...]) -> tuple[str, Any]:
        deadline = self.deadline
        if not self.pid:
            self._fork()
        try:
            data = self.codec.dumps(message)
        except Exception as exc:
            raise Unpicklable(f"its inputs cannot be sent to the worker process ({exc})") from None
        done = False
        try:
            write_all(self._to, _HEADER.pack(len(data)) + data)
            reply = self._receive(deadline)
            done = True
        except OSError:
            self.close()
            raise WorkerDied("the worker process is gone") from None
        finally:
            if not done and self.pid:  # timed out, interrupted or died: this child is over
                self.close()
        kind, value = reply
        if kind == "raised":
            raise remote_error(*value)
        if kind == "unpicklable":
            raise Unpicklable(f"its result cannot be sent back from the worker process ({value})")
        return kind, value

    def _receive(self, deadline: float) -> tuple[str, Any]:
        header = self._read(_HEADER.size, deadline)
        return self.codec.loads(self._read(_HEADER.unpack(header)[0], deadline))

    def _read(self, size: int, deadline: float) -> bytes:
        chunks, left = [], size
        while left:
            wait = deadline - time.perf_counter()
            if wait <= 0:
                raise StreamTimeout()
            ready, _, _ = select.select([self._from], [], [], min(wait, POLL))
            if not ready:
                continue
            chunk = os.read(self._from, min(left, 1 << 20))
            if not chunk:
                status = self._reap()
                raise WorkerDied(f"the worker process ended ({status}) during the call")
            chunks.append(chunk)
            left -= len(chunk)
        return b"".join(chunks)

    def _fork(self) -> None:
        down_r, down_w = os.pipe()
        up_r, up_w = os.pipe()
        sys.stdout.flush()
        sys.stderr.flush()
        state = random.getstate()
        pid = os.fork()
        if pid == 0:  # the child: serve until the parent closes the pipe, never return into the solve
            code = 0
            try:
                random.setstate(state)  # `random` reseeds itself in a forked child: same seed, same samples
                os.close(down_w)
                os.close(up_r)
                serve(self.functions, self.codec, down_r, up_w)
            except BaseException:
                code = 1
            finally:
                os._exit(code)
        os.close(down_r)
        os.close(up_w)
        self.pid, self._to, self._from = pid, down_w, up_r
        self.forks += 1

    def _reap(self) -> str:
        pid, self.pid = self.pid, 0
        for fd in (self._to, self._from):
            try:
                os.close(fd)
            except OSError:
                pass
        try:
            _, status = os.waitpid(pid, 0)
        except ChildProcessError:
            return "already reaped"
        if os.WIFSIGNALED(status):
            return f"killed by signal {os.WTERMSIG(status)}"
        return f"exit code {os.WEXITSTATUS(status)}"

    def close(self) -> None:
        """Kill the child, if there is one (its generators end with it)."""
        if not self.pid:
            return
        try:
            os.kill(self.pid, signal.SIGKILL)
        except ProcessLookupError:
            pass
        self._reap()


class RemoteIterator:
    """A generator that lives in a worker process; each ``next`` is one call of the worker."""

    def __init__(self, worker: Worker, key: int, generation: int) -> None:
        self.worker, self.key, self.generation = worker, key, generation

    def __iter__(self) -> Iterator[Any]:
        return self

    def __next__(self) -> Any:
        return self.worker.next(self.key, self.generation)


def serve(functions: dict[str, Callable[..., Any]], codec: Codec, inbox: int, outbox: int) -> None:
    """The child's loop: read a request, run it, send back what came of it."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # Ctrl-C is the parent's to handle (it kills us)
    if sys.platform.startswith("linux"):
        ctypes.CDLL(None).prctl(1, signal.SIGKILL)  # PR_SET_PDEATHSIG: die with the parent
    iterators: dict[int, Iterator[Any]] = {}
    keys = itertools.count()
    reader = os.fdopen(inbox, "rb")
    while True:
        header = reader.read(_HEADER.size)
        if len(header) < _HEADER.size:
            return
        message = codec.loads(reader.read(_HEADER.unpack(header)[0]))
        reply = run(functions, iterators, keys, message)
        try:
            data = codec.dumps(reply)
        except Exception as exc:
            data = codec.dumps(("unpicklable", str(exc)))
        write_all(outbox, _HEADER.pack(len(data)) + data)


def write_all(fd: int, data: bytes) -> None:
    """Write all of ``data`` (a pipe may take a large message in parts)."""
    view = memoryview(data)
    while view:
        view = view[os.write(fd, view):]


def run(functions: dict[str, Callable[..., Any]], iterators: dict[int, Iterator[Any]], keys: Iterator[int],
        message: tuple[Any, ...]) -> tuple[str, Any]:
    """One request in the child: ('value', v), ('iterator', key), ('stop', None) or ('raised', ...)."""
    try:
        if message[0] == "next":
            iterator = iterators.get(message[1])
            if iterator is None:
                return "stop", None
            try:
                return "value", next(iterator)
            except StopIteration:
                del iterators[message[1]]
                return "stop", None
        _, name, args, kwargs = message
        result = functions[name](*args, **kwargs)
        if hasattr(result, "__next__"):
            key = next(keys)
            iterators[key] = result
            return "iterator", key
        return "value", result
    except BaseException as exc:  # the user's failure, whatever it is, goes back to be reported
        return "raised", (type(exc).__name__, str(exc))



class Isolation:
    """Which of a solve's user functions run in its :class:`Worker`.

    ``process``: all of them. ``auto``: those that ignored an interruption once (an in-process
    limit had to be repeated and armed); their later calls run isolated. ``none``: never."""

    def __init__(self, mode: str, functions: dict[str, Callable[..., Any]]) -> None:
        if mode not in ISOLATION_MODES:
            raise ValueError(f"unknown isolation mode '{mode}'")
        self.mode = mode
        self.functions = functions
        self.names: set[str] = set(functions) if mode == "process" else set()
        self._worker: Worker | None = None

    def isolated(self, name: str) -> bool:
        return name in self.names

    def function(self, name: str, deadline: float) -> Callable[..., Any]:
        """The stand-in that runs ``name`` in the worker, its calls ended at ``deadline``."""
        if self._worker is None:
            self._worker = Worker(self.functions)
        self._worker.deadline = deadline
        return self._worker.function(name)

    def ignored_interruption(self, name: str, times: int) -> None:
        """Note that ``name`` ignored an interruption (it had to be interrupted ``times`` times):
        under ``auto``, its later calls run in the worker."""
        if self.mode != "auto" or name in self.names:
            return
        self.names.add(name)
        log.warning("stream '%s' ignored an interruption (it had to be stopped %d times); its later calls run in "
                    "a worker process", name, times)

    def stats(self) -> dict[str, Any]:
        return {"mode": self.mode, "isolated": sorted(self.names),
                "forks": self._worker.forks if self._worker else 0}

    def close(self) -> None:
        if self._worker is not None:
            self._worker.close()
