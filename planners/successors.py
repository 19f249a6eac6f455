"""Successor generation: which operators apply in a state.

Small tasks test every operator's masks in Python; larger ones find the
candidates with one vectorized pass over the precondition lists.
"""
from __future__ import annotations

import numpy as np

from tamp.planners.task import GroundTask

VECTOR_THRESHOLD = 64


class StateVectors:
    """Converts bit-mask states to 0/1 numpy vectors, caching the last one."""

    def __init__(self, num_facts: int) -> None:
        self.n = num_facts
        self.nbytes = (num_facts + 8) // 8
        self._last: tuple[int, np.ndarray] | None = None

    def __call__(self, state: int) -> np.ndarray:
        last = self._last
        if last is not None and last[0] == state:
            return last[1]
        raw = np.frombuffer(state.to_bytes(self.nbytes, "little"), dtype=np.uint8)
        vec = np.unpackbits(raw, bitorder="little")[: self.n]
        self._last = (state, vec)
        return vec


class SuccessorGenerator:
    """``applicable(state)`` lists the indices of the operators that apply."""

    def __init__(self, task: GroundTask, vectors: StateVectors | None = None) -> None:
        self.task = task
        ops = task.operators
        self.masks = [(o.pre_mask, o.neg_mask) for o in ops]
        self.vectorized = len(ops) > VECTOR_THRESHOLD
        if self.vectorized:
            n = len(task.facts)
            self.vectors = vectors or StateVectors(n)
            flat, starts = [], []
            for o in ops:
                starts.append(len(flat))
                flat.extend(o.pre)
                flat.append(n)  # a dummy fact that always holds: no empty segments
            self.flat = np.array(flat, dtype=np.int64)
            self.starts = np.array(starts, dtype=np.int64)
            self.n = n

    def applicable(self, state: int) -> list[int]:
        masks = self.masks
        if not self.vectorized:
            return [i for i, (pre, neg) in enumerate(masks) if state & pre == pre and not state & neg]
        vec = self.vectors(state)
        missing = np.ones(self.n + 1, dtype=np.uint8)
        missing[: self.n] -= vec
        missing[self.n] = 0
        cand = np.flatnonzero(np.maximum.reduceat(missing[self.flat], self.starts) == 0).tolist()
        return [i for i in cand if not state & masks[i][1]]
