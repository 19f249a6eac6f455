"""PDDLStream's ``pr2`` example (``examples/pybullet/pr2``) with the robot seen from above, built
for tamp; its domain and stream files stay in ``../shared/pddlstream/pybullet_pr2``, unchanged::

    tamp solve ../shared/pddlstream/pybullet_pr2/domain.pddl \\
               ../shared/pddlstream/pybullet_pr2/stream.pddl tests/corpus/pr2/problem.py --problem cook

The geometry and the streams are in ``world.py`` beside this file (``../pr2_tamp/problem.py`` is
the same world on the ``tamp`` example's domain). This domain names sinks and stoves by the
predicates ``Sink`` and ``Stove``, charges a base motion its path length (``MoveCost`` of the
trajectory), and has every block stackable on every surface, as PDDLStream's run.py does.
Problems, after PDDLStream's ``pr2_problems``: ``cook`` (clean the cabbage at the sink, cook it
on the stove, and bring the base back where it started), ``clean`` (only clean it), ``hold``
(hold it), ``stack`` (two blocks from the table onto the stove counter, top grasps).
"""
import world


def build(scene, goal, sinks=(), stoves=()):
    surfaces = sorted(scene.surfaces)
    init = scene.init({b: surfaces for b in scene.blocks})
    init += [("Sink", s) for s in sinks] + [("Stove", s) for s in stoves]
    streams = dict(scene.streams(), MoveCost=world.path_length)
    return {"init": init, "goal": goal, "streams": streams}


def cook():
    scene = world.kitchen()
    return build(scene, ("and", ("Cooked", "cabbage"), ("AtBConf", scene.base)), sinks=["sink"], stoves=["stove"])


def clean():
    return build(world.kitchen(), ("Cleaned", "cabbage"), sinks=["sink"], stoves=["stove"])


def hold():
    return build(world.kitchen(), ("Holding", "left", "cabbage"), sinks=["sink"], stoves=["stove"])


def stack():
    scene = world.packed(2)
    return build(scene, ("and", ("On", "b0", "plate"), ("On", "b1", "plate")))


problems = {"cook": cook, "clean": clean, "hold": hold, "stack": stack}
default = "cook"
