"""Chapter 1: the swarm's trajectories (SPEC section 1)."""
from .minjerk import minimum_jerk_basis
from .minjerk import minimum_jerk_pp_coefs
from .minjerk import minimum_jerk_trajectory
from .swarm import GENERATORS
from .swarm import generate_swarm
from .swarm import sample_waypoints
from .trajectory_set import FORMATS
from .trajectory_set import TrajectorySet
from .trajectory_set import load_trajectories

__all__ = [
    "FORMATS",
    "GENERATORS",
    "TrajectorySet",
    "generate_swarm",
    "load_trajectories",
    "minimum_jerk_basis",
    "minimum_jerk_pp_coefs",
    "minimum_jerk_trajectory",
    "sample_waypoints",
]
