"""Inverse average-reward RL (DESIGN.md section 3): eq. 18 per agent, eq. 17 jointly.

``solve`` builds the sparse value-variable program (the paper's, or a member of its
family: soft or no sign constraints, capped margins, feature rewards, state weights) and
solves it with HiGHS; ``solve_joint`` handles M reward components with fixed weights;
``solve_per_agent`` solves the agent-wise decomposition serially or in a process pool;
``select_settings`` chooses the program's settings from the tuples by cross-validation
and ``solve_from_tuples`` does both (the recommended default, docs/guide/irl.md).
"""

from mairl.irl.evaluate import constraint_values, objective_value
from mairl.irl.per_agent import PerAgentSolveError, solve_per_agent
from mairl.irl.problem import REGULARIZERS
from mairl.irl.selection import (
    DEFAULT_CANDIDATES,
    PAPER_SETTINGS,
    SettingsSelection,
    select_settings,
    solve_from_tuples,
)
from mairl.irl.solve import SOLVERS, IRLResult, JointIRLResult, solve, solve_joint

__all__ = [
    "DEFAULT_CANDIDATES",
    "PAPER_SETTINGS",
    "REGULARIZERS",
    "SOLVERS",
    "IRLResult",
    "JointIRLResult",
    "PerAgentSolveError",
    "SettingsSelection",
    "constraint_values",
    "objective_value",
    "select_settings",
    "solve",
    "solve_from_tuples",
    "solve_joint",
    "solve_per_agent",
]
