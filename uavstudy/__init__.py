"""uavstudy: a reproducible study of Raj, Ahuja and Busnel (2024).

*AI Algorithm for Predicting and Optimizing Trajectory of UAV Swarm.*
The package holds the science; the notebooks of the book tell the story.
Three wings follow the paper's three contributions: :mod:`uavstudy.data`
(chapter 1, the swarm's trajectories), :mod:`uavstudy.prediction` (chapters
2-3, the networks) and :mod:`uavstudy.icdab` (chapter 4, collision handling);
:mod:`uavstudy.studies` runs them over seeds for the chapters, and the book's
architecture page draws the layers.

The public names below load lazily (PEP 562): ``import uavstudy`` imports no
numpy, and each name is imported from its wing on first use, so
``from uavstudy import run_icdab`` and ``uavstudy.run_icdab`` both work.
"""
from __future__ import annotations

import importlib
from typing import Any

# public name -> the module that defines it
_EXPORTS = {
    "InputError": "uavstudy._checks",
    # chapter 1: the data
    "AssumptionWarning": "uavstudy.data",
    "TrajectorySet": "uavstudy.data",
    "as_positions": "uavstudy.data",
    "as_trajectories": "uavstudy.data",
    "generate_swarm": "uavstudy.data",
    "has_waypoints": "uavstudy.data",
    "load_trajectories": "uavstudy.data",
    "minimum_jerk_basis": "uavstudy.data",
    "minimum_jerk_trajectory": "uavstudy.data",
    "sample_waypoints": "uavstudy.data",
    # chapters 2-3: prediction
    "Activation": "uavstudy.prediction",
    "FitnetRegressor": "uavstudy.prediction",
    "Network": "uavstudy.prediction",
    "PAPER_ACTIVATIONS": "uavstudy.prediction",
    "activation_names": "uavstudy.prediction",
    "fitnet": "uavstudy.prediction",
    "get_activation": "uavstudy.prediction",
    "register_activation": "uavstudy.prediction",
    "regression_metrics": "uavstudy.prediction",
    "train_axis": "uavstudy.prediction",
    "train_lm": "uavstudy.prediction",
    # chapter 4: ICDAB
    "AvoidanceResult": "uavstudy.icdab",
    "AwayFromOther": "uavstudy.icdab",
    "Batches": "uavstudy.icdab",
    "CollisionReport": "uavstudy.icdab",
    "Direction": "uavstudy.icdab",
    "ICDABResult": "uavstudy.icdab",
    "Padding": "uavstudy.icdab",
    "ScheduleResult": "uavstudy.icdab",
    "TrianglePadding": "uavstudy.icdab",
    "VerticalLift": "uavstudy.icdab",
    "avoid_collisions": "uavstudy.icdab",
    "detect_collisions": "uavstudy.icdab",
    "direction_names": "uavstudy.icdab",
    "get_direction": "uavstudy.icdab",
    "get_padding": "uavstudy.icdab",
    "padding_names": "uavstudy.icdab",
    "path_lengths": "uavstudy.icdab",
    "register_direction": "uavstudy.icdab",
    "register_padding": "uavstudy.icdab",
    "run_icdab": "uavstudy.icdab",
    "smallest_safe_delay": "uavstudy.icdab",
    "sweep_safe_distance": "uavstudy.icdab",
    "verify_schedule": "uavstudy.icdab",
}

# subpackages and modules reachable as attributes, imported on first use
_SUBMODULES = ("data", "icdab", "prediction", "takeoff", "studies", "sweep", "paper",
               "reproduction", "edition", "book", "cli")

__all__ = sorted(["__version__", *_EXPORTS])


def __getattr__(name: str) -> Any:
    if name == "__version__":
        from ._version import package_version

        value: Any = package_version()
    elif name in _EXPORTS:
        value = getattr(importlib.import_module(_EXPORTS[name]), name)
    elif name in _SUBMODULES:
        value = importlib.import_module(f"uavstudy.{name}")
    else:
        raise AttributeError(f"module 'uavstudy' has no attribute {name!r}")
    globals()[name] = value  # resolved once
    return value


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(__all__) | set(_SUBMODULES))
