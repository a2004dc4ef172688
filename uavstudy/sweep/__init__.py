"""Sweeps: a task run on every (parameters, seed) cell of a grid, resumable, on one machine or many.

:func:`run_grid` is the runner; tasks are registered by name
(:func:`register_task`). The runner knows tasks, not science: the study's
tasks (``"icdab"``, ``"icdab_seeds"``, ``"train"``) are defined in
:mod:`uavstudy.studies` and found through a registry that layer fills
(:mod:`.tasks`). Cells run in a local process pool by default, or on any
``concurrent.futures`` executor, a Dask cluster included
(``pip install -e '.[cluster]'``).
"""
from .grid import cell_key
from .grid import describe
from .grid import expand_grid
from .runner import SweepResult
from .runner import grid_digest
from .runner import run_grid
from .tasks import ENTRY_POINT_GROUP
from .tasks import REQUIRED
from .tasks import Task
from .tasks import add_tasks
from .tasks import get_task
from .tasks import register_task
from .tasks import task_names
from .tasks import unregister_task

__all__ = [
    "ENTRY_POINT_GROUP",
    "REQUIRED",
    "SweepResult",
    "Task",
    "add_tasks",
    "cell_key",
    "describe",
    "expand_grid",
    "get_task",
    "grid_digest",
    "register_task",
    "run_grid",
    "task_names",
    "unregister_task",
]
