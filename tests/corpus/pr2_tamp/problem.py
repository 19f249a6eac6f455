"""PDDLStream's PR2 ``tamp`` example (``examples/pybullet/tamp``) with the robot seen from above,
built for tamp; its domain and stream files stay in ``../shared/pddlstream/pybullet_tamp``,
unchanged::

    tamp solve ../shared/pddlstream/pybullet_tamp/domain.pddl \\
               ../shared/pddlstream/pybullet_tamp/stream.pddl tests/corpus/pr2_tamp --problem packed

The geometry and the streams are in ``../pr2/world.py`` (``../pr2/problem.py`` is the same world
on the ``pr2`` example's domain). Problems: ``packed`` (five
blocks onto a small plate, top grasps), ``blocked`` (a green block onto the plate: the near one
is walled in and its blocker may go nowhere, so the far one must be fetched; the goal names no
block, only its type), ``unblock`` (the same, but the blocker may be set down on either table:
moving it costs less than the drive), ``wash`` (a cabbage cleaned at the sink, then cooked on
the stove: the domain's ``Type`` facts with its constants ``@sink`` and ``@stove``). As in
PDDLStream's run.py, ``Stackable`` holds only for the goal's blocks and surfaces (and the
blocker's tables in ``unblock``); picks and places cost 1, a base motion its distance.
"""
from tamp import import_problem

world = import_problem("../pr2/world.py", __file__)


def build(scene, stackable, goal, types=()):
    init = scene.init(stackable) + [("Type", b, t) for b, t in types]
    streams = dict(scene.streams(), Distance=world.distance)
    return {"init": init, "goal": goal, "streams": streams}


def packed(num=5):
    scene = world.packed(num)
    blocks = sorted(scene.blocks)
    return build(scene, {b: ["plate"] for b in blocks}, ("and",) + tuple(("On", b, "plate") for b in blocks))


def blocked(blocker_tables=()):
    scene = world.blocked()
    green = ("exists", ("?green",), ("and", ("On", "?green", "plate"), ("Type", "?green", "green")))
    stackable = {"green1": ["plate"], "green2": ["plate"], "red": list(blocker_tables)}
    return build(scene, stackable, green, types=[("green1", "green"), ("green2", "green")])


def wash():
    scene = world.kitchen()
    return build(scene, {"cabbage": ["table", "sink", "stove"]}, ("Cooked", "cabbage"),
                 types=[("sink", "@sink"), ("stove", "@stove")])


problems = {"packed": packed, "packed4": lambda: packed(4), "blocked": blocked,
            "unblock": lambda: blocked(("table1", "table2")), "wash": wash}
default = "packed"
