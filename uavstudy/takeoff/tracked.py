"""A take-off schedule flown by the tracking autopilot through one draw of the air (beyond the paper).

:func:`fly_tracked` flies every UAV of a schedule (launch times, planned
paths, flight durations: the take-off format) with the tracking autopilot
(:mod:`.autopilot`) on one global clock of the autopilot's steps (50 Hz), in
one draw of an envelope's air (:mod:`.envelopes`, :mod:`.air`). It keeps the
*true* state at every step; the navigation error is in the loop (the
autopilot flies on the measured position) and never in what is checked.

*When a UAV is there.* A UAV's commanded launch is its planned one plus its
launch error; it leaves its pad, at rest on its path's first sample, at the
first autopilot step at or after that (its *flown launch*: a controller acts
at its steps), and flies its path's smooth reference on the commanded
launch's own clock, so that the planned timing of two UAVs is kept exactly
and not rounded to a step. Its landing as flown is the first step at which
its planned flight duration has elapsed on that clock. Under the ``absent``
ground rule a UAV takes part only from its flown launch to its landing;
under ``present`` a waiting UAV is a point on its pad and a landed one a
point where it landed (:meth:`TrackedFlight.dense`).

The result keeps each UAV's steps from its launch to its landing, one UAV
after another (about 120 MB for 500 UAVs x 200 s), which the flight check
(:mod:`.flight_check`) reads without copying.
"""
from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np

from .._checks import InputError, choice
from .._display import SummaryDisplay

__all__ = ["GROUND_RULES", "TrackedFlight", "fly_tracked"]

#: The ground rules a flight can be checked under (module notes).
GROUND_RULES = ("absent", "present")


@dataclass(frozen=True, eq=False, repr=False)
class TrackedFlight(SummaryDisplay):
    """One draw of a schedule flown by the tracking autopilot (the module notes).

    Attributes
    ----------
    time_step : float
        The autopilot's step ``h``, seconds.
    origin_tick : int
        Step of the global clock's first instant: its time is ``origin_tick * h``.
    launch_tick : numpy.ndarray of int, shape (n,)
        Each flown launch, in steps from the origin.
    n_steps : numpy.ndarray of int, shape (n,)
        Steps from launch to landing.
    start : numpy.ndarray of int, shape (n + 1,)
        Where each UAV's positions begin in ``positions``.
    positions : numpy.ndarray, shape (sum(n_steps + 1), 3)
        True positions at every step from launch to landing, UAV after UAV.
    planned_launch_s, flight_s : numpy.ndarray, shape (n,)
        The schedule's launch times and flight durations.
    commanded_launch_s : numpy.ndarray, shape (n,)
        Each launch with its error: the clock the UAV's reference runs on
        (its launch step is the first at or after it).
    error_max_m : numpy.ndarray, shape (n,)
        Each UAV's largest distance to its planned path (straight between its
        samples, on its flown launch's clock) at the steps in the air.
    error_rms_m : float
        The RMS of that distance over every UAV and step.
    envelope : Envelope
    flight_seed : int
    seconds : float
        Run time of the flight.
    """

    time_step: float
    origin_tick: int
    launch_tick: np.ndarray
    n_steps: np.ndarray
    start: np.ndarray
    positions: np.ndarray
    planned_launch_s: np.ndarray
    commanded_launch_s: np.ndarray
    flight_s: np.ndarray
    error_max_m: np.ndarray
    error_rms_m: float
    envelope: object
    flight_seed: int
    seconds: float = 0.0

    @property
    def n_uavs(self) -> int:
        """Number of UAVs."""
        return int(self.launch_tick.size)

    @property
    def n_ticks(self) -> int:
        """Steps of the global clock, from the first launch to the last landing, both included."""
        return int((self.launch_tick + self.n_steps).max()) + 1

    @property
    def times(self) -> np.ndarray:
        """The global clock, seconds: ``(origin_tick + k) h``."""
        return (self.origin_tick + np.arange(self.n_ticks)) * self.time_step

    @property
    def launch_s(self) -> np.ndarray:
        """Each launch as flown, seconds on the global clock."""
        return (self.origin_tick + self.launch_tick) * self.time_step

    @property
    def landing_s(self) -> np.ndarray:
        """Each landing as flown, seconds on the global clock."""
        return (self.origin_tick + self.launch_tick + self.n_steps) * self.time_step

    @property
    def takeoff_s(self) -> float:
        """Last launch minus first launch, as flown, seconds."""
        return float(self.launch_tick.max() - self.launch_tick.min()) * self.time_step

    @property
    def mission_s(self) -> float:
        """Last landing minus first launch, as flown, seconds."""
        return float((self.launch_tick + self.n_steps).max()
                     - self.launch_tick.min()) * self.time_step

    def track(self, uav: int) -> np.ndarray:
        """UAV ``uav``'s true positions from its launch to its landing, shape (n_steps + 1, 3)."""
        i = int(uav)
        return self.positions[self.start[i]:self.start[i + 1]]

    def dense(self, ground: str = "absent") -> np.ndarray:
        """Every UAV's true position at every step of the global clock, shape (n, m, 3).

        Under ``absent`` NaN before its launch and after its landing; under
        ``present`` its pad before and its landing point after.
        """
        ground = choice(ground, "ground", GROUND_RULES)
        out = np.full((self.n_uavs, self.n_ticks, 3), np.nan)
        for i in range(self.n_uavs):
            k0, k1 = int(self.launch_tick[i]), int(self.launch_tick[i] + self.n_steps[i])
            own = self.track(i)
            out[i, k0:k1 + 1] = own
            if ground == "present":
                out[i, :k0] = own[0]
                out[i, k1 + 1:] = own[-1]
        return out

    def _display_items(self) -> list:
        return [("UAVs", self.n_uavs), ("envelope", getattr(self.envelope, "name", "")),
                ("flight seed", self.flight_seed), ("take-off as flown (s)", self.takeoff_s),
                ("tracking error max (m)", float(self.error_max_m.max())),
                ("tracking error RMS (m)", self.error_rms_m)]


def fly_tracked(schedule, envelope="default", flight_seed: int = 0, *, reference=None,
                winds: dict | None = None, **autopilot: float) -> TrackedFlight:
    """Fly a schedule with the tracking autopilot through one draw of an envelope's air.

    Beyond the paper (the module notes).

    Parameters
    ----------
    schedule : TakeoffSchedule or tuple
        ``(launch_s, positions, times, flight_s)`` or anything with those
        attributes (``uavstudy.takeoff.flown.schedule_arrays``); ``times`` may be any
        strictly increasing flight clock from 0.
    envelope : str or Envelope
        The air (:func:`.envelopes.envelope`).
    flight_seed : int
        The draw's seed (``uavstudy.takeoff.air.air_streams``), >= 0.
    reference : SmoothReference, optional
        The paths' smooth reference (:func:`.autopilot.smooth_reference`),
        computed once per plan and passed again for every draw.
    winds : dict, optional
        Filled with ``uav -> (n_steps, 3)`` arrays: the air's velocity at each
        step of those UAVs (its keys say which), for a cross-check flown
        through the same air.
    **autopilot
        Gains, limits and vehicle (:func:`.autopilot.autopilot_parameters`).

    Returns
    -------
    TrackedFlight

    Examples
    --------
    Two hovers 3 m apart in calm air are held:

    >>> p = np.zeros((2, 11, 3)); p[:, :, 2] = 5.0; p[1, :, 0] = 3.0
    >>> f = fly_tracked(([0.0, 2.0], p, np.arange(11.0), [10.0, 10.0]), "calm")
    >>> f.launch_s.tolist(), bool(f.error_max_m.max() < 1e-9)
    ([0.0, 2.0], True)
    """
    from ._autopilot_kernel import fly_uav
    from .air import NORMALS_PER_FIX, air_streams, flown_launch_ticks, gauss_markov, ticks_per_fix
    from .autopilot import _kernel_parameters, autopilot_parameters, smooth_reference
    from .envelopes import envelope as make_envelope
    from .flown import schedule_arrays

    started = time.perf_counter()
    launch, pos, t, flight = (np.array(a, dtype=float) for a in schedule_arrays(schedule))
    env = make_envelope(envelope)
    p = autopilot_parameters(**autopilot)
    h = p["time_step"]
    tpf = ticks_per_fix(env.fix_rate_hz, h)
    n = launch.size
    ref = smooth_reference(pos, t, flight) if reference is None else reference
    if ref.n_uavs != n or not np.array_equal(ref.flight_s, np.minimum(flight, t[-1])):
        raise InputError(f"reference must be the smooth reference of these {n} paths")
    uav_rng, shared_rng = air_streams(flight_seed, n)
    unit = np.array([g.standard_normal() for g in uav_rng])  # each UAV's first normal
    commanded = launch + env.launch_jitter_s * unit
    ticks = flown_launch_ticks(commanded, 0.0, h)
    phase = np.clip(ticks * h - commanded, 0.0, h)  # the flight clock at the launch step
    steps = np.ceil((flight - phase) / h - 1e-9).astype(np.int64)
    origin = int(ticks.min())
    tick0 = ticks - origin
    last = int((tick0 + steps).max())
    n_fix = last // tpf + 2
    # the mean wind and the shared gust at every fix of the global clock
    a_w = float(np.exp(-tpf * h / env.gust_time_constant_s))
    a_b = float(np.exp(-tpf * h / env.nav_bias_time_constant_s))
    rho = env.gust_correlation
    base = np.tile(np.asarray(env.mean_wind, dtype=float), (n_fix, 1))
    if env.gust_sd_m_s > 0 and rho > 0:
        base += gauss_markov(shared_rng.standard_normal((n_fix, 3)),
                             env.gust_sd_m_s * np.sqrt(rho), a_w)
    noisy = env.gust_sd_m_s > 0 or env.nav_noise_m > 0 or env.nav_bias_m > 0
    prm = _kernel_parameters(p, env.gust_sd_m_s * np.sqrt(1.0 - rho), a_w, env.nav_noise_m,
                             env.nav_bias_m, a_b, tpf)
    start = np.r_[0, np.cumsum(steps + 1)].astype(np.int64)
    out = np.empty((int(start[-1]), 3))
    err_max = np.empty(n)
    err_sq = 0.0
    none = np.zeros((0, NORMALS_PER_FIX))
    no_wind = np.zeros((0, 3))
    if winds is not None:
        for i in list(winds):
            winds[int(i)] = np.zeros((int(steps[int(i)]), 3))
    for i in range(n):
        bk, coef = ref.pieces(i)
        if noisy:
            rows = (int(tick0[i] + steps[i]) // tpf) - int(tick0[i]) // tpf + 2
            xi = uav_rng[i].standard_normal((rows, NORMALS_PER_FIX))
        else:
            xi = none
        e_max, e_sq, ok = fly_uav(out[start[i]:start[i + 1]], int(steps[i]), float(phase[i]),
                                  bk, coef,
                                  float(flight[i]), t, pos[i], prm, base, int(tick0[i]), xi,
                                  no_wind if winds is None or i not in winds else winds[i])
        if not ok:
            raise InputError(f"the flight of UAV {i} diverged; use gentler gains or a smaller "
                             f"time_step")
        err_max[i] = e_max
        err_sq += e_sq
    return TrackedFlight(h, origin, tick0, steps, start, out, launch, commanded, flight,
                         err_max, float(np.sqrt(err_sq / max(1, int(steps.sum())))), env,
                         int(flight_seed), time.perf_counter() - started)
