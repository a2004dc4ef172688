"""Chapter 1: the swarm's trajectories (paper section 4; Methods and decisions: :ref:`methods-data`)."""
from .convert import AssumptionWarning
from .convert import Trajectories
from .convert import as_positions
from .convert import as_trajectories
from .convert import has_waypoints
from .layout import assign_pads
from .layout import pad_grid
from .layout import read_pads
from .minjerk import minimum_jerk_basis
from .minjerk import minimum_jerk_pp_coefs
from .minjerk import minimum_jerk_trajectory
from .swarm import GENERATORS
from .swarm import RANGE_RULES
from .swarm import generate_swarm
from .swarm import range_rule
from .swarm import sample_waypoints
from .trajectory_set import FORMATS
from .trajectory_set import TrajectorySet
from .trajectory_set import load_trajectories

__all__ = [
    "AssumptionWarning",
    "FORMATS",
    "GENERATORS",
    "RANGE_RULES",
    "TrajectorySet",
    "Trajectories",
    "as_positions",
    "as_trajectories",
    "assign_pads",
    "generate_swarm",
    "has_waypoints",
    "load_trajectories",
    "minimum_jerk_basis",
    "minimum_jerk_pp_coefs",
    "minimum_jerk_trajectory",
    "pad_grid",
    "range_rule",
    "read_pads",
    "sample_waypoints",
]
