"""PDDLStream's ``kitchen`` example (a gripper making coffee: fill a cup at the faucet, pour
cream, scoop sugar with a spoon, stir, and set the cup on a coaster pushed to its place), built
for tamp; its domain and stream files stay in ``../shared/pddlstream/kitchen``, unchanged::

    tamp solve ../shared/pddlstream/kitchen/domain.pddl ../shared/pddlstream/kitchen/stream.pddl \\
               tests/corpus/kitchen/problem.py

PDDLStream's own ``run.py`` runs it with debug streams that return placeholder values; here
each stream returns a value that says what it is made from, so that a plan can be replayed by
rules: a gripper pose to grasp ``cup`` at ``pose`` is ``("grip", cup, pose, grasp)``, a motion
is ``("motion", pose, pose2)``, and so on. An object has one grasp, ``("grasp", object)``, which
every stream that makes grasps gives (the scoop's grasp of the spoon is the stirrer's). The
starting poses and the goal are PDDLStream's.
"""
ROBOT, CUP, COASTER = "gripper", "cup", "block"
BLOCK_GOAL = (-25.0, 0.0, 0.0)
START = {ROBOT: (0.0, 15.0, 0.0), CUP: (7.5, 0.0, 0.0), "sugar_cup": (-10.0, 0.0, 0.0),
         "cream_cup": (15.0, 0.0, 0.0), "spoon": (0.5, 0.5, 0.0), "stirrer": (20.0, 0.5, 0.0),
         COASTER: (-20.0, 0.0, 0.0)}
CUP_ON_BLOCK = 1.0  # a cup stacked on a block stands this much higher than the block


def grasp_of(obj):
    return ("grasp", obj)


def sample_motion(gripper, pose, pose2, fluents=()):
    yield (("motion", pose, pose2),)


def sample_push(gripper, block, pose3, pose4):
    yield (("push-from", block, pose3), ("push-to", block, pose4), ("push", block, pose3, pose4))


def sample_pour(gripper, cup, kettle, pose2):
    yield (grasp_of(cup), ("pour", cup, kettle, pose2), ("pour-control", cup, kettle, pose2))


def sample_stack(cup, block, pose2):
    yield ((pose2[0], pose2[1] + CUP_ON_BLOCK, pose2[2]),)


def sample_grasp_ctrl(gripper, cup, pose2, grasp):
    yield (("grip", cup, pose2, grasp), ("grip-control", cup, pose2, grasp))


def sample_grasp(obj):
    yield (grasp_of(obj),)


def sample_fill(gripper, cup, grasp):
    yield (("faucet", cup, grasp),)


def sample_scoop(gripper, spoon, kettle, pose3):
    yield (("scoop-in", kettle, pose3), ("scoop-out", kettle, pose3), grasp_of(spoon),
           ("scoop-control", spoon, kettle, pose3))


def sample_dump(gripper, spoon, grasp, kettle, pose2):
    yield (("dump-in", kettle, pose2), ("dump-out", kettle, pose2), ("dump-control", spoon, kettle, pose2))


def sample_stir(gripper, spoon, grasp, kettle, pose2):
    yield (("stir", kettle, pose2), ("stir-control", spoon, kettle, pose2))


streams = {"sample-motion": sample_motion, "sample-push": sample_push, "sample-pour": sample_pour,
           "sample-stack": sample_stack, "sample-grasp-ctrl": sample_grasp_ctrl,
           "sample-grasp-stirrer": sample_grasp, "sample-grasp-cup": sample_grasp, "sample-fill": sample_fill,
           "sample-scoop": sample_scoop, "sample-dump": sample_dump, "sample-stir": sample_stir}

init = [("IsPose", COASTER, BLOCK_GOAL), ("Empty", ROBOT), ("CanMove", ROBOT), ("HasSugar", "sugar_cup"),
        ("HasCream", "cream_cup"), ("IsPourable", "cream_cup"), ("Stackable", CUP, COASTER), ("Clear", COASTER)]
for name, pose in START.items():
    if "gripper" in name:
        init.append(("IsGripper", name))
    if "cup" in name:
        init.append(("IsCup", name))
    if "spoon" in name:
        init += [("IsSpoon", name), ("IsStirrer", name)]
    if "stirrer" in name:
        init.append(("IsStirrer", name))
    if "block" in name:
        init.append(("IsBlock", name))
    init += [("IsPose", name, pose), ("AtPose", name, pose), ("TableSupport", pose)]

goal = ("and", ("AtPose", COASTER, BLOCK_GOAL), ("On", CUP, COASTER), ("HasCoffee", CUP), ("HasCream", CUP),
        ("HasSugar", CUP), ("Mixed", CUP), ("Empty", ROBOT))
