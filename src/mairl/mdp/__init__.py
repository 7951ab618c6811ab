"""Tabular MDPs: validated models, estimation from demonstrations, and exact
average-reward solvers. See :mod:`mairl.mdp.model` for the array convention."""

from mairl.mdp.average_reward import (
    OptimalSolution,
    PolicyEvaluation,
    evaluate_policy,
    gain_of,
    policy_iteration,
    relative_value_iteration,
)
from mairl.mdp.estimation import (
    UNSEEN_RULES,
    TransitionEstimate,
    estimate_transitions,
    expert_policy,
    validate_tuples,
)
from mairl.mdp.examples import cycle_mdp, random_mdp
from mairl.mdp.model import (
    TabularMDP,
    Transitions,
    expected_next,
    is_sparse,
    policy_matrix,
    shape_of,
    validate_policy,
    validate_reward,
    validate_transitions,
)

__all__ = [
    "UNSEEN_RULES",
    "OptimalSolution",
    "PolicyEvaluation",
    "TabularMDP",
    "TransitionEstimate",
    "Transitions",
    "cycle_mdp",
    "estimate_transitions",
    "evaluate_policy",
    "expected_next",
    "expert_policy",
    "gain_of",
    "is_sparse",
    "policy_iteration",
    "policy_matrix",
    "random_mdp",
    "relative_value_iteration",
    "shape_of",
    "validate_policy",
    "validate_reward",
    "validate_transitions",
    "validate_tuples",
]
