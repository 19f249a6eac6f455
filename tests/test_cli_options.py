"""`tamp check`, --output, --render, input protection and progress, through the real entry point."""
from __future__ import annotations

import io
import json
import re
import shutil
import subprocess
import sys
from pathlib import Path

from tamp.progress import Progress

ROOT = Path(__file__).resolve().parents[1]
BLOCKS2D = ROOT / "domains" / "blocks2d"


def tamp(*args: str, timeout: float = 120, cwd=None) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "tamp", *args], capture_output=True, text=True, timeout=timeout,
                          cwd=cwd)


def broken_copy(tmp_path: Path) -> Path:
    folder = tmp_path / "broken"
    shutil.copytree(BLOCKS2D, folder)
    d = (folder / "domain.pddl").read_text()
    d = d.replace("(AtConf ?q2) (not (AtConf ?q1))", "(AtConf ?q2) (not (AtConf ?q3))")
    d = d.replace("(and (Kin ?b ?q ?p ?g) (AtPose ?b ?p) (HandEmpty) (AtConf ?q))",
                  "(and (Kin ?b ?q ?p) (AtPose ?b ?p) (HandEmpty) (AtConf ?q))")
    d = d.replace("(In ?b - block ?r - region)\n    (exists", "(In ?b - block ?r - region)\n    (exist")
    (folder / "domain.pddl").write_text(d)
    s = (folder / "stream.pddl").read_text().replace(":certified (Grasp ?b ?g))", ":certified (Grap ?b ?g))")
    (folder / "stream.pddl").write_text(s)
    return folder


def test_check_reports_every_error_with_its_location(tmp_path) -> None:
    folder = broken_copy(tmp_path)
    r = tamp("check", str(folder))
    assert r.returncode == 2
    domain, stream = folder / "domain.pddl", folder / "stream.pddl"
    lines = [l for l in r.stderr.splitlines() if ": error: " in l]
    assert lines == [
        f"{domain}:20:12: error: expected a variable or object name",
        f"{domain}:29:44: error: unknown variable '?q3'",
        f"{domain}:33:24: error: wrong arity: 'Kin' takes 4 argument(s), got 3",
    ]
    # an undeclared predicate in a stream file is a static predicate for PDDLStream: a warning, with a hint
    assert (f"{stream}:12:17: warning: predicate 'Grap' is not declared in the domain; it is a static "
            "predicate; did you mean 'grasp'?") in r.stderr
    assert "tamp check: 3 error(s)" in r.stderr and "Traceback" not in r.stderr
    strict = tamp("check", "--strict-pddl", str(folder))
    assert f"{stream}:12:17: error: predicate 'Grap' is not declared in the domain" in strict.stderr


def test_check_passes_good_problems_and_solves_nothing() -> None:
    r = tamp("check", str(BLOCKS2D))
    assert r.returncode == 0, r.stderr
    assert r.stdout.strip().endswith("tamp check: no errors")
    assert "4 action(s)" not in r.stdout and "3 action(s)" in r.stdout
    classical = ROOT / "domains" / "blocksworld"
    r = tamp("check", str(classical / "domain.pddl"), str(classical / "problem.pddl"))
    assert r.returncode == 0 and "initial fact(s)" in r.stdout


def test_output_file_is_the_json_document(tmp_path) -> None:
    out = tmp_path / "result.json"
    r = tamp("solve", str(BLOCKS2D), "--seed", "0", "--output", str(out), "-q")
    assert r.returncode == 0, r.stderr
    doc = json.loads(out.read_text())
    assert doc["status"] == "solved" and doc["plan"][0]["action"] == "move"
    assert set(doc) == {"status", "plan", "cost", "stats", "message", "certificate", "goal"}
    assert doc["goal"] == ["In", "a", "red"]  # the problem's goal, for a tool replaying the plan
    assert doc["stats"]["streams"]["s-pose"]["calls"] >= 1
    assert r.stdout.strip().splitlines()[-1].startswith("; cost = ")  # stdout keeps the plain plan


def test_render_blocks2d_draws_a_png(tmp_path) -> None:
    png = tmp_path / "plan.png"
    r = tamp("solve", str(BLOCKS2D), "--seed", "0", "--render", str(png))
    assert r.returncode == 0, r.stderr
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert f"picture of the plan: {png}" in r.stderr


def test_outputs_never_overwrite_inputs(tmp_path) -> None:
    folder = tmp_path / "b"
    shutil.copytree(BLOCKS2D, folder)
    before = (folder / "problem.py").read_text()
    r = tamp("solve", str(folder), "--output", str(folder / "problem.py"))
    assert r.returncode == 2 and "refusing to write" in r.stderr
    assert (folder / "problem.py").read_text() == before


def test_render_needs_a_tamp_problem() -> None:
    bw = ROOT / "domains" / "blocksworld"
    r = tamp("solve", str(bw / "domain.pddl"), str(bw / "problem.pddl"), "--render", "x.gif")
    assert r.returncode == 2 and "--render needs a TAMP problem" in r.stderr


def test_progress_lines_plain_and_terminal() -> None:
    plain = io.StringIO()
    p = Progress(True, plain, every=0.0)
    p.update(3, 120, 45, 7.5)
    p.update(4, 130, 50)
    p.close()
    lines = plain.getvalue().splitlines()
    assert lines[0].startswith("tamp: iteration 3, 120 facts, 45 stream calls, best cost 7.5, ")
    assert "best cost -" in lines[1] and len(lines) == 2

    class Tty(io.StringIO):
        def isatty(self) -> bool:
            return True

    tty = Tty()
    p = Progress(True, tty, every=0.0)
    p.update(1, 10, 2)
    p.update(2, 11, 3)
    p.close()
    text = tty.getvalue()
    assert text.count("\r") == 2 and text.endswith("\n") and text.count("\n") == 1
    quiet = io.StringIO()
    Progress(False, quiet, every=0.0).update(1, 1, 1)
    assert quiet.getvalue() == ""


def test_search_heuristic_weight_and_problem_options() -> None:
    bw = ROOT / "domains" / "blocksworld"
    r = tamp("solve", str(bw / "domain.pddl"), str(bw / "problem.pddl"), "--search", "astar",
             "--heuristic", "hmax", "--json")
    doc = json.loads(r.stdout)
    assert r.returncode == 0 and doc["stats"]["search"] == "astar" and doc["stats"]["heuristic"] == "hmax"
    r = tamp("solve", str(BLOCKS2D), "--problem", "one", "--seed", "0", "--search", "eager", "--weight", "2",
             "--json")
    doc = json.loads(r.stdout)
    assert r.returncode == 0, r.stderr
    assert [s["action"] for s in doc["plan"]] == ["move", "pick", "move", "place"]  # only block a exists
    r = tamp("solve", str(BLOCKS2D), "--problem", "nope")
    assert r.returncode == 2 and "no problem named 'nope'" in r.stderr
    r = tamp("solve", str(BLOCKS2D), "--problem", "tigth")
    assert r.returncode == 2 and "no problem named 'tigth'; did you mean 'tight'?" in r.stderr


def test_quiet_and_verbose() -> None:
    quiet = tamp("solve", str(BLOCKS2D), "--seed", "0", "-q")
    assert quiet.returncode == 0 and quiet.stderr == ""
    loud = tamp("solve", str(BLOCKS2D), "--seed", "0", "-v")
    assert loud.returncode == 0 and "solved:" in loud.stderr
    # -v: each iteration's optimistic plan, the stream plan behind it, and how its binding ended
    assert "iteration 1: optimistic plan: (empty: the goal holds if assumed tests hold)" in loud.stderr
    assert re.search(r"iteration \d+: optimistic plan: \(move #\d+=\[0 5\] @\d+ @\d+\)", loud.stderr)
    assert re.search(r"queued stream plan \d+: s-\S+\(", loud.stderr)
    assert re.search(r"bind stream plan \d+ \(attempt \d+\): (bound|failed \(.+\)|dead \(.+\))", loud.stderr)
    assert "call s-" not in loud.stderr
    louder = tamp("solve", str(BLOCKS2D), "--seed", "0", "-vv")  # -vv: every stream call too
    assert louder.returncode == 0 and re.search(r"call s-pose\(a, red\) -> 1 output", louder.stderr)


def test_budget_options_end_with_timeout_and_say_which() -> None:
    cases = [("--max-stream-calls", "3", "stream calls"), ("--max-facts", "10", "facts"),
             ("--max-instances", "5", "stream instances")]
    for option, value, what in cases:
        r = tamp("solve", str(BLOCKS2D), "--problem", "clear", "--algorithm", "incremental", option, value, "--json")
        doc = json.loads(r.stdout)
        assert r.returncode == 3 and doc["status"] == "timeout", (option, r.stderr)
        assert f"out of budget ({what})" in doc["message"]
    bw = ROOT / "domains" / "blocksworld"
    r = tamp("solve", str(bw / "domain.pddl"), str(bw / "problem.pddl"), "--max-expansions", "1", "--search",
             "astar", "--heuristic", "blind", "--json")
    assert r.returncode == 3 and json.loads(r.stdout)["status"] == "timeout"


def test_no_validate_and_stream_timeout_options() -> None:
    r = tamp("solve", str(BLOCKS2D), "--no-validate", "--stream-timeout", "5", "--json")
    assert r.returncode == 0 and json.loads(r.stdout)["status"] == "solved"
    r = tamp("solve", str(BLOCKS2D), "--stream-timeout", "-1")
    assert r.returncode == 2


def test_problems_lists_names_and_docstrings() -> None:
    r = tamp("problems", str(ROOT / "tests" / "corpus" / "continuous_tamp"))
    assert r.returncode == 0, r.stderr
    lines = r.stdout.splitlines()
    assert lines[0].split()[0] == "tight" and "Blocks A at 0 and B at -3" in lines[0]
    assert [l.split()[0] for l in lines] == ["tight", "blocked", "blocked_cost", "dual", "mirror", "tight-4",
                                             "tight-6", "tight-8", "blocked-4", "blocked-5"]
    assert "8 blocks 3 apart from 0 leftwards" in lines[7]


def test_check_loads_every_problem_and_finds_the_broken_one(tmp_path) -> None:
    """An error in a problem other than the default is found; --problem checks only one; a goal
    naming an object nothing mentions is an error with a hint."""
    for name in ("domain.pddl", "stream.pddl"):
        (tmp_path / name).write_text((BLOCKS2D / name).read_text())
    text = (BLOCKS2D / "problem.py").read_text().replace('"goal": ("and", ("In", "a", "blue"), ("In", "b", "blue"))',
                                                         '"goal": ("and", ("In", "a", "blue"), ("In", "b", "bleu"))')
    (tmp_path / "problem.py").write_text(text)
    r = tamp("check", str(tmp_path))
    assert r.returncode == 2
    assert "goal[2]: error: the goal names 'bleu', which no initial fact, 'objects' entry or constant mentions; " \
           "did you mean 'blue'?" in r.stderr
    ok = tamp("check", str(tmp_path), "--problem", "tight")
    assert ok.returncode == 0 and "problem 'tight': 8 initial fact(s)" in ok.stdout


def test_end_of_run_time_summary_and_bench_shows_proofs_apart(tmp_path) -> None:
    r = tamp("solve", str(BLOCKS2D), "--problem", "one")
    assert r.returncode == 0
    assert re.search(r"tamp: time [\d.]+ s, grounding [\d.]+, search [\d.]+.*; slowest streams: \S+ [\d.]+ s in \d+ "
                     r"call\(s\)", r.stderr)
    from tests.algorithms.tiny import DOMAIN, STREAMS

    (tmp_path / "domain.pddl").write_text(DOMAIN)
    (tmp_path / "stream.pddl").write_text(STREAMS)
    (tmp_path / "problem.py").write_text(
        "def nxt(x):\n    if x < 2:\n        yield (x + 1,)\n\n"
        "streams = {'next': nxt, 'Bad': lambda x: False, 'len': lambda x, y: 1.0}\n"
        "init = [('Num', 0), ('At', 0)]\ngoal = ('exists', ('?x',), ('and', ('At', '?x'), ('Goal', '?x')))\n")
    b = tamp("bench", str(tmp_path), "--algorithms", "adaptive", "--seeds", "2", "-q")
    assert b.returncode == 0, b.stderr
    header, _, row = b.stdout.splitlines()[:3]
    assert header.split()[2:4] == ["solved", "proven"]
    assert row.split()[2:4] == ["0/2", "2"]  # no plan, and proven so: not a failure


def test_json_carries_the_scene_of_a_problem_with_a_scene_hook(tmp_path) -> None:
    walk = ROOT / "tests" / "data" / "batch_walk"
    r = tamp("solve", str(walk), "--problem", "ok", "--json", "-q", "--output", str(tmp_path / "o.json"))
    assert r.returncode == 0, r.stderr
    doc = json.loads(r.stdout)
    assert doc["status"] == "solved" and doc["scene"] == {"line": [0, 10], "bad": [4, 9]}
    assert json.loads((tmp_path / "o.json").read_text())["scene"] == doc["scene"]
    r = tamp("solve", str(walk), "--problem", "far", "--json", "-q")
    assert "scene" not in json.loads(r.stdout)  # no hook, no key


def test_improve_option_keeps_or_replaces_the_first_plan() -> None:
    """rooms/next seed 1 (a domain in another style): the first plan over real values costs 24.956;
    the weighted A* over the same values finds one costing 20.956, unless --improve 0."""
    rooms = ROOT / "tests" / "corpus" / "rooms"
    first = json.loads(tamp("solve", str(rooms), "--problem", "next", "--seed", "1", "--json", "-q",
                            "--improve", "0").stdout)
    better = json.loads(tamp("solve", str(rooms), "--problem", "next", "--seed", "1", "--json", "-q").stdout)
    assert first["status"] == better["status"] == "solved"
    assert first["stats"]["improved_plans"] == 0 and better["stats"]["improved_plans"] == 1
    assert abs(first["cost"] - 24.956) < 1e-6 and abs(better["cost"] - 20.956) < 1e-6
    r = tamp("solve", str(rooms), "--problem", "next", "--improve", "-1")
    assert r.returncode == 2 and "expected a number >= 0" in r.stderr


def test_solve_and_check_take_another_domain_and_stream_file_for_a_folder(tmp_path) -> None:
    """``tamp solve DIR --domain D --stream S`` (as ``tamp batch`` and ``tamp bench`` take them):
    the folder's problem.py with those files; ``--stream`` used to be read as an abbreviation of
    ``--stream-timeout`` ("expected a number")."""
    folder = tmp_path / "elsewhere"
    folder.mkdir()
    (folder / "problem.py").write_text((BLOCKS2D / "problem.py").read_text())
    kept = tmp_path / "kept"
    kept.mkdir()
    for name in ("domain.pddl", "stream.pddl"):
        shutil.copy(BLOCKS2D / name, kept / name)
    r = tamp("solve", str(folder), "--problem", "one", "--domain", str(kept / "domain.pddl"),
             "--stream", str(kept / "stream.pddl"), "--json")
    assert r.returncode == 0, r.stderr
    doc = json.loads(r.stdout)
    assert doc["status"] == "solved" and [s["action"] for s in doc["plan"]][-1] == "place"
    r = tamp("check", str(folder), "--domain", str(kept / "domain.pddl"), "--stream", str(kept / "stream.pddl"))
    assert r.returncode == 0 and "no errors" in r.stdout + r.stderr, r.stderr
    r = tamp("solve", str(folder), "--problem", "one")  # the folder alone has no domain
    assert r.returncode == 2 and "domain" in r.stderr and "Traceback" not in r.stderr
    r = tamp("solve", str(folder), "--domain", str(tmp_path / "none.pddl"))
    assert r.returncode == 2 and "--domain" in r.stderr and "no such file" in r.stderr
    r = tamp("solve", str(kept / "domain.pddl"), str(folder / "problem.py"), "--domain", str(kept / "domain.pddl"))
    assert r.returncode == 2 and "two domain files" in r.stderr
