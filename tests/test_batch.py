"""`tamp batch` (tamp/batch): worker processes, crash and hang isolation, resume, Ray, the summary."""
from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from tamp import Settings, TampError, load, solve
from tamp.batch import read_records, run_batch, summary
from tamp.batch.runner import parse_seeds

ROOT = Path(__file__).resolve().parents[1]
BLOCKS2D = ROOT / "domains" / "blocks2d"
WALK = ROOT / "tests" / "data" / "batch_walk"
SETTINGS = Settings(max_time=60)


def plans(path: Path) -> dict[tuple[str, int], list]:
    return {(r["problem"], r["seed"]): r["plan"] for r in read_records(path)}


def test_two_workers_give_the_plans_of_one_by_one_solves(tmp_path) -> None:
    out = tmp_path / "runs.jsonl"
    report = run_batch(BLOCKS2D, out, problems=["one", "blocked"], seeds=[1, 2, 3], settings=SETTINGS, workers=2)
    assert report.ran == 6 and report.counts == {"solved": 6}
    found = plans(out)
    assert len(found) == 6
    for (name, seed), plan in found.items():
        alone = solve(load(BLOCKS2D, name=name, seed=seed), SETTINGS.with_(seed=seed))
        assert plan == alone.to_json()["plan"], (name, seed)
    record = next(read_records(out))
    assert record["options"]["max_time"] == 60 and record["stats"]["stream_calls"] > 0 and record["certificate"]


def test_a_crash_and_a_hang_lose_only_their_own_runs(tmp_path) -> None:
    out = tmp_path / "runs.jsonl"
    report = run_batch(WALK, out, seeds=[1, 2], settings=Settings(max_time=1), workers=2, kill_after=4)
    by_key = {(r["problem"], r["seed"]): r for r in read_records(out)}
    assert len(by_key) == 10
    for seed in (1, 2):
        assert by_key[("crash", seed)]["status"] == "crashed"
        assert "died (exit code -9)" in by_key[("crash", seed)]["message"]
        assert by_key[("hang", seed)]["status"] == "timeout"  # swallows signals, but is stopped in-process
        assert by_key[("masked", seed)]["status"] == "killed"  # blocks SIGALRM: only the kill stops it
        assert "ran past 4s and was killed" in by_key[("masked", seed)]["message"]
        assert by_key[("ok", seed)]["status"] == "solved" and by_key[("far", seed)]["status"] == "solved"
    assert report.counts == {"crashed": 2, "killed": 2, "solved": 4, "timeout": 2}
    assert by_key[("ok", 1)]["scene"] == {"line": [0, 10], "bad": [4, 9]}  # problem.py's scene() hook
    assert by_key[("far", 1)]["scene"] is None


def test_resume_makes_only_the_missing_runs(tmp_path) -> None:
    out = tmp_path / "runs.jsonl"
    first = run_batch(WALK, out, problems=["ok"], seeds=[1, 2], settings=SETTINGS, workers=2)
    assert first.ran == 2
    with out.open("a") as f:  # a batch killed while it wrote its last line
        f.write('{"problem": "ok", "seed": 3, "sta')
    again = run_batch(WALK, out, problems=["ok", "far"], seeds=[1, 2, 3], settings=SETTINGS, workers=2)
    assert again.skipped == 2 and again.ran == 4
    keys = [(r["problem"], r["seed"]) for r in read_records(out)]
    assert sorted(keys) == sorted({(p, s) for p in ("ok", "far") for s in (1, 2, 3)})  # each once
    with pytest.raises(TampError, match="other options"):
        run_batch(WALK, out, problems=["ok"], seeds=[1], settings=Settings(max_time=5))


def test_ray_tasks_give_the_same_plans_and_report_a_crash(tmp_path) -> None:
    pytest.importorskip("ray")
    local, remote = tmp_path / "local.jsonl", tmp_path / "ray.jsonl"
    run_batch(WALK, local, problems=["ok", "far"], seeds=[1, 2], settings=SETTINGS, workers=2)
    report = run_batch(WALK, remote, problems=["ok", "far", "crash"], seeds=[1, 2], settings=SETTINGS,
                       workers=2, use_ray=True)
    assert report.counts == {"solved": 4, "crashed": 2}
    got = plans(remote)
    assert all(got[k] == plan for k, plan in plans(local).items())


def test_summary_and_a_foreign_file(tmp_path) -> None:
    out = tmp_path / "runs.jsonl"
    run_batch(WALK, out, problems=["ok", "crash"], seeds=[1, 2], settings=SETTINGS, workers=2)
    table = summary(out).splitlines()
    assert table[0].split()[:4] == ["problem", "runs", "solved", "median"]
    crash = next(line for line in table if line.startswith("crash"))
    assert crash.split()[1:3] == ["2", "0"] and crash.endswith("crashed 2")
    ok = next(line for line in table if line.startswith("ok"))
    assert ok.split()[1:3] == ["2", "2"]
    notes = tmp_path / "notes.jsonl"
    notes.write_text("my notes\nmore\n")
    with pytest.raises(TampError, match="notes.jsonl:1: not a batch record"):
        run_batch(WALK, notes, problems=["ok"], seeds=[1])
    assert notes.read_text() == "my notes\nmore\n"  # nothing the user wrote is lost
    with pytest.raises(TampError, match="one of the input files"):
        run_batch(WALK, WALK / "problem.py", problems=["ok"], seeds=[1])


def test_seed_ranges() -> None:
    assert parse_seeds("3..5") == [3, 4, 5] and parse_seeds("3") == [1, 2, 3] and parse_seeds("1,7") == [1, 7]
    with pytest.raises(TampError, match="bad --seeds"):
        parse_seeds("5..1")


def test_cli_batch_resume_and_summary(tmp_path) -> None:
    out = tmp_path / "runs.jsonl"
    cmd = [sys.executable, "-m", "tamp", "batch", str(WALK), "--problem", "ok", "--seeds", "1..2", "--workers", "2",
           "--out", str(out), "-q"]
    r = subprocess.run(cmd, capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    assert "2 run(s)" in r.stdout and "(solved 2); 0 already in" in r.stdout
    r = subprocess.run(cmd, capture_output=True, text=True, timeout=300)
    assert "0 run(s)" in r.stdout and "2 already in" in r.stdout
    r = subprocess.run([sys.executable, "-m", "tamp", "batch", "--summary", str(out)], capture_output=True,
                       text=True, timeout=60)
    assert r.returncode == 0 and r.stdout.splitlines()[2].split()[:3] == ["ok", "2", "2"]
    r = subprocess.run([sys.executable, "-m", "tamp", "batch", str(WALK), "--out", str(out), "--problem", "okk"],
                       capture_output=True, text=True, timeout=60)
    assert r.returncode == 2 and "no problem named 'okk'" in r.stderr
    r = subprocess.run([sys.executable, "-m", "tamp", "batch", str(WALK / "problem.py"), "--out", str(tmp_path / "x.jsonl")],
                       capture_output=True, text=True, timeout=60)  # a file, not its folder: said so, nothing written
    assert r.returncode == 2 and "problem.py has no problem.py" in r.stderr and "a domain folder" in r.stderr
    assert "Traceback" not in r.stderr and not (tmp_path / "x.jsonl").exists()
    assert [json.loads(x)["seed"] for x in out.read_text().splitlines()] in ([1, 2], [2, 1])
