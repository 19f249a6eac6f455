"""The Panda kitchen domain end to end: solve, replay in a fresh world, draw, determinism."""
from __future__ import annotations

import json
import subprocess
import sys
from dataclasses import replace
from pathlib import Path

import pytest

import tamp
from tamp.solution import PlanStep

KITCHEN = Path(__file__).resolve().parents[2] / "domains" / "panda_kitchen"


@pytest.fixture(scope="module")
def kitchen():
    problem = tamp.load(KITCHEN, seed=3)
    return problem, tamp.solve(problem, max_time=120, seed=3)


def test_kitchen_moves_the_cracker_box_first_and_replays_clean(kitchen) -> None:
    problem, s = kitchen
    assert s.solved, s.message
    names = [(st.action, st.args[0]) for st in s.plan if st.action in ("pick", "place")]
    first_mustard = names.index(("pick", "mustard"))
    assert ("pick", "cracker") in names[:first_mustard] and ("place", "cracker") in names[:first_mustard]
    assert names[-1] == ("place", "mustard")
    # every move starts where the previous step left the arm
    conf = None
    for st in s.plan:
        if st.action.startswith("move"):
            q1, traj, q2 = st.args[:3]
            assert conf is None or q1 == conf
            assert traj.start == q1 and traj.end == q2
            conf = q2
        else:
            assert st.args[3] == conf  # pick/place at the current conf
    assert tamp.check_plan(problem, s) == []
    stats = s.stats["domain"]
    assert stats["ik_calls"] >= stats["ik_solved"] > 0 and stats["motion_solved"] > 0


def test_replay_catches_a_plan_that_skips_moving_the_blocker(kitchen) -> None:
    problem, s = kitchen
    steps = list(s.plan)
    first_mustard = next(i for i, st in enumerate(steps) if st.action == "pick" and st.args[0] == "mustard")
    # drop the cracker's pick, move and place: the arm then passes through the cracker box
    tampered = [st for st in steps[:first_mustard] if not (len(st.args) > 3 and "cracker" in map(str, st.args))]
    problems = tamp.check_plan(problem, replace(s, plan=tuple(tampered + steps[first_mustard:])))
    assert problems, "a plan without the cracker box's move must not replay"


def test_kitchen_plan_renders_gif_and_png(kitchen, tmp_path) -> None:
    problem, s = kitchen
    gif = tamp.render_plan(problem, s, str(tmp_path / "plan.gif"))
    png = tamp.render_plan(problem, s, str(tmp_path / "plan.png"))
    from PIL import Image

    with Image.open(gif) as im:
        assert im.format == "GIF" and im.n_frames > 10
    with Image.open(png) as im:
        assert im.size == (640, 240)  # the start and the end side by side
        start, end = im.crop((0, 0, 320, 240)), im.crop((320, 0, 640, 240))
        assert start.tobytes() != end.tobytes()
    with pytest.raises(tamp.TampError, match="gif or .png"):
        tamp.render_plan(problem, s, str(tmp_path / "plan.bmp"))


def test_sort_three_boxes_into_two_regions() -> None:
    problem = tamp.load(KITCHEN, name="sort", seed=0)
    s = tamp.solve(problem, max_time=120, seed=0)
    assert s.solved, s.message
    placed = {st.args[0] for st in s.plan if st.action == "place"}
    assert placed == {"red1", "red2", "green1"}
    assert tamp.check_plan(problem, s) == []


@pytest.mark.parametrize("args", [("--seed", "2"), ("--problem", "sort", "--algorithm", "focused", "--seed", "3")])
def test_same_seed_same_plan_across_processes(tmp_path, args) -> None:
    def run() -> list:
        r = subprocess.run([sys.executable, "-m", "tamp", "solve", str(KITCHEN), *args, "--json",
                            "--max-time", "100"], capture_output=True, text=True, timeout=200)
        assert r.returncode == 0, r.stderr
        doc = json.loads(r.stdout)
        assert doc["status"] == "solved"
        return doc["plan"]

    first = run()
    assert first == run()
    move = next(st for st in first if st["action"] == "move_free")
    assert len(move["args"][0]) == 7 and "path" in move["args"][1]  # confs and trajectories as data


def test_plan_step_values_print_readably(kitchen) -> None:
    _, s = kitchen
    text = str(s.plan[1])
    assert text.startswith("(pick cracker pose(") and "top-grasp(cracker" in text
    assert isinstance(s.plan[0], PlanStep)


def test_certificate_lists_the_stream_facts_the_plan_relies_on(kitchen) -> None:
    _, s = kitchen
    preds = {f[0] for f in s.certificate}
    assert {"kin", "freemotion", "holdingmotion", "supported"} <= preds
    picks = [st for st in s.plan if st.action == "pick"]
    kin = [f for f in s.certificate if f[0] == "kin"]
    assert all(any(f[1:] == st.args for f in kin) for st in picks)  # (Kin o p g q t) of every pick
