"""Inverse average-reward RL (docs/theory.md, section 3): eq. 18 per agent, eq. 17 jointly.

``solve`` solves the paper's program or a member of its family (soft or no sign
constraints, capped margins, feature rewards, state weights): up to ``SMALL_STATES``
states with the values eliminated by a dense dual simplex, up to ``LARGE_STATES`` as the
sparse value-variable program by HiGHS' dual simplex, beyond by Clarabel's sparse
interior point (``choose_method``; ``result.method`` and ``result.solver`` say which;
``method="generate"`` asks for constraint generation); ``solve_joint`` handles M
reward components with fixed weights;
``solve_per_agent`` solves the agent-wise decomposition serially or in a process pool;
``solve_maxent`` is maximum-entropy IRL on the average-reward criterion (from demonstrated pairs);
``select_settings`` chooses the program's settings from the tuples by cross-validation
and ``solve_from_tuples`` does both (the recommended default, docs/guide/irl.md).
"""

from mairl.irl.evaluate import constraint_values, objective_value
from mairl.irl.maxent import MaxEntIRLResult, maxent_value_and_grad, solve_maxent
from mairl.irl.per_agent import (
    PER_AGENT_METHODS,
    PerAgentSolveError,
    WorkerStartError,
    solve_per_agent,
)
from mairl.irl.problem import REGULARIZERS
from mairl.irl.selection import (
    DEFAULT_CANDIDATES,
    PAPER_SETTINGS,
    SettingsSelection,
    select_settings,
    solve_from_tuples,
)
from mairl.irl.solve import (
    LARGE_STATES,
    METHODS,
    SMALL_STATES,
    SOLVERS,
    IRLResult,
    JointIRLResult,
    choose_method,
    solve,
    solve_joint,
)

__all__ = [
    "DEFAULT_CANDIDATES",
    "LARGE_STATES",
    "METHODS",
    "PAPER_SETTINGS",
    "PER_AGENT_METHODS",
    "REGULARIZERS",
    "SMALL_STATES",
    "SOLVERS",
    "IRLResult",
    "JointIRLResult",
    "MaxEntIRLResult",
    "PerAgentSolveError",
    "SettingsSelection",
    "WorkerStartError",
    "choose_method",
    "constraint_values",
    "maxent_value_and_grad",
    "objective_value",
    "select_settings",
    "solve",
    "solve_from_tuples",
    "solve_joint",
    "solve_maxent",
    "solve_per_agent",
]
