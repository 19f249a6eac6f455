"""Failures that instances of one stream share through an input.

An IK stream that fails for grasp ``g`` at one new pose after another says
something about ``g`` (it cannot reach that region), not about each pose. A
sampler's instance whose first call fails, before any output, blames each of
its sampled inputs (objects made by streams; initial objects cannot be replaced,
so blaming them would only slow down every other choice). Instances of the
same stream not called yet on a blamed input then look one level deeper per
failure in the optimistic closure, so the planner turns to other values of
that input (another grasp) rather than asking for the same failing one with
yet another sample of the rest. A fluent stream's failure says something about
the state it was called in, and is left to its own backoff (``fluent_backoff``).
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable


@dataclass
class InputBlame:
    """``counts[stream][(input position, object)]``: instances of the stream that failed before
    any output, with that object at that input."""

    counts: dict[str, dict[tuple[int, str], int]] = field(default_factory=dict)

    def record(self, stream: str, inputs: tuple[str, ...], sampled: Callable[[str], bool]) -> None:
        """An instance of ``stream`` on ``inputs`` failed before giving any output."""
        for i, name in enumerate(inputs):
            if sampled(name):
                group = self.counts.setdefault(stream, {})
                group[(i, name)] = group.get((i, name), 0) + 1

    def backoff(self, stream: str, inputs: tuple[str, ...]) -> int:
        """The levels a new instance of ``stream`` on ``inputs`` is deferred by: the failures of
        the most blamed of its inputs."""
        return worst(self.counts.get(stream), inputs)


def worst(group: dict[tuple[int, str], int] | None, inputs: tuple[str, ...]) -> int:
    """The most failures of one of ``inputs`` in one stream's ``group`` of counts (0 if none):
    :meth:`InputBlame.backoff`, for a caller that looks the stream's group up once (the
    optimistic closure)."""
    if not group:
        return 0
    return max([group.get((i, name), 0) for i, name in enumerate(inputs)], default=0)
