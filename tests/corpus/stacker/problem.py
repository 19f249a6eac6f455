"""stacker: blocks of different widths (height 1) on a table 0 to 8, seen from the side.

A pose is ``(x, z)``: the block's centre and its bottom. ``s-table`` draws a pose on the table,
``s-stack`` one on top of a block at a given pose (the centre over the support's top),
``t-cfree`` says two blocks do not overlap (touching is allowed); a pick costs 1, a place
``1 + z``. Problems: ``tower`` (a on b on c; a starts on c), ``above`` (a above c but not on it:
something must go between), ``crowded`` (the wide c onto the narrow a, whose neighbour b carries
d at c's height), ``reverse`` (a tower of four turned upside down: d under c under b under a
becomes a under b under c under d), ``reverse5`` and ``reverse6`` (the same with five and six
blocks: a pose sampled on a pose sampled on a pose, five or six deep).
"""
import random

WIDTH = {"a": 1.0, "b": 1.6, "c": 2.0, "d": 0.6, "e": 1.2, "f": 0.8}
TABLE = (0.0, 8.0)

# each problem: where each block starts (x, and what it stands on), and the goal
START = {
    "tower": {"c": (2.0, "floor"), "a": (2.3, "c"), "b": (6.0, "floor")},
    "above": {"a": (1.0, "floor"), "b": (3.5, "floor"), "c": (6.5, "floor")},
    "crowded": {"a": (3.0, "floor"), "b": (4.35, "floor"), "d": (4.15, "b"), "c": (7.0, "floor")},
    "reverse": {"d": (1.0, "floor"), "c": (1.2, "d"), "b": (1.1, "c"), "a": (1.0, "b")},
    "reverse5": {"e": (1.0, "floor"), "d": (1.1, "e"), "c": (1.2, "d"), "b": (1.1, "c"), "a": (1.0, "b")},
    "reverse6": {"f": (1.0, "floor"), "e": (1.1, "f"), "d": (1.1, "e"), "c": (1.2, "d"), "b": (1.1, "c"),
                 "a": (1.0, "b")},
}
GOAL = {
    "tower": ("and", ("On", "a", "b"), ("On", "b", "c")),
    "above": ("and", ("Above", "a", "c"), ("not", ("On", "a", "c"))),
    "crowded": ("On", "c", "a"),
    "reverse": ("and", ("On", "d", "c"), ("On", "c", "b"), ("On", "b", "a")),
    "reverse5": ("and", ("On", "e", "d"), ("On", "d", "c"), ("On", "c", "b"), ("On", "b", "a")),
    "reverse6": ("and", ("On", "f", "e"), ("On", "e", "d"), ("On", "d", "c"), ("On", "c", "b"), ("On", "b", "a")),
}


def overlap(b, p, c, q) -> bool:
    """Whether blocks ``b`` at ``p`` and ``c`` at ``q`` overlap (their interiors meet)."""
    return abs(p[0] - q[0]) < (WIDTH[b] + WIDTH[c]) / 2 - 1e-9 and abs(p[1] - q[1]) < 1 - 1e-9


def build(name: str) -> dict:
    def s_table(b):
        half = WIDTH[b] / 2
        while True:
            yield ((round(random.uniform(TABLE[0] + half, TABLE[1] - half), 3), 0.0),)

    def s_stack(b, s, q):
        if b == s:
            return
        half = WIDTH[s] / 2
        while True:
            yield ((round(q[0] + random.uniform(-half, half), 3), q[1] + 1.0),)

    def t_cfree(b, p, c, q):
        return b == c or not overlap(b, p, c, q)

    def lift(b, p):
        return 1.0 + p[1]

    init = [("HandEmpty",)]
    poses = {}
    for b, (x, support) in START[name].items():  # supports are listed before what stands on them
        p = (x, 0.0 if support == "floor" else poses[support][1] + 1.0)
        poses[b] = p
        init += [("Pose", b, p), ("AtPose", b, p), ("On", b, support)]
        init.append(("OnTable", b, p) if support == "floor" else ("Rests", b, p, support, poses[support]))
    objects = {b: "block" for b in START[name]}
    return {"init": init, "goal": GOAL[name], "objects": objects,
            "streams": {"s-table": s_table, "s-stack": s_stack, "t-cfree": t_cfree, "Lift": lift}}


problems = {name: (lambda name=name: build(name)) for name in START}
default = "tower"
