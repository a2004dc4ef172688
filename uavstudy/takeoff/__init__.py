"""The study's own take-off (beyond the paper): launch times, a climb-first profile, a lower bound.

Chapter 4 launches whole batches at a uniform delay. This wing gives every UAV
its own launch time instead, in continuous time, under the ``"absent"``
ground rule by default (or one where waiting and landed UAVs count), and
says how close to the best possible that is, as planned:

* :mod:`.schedule` -- :class:`TakeoffSchedule`, the format every planner
  returns, and its three files (``launch.json``, ``paths.npz``,
  ``summary.json``);
* :mod:`.verify` -- the exact continuous-time check of a schedule, as planned
  and under launch errors within a tolerance;
* :mod:`.shifts` -- every pair's forbidden relative launch shifts, as exact
  intervals;
* :mod:`.greedy` -- earliest safe launch times, squeaky-wheel reordering and
  ejection moves;
* :mod:`.planners` -- ``dsatur``, ``batch-offsets``, ``launch-offsets`` and
  ``climb-offsets``;
* :mod:`.bounds` -- a proven lower bound for given paths (clique ordering and
  an exact MILP on the densest clusters);
* :mod:`.climb` -- the climb-first profile, whose joins a tracking autopilot
  follows, on a stated clock (10 Hz in the joins);
* :mod:`.ground` -- the ground rules (``"absent"``, ``"present"``,
  ``"occupied"``): what a UAV is before its launch and after its landing;
* :mod:`.run` -- plan, verify, bound and fly one take-off;
* :mod:`.envelopes` -- the operating envelope: the air a take-off is flown in;
* :mod:`.autopilot` and :mod:`.tracked` -- the tracking autopilot, and a
  schedule flown with it through one draw of the air (:mod:`.air`);
* :mod:`.flight_check` -- the separation of a flight on its true state at
  every 50 Hz step;
* :mod:`.acceptance` and :mod:`.risk` -- the flown acceptance test over many
  draws, and the risk of a mission losing 2R with its exact bounds.

It imports :mod:`uavstudy.data`, :mod:`uavstudy.icdab` and the base modules only.
"""
from .acceptance import Acceptance
from .acceptance import fly_plan
from .acceptance import write_acceptance
from .autopilot import AUTOPILOT_DEFAULTS
from .autopilot import SmoothReference
from .autopilot import autopilot_parameters
from .autopilot import smooth_reference
from .bounds import LowerBound
from .bounds import cluster_optimum
from .bounds import dense_clusters
from .bounds import lower_bound
from .bounds import ordering_bound
from .bounds import pad_wait_bound
from .climb import CLIMB_DEFAULTS
from .climb import TRACKING_LIMITS
from .climb import ClimbPaths
from .climb import climb_first_paths
from .climb import trackable_limits
from .envelopes import ENVELOPES
from .envelopes import Envelope
from .envelopes import envelope
from .envelopes import envelope_table
from .flight_check import FlightCheck
from .flight_check import check_tracked
from .greedy import batch_launches
from .greedy import earliest_launch
from .greedy import eject_latest
from .greedy import greedy_launches
from .greedy import precedence_order
from .greedy import squeaky_wheel
from .ground import GROUND_RULES
from .ground import OCCUPIED_HEIGHT_M
from .ground import GroundRule
from .ground import check_pads
from .ground import ground_rule
from .greedy import wait_order
from .planners import HAIR_S
from .planners import PLANNERS
from .planners import TAKEOFF_CAP_S
from .planners import cluster_order
from .planners import flight_paths
from .planners import plan_batch_offsets
from .planners import plan_climb_offsets
from .planners import plan_dsatur
from .planners import plan_launch_offsets
from .planners import plan_takeoff
from .planners import summarize
from .planners import takeoff_swarm
from .risk import clopper_pearson
from .risk import mission_risk
from .run import TakeoffRun
from .run import check_margin
from .run import run_takeoff
from .schedule import LAUNCH_FILE
from .schedule import PATHS_FILE
from .schedule import SUMMARY_FILE
from .schedule import TakeoffSchedule
from .schedule import read_schedule
from .shifts import ForbiddenShifts
from .shifts import forbidden_shifts
from .tracked import TrackedFlight
from .tracked import fly_tracked
from .verify import ScheduleCheck
from .verify import verify_takeoff

__all__ = [
    "AUTOPILOT_DEFAULTS",
    "Acceptance",
    "CLIMB_DEFAULTS",
    "ClimbPaths",
    "ENVELOPES",
    "Envelope",
    "FlightCheck",
    "ForbiddenShifts",
    "GROUND_RULES",
    "GroundRule",
    "HAIR_S",
    "LAUNCH_FILE",
    "LowerBound",
    "OCCUPIED_HEIGHT_M",
    "PATHS_FILE",
    "PLANNERS",
    "SUMMARY_FILE",
    "ScheduleCheck",
    "SmoothReference",
    "TAKEOFF_CAP_S",
    "TRACKING_LIMITS",
    "TakeoffRun",
    "TakeoffSchedule",
    "TrackedFlight",
    "autopilot_parameters",
    "batch_launches",
    "check_margin",
    "check_pads",
    "check_tracked",
    "climb_first_paths",
    "clopper_pearson",
    "cluster_optimum",
    "cluster_order",
    "dense_clusters",
    "earliest_launch",
    "eject_latest",
    "envelope",
    "envelope_table",
    "flight_paths",
    "fly_plan",
    "fly_tracked",
    "forbidden_shifts",
    "greedy_launches",
    "ground_rule",
    "lower_bound",
    "mission_risk",
    "ordering_bound",
    "pad_wait_bound",
    "plan_batch_offsets",
    "plan_climb_offsets",
    "plan_dsatur",
    "plan_launch_offsets",
    "plan_takeoff",
    "precedence_order",
    "read_schedule",
    "run_takeoff",
    "smooth_reference",
    "squeaky_wheel",
    "summarize",
    "takeoff_swarm",
    "trackable_limits",
    "verify_takeoff",
    "wait_order",
    "write_acceptance",
]
