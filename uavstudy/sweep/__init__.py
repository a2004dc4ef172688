"""Sweeps: a task run on every (parameters, seed) cell of a grid, resumable, on one machine or many.

:func:`run_grid` is the runner; tasks are registered by name
(:func:`register_task`), and the study's two are built in: ``"icdab"``
(chapter 4) and ``"train"`` (chapter 2). Cells run in a local process pool by
default, or on any ``concurrent.futures`` executor, a Dask cluster included
(``pip install -e '.[cluster]'``).
"""
from .grid import cell_key
from .grid import describe
from .grid import expand_grid
from .runner import SweepResult
from .runner import run_grid
from .study_tasks import icdab_record
from .study_tasks import train_record
from .tasks import REQUIRED
from .tasks import Task
from .tasks import get_task
from .tasks import register_task
from .tasks import task_names
from .tasks import unregister_task

__all__ = [
    "REQUIRED",
    "SweepResult",
    "Task",
    "cell_key",
    "describe",
    "expand_grid",
    "get_task",
    "icdab_record",
    "register_task",
    "run_grid",
    "task_names",
    "train_record",
    "unregister_task",
]
