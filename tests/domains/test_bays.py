"""examples/bays: a cupboard with a roof and a divider; the box goes into the left bay. Solved
on panda_kitchen's domain and replayed."""
from __future__ import annotations

from pathlib import Path

import tamp

EXAMPLE = Path(__file__).resolve().parents[2] / "examples" / "bays"
LEFT_BAY = ((0.49, 0.02), (0.76, 0.28))


def test_the_box_goes_into_the_left_bay_held_from_the_side_and_the_plan_replays() -> None:
    """Seed 7: 20 iterations; counted, not timed (the iteration budget bounds the test)."""
    problem = tamp.load(EXAMPLE, name="box", seed=7)
    s = tamp.solve(problem, seed=7, max_time=120, max_iterations=60)
    assert s.plan is not None, s.message
    assert [st.action for st in s.plan] == ["move_free", "pick", "move_holding", "place"]
    assert tamp.check_plan(problem, s) == []  # the boards, divider and roof, limits, clearance, timing
    place = s.plan[-1]
    (x0, y0), (x1, y1) = LEFT_BAY
    x, y, _ = place.args[1].position
    assert place.args[0] == "box" and x0 <= x <= x1 and y0 <= y <= y1
    assert place.args[2].kind == "side"  # under the roof, no top grasp
    assert s.stats["plan"]["duration_s"] > 0
