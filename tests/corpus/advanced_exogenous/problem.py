"""PDDLStream's ``advanced/exogenous`` example, built for tamp; its domain and stream files stay in
``../shared/pddlstream/advanced_exogenous``, unchanged::

    tamp solve ../shared/pddlstream/advanced_exogenous/domain.pddl \\
               ../shared/pddlstream/advanced_exogenous/stream.pddl tests/corpus/advanced_exogenous/problem.py

A block stands at a pose no one has seen yet (a latent value, as in PDDLStream's ``run.py``).
``inv-kin``'s ``:domain`` has ``(Observable ?p)``, which only the action ``phone`` makes true: a
conditional (exogenous) stream. It is called on the pose and answers a conf derived from the
latent pose, but its ``Kin`` and ``Conf`` facts hold only once the pose is observable, and so do
the ``Motion`` facts of ``motion`` on that conf. A plan must phone before it moves and picks.
Problems: ``latent`` (PDDLStream's run.py), ``seen`` (the pose is known and observable from the
start: no phone is needed).
"""
from __future__ import annotations

from dataclasses import dataclass


class Latent:
    """A value not known yet."""


@dataclass(frozen=True)
class Uncertain(Latent):
    mode: tuple | None = None

    def __repr__(self) -> str:
        return f"L({self.mode})"


@dataclass(frozen=True)
class Derived(Latent):
    """A value computed from latent ones: ``fn`` on ``inputs``, once they are known."""

    fn: str
    inputs: tuple

    def __repr__(self) -> str:
        return f"{self.fn}({', '.join(map(repr, self.inputs))})"


def inv_kin(p):
    if isinstance(p, Latent):
        return (Derived("inv_kin", (p,)),)
    return ((p[0], p[1] + 1.0),)


def motion(q1, q2):
    if isinstance(q1, Latent) or isinstance(q2, Latent):
        return (Derived("motion", (q1, q2)),)
    return ((q1, q2),)


def build(name: str) -> dict:
    block, conf = "block1", (0.0, 1.0)
    pose = Uncertain() if name == "latent" else (1.0, 0.0)
    init = [("Initial",), ("Conf", conf), ("AtConf", conf), ("HandEmpty",),
            ("Block", block), ("Pose", pose), ("AtPose", block, pose)]
    if name == "seen":
        init.append(("Observable", pose))
    return {"init": init, "goal": ("Holding", block),
            "streams": {"inv-kin": lambda p: [inv_kin(p)], "motion": lambda q1, q2: [motion(q1, q2)]}}


problems = {"latent": lambda: build("latent"), "seen": lambda: build("seen")}
default = "latent"
