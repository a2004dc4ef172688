"""What a practitioner's baseline gives, measured the same way for each (beyond the paper).

The two baselines of the take-off study, ORCA (:mod:`.orca`) and altitude
layers (:mod:`.layers`), change the paths instead of (or as well as) the
launch times. Each returns a schedule in the take-off format -- launch
times, positions on the shared flight clock, flight durations -- and the
same figures, held by :class:`BaselineRun`:

* the *closest approach* of any two UAVs in the air and the *pairs below
  2R*, in continuous time for straight flight between the samples, each UAV
  at its launch time, with the "absent" ground rule
  (:func:`.flown.closest_on_one_clock`);
* whether every UAV *reaches its goal* (its planned destination, within the
  planner's stated tolerance and time cap);
* the *arrival delay*: landing time minus the planned landing time;
* the *path-length increase*: the 3-D length flown in the air minus the
  planned one;
* the *pad pairs*: pairs whose take-off (or landing) points are closer than
  ``2R``; launched together, such a pair is below ``2R`` at the instant it
  launches (or lands), whatever the method does in the air;
* the run time of the planner and of the check.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .._display import SummaryDisplay

__all__ = [
    "BASELINE_COLUMNS",
    "BaselineRun",
    "flown_lengths",
    "pad_pairs_below",
]

#: The flat metrics of :meth:`BaselineRun.metrics`, in order.
BASELINE_COLUMNS = (
    "planner", "n_uavs", "closest_m", "n_pairs_below_2r", "pad_pairs",
    "pairs_below_2r_beyond_pads", "last_conflict_beyond_pads_s", "goals_reached",
    "n_reached", "arrival_delay_median_s", "arrival_delay_max_s", "path_increase_total_m",
    "path_increase_median_m", "path_increase_max_m", "takeoff_makespan_s", "formation_s",
    "mission_makespan_s", "longest_flight_s", "run_seconds", "check_seconds",
)


def flown_lengths(positions: np.ndarray, times: np.ndarray, flight_s: np.ndarray) -> np.ndarray:
    """Each UAV's 3-D path length over its flight ``[0, flight_s]``, straight between samples.

    ``flight_s`` must fall on the samples (as every baseline's does).

    Examples
    --------
    >>> p = np.zeros((1, 3, 3)); p[0, :, 0] = [0.0, 3.0, 3.0]; p[0, 2, 1] = 4.0
    >>> flown_lengths(p, np.arange(3.0), np.array([2.0])).tolist()
    [7.0]
    """
    seg = np.linalg.norm(np.diff(positions, axis=1), axis=-1)     # (n, m - 1)
    inside = times[None, 1:] <= flight_s[:, None] * (1 + 1e-12) + 1e-9
    return np.where(inside, seg, 0.0).sum(axis=1)


def pad_pairs_below(positions: np.ndarray, flight_index: np.ndarray,
                    threshold: float) -> np.ndarray:
    """Pairs whose take-off or landing points are closer than ``threshold``, shape (k, 2).

    ``flight_index[i]``: the sample of UAV ``i``'s landing.

    Examples
    --------
    >>> p = np.zeros((3, 2, 3)); p[1, :, 0] = 0.5; p[2, :, 0] = 5.0
    >>> pad_pairs_below(p, np.array([1, 1, 1]), 1.0).tolist()
    [[0, 1]]
    """
    from scipy.spatial import cKDTree

    n = positions.shape[0]
    start = positions[:, 0]
    land = positions[np.arange(n), flight_index]
    pairs = set()
    for points in (start, land):
        # strictly closer than the threshold, as the detection counts
        for i, j in cKDTree(points).query_pairs(threshold * (1 - 1e-12)):
            if np.linalg.norm(points[i] - points[j]) < threshold:
                pairs.add((min(i, j), max(i, j)))
    return np.array(sorted(pairs), dtype=np.int64).reshape(-1, 2)


@dataclass(frozen=True, eq=False, repr=False)
class BaselineRun(SummaryDisplay):
    """A baseline's schedule, in the take-off format, and its figures.

    Attributes
    ----------
    planner : str
        ``'orca'`` or ``'layers'``.
    launch_s, positions, times, flight_s : numpy.ndarray
        The schedule (the take-off format's meaning): UAV ``i`` launches at
        ``launch_s[i]`` and is in the air over ``flight_s[i]`` seconds of its
        own flight clock ``times``, at ``positions[i]``.
    settings : dict
        The planner's parameters, JSON-able.
    reached : numpy.ndarray of bool, shape (n,)
        Whether each UAV reached its goal.
    arrival_delay_s : numpy.ndarray, shape (n,)
        Landing time minus planned landing time (NaN where not reached).
    path_increase_m : numpy.ndarray, shape (n,)
        Length flown minus the planned length, metres.
    closest_m : float
        Closest approach of two UAVs in the air, continuous time.
    pairs_below_2r : numpy.ndarray, shape (k, 2)
    pad_pairs : numpy.ndarray, shape (p, 2)
        Pairs whose take-off or landing points are closer than ``2R``.
    pair_last_s : numpy.ndarray, shape (k,)
        For each pair below ``2R``, the start of its latest interval below it,
        seconds from the first launch.
    run_seconds, check_seconds : float
        Run time of the planner and of the separation check.
    extra : dict
        Planner-specific figures (for example the layers and waves).
    in_formation_s : numpy.ndarray or None
        Seconds after its launch at which each UAV is in formation (the
        layers: at its cruise altitude); None: from its launch.
    """

    planner: str
    launch_s: np.ndarray
    positions: np.ndarray
    times: np.ndarray
    flight_s: np.ndarray
    settings: dict
    reached: np.ndarray
    arrival_delay_s: np.ndarray
    path_increase_m: np.ndarray
    closest_m: float
    pairs_below_2r: np.ndarray
    pad_pairs: np.ndarray
    pair_last_s: np.ndarray
    run_seconds: float
    check_seconds: float
    extra: dict = field(default_factory=dict)
    in_formation_s: np.ndarray | None = None

    @property
    def n_pairs_below_2r(self) -> int:
        """Pairs closer than ``2R`` in the air."""
        return int(len(self.pairs_below_2r))

    @property
    def pairs_below_2r_beyond_pads(self) -> int:
        """Pairs closer than ``2R`` whose pads are not: what the method itself let through."""
        pads = {tuple(p) for p in self.pad_pairs.tolist()}
        return sum(tuple(p) not in pads for p in self.pairs_below_2r.tolist())

    @property
    def last_conflict_beyond_pads_s(self) -> float:
        """When the latest pair below ``2R`` beyond the pad pairs is (NaN without one)."""
        pads = {tuple(p) for p in self.pad_pairs.tolist()}
        times = [t for p, t in zip(self.pairs_below_2r.tolist(), self.pair_last_s.tolist())
                 if tuple(p) not in pads]
        return float(max(times)) if times else float("nan")

    @property
    def goals_reached(self) -> bool:
        """Every UAV reached its goal."""
        return bool(np.all(self.reached))

    @property
    def takeoff_makespan_s(self) -> float:
        """Last launch minus first launch, seconds."""
        return float(self.launch_s.max() - self.launch_s.min())

    @property
    def mission_makespan_s(self) -> float:
        """Last landing minus first launch, seconds."""
        return float((self.launch_s + self.flight_s).max() - self.launch_s.min())

    @property
    def formation_s(self) -> float:
        """From the first launch until every UAV is in formation (:attr:`in_formation_s`)."""
        f = 0.0 if self.in_formation_s is None else np.asarray(self.in_formation_s)
        return float((self.launch_s + f).max() - self.launch_s.min())

    @property
    def longest_flight_s(self) -> float:
        """The longest time a UAV is in the air, seconds."""
        return float(self.flight_s.max())

    def metrics(self) -> dict:
        """One flat, JSON-able row (:data:`BASELINE_COLUMNS`, then :attr:`extra`)."""
        delay = self.arrival_delay_s[self.reached]
        inc = self.path_increase_m
        nan = float("nan")
        row = {"planner": self.planner, "n_uavs": int(len(self.launch_s)),
               "closest_m": self.closest_m, "n_pairs_below_2r": self.n_pairs_below_2r,
               "pad_pairs": int(len(self.pad_pairs)),
               "pairs_below_2r_beyond_pads": self.pairs_below_2r_beyond_pads,
               "last_conflict_beyond_pads_s": self.last_conflict_beyond_pads_s,
               "goals_reached": self.goals_reached,
               "n_reached": int(self.reached.sum()),
               "arrival_delay_median_s": float(np.median(delay)) if delay.size else nan,
               "arrival_delay_max_s": float(delay.max()) if delay.size else nan,
               "path_increase_total_m": float(inc.sum()),
               "path_increase_median_m": float(np.median(inc)),
               "path_increase_max_m": float(inc.max()),
               "takeoff_makespan_s": self.takeoff_makespan_s,
               "formation_s": self.formation_s,
               "mission_makespan_s": self.mission_makespan_s,
               "longest_flight_s": self.longest_flight_s,
               "run_seconds": self.run_seconds, "check_seconds": self.check_seconds}
        return {**row, **self.extra}

    def _display_items(self) -> list:
        return [("planner", self.planner), ("UAVs", len(self.launch_s)),
                ("closest (m)", self.closest_m), ("pairs below 2R", self.n_pairs_below_2r),
                ("beyond pads", self.pairs_below_2r_beyond_pads),
                ("goals reached", f"{int(self.reached.sum())}/{len(self.reached)}"),
                ("mission makespan (s)", self.mission_makespan_s)]
