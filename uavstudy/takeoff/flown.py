"""Any take-off schedule as flown: chapter 1's closed loop behind every plan (beyond the paper).

Chapter 6's record was flown this way. Every take-off is now flown by the
tracking autopilot instead (:mod:`.tracked`, :mod:`.acceptance`: a smooth
reference with acceleration feed-forward, the navigation error in the loop,
the check on the true state at every 50 Hz step); this module stays for that
record until chapter 6 is rebuilt on the acceptance test.

Every safety statement of a planner is about its planned paths. A schedule
(launch times, paths on the shared flight clock, flight durations: the
take-off format) is flown here through chapter 1's closed-loop multirotor,
:func:`uavstudy.data.flight.track_path` (the straight segments between the
path's samples as reference, gusts and position-sensor noise at chapter 1's
defaults), and checked again as flown.

*One stream per UAV.* A UAV's flight does not depend on the others: its gusts
and its sensor noise come from a random stream of its own
(:func:`uav_streams`: child ``i`` of ``numpy.random.SeedSequence(seed)``),
and it flies its path on its own flight clock, whatever its launch time. The
whole swarm is still flown at once (numpy arrays over UAVs), and flying the
UAVs one at a time gives the same positions (``tests/test_takeoff_flown.py``).

*What is measured.* The tracking error, at the samples while the UAV is in
the air (largest and RMS), and, as flown, the closest approach and the pairs
closer than ``2R``. The flown positions are the recorded ones (they include
the 2 cm sensor noise), and the check takes straight flight between them,
each UAV shifted by its launch time, with the "absent" ground rule: a UAV
takes part from its launch to its launch plus its planned flight duration.

*How the pairs are checked.* :func:`check_on_one_clock` puts every UAV on one
clock and runs :func:`uavstudy.icdab.detect_collisions` in continuous time,
which is exact when every launch time and flight duration is a whole number
of sample periods (the batched schedules of chapter 4, whole-second launch
offsets). For any other launch times, pass ``verify=``: the exact
shifted-path verification of the take-off schedule, which merges the two
shifted clocks' breakpoints.
"""
from __future__ import annotations

import time
from dataclasses import dataclass, field
from typing import Any, Callable

import numpy as np

from .._checks import InputError, finite_array, positive, positive_int
from ..paper import COLLISION_RADIUS
from .._display import SummaryDisplay

__all__ = [
    "FlownTakeoff",
    "check_on_one_clock",
    "closest_exact",
    "closest_on_one_clock",
    "closest_uavs",
    "fly_paths",
    "fly_takeoff",
    "launches_of_batches",
    "on_one_clock",
    "schedule_arrays",
    "uav_streams",
]

#: What the flown check covers, in words (the summary and the book quote it).
FLOWN_CHECK = ("in continuous time, for straight flight between the flown positions recorded "
               "at the samples (sensor noise included), each UAV shifted by its launch time")

_GRID_TOL = 1e-9  # a launch or a flight end within this many sample periods of the grid is on it


def uav_streams(seed: int, n_uavs: int) -> list:
    """One random stream per UAV: child ``i`` of ``numpy.random.SeedSequence(seed)``.

    UAV ``i``'s stream depends on ``seed`` and ``i`` only, not on how many UAVs
    are flown with it. Beyond the paper.

    Parameters
    ----------
    seed : int
        >= 0.
    n_uavs : int
        >= 1.

    Returns
    -------
    list of numpy.random.Generator

    Examples
    --------
    >>> a, b = uav_streams(3, 2), uav_streams(3, 5)
    >>> float(a[1].standard_normal()) == float(b[1].standard_normal())
    True
    """
    seed = positive_int(seed, "seed", minimum=0)
    n = positive_int(n_uavs, "n_uavs")
    return [np.random.default_rng(child) for child in np.random.SeedSequence(seed).spawn(n)]


def fly_paths(positions: Any, times: Any, seed: int = 0, **flight_params: float) -> np.ndarray:
    """Fly every UAV along its path through chapter 1's flight model, one stream per UAV.

    Beyond the paper: :func:`uavstudy.data.flight.track_path` with
    :func:`uav_streams`, so that each UAV's flight is the one it would fly
    alone.

    Parameters
    ----------
    positions : array_like, shape (n_uavs, n_samples, 3)
        The paths, metres, on their flight clock; each UAV starts at rest on
        its first sample.
    times : array_like, shape (n_samples,)
        The flight clock, seconds, strictly increasing.
    seed : int
        Seeds the UAVs' streams (gusts and sensor noise).
    **flight_params
        Flight parameters (:func:`uavstudy.data.flight.flight_parameters`);
        chapter 1's defaults (gusts 0.5 m/s, sensor noise 0.02 m) otherwise.

    Returns
    -------
    numpy.ndarray, shape (n_uavs, n_samples, 3)
        The positions recorded as flown, metres, on the same clock.

    Examples
    --------
    >>> p = np.zeros((2, 11, 3)); p[:, :, 2] = 5.0; p[1, :, 0] = 3.0  # two hovers
    >>> q = fly_paths(p, np.arange(11.0), wind_gust=0, sensor_noise=0)
    >>> bool(np.allclose(q, p))
    True
    """
    from ..data.flight import track_path

    pos = finite_array(positions, "positions")
    if pos.ndim != 3 or pos.shape[2] != 3:
        raise InputError(f"positions must have shape (n_uavs, n_samples, 3), got {pos.shape}")
    return track_path(pos, times, uav_streams(seed, pos.shape[0]), **flight_params)


def schedule_arrays(schedule: Any) -> tuple:
    """The four arrays of a take-off schedule, checked against the format.

    Parameters
    ----------
    schedule : object or tuple
        Anything with attributes ``launch_s``, ``positions``, ``times`` and
        ``flight_s`` (a ``TakeoffSchedule``), or the tuple
        ``(launch_s, positions, times, flight_s)``.

    Returns
    -------
    (launch_s, positions, times, flight_s)
        float arrays of shapes (n,), (n, m, 3), (m,) and (n,).

    Raises
    ------
    InputError
        A shape that does not match, times that do not start at 0 or do not
        increase, a negative launch time, or a flight duration outside
        ``(0, times[-1]]``.
    """
    if isinstance(schedule, (tuple, list)):
        if len(schedule) != 4:
            raise InputError("a schedule tuple must be (launch_s, positions, times, flight_s)")
        launch, pos, t, flight = schedule
    else:
        try:
            launch, pos, t, flight = (schedule.launch_s, schedule.positions, schedule.times,
                                      schedule.flight_s)
        except AttributeError:
            raise InputError("schedule must have launch_s, positions, times and flight_s, or be "
                             "the tuple (launch_s, positions, times, flight_s)") from None
    pos = finite_array(pos, "positions")
    if pos.ndim != 3 or pos.shape[2] != 3 or pos.shape[1] < 2:
        raise InputError(f"positions must have shape (n_uavs, n_samples >= 2, 3), got {pos.shape}")
    n, m = pos.shape[:2]
    t = finite_array(t, "times", ndim=1)
    if t.size != m or t[0] != 0.0 or np.any(np.diff(t) <= 0):
        raise InputError(f"times must hold {m} strictly increasing values starting at 0 s")
    launch = finite_array(launch, "launch_s", shape=(n,))
    if np.any(launch < 0):
        raise InputError(f"launch_s must be >= 0 s, got {float(launch.min()):g}")
    flight = finite_array(flight, "flight_s", shape=(n,))
    if np.any(flight <= 0) or np.any(flight > t[-1] * (1 + 1e-12)):
        raise InputError(f"flight_s must lie in (0, {t[-1]:g}] s (the flight clock), got "
                         f"[{float(flight.min()):g}, {float(flight.max()):g}]")
    return launch, pos, t, flight


def launches_of_batches(batches: Any, delay_s: float, n_uavs: int) -> np.ndarray:
    """Every UAV's launch time in a batched schedule: batch ``b`` at ``b * delay_s``.

    The bridge from chapter 4's batches (:class:`uavstudy.icdab.Batches`, in
    launch order) to the take-off format.

    Examples
    --------
    >>> launches_of_batches([[1, 2], [0]], 25.0, 3).tolist()
    [25.0, 0.0, 0.0]
    """
    groups = getattr(batches, "batches", batches)
    n = positive_int(n_uavs, "n_uavs")
    delay = finite_array([delay_s], "delay_s")[0]
    if delay < 0:
        raise InputError(f"delay_s must be >= 0 s, got {delay:g}")
    out = np.full(n, np.nan)
    for b, members in enumerate(groups):
        members = np.asarray(members, dtype=np.int64).ravel()
        if members.size and (members.min() < 0 or members.max() >= n
                             or np.any(np.isfinite(out[members]))):
            raise InputError(f"batch {b} holds a UAV outside [0, {n - 1}] or one already batched")
        out[members] = b * delay
    if np.any(np.isnan(out)):
        raise InputError(f"{int(np.isnan(out).sum())} UAV(s) are in no batch")
    return out


def on_one_clock(launch_s: Any, positions: Any, times: Any, flight_s: Any) -> tuple:
    """Every UAV shifted by its launch time onto one clock, with its time in the air.

    Needs uniform ``times`` and every launch time and flight duration a
    whole number of sample periods; the shifted samples then fall on one
    grid, and straight flight between them is each UAV's own.

    Returns
    -------
    (numpy.ndarray, numpy.ndarray, numpy.ndarray)
        Positions of shape (n, k, 3) at the global samples ``0, dt, ..., (k -
        1) dt`` (first launch at 0), the mask (n, k) of the samples where
        each UAV is in the air, and that clock, seconds.

    Examples
    --------
    >>> p = np.zeros((2, 3, 3)); p[:, :, 0] = [0.0, 1.0, 2.0]
    >>> g, air, clock = on_one_clock([0.0, 1.0], p, [0.0, 1.0, 2.0], [2.0, 1.0])
    >>> g[1, :, 0].tolist(), air[1].tolist(), clock.tolist()
    ([0.0, 0.0, 1.0], [False, True, True], [0.0, 1.0, 2.0])
    """
    launch, pos, t, flight = schedule_arrays((launch_s, positions, times, flight_s))
    dt = np.diff(t)
    if not np.allclose(dt, dt[0], rtol=1e-9, atol=0.0):
        raise InputError("times must be uniformly spaced to put the UAVs on one clock")
    period = float(dt[0])
    lo = _whole(launch - launch.min(), period, "launch_s")
    dur = _whole(flight, period, "flight_s")
    n, m = pos.shape[:2]
    total = int((lo + dur).max()) + 1
    local = np.arange(total)[None, :] - lo[:, None]
    air = (local >= 0) & (local <= dur[:, None])
    out = np.take_along_axis(pos, np.clip(local, 0, m - 1)[:, :, None], axis=1)
    return out, air, period * np.arange(total)


def _whole(values: np.ndarray, period: float, name: str) -> np.ndarray:
    k = values / period
    near = np.rint(k)
    off = np.abs(k - near) > _GRID_TOL * np.maximum(1.0, np.abs(k))
    if np.any(off):
        raise InputError(f"{name} must be whole multiples of the sample period {period:g} s for "
                         f"this check, got {float(values[np.argmax(off)]):g} s; pass verify= "
                         f"(the take-off schedule's exact verification) for any launch time")
    return near.astype(np.int64)


def check_on_one_clock(launch_s: Any, positions: Any, times: Any, flight_s: Any,
                       threshold: float) -> dict:
    """Pairs that come closer than ``threshold`` in continuous time, every UAV at its launch.

    Straight flight between samples on each UAV's own clock, exact when
    launches and flight ends are on the sample grid (:func:`on_one_clock`);
    :func:`uavstudy.icdab.detect_collisions` in ``time_model='linear'``.

    Returns
    -------
    dict
        ``n_pairs``, ``pairs`` (shape (k, 2)), ``closest_m`` (the closest
        approach among them; None without a pair) and ``pair_last_s`` (for
        each pair, the start of its latest interval below ``threshold``,
        seconds from the first launch).
    """
    from ..icdab import detect_collisions

    thr = positive(threshold, "threshold")
    g, air, clock = on_one_clock(launch_s, positions, times, flight_s)
    rep = detect_collisions(g, threshold=thr, active=air, time_model="linear")
    closest = float(rep.closest_distances.min()) if rep.n_pairs else None
    last = np.zeros(rep.n_pairs)
    if rep.n_pairs:
        # events are sorted by pair, then interval: each pair's last event ends its run
        ends = np.r_[np.any(np.diff(rep.events[:, :2], axis=0) != 0, axis=1), True]
        last = clock[rep.events[ends, 2]]
    return {"n_pairs": rep.n_pairs, "pairs": rep.pairs, "closest_m": closest,
            "pair_last_s": last}


def closest_on_one_clock(launch_s: Any, positions: Any, times: Any, flight_s: Any,
                         threshold: float, max_distance: float = 64.0) -> dict:
    """:func:`check_on_one_clock`, and the closest approach of any two UAVs in the air.

    The closest approach is found by checking again at twice the distance
    until a pair is found (up to ``max_distance``; beyond it, ``inf``).

    Returns
    -------
    dict
        ``n_pairs`` and ``pairs`` below ``threshold``, and ``closest_m``.
    """
    below = check_on_one_clock(launch_s, positions, times, flight_s, threshold)
    reach = positive(threshold, "threshold")
    found = below["closest_m"]
    while found is None and reach < max_distance:
        reach *= 2.0
        found = check_on_one_clock(launch_s, positions, times, flight_s, reach)["closest_m"]
    return {**below, "closest_m": float("inf") if found is None else found}


def closest_exact(launch_s: Any, positions: Any, times: Any, flight_s: Any,
                  threshold: float) -> dict:
    """Pairs below ``threshold`` and the closest approach, exactly, for any launch times.

    The take-off schedule's own verification
    (:func:`uavstudy.takeoff.verify_takeoff`: the two shifted clocks'
    breakpoints merged, the closed-form minimum on every piece), with its
    reach widened until some pair is within it. Use it as ``verify=`` of
    :func:`fly_takeoff` when launch times are not on the sample grid.

    Returns
    -------
    dict
        ``pairs`` (k, 2) and ``n_pairs`` below ``threshold``, ``closest_m``
        (``inf`` when no two UAVs are ever in the air together within 1 km).

    Examples
    --------
    >>> p = np.zeros((2, 3, 3)); p[:, :, 2] = [0.0, 1.0, 2.0]
    >>> c = closest_exact([0.0, 0.5], p, [0.0, 1.0, 2.0], [2.0, 2.0], 1.0)
    >>> c["n_pairs"], c["closest_m"]
    (1, 0.5)
    """
    from .schedule import TakeoffSchedule
    from .verify import verify_takeoff

    thr = positive(threshold, "threshold")
    schedule = TakeoffSchedule(launch_s, positions, times, flight_s, "check")
    reach = 3.0 * thr
    while True:
        check = verify_takeoff(schedule, thr, 0.0, reach=reach)
        if np.isfinite(check.closest_m) or reach > 1e3:
            break
        reach *= 4.0
    return {"pairs": check.pairs_below, "n_pairs": check.n_pairs_below_threshold,
            "closest_m": float(check.closest_m)}


def closest_uavs(launch_s: Any, positions: Any, times: Any, flight_s: Any,
                 n_uavs: int = 20, start: float = 1.0) -> np.ndarray:
    """The UAVs of the pairs that come closest in a schedule, closest pair first.

    Pairs are ranked by their closest approach in continuous time (every UAV
    at its launch, on one clock, :func:`on_one_clock`); the UAVs of the
    closest pairs are taken in turn until ``n_uavs`` are found (or the swarm
    runs out). The search distance starts at ``start`` metres and doubles.

    Examples
    --------
    >>> p = np.zeros((4, 3, 3)); p[:, :, 0] = np.array([0.0, 0.6, 5.0, 5.3])[:, None]
    >>> closest_uavs(np.zeros(4), p, [0.0, 1.0, 2.0], np.full(4, 2.0), n_uavs=2).tolist()
    [2, 3]
    """
    from ..icdab import detect_collisions

    g, air, _ = on_one_clock(launch_s, positions, times, flight_s)
    want = min(positive_int(n_uavs, "n_uavs"), g.shape[0])
    reach = positive(start, "start")
    while True:
        rep = detect_collisions(g, threshold=reach, active=air, time_model="linear")
        if len(np.unique(rep.pairs)) >= want or reach > 1e4:
            break
        reach *= 2.0
    chosen: list = []
    for k in np.argsort(rep.closest_distances, kind="stable"):
        for u in rep.pairs[k].tolist():
            if u not in chosen and len(chosen) < want:
                chosen.append(u)
    return np.array(chosen, dtype=np.int64)


@dataclass(frozen=True, eq=False, repr=False)
class FlownTakeoff(SummaryDisplay):
    """A take-off schedule as flown, and what the flight did to its separation.

    Attributes
    ----------
    launch_s, times, flight_s : numpy.ndarray
        As in the planned schedule (the format's meaning).
    positions : numpy.ndarray, shape (n, m, 3)
        The positions recorded as flown, on each UAV's own flight clock.
    error_max_m, error_rms_m : float
        Tracking error, at the samples while in the air, over the swarm.
    error_max_per_uav_m : numpy.ndarray, shape (n,)
    closest_m : float
        Closest approach of two UAVs as flown (:data:`FLOWN_CHECK`).
    pairs_below_2r : numpy.ndarray, shape (k, 2)
        Pairs that come closer than ``2 * collision_radius`` as flown.
    collision_radius : float
    seed : int
    flight_params : dict
        The flight model's parameters (all of them).
    checked : str
        What the check covers, in words.
    flight_seconds, check_seconds : float
        Run times of the flight and of the check.
    """

    launch_s: np.ndarray
    positions: np.ndarray
    times: np.ndarray
    flight_s: np.ndarray
    error_max_m: float
    error_rms_m: float
    error_max_per_uav_m: np.ndarray
    closest_m: float
    pairs_below_2r: np.ndarray
    collision_radius: float
    seed: int
    flight_params: dict = field(default_factory=dict)
    checked: str = FLOWN_CHECK
    flight_seconds: float = 0.0
    check_seconds: float = 0.0

    @property
    def n_pairs_below_2r(self) -> int:
        """Number of pairs closer than ``2R`` as flown."""
        return int(len(self.pairs_below_2r))

    def summary(self) -> dict:
        """The flown figures of a schedule's summary, JSON-able."""
        return {"flown_closest_m": self.closest_m, "flown_pairs_below_2r": self.n_pairs_below_2r,
                "flown_error_max_m": self.error_max_m, "flown_error_rms_m": self.error_rms_m,
                "flown_seed": self.seed, "flown_checked": self.checked,
                "flight_seconds": self.flight_seconds, "flown_check_seconds": self.check_seconds}

    def _display_items(self) -> list:
        return [("UAVs", len(self.launch_s)), ("closest as flown (m)", self.closest_m),
                ("pairs below 2R", self.n_pairs_below_2r),
                ("tracking error max (m)", self.error_max_m),
                ("tracking error RMS (m)", self.error_rms_m)]


def fly_takeoff(schedule: Any, collision_radius: float = COLLISION_RADIUS, *, seed: int = 0,
                verify: Callable | None = None, **flight_params: float) -> FlownTakeoff:
    """Fly a take-off schedule through chapter 1's flight model and check it as flown.

    Beyond the paper (the module notes): each UAV flies its planned path on
    its own clock, from its own random stream; the flown positions are then
    launched at the planned times and checked for pairs closer than ``2R``.

    Parameters
    ----------
    schedule : TakeoffSchedule or tuple
        See :func:`schedule_arrays`.
    collision_radius : float
        ``R``, metres (> 0); pairs closer than ``2R`` as flown are reported.
    seed : int
        Seeds the UAVs' gust and noise streams (:func:`uav_streams`).
    verify : callable, optional
        ``verify(launch_s, positions, times, flight_s, threshold)`` returning a
        dict with ``pairs`` (k, 2) below ``threshold`` and ``closest_m`` (any
        two UAVs in the air); default :func:`closest_on_one_clock` (launch
        times and flight durations on the sample grid).
    **flight_params
        Flight parameters (:func:`uavstudy.data.flight.flight_parameters`).

    Returns
    -------
    FlownTakeoff

    Examples
    --------
    Two hovers 3 m apart, launched 2 s apart:

    >>> p = np.zeros((2, 11, 3)); p[:, :, 2] = 5.0; p[1, :, 0] = 3.0
    >>> f = fly_takeoff(([0.0, 2.0], p, np.arange(11.0), [10.0, 10.0]))
    >>> f.n_pairs_below_2r, bool(2.5 < f.closest_m < 3.5), bool(f.error_max_m < 0.3)
    (0, True, True)
    """
    from ..data.flight import flight_parameters
    from ..icdab.flown import tracking_error

    launch, pos, t, flight = schedule_arrays(schedule)
    radius = positive(collision_radius, "collision_radius")
    params = flight_parameters(**flight_params)
    started = time.perf_counter()
    flown = fly_paths(pos, t, seed, **params)
    flew = time.perf_counter() - started
    track = tracking_error(pos, flown, t[None, :] <= flight[:, None] * (1 + 1e-12))
    started = time.perf_counter()
    check = (verify or closest_on_one_clock)(launch, flown, t, flight, 2.0 * radius)
    checked = time.perf_counter() - started
    pairs = np.asarray(check["pairs"], dtype=np.int64).reshape(-1, 2)
    return FlownTakeoff(launch, flown, t, flight, track["error_max_m"], track["error_rms_m"],
                        track["error_max_per_uav_m"], float(check["closest_m"]), pairs, radius,
                        int(seed), params, FLOWN_CHECK, flew, checked)
