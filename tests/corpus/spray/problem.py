"""spray: target spots on a line, a robot that sprays with one of two nozzles (a narrow one,
radius 0.6, and a wide one, radius 1.6). A spray paints every unmasked target within the
nozzle's radius of the aim point. Problems:

- ``row``: spots at 0, 1, 2, 3; the wide nozzle paints them in two passes, or one aimed at 1.5;
- ``masked``: spot 2 is masked (it must be unmasked first, at cost 2) and spot 5 stands apart.

The goal: every target painted (a ``forall``/``imply``). ``s-aim`` draws aim points near a spot
(the spot itself first); travel costs the distance.
"""
import random

RADIUS = {"narrow": 0.6, "wide": 1.6}
SPOTS = {"row": {"s0": 0.0, "s1": 1.0, "s2": 2.0, "s3": 3.0},
         "masked": {"s0": 0.0, "s1": 1.0, "s2": 2.0, "s5": 5.0}}
MASKED = {"row": (), "masked": ("s2",)}
START = -2.0


def build(name: str):
    spots = SPOTS[name]

    def s_aim(nozzle, spot):
        yield (spots[spot],)
        while True:
            yield (round(spots[spot] + random.uniform(-RADIUS[nozzle], RADIUS[nozzle]), 4),)

    def covers(q, nozzle, spot):
        return abs(spots[spot] - q) <= RADIUS[nozzle]

    def travel(q1, q2):
        return abs(q2 - q1)

    init = [("Conf", START), ("AtConf", START)] + [("Nozzle", n) for n in RADIUS]
    init += [("Target", s) for s in spots] + [("Masked", s) for s in MASKED[name]]
    goal = ("forall", ("?s - spot",), ("imply", ("Target", "?s"), ("Painted", "?s")))
    objects = {**{s: "spot" for s in spots}, **{n: "nozzle" for n in RADIUS}}
    streams = {"s-aim": s_aim, "Covers": covers, "Travel": travel}
    return {"init": init, "goal": goal, "objects": objects, "streams": streams}


problems = {name: (lambda n=name: build(n)) for name in SPOTS}
default = "row"
