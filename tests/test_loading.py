"""Loading a problem.py (tamp/loading.py): seeds, names, its own errors at its own lines."""
from __future__ import annotations

import os
from pathlib import Path

import pytest

from tamp import TampError, load
from tamp.loading import list_problems

ROOT = Path(__file__).resolve().parents[1]
BLOCKS2D = ROOT / "domains" / "blocks2d"


def test_every_named_problem_loads_with_its_goal() -> None:
    names = [n for n, _ in list_problems(BLOCKS2D / "problem.py") if n]
    assert names == ["one", "blocked", "tight", "clear"]
    for name in names:
        problem = load(BLOCKS2D, name=name, seed=1)
        assert problem.name.endswith(name) and problem.goal and problem.init


def test_an_unknown_name_suggests_the_near_one() -> None:
    with pytest.raises(TampError, match="did you mean 'blocked'"):
        load(BLOCKS2D, name="blocekd")


def test_the_seed_is_set_before_problem_py_runs(tmp_path) -> None:
    folder = tmp_path / "rand"
    folder.mkdir()
    for f in ("domain.pddl", "stream.pddl"):
        (folder / f).write_text((BLOCKS2D / f).read_text())
    log = tmp_path / "draws.txt"
    (folder / "problem.py").write_text((BLOCKS2D / "problem.py").read_text()
                                       + f"\nimport random\nwith open({str(log)!r}, 'a') as f:\n"
                                       "    f.write(repr(random.random()) + '\\n')\n")
    for seed in (5, 5, 6):
        load(folder, name="one", seed=seed)
    draws = log.read_text().split()
    assert len(draws) == 3 and draws[0] == draws[1] != draws[2]


def test_errors_in_problem_py_point_at_its_line(tmp_path) -> None:
    folder = tmp_path / "bad"
    folder.mkdir()
    for f in ("domain.pddl", "stream.pddl"):
        (folder / f).write_text((BLOCKS2D / f).read_text())
    (folder / "problem.py").write_text("x = 1\n\ny = {}['missing']\n")
    with pytest.raises(TampError) as info:
        load(folder)
    err = info.value
    assert err.location is not None and err.location.line == 3 and err.location.file.endswith("problem.py")
    assert "loading the problem raised KeyError: 'missing'" in err.format()
    (folder / "problem.py").write_text("def f(:\n")
    with pytest.raises(TampError) as info:
        load(folder)
    assert info.value.location is not None and info.value.location.line == 1
    assert "syntax error" in info.value.message


def test_an_error_building_a_named_problem_points_at_the_line_that_raised_it(tmp_path) -> None:
    """A build function that raises (here a TampError, as tamp's own libraries raise on bad
    input): the error is at problem.py's line inside the function, with the error's own message
    once (not its formatted ``error:`` text inside another)."""
    folder = tmp_path / "bad"
    folder.mkdir()
    for f in ("domain.pddl", "stream.pddl"):
        (folder / f).write_text((BLOCKS2D / f).read_text())
    (folder / "problem.py").write_text("from tamp import TampError\n\ndef build():\n    x = 1\n"
                                       "    raise TampError('the start conf is outside the limits')\n\n"
                                       "problems = {'one': build}\n")
    with pytest.raises(TampError) as info:
        load(folder, name="one")
    err = info.value
    assert err.location is not None and err.location.line == 5 and err.location.file.endswith("problem.py")
    assert err.message == "building problem 'one' raised TampError: the start conf is outside the limits"
    assert err.format().count("error:") == 1


def test_a_problem_py_imports_a_helper_module_from_its_own_folder(tmp_path) -> None:
    import sys

    import tamp

    for name, value in (("a", 1), ("b", 2)):  # two domains, each with its own helpers.py
        folder = tmp_path / name
        folder.mkdir()
        for f in ("domain.pddl", "stream.pddl", "problem.py"):
            (folder / f).write_text((BLOCKS2D / f).read_text())
        (folder / "helpers.py").write_text(f"VALUE = {value}\n")
        text = (folder / "problem.py").read_text()
        seen = tmp_path / "seen.txt"
        (folder / "problem.py").write_text(f"import helpers\nopen({str(seen)!r}, 'a').write(str(helpers.VALUE))\n" + text)
    loaded = [tamp.load(tmp_path / n, name="one") for n in ("a", "b")]
    assert all(p.name == "one" for p in loaded)
    assert (tmp_path / "seen.txt").read_text() == "12"
    assert "helpers" not in sys.modules  # each problem.py saw its own helpers.py, none lingers
    assert str(tmp_path / "a") not in sys.path


def test_a_problem_py_builds_on_another_one_imported_by_a_path_relative_to_itself(tmp_path) -> None:
    import tamp

    base = tmp_path / "base"
    base.mkdir()
    (base / "shapes.py").write_text("SIDE = 0.05\n")
    (base / "problem.py").write_text("import shapes\n\ndef build(n):\n    return {'side': shapes.SIDE, 'n': n}\n")
    mine = tmp_path / "mine"
    mine.mkdir()
    module = tamp.import_problem("../base/problem.py", mine / "problem.py")
    assert module.build(3) == {"side": 0.05, "n": 3}  # its own helper module was importable while it ran
    with pytest.raises(TampError, match="cannot import ../base/nothing.py: no such file"):
        tamp.import_problem("../base/nothing.py", mine / "problem.py")


def test_an_imported_file_may_define_dataclasses(tmp_path) -> None:
    """A helper with frozen dataclasses and postponed annotations, imported by path (the
    dataclass machinery looks the module up in sys.modules: it failed with an AttributeError)."""
    import tamp

    (tmp_path / "world.py").write_text(
        "from __future__ import annotations\nfrom dataclasses import dataclass, field\n\n"
        "@dataclass(frozen=True)\nclass Scene:\n    size: float\n    names: tuple[str, ...] = field(default=())\n")
    world = tamp.import_problem("world.py", tmp_path / "problem.py")
    assert world.Scene(2.0).size == 2.0 and world.Scene(1.0, ("a",)).names == ("a",)


def test_a_problem_py_may_name_the_domain_files_it_is_written_for(tmp_path) -> None:
    """``DOMAIN_PDDL`` / ``STREAM_PDDL`` in a problem.py with no domain.pddl beside it: tamp load,
    ``tamp solve FOLDER`` (its file roles) and ``tamp bench FOLDER`` use them, read without
    running the file; with neither, the missing domain.pddl is the error."""
    from tamp.cli import resolve_files
    from tamp.loading import Source, named_files

    folder = tmp_path / "mine"
    folder.mkdir()
    source = (BLOCKS2D / "problem.py").read_text()
    rel = os.path.relpath(BLOCKS2D, folder)  # the domain folder, relative to the problem's
    header = f'DOMAIN_PDDL = "{rel}/domain.pddl"\nSTREAM_PDDL = "{rel}/stream.pddl"\n'
    (folder / "problem.py").write_text(header + source)
    named = named_files(folder / "problem.py")
    assert named["domain"].resolve() == (BLOCKS2D / "domain.pddl").resolve()
    assert named["stream"].resolve() == (BLOCKS2D / "stream.pddl").resolve()
    problem = load(folder, name="one", seed=0)
    assert problem.goal and problem.init
    roles = resolve_files([str(folder)])
    assert roles["domain"].resolve() == (BLOCKS2D / "domain.pddl").resolve() and roles["python"] == folder / "problem.py"
    roles = resolve_files([str(folder / "problem.py")])
    assert roles["stream"].resolve() == (BLOCKS2D / "stream.pddl").resolve()
    assert Source.of(folder).domain.resolve() == (BLOCKS2D / "domain.pddl").resolve()
    # read, not run: a file that would exit when run still names its files
    (folder / "problem.py").write_text(header + "raise SystemExit(3)\n")
    assert named_files(folder / "problem.py")["domain"] == named["domain"]
    (folder / "problem.py").write_text(header.replace("stream.pddl", "streams.pddl") + source)
    with pytest.raises(TampError, match=r"stream file not found: .*streams\.pddl \(STREAM_PDDL in "):
        load(folder, name="one")  # a misnamed stream file is an error, not a problem with no streams
    (folder / "problem.py").write_text(source)
    with pytest.raises(TampError, match="domain file not found: .*mine/domain.pddl"):
        load(folder, name="one")
