"""Inverse average-reward RL (DESIGN.md section 3): eq. 18 per agent, eq. 17 jointly.

``solve`` builds the sparse value-variable program and solves it with HiGHS;
``solve_joint`` handles M reward components with fixed weights; ``solve_per_agent``
solves the agent-wise decomposition serially or in a process pool. ``solve_maxent`` is
maximum-entropy IRL on the average-reward criterion (from demonstrated pairs).
"""

from mairl.irl.evaluate import constraint_values, objective_value
from mairl.irl.maxent import MaxEntIRLResult, maxent_value_and_grad, solve_maxent
from mairl.irl.per_agent import PER_AGENT_METHODS, PerAgentSolveError, solve_per_agent
from mairl.irl.problem import REGULARIZERS
from mairl.irl.solve import SOLVERS, IRLResult, JointIRLResult, solve, solve_joint

__all__ = [
    "PER_AGENT_METHODS",
    "REGULARIZERS",
    "SOLVERS",
    "IRLResult",
    "JointIRLResult",
    "MaxEntIRLResult",
    "PerAgentSolveError",
    "constraint_values",
    "maxent_value_and_grad",
    "objective_value",
    "solve",
    "solve_joint",
    "solve_maxent",
    "solve_per_agent",
]
