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
    assert tamp.check_plan(problem, s) == []  # collisions, joint limits and timing
    # every motion is timed within the datasheet's velocity and acceleration limits
    from tamp.streams.robot import datasheet_limits
    from tamp.streams.timing import timing_problems

    trajectories = [a for st in s.plan for a in st.args if hasattr(a, "timed")]
    assert len(trajectories) == len(s.plan)
    assert all(timing_problems(t.timed(), datasheet_limits()) == [] for t in trajectories)
    plan = s.stats["plan"]
    assert plan["motions"] == len(s.plan) and plan["duration_s"] > sum(t.timed().duration for t in trajectories) - 1e-6
    assert plan["path_length_rad"] >= sum(t.length() for t in trajectories) - 1e-6
    # the cost reflects the motion: each move costs its path's joint-space length, a pick or place 2
    moves = [st.args[1] for st in s.plan if st.action.startswith("move")]
    assert s.cost == pytest.approx(sum(t.length() for t in moves) + 2 * (len(s.plan) - len(moves)))
    from tamp.streams.collision import MARGIN

    assert MARGIN <= plan["clearance_m"] <= 0.05  # the replay measured the default 3 mm margin kept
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


YELLOW = lambda px: (px[..., 0] > 150) & (px[..., 1] > 120) & (px[..., 2] < 90)  # the mustard
RED = lambda px: (px[..., 0] > 120) & (px[..., 1] < 60) & (px[..., 2] < 60)  # the cracker box


def _pixels(picture) -> "np.ndarray":
    import numpy as np

    return np.asarray(picture.convert("RGB")).astype(int)


def test_kitchen_gif_is_captioned_and_shows_the_blocked_mustard(kitchen, tmp_path) -> None:
    import numpy as np
    from PIL import Image

    problem, s = kitchen
    gif = tamp.render_plan(problem, s, str(tmp_path / "plan.gif"))
    with Image.open(gif) as im:
        assert im.format == "GIF" and im.size == (640, 480) and im.n_frames > 30
        im.seek(0)
        first = _pixels(im)
        im.seek(im.n_frames - 1)
        last = _pixels(im)
    # the problem is visible from the start: the mustard and the cracker box in front of it
    assert YELLOW(first).sum() > 150 and RED(first).sum() > 150
    assert YELLOW(last).sum() > 150  # the mustard at the end, not hidden behind the gripper
    # each frame carries its step's caption on a dark band: the start's and the last step's differ
    band = lambda px: px[:24]
    assert np.median(band(first)) < 90 and np.median(band(last)) < 90
    assert (band(first) != band(last)).any()


def test_kitchen_storyboard_has_a_captioned_panel_per_action(kitchen, tmp_path) -> None:
    import math

    from PIL import Image

    problem, s = kitchen
    png = tamp.render_plan(problem, s, str(tmp_path / "plan.png"))
    panels = len(s.plan) + 1  # the start, then one per action
    columns = math.ceil(math.sqrt(panels))
    with Image.open(png) as im:
        assert im.size == (320 * columns, 240 * math.ceil(panels / columns))
        px = _pixels(im)
    tiles = [px[240 * (k // columns):240 * (k // columns + 1), 320 * (k % columns):320 * (k % columns + 1)]
             for k in range(panels)]
    captions = {t[:20].tobytes() for t in tiles}
    assert len(captions) == panels  # every caption differs ("step 3/8: ...")
    mustard_panel = next(i for i, st in enumerate(s.plan, 1) if st.action == "place" and st.args[0] == "mustard")
    assert YELLOW(tiles[mustard_panel]).sum() > 30
    with pytest.raises(tamp.TampError, match="gif, .png or .html"):
        tamp.render_plan(problem, s, str(tmp_path / "plan.bmp"))


def _page_data(page: Path) -> dict:
    import base64
    import gzip
    import re

    packed = re.search(r'<script id="tamp-plan" type="application/octet-stream">([^<]*)</script>',
                       page.read_text()).group(1)
    return json.loads(gzip.decompress(base64.b64decode(packed)))


def test_kitchen_html_viewer_draws_the_scene_in_headless_chromium(kitchen, tmp_path) -> None:
    import math
    import re

    import numpy as np
    from PIL import Image

    from tests.streams import browser
    from tamp.streams.camera import Camera

    browser.chromium()
    problem, s = kitchen
    page = Path(tamp.render_plan(problem, s, str(tmp_path / "plan.html")))
    html = page.read_text()
    # one file, nothing fetched: no element loads anything from elsewhere
    assert not re.search(r"<(script|link|img|iframe)[^>]*(src|href)=", html)
    data = _page_data(page)
    last = len(data["frames"]) - 1
    assert data["steps"][0] == -1 and data["steps"][-1] == len(s.plan) - 1
    assert {"mustard", "cracker", "panda", "counter"} <= set(data["bodies"])

    start = browser.dom(page, "#frame=0")
    assert 'data-ready="1"' in start and f'data-shapes="{len(data["shapes"])}"' in start
    assert f"start ({len(s.plan)} steps)" in start
    end = browser.dom(page, f"#frame={last}")
    assert f"step {len(s.plan)}/{len(s.plan)}: place mustard at (" in end

    shot = _pixels(Image.open(browser.screenshot(page, tmp_path / "start.png", "#frame=0")))
    assert YELLOW(shot).sum() > 150 and RED(shot).sum() > 150
    # compared against the scene: the mustard is drawn where the scene's camera projects it
    eye, target = np.array(data["camera"]["eye"]), np.array(data["camera"]["target"])
    d = eye - target
    camera = Camera(target=tuple(target), distance=float(np.linalg.norm(d)), fov=data["camera"]["fov"],
                    azimuth=math.degrees(math.atan2(d[1], d[0])),
                    elevation=math.degrees(math.asin(d[2] / np.linalg.norm(d))))
    scene = tamp.api.call_hook(problem, "scene")
    mustard = next(b for b in scene["bodies"] if b["name"] == "mustard")
    centre = np.array(mustard["pose"]["position"])  # the box's centre
    (col, row), = camera.project([centre])
    window = shot[int(row) - 12:int(row) + 12, int(col) - 12:int(col) + 12]
    assert YELLOW(window).sum() > 20, (col, row)
    moved = _pixels(Image.open(browser.screenshot(page, tmp_path / "end.png", f"#frame={last}")))
    assert YELLOW(moved[int(row) - 12:int(row) + 12, int(col) - 12:int(col) + 12]).sum() < YELLOW(window).sum()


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


def test_mug_a_mesh_and_a_cylinder_into_their_regions() -> None:
    problem = tamp.load(KITCHEN, name="mug", seed=0)
    s = tamp.solve(problem, max_time=120, seed=0)
    assert s.solved, s.message
    placed = [st.args[0] for st in s.plan if st.action == "place"]
    assert sorted(placed) == ["bottle", "mug"]
    assert tamp.check_plan(problem, s) == []  # collisions, datasheet joint limits, timing
    assert s.stats["plan"]["duration_s"] > 0 and s.stats["plan"]["motions"] == len(s.plan)
    scene = tamp.api.call_hook(problem, "scene")
    mug = next(b for b in scene["bodies"] if b["name"] == "mug")
    assert mug["kind"] == "mesh" and mug["visual"] == "objects/mug.obj" and mug["scale"] == 0.6
    assert all(0.04 < v < 0.09 for v in mug["size"])


def _no_object_put_back(plan) -> bool:
    """No place puts an object back at a pose it stood at before (where a pick took it from, or
    where an earlier place had put it)."""
    stood: dict[str, list] = {}
    for st in plan:
        if st.action == "pick":
            stood.setdefault(st.args[0], []).append(st.args[1])
        elif st.action == "place":
            if any(st.args[1] == pose for pose in stood.get(st.args[0], [])):
                return False
            stood.setdefault(st.args[0], []).append(st.args[1])
    return True


# rack seed 4: the can's side grasp reaches its start but no pose behind the rack; before the input
# blame (tamp/algorithms/blame.py) the planner asked for one new far pose after another with it
# and timed out at 60 s. boxed seed 4 moved the front box back to its start and out again (19
# steps), until the binder kept the box's new pose when a motion made after it hit it
# (tamp/algorithms/binding.py, fresh_blame); boxed seed 17 did so with the side box until a
# weighted A* looked for a cheaper plan over the real values found (Optimistic.real_plan); platform
# seed 0 put the tall box on the platform, took it back to its start and went on (15 steps), until
# a plan that comes back to a state it was in is refined (Optimistic.without_loop; since placements
# in small regions are packed and spread, no bundled seed 0-19 finds such a plan: see
# test_a_plan_that_comes_back_to_a_state_it_was_in_is_refined below); crossing seed 17
# set the front box down at its start and picked it up again (19 steps), until the bound skeleton's
# plan (16 steps) competed with the real search's (Optimistic.real_plan) and a pick cost 2
@pytest.mark.parametrize("name, seed", [("rack", 0), ("rack", 4), ("swap", 0), ("swap", 2), ("boxed", 1),
                                        ("boxed", 4), ("boxed", 17), ("platform", 0), ("platform", 1),
                                        ("crossing", 17), ("toys", 8), ("nursery", 3)])
def test_rack_swap_boxed_and_platform_plans_replay_within_limits_clearance_and_timing(name, seed) -> None:
    _check_places(name, _solve_and_check(name, seed, KITCHEN))


def test_a_plan_that_comes_back_to_a_state_it_was_in_is_refined() -> None:
    """Random layout r6, seed 1 (examples/random_layouts): the first real plan comes back to a
    state it was in; Optimistic.without_loop binds a cheaper stream plan, whose plan is kept (a
    bound skeleton's plan beat the real search's). Counted, not timed: the iteration budget only
    bounds the test. (r6 seed 1 showed it until IK passed over colliding solutions; then r21
    seed 2, until tests of a sampler's own predicate were evaluated at once on its values; then
    r13 seed 1, until a skeleton with motions was bound likeliest-to-fail first.)"""
    s = _solve_and_check("r6", 1, KITCHEN.parents[1] / "examples" / "random_layouts", max_iterations=200)
    assert s.stats["loops_refined"] == 1
    assert s.stats["skeleton_plans"] == 1


def _solve_and_check(name: str, seed: int, folder: Path, **options):
    from tamp.streams.collision import MARGIN
    from tamp.streams.robot import datasheet_limits
    from tamp.streams.timing import timing_problems

    problem = tamp.load(folder, name=name, seed=seed)
    s = tamp.solve(problem, max_time=120, seed=seed, **options)
    assert s.solved, s.message
    assert tamp.check_plan(problem, s) == []  # collisions, clearance, datasheet limits, timing, the goal
    assert s.stats["plan"]["clearance_m"] >= MARGIN
    limits = datasheet_limits()
    for traj in (a for st in s.plan for a in st.args if hasattr(a, "timed")):
        timed = traj.timed()
        assert timing_problems(timed, limits) == []
        assert all(limits.violations(q.values) == [] for q in timed.waypoints)
    assert _no_object_put_back(s.plan)
    return s


def _check_places(name: str, s) -> None:
    """What each bundled problem's plan must do with its objects."""
    places = [(st.args[0], st.args[1]) for st in s.plan if st.action == "place"]
    if name == "rack":
        # each object ends behind the rack, on the far pad; one may be set down on the counter first
        # to be grasped another way (seed 0 does so with the can: its first grasp does not reach
        # the pad), but never twice
        last = {o: pose for o, pose in places}
        assert sorted(last) == ["can", "cup"] and len(places) <= 3
        assert all(0.51 <= pose.position[0] <= 0.63 for pose in last.values())
    elif name in ("boxed", "crossing"):  # the box in front of the bottle is moved before the bottle is picked
        picks = [st.args[0] for st in s.plan if st.action == "pick"]
        assert picks[-1] == "bottle" and "front" in picks[:-1] and places[-1][0] == "bottle"
    elif name == "platform":  # each object goes straight up onto the platform's top region
        last = {o: pose for o, pose in places}
        assert sorted(last) == ["can", "tall"] and len(places) == 2
        assert all(0.37 <= p.position[0] <= 0.53 and 0.27 <= p.position[1] <= 0.43 and p.position[2] > 0.12
                   for p in last.values())
    elif name == "toys":  # three URDF objects, each straight into the tray, held from above
        last = {o: pose for o, pose in places}
        assert sorted(last) == ["cube", "jenga", "lego"] and len(places) == 3
        assert all(0.30 <= p.position[0] <= 0.50 and 0.25 <= p.position[1] <= 0.45 for p in last.values())
        assert {st.args[2].kind for st in s.plan if st.action == "pick"} == {"top"}
    elif name == "nursery":  # a duck and a bear wider than the hand opens, and a ball, into the basket
        last = {o: pose for o, pose in places}
        assert sorted(last) == ["ball", "duck", "teddy"] and len(places) == 3
        assert all(0.30 <= p.position[0] <= 0.50 and 0.25 <= p.position[1] <= 0.45 for p in last.values())
    else:  # one box waits on the counter while the other takes its pad: three places
        assert len(places) == 3 and places[0][0] == places[2][0] != places[1][0]


def test_the_put_back_check_sees_a_pick_and_place_at_one_pose(kitchen) -> None:
    _, s = kitchen
    pick = next(st for st in s.plan if st.action == "pick")
    back = replace(pick, action="place")
    place = next(st for st in s.plan if st.action == "place" and st.args[0] == pick.args[0])
    again = [pick, place, replace(place, action="pick"), back]  # away, and back where it started
    assert not _no_object_put_back([pick, back]) and not _no_object_put_back(again)
    assert _no_object_put_back(s.plan) and _no_object_put_back([pick, place])


def test_boxed_bottle_can_only_be_grasped_once_the_front_box_is_gone() -> None:
    """The boxed problem means what its docstring says: with both boxes in place no side grasp of
    the bottle (IK, approach and all) is clear of them; without the front box some are; without
    the other box none are."""
    from tamp.streams import Pose

    problem = tamp.load(KITCHEN, name="boxed", seed=0)
    streams = problem.implementations["inverse-kinematics"].__self__
    world = streams.world

    def clear_grasps() -> int:
        pose, count = world.pose("bottle"), 0
        for (grasp,) in streams.sample_grasp("bottle"):
            reached = [r for r in streams.inverse_kinematics("bottle", pose, grasp) if r is not None]
            count += any(all(streams.cfree_traj_pose(t, box, world.pose(box)) for box in ("front", "side"))
                         for _, t in reached)
        return count

    assert clear_grasps() == 0
    for away, opened in (("front", True), ("side", False)):
        with world.saved():
            world.set_pose(away, Pose.of((0.3, -0.45, 0.101)))
            assert (clear_grasps() > 0) is opened, away


def test_an_item_set_aside_on_the_counter_stays_out_of_the_other_items_goal_regions() -> None:
    """sort: green1 set aside on the counter never lands in the red goal region, nor red1 in the
    green one; each still goes into its own goal region. (boxed mirrored, a layout written for a
    check, timed out at 60 s on one seed of 20: the front box was set aside inside the bottle's
    goal region, and 51 plans for the bottle there hit it.)"""
    import itertools

    problem = tamp.load(KITCHEN, name="sort", seed=0)
    sample = problem.implementations["sample-pose"]
    world = sample.__self__.world
    red, green = world.regions["red"], world.regions["green"]

    def poses(body, region):
        return [s[0] for s in itertools.islice(sample(body, region), 30) if s is not None]

    aside = poses("green1", "table")
    assert len(aside) >= 20 and not any(red.overlaps(world.footprint("green1", p)) for p in aside)
    aside = poses("red1", "table")
    assert len(aside) >= 20 and not any(green.overlaps(world.footprint("red1", p)) for p in aside)
    assert all(green.contains(world.footprint("green1", p)) for p in poses("green1", "green"))
    assert sample.__self__.keep_out == {"red1": ("green",), "red2": ("green",), "green1": ("red",)}


def test_items_are_offered_the_counter_and_their_goal_regions_only() -> None:
    """boxed: the bottle may stand on the counter or in the green goal region; the two boxes,
    which no goal names, only on the counter (which holds the green region too)."""
    problem = tamp.load(KITCHEN, name="boxed", seed=0)
    stackable = {(f[1], f[2]) for f in problem.init if f[0].lower() == "stackable"}
    assert stackable == {("bottle", "table"), ("bottle", "green"), ("front", "table"), ("side", "table")}
    sort = tamp.load(KITCHEN, name="sort", seed=0)
    stackable = {(f[1], f[2]) for f in sort.init if f[0].lower() == "stackable"}
    assert stackable == {("red1", "table"), ("red1", "red"), ("red2", "table"), ("red2", "red"),
                         ("green1", "table"), ("green1", "green")}
