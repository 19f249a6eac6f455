"""rooms: a corridor [0, 30] of rooms that overlap at their doors; the robot drives only inside
one room at a time, so leaving a room needs a waypoint that lies in two rooms (a door).

Rooms: kitchen [0, 10], hall [9, 21], office [20, 30]. A parcel's pose is its position; the
robot reaches a parcel standing exactly on it. Problems: ``next`` (a parcel from the kitchen to
the hall) and ``across`` (two parcels: kitchen -> office and office -> kitchen).
"""
import random

ROOMS = {"kitchen": (0.0, 10.0), "hall": (9.0, 21.0), "office": (20.0, 30.0)}


def place(parcel, room):
    lo, hi = ROOMS[room]
    while True:
        yield (round(random.uniform(lo + 0.5, hi - 0.5), 3),)


def reach(parcel, pose):
    yield (pose,)


def waypoint(room):
    lo, hi = ROOMS[room]
    while True:
        yield (round(random.uniform(lo, hi), 3),)


def in_room(q, room):
    lo, hi = ROOMS[room]
    return lo <= q <= hi


def motion(q1, q2, room):
    yield ((q1, q2),)


def length(traj):
    return abs(traj[1] - traj[0])


streams = {"s-place": place, "s-reach": reach, "s-waypoint": waypoint, "t-inroom": in_room,
           "s-motion": motion, "Length": length}


def build(parcels, targets, start=2.0):
    init = [("=", ("PickCost",), 1.0), ("=", ("PlaceCost",), 2.0), ("Conf", start), ("At", start), ("Free",)]
    for parcel, pose in parcels.items():
        init += [("Pose", parcel, pose), ("AtPose", parcel, pose)]
    init += [("Target", parcel, room) for parcel, room in targets.items()]
    objects = {r: "room" for r in ROOMS} | {p: "parcel" for p in parcels}
    goal = ("and", ("forall", ("?o - parcel",), ("Delivered", "?o")), ("At", start))
    return {"init": init, "goal": goal, "objects": objects}


problems = {
    "next": lambda: build({"box": 4.0}, {"box": "hall"}),
    "across": lambda: build({"box": 4.0, "crate": 25.0}, {"box": "office", "crate": "kitchen"}),
}
default = "next"
