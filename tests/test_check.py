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


ROOMS = ROOT / "tests" / "corpus" / "rooms"


def _rooms_with_extra_init(tmp_path: Path, extra: str) -> Path:
    folder = tmp_path / "rooms"
    shutil.copytree(ROOMS, folder)
    text = (folder / "problem.py").read_text()
    marker = 'init += [("Target", parcel, room) for parcel, room in targets.items()]'
    assert marker in text
    (folder / "problem.py").write_text(text.replace(marker, marker + f" + [{extra}]"))
    return folder


def test_an_init_symbol_of_the_wrong_type_is_an_error_naming_the_problem(tmp_path) -> None:
    folder = _rooms_with_extra_init(tmp_path, '("Target", "hall", "box")')
    report = check_files(roles(folder))
    assert not report.ok
    messages = sorted(e.format() for e in report.errors)
    assert all(e.location.to_json()["path"].endswith("init[8]") or e.location.to_json()["path"].endswith("init[11]")
               for e in report.errors)  # where, as data
    # both problems of the file are checked, and each message says which one
    assert any("problem 'next': init[" in m for m in messages) and any("problem 'across': init[" in m for m in messages)
    assert all("'hall' is a room, but argument 1 of 'Target' is a parcel" in m for m in messages)


def test_an_undeclared_init_symbol_is_a_warning_with_the_nearest_object_of_its_type(tmp_path) -> None:
    folder = _rooms_with_extra_init(tmp_path, '("Target", "box", "hallway")')
    report = check_files(roles(folder))
    assert report.ok
    warnings = [w.format() for w in report.warnings]
    assert any("'hallway' (argument 2 of 'Target', a room) is not a declared object; did you mean 'hall'?" in w
               for w in warnings), warnings


def test_an_undeclared_init_predicate_and_a_wrong_arity_are_reported(tmp_path) -> None:
    folder = _rooms_with_extra_init(tmp_path, '("Tagret", "box", "hall")')
    report = check_files(roles(folder))
    assert any("predicate 'Tagret' is not declared in the domain" in w.message and "did you mean 'target'" in w.message
               for w in report.warnings)
    folder = _rooms_with_extra_init(tmp_path / "b", '("Target", "box")')
    report = check_files(roles(folder))
    assert any("'Target' takes 2 argument(s), got 1" in e.message for e in report.errors)
