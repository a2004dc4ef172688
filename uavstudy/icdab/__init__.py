"""Chapter 4: ICDAB -- collision detection, avoidance and batching (paper section 3.3).

Start from a :class:`Swarm`: the validated paths with their
:class:`SafetyParams` (the paper's constants by default), whose conflicts, in
either time model, are found once and shared by avoidance, batching, the
schedule and the take-off strategies. Every safety function defaults to
continuous time (``time_model='linear'``, :mod:`.safety` says why); the
paper's counts are at the samples (``time_model='samples'``).

The science imports without matplotlib; the figures are in :mod:`.plots`. Beyond the
paper: :mod:`.takeoff` (take-off time as the outcome), :mod:`.smooth` (a flyable
padding) and :mod:`.flown` (the avoided paths through the flight model); every figure
of chapter 4 on one swarm, for the sweep over seeds, is one layer up
(:func:`uavstudy.studies.seed_record`). The
extension point is :mod:`.strategies`: a padding (the shape of a manoeuvre)
and a direction (which way it moves), each a small class with one method,
registered by name with :func:`register_padding` / :func:`register_direction`.
"""
from .avoidance import AvoidanceResult
from .avoidance import apply_padding
from .avoidance import avoid_collisions
from .avoidance import avoidance_sweep
from .avoidance import path_lengths
from .batching import Batches
from .batching import baseline_batches
from .batching import clique_bound
from .batching import conflict_graph
from .batching import dsatur_batches
from .batching import greedy_batches
from .batching import icdab_batches
from .detection import CollisionReport
from .detection import airborne_mask
from .detection import detect_collisions
from .detection import distance_threshold
from .flown import fly_schedule
from .flown import tracking_error
from .flyability import LIMIT_NAMES
from .flyability import flight_limits
from .flyability import path_kinematics
from .pads import close_pair_probability
from .pads import expected_pad_pairs
from .pads import pad_pairs
from .pipeline import ICDABResult
from .pipeline import ICDABView
from .pipeline import SWEEP_COLUMNS
from .pipeline import batching_bounds
from .pipeline import cascade_example
from .pipeline import cascade_manipulations
from .pipeline import run_icdab
from .pipeline import sweep_safe_distance
from .safety import DEFAULT_TIME_MODEL
from .safety import TIME_MODELS
from .safety import SafetyParams
from .schedule import ScheduleResult
from .schedule import collision_curve
from .schedule import schedule_positions
from .schedule import smallest_safe_delay
from .schedule import verify_schedule
from .smooth import SmoothPadding
from .strategies import AwayFromOther
from .strategies import Direction
from .strategies import Padding
from .strategies import TrianglePadding
from .strategies import VerticalLift
from .strategies import direction_names
from .strategies import get_direction
from .strategies import get_padding
from .strategies import padding_array
from .strategies import padding_names
from .strategies import padding_window
from .strategies import register_direction
from .strategies import register_padding
from .swarm import Swarm
from .takeoff import STRATEGIES
from .takeoff import STRATEGY_COLUMNS
from .takeoff import TakeoffPlan
from .takeoff import takeoff_plans
from .takeoff import takeoff_strategies

__all__ = [
    "AvoidanceResult",
    "AwayFromOther",
    "Batches",
    "CollisionReport",
    "DEFAULT_TIME_MODEL",
    "Direction",
    "ICDABResult",
    "ICDABView",
    "LIMIT_NAMES",
    "Padding",
    "STRATEGIES",
    "STRATEGY_COLUMNS",
    "SWEEP_COLUMNS",
    "SafetyParams",
    "ScheduleResult",
    "SmoothPadding",
    "Swarm",
    "TIME_MODELS",
    "TakeoffPlan",
    "TrianglePadding",
    "VerticalLift",
    "airborne_mask",
    "apply_padding",
    "avoid_collisions",
    "avoidance_sweep",
    "baseline_batches",
    "batching_bounds",
    "cascade_example",
    "cascade_manipulations",
    "clique_bound",
    "close_pair_probability",
    "collision_curve",
    "conflict_graph",
    "detect_collisions",
    "direction_names",
    "distance_threshold",
    "dsatur_batches",
    "expected_pad_pairs",
    "flight_limits",
    "fly_schedule",
    "get_direction",
    "get_padding",
    "greedy_batches",
    "icdab_batches",
    "pad_pairs",
    "padding_array",
    "padding_names",
    "padding_window",
    "path_kinematics",
    "path_lengths",
    "register_direction",
    "register_padding",
    "run_icdab",
    "schedule_positions",
    "smallest_safe_delay",
    "sweep_safe_distance",
    "takeoff_plans",
    "takeoff_strategies",
    "tracking_error",
    "verify_schedule",
]
