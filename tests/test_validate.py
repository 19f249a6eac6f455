"""The independent lifted plan validator (tamp/validate.py)."""
from __future__ import annotations

from tamp.planning import load_pddl
from tamp.validate import first_double_move, first_return, first_revisit, first_undo, states_along, validate_plan

DOMAIN = """(define (domain doors) (:requirements :adl :derived-predicates :action-costs)
  (:types room key)
  (:predicates (at ?r - room) (door ?a ?b - room) (locked ?a ?b - room) (has ?k - key) (fits ?k - key ?a ?b - room)
               (safe))
  (:functions (total-cost) - number (len ?a ?b - room) - number)
  (:derived (safe) (forall (?a ?b - room) (imply (locked ?a ?b) (not (at ?a)))))
  (:action unlock :parameters (?k - key ?a ?b - room)
    :precondition (and (at ?a) (has ?k) (fits ?k ?a ?b) (locked ?a ?b))
    :effect (and (not (locked ?a ?b)) (increase (total-cost) 1)))
  (:action go :parameters (?a ?b - room)
    :precondition (and (at ?a) (door ?a ?b) (not (locked ?a ?b)))
    :effect (and (at ?b) (not (at ?a)) (increase (total-cost) (len ?a ?b)))))"""
PROBLEM = """(define (problem p) (:domain doors) (:objects r1 r2 r3 - room k - key)
  (:init (at r1) (door r1 r2) (door r2 r3) (locked r2 r3) (has k) (fits k r2 r3)
         (= (len r1 r2) 2) (= (len r2 r3) 5))
  (:goal (and (at r3) (safe))) (:metric minimize (total-cost)))"""


def test_a_good_plan_is_valid_with_its_cost() -> None:
    d, p = load_pddl(DOMAIN, PROBLEM)
    v = validate_plan(d, p, [("go", ("r1", "r2")), ("unlock", ("k", "r2", "r3")), ("go", ("r2", "r3"))])
    assert v.valid and v.cost == 8.0


def test_each_kind_of_fault_names_its_step() -> None:
    d, p = load_pddl(DOMAIN, PROBLEM)
    v = validate_plan(d, p, [("go", ("r1", "r2")), ("go", ("r2", "r3"))])
    assert not v.valid and v.failed_step == 1 and v.message == "step 2: precondition of (go r2 r3) does not hold"
    v = validate_plan(d, p, [("fly", ("r1", "r3"))])
    assert v.message == "step 1: unknown action 'fly'"
    v = validate_plan(d, p, [("go", ("k", "r2"))])
    assert v.message == "step 1: 'k' is not an object of type room"
    v = validate_plan(d, p, [("go", ("r1",))])
    assert v.message == "step 1: (go) takes 2 arguments"
    v = validate_plan(d, p, [("go", ("r1", "r2"))])
    assert not v.valid and v.failed_step is None and "goal does not hold" in v.message


def test_derived_forall_goal_is_evaluated_in_the_final_state() -> None:
    d, p = load_pddl(DOMAIN, PROBLEM.replace("(at r3) (safe)", "(safe)"))
    assert validate_plan(d, p, []).valid  # r2-r3 is locked, but the robot is in r1: safe
    d2, p2 = load_pddl(DOMAIN, PROBLEM.replace("(at r1)", "(at r2)").replace("(at r3) (safe)", "(not (safe))"))
    assert validate_plan(d2, p2, []).valid  # at r2 while r2-r3 is locked: not safe


def test_states_along_applies_effects_and_costs() -> None:
    d, p = load_pddl(DOMAIN, PROBLEM)
    states, costs = states_along(d, p, [("go", ("r1", "r2")), ("unlock", ("k", "r2", "r3"))])
    assert ("at", "r2") in states[1] and ("at", "r1") not in states[1]
    assert ("locked", "r2", "r3") in states[1] and ("locked", "r2", "r3") not in states[2]
    assert costs == [2.0, 1.0]


def test_a_plan_that_comes_back_to_a_state_has_a_revisit() -> None:
    d, p = load_pddl(DOMAIN, PROBLEM.replace("(door r1 r2)", "(door r1 r2) (door r2 r1)").replace(
        "(= (len r1 r2) 2)", "(= (len r1 r2) 2) (= (len r2 r1) 2)"))
    there_and_back = [("go", ("r1", "r2")), ("go", ("r2", "r1")), ("go", ("r1", "r2"))]
    states, _ = states_along(d, p, there_and_back)
    assert first_revisit(states) == (0, 2)  # back in r1 after two steps
    # unlocking on the way changed something: at r2 again, but with the door open, no revisit
    states, _ = states_along(d, p, [("go", ("r1", "r2")), ("unlock", ("k", "r2", "r3")), ("go", ("r2", "r3"))])
    assert first_revisit(states) is None
    states, _ = states_along(d, p, [("go", ("r1", "r2")), ("unlock", ("k", "r2", "r3")), ("go", ("r2", "r1")),
                                    ("go", ("r1", "r2"))])
    assert first_revisit(states) == (2, 4)  # at r2 with the door open after the unlock, and two steps later


def test_an_object_that_comes_back_to_how_it_was_is_a_return() -> None:
    carry = """(define (domain carry) (:requirements :strips)
      (:predicates (at ?o ?l) (held ?o) (free))
      (:action lift :parameters (?o ?l) :precondition (and (at ?o ?l) (free))
        :effect (and (held ?o) (not (at ?o ?l)) (not (free))))
      (:action drop :parameters (?o ?l) :precondition (held ?o)
        :effect (and (at ?o ?l) (free) (not (held ?o)))))"""
    problem = """(define (problem p) (:domain carry) (:objects a b l1 l2 l3)
      (:init (at a l1) (at b l2) (free)) (:goal (and (at a l1) (at b l3))))"""
    d, p = load_pddl(carry, problem)
    # a is set aside and back at l1 after b moved: the state differs, but a is back where it stood
    plan = [("lift", ("a", "l1")), ("drop", ("a", "l2")), ("lift", ("b", "l2")), ("drop", ("b", "l3")),
            ("lift", ("a", "l2")), ("drop", ("a", "l1"))]
    assert validate_plan(d, p, plan).valid
    states, _ = states_along(d, p, plan)
    assert first_revisit(states) is None
    assert first_return(states, ["a", "b"]) == ("a", 1, 5)  # over every fact: a held again, first
    # only the facts that matter: `at` facts over l1, a back where it stood; `free` (not about a), none
    assert first_return(states, ["a"], lambda f: f[0] == "at" and "l1" in f) == ("a", 0, 6)
    assert first_return(states, ["a"], lambda f: f[0] == "free") is None


def test_a_step_that_undoes_the_one_before_for_an_object_is_an_undo() -> None:
    """Set down and picked up again at once: a record of where it was picked from (`from`)
    differs after the second pick, which hides it from first_return, not from first_undo."""
    carry = """(define (domain carry) (:requirements :strips)
      (:predicates (at ?o ?l) (held ?o) (free) (from ?o ?l))
      (:action lift :parameters (?o ?l) :precondition (and (at ?o ?l) (free))
        :effect (and (held ?o) (from ?o ?l) (not (at ?o ?l)) (not (free))))
      (:action drop :parameters (?o ?l ?k) :precondition (and (held ?o) (from ?o ?k))
        :effect (and (at ?o ?l) (free) (not (held ?o)) (not (from ?o ?k)))))"""
    problem = """(define (problem p) (:domain carry) (:objects a l1 l2 l3)
      (:init (at a l1) (free)) (:goal (at a l3)))"""
    d, p = load_pddl(carry, problem)
    detour = [("lift", ("a", "l1")), ("drop", ("a", "l2", "l1")), ("lift", ("a", "l2")), ("drop", ("a", "l3", "l2"))]
    assert validate_plan(d, p, detour).valid
    states, _ = states_along(d, p, detour)
    assert first_revisit(states) is None and first_return(states, ["a"]) is None
    assert first_undo(states, ["a"]) == ("a", 1)  # step 2 (drop at l2) is undone by step 3
    straight = [("lift", ("a", "l1")), ("drop", ("a", "l3", "l1"))]
    assert first_undo(states_along(d, p, straight)[0], ["a"]) is None
    # only `at` facts: the drop's `at a l2` is taken away again, but no `at` fact comes back
    assert first_undo(states, ["a"], lambda f: f[0] == "at") is None
    # steps that leave a as it is (b moved in between) do not hide it
    d, p = load_pddl(carry, problem.replace("(:objects a l1 l2 l3)", "(:objects a b l1 l2 l3 l4)")
                     .replace("(free))", "(free) (at b l4))"))
    between = detour[:2] + [("lift", ("b", "l4")), ("drop", ("b", "l1", "l4"))] + detour[2:]
    assert validate_plan(d, p, between).valid
    assert first_undo(states_along(d, p, between)[0], ["a", "b"]) == ("a", 1)


REGRASP_DOMAIN = """(define (domain regrasp) (:requirements :strips)
  (:predicates (at ?o ?l) (held ?o ?g) (free) (clean ?o) (conf ?q))
  (:action lift :parameters (?o ?l ?g) :precondition (and (at ?o ?l) (free))
    :effect (and (held ?o ?g) (not (at ?o ?l)) (not (free))))
  (:action drop :parameters (?o ?l ?g) :precondition (held ?o ?g)
    :effect (and (at ?o ?l) (free) (not (held ?o ?g))))
  (:action go :parameters (?q1 ?q2) :precondition (conf ?q1) :effect (and (conf ?q2) (not (conf ?q1))))
  (:action wash :parameters (?o ?l) :precondition (at ?o ?l) :effect (clean ?o)))"""
REGRASP_PROBLEM = """(define (problem p) (:domain regrasp) (:objects a b l1 l2 l3 l4 g1 g2 q1 q2)
  (:init (at a l1) (at b l4) (free) (conf q1)) (:goal (at a l3)))"""


def test_an_object_moved_twice_in_a_row_with_another_grasp_is_a_double_move() -> None:
    """Set down and picked up again with another grasp, then set down elsewhere, the arm moving
    in between: first_undo does not see it (the grasp differs), first_double_move does; not when
    something else changes between (another object moved, the object washed), nor for one move."""
    d, p = load_pddl(REGRASP_DOMAIN, REGRASP_PROBLEM)
    twice = [("lift", ("a", "l1", "g1")), ("go", ("q1", "q2")), ("drop", ("a", "l2", "g1")), ("go", ("q2", "q1")),
             ("lift", ("a", "l2", "g2")), ("drop", ("a", "l3", "g2"))]
    assert validate_plan(d, p, twice).valid
    states, _ = states_along(d, p, twice)
    assert first_undo(states, ["a", "b"]) is None and first_return(states, ["a", "b"]) is None
    assert first_double_move(states, ["a", "b"]) == ("a", 0)
    once = [("lift", ("a", "l1", "g1")), ("go", ("q1", "q2")), ("drop", ("a", "l3", "g1"))]
    assert first_double_move(states_along(d, p, once)[0], ["a", "b"]) is None
    for between in ([("lift", ("b", "l4", "g1")), ("drop", ("b", "l1", "g1"))], [("wash", ("a", "l2"))]):
        plan = twice[:3] + between + twice[3:]
        assert validate_plan(d, p, plan).valid
        assert first_double_move(states_along(d, p, plan)[0], ["a", "b"]) is None, between


FORALL_DOMAIN = """(define (domain marks) (:requirements :adl)
  (:types item tag) (:constants t1 - tag)
  (:predicates (marked ?i - item) (tagged ?i - item ?t - tag) (keep ?t - tag) (done))
  (:action clear :parameters (?i - item)
    :effect (and (done) (forall (?t - tag) (when (and (tagged ?i ?t) (not (keep ?t))) (not (tagged ?i ?t))))))
  (:action mark-all :parameters ()
    :effect (forall (?i - item) (when (and (tagged ?i t1) (not (marked ?i))) (marked ?i)))))"""
FORALL_PROBLEM = """(define (problem p) (:domain marks) (:objects a b c - item t2 t3 - tag)
  (:init (tagged a t1) (tagged a t3) (tagged b t1) (keep t3))
  (:goal (done)))"""


def test_a_forall_effect_conditioned_on_a_fact_applies_to_exactly_the_objects_with_that_fact() -> None:
    """``forall (?t) (when (and (tagged ?i ?t) ...) E)`` is applied over the ``tagged`` facts only
    (not every tag): the same states as over every object, and the facts looked up are those."""
    d, p = load_pddl(FORALL_DOMAIN, FORALL_PROBLEM)
    states, _ = states_along(d, p, [("clear", ("a",)), ("mark-all", ())])
    assert {f for f in states[1] if f[0] == "tagged"} == {("tagged", "a", "t3"), ("tagged", "b", "t1")}
    assert {f for f in states[2] if f[0] == "marked"} == {("marked", "b")}
    looked: list[tuple] = []
    assert validate_plan(d, p, [("clear", ("a",))], observe=lambda atom, value: looked.append((atom, value))).valid
    # a's two tags, in object order, each with whether it is kept; t2, which a lacks, is not looked up
    assert [a for a in looked if a[0][0] in ("tagged", "keep")] == [
        (("tagged", "a", "t1"), True), (("keep", "t1"), False), (("tagged", "a", "t3"), True), (("keep", "t3"), True)]


def test_the_state_index_follows_each_step_as_the_state_itself_does() -> None:
    from tamp.validate import StateIndex

    state = frozenset({("at", "b"), ("at", "a"), ("on", "x", "y"), ("clear", "z"), ("near", "b"), ("near", "a")})
    index = StateIndex(state)
    assert index.atoms("at") == [("at", "a"), ("at", "b")]  # sorted
    adds = {("at", "c"), ("on", "x", "y"), ("free",), ("near", "0")}
    dels = {("at", "a"), ("on", "x", "y"), ("clear", "q"), ("near", "b")}
    index.apply(adds, dels, state)
    after = (state - dels) | adds  # PDDL: deletes first, then adds (an atom in both stays)
    rebuilt = StateIndex(frozenset(after))
    for pred in ("at", "on", "clear", "free", "near", "none"):  # "near": sorted only after the step
        assert index.atoms(pred) == rebuilt.atoms(pred) == sorted(a for a in after if a[0] == pred)
    assert index.atoms("on") == [("on", "x", "y")] and index.atoms("at") == [("at", "b"), ("at", "c")]
    assert index.atoms("near") == [("near", "0"), ("near", "a")]


DELIVER_DOMAIN = """(define (domain deliver) (:requirements :typing :derived-predicates :existential-preconditions)
  (:types parcel region thing)
  (:predicates (target ?o - parcel ?r - region) (contain ?o - parcel ?p - thing ?r - region)
               (at ?o - parcel ?p - thing) (delivered ?o - parcel) (done))
  (:derived (delivered ?o - parcel) (exists (?p - thing ?r - region) (and (target ?o ?r) (contain ?o ?p ?r) (at ?o ?p))))
  (:action finish :parameters (?o - parcel) :precondition (delivered ?o) :effect (done)))"""


def test_an_anchored_existential_passes_over_candidates_its_next_atom_refuses() -> None:
    """``(exists (?p ?r) (and (target ?o ?r) (contain ?o ?p ?r) (at ?o ?p)))``: ``?r`` comes from the
    ``target`` facts, ``?p`` from every thing; a thing ``contain`` refuses is passed over without
    visiting the body (the rooms corpus went over every object so, 207,328 visits in one solve).
    The true facts looked up, and their order, are those of visiting every candidate; of the false
    ones only the first candidate's ``contain`` is looked up."""
    things = [f"p{i}" for i in range(30)]
    problem = f"""(define (problem q) (:domain deliver) (:objects box - parcel red - region {' '.join(things)} - thing)
      (:init (target box red) (contain box p7 red) (contain box p20 red) (at box p20))
      (:goal (done)))"""
    d, p = load_pddl(DELIVER_DOMAIN, problem)
    looked: dict[tuple, bool] = {}  # as relied_atoms keeps them: the first time each is looked up
    assert validate_plan(d, p, [("finish", ("box",))], observe=lambda atom, value: looked.setdefault(atom, value)).valid
    assert [a for a, v in looked.items() if v] == [("target", "box", "red"), ("contain", "box", "p7", "red"),
                                                  ("contain", "box", "p20", "red"), ("at", "box", "p20"), ("done",)]
    assert [a for a, v in looked.items() if not v] == [("contain", "box", "p0", "red"), ("at", "box", "p7")]


SAFE_DOMAIN = """(define (domain safe) (:requirements :strips :equality)
  (:predicates (block ?b) (pose ?b ?p) (unsafe ?b ?p ?c) (at ?q) (done))
  (:action move :parameters (?q1 ?q2)
    :precondition (and (at ?q1)
                       (forall (?b1 ?p1 ?b2) (imply (and (pose ?b1 ?p1) (block ?b2)) (not (unsafe ?b1 ?p1 ?b2)))))
    :effect (and (at ?q2) (not (at ?q1)) (done))))"""


def test_a_universal_implication_is_checked_over_its_antecedents_facts() -> None:
    """PDDLStream's ``continuous_tamp/strips_domain.pddl`` moves only where ``(forall (?b1 ?p1 ?b2)
    (imply (and (Pose ?b1 ?p1) (Block ?b2)) (not (UnsafePose ?b1 ?p1 ?b2))))``: the bindings come
    from the ``pose`` facts (and ``?b2`` from the objects, passed over where ``block`` is false),
    not from every object for each variable (40 objects: 64,000 bindings per move). The value
    is the same: an unsafe pose of a block stops the move."""
    values = [f"v{i}" for i in range(36)]
    init = "(at v0) (block a) (block b) (pose a v1) (pose b v2) (pose a v3) (unsafe a v3 c)"
    problem = f"""(define (problem q) (:domain safe) (:objects a b c d {' '.join(values)})
      (:init {init}) (:goal (done)))"""
    d, p = load_pddl(SAFE_DOMAIN, problem)
    looked: dict[tuple, bool] = {}  # as relied_atoms keeps them: the first time each is looked up
    assert validate_plan(d, p, [("move", ("v0", "v5"))], observe=lambda atom, value: looked.setdefault(atom, value)).valid
    # the at fact; each pose fact with the first object for ?b2 and then the blocks only
    assert [a for a, v in looked.items() if v] == [
        ("at", "v0"), ("pose", "a", "v1"), ("block", "a"), ("block", "b"), ("pose", "a", "v3"), ("pose", "b", "v2"), ("done",)]
    assert len(looked) < 20
    blocked = problem.replace("(unsafe a v3 c)", "(unsafe a v3 b)")
    d, p = load_pddl(SAFE_DOMAIN, blocked)
    v = validate_plan(d, p, [("move", ("v0", "v5"))])
    assert not v.valid and v.failed_step == 0


def test_an_anchored_universal_has_the_value_and_true_lookups_of_every_binding() -> None:
    """Random universal implications on random states, as ``imply`` or as ``(or (not A) ... C)``:
    the anchored check (bindings from the antecedent's first atom over the quantified variables) against every combination of
    objects; the same value, and where it holds (every binding visited) the true atoms it looks
    up are among those of the full check (where it fails, each stops at its first counterexample)."""
    import random

    from tamp.pddl.formulas import ForAll
    from tamp.validate import _Evaluator

    rng = random.Random(7)
    objects = ["o1", "o2", "o3", "o4"]
    preds = {"p": 2, "q": 1, "r": 2}
    domain = """(define (domain rnd) (:requirements :adl)
      (:predicates (p ?a ?b) (q ?a) (r ?a ?b) (done))
      (:action go :parameters () :precondition (and) :effect (done)))"""
    terms = ["?x", "?y", "o1"]

    def atom() -> str:
        name = rng.choice(sorted(preds))
        return f"({name} {' '.join(rng.choice(terms) for _ in range(preds[name]))})"

    def literal() -> str:
        return atom() if rng.random() < 0.7 else f"(not {atom()})"

    def antecedent_atoms(text: str) -> list[str]:
        """The literals of an antecedent written out, each negated once (a negated literal's
        double negation written as the literal's atom)."""
        parts, depth, start = [], 0, None
        for i, c in enumerate(text):
            if c == "(":
                depth += 1
                start = i if depth == 1 else start
            elif c == ")":
                depth -= 1
                if depth == 0:
                    parts.append(text[start:i + 1])
        return parts

    checked = anchored_cases = 0
    for _ in range(300):
        facts = [f"({n} {' '.join(rng.choice(objects) for _ in range(k))})" for n, k in preds.items()
                 for _ in range(rng.randint(0, 6))]
        antecedent = " ".join(literal() for _ in range(rng.randint(1, 3)))
        consequent = literal()
        if rng.random() < 0.5:
            goal = f"(forall (?x ?y) (imply (and {antecedent}) {consequent}))"
        else:  # the same implication written as a disjunction: (or (not A1) ... C)
            negated = " ".join(f"(not {a})" for a in antecedent_atoms(antecedent))
            goal = f"(forall (?x ?y) (or {negated} {consequent}))"
        problem = f"""(define (problem r) (:domain rnd) (:objects {' '.join(objects)})
          (:init {' '.join(facts)}) (:goal {goal}))"""
        d, p = load_pddl(domain, problem)
        state = {(a.predicate,) + a.args for a in p.init}
        f = p.goal
        assert isinstance(f, ForAll)
        fast_seen: set = set()
        slow_seen: set = set()
        fast = _Evaluator(d, p, state, lambda a, v: v and fast_seen.add(a))
        slow = _Evaluator(d, p, state, lambda a, v: v and slow_seen.add(a))
        split = fast.implication(f.body)
        anchored_cases += split is not None and fast.anchored_imply(f.params, split[0], {}) is not None
        value = fast.holds(f, {})
        assert value == all(slow._bound(f, {})), goal
        assert not value or fast_seen <= slow_seen, goal
        checked += 1
    assert checked == 300 and anchored_cases > 100


def test_a_universal_written_as_a_disjunction_is_anchored_as_an_implication() -> None:
    """``(forall (?b1 ?p1 ?b2) (or (not (pose ?b1 ?p1)) (not (block ?b2)) (not (unsafe ...))))`` is
    the implication of the strips domain above written the other way: the same bindings from the
    ``pose`` facts, the same value."""
    disjunction = SAFE_DOMAIN.replace(
        "(imply (and (pose ?b1 ?p1) (block ?b2)) (not (unsafe ?b1 ?p1 ?b2)))",
        "(or (not (pose ?b1 ?p1)) (not (block ?b2)) (not (unsafe ?b1 ?p1 ?b2)))")
    assert disjunction != SAFE_DOMAIN
    values = " ".join(f"v{i}" for i in range(36))
    for unsafe, valid in (("(unsafe a v3 c)", True), ("(unsafe a v3 b)", False)):
        problem = f"""(define (problem q) (:domain safe) (:objects a b c d {values})
          (:init (at v0) (block a) (block b) (pose a v1) (pose b v2) (pose a v3) {unsafe}) (:goal (done)))"""
        d, p = load_pddl(disjunction, problem)
        looked: dict[tuple, bool] = {}
        v = validate_plan(d, p, [("move", ("v0", "v5"))], observe=lambda atom, value: looked.setdefault(atom, value))
        assert v.valid is valid
        assert len(looked) < 20
