"""Project-wide exception types.

``ValidationError`` subclasses ``ValueError`` so that callers that catch the
standard exception keep working; the message always names the bad value.
"""


class MairlError(Exception):
    """Base class of every error mairl raises on purpose."""


class ValidationError(MairlError, ValueError):
    """An input failed validation; the message names the value and its shape."""


class SolverError(MairlError, RuntimeError):
    """An optimisation solver did not return an optimal solution.

    ``status`` holds the solver's own status string so that callers can react.
    """

    def __init__(self, message: str, *, status: str = "unknown") -> None:
        super().__init__(message)
        self.status = status
