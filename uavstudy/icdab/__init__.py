"""Chapter 4: ICDAB -- collision detection, avoidance and batching (paper section 3.3).

The science imports without matplotlib; the figures are in :mod:`.plots`.
"""
from .avoidance import AvoidanceResult
from .avoidance import apply_padding
from .avoidance import avoid_collisions
from .avoidance import padding_array
from .avoidance import padding_window
from .avoidance import path_lengths
from .batching import Batches
from .batching import baseline_batches
from .batching import clique_bound
from .batching import conflict_graph
from .batching import dsatur_batches
from .batching import greedy_batches
from .batching import icdab_batches
from .detection import CollisionReport
from .detection import detect_collisions
from .detection import distance_threshold
from .pipeline import ICDABResult
from .pipeline import batching_bounds
from .pipeline import cascade_example
from .pipeline import cascade_manipulations
from .pipeline import run_icdab
from .pipeline import sweep_safe_distance
from .schedule import ScheduleResult
from .schedule import collision_curve
from .schedule import schedule_positions
from .schedule import smallest_safe_delay
from .schedule import verify_schedule

__all__ = [
    "AvoidanceResult",
    "Batches",
    "CollisionReport",
    "ICDABResult",
    "ScheduleResult",
    "apply_padding",
    "avoid_collisions",
    "baseline_batches",
    "batching_bounds",
    "cascade_example",
    "cascade_manipulations",
    "clique_bound",
    "collision_curve",
    "conflict_graph",
    "detect_collisions",
    "distance_threshold",
    "dsatur_batches",
    "greedy_batches",
    "icdab_batches",
    "padding_array",
    "padding_window",
    "path_lengths",
    "run_icdab",
    "schedule_positions",
    "smallest_safe_delay",
    "sweep_safe_distance",
    "verify_schedule",
]
