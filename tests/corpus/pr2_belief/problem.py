"""PDDLStream's ``pr2_belief`` example (``examples/pybullet/pr2_belief``: a PR2 that must find
things before it can handle them) with the robot seen from above, built for tamp. Its domain and
stream files are not in ``../shared/pddlstream``: they come from a PDDLStream checkout (GPL-3.0,
read from there, never copied here)::

    tamp solve PDDLSTREAM/examples/pybullet/pr2_belief/domain.pddl \\
               PDDLSTREAM/examples/pybullet/pr2_belief/stream.pddl tests/corpus/pr2_belief/problem.py

The geometry is ``../pr2/world.py``'s kitchen (a cabbage on a table, a sink and a stove). As in
PDDLStream's ``get_localized_rooms``, only the room (the floor) is localized: the surfaces and the
cabbage are uncertain, each surface believed on the floor with probability 1 and the cabbage on
each of the three surfaces with 1/3. To ``localize`` a body on a surface, the surface must have
been scanned, and it costs the expected number of scans till the body is seen there
(``LocalizeCost``: 1/p, PDDLStream's ``revisit_mdp_cost``); ``scan`` needs the body in view from
the base (``VisRange``: 0.5-1.5 from it; a room is in view from anywhere), ``register`` the same
(``RegRange``), and ``pick`` a registered body. The plans are PDDLStream's determinized belief
plans: ``localize`` asserts the body is supported where it stands, by the surface named.
Problems: ``hold`` (hold the cabbage), ``registered`` (register it), ``sink`` (the cabbage on
the sink: PDDLStream's problem).
"""
from __future__ import annotations

import math
import random

from tamp import import_problem

world = import_problem("../pr2/world.py", __file__)

VIS_RANGE = (0.5, 1.5)
REG_RANGE = (0.5, 1.5)
ROOM = "floor"
TRIES = 40


def rnd_point(p):
    return (world.rnd(p[0]), world.rnd(p[1]))


def build(goal):
    scene = world.kitchen()
    surfaces = sorted(scene.surfaces)
    centre = {r: rnd_point(((x0 + x1) / 2, (y0 + y1) / 2)) for r, (x0, y0, x1, y1) in scene.surfaces.items()}
    centre[ROOM] = (0.5, 0.5)

    def in_range(limits):
        def test(o, p, bq):
            return o == ROOM or limits[0] <= math.dist(p, bq[:2]) <= limits[1]
        return test

    def sample_base(limits):
        def gen(o, p):
            while True:
                for _ in range(TRIES):
                    if o == ROOM:
                        x0, y0, x1, y1 = scene.limits
                        xy = (random.uniform(x0, x1), random.uniform(y0, y1))
                    else:
                        r, a = random.uniform(*limits), random.uniform(-math.pi, math.pi)
                        xy = (p[0] + r * math.cos(a), p[1] + r * math.sin(a))
                    xy = rnd_point(xy)
                    if scene.base_free(xy):
                        yield ((xy[0], xy[1], world.rnd(math.atan2(p[1] - xy[1], p[0] - xy[0]))),)
                        break
                else:
                    return
        return gen

    def inverse_visibility(o, p, bq):
        """The head's pan towards the target, from the base's heading (a room: a sweep round)."""
        if o == ROOM:
            yield (0.0, ("htraj", (-math.pi / 2, math.pi / 2)))
            return
        pan = world.rnd(math.remainder(math.atan2(p[1] - bq[1], p[0] - bq[0]) - bq[2], 2 * math.pi))
        yield (pan, ("htraj", (0.0, pan)))

    def sample_pose(o, r):
        if o in scene.blocks and r in scene.surfaces:
            yield from scene.sample_pose(o, r)

    init = [("CanMove",), ("BConf", scene.base), ("AtBConf", scene.base), ("Arm", "left"),
            ("Controllable", "left"), ("HandEmpty", "left"), ("Localized", ROOM)]
    init += [("=", (name,), 1.0) for name in ("MoveCost", "PickCost", "PlaceCost", "ScanCost", "RegisterCost")]
    init += [("Scannable", b) for b in [ROOM] + surfaces]
    for body, p in list(centre.items()) + list(scene.start.items()):
        init += [("Pose", body, p), ("AtPose", body, p), ("Observable", p)]
    for r in surfaces:  # each surface stands on the floor, believed so with probability 1
        init += [("Stackable", r, ROOM), ("=", ("LocalizeCost", ROOM, r), 1.0), ("Supported", r, centre[r], ROOM),
                 ("Uncertain", r)]
    for o, p in scene.start.items():  # each block believed on each surface with 1/3
        init += [("Graspable", o), ("Registerable", o), ("Uncertain", o)]
        for r in surfaces:
            init += [("Stackable", o, r), ("=", ("LocalizeCost", r, o), float(len(surfaces)))]
        init += [("Supported", o, p, r) for r, region in scene.surfaces.items()
                 if world.inside(scene.footprint(o, p), region)]
    streams = {"sample-pose": sample_pose, "sample-grasp": scene.sample_grasp,
               "inverse-kinematics": scene.inverse_kinematics, "plan-base-motion": scene.plan_base_motion,
               "test-vis-base": in_range(VIS_RANGE), "test-reg-base": in_range(REG_RANGE),
               "sample-vis-base": sample_base(VIS_RANGE), "sample-reg-base": sample_base(REG_RANGE),
               "inverse-visibility": inverse_visibility}
    return {"init": init, "goal": goal, "streams": streams}


problems = {"hold": lambda: build(("Holding", "left", "cabbage")),
            "registered": lambda: build(("Registered", "cabbage")),
            "sink": lambda: build(("On", "cabbage", "sink"))}
default = "sink"
