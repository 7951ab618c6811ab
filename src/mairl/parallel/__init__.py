"""Executors for mairl's parallel parts, and the large-grid pipeline.

``from mairl.parallel import get_executor`` gives ``serial`` / ``process`` / ``ray``
executors with one ``map`` contract; ``mairl.parallel.pipeline.run_grid_pipeline`` runs
demonstrate -> IRL -> train -> evaluate on an R x C traffic grid.
"""

from mairl.parallel.executors import (
    EXECUTOR_NAMES,
    Executor,
    ProcessExecutor,
    RayExecutor,
    SerialExecutor,
    TaskFailures,
    get_executor,
    spawn_seeds,
)

__all__ = [
    "EXECUTOR_NAMES",
    "Executor",
    "ProcessExecutor",
    "RayExecutor",
    "SerialExecutor",
    "TaskFailures",
    "get_executor",
    "spawn_seeds",
]
