"""Random Panda layouts: problems written by no one, for measuring how tamp does on scenes it
was not tuned on. Layout ``rN`` (N = 0..99) is the panda_kitchen counter with

- the robot's base up to 0.1 m off the origin and turned by up to 0.4 rad,
- 1-2 goal regions (14-22 cm squares, centres 0.35-0.68 m from the base),
- 2-3 objects: boxes (4-6.5 cm wide, 8-18 cm tall, grasped from above or the side) and
  cylinders (2.5-3.5 cm radius, grasped from the side), 0.35-0.75 m from the base, outside
  the regions and 10 cm apart,
- a goal putting two or three of them into the regions,

all drawn from ``random.Random(1000 + N)``. Layouts r0-r39 are the ones measured while tamp was
tuned; r40-r99 were added later, untouched by any tuning. Layout ``cN`` (N = 0..19), *crowded*,
is drawn the same way from ``random.Random(5000 + N)`` but always puts three objects into one
goal region of 16-20 cm a side: a packing problem, where the first object placed can leave no
room for the others (c1 has no plan: one box stands beyond the arm's reach).

The domain and the streams are panda_kitchen's
(named below in ``DOMAIN_PDDL`` and ``STREAM_PDDL``, so the folder is enough)::

    tamp bench examples/random_layouts --algorithms adaptive --seeds 1 --max-time 30
    tamp solve examples/random_layouts --problem r7
    tamp solve examples/random_layouts --problem c4

Some layouts may have no plan at all (nothing checks that one exists).
"""
from __future__ import annotations

import math
import random

from tamp import import_problem
from tamp.streams import Panda, Pose, World

DOMAIN_PDDL = "../../domains/panda_kitchen/domain.pddl"  # read by tamp without running this file
STREAM_PDDL = "../../domains/panda_kitchen/stream.pddl"

kitchen = import_problem("../../domains/panda_kitchen/problem.py", __file__)  # its build() and layouts

COLOURS = ((0.9, 0.2, 0.2, 1.0), (0.2, 0.8, 0.2, 1.0), (0.2, 0.3, 0.9, 1.0))


def random_layout(n: int, crowded: bool = False) -> dict:
    """Layout ``n`` (``crowded``: layout ``cN``): its world, streams and facts (see the module docstring)."""
    rng = random.Random((5000 if crowded else 1000) + n)
    bx, by, yaw = rng.uniform(-0.1, 0.05), rng.uniform(-0.15, 0.15), rng.uniform(-0.4, 0.4)

    def within(x: float, y: float, low: float, high: float) -> bool:
        return low <= math.hypot(x - bx, y - by) <= high

    def scene() -> tuple[World, Panda]:
        world = World()
        world.add_box("counter", (1.0, 1.4, 0.05), Pose.of((0.45, 0.0, -0.025)), kitchen.WOOD, movable=False)
        world.add_box("wall", (0.04, 1.4, 0.5), Pose.of((0.72, 0.0, 0.25)), kitchen.WALL, movable=False)
        robot = Panda(world, "panda", Pose.from_xyz_yaw(bx, by, 0.0, yaw))
        world.add_region("table", "counter", (0.25, -0.6), (0.70, 0.6))
        return world, robot

    def arrange(world: World, _: str):
        regions: list[tuple[float, float, float, float]] = []
        wanted = 1 if crowded else rng.choice([1, 2])
        while len(regions) < wanted:
            w, h = (rng.uniform(0.16, 0.20), rng.uniform(0.16, 0.20)) if crowded else \
                (rng.uniform(0.14, 0.22), rng.uniform(0.14, 0.22))
            x, y = rng.uniform(0.28, 0.62 - w), rng.uniform(-0.55, 0.55 - h)
            if not within(x + w / 2, y + h / 2, 0.35, 0.68):
                continue
            if any(not (x + w < r[0] - 0.05 or r[2] + 0.05 < x or y + h < r[1] - 0.05 or r[3] + 0.05 < y)
                   for r in regions):
                continue
            regions.append((x, y, x + w, y + h))
        names = []
        for i, (x0, y0, x1, y1) in enumerate(regions):
            world.add_region(f"goal{i}", "counter", (x0, y0), (x1, y1), COLOURS[i])
            names.append(f"goal{i}")
        items, kinds, spots = {}, {}, []
        count = 3 if crowded else rng.choice([2, 3])
        while len(items) < count:
            x, y = rng.uniform(0.30, 0.66), rng.uniform(-0.5, 0.5)
            if not within(x, y, 0.35, 0.75) or any(math.hypot(x - a, y - b) < 0.10 for a, b in spots):
                continue
            if any(r[0] - 0.04 < x < r[2] + 0.04 and r[1] - 0.04 < y < r[3] + 0.04 for r in regions):
                continue
            spots.append((x, y))
            name = f"obj{len(items)}"
            if rng.random() < 0.35:
                height = rng.uniform(0.10, 0.18)
                items[name] = (("cylinder", rng.uniform(0.025, 0.035), height), COLOURS[2], (x, y))
                kinds[name] = "side"
            else:
                size = (rng.uniform(0.04, 0.065), rng.uniform(0.04, 0.065), rng.uniform(0.08, 0.18))
                items[name] = (size, COLOURS[0], (x, y))
        goals = [("On", name, rng.choice(names)) for name in items]
        if not crowded and len(goals) > 2 and rng.random() < 0.5:
            goals = goals[:2]
        return items, ["table"] + names, (goals[0] if len(goals) == 1 else ("and", *goals)), kinds

    return kitchen.build(f"{'c' if crowded else 'r'}{n}", scene, arrange)


problems = {f"r{n}": (lambda n=n: random_layout(n)) for n in range(100)} | \
    {f"c{n}": (lambda n=n: random_layout(n, crowded=True)) for n in range(20)}
default = "r0"
