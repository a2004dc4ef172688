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

__all__ = [
    "InputError",
    "TrajectorySet",
    "__version__",
    "generate_swarm",
    "load_trajectories",
    "minimum_jerk_basis",
    "minimum_jerk_trajectory",
    "sample_waypoints",
]
