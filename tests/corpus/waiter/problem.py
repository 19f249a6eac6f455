"""waiter: dishes on a counter (0 to 2) go to tables along a line, on a tray with two slots.

Problems: ``lunch`` (the soup and the bread to table t1, 6 to 7), ``dinner`` (the soup to t1,
the bread and the cake to t2, 8.8 to 10, where they fit side by side with 0.4 to spare). The
waiter reaches 0.5 either side of its base; ``s-spot`` draws a dish's pose on a table,
``s-reach`` a base within reach of a pose, ``t-cfree`` says two dishes do not overlap; a walk
costs twice its length plus 0.5, a dash 1 (and spills the soup).
"""
import random

WIDTH = {"soup": 0.4, "bread": 0.3, "cake": 0.5}
TABLES = {"counter": (0.0, 2.0), "t1": (6.0, 7.0), "t2": (8.8, 10.0)}
START = {"soup": 0.3, "bread": 1.0, "cake": 1.7}
REACH = 0.5


def build(want: dict) -> dict:
    def s_spot(dish, table):
        lo, hi = TABLES[table]
        half = WIDTH[dish] / 2
        while True:
            yield (round(random.uniform(lo + half, hi - half), 3),)

    def s_reach(dish, pose):
        while True:
            yield (round(min(10.0, max(0.0, pose + random.uniform(-REACH, REACH))), 3),)

    def t_cfree(dish, pose, other, pose2):
        return abs(pose - pose2) >= (WIDTH[dish] + WIDTH[other]) / 2

    def dist(x, y):
        return abs(x - y) * 2 + 0.5

    init = [("AtBase", 3.0), ("Base", 3.0), ("SlotFree", "s1"), ("SlotFree", "s2")]
    for dish, pose in START.items():
        init += [("Pose", dish, pose), ("AtPose", dish, pose), ("Spot", dish, pose, "counter")]
    goal = ("and",) + tuple(("Served", d, t) for d, t in want.items()) + \
        (("forall", ("?d - soup",), ("not", ("Spilled", "?d"))),)
    objects = {"soup": "soup", "bread": "dish", "cake": "dish", "t1": "table", "t2": "table",
               "s1": "slot", "s2": "slot"}
    return {"init": init, "goal": goal, "objects": objects,
            "streams": {"s-spot": s_spot, "s-reach": s_reach, "t-cfree": t_cfree, "Dist": dist}}


WANT = {"lunch": {"soup": "t1", "bread": "t1"}, "dinner": {"soup": "t1", "bread": "t2", "cake": "t2"}}
problems = {name: (lambda want=want: build(want)) for name, want in WANT.items()}
default = "lunch"
