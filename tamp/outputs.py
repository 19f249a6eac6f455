"""What a stream's callable may give besides plain output tuples.

:class:`WildOutput` is PDDLStream's wild output: facts the stream knows beyond its
``:certified`` ones (the waypoints of a long push, the roadmap edges a connection found). They
become known facts of the solve like the problem's initial ones, over new values as well.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any


@dataclass(frozen=True)
class WildOutput:
    """One result of a stream's callable with facts beyond its ``:certified`` ones.

    ``values``: for a stream with outputs, one output tuple (a value per output), or ``None``
    for no output this time (the facts alone); for a test, its answer (``True``/``False``;
    ``None`` is false). ``facts``: fact tuples such as ``("Push", p1, q1, p2, q2)``, over the
    domain's static predicates (none that an action changes, no derived one), with any values:
    they hold from then on, for every later search, as initial facts do. A stream yields one
    ``WildOutput`` per output, as it yields plain tuples::

        def push_target(p1, p2):
            poses = cells_between(p1, p2)
            if len(poses) == 2:
                yield (conf(p1), conf(p2))
            else:  # a long push: its one-cell steps, for the search to chain
                yield WildOutput(facts=[("Push", a, conf(a), b, conf(b)) for a, b in zip(poses, poses[1:])])

    Not for a fluent stream (``:fluents``: its facts hold in one state only) nor a ``:function``.
    """

    values: Any = None
    facts: Any = ()
