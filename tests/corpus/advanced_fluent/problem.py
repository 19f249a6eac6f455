"""PDDLStream's ``advanced/fluent`` example, built for tamp (its domain and stream files stay in
``../shared/pddlstream/advanced_fluent``, unchanged)::

    tamp solve ../shared/pddlstream/advanced_fluent/domain.pddl \\
               ../shared/pddlstream/advanced_fluent/stream.pddl tests/corpus/advanced_fluent/problem.py

Blocks b1 and b2 stand on the table; the goal is b1 clean and cooked (cooking dirties it).
``sample-pickable`` gets the state's ``OnTable`` facts: b1 can be picked only once b2 is off
the table (PDDLStream's rule), so the plan must pick b2 first although nothing in the domain
says so. ``test-cleanable`` (also with ``:fluents``) always holds.
"""
TRAJECTORY = (0, 1)


def sample_pickable(block, fluents=()):
    on_table = {f[1] for f in fluents if f[0] == "ontable"}
    if block != "b2" and "b2" in on_table:
        return
    yield (TRAJECTORY,)


def test_cleanable(block, fluents=()):
    return True


init = [("Block", "b1"), ("Block", "b2"), ("OnTable", "b1"), ("OnTable", "b2")]
goal = ("and", ("Clean", "b1"), ("Cooked", "b1"))
streams = {"sample-pickable": sample_pickable, "test-cleanable": test_cleanable}
