"""Normalization and grounding of PDDL tasks."""
from tamp.grounding.instantiate import Grounding, ground
from tamp.grounding.normalize import NormalTask, normalize

__all__ = ["Grounding", "NormalTask", "ground", "normalize"]
