"""refuel: a tanker fills up at pumps until it carries what the depot needs, then delivers.

Written in the style of PDDLStream's ``cashpoint`` example (amounts as numbers that streams
compute; a two-output stream whose domain pairs every level with every stock; the goal reached
through a test on the last computed value), a style unlike tamp's own domains. Problems:

- ``top-up``: 10 in the tank, 30 needed, one pump with 60: one fill of 20 or more.
- ``two-pumps``: an empty tank, 70 needed, two pumps with 40 each: a fill at each pump at least.
- ``small``: amounts of at most 20, 50 needed, one pump with 100: three fills or more.
"""
from __future__ import annotations

import random

CAPACITY = 100.0
PROBLEMS = {  # start level, need, pump stocks, amount range
    "top-up": (10.0, 30.0, (60.0,), (5.0, 40.0)),
    "two-pumps": (0.0, 70.0, (40.0, 40.0), (5.0, 40.0)),
    "small": (0.0, 50.0, (100.0,), (5.0, 20.0)),
}


def build(name: str) -> dict:
    start, need, stocks, (low, high) = PROBLEMS[name]

    def s_amount():
        while True:
            yield (round(random.uniform(low, high), 1),)

    def pour(a, l1, s1):
        if l1 + a <= CAPACITY and s1 - a >= 0:
            yield (round(l1 + a, 1), round(s1 - a, 1))

    init = [("TankAt", "tanker", start), ("Level", start), ("Need", need)]
    objects = {"tanker": "truck"}
    for i, stock in enumerate(stocks):
        pump = f"pump{i + 1}"
        objects[pump] = "pump"
        init += [("PumpAt", pump, stock), ("Stock", stock)]
    return {"init": init, "goal": ("Delivered", "tanker"), "objects": objects,
            "streams": {"s-amount": s_amount, "pour": pour, "t-enough": lambda level, n: level >= n,
                        "Price": lambda a: a}}


problems = {name: (lambda name=name: build(name)) for name in PROBLEMS}
default = "two-pumps"
