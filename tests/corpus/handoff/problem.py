"""handoff: the table is x in [-10, 10]; the left gripper reaches [-10, 1], the right one [-1, 10].
Items are 1 wide. The middle region [-1, 1] is where both reach.

``cross``: the cup at -7 must end on the shelf [6, 9]. ``blocked``: the same, but the plate
stands at 0, in the middle, and leaves no room to hand the cup over: it must be moved first.
Goals also ask both grippers to be empty at the end (a forall over the grippers).
"""
import random

REACH = {"left": (-10.0, 1.0), "right": (-1.0, 10.0)}
REGIONS = {"table": (-10.0, 10.0), "middle": (-1.0, 1.0), "shelf": (6.0, 9.0)}
WIDTH = 1.0


def put(item, region):
    lo, hi = REGIONS[region]
    while True:
        yield (round(random.uniform(lo + WIDTH / 2, hi - WIDTH / 2), 3),)


def reach(gripper, item, pose):
    lo, hi = REACH[gripper]
    return lo <= pose <= hi


def overlap(i, p, j, q):
    return i != j and abs(p - q) < WIDTH


streams = {"s-put": put, "t-reach": reach, "t-overlap": overlap}


def build(items, goal_region="shelf"):
    init = [("Empty", "left"), ("Empty", "right")]
    for item, x in items.items():
        init += [("Pose", item, x), ("On", item, x)]
    objects = {"left": "gripper", "right": "gripper", "cup": "item", "plate": "item"} | {r: "region" for r in REGIONS}
    goal = ("and", ("exists", ("?p",), ("and", ("On", "cup", "?p"), ("Within", "cup", "?p", goal_region))),
            ("forall", ("?g - gripper",), ("Empty", "?g")))
    return {"init": init, "goal": goal, "objects": objects}


problems = {"cross": lambda: build({"cup": -7.0}), "blocked": lambda: build({"cup": -7.0, "plate": 0.0})}
default = "blocked"
