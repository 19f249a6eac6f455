"""The one error root of tamp, and source locations.

Every error a user can provoke is a :class:`TampError`. Errors about text the
user wrote carry a :class:`SourceLocation`; :meth:`TampError.format` renders
them as ``file:line:col: message`` followed by the offending source line.
Errors about the data a problem.py gave carry a :class:`DataLocation`
(``problem.py: problem 'next': init[3]``). The CLI turns either into text and
into the JSON document's ``location`` in one place.
"""
from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class SourceLocation:
    """A position in a source text (1-based line and column)."""

    file: str
    line: int
    column: int
    source_line: str = ""

    def __str__(self) -> str:
        return f"{self.file}:{self.line}:{self.column}"

    def to_json(self) -> dict[str, str | int]:
        """The location as data, for the JSON document."""
        return {"file": self.file, "line": self.line, "column": self.column}


@dataclass(frozen=True)
class DataLocation:
    """A place in the data a problem.py gave: its file and a path into the data, such as
    ``problem 'next': init[3]`` or ``goal[2][1]``."""

    file: str
    path: str = ""

    def at(self, step: str) -> "DataLocation":
        """The location one step further in: ``init[3]`` after a colon, an index ``[1]`` glued on."""
        if not self.path:
            return DataLocation(self.file, step)
        return DataLocation(self.file, self.path + ("" if step.startswith("[") else ": ") + step)

    def __str__(self) -> str:
        return f"{self.file}: {self.path}" if self.path else self.file

    def to_json(self) -> dict[str, str]:
        """The location as data, for the JSON document."""
        return {"file": self.file, "path": self.path}


Location = SourceLocation | DataLocation


@dataclass(frozen=True)
class Diagnostic:
    """A warning about accepted input: something PDDLStream accepts that tamp reads leniently."""

    message: str
    location: Location | None = None

    def format(self) -> str:
        head = f"{self.location}: " if self.location else ""
        return f"{head}warning: {self.message}"

    def __str__(self) -> str:
        return self.format()


class TampError(Exception):
    """Root of every error raised by tamp on bad input or bad user code."""

    def __init__(
        self,
        message: str,
        location: Location | None = None,
        found: str | None = None,
        expected: str | None = None,
    ) -> None:
        super().__init__(message)
        self.message = message
        self.location = location
        self.found = found
        self.expected = expected

    def format(self) -> str:
        """The full, human-readable message: location, text found, what was expected."""
        head = f"{self.location}: " if self.location else ""
        parts = [f"{head}error: {self.message}"]
        if self.found is not None:
            parts.append(f"  found: {self.found}")
        if self.expected is not None:
            parts.append(f"  expected: {self.expected}")
        if isinstance(self.location, SourceLocation) and self.location.source_line:
            line = self.location.source_line.rstrip("\n").expandtabs(1)
            parts.append(f"  | {line}")
            parts.append("  | " + " " * (self.location.column - 1) + "^")
        return "\n".join(parts)

    def __str__(self) -> str:
        return self.format()

    @classmethod
    def at(cls, location: Location | None, message: str, **details: str | None) -> "TampError":
        """An error about the input at ``location`` (``found=``, ``expected=`` as keywords)."""
        return cls(message, location, **details)


class PDDLError(TampError):
    """A syntax or semantic error in a PDDL domain, problem or stream file."""


class MissingValueError(PDDLError):
    """A reachable action's cost term has no value (no ``(= (f ...) v)`` in :init)."""


class UnsupportedFeatureError(PDDLError):
    """A PDDL requirement or construct that tamp does not support."""


class ProblemDefinitionError(TampError):
    """An error in a problem.py definition (init, goal, streams)."""


class StreamError(TampError):
    """A user stream misbehaved: raised, wrong arity, unhashable output, ..."""


def exception_text(exc: BaseException) -> str:
    """``Type: message`` of an exception from user code; a :class:`TampError`'s own message,
    without the ``error:`` and location its formatted text starts with."""
    return f"{type(exc).__name__}: {exc.message if isinstance(exc, TampError) else exc}"
