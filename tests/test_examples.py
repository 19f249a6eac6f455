"""The example scripts run on the public API and print what they promise."""
from __future__ import annotations

import subprocess
import sys
from pathlib import Path

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"


def run(script: str, *args: str, cwd: Path) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, str(EXAMPLES / script), *args], capture_output=True, text=True,
                          timeout=300, cwd=cwd)


def test_python_problem_without_files(tmp_path) -> None:
    r = run("python_problem.py", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    assert "solved" in r.stdout


def test_read_json(tmp_path) -> None:
    r = run("read_json.py", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    assert "status: solved exit code: 0" in r.stdout and "pick" in r.stdout


def test_solve_kitchen_checks_and_draws(tmp_path) -> None:
    r = run("solve_kitchen.py", "--seed", "3", "--out", "k.png", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    assert "replay check: collision-free, goal reached" in r.stdout
    assert (tmp_path / "k.png").read_bytes()[:4] == b"\x89PNG"
