"""The PDDL front end: S-expressions, formulas, the domain and problem model, parsers."""
from tamp.pddl.domain_parser import parse_domain
from tamp.pddl.model import Domain, Problem
from tamp.pddl.problem_parser import parse_problem

__all__ = ["Domain", "Problem", "parse_domain", "parse_problem"]
