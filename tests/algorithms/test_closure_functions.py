"""The optimistic closure's cost-function values: 0 on stand-ins wherever the function's domain
holds, the real value (not 0) where the function was evaluated, kept across closures."""
from __future__ import annotations

from itertools import product

from tamp import TampProblem

DOMAIN = """
(define (domain walk)
  (:requirements :strips :action-costs)
  (:predicates (Conf ?q) (At ?q) (Seen ?q))
  (:functions (total-cost) - number (Dist ?a ?b) - number)
  (:action move :parameters (?a ?b)
    :precondition (and (Conf ?a) (Conf ?b) (At ?a))
    :effect (and (At ?b) (Seen ?b) (not (At ?a)) (increase (total-cost) (Dist ?a ?b)))))
"""

STREAMS = """
(define (stream walk)
  (:stream sample-conf :inputs (?q) :domain (Conf ?q) :outputs (?r) :certified (Conf ?r))
  (:function (Dist ?a ?b) (and (Conf ?a) (Conf ?b))))
"""


def walk() -> TampProblem:
    def sample(q):
        k = 0
        while True:
            k += 1
            yield (f"{q}.{k}",)

    return TampProblem.from_python(DOMAIN, STREAMS, [("Conf", "q0"), ("At", "q0")], ("Seen", "q9"),
                                   {"sample-conf": sample, "Dist": lambda a, b: 1.0 + len(a) + len(b)},
                                   objects={"q9": "object"})


def expected(closure, runtime, stand_in) -> set[tuple[str, ...]]:
    """The keys a closure must give 0: both confs in it, and a stand-in among them or not evaluated."""
    confs = sorted({f[1] for f in closure.facts | set(runtime.facts) if f[0] == "conf"})
    keys = set()
    for a, b in product(confs, confs):
        inst = runtime.instances.get(("dist", (a, b)))
        if stand_in(a) or stand_in(b) or inst is None or not inst.exhausted:
            keys.add(("dist", a, b))
    return keys


def test_function_values_on_stand_ins_are_zero_where_the_domain_holds_and_real_values_are_kept() -> None:
    from tamp.algorithms.optimistic import StandIns, optimistic_closure
    from tamp.algorithms.runtime import StreamRuntime

    runtime = StreamRuntime(walk())
    try:
        decl = {d.name: d for d in runtime.decls}
        stand_ins = StandIns()
        first = optimistic_closure(runtime, stand_ins, 2, {})
        keys = expected(first, runtime, stand_ins.is_stand_in)
        assert ("dist", "q0", "q0") in keys  # not evaluated yet: assumed 0
        assert any(k[1].startswith("@") and k[2].startswith("@") for k in keys)  # a pair of stand-ins
        assert keys <= set(first.values) and all(first.values[k] == 0.0 for k in keys)

        # a real conf, and the function evaluated on every real pair: those keep their real values
        runtime.call(runtime.get_instance(decl["sample-conf"], ("q0",)))
        real = sorted({f[1] for f in runtime.facts if f[0] == "conf"})
        assert len(real) == 2
        for a, b in product(real, real):
            runtime.call(runtime.get_instance(decl["dist"], (a, b)))
        second = optimistic_closure(runtime, stand_ins, 3, {})
        keys = expected(second, runtime, stand_ins.is_stand_in)
        new_conf = real[1]
        assert any(new_conf in k and any(x.startswith("@") for x in k[1:]) for k in keys)  # the new conf's pairs
        assert keys <= set(second.values) and all(second.values[k] == 0.0 for k in keys)
        for a, b in product(real, real):  # evaluated: never overwritten by an optimistic 0
            assert ("dist", a, b) not in second.values
    finally:
        runtime.close()


def test_a_solve_pays_the_real_distances() -> None:
    """Costs still come from the function over real confs: of two goals, the cheaper move."""
    import tamp

    problem = TampProblem.from_python(DOMAIN, STREAMS, [("Conf", "q0"), ("Conf", "a"), ("Conf", "bb"), ("At", "q0")],
                                      ("or", ("Seen", "a"), ("Seen", "bb")),
                                      {"sample-conf": lambda q: iter(()), "Dist": lambda x, y: float(len(y))})
    solution = tamp.solve(problem, seed=0)
    assert solution.solved
    assert [(s.action, s.args) for s in solution.plan] == [("move", ("q0", "a"))]
    assert solution.cost == 1.0


def test_product_inputs_give_the_generic_bindings_in_the_same_order() -> None:
    """The product path for domains like ``(Conf ?q1) (Conf ?q2)`` lists the same inputs, in the
    same order, as the generic semi-naive join, on a first pass and on later passes (new facts
    of one atom or of both), with three atoms, and with the params in another order."""
    import random as rnd

    from tamp.algorithms.matching import FactIndex
    from tamp.algorithms.matching import new_bindings
    from tamp.algorithms.optimistic import _independent, _product_inputs
    from tamp.pddl.formulas import Atom

    shapes = [
        ((Atom("conf", ("?a",)), Atom("conf", ("?b",))), ("?a", "?b")),
        ((Atom("conf", ("?a",)), Atom("conf", ("?b",))), ("?b", "?a")),
        ((Atom("pose", ("?o", "?p")), Atom("conf", ("?q",)), Atom("traj", ("?t",))), ("?q", "?o", "?t", "?p")),
    ]
    assert not _independent((Atom("conf", ("?a",)), Atom("kin", ("?a", "?b"))))  # shared variable
    assert not _independent((Atom("pose", ("?o", "?o")),))  # a repeat
    draw = rnd.Random(3)
    sizes: list[int] = []
    for atoms, params in shapes:
        assert _independent(atoms)
        seen = FactIndex()
        for step in range(6):
            delta = FactIndex()
            for _ in range(draw.randint(0, 9)):
                pred = draw.choice(["conf", "pose", "traj"])
                fact = (pred, f"o{draw.randint(0, 3)}", f"v{draw.randint(0, 40)}") if pred == "pose" else \
                    (pred, f"v{draw.randint(0, 40)}")
                if fact not in seen:
                    delta.add(fact)
            for fact in delta:
                seen.add(fact)
            first = step == 0
            generic = [tuple(b[p] for p in params) for b in new_bindings(atoms, seen, None if first else delta)]
            product_ = list(_product_inputs(atoms, params, seen, None if first else delta))
            assert product_ == generic
            sizes.append(len(generic))
            assert step == 0 or len(set(generic)) == len(generic)  # each binding once
    assert sum(1 for n in sizes if n > 3) >= 4  # passes that had bindings to order
    # new facts of the second atom: they are the outer loop there, as in the generic join
    atoms = (Atom("conf", ("?a",)), Atom("conf", ("?b",)))
    seen, delta = FactIndex(), FactIndex()
    for q in "xyzw":
        seen.add(("conf", q))
    for q in "zw":
        delta.add(("conf", q))
    assert list(_product_inputs(atoms, ("?a", "?b"), seen, delta))[-4:] == [("x", "z"), ("y", "z"), ("x", "w"), ("y", "w")]


def test_a_shallow_closure_calls_samplers_on_real_values_only_and_proves_nothing() -> None:
    """shallow=True (the loop refinement's search): one optimistic call of each sampler on real
    inputs, none on a stand-in, at any limit; its closure is never taken as a proof."""
    from tamp.algorithms.optimistic import StandIns, optimistic_closure
    from tamp.algorithms.runtime import StreamRuntime

    runtime = StreamRuntime(walk())
    try:
        decl = {d.name: d for d in runtime.decls}
        gen = runtime.get_instance(decl["sample-conf"], ("q0",))
        runtime.call(gen)
        runtime.call(gen)  # real confs q0, q0.1, q0.2
        real = sorted(f[1] for f in runtime.facts if f[0] == "conf")
        assert real == ["q0", "q0.1", "q0.2"]
        stand_ins = StandIns()
        deep = optimistic_closure(runtime, stand_ins, 10, {})
        shallow = optimistic_closure(runtime, stand_ins, 10 ** 9, {}, shallow=True)
        made = {stand_ins.origin[f[1]][1] for f in shallow.facts if f[0] == "conf"}
        assert made == {(q,) for q in real}  # one stand-in per real conf, none on a stand-in
        assert all(not stand_ins.is_stand_in(x) for (x,) in made)
        assert {f for f in deep.facts if f[0] == "conf"} > {f for f in shallow.facts if f[0] == "conf"}
        # shallow is never a proof; nor is the deep one: sample-conf feeds itself, so its stand-ins
        # are shared along the chain and the closure ends before the limit, marked incomplete
        assert shallow.pruned and not deep.pruned and deep.incomplete
        # a stand-in's distances to the real confs are 0 there too (cost functions are not samplers)
        outs = [f[1] for f in shallow.facts if f[0] == "conf"]
        assert outs and all(shallow.values[("dist", s, q)] == 0.0 for s in outs for q in real)
    finally:
        runtime.close()


MOTION_STREAMS = """
(define (stream walk)
  (:stream sample-conf :inputs (?q) :domain (Conf ?q) :outputs (?r) :certified (Conf ?r))
  (:stream plan-motion :inputs (?a ?b) :domain (and (Conf ?a) (Conf ?b)) :outputs (?t)
    :certified (and (Traj ?t) (Motion ?a ?t ?b)))
  (:stream test-apart :inputs (?a ?b) :domain (and (Conf ?a) (Conf ?b)) :certified (Apart ?a ?b))
  (:function (Dist ?a ?b) (and (Conf ?a) (Conf ?b))))
"""

MOTION_DOMAIN = """
(define (domain walk)
  (:requirements :strips :action-costs)
  (:predicates (Conf ?q) (At ?q) (Seen ?q) (Traj ?t) (Motion ?a ?t ?b) (Apart ?a ?b))
  (:functions (total-cost) - number (Dist ?a ?b) - number)
  (:action move :parameters (?a ?t ?b)
    :precondition (and (Motion ?a ?t ?b) (Apart ?a ?b) (At ?a))
    :effect (and (At ?b) (Seen ?b) (not (At ?a)) (increase (total-cost) (Dist ?a ?b)))))
"""


def test_a_sampler_over_independent_atoms_assumes_what_the_generic_join_would_in_its_order(monkeypatch) -> None:
    """Samplers and tests whose domain is a product ((Conf ?a) (Conf ?b)) are matched without
    a binding per pair: the closures (facts, values, what was cut off) and the stand-ins, named
    in the order they were made, are those of the generic join, closure after closure."""
    from tamp.algorithms import optimistic
    from tamp.algorithms.runtime import StreamRuntime

    def sample(q):
        k = 0
        while True:
            k += 1
            yield (f"{q}.{k}",)

    def run() -> list:
        problem = TampProblem.from_python(
            MOTION_DOMAIN, MOTION_STREAMS, [("Conf", "q0"), ("Conf", "q1"), ("At", "q0")], ("Seen", "q9"),
            {"sample-conf": sample, "plan-motion": lambda a, b: iter([(f"{a}-{b}",)]),
             "test-apart": lambda a, b: a != b, "Dist": lambda a, b: 1.0},
            objects={"q9": "object"})
        runtime = StreamRuntime(problem)
        try:
            decl = {d.name: d for d in runtime.decls}
            stand_ins = optimistic.StandIns()
            seen = []
            for limit in (1, 2, 3):
                closure = optimistic.optimistic_closure(runtime, stand_ins, limit, {})
                seen.append((closure.facts, closure.values, closure.pruned, closure.test_origin,
                             list(stand_ins.names.items())))
                # real values between closures: a conf, a motion, a test
                runtime.call(runtime.get_instance(decl["sample-conf"], ("q0",)))
                runtime.call(runtime.get_instance(decl["plan-motion"], ("q0", "q1")))
                runtime.call(runtime.get_instance(decl["test-apart"], ("q1", "q0")))
            shallow = optimistic.optimistic_closure(runtime, stand_ins, 10, {}, shallow=True)
            seen.append((shallow.facts, shallow.values, shallow.pruned, list(stand_ins.names.items())))
            return seen
        finally:
            runtime.close()

    fast = run()
    monkeypatch.setattr(optimistic, "_independent", lambda atoms: False)
    generic = run()
    assert fast == generic
    names = fast[-1][-1]
    assert sum(1 for key, _ in names if key[0] == "plan-motion") > 20  # pairs of stand-ins were assumed
    assert fast[0][2] and len(fast[2][0]) > len(fast[0][0])  # the limit cut off, then let in more
