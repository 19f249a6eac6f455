"""Python values as PDDL objects.

Strings are symbols: their PDDL name is the lower-cased string. Every other
value (numbers, tuples, numpy arrays, user objects) is a continuous value,
compared by value: numpy arrays by dtype, shape and contents, tuples and
lists element by element. Each distinct value gets a name ``#<n>`` (``#`` cannot
start a PDDL name in a file, so it never clashes with a symbol); the table
maps names back to the user's own objects, so plans carry them unchanged.
"""
from __future__ import annotations

import math
import re
from typing import Any, Hashable

try:  # numpy is a dependency, but keep the value table usable without it
    import numpy as np
except ImportError:  # pragma: no cover
    np = None  # type: ignore[assignment]


class UnhashableValue(TypeError):
    """A value that cannot be compared by value (no hash, or NaN)."""


def value_key(value: Any) -> Hashable:
    """A hashable key equal for equal values. Raises :class:`UnhashableValue`."""
    if isinstance(value, str):
        return ("sym", value.lower())
    if isinstance(value, bool) or value is None:
        return ("const", value)
    if isinstance(value, float):
        if math.isnan(value):
            raise UnhashableValue("NaN is not a usable value (it is not equal to itself)")
        return ("num", value)
    if isinstance(value, int):
        return ("num", value)
    if np is not None and isinstance(value, np.ndarray):
        if value.dtype.kind in "fc" and np.isnan(value).any():
            raise UnhashableValue("array contains NaN")
        if value.dtype == object:
            return ("nd-obj", value.shape, tuple(value_key(v) for v in value.ravel()))
        return ("nd", value.dtype.str, value.shape, value.tobytes())
    if np is not None and isinstance(value, np.generic):
        return value_key(value.item())
    if isinstance(value, (tuple, list)):
        return (type(value).__name__, tuple(value_key(v) for v in value))
    if isinstance(value, (set, frozenset)):
        return ("set", frozenset(value_key(v) for v in value))
    if isinstance(value, dict):
        raise UnhashableValue("a dict is not a usable value (use a tuple or a frozen dataclass)")
    try:
        hash(value)
    except TypeError:
        raise UnhashableValue(f"a {type(value).__name__} is not hashable") from None
    return ("obj", type(value).__qualname__, value)


#: tamp's internal names, which no symbol may take: sampled values ``#N``, stand-ins ``@N``,
#: false test answers ``~P``; other symbols starting with ``@`` or ``#`` are the user's (PDDLStream's
#: domains name constants ``@sink``, ``@stove``)
RESERVED = re.compile(r"[#@]\d+\Z|~")


class ObjectTable:
    """Names for values, and values for names. One table per problem: no global state."""

    def __init__(self) -> None:
        self._names: dict[Hashable, str] = {}
        self._values: dict[str, Any] = {}
        self._count = 0

    def name(self, value: Any) -> str:
        """The PDDL name of ``value`` (created on first use)."""
        try:
            key = value_key(value)
            found = self._names.get(key)
        except UnhashableValue:
            raise
        except Exception as exc:  # the user's __hash__ or __eq__ raised
            raise UnhashableValue(f"hashing it raised {type(exc).__name__}: {exc}") from None
        if found is not None:
            return found
        if isinstance(value, str):
            if RESERVED.match(value):
                raise UnhashableValue(f"the symbol {value!r} has the form of tamp's own names (sampled values #N, "
                                      "stand-ins @N, false test answers ~P)")
            name = value.lower()
        else:
            name = f"#{self._count}"
            self._count += 1
        self._names[key] = name
        self._values[name] = value
        return name

    def value(self, name: str) -> Any:
        """The user's object for ``name`` (a symbol's original string)."""
        return self._values[name]

    def describe(self, name: str, width: int = 40) -> str:
        """``name`` with a short text of its value (``#3=[1.5 0]``), for messages; other names
        (stand-ins) as they are."""
        if name not in self._values or self.is_symbol(name):
            return name
        from tamp.solution import format_value

        text = format_value(self._values[name])
        return f"{name}={text if len(text) <= width else text[:width - 3] + '...'}"

    def is_symbol(self, name: str) -> bool:
        return not (name.startswith("#") and name[1:].isdigit())

    def __contains__(self, name: str) -> bool:
        return name in self._values

    def __len__(self) -> int:
        return len(self._values)

    def names(self) -> list[str]:
        return list(self._values)
