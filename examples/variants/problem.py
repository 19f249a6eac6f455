"""Variants of three panda_kitchen problems, drawn at random: how tamp does on problems like the
bundled ones that no one tuned it on. On panda_kitchen's counter (robot at the origin):

- ``rackN``: two objects (a box and a cylinder, sizes drawn) go onto a pad behind a low rack (two
  posts and a bar across them, 10-17 cm high, 40-48 cm from the base); what the arm carries must
  pass over the bar;
- ``boxedN``: a bottle (a cylinder grasped from the side) stands 5-7 cm behind one box and 5-7 cm
  beside another, on a side drawn; it goes into a 20 cm region on either side;
- ``swapN``: two objects (boxes or cylinders) on two small pads (9-12 cm squares) trade places,
  so one of them must wait on the counter first;

for N = 0..19, each drawn from ``random.Random(7000 + 100 * family + N)``. The domain and the
streams are panda_kitchen's (named below in ``DOMAIN_PDDL`` and ``STREAM_PDDL``)::

    tamp solve examples/variants --problem boxed3
    tamp batch examples/variants --problem rack0 --problem swap0 --seeds 0..4

Nothing checks that every variant has a plan.
"""
from __future__ import annotations

import random

from tamp import import_problem
from tamp.streams import Pose

DOMAIN_PDDL = "../../domains/panda_kitchen/domain.pddl"  # read by tamp without running this file
STREAM_PDDL = "../../domains/panda_kitchen/stream.pddl"

kitchen = import_problem("../../domains/panda_kitchen/problem.py", __file__)  # its build() and layouts

RED, GREEN, BLUE = (0.9, 0.2, 0.2, 1.0), (0.2, 0.8, 0.2, 1.0), (0.2, 0.3, 0.9, 1.0)
FAMILIES = ("rack", "boxed", "swap")
Footprint = tuple[float, float, float, float]  # x0, y0, x1, y1


def _apart(a: Footprint, b: Footprint, gap: float) -> bool:
    return a[2] + gap <= b[0] or b[2] + gap <= a[0] or a[3] + gap <= b[1] or b[3] + gap <= a[1]


def _object(rng: random.Random, box_chance: float) -> tuple:
    """A box (4-5.5 cm wide, 8-12 cm tall) or a cylinder (2.2-3 cm radius, 9-13 cm tall)."""
    if rng.random() < box_chance:
        w = rng.uniform(0.04, 0.055)
        return (w, rng.uniform(0.04, 0.055), rng.uniform(0.08, 0.12))
    return ("cylinder", rng.uniform(0.022, 0.03), rng.uniform(0.09, 0.13))


def _half(shape: tuple) -> float:
    return shape[1] if shape[0] == "cylinder" else max(shape[0], shape[1]) / 2


def rack(world, rng: random.Random) -> tuple:
    bar_x, height = rng.uniform(0.40, 0.48), rng.uniform(0.10, 0.17)
    span, centre = rng.uniform(0.40, 0.55), rng.uniform(-0.30, 0.30)
    posts = [centre - span / 2, centre + span / 2]
    for name, y in zip(("post_left", "post_right"), posts):
        world.add_box(name, (0.03, 0.03, height), Pose.of((bar_x, y, height / 2)), kitchen.WALL, movable=False)
    world.add_box("bar", (0.03, span + 0.03, 0.03), Pose.of((bar_x, centre, height - 0.015)), kitchen.WALL,
                  movable=False)
    depth, width = rng.uniform(0.10, 0.14), rng.uniform(0.22, span - 0.08)
    x0 = bar_x + 0.06
    world.add_region("far", "counter", (x0, centre - width / 2), (min(x0 + depth, 0.68), centre + width / 2), BLUE)
    items: dict = {}
    taken: list[Footprint] = [(bar_x - 0.05, y - 0.05, bar_x + 0.05, y + 0.05) for y in posts]
    for name, shape, colour in (("box", _object(rng, 1.0), RED), ("can", _object(rng, 0.0), GREEN)):
        while True:
            x, y = rng.uniform(0.28, bar_x - 0.08), rng.uniform(-0.45, 0.45)
            r = _half(shape)
            spot = (x - r, y - r, x + r, y + r)
            if 0.30 <= (x * x + y * y) ** 0.5 <= 0.62 and all(_apart(spot, t, 0.06) for t in taken):
                break
        taken.append(spot)
        items[name] = (shape, colour, (x, y))
    return items, ["table", "far"], ("and", ("On", "box", "far"), ("On", "can", "far")), {}


def boxed(world, rng: random.Random) -> tuple:
    while True:
        bx, by = rng.uniform(0.50, 0.60), rng.uniform(-0.12, 0.12)
        radius, tall = rng.uniform(0.025, 0.035), rng.uniform(0.15, 0.20)
        thick_f, long_f = rng.uniform(0.05, 0.07), rng.uniform(0.14, 0.18)
        thick_s, long_s = rng.uniform(0.05, 0.07), rng.uniform(0.14, 0.18)
        gap_f, gap_s, side = rng.uniform(0.05, 0.07), rng.uniform(0.05, 0.07), rng.choice((1.0, -1.0))
        fx = bx - radius - gap_f - thick_f / 2
        sy = by + side * (radius + gap_s + thick_s / 2)
        front = (fx - thick_f / 2, by - long_f / 2, fx + thick_f / 2, by + long_f / 2)
        beside = (bx - long_s / 2, sy - thick_s / 2, bx + long_s / 2, sy + thick_s / 2)
        if _apart(front, beside, 0.01) and beside[2] < 0.68:
            break
    goal_side = rng.choice((1.0, -1.0))
    gx, gy = rng.uniform(0.30, 0.45), goal_side * rng.uniform(0.38, 0.45)
    world.add_region("goal", "counter", (gx, gy - 0.10), (gx + 0.20, gy + 0.10), GREEN)
    items = {"bottle": (("cylinder", radius, tall), BLUE, (bx, by)),
             "front": ((thick_f, long_f, rng.uniform(0.18, 0.22)), RED, (fx, by)),
             "side": ((long_s, thick_s, rng.uniform(0.18, 0.22)), RED, (bx, sy))}
    return items, ["table", "goal"], ("On", "bottle", "goal"), {"bottle": "side"}


def swap(world, rng: random.Random) -> tuple:
    pads, items = [], {}
    for name, colour, low, high in (("pad_a", RED, -0.45, -0.18), ("pad_b", GREEN, 0.18, 0.45)):
        size, x, y = rng.uniform(0.09, 0.12), rng.uniform(0.38, 0.56), rng.uniform(low, high)
        world.add_region(name, "counter", (x - size / 2, y - size / 2), (x + size / 2, y + size / 2), colour)
        pads.append((x, y))
    for name, colour, (x, y) in (("left", GREEN, pads[0]), ("right", RED, pads[1])):
        items[name] = (_object(rng, 0.6), colour, (x, y))
    goal = ("and", ("On", "left", "pad_b"), ("On", "right", "pad_a"))
    return items, ["table", "pad_a", "pad_b"], goal, {}


def variant(family: str, n: int) -> dict:
    """Variant ``n`` of ``family``: its world, streams and facts (see the module docstring)."""
    rng = random.Random(7000 + 100 * FAMILIES.index(family) + n)
    arrange = {"rack": rack, "boxed": boxed, "swap": swap}[family]
    return kitchen.build(f"{family}{n}", None, lambda world, _: arrange(world, rng))


problems = {f"{family}{n}": (lambda family=family, n=n: variant(family, n)) for family in FAMILIES for n in range(20)}
default = "boxed0"
