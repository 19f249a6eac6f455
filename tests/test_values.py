"""Names for the user's values (tamp/values.py)."""
from __future__ import annotations

import numpy as np
import pytest

from tamp.values import ObjectTable, UnhashableValue, value_key


def test_equal_values_get_one_name_and_keep_the_first_object() -> None:
    t = ObjectTable()
    a = np.array([1.0, 2.0])
    assert t.name(a) == t.name(np.array([1.0, 2.0])) == "#0"
    assert t.value("#0") is a
    assert t.name((1, 2)) == "#1" and t.name([1, 2]) == "#2"  # a tuple is not a list
    assert t.name(np.float64(3.0)) == t.name(3.0) == "#3"


def test_symbols_are_lower_cased_and_reserved_names_refused() -> None:
    t = ObjectTable()
    assert t.name("Table") == "table" and t.value("table") == "Table" and t.is_symbol("table")
    for bad in ("#0", "@1", "@12", "~cfree"):
        with pytest.raises(UnhashableValue, match="has the form of tamp's own names"):
            t.name(bad)
    # PDDLStream's domains name constants @sink and @stove: only @N and #N are tamp's
    for fine in ("@sink", "@stove", "#table", "@1a"):
        assert t.name(fine) == fine and t.value(fine) == fine and t.is_symbol(fine)
    assert not t.is_symbol(t.name(2.5))


@pytest.mark.parametrize("value, message", [
    (float("nan"), "NaN"), (np.array([0.0, np.nan]), "NaN"), ({"a": 1}, "dict"), ([[1], {}], "dict"),
])
def test_values_without_a_stable_key_are_refused(value, message) -> None:
    with pytest.raises(UnhashableValue, match=message):
        value_key(value)


def test_a_raising_hash_is_reported_as_the_values_fault() -> None:
    class Bad:
        def __hash__(self):
            raise RuntimeError("no hash")

    with pytest.raises(UnhashableValue, match="hashing it raised RuntimeError: no hash"):
        ObjectTable().name(Bad())


def test_describe_shows_short_values() -> None:
    t = ObjectTable()
    n = t.name(np.arange(100.0))
    assert t.describe(n, 20).startswith(n + "=[0 1 2") and len(t.describe(n, 20)) <= len(n) + 1 + 20
    assert t.describe("@0") == "@0"
