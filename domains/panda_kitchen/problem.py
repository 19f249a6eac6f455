"""panda_kitchen: a Franka Panda at a kitchen counter, with PyBullet, Pinocchio and OMPL streams.

Problems (``tamp solve domains/panda_kitchen --problem NAME``):

``kitchen`` (the default): put the mustard into the blue region. The mustard
stands against the back wall with the cracker box right in front of it; the
mustard is grasped from the side (it is a tall bottle), and every side grasp
is blocked by the wall or by the cracker box, so the cracker box must be moved
first. Nothing in the domain says so: the planner finds it out.

``sort``: three boxes on the counter; the two red ones go into the red region,
the green one into the green region.

``mug``: a mug (a mesh from pybullet_data, scaled to 0.6) goes into the red region and a
bottle (a cylinder, grasped from the side) into the green one.

``rack``: a cup and a can (a cylinder, grasped from the side) go onto a far pad behind a
low rack: two posts and a bar across them at 15 cm; what the arm carries must pass over the bar.

``swap``: two boxes stand on two small pads, each holding one box; they trade pads, so one
of them must wait on the counter first.

``boxed``: a bottle (a cylinder, grasped from the side) stands 6 cm behind one box and 6 cm
beside another; it goes into the green region. With both boxes there, no side grasp of the
bottle is clear of them; with the front box gone, four are (moving the other one opens none).

``platform``: a tall box (18 cm) and a can go onto a 16 cm square region on top of a raised
platform (12 cm high), a region on a fixed body rather than on the counter.

``crossing``: ``boxed`` mirrored: the side box stands on the robot's right, and the goal region
is on the left, so the bottle is carried across in front of the robot.

``toys``: three objects loaded from pybullet_data's URDF files, a Jenga block, a Lego brick
(25 mm tall) and a 5 cm cube, go into a tray region; each is placed by its bounding box, and
grasped only from above (the hand would touch the counter in any side grasp).

``nursery``: a rubber duck and a teddy bear (meshes, stood upright: their files lay them on
their sides) and a 6 cm ball go into a basket. The duck's bounding box is 9.1 cm by 6.6 cm and
the bear's 8.4 by 7.1: the grasps are found on their collision shapes, not their boxes.

Units are metres and radians. The robot stands at the origin on the counter
top (z = 0); x points away from the robot.
"""
import math
import random
from typing import Callable

from tamp.streams import Conf, Panda, PickPlaceStreams, Pose, World, render_plan, replay
from tamp.streams.execution import describe_scene, plan_quality
from tamp.streams.geometry import quat_from_euler
from tamp.streams.kitchen import kitchen_commands, kitchen_streams
from tamp.streams.render import step_caption
from tamp.streams.placement import contained, resting_pose

START = Conf((0.0, -0.6, 0.0, -2.4, 0.0, 1.9, 0.785))
WOOD = (0.75, 0.6, 0.45, 1.0)
WALL = (0.85, 0.85, 0.8, 1.0)


def counter() -> tuple[World, Panda]:
    """The counter (1.0 x 1.4 m), the back wall along its far edge, the robot, the regions."""
    world = World()
    world.add_box("counter", (1.0, 1.4, 0.05), Pose.of((0.45, 0.0, -0.025)), WOOD, movable=False)
    world.add_box("wall", (0.04, 1.4, 0.5), Pose.of((0.72, 0.0, 0.25)), WALL, movable=False)
    robot = Panda(world, "panda", Pose())
    world.add_region("table", "counter", (0.25, -0.6), (0.70, 0.6))
    return world, robot


def layout(world: World, problem: str) -> tuple[dict, list[str], tuple, dict[str, str]]:
    """Add ``problem``'s regions and fixed furniture to ``world``; its items (name: (shape, colour,
    (x, y))), the regions the items may stand in, the goal and the grasp kind of each item."""
    red, green, blue = (0.9, 0.2, 0.2, 1.0), (0.2, 0.8, 0.2, 1.0), (0.2, 0.3, 0.9, 1.0)
    if problem == "kitchen":
        world.add_region("blue", "counter", (0.30, 0.30), (0.50, 0.50), blue)
        items = {"mustard": ((0.07, 0.07, 0.19), (0.95, 0.8, 0.1, 1.0), (0.655, -0.15)),
                 "cracker": ((0.06, 0.16, 0.21), (0.8, 0.15, 0.1, 1.0), (0.555, -0.15))}
        return items, ["table", "blue"], ("On", "mustard", "blue"), {"mustard": "side", "cracker": "top"}
    if problem == "rack":  # a far pad behind a low rack: two posts and a bar across at 15 cm
        for name, size, xyz in (("post_left", (0.03, 0.03, 0.15), (0.45, 0.10, 0.075)),
                                ("post_right", (0.03, 0.03, 0.15), (0.45, 0.60, 0.075)),
                                ("bar", (0.03, 0.53, 0.03), (0.45, 0.35, 0.135))):
            world.add_box(name, size, Pose.of(xyz), WALL, movable=False)
        world.add_region("far", "counter", (0.51, 0.18), (0.63, 0.52), blue)
        items = {"cup": ((0.05, 0.05, 0.10), red, (0.33, -0.15)),
                 "can": (("cylinder", 0.025, 0.12), green, (0.36, 0.05))}
        return items, ["table", "far"], ("and", ("On", "cup", "far"), ("On", "can", "far")), {}
    if problem == "boxed":  # a bottle boxed in by two blockers, in front of it and beside it (6 cm gaps)
        world.add_region("green", "counter", (0.30, -0.50), (0.50, -0.30), green)
        items = {"bottle": (("cylinder", 0.03, 0.18), blue, (0.55, 0.0)),
                 "front": ((0.06, 0.16, 0.20), red, (0.43, 0.0)),
                 "side": ((0.16, 0.06, 0.20), red, (0.55, 0.12))}
        return items, ["table", "green"], ("On", "bottle", "green"), {"bottle": "side"}
    if problem == "crossing":  # boxed, mirrored: the side box on the right, the goal region on the left
        world.add_region("green", "counter", (0.30, 0.30), (0.50, 0.50), green)
        items = {"bottle": (("cylinder", 0.03, 0.18), blue, (0.55, 0.0)),
                 "front": ((0.06, 0.16, 0.20), red, (0.43, 0.0)),
                 "side": ((0.16, 0.06, 0.20), red, (0.55, -0.12))}
        return items, ["table", "green"], ("On", "bottle", "green"), {"bottle": "side"}
    if problem == "platform":  # a raised platform (12 cm) on the left holds the goal: a tall box and a can
        world.add_box("platform", (0.20, 0.20, 0.12), Pose.of((0.45, 0.35, 0.06)), WALL, movable=False)
        world.add_region("top", "platform", (0.37, 0.27), (0.53, 0.43), blue)
        items = {"tall": ((0.05, 0.05, 0.18), red, (0.50, -0.10)),
                 "can": (("cylinder", 0.03, 0.10), green, (0.40, -0.25))}
        return items, ["table", "top"], ("and", ("On", "tall", "top"), ("On", "can", "top")), {}
    if problem == "toys":  # objects from pybullet_data's URDF files
        world.add_region("tray", "counter", (0.30, 0.25), (0.50, 0.45), blue)
        items = {"jenga": (("urdf", "jenga/jenga.urdf"), red, (0.50, -0.15)),
                 "lego": (("urdf", "lego/lego.urdf"), green, (0.40, 0.0)),
                 "cube": (("urdf", "cube_small.urdf"), green, (0.55, 0.10))}
        goal = ("and", ("On", "jenga", "tray"), ("On", "lego", "tray"), ("On", "cube", "tray"))
        return items, ["table", "tray"], goal, {}
    if problem == "nursery":  # curved mesh objects from pybullet_data, stood upright, into a basket
        world.add_region("basket", "counter", (0.30, 0.25), (0.50, 0.45), blue)
        standing = quat_from_euler(roll=math.pi / 2)  # the duck and the bear lie on their sides in their files
        items = {"duck": (("urdf", "duck_vhacd.urdf", standing), red, (0.50, -0.20)),
                 "teddy": (("urdf", "teddy_vhacd.urdf", standing), red, (0.42, 0.0)),
                 "ball": (("urdf", "sphere_small.urdf"), green, (0.58, 0.12))}
        goal = ("and", ("On", "duck", "basket"), ("On", "teddy", "basket"), ("On", "ball", "basket"))
        return items, ["table", "basket"], goal, {}
    if problem == "swap":  # two boxes on two pads that hold one box each trade places
        world.add_region("pad_a", "counter", (0.40, -0.35), (0.50, -0.25), red)
        world.add_region("pad_b", "counter", (0.40, 0.25), (0.50, 0.35), green)
        items = {"left": ((0.05, 0.05, 0.10), green, (0.45, -0.30)),
                 "right": ((0.05, 0.05, 0.10), red, (0.45, 0.30))}
        return items, ["table", "pad_a", "pad_b"], ("and", ("On", "left", "pad_b"), ("On", "right", "pad_a")), {}
    world.add_region("red", "counter", (0.30, 0.30), (0.50, 0.50), red)
    world.add_region("green", "counter", (0.30, -0.50), (0.50, -0.30), green)
    regions = ["table", "red", "green"]
    if problem == "sort":
        items = {"red1": ((0.05, 0.05, 0.10), (0.9, 0.1, 0.1, 1.0), (0.55, 0.0)),
                 "red2": ((0.05, 0.05, 0.10), (0.9, 0.1, 0.1, 1.0), (0.45, -0.4)),
                 "green1": ((0.05, 0.05, 0.10), (0.1, 0.8, 0.1, 1.0), (0.60, 0.35))}
        return items, regions, ("and", ("On", "red1", "red"), ("On", "red2", "red"), ("On", "green1", "green")), {}
    if problem == "mug":
        items = {"mug": (("mesh", "objects/mug.obj", "objects/mug_col.obj", 0.6), (0.95, 0.95, 0.9, 1.0), (0.55, 0.05)),
                 "bottle": (("cylinder", 0.025, 0.16), (0.2, 0.5, 0.9, 1.0), (0.45, -0.12))}
        return items, regions, ("and", ("On", "mug", "red"), ("On", "bottle", "green")), {"bottle": "side"}
    raise ValueError(problem)  # pragma: no cover - the problems dict lists the names


def build(problem: str, scene: Callable[[], tuple[World, Panda]] | None = None,
          arrange: Callable[[World, str], tuple] | None = None) -> dict:
    """The world, the streams and the facts of one problem. ``scene`` (default :func:`counter`)
    and ``arrange`` (default :func:`layout`) may be replaced by another problem.py's own
    (examples/random_layouts builds random layouts with them)."""
    world, robot = (scene or counter)()
    robot.set_conf(START)
    items, regions, goal, grasp_kinds = (arrange or layout)(world, problem)
    facts = [("Conf", START), ("AtConf", START), ("HandEmpty",), ("CanMove",)]
    on_goals = [goal] if goal[0] == "On" else list(goal[1:])
    keep_out: dict[str, list[str]] = {}
    for name, (shape, color, (x, y)) in items.items():
        if shape[0] == "urdf":  # a URDF from pybullet_data (turned as it stands), placed by its bounding box
            world.load_urdf(name, shape[1], Pose.of((x, y, 0.0), *shape[2:]), fixed=False)
        elif shape[0] == "mesh":  # a mesh from pybullet_data, scaled
            world.add_mesh(name, shape[1], Pose.of((x, y, 0.0)), collision=shape[2], scale=shape[3], color=color)
        elif shape[0] == "cylinder":
            world.add_cylinder(name, shape[1], shape[2], Pose.of((x, y, 0.0)), color)
        else:
            world.add_box(name, shape, Pose.of((x, y, 0.0)), color)
        pose = resting_pose(world, name, "table", x, y, 0.0)
        world.set_pose(name, pose)
        facts += [("Pose", name, pose), ("AtPose", name, pose)]
        # an item goes on the counter (the "table" region, which holds every other region) or into
        # the regions its goal names; one with no goal there is not offered the small regions:
        # a blocker set aside in the goal region only crowds it (boxed: the search tried to fit
        # both boxes and then the bottle into a 20 cm square, for hundreds of samples)
        wanted = {region for _, body, region in on_goals if body == name}
        facts += [("Stackable", name, r) for r in regions if r == "table" or r in wanted]
        # ...and set aside on the counter, it stays out of the other items' goal regions
        keep_out[name] = sorted({region for _, body, region in on_goals} - wanted)
    # the streams draw from their own generator, seeded from `tamp solve --seed`
    s = PickPlaceStreams(world, robot, seed=random.randrange(2 ** 31), grasp_kinds=grasp_kinds,
                         start=START, keep_out=keep_out)
    streams = kitchen_streams(s)
    objects = {name: "item" for name in items} | {r: "region" for r in regions}

    def goal_holds(w: World) -> bool:
        return all(contained(w, body, w.pose(body), region) for _, body, region in on_goals)

    replays: dict = {}

    def replayed(plan):
        """The replay report of ``plan`` in a fresh copy of the world (the last one is kept: the
        plan's statistics and its check share one replay)."""
        key = tuple(plan)
        if key not in replays:
            replays.clear()
            replays[key] = replay(world, robot.name, START, kitchen_commands(plan), goal_holds)
        return replays[key]

    def check(plan) -> list[str]:
        """Replay ``plan`` in a fresh copy of the world; the problems found (empty: the plan is good)."""
        report = replayed(plan)
        return list(report.problems) + ([] if report.goal_holds else ["the goal does not hold after the plan"])

    def plan_statistics(plan) -> dict:
        """The plan's duration, path length and motions, and its smallest clearance (metres)."""
        return {**plan_quality(kitchen_commands(plan)), "clearance_m": round(replayed(plan).clearance, 4)}

    def render(plan, path) -> str:
        """Draw the executed plan into ``path``: a .gif, a .png storyboard or an .html viewer."""
        with world.saved():
            robot.set_conf(START)
            captions = [step_caption(step.action, step.args) for step in plan]
            return str(render_plan(robot, kitchen_commands(plan), path, captions))

    return {"init": facts, "goal": goal, "streams": streams, "objects": objects, "check": check,
            "render": render, "statistics": s.statistics, "plan_statistics": plan_statistics,
            "scene": lambda: describe_scene(world, robot, START), "world": world}


problems = {name: (lambda name=name: build(name))
            for name in ("kitchen", "sort", "mug", "rack", "swap", "boxed", "crossing", "platform", "toys",
                         "nursery")}
default = "kitchen"  # each world is built only when its problem is chosen
