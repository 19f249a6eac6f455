"""PDDLStream's retired ``pybullet/retired/pr2_rel`` domain (relative poses) with the robot seen
from above, built for tamp; its domain and stream files stay in
``../shared/pddlstream/pybullet_retired_pr2_rel``, unchanged (PDDLStream ships no run.py for it)::

    tamp solve ../shared/pddlstream/pybullet_retired_pr2_rel/domain.pddl \\
               ../shared/pddlstream/pybullet_retired_pr2_rel/stream.pddl tests/corpus/pr2_rel --problem serve

What the domain does unlike the other PR2 ones: an object's pose is relative to what it stands
on (``AtRelPose ?o ?rp ?o2``; a surface stands on the constant ``@world``), and its world pose is
a recursive derived predicate over ``TForm`` facts that ``compose-poses`` certifies from the
support's world pose; a held object's pose is its grasp, relative to the arm, so it has no
world pose while held, and what stands on it moves with it. Collisions are one external
predicate (``PoseCollision``), checked only where an object is set down (``Unsafe``); nothing
checks the arm or the base against objects. ``fry`` cooks what stands in a pan the robot holds.

The geometry and the base, grasp and IK samplers are ``../pr2/world.py``'s (top grasps). A
relative pose is the offset from the support's frame: a fixed surface's centre, or a movable
support's (the tray's, the pan's) pose. Two objects collide when their squares overlap and
neither holds the other (the cabbage lies inside the tray it stands on).
Problems: ``cook`` (the cabbage from the table onto the stove, cooked), ``fry`` (no stove: the
cabbage into the pan, the pan held, fried), ``serve`` (the cabbage onto the tray and the tray,
with the cabbage on it, onto the sink counter, clear of the mug that stands there).

``init`` states each object's world pose at the start (``WorldPose`` and ``TForm``, the facts
``compose-poses`` gives on its start pose), as a problem for PDDLStream would have to: only
``(not (Unsafe ...))`` reads the untouched mug's world pose, and an algorithm that calls a
stream only for facts a plan needs never composes it (PDDLStream's adaptive, and tamp's before
it called such streams on every real input, set the tray over the mug in about a third of the
runs). ``serve_unstated`` is ``serve`` without them.
"""
import random

from tamp import import_problem

world = import_problem("../pr2/world.py", __file__)
WORLD = "@world"
SUPPORTS = {"tray": 0.1, "pan": 0.07}  # movable objects others stand on: half widths


def centre(rect):
    return (world.rnd((rect[0] + rect[2]) / 2), world.rnd((rect[1] + rect[3]) / 2))


def kitchen(objects):
    """The pr2 kitchen (a table, a sink counter north, a stove counter east) with ``objects``:
    name -> (half width, world pose)."""
    base = world.kitchen()
    return world.Scene(tables=base.tables, surfaces=base.surfaces, walls=(),
                       blocks={o: h for o, (h, _) in objects.items()}, start={o: p for o, (_, p) in objects.items()},
                       base=base.base, limits=base.limits, grasp="top")


class Rel:
    """The streams of the relative-pose domain over one scene."""

    def __init__(self, scene, on: dict, stackable: dict) -> None:
        self.scene, self.on = scene, on  # object -> what it stands on at the start
        self.stackable = {(o, r) for o, rs in stackable.items() for r in rs}

    def frame(self, r):
        return centre(self.scene.surfaces[r])

    def sample_pose(self, o, r):
        h = self.scene.blocks[o]
        if r in self.scene.surfaces:
            fx, fy = self.frame(r)
            for (p,) in self.scene.sample_pose(o, r):
                yield ((world.rnd(p[0] - fx), world.rnd(p[1] - fy)),)
            return
        room = self.scene.blocks[r] - h - world.MARGIN
        if room < 0:
            return
        while True:
            yield ((world.rnd(random.uniform(-room, room)), world.rnd(random.uniform(-room, room))),)

    def sample_grasp(self, a, o):
        for (g,) in self.scene.sample_grasp(o):
            yield (g,)

    def inverse_kinematics(self, o, p, g, a):
        for base, traj in self.scene.inverse_kinematics(a, o, p, g):
            yield (base, traj)

    def arm_motion(self, a, o, p, g, bq, aq):
        yield (aq,)  # the IK's arm trajectory, out to the object and back

    def plan_base_motion(self, q1, q2):
        return self.scene.plan_base_motion(q1, q2)

    def compose(self, o1, p1, o2, rp):
        yield ((world.rnd(p1[0] + rp[0]), world.rnd(p1[1] + rp[1])),)

    def holds(self, outer, p_out, inner, p_in) -> bool:
        ho, hi = self.scene.blocks[outer], self.scene.blocks[inner]
        return ho > hi and abs(p_in[0] - p_out[0]) <= ho - hi + 1e-9 and abs(p_in[1] - p_out[1]) <= ho - hi + 1e-9

    def pose_collision(self, b1, p1, b2, p2) -> bool:
        """Whether ``b1`` set down at ``p1`` meets ``b2`` at ``p2``: their squares overlap, unless
        ``b1`` goes into ``b2`` and may stand on it (the cabbage into the tray; not the tray
        over the mug)."""
        if b1 == b2 or ((b1, b2) in self.stackable and self.holds(b2, p2, b1, p1)):
            return False
        return world.overlap(self.scene.footprint(b1, p1), self.scene.footprint(b2, p2))

    def streams(self) -> dict:
        return {"sample-pose": self.sample_pose, "sample-grasp": self.sample_grasp,
                "inverse-kinematics": self.inverse_kinematics, "plan-base-motion": self.plan_base_motion,
                "plan-pick-motion": self.arm_motion, "plan-place-motion": self.arm_motion,
                "compose-poses": self.compose, "PoseCollision": self.pose_collision, "Distance": world.distance}

    def init(self, stackable, stoves=("stove",), pans=(), world_poses=True) -> list:
        scene = self.scene
        facts = [("CanMove",), ("BConf", scene.base), ("AtBConf", scene.base), ("Arm", "left"),
                 ("Controllable", "left"), ("HandEmpty", "left"), ("Sink", "sink")]
        facts += [("Stove", s) for s in stoves] + [("Pan", p) for p in pans]
        for r in scene.surfaces:
            c = self.frame(r)
            facts += [("RelPose", r, c, WORLD), ("AtRelPose", r, c, WORLD), ("WorldPose", r, c)]
        for o, p in scene.start.items():
            s = self.on[o]
            f = self.frame(s) if s in scene.surfaces else scene.start[s]
            rp = (world.rnd(p[0] - f[0]), world.rnd(p[1] - f[1]))
            facts += [("Graspable", o), ("RelPose", o, rp, s), ("AtRelPose", o, rp, s)]
            if world_poses:  # what compose-poses gives on the start's poses (see the module's text)
                facts += [("WorldPose", o, p), ("TForm", o, p, rp, s, f)]
        facts += [("Stackable", o, r) for o, rs in stackable.items() for r in rs]
        return facts


def build(objects, on, stackable, goal, stoves=("stove",), pans=(), world_poses=True):
    rel = Rel(kitchen(objects), on, stackable)
    return {"init": rel.init(stackable, stoves, pans, world_poses), "goal": goal, "streams": rel.streams(), "rel": rel}


def cook():
    return build({"cabbage": (0.04, (0.0, 0.3))}, {"cabbage": "table"},
                 {"cabbage": ["table", "stove"]}, ("Cooked", "cabbage"))


def fry():
    return build({"cabbage": (0.04, (0.0, 0.3)), "pan": (SUPPORTS["pan"], (0.0, -0.3))},
                 {"cabbage": "table", "pan": "table"}, {"cabbage": ["table", "pan"], "pan": ["table"]},
                 ("Cooked", "cabbage"), stoves=(), pans=("pan",))


def serve(world_poses=True):
    return build({"cabbage": (0.04, (0.0, 0.3)), "tray": (SUPPORTS["tray"], (0.0, -0.3)),
                  "mug": (0.04, (-0.12, 1.9))},
                 {"cabbage": "table", "tray": "table", "mug": "sink"},
                 {"cabbage": ["table", "tray"], "tray": ["table", "sink"]},
                 ("and", ("On", "tray", "sink"), ("On", "cabbage", "tray")), world_poses=world_poses)


problems = {"cook": cook, "fry": fry, "serve": serve, "serve_unstated": lambda: serve(world_poses=False)}
default = "serve"
