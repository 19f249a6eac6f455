"""relay: parcels carried along a road (0 to 12) to its far end (8 or beyond), a cart and a
drone in turn: a cart drives a parcel from where it landed (or starts), a drone flies it on from
where a cart stopped. Carts: ``van`` drives 0.5 to 2 ahead, ``bike`` 0.5 to 1.2; drones: ``hawk``
flies 1 to 3 ahead, ``dove`` 0.5 to 2. A drone never lands in the pond (a test), and after a
flight it must recharge (cost 1) before it flies again; a drive or a flight costs its length.
Problems: ``one`` (a parcel, every carrier), ``two`` (two parcels, one cart and one drone),
``pond`` (one parcel, a wide pond, every carrier).
"""
import random

CARTS = {"van": (0.5, 2.0), "bike": (0.5, 1.2)}
DRONES = {"hawk": (1.0, 3.0), "dove": (0.5, 2.0)}
FAR = 8.0

PROBLEMS = {  # parcels, carts, drones, pond
    "one": (("p1",), ("van", "bike"), ("hawk", "dove"), (4.0, 5.0)),
    "two": (("p1", "p2"), ("van",), ("hawk",), (4.0, 5.0)),
    "pond": (("p1",), ("van", "bike"), ("hawk", "dove"), (3.5, 5.5)),
}


def ahead(p: float, reach: tuple[float, float]):
    while True:
        yield (round(p + random.uniform(*reach), 3),)


def build(name: str) -> dict:
    parcels, carts, drones, pond = PROBLEMS[name]
    init = []
    for x in parcels:
        init += [("At", x, 0.0), ("Landed", x, 0.0), ("Stop", x, 0.0)]
    init.append(("Spot", 0.0))
    objects = {**{x: "parcel" for x in parcels}, **{c: "cart" for c in carts}, **{d: "drone" for d in drones}}
    streams = {
        "s-drive": lambda x, c, p: ahead(p, CARTS[c]),
        "s-fly": lambda x, d, p: ahead(p, DRONES[d]),
        "t-dry": lambda x, q: not (pond[0] <= q <= pond[1]),
        "t-far": lambda x, q: q >= FAR,
        "Gap": lambda p, q: abs(q - p),
    }
    goal = ("forall", ("?x - parcel",), ("Delivered", "?x"))
    return {"init": init, "goal": goal, "objects": objects, "streams": streams}


problems = {name: (lambda name=name: build(name)) for name in PROBLEMS}
default = "one"
