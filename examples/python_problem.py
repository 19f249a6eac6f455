"""A TAMP problem built in Python, without files: walk along the number line by sampled steps
until a number at least 7 is reached, never stepping on a bad number.

    python examples/python_problem.py
"""
from tamp.api import solve
from tamp.problem import TampProblem

DOMAIN = """
(define (domain walk)
  (:requirements :strips :negative-preconditions :action-costs)
  (:predicates (Num ?x) (Step ?x ?y) (At ?x) (Bad ?x) (Far ?x))
  (:functions (total-cost) - number (Len ?x ?y) - number)
  (:action step :parameters (?x ?y)
    :precondition (and (Step ?x ?y) (At ?x) (not (Bad ?y)))
    :effect (and (At ?y) (not (At ?x)) (increase (total-cost) (Len ?x ?y)))))
"""
STREAMS = """
(define (stream walk)
  (:stream next :inputs (?x) :domain (Num ?x) :outputs (?y) :certified (and (Num ?y) (Step ?x ?y)))
  (:predicate (Bad ?x) (Num ?x))
  (:predicate (Far ?x) (Num ?x))
  (:function (Len ?x ?y) (Step ?x ?y)))
"""


def next_numbers(x):
    yield (x + 1,)
    yield (x + 3,)


problem = TampProblem.from_python(
    DOMAIN, STREAMS, init=[("Num", 0), ("At", 0)], goal=("exists", ("?x",), ("and", ("At", "?x"), ("Far", "?x"))),
    streams={"next": next_numbers, "Bad": lambda x: x % 5 == 4, "Far": lambda x: x >= 7,
             "Len": lambda x, y: float(y - x) ** 2})
solution = solve(problem, max_time=30)
print(solution.status.value, [step.args[1] for step in solution.plan], "cost", solution.cost)
