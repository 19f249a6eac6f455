"""Binding a skeleton: call its stream instances on real inputs, one step after another.

:meth:`Binder.bind` returns a :class:`BindResult`: ``bound`` (every stand-in has a real
value and every assumed test held), ``failed`` (try again later: the values that failed are
unbound so that they are sampled afresh) or ``dead`` (an instance or test on the problem's
own objects failed for good), with the reason in words for ``-v``.
"""
from __future__ import annotations

import enum
import logging
import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

from tamp.algorithms.skeletons import Skeleton
from tamp.problem import is_costly

if TYPE_CHECKING:  # pragma: no cover
    from tamp.algorithms.focused import Optimistic
    from tamp.algorithms.runtime import Instance

log = logging.getLogger("tamp.focused")

#: after this many failures of a skeleton for the same reason, the inputs of the failing
#: instance are sampled afresh too (the skeleton is not bound again unchanged). 2, not 3: an IK
#: instance whose approach hits a box gives the same hand pose on every solution, so its grasp
#: is what must change (panda_kitchen/boxed seeds 3 and 9 timed out at 60 s with 3)
RESAMPLE_INPUTS_AFTER = 2
#: a skeleton that failed this many times at the same step with the same value it did not sample
#: itself (a value of an earlier binding that its plan is built on) is given up: the values it
#: samples are not what fails. The search may propose it again, knowing the failures (the
#: failing stream's backoff and blame have grown). panda_kitchen/rack seed 2 drew a new can pose
#: 89 times against one grasp of the can that failed IK. Only a sampler that returns nothing,
#: or ends with no output (examples/bays seed 9 drew 679 poses in a bay against a top grasp that
#: the roof blocks, the IK stream ending at once on each, and timed out), counts, not a test that
#: says no: a test fails on the values sampled, which may just be
#: unlucky (blocks2d/clear, where most poses in the goal region collide with the block standing
#: there, solved 8 of 10 seeds in 30 s when tests counted too, 10 of 10 without; the bundled
#: Panda problems, seeds 0-9, made the same plans and calls either way; random layouts, seeds
#: 3-5: 111 of 120 against 112, 75,963 stream calls against 72,580; with test refusals counted
#: only from 128 on, 111 and 74,912)
GIVE_UP_AFTER = 8
#: a skeleton whose draws on inputs it did not sample a filter refused this many times in a row
#: is given up (see :meth:`Binder._filtered_out`): the ``relay`` corpus domain, adaptive, seeds
#: 0-4 of its three problems at 30 s: 7 of 15 solved with 8, 1 with none, 14 with 4; but with 4
#: the ``rooms`` corpus domain (a filter: a waypoint that is no door) made 46% more stream calls
#: and 3% costlier plans over seeds 0-9, and ``handoff`` 8% more calls and 7% costlier plans,
#: where 8 gave rooms 3% fewer calls and 1% cheaper plans and handoff the same plans
FILTERED_GIVE_UP_AFTER = 8
#: a fluent stream that ends with no output this many times in one state that no value sampled
#: for the skeleton decides, whatever it was given as inputs, gives the skeleton up: the state,
#: not the inputs, is likeliest what fails (fluent2d ``over``: carrying a with b still standing
#: in its way, to one new pose in red after another)
STATE_GIVE_UP_AFTER = 3
#: a sampler's new output that repeats a value of its own which fails a test already answered
#: (a packed corner of a small region, given again) is drawn again, up to this many times in one
#: attempt, rather than spending the attempt on a known refusal: on crowded layout c13 seed 2,
#: 74 of 450 attempts bound one of four corner poses of a box against the same trajectory
REDRAWS = 3
#: a sampler's fresh output that a test refuses against another value (a pose against another
#: block's pose) is drawn again at once, up to this many times in one attempt, from a skeleton's
#: REDRAW_AFTER-th attempt on (the adaptive algorithm's; a focused skeleton, which has one, from its first), for a step
#: whose inputs are fixed (a placement in a region, drawn from the same distribution whatever
#: the skeleton sampled): one value per attempt, between optimistic searches that cost far more,
#: left a packing skeleton short of samples (PDDLStream's pybullet/tamp ``packed``, five blocks
#: onto a 27 cm plate: 2 of 5 seeds in 30 s; 5 of 5, 2.7 s in all, with the redraws). Not for a
#: step on values the skeleton sampled (an IK on a sampled pose: its inputs are resampled
#: instead; redrawing it too, random layouts r0-r39 made 41% more calls and r13 a 27-step plan
#: instead of 12). Not on a test of the fresh values alone with the problem's symbols (a filter:
#: a waypoint that is no door): every value drawn stays real and every later closure grounds it
#: (the ``rooms`` corpus domain, ``across``: 637 waypoints instead of 22, two timeouts); nor
#: against a value the skeleton did not sample (blocks2d ``clear`` seed 5, a hopeless skeleton
#: placing a where b stands: 6,251 calls and 34 s instead of 616 and 4 s). Not in a skeleton's
#: first attempts: the first feasible sample is not the cheapest, and the searches in between
#: choose among the values found (panda_kitchen ``crossing`` seeds 0-9: 10% costlier plans with
#: redraws from the first attempt, 1% cheaper from the third)
TEST_REDRAWS = 4
REDRAW_AFTER = 2
#: see :meth:`Binder._again`
IDLE_ROUNDS = 4


def fresh_blame(roots: set[str], fresh: set[str]) -> set[str]:
    """The values to sample afresh after the values ``fresh``, just made, failed a test against
    ``roots``: the fresh ones alone if they are among them, and the values bound before them stay.

    A motion that hits a box at its newly sampled pose is replanned, knowing that pose, rather
    than sampling the box a new pose too (panda_kitchen/boxed seed 4 looped a box back to its
    start to reach the bottle, since every new pose of the box cost the skeleton's motion). The
    binder narrows so every other time a skeleton's step fails, and resamples them all in
    between: a value bound earlier may be what leaves no room. Over boxed seeds 0-19 the solves
    made 12,689 stream calls instead of 19,952; over sort's, 11,185 instead of 10,580 (sort
    seed 1: 1,135 instead of 285), in 66 s instead of 74. Narrowing only when the earlier values
    came from another stream than the fresh ones did worse on both (13,919 and 12,958)."""
    return (roots & fresh) or roots


class BindStatus(str, enum.Enum):
    BOUND = "bound"
    FAILED = "failed"
    DEAD = "dead"
    GIVEN_UP = "given up"


@dataclass(frozen=True)
class BindResult:
    """How one binding attempt ended, and why (empty when bound)."""

    status: BindStatus
    reason: str = ""
    culprit: "Instance | None" = None
    """For ``dead``: the instance on the problem's own values (or values found earlier) whose
    failure killed the skeleton, if a sampler's."""


class Binder:
    """Binds skeletons for one solve (the solve's runtime, stand-ins and budgets)."""

    def __init__(self, state: "Optimistic") -> None:
        self.state = state
        self.runtime = state.runtime
        self.refusals: list[tuple[str, ...]] = []  # the inputs of the tests the last tests_hold found false

    def _stuck(self, sk: Skeleton, decl_name: str, inputs: tuple[str, ...]) -> bool:
        """Count a failure of the sampler ``decl_name`` on ``inputs`` (stand-ins of the skeleton, or real
        objects its plan fixed); True once it has failed :data:`GIVE_UP_AFTER` times with the same
        fixed values, one of them made by a stream (or a value of the problem's own with which
        the sampler never gave an output: see :meth:`_never_gave`), whatever the skeleton
        sampled for the others."""
        fixed = tuple("*" if x in sk.binding or self.state.stand_ins.is_stand_in(x) else x for x in inputs)
        if not any(x != "*" and self.runtime.complexity.get(x, 0) > 0 for x in fixed) \
                and not self._never_gave(sk, decl_name, inputs, fixed):
            return False  # nothing fixed that a stream made (initial values cannot change): go on
        key = f"stuck {decl_name}{fixed}"
        sk.failures[key] = sk.failures.get(key, 0) + 1
        return sk.failures[key] >= GIVE_UP_AFTER

    def _never_gave(self, sk: Skeleton, decl_name: str, inputs: tuple[str, ...], fixed: tuple[str, ...]) -> bool:
        """Whether a value of the problem's own (no symbol) is among the fixed inputs and the
        sampler never gave an output with those fixed values and its other inputs made by the
        same instances as now (a motion from a robot's start conf to a conf drawn in a bay that
        no straight line from there reaches): then its failures count toward giving the skeleton
        up as on a value a stream made. Not while it has given outputs so (PDDLStream's idtmp
        ``tight`` seed 0, an IK with the problem's one grasp failing at some poses drawn in a
        region and not others, timed out at 60 s when such failures counted, 0.8 s without)."""
        is_symbol = self.runtime.table.is_symbol
        if not any(x != "*" and not is_symbol(x) for x in fixed):
            return False
        real = tuple(sk.binding.get(x, x) for x in inputs)
        if any(self.state.stand_ins.is_stand_in(x) for x in real):
            return False
        return self.runtime.pattern(decl_name, real) not in self.runtime.gave

    def _stuck_in_state(self, sk: Skeleton, decl_name: str, inputs: tuple[str, ...], context: object) -> bool:
        """Count a fluent stream's failure in a state that no value sampled for the skeleton
        decides (the problem's own values, or values found earlier, fill it); True once it has
        failed :data:`STATE_GIVE_UP_AFTER` times in that state, whatever was sampled for its inputs."""
        fixed = tuple("*" if x in sk.binding or self.state.stand_ins.is_stand_in(x) else x for x in inputs)
        key = f"stuck {decl_name}{fixed} in {context}"
        sk.failures[key] = sk.failures.get(key, 0) + 1
        return sk.failures[key] >= STATE_GIVE_UP_AFTER

    @staticmethod
    def _given_up_in_state(why: str) -> BindResult:
        return BindResult(BindStatus.GIVEN_UP, f"{why}, {STATE_GIVE_UP_AFTER} times in a state that no value "
                          "sampled for this plan decides")

    def tests_hold(self, sk: Skeleton) -> tuple[BindStatus, set[str], str]:
        """Evaluate the skeleton's assumed tests whose inputs are all bound (every one of them, not
        just up to the first false one: the next search then knows all the wrong assumptions).

        (BOUND, {}, '') if none fails; (FAILED, stand-ins, why) if one on values bound here fails
        (those values must be sampled afresh); (DEAD, {}, why) if one on the problem's own objects fails.
        """
        state, verdict, failed_roots, why = self.state, BindStatus.BOUND, set(), ""
        self.refusals = []
        pending = None
        for decl_name, inputs in sk.tests:
            real_inputs = tuple(sk.binding.get(x, x) for x in inputs)
            if any(state.stand_ins.is_stand_in(x) for x in real_inputs):
                continue
            inst = self.runtime.get_instance(state.decls[decl_name], real_inputs, sk.local_facts())
            if inst is None and (decl_name, inputs) in sk.certifiers:
                if pending is None:
                    pending = self._unbound(sk)
                if sk.certifiers[(decl_name, inputs)] & pending:
                    continue  # its domain rests on a step not bound yet: judged once it is
            if inst is not None and not inst.exhausted:
                if not state.budget_ok():
                    return BindStatus.FAILED, set(), "out of budget"
                self.runtime.call(inst)
            if inst is None or not inst.truth:
                roots = {x for x in inputs if x in sk.binding}
                text = f"test {self.runtime.call_text(decl_name, real_inputs)} said no" if inst is not None else \
                    f"the domain of test {self.runtime.call_text(decl_name, real_inputs)} does not hold"
                self.refusals.append(real_inputs)
                if not roots or self._determined(sk, roots):
                    verdict, why = BindStatus.DEAD, text
                elif verdict is BindStatus.BOUND:
                    verdict, why = BindStatus.FAILED, text
                failed_roots |= roots
        return verdict, (set() if verdict is BindStatus.DEAD else failed_roots), why

    def bind(self, sk: Skeleton) -> BindResult:
        """Call the skeleton's next unbound instances (see the module docstring).

        When an instance on values bound earlier in the skeleton is out of outputs, or values
        fail a test the plan needs, those values (and what was computed from them) are unbound
        so that the next attempt samples them afresh; the rest of the binding is kept. Only
        instances and tests on the problem's own objects can make the skeleton dead.
        """
        state = self.state
        try:
            verdict, roots, why = self.tests_hold(sk)
            if verdict is not BindStatus.BOUND:
                return self._unbind(sk, roots, verdict, why)
            for decl_name, inputs in self.order(sk):
                decl = state.decls[decl_name]
                outs = [state.stand_ins.names[(decl_name, inputs, i)] for i in range(len(decl.outputs))]
                if all(o in sk.binding for o in outs):
                    if not self._stale(sk, (decl_name, inputs)):
                        continue
                    self._unbind(sk, set(outs), BindStatus.FAILED, "")  # made for another state
                real_inputs = tuple(sk.binding.get(x, x) for x in inputs)
                if any(state.stand_ins.is_stand_in(x) for x in real_inputs):
                    return BindResult(BindStatus.FAILED, f"inputs of {decl_name} are not bound")
                bound_inputs = {x for x in inputs if x in sk.binding}
                call = self.runtime.call_text(decl_name, real_inputs)
                context = None
                if (decl_name, inputs) in sk.fluent_steps:
                    context = state.fluent_context(sk, (decl_name, inputs))
                    if context is None:
                        return BindResult(BindStatus.FAILED, f"the state {call} is planned in is not bound yet")
                inst = self.runtime.get_instance(decl, real_inputs, sk.local_facts(), context)
                fixed_state = False
                if context is not None:  # the values its state depends on are its inputs too
                    roots = state.context_roots(sk, (decl_name, inputs), context)
                    fixed_state, bound_inputs = not roots, bound_inputs | roots
                key = (decl_name, real_inputs, context)
                same = self._same_instance(sk, (decl_name, inputs), real_inputs, context, inst)
                if same is not None:
                    failed = self._take(sk, key, same, outs, inst, (decl_name, inputs), context, call)
                    if failed is not None:
                        return failed
                    continue
                used = sk.used.get(key, 0)
                if context is not None and inst is not None and used < len(inst.outputs):
                    # a fluent stream's outputs are facts of its state only, never real facts that
                    # later searches could use: this skeleton tries those it has not tried yet (made
                    # for another skeleton, or before an unbinding) before asking for more
                    failed = self._take(sk, key, used, outs, inst, (decl_name, inputs), context, call)
                    if failed is not None:
                        return failed
                    continue
                swept = self._swept_output(inst, used)
                earlier = self._earlier_output(sk, key, inst, swept, bound_inputs, context, outs, (decl_name, inputs))
                if earlier is not None:
                    failed = self._take(sk, key, earlier, outs, inst, (decl_name, inputs), context, call)
                    if failed is not None:
                        return failed
                    continue
                if inst is None or inst.exhausted:
                    if inst is not None and context is not None:  # the closure's backoff for it grows
                        self.runtime.fluent_failed(inst)
                    why = f"{call} is out of outputs" if inst is not None else f"the domain of {call} does not hold"
                    if fixed_state and bound_inputs and self._stuck_in_state(sk, decl_name, inputs, context):
                        return self._given_up_in_state(why)
                    self._note_dead_state(inst, context, bound_inputs)
                    return self._unbind(sk, bound_inputs, self._failed_or_dead(sk, bound_inputs, context), why, inst)
                if not state.budget_ok():
                    return BindResult(BindStatus.FAILED, "out of budget")
                before = len(inst.outputs)
                self.runtime.call(inst)
                state.counts["bindings"] += 1
                if len(inst.outputs) == before:
                    earlier = self._earlier_output(sk, key, inst, swept, bound_inputs, context, outs, (decl_name, inputs))
                    if earlier is not None:  # no new one: one made before
                        failed = self._take(sk, key, earlier, outs, inst, (decl_name, inputs), context, call)
                        if failed is not None:
                            return failed
                        continue
                    if inst.exhausted:
                        if bound_inputs and self._stuck(sk, decl_name, inputs):  # as a sampler that returns nothing
                            return BindResult(BindStatus.GIVEN_UP, f"{call} is out of outputs, {GIVE_UP_AFTER} "
                                              "times on a value it did not sample")
                        if fixed_state and bound_inputs and self._stuck_in_state(sk, decl_name, inputs, context):
                            return self._given_up_in_state(f"{call} is out of outputs")
                        self._note_dead_state(inst, context, bound_inputs)
                        return self._unbind(sk, bound_inputs, self._failed_or_dead(sk, bound_inputs, context),
                                            f"{call} is out of outputs", inst)
                    why = f"{call} returned nothing"
                    if self._stuck(sk, decl_name, inputs):
                        return BindResult(BindStatus.GIVEN_UP, f"{why}, {GIVE_UP_AFTER} times on a value it did not sample")
                    if self._repeated(sk, why):  # the same instance keeps failing: resample its inputs
                        return self._unbind(sk, bound_inputs, BindStatus.FAILED, why)
                    return BindResult(BindStatus.FAILED, why)
                sk.used[key] = len(inst.outputs)
                self._bind_outputs(sk, outs, inst.outputs[-1], (decl_name, inputs), inst, context)
                for _ in range(REDRAWS):
                    if not self._refused_before(sk, outs) or not self._draw(sk, key, inst, outs, (decl_name, inputs), context):
                        break
                verdict, roots, why = self.tests_hold(sk)
                redraws = 0
                while redraws < TEST_REDRAWS and self._worth_redrawing(sk, verdict, roots, outs, inst, context, bound_inputs) \
                        and self._draw(sk, key, inst, outs, (decl_name, inputs), context):
                    redraws += 1
                    verdict, roots, why = self.tests_hold(sk)
                if verdict is not BindStatus.BOUND:
                    inst.penalty += 1
                    if verdict is BindStatus.FAILED and not bound_inputs and context is None \
                            and self._filtered(inst.outputs[-1]) and self._filtered_out(sk, decl_name, inputs):
                        return BindResult(BindStatus.GIVEN_UP, f"the outputs of {call}: {why}; {FILTERED_GIVE_UP_AFTER} "
                                          "draws in a row on inputs this plan did not sample were filtered out")
                    if inst.penalty % RESAMPLE_INPUTS_AFTER == 0:
                        roots = roots | bound_inputs  # its inputs may be the trouble: sample them afresh too
                    elif verdict is BindStatus.FAILED and not self._repeated(sk, f"tested {decl_name}{inputs}"):
                        roots = fresh_blame(roots, set(outs))  # every other time in this skeleton
                    return self._unbind(sk, roots, verdict, f"the outputs of {call}: {why}")
                sk.failures.pop(f"filtered {decl_name}{inputs}", None)  # passed: no longer in a row
            return BindResult(BindStatus.BOUND)
        finally:
            # functions and negated tests on every new value, so that searches see their real answers
            state.evaluate()

    def order(self, sk: Skeleton) -> list:
        """The skeleton's steps in the order to call them: inputs before outputs, and, in a
        skeleton with a step of a stream marked :func:`tamp.costly` (a motion planner), among the
        steps ready the one likeliest to fail first, costly ones last: a binding that dies on an
        IK should not have planned the motions to and from it first.

        A step's chance of success is its stream's so far in this solve, (successes + 1) /
        (calls + 2): counts, never times, so the same seed gives the same order. A ready step is
        scored 1 / (1 - p), the expected calls per failure found, or with one of the steps it
        alone makes ready (a pose and the IK on it) 2 / (1 - p p'); a costly step scores
        infinity; the lowest goes first, the earlier in the plan among equals. A step is ready
        once the steps that make its inputs and those whose assumed facts its :domain needs are
        placed (``Skeleton.certifiers``). Steps of fluent streams stay
        last, in their order (their state needs the other values).

        With no costly step the plan's order is kept: ordering the steps of every domain so (or
        the steps on real values first) lost runs of the ``rooms`` corpus domain and slowed
        PDDLStream's ``continuous_tamp`` ``dual`` (its cheap samplers made fewer values per
        binding attempt, so more searches were needed)."""
        steps = sk.steps
        impls = self.runtime.problem.implementations
        costly = {name for name, _ in steps if is_costly(impls.get(name))}
        if not costly:
            return list(steps)
        stats = self.runtime.stats
        made_by = self._creators(sk)
        needs = {step: {made_by[x] for x in step[1] if x in made_by} for step in steps}
        for step in steps:
            needs[step] |= sk.certifiers.get(step, set())  # after those its domain's facts come from
        late = set(sk.fluent_steps)  # fluent streams and what is made from them stay last, in order
        for step in steps:
            if needs[step] & late:
                late.add(step)
        todo = [s for s in steps if s not in late]
        chance: dict[str, float] = {}
        for name, _ in todo:
            if name not in chance:
                st = stats.get(name)
                chance[name] = (st.successes + 1) / (st.calls + 2) if st is not None else 0.5
        done: set = set()
        out = []
        while todo:
            ready = [s for s in todo if needs[s] <= done]
            best, best_score = ready[0], None
            for step in ready:
                if step[0] in costly:
                    score = math.inf
                else:
                    p = chance[step[0]]
                    score = 1.0 / (1.0 - p)
                    for child in todo:
                        if child[0] not in costly and step in needs[child] and needs[child] <= done | {step}:
                            score = min(score, 2.0 / (1.0 - p * chance[child[0]]))
                if best_score is None or score < best_score:
                    best, best_score = step, score
            out.append(best)
            done.add(best)
            todo.remove(best)
        return out + [s for s in steps if s in late]

    def _swept_output(self, inst: "Instance | None", used: int) -> int | None:
        """The first output of ``inst`` from ``used`` on that a sweep (:meth:`Optimistic.sweep`)
        made, or None. A step whose instance a sweep called until it ended binds such an output
        rather than dying: the search planned with the step's stand-in because its optimistic
        values cost 0 (a motion's length; ``rooms`` ``across`` seed 8 timed out so). Outputs
        that other skeletons made are not bound so: the search passed over them because they
        failed a test its plan needs (binding them anyway cost blocks2d ``clear`` seed 7 and
        ``fluent2d`` ``over`` seed 0 ten times the searches)."""
        if inst is None or inst.context is not None:
            return None
        return next((i for i in self.state.swept.get((inst.decl.name, inst.inputs), ()) if i >= used), None)

    def _draw(self, sk: Skeleton, key: tuple, inst: "Instance", outs: list[str], step: tuple, context: object) -> bool:
        """Call ``inst`` for one more output and bind the step to it; False if none came (or the
        instance is out of outputs, or the budget of calls)."""
        if inst.exhausted or not self.state.budget_ok():
            return False
        before = len(inst.outputs)
        self.runtime.call(inst)
        if len(inst.outputs) == before:
            return False
        sk.used[key] = len(inst.outputs)
        self._bind_outputs(sk, outs, inst.outputs[-1], step, inst, context)
        return True

    def _worth_redrawing(self, sk: Skeleton, verdict: BindStatus, roots: set[str], outs: list[str],
                         inst: "Instance", context: object, bound_inputs: set[str]) -> bool:
        """Whether the step just bound should draw again at once (:data:`TEST_REDRAWS`): the
        skeleton failed :data:`REDRAW_AFTER` attempts already (the adaptive algorithm's; the
        focused algorithm's skeletons get one attempt each, so they redraw from the first:
        PDDLStream's pybullet/tamp ``packed4`` 5 of 5 seeds instead of 3, ``packed`` 1 of 5
        instead of 0, 30 s; over 50 continuous_tamp, 40 blocks2d and 50 panda_kitchen runs 1-4%
        fewer calls and costs within 1%; kuka_panda 15 runs 35% more calls, the same costs), the step's inputs are fixed (no
        value this skeleton sampled), a test refused its fresh values against another value, and
        its stream is no fluent or costly one."""
        after = 0 if self.state.settings.algorithm == "focused" else REDRAW_AFTER  # a focused skeleton has one attempt
        return sk.attempts >= after and not bound_inputs and verdict is BindStatus.FAILED \
            and context is None and bool(roots & set(outs)) \
            and self._against_others(inst.outputs[-1], set(sk.binding.values())) \
            and not is_costly(self.runtime.problem.implementations.get(inst.decl.name))

    def _earlier_output(self, sk: Skeleton, key: tuple, inst: "Instance | None", swept: int | None,
                        bound_inputs: set[str], context: object, outs: list[str], step: tuple) -> int | None:
        """For an instance out of outputs, the index of one it made before for the step to take:
        one a sweep made (:meth:`_swept_output`), else one of a step on fixed inputs (see :meth:`_again`)."""
        if inst is None or not inst.exhausted:
            return None
        return swept if swept is not None else self._again(sk, key, inst, bound_inputs, context, outs, step)

    def _again(self, sk: Skeleton, key: tuple, inst: "Instance", bound_inputs: set[str], context: object,
               outs: list[str], step: tuple) -> int | None:
        """For a step on fixed inputs whose instance is out of outputs (a finite list of grasps,
        every one given): the index of an output this skeleton took before, to take again, round
        the list from where it last took one, that no test of the skeleton refused already with
        the values bound now; None if there is none, if no other step is to be drawn afresh (the
        same values would fail again), or if it went round :data:`IDLE_ROUNDS` times with no
        stream called in between (an IK that raised on every call looped so, 29,155 iterations
        in 20 s, where the skeleton should die and the solve say the stream failed; stopping at
        the first idle round lost PDDLStream pybullet/tamp ``blocked`` seed 2): the step is dead,
        as before. Outputs made for other skeletons stay theirs (see :meth:`_swept_output`)."""
        if not inst.outputs or bound_inputs or context is not None:
            return None
        names = self.state.stand_ins.names
        if all(names[(d, i, k)] in sk.binding for d, i in sk.steps if (d, i) != step
               for k in range(len(self.state.decls[d].outputs))):
            return None  # nothing else is drawn afresh: the same values would fail the same way
        calls = self.runtime.total_calls
        start, last, idle = sk.wrapped.get(key, (0, -1, 0))
        idle = idle + 1 if last == calls else 0
        if idle >= IDLE_ROUNDS:
            return None  # no stream was called while it went round and round: a loop
        for k in range(len(inst.outputs)):
            index = (start + k) % len(inst.outputs)
            if (step, inst.outputs[index]) not in sk.tried:
                continue  # made for another skeleton
            for o, real in zip(outs, inst.outputs[index]):
                sk.binding[o] = real
            refused = self._refused_before(sk, outs)
            for o in outs:
                sk.binding.pop(o, None)
            if not refused:
                sk.wrapped[key] = (index + 1, calls, idle)
                return index
        return None

    def _same_instance(self, sk: Skeleton, step: tuple, real_inputs: tuple[str, ...], context: object,
                       inst: "Instance | None") -> int | None:
        """The index of the output that another step of the skeleton, bound already, took from
        the same instance (the same stream on the same real inputs, in the same state): two
        stand-ins the search kept apart (a grasp of the spoon for scooping and one for stirring)
        were bound to one value, so the steps made from them are one instance, and the second
        takes the first's output, as the instance's certified facts hold for it. Calling the
        instance again instead found it out of outputs (a one-output controller sampler) and
        failed the skeleton on every attempt: PDDLStream's ``kitchen`` bound its first
        skeleton's grasps so six times, then searched at two more complexity limits."""
        if inst is None or not inst.outputs:
            return None
        names, decl = self.state.stand_ins.names, self.state.decls[step[0]]
        for other in sk.steps:
            if other == step or other[0] != step[0]:
                continue
            their = [names[(other[0], other[1], i)] for i in range(len(decl.outputs))]
            if not all(o in sk.binding for o in their):
                continue
            if tuple(sk.binding.get(x, x) for x in other[1]) != real_inputs:
                continue
            if context is not None and sk.fluent_instances.get(other) is not inst:
                continue
            values = tuple(sk.binding[o] for o in their)
            if values in inst.outputs:
                return inst.outputs.index(values)
        return None

    def _take(self, sk: Skeleton, key: tuple, index: int, outs: list[str], inst: "Instance",
              step: tuple, context: object, call: str) -> BindResult | None:
        """Bind the step to the instance's output ``index`` (made before, not yet tried by this
        skeleton) and check the skeleton's tests: None if they hold, else the failed result."""
        sk.used[key] = index + 1
        self._bind_outputs(sk, outs, inst.outputs[index], step, inst, context)
        verdict, roots, why = self.tests_hold(sk)
        if verdict is not BindStatus.BOUND:
            return self._unbind(sk, roots, verdict, f"the outputs of {call}: {why}")
        return None

    def _stale(self, sk: Skeleton, step: tuple) -> bool:
        """A bound fluent step whose outputs were made for another state than the one the plan
        now reaches it in (a value of an earlier step was sampled afresh): they are made again."""
        inst = sk.fluent_instances.get(step)
        if inst is None:
            return False
        return self.state.fluent_context(sk, step) != inst.context

    def _unbound(self, sk: Skeleton) -> set[tuple]:
        """The skeleton's steps whose outputs are not all bound."""
        names, decls = self.state.stand_ins.names, self.state.decls
        return {step for step in sk.steps
                if not all(names[(step[0], step[1], i)] in sk.binding for i in range(len(decls[step[0]].outputs)))}

    def _creators(self, sk: Skeleton) -> dict[str, tuple]:
        """Each stand-in of the skeleton -> the step that makes it."""
        names, decls = self.state.stand_ins.names, self.state.decls
        return {names[(step[0], step[1], i)]: step for step in sk.steps for i in range(len(decls[step[0]].outputs))}

    def _failed_or_dead(self, sk: Skeleton, bound_inputs: set[str], context: object) -> BindStatus:
        """How an instance out of outputs ends the attempt: dead if its inputs can never change
        (the problem's own values, or values only ever made one way: see :meth:`_determined`),
        else failed, its bound inputs to be sampled afresh."""
        if not bound_inputs or (context is None and self._determined(sk, bound_inputs)):
            return BindStatus.DEAD
        return BindStatus.FAILED

    def _determined(self, sk: Skeleton, names: set[str]) -> bool:
        """Whether every bound stand-in of ``names`` can only ever take the value it has: its step
        is no fluent one and its instance ended with that one output, on inputs that are the
        problem's values or determined too (an IK function on a given pose and grasp, which
        gives one conf). A skeleton that fails on such values alone fails on every attempt:
        PDDLStream's ``continuous_tamp/unfactored``, where each action's next state comes from a
        function of the one before, bound a pick on the IK's only conf from a state the robot
        was not in 16 times, between searches, until the time ran out."""
        state = self.state
        made_by = self._creators(sk)
        todo, seen = list(names), set()
        while todo:
            x = todo.pop()
            if x in seen or not state.stand_ins.is_stand_in(x):
                continue
            seen.add(x)
            step = made_by.get(x)
            if step is None or x not in sk.binding or step in sk.fluent_steps:
                return False
            real = tuple(sk.binding.get(y, y) for y in step[1])
            inst = self.runtime.instances.get((step[0], real))
            if inst is None or not inst.exhausted or len(inst.outputs) != 1 or inst.context is not None:
                return False
            todo.extend(step[1])
        return True

    def _note_dead_state(self, inst: "Instance | None", context: object, bound_inputs: set[str]) -> None:
        """A fluent stream ended without any output in a state that no value sampled for this
        skeleton decided: no resampling changes that state, so the optimistic task stops
        planning to use it there (see :mod:`tamp.algorithms.contexts`). With sampled values
        behind the state, they are sampled afresh instead (fluent2d: blocking those states
        too made two of its runs search five times as often)."""
        if inst is None or context is None or bound_inputs or inst.outputs:
            return
        self.runtime.fluent_dead.setdefault((inst.decl.name, inst.inputs), set()).add(context)

    def _against_others(self, fresh: tuple[str, ...], sampled: set[str]) -> bool:
        """Whether a test just refused the values ``fresh`` against another value this skeleton
        sampled (a pose against another block's new pose, which the next draw may fit beside),
        not against a value it is built on (a block standing in the goal region, which every draw
        meets again) nor on the fresh values alone with the problem's symbols (a filter, such as a
        waypoint that is no door)."""
        return any(x not in fresh and x in sampled for inputs in self.refusals for x in inputs)

    def _filtered(self, fresh: tuple[str, ...]) -> bool:
        """Whether every test just refused is on the values ``fresh`` alone with the problem's
        symbols (a filter: a landing far enough along the road, a waypoint that is no door)."""
        is_symbol = self.runtime.table.is_symbol
        return bool(self.refusals) and all(x in fresh or is_symbol(x) for inputs in self.refusals for x in inputs)

    def _filtered_out(self, sk: Skeleton, decl_name: str, inputs: tuple[str, ...]) -> bool:
        """Count a draw of ``decl_name`` on inputs this skeleton did not sample that a filter
        refused; True once :data:`FILTERED_GIVE_UP_AFTER` have been in a row (any other outcome of the
        step resets the count: see :meth:`bind`). A plan that asks a sampler for what it does not
        give (a landing at the far end of the road from a stop at its start, where a flight
        reaches 3 ahead) would otherwise be bound again after every search, each time drawing
        one more value that the filter refuses (the ``relay`` corpus domain: 800 draws from the
        first stops in 27 s, while the plans that go further waited)."""
        key = f"filtered {decl_name}{inputs}"
        sk.failures[key] = sk.failures.get(key, 0) + 1
        return sk.failures[key] >= FILTERED_GIVE_UP_AFTER

    def _refused_before(self, sk: Skeleton, outs: list[str]) -> bool:
        """A test of the skeleton on the values just bound to ``outs`` was answered no already
        (those values came before: a sampler that gives a value again)."""
        state, instances = self.state, self.runtime.instances
        for decl_name, inputs in sk.tests:
            if not any(x in outs for x in inputs):
                continue
            real = tuple(sk.binding.get(x, x) for x in inputs)
            if any(state.stand_ins.is_stand_in(x) for x in real):
                continue
            inst = instances.get((decl_name, real))
            if inst is not None and inst.exhausted and not inst.truth:
                return True
        return False

    @staticmethod
    def _bind_outputs(sk: Skeleton, outs: list[str], values: tuple[str, ...], step: tuple, inst: object,
                      context: object) -> None:
        sk.tried.add((step, values))
        for o, real in zip(outs, values):
            sk.binding[o] = real
        if context is not None:  # its facts hold in this plan's state: the skeleton keeps them
            sk.fluent_instances[step] = inst

    def _repeated(self, sk: Skeleton, reason: str) -> bool:
        """Count ``reason``; True every :data:`RESAMPLE_INPUTS_AFTER` times it recurs."""
        sk.failures[reason] = sk.failures.get(reason, 0) + 1
        return sk.failures[reason] % RESAMPLE_INPUTS_AFTER == 0

    def _unbind(self, sk: Skeleton, roots: set[str], verdict: BindStatus, why: str,
                culprit: "Instance | None" = None) -> BindResult:
        """Forget the values of ``roots`` and of every stand-in computed from them."""
        gone = set(roots)
        for decl_name, inputs in sk.steps:
            if any(x in gone for x in inputs):
                decl = self.state.decls[decl_name]
                gone |= {self.state.stand_ins.names[(decl_name, inputs, i)] for i in range(len(decl.outputs))}
        for name in gone:
            sk.binding.pop(name, None)
        for step in [s for s in sk.fluent_instances if any(
                self.state.stand_ins.names[(s[0], s[1], i)] in gone for i in range(len(self.state.decls[s[0]].outputs)))]:
            del sk.fluent_instances[step]
        return BindResult(verdict, why, culprit if verdict is BindStatus.DEAD else None)
