"""uavstudy: a reproducible study of Raj, Ahuja and Busnel (2024).

*AI Algorithm for Predicting and Optimizing Trajectory of UAV Swarm.*
The package holds the science; the notebooks of the book tell the story.
"""
from importlib.metadata import PackageNotFoundError, version

try:
    __version__ = version("uavstudy")
except PackageNotFoundError:  # running from a source tree that is not installed
    __version__ = "0.0.0+unknown"

from ._checks import InputError
from .data import TrajectorySet
from .data import generate_swarm
from .data import load_trajectories
from .data import minimum_jerk_basis
from .data import minimum_jerk_trajectory
from .data import sample_waypoints
from .icdab import detect_collisions
from .icdab import run_icdab
from .icdab import smallest_safe_delay
from .icdab import sweep_safe_distance
from .prediction import ACTIVATIONS
from .prediction import fitnet
from .prediction import get_activation
from .prediction import regression_metrics
from .prediction import run_grid
from .prediction import train_axis
from .prediction import train_lm

__all__ = [
    "ACTIVATIONS",
    "InputError",
    "TrajectorySet",
    "__version__",
    "detect_collisions",
    "fitnet",
    "generate_swarm",
    "get_activation",
    "load_trajectories",
    "minimum_jerk_basis",
    "minimum_jerk_trajectory",
    "regression_metrics",
    "run_grid",
    "run_icdab",
    "sample_waypoints",
    "smallest_safe_delay",
    "sweep_safe_distance",
    "train_axis",
    "train_lm",
]
