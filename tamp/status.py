"""Outcome statuses shared by every solver, and the CLI exit code for each."""
from __future__ import annotations

import enum


class Status(str, enum.Enum):
    """How a solve ended."""

    SOLVED = "solved"
    UNSOLVABLE = "unsolvable"      # proven: no plan exists (the reachable space was exhausted)
    TIMEOUT = "timeout"            # a budget ran out (time, iterations, expansions, stream calls)
    FAILED = "failed"              # no plan, but not proven impossible: a stream raised, timed out or gave wild facts
    INTERRUPTED = "interrupted"    # stopped by the user (Ctrl-C)
    ERROR = "error"                # bad input or a failure in user code

    @property
    def exit_code(self) -> int:
        """The documented process exit code of this status."""
        return EXIT_CODES[self]


#: Documented exit codes of ``tamp solve``.
EXIT_CODES = {
    Status.SOLVED: 0,
    Status.UNSOLVABLE: 1,
    Status.ERROR: 2,
    Status.TIMEOUT: 3,
    Status.FAILED: 4,
    Status.INTERRUPTED: 130,
}
EXIT_INTERNAL_ERROR = 70
