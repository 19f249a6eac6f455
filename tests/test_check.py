"""`tamp check`'s engine (tamp/check.py): every error of every file, warnings apart."""
from __future__ import annotations

import shutil
from pathlib import Path

from tamp.check import check_files

ROOT = Path(__file__).resolve().parents[1]
BLOCKS2D = ROOT / "domains" / "blocks2d"


def roles(folder: Path) -> dict[str, Path]:
    return {"domain": folder / "domain.pddl", "stream": folder / "stream.pddl", "python": folder / "problem.py"}


def test_a_good_domain_has_no_errors_and_a_summary_per_file() -> None:
    report = check_files(roles(BLOCKS2D))
    assert report.ok and not report.errors
    text = "\n".join(report.summary)
    assert "domain.pddl" in text and "stream.pddl" in text


def test_errors_in_two_sections_are_both_reported_with_locations(tmp_path) -> None:
    folder = tmp_path / "b"
    shutil.copytree(BLOCKS2D, folder)
    d = (folder / "domain.pddl").read_text()
    d = d.replace("(AtConf ?q2) (not (AtConf ?q1))", "(AtConf ?q2) (not (AtConf ?q9))", 1)
    cut = d.index("(:action")  # the second error in a later action, not in :predicates
    d = d[:cut] + d[cut:].replace("(HandEmpty)", "(HandEmpty extra)")
    (folder / "domain.pddl").write_text(d)
    report = check_files(roles(folder))
    assert not report.ok and len(report.errors) >= 2
    lines = sorted({e.location.line for e in report.errors if e.location})
    assert len(lines) >= 2  # not just the first error
    messages = " | ".join(e.message for e in report.errors)
    assert "unknown variable '?q9'" in messages and "undeclared object or constant 'extra'" in messages


def test_a_lone_domain_is_checked(tmp_path) -> None:
    report = check_files({"domain": BLOCKS2D / "domain.pddl"})
    assert report.ok
