"""The batch file: one JSON record per line. Reading it back (as a dataset), resuming it, and
the summary table of ``tamp batch --summary``."""
from __future__ import annotations

import json
import math
import statistics
from pathlib import Path
from typing import Any, Iterator

from tamp.errors import TampError

RECORD_KEYS = ("problem", "seed", "status", "plan", "options")


def read_records(path: str | Path) -> Iterator[dict[str, Any]]:
    """The records of a batch file, in file order. A last line cut short (the batch was killed
    while writing it) is skipped; any other line that is not a record is an error."""
    path = Path(path)
    try:
        lines = path.read_text().split("\n")
    except FileNotFoundError:
        raise TampError(f"batch file not found: {path}") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise TampError(f"cannot read batch file {path}: {exc}") from None
    for number, line in enumerate(lines, 1):
        if not line.strip():
            continue
        try:
            record = json.loads(line)
        except json.JSONDecodeError:
            if number == len(lines):  # no newline after it: a write that was cut off
                return
            raise TampError(f"{path}:{number}: not a batch record (not JSON)",
                            expected="one JSON object per line, as tamp batch writes") from None
        if not isinstance(record, dict) or any(k not in record for k in RECORD_KEYS):
            raise TampError(f"{path}:{number}: not a batch record",
                            expected="a JSON object with " + ", ".join(RECORD_KEYS))
        yield record


def done_keys(path: Path, options: dict[str, Any]) -> set[tuple[str, int]]:
    """The (problem, seed) runs the file already holds. Runs made with other options are an
    error: a resumed batch must mean one set of options."""
    keys: set[tuple[str, int]] = set()
    if not path.exists() or path.stat().st_size == 0:
        return keys
    for record in read_records(path):
        if record["options"] != options:
            changed = sorted(k for k in set(options) | set(record["options"])
                             if options.get(k) != record["options"].get(k))
            raise TampError(f"{path} holds runs made with other options ({', '.join(changed)} differ)",
                            expected="the same options to resume it, or another --out file")
        keys.add((record["problem"] or "", int(record["seed"])))
    return keys


def cut_partial_line(path: Path) -> None:
    """Drop a last line that was cut short, so that appending starts on a line of its own."""
    if not path.exists():
        return
    data = path.read_bytes()
    if data and not data.endswith(b"\n"):
        path.write_bytes(data[:data.rfind(b"\n") + 1])


def summary(path: str | Path) -> str:
    """Per problem: runs, solved, median and p90 time of the solved runs, median stream calls and
    cost, and how the other runs ended."""
    groups: dict[str, list[dict[str, Any]]] = {}
    for record in read_records(path):
        groups.setdefault(record["problem"] or "(default)", []).append(record)
    if not groups:
        return f"{path}: no records"
    width = max(12, *(len(k) for k in groups))
    head = (f"{'problem':{width}} {'runs':>5} {'solved':>7} {'median s':>9} {'p90 s':>8} {'calls':>7} "
            f"{'cost':>8}  others")
    lines = [head, "-" * len(head)]
    for name, records in sorted(groups.items()):
        solved = [r for r in records if r["status"] == "solved"]
        times = sorted(float(r["time"]) for r in solved if r.get("time") is not None)
        calls = [r["stats"].get("stream_calls", 0) for r in solved if isinstance(r.get("stats"), dict)]
        costs = [float(r["cost"]) for r in solved if isinstance(r.get("cost"), (int, float))]
        others: dict[str, int] = {}
        for r in records:
            if r["status"] != "solved":
                others[r["status"]] = others.get(r["status"], 0) + 1
        p90 = times[min(len(times) - 1, math.ceil(0.9 * len(times)) - 1)] if times else math.nan
        lines.append(f"{name:{width}} {len(records):5d} {len(solved):7d} "
                     f"{statistics.median(times) if times else math.nan:9.3f} {p90:8.3f} "
                     f"{statistics.median(calls) if calls else math.nan:7.0f} "
                     f"{statistics.median(costs) if costs else math.nan:8.2f}  "
                     + (", ".join(f"{k} {v}" for k, v in sorted(others.items())) or "-"))
    return "\n".join(lines)
