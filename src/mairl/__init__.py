"""mairl: multi-agent inverse reinforcement learning in the average-reward setting.

Subpackages are imported on demand (``import mairl.irl``); importing ``mairl``
itself loads nothing heavy and has no side effects.
"""

from mairl.errors import MairlError, SolverError, ValidationError

__version__ = "0.1.0"

__all__ = ["MairlError", "SolverError", "ValidationError", "__version__"]
