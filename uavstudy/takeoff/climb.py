"""The climb-first profile: leave the pad at once, then join the minimum-jerk path smoothly.

Beyond the paper. The study's minimum-jerk paths leave their pads slowly:
position, velocity, acceleration and jerk are all zero at take-off, so a
UAV is still within 1 m of its pad about 18 s after launch, and a neighbour
on a pad closer than ``2R`` must wait that long. The climb-first profile
changes only the first and last seconds of each path:

1. a vertical climb of height ``h`` from the pad (``h = 0``: none), rest to
   rest, the quintic ``z = h (10 u^3 - 15 u^4 + 6 u^5)`` over the shortest
   time within the trackable limits below (its peak speed is
   ``1.875 h / t``, acceleration ``5.77 h / t^2`` and jerk ``60 h / t^3``);
2. a join from the top of the climb, at rest, onto the path at its time
   ``t_join`` (each UAV its own, see below): the quintic Hermite curve
   matching the path's position, velocity and acceleration there, so the
   whole profile is twice continuously differentiable. Its end is the
   earliest whole sample of the data's clock at which the join keeps the
   trackable limits (checked at 400 points per join, with 1 % to spare)
   and never sinks below the top of the climb (``h`` above the pad: the
   climb clears the ground, and the join keeps it cleared);
3. the path itself from ``t_join`` to ``T - t_land`` (``T``: its last
   sample), flown earlier by as much as the join saved;
4. the mirror at landing: a join from the path at ``T - t_land`` to rest
   ``h`` above the destination pad, and a vertical descent.

*Trackable limits* (:data:`TRACKING_LIMITS`, :func:`trackable_limits`).
The joins must be followed by a tracking autopilot, not merely be possible
for the vehicle: speeds at most 90 % of the flight model's limits (5 and
2 m/s), accelerations at most a quarter of its limits (1.42 m/s^2
horizontal, 1.80 climbing, 2.21 descending; :func:`uavstudy.icdab.flight_limits`)
and jerk at most 0.5 m/s^3 horizontally and vertically. The jerk limit is
the one that binds: the flight model's attitude loop (6 rad/s, damping 1)
lags a changing acceleration by ``2 zeta / omega = 1/3`` s, and with
velocity and acceleration feed-forward a cascade of P loops with chapter
1's gains (``k_p = 1``, ``k_v = 2`` 1/s) then lags its reference by about
``jerk / (3 k_p k_v)``: 0.5 m/s^3 keeps that below 0.1 m.

*Join time per UAV.* Each UAV joins at ``join_time`` when a join there keeps
the limits; otherwise at the latest earlier sample at which one does, and
failing that at the earliest later one up to the path's midpoint; a UAV
with none is refused with one line. The landing joins are chosen the same
way at ``landing_join_time`` before the path's end (default: the same as
``join_time``).

*The clock of the paths (a stated time grid).* The data's samples (1 s in
the study), and a sample every ``sample_step`` (0.1 s, 10 Hz) wherever some
UAV is on its climb, a join or its descent: from launch to the latest end
of a take-off join, and over the union of the landing windows. A UAV that is
on its kept path at a finer sample holds the path's own position there:
exact for a minimum-jerk set that knows its waypoints, otherwise straight
between the data's samples. The planned path is, as every path of the
study, straight flight between the samples of this clock; the forbidden
shifts, the check and the independent checker work on straight segments of
any length, so a finer clock is only more data for them.

The profile keeps the data's path where it keeps it: a minimum-jerk cruise
faster than the flight model allows (the constant-density swarms from about
2,000 UAVs, whose 200 s paths cross wider areas) stays so, and
:meth:`ClimbPaths.flyable` reports it rather than refusing the profile.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .._checks import InputError, positive, real
from ._profile import (_SPARE, _fine_clock, _kept_length, _kept_positions, _length, _path_state,
                       _positions, _quintic, _rise, _times, _within_limits)

__all__ = ["CLIMB_DEFAULTS", "ClimbPaths", "TRACKING_LIMITS", "climb_first_paths",
           "trackable_limits"]

#: The profile's defaults: climb height (m), join time on the path's clock (s), fine step (s).
CLIMB_DEFAULTS = {"height": 0.0, "join_time": 30.0, "sample_step": 0.1}
#: What the joins keep: shares of the flight model's speed and acceleration limits, and jerk.
TRACKING_LIMITS = {"speed_share": 0.9, "acceleration_share": 0.25, "jerk": 0.5}
#: The names of the trackable limits, in order (m/s, m/s^2, m/s^3).
LIMIT_KEYS = ("horizontal_speed", "vertical_speed", "horizontal_acceleration",
              "climb_acceleration", "descent_acceleration", "horizontal_jerk", "vertical_jerk")


def trackable_limits(limits: dict | None = None, *,
                     speed_share: float = TRACKING_LIMITS["speed_share"],
                     acceleration_share: float = TRACKING_LIMITS["acceleration_share"],
                     jerk: float = TRACKING_LIMITS["jerk"]) -> dict:
    """The limits the joins keep: shares of the flight model's, and a jerk limit (module notes).

    Parameters
    ----------
    limits : dict, optional
        The vehicle's speed and acceleration limits (default: the flight
        model's, :func:`uavstudy.icdab.flight_limits`).
    speed_share, acceleration_share : float
        Shares of those limits, in (0, 1].
    jerk : float
        m/s^3, of the horizontal jerk's norm and of the vertical jerk.

    Returns
    -------
    dict
        The keys of ``LIMIT_KEYS``.

    Examples
    --------
    >>> {k: round(v, 2) for k, v in trackable_limits().items()}  # doctest: +NORMALIZE_WHITESPACE
    {'horizontal_speed': 4.5, 'vertical_speed': 1.8, 'horizontal_acceleration': 1.42,
     'climb_acceleration': 1.8, 'descent_acceleration': 2.21, 'horizontal_jerk': 0.5,
     'vertical_jerk': 0.5}
    """
    from ..icdab import flight_limits

    lim = flight_limits() if limits is None else dict(limits)
    s = real(speed_share, "speed_share", minimum=0.0, maximum=1.0, strict_minimum=True)
    a = real(acceleration_share, "acceleration_share", minimum=0.0, maximum=1.0,
             strict_minimum=True)
    j = positive(jerk, "jerk")
    return {"horizontal_speed": s * lim["horizontal_speed"],
            "vertical_speed": s * lim["vertical_speed"],
            "horizontal_acceleration": a * lim["horizontal_acceleration"],
            "climb_acceleration": a * lim["climb_acceleration"],
            "descent_acceleration": a * lim["descent_acceleration"],
            "horizontal_jerk": j, "vertical_jerk": j}


@dataclass(frozen=True, eq=False)
class ClimbPaths:
    """Climb-first paths on their own flight clock, and what they change.

    Attributes
    ----------
    positions : numpy.ndarray, shape (n, m, 3)
        The planned paths; after its landing a UAV's samples hold its landing point.
    times : numpy.ndarray, shape (m,)
        The flight clock (from 0): the data's samples and the finer ones of
        the module notes; it ends at the last landing.
    flight_s : numpy.ndarray, shape (n,)
        Each flight's duration (a whole number of the data's sample periods).
    height : float
    join_time, landing_join_time : numpy.ndarray, shape (n,)
        Each UAV's take-off join time on the path's clock, and its landing
        join time before the path's end, seconds.
    climb_s : float
        Duration of the vertical climb (and of the descent).
    join_s, landing_s : numpy.ndarray, shape (n,)
        Flight-clock time at which each UAV reaches the path (its climb and
        join), and the time from leaving it to landing.
    kept : numpy.ndarray of int, shape (n, 2)
        The data's samples kept, first and last index.
    original_length_m, length_m : numpy.ndarray, shape (n,)
        Path lengths before and after.
    kept_length_m : numpy.ndarray, shape (n,)
        Length of the part that is still the data's path.
    head, tail : numpy.ndarray, shape (n, 6, 3)
        The joins' quintic coefficients in the join's own time, 0 to 1: from
        the climb's top to the path, and (in time before touch-down) from the
        descent's top back to the path.
    limits : dict
        The trackable limits the joins keep (:func:`trackable_limits`).
    sample_step : float
        The fine step of the clock, seconds.
    requested_join_time : float
        The ``join_time`` asked for (the first choice of every UAV).
    source : TrajectorySet
        The data the profile was made from (its kept part).
    """

    positions: np.ndarray
    times: np.ndarray
    flight_s: np.ndarray
    height: float
    join_time: np.ndarray
    landing_join_time: np.ndarray
    climb_s: float
    join_s: np.ndarray
    landing_s: np.ndarray
    kept: np.ndarray
    original_length_m: np.ndarray
    length_m: np.ndarray
    kept_length_m: np.ndarray
    head: np.ndarray
    tail: np.ndarray
    limits: dict
    sample_step: float
    requested_join_time: float
    source: object

    @property
    def n_uavs(self) -> int:
        """Number of UAVs."""
        return int(self.flight_s.size)

    def profile(self, uav: int, tau) -> np.ndarray:
        """The profile of one UAV at flight times ``tau`` (seconds), continuous in time.

        The climb, the joins and the descent are the module's curves; the
        kept part is the data's path (exact for a minimum-jerk set that
        knows its waypoints, otherwise straight between its samples).
        """
        tau = np.atleast_1d(np.asarray(tau, dtype=float))
        i = int(uav)
        k = tau.size
        out = _kept_positions(self.source, np.full(k, i),
                              np.clip(tau - self.join_s[i] + self.join_time[i], 0.0,
                                      self._clock()[-1]))
        end = self.flight_s[i]
        for where, pad, coef, dur, at in (
                (tau <= self.join_s[i], self.positions[i, 0], self.head[i],
                 self.join_s[i] - self.climb_s, tau),
                (tau >= end - self.landing_s[i], self.positions[i, -1], self.tail[i],
                 self.landing_s[i] - self.climb_s, np.maximum(end - tau, 0.0))):
            e = int(np.count_nonzero(where))
            if e:
                out[where] = _rise(np.tile(pad, (e, 1)), self.height, self.climb_s,
                                   np.repeat(coef[:, None, :], e, axis=1), np.full(e, dur),
                                   at[where])
        return out

    def _clock(self) -> np.ndarray:
        return self.source.times - self.source.times[0]

    def settings(self) -> dict:
        """The profile's parameters, JSON-able."""
        return {"climb_height_m": self.height, "join_time_s": self.requested_join_time,
                "join_time_s_range": [float(self.join_time.min()), float(self.join_time.max())],
                "landing_join_time_s_range": [float(self.landing_join_time.min()),
                                              float(self.landing_join_time.max())],
                "join_duration_s_range": [float((self.join_s - self.climb_s).min()),
                                          float((self.join_s - self.climb_s).max())],
                "sample_step_s": self.sample_step,
                "trackable_limits": dict(self.limits),
                "profile": "vertical climb, quintic join onto the path within the trackable "
                           "limits (acceleration and jerk), the mirror at landing"}

    def flyable(self) -> dict:
        """Which UAVs' climb-first paths keep the flight model's limits at the samples.

        ``uavstudy.icdab.flyability.flyability`` of the paths on their
        clock: the joins keep the tighter trackable limits by construction,
        so a break lies on the kept part, the data's own.
        """
        from ..icdab.flyability import flyability

        return flyability(self.positions, times=self.times)

    def changes(self):
        """Per UAV: path length, arrival and which part is still the data's path.

        Returns
        -------
        pandas.DataFrame
            Indexed by ``uav``: ``length_m``, ``extra_length_m``,
            ``flight_s``, ``arrival_change_s`` (landing after launch, minus
            the data path's: negative is earlier), ``join_time_s``,
            ``join_s`` (launch to on the path), ``join_duration_s``,
            ``landing_s`` and ``kept_length_share``.
        """
        import pandas as pd

        frame = pd.DataFrame({
            "length_m": self.length_m, "extra_length_m": self.length_m - self.original_length_m,
            "flight_s": self.flight_s, "arrival_change_s": self.flight_s - self._clock()[-1],
            "join_time_s": self.join_time, "join_s": self.join_s,
            "join_duration_s": self.join_s - self.climb_s, "landing_s": self.landing_s,
            "kept_length_share": self.kept_length_m / self.original_length_m})
        frame.index.name = "uav"
        return frame


def _shortest_joins(swarm, start, lim, t_climb, dt, first_k, targets, ground, landing):
    """Per UAV: the join time (a sample index of the path) and the shortest join's length.

    ``targets`` is the order of sample indices to try (the module notes);
    returns ``(index, k, coefficients)``: the path's sample joined, the
    join's end in samples from launch (``k dt``; landing: from the path to
    touch-down) and its quintic (6, n, 3).
    """
    n = start.shape[0]
    index = np.full(n, -1, dtype=np.int64)
    steps = np.zeros(n, dtype=np.int64)
    coef = np.zeros((6, n, 3))
    zero = np.zeros((n, 3))
    m = swarm.times.size
    for target in targets:
        todo = np.flatnonzero(index < 0)
        if todo.size == 0:
            break
        sample = m - 1 - target if landing else target
        p1, v1, a1 = _path_state(swarm, todo, sample, dt)
        if landing:
            v1 = -v1  # in time before touch-down: the mirror of a take-off
        for k in range(first_k, target + 1):
            if todo.size == 0:
                break
            dur = np.full(todo.size, k * dt - t_climb)
            c = _quintic(start[todo], zero[todo], zero[todo], p1, v1, a1, dur)
            ok = _within_limits(c, dur, lim, ground[todo])
            got = todo[ok]
            index[got], steps[got] = target, k
            coef[:, got] = c[:, ok]
            todo, p1, v1, a1 = todo[~ok], p1[~ok], v1[~ok], a1[~ok]
    if np.any(index < 0):
        u = int(np.flatnonzero(index < 0)[0])
        raise InputError(f"UAV {u}: no {'landing' if landing else 'take-off'} join onto its "
                         f"path keeps the trackable limits above the climb's top at any join "
                         f"time up to the path's midpoint; try a lower height or looser limits")
    return index, steps, coef


def _targets(j0: int, first: int, last: int) -> list:
    """Join samples in the order tried: ``j0``, then earlier ones, then later ones."""
    return [j0] + list(range(j0 - 1, first - 1, -1)) + list(range(j0 + 1, last + 1))


def climb_first_paths(data, height: float = CLIMB_DEFAULTS["height"],
                      join_time: float = CLIMB_DEFAULTS["join_time"], *,
                      landing_join_time: float | None = None,
                      sample_step: float = CLIMB_DEFAULTS["sample_step"],
                      limits: dict | None = None, times=None) -> ClimbPaths:
    """The climb-first profile of every path (see the module notes).

    Parameters
    ----------
    data : TrajectorySet, path or array_like (n_uavs, n_samples, 3)
        The study's paths (uniform clock; each starts on its pad and ends on
        its destination pad).
    height : float
        Vertical climb and descent, metres (>= 0; 0 joins directly).
    join_time : float
        The first choice of every UAV's join time on the path's clock,
        seconds: a sample, after the climb and at most the path's midpoint.
    landing_join_time : float, optional
        The same before the path's end, for the landing join (default:
        ``join_time``).
    sample_step : float
        The fine step of the clock in the joins, seconds: a whole fraction
        of the data's sample period, at most 0.1 s (10 Hz or finer).
    limits : dict, optional
        The limits the climb and the joins keep (default:
        :func:`trackable_limits`; the keys of ``LIMIT_KEYS``).
    times : array_like, optional
        Sample times of a bare array.

    Returns
    -------
    ClimbPaths

    Examples
    --------
    >>> from uavstudy.data import generate_swarm
    >>> c = climb_first_paths(generate_swarm(5, seed=1))
    >>> sorted(set(np.round(np.diff(c.times), 6).tolist()))  # the stated grid
    [0.1, 1.0]
    >>> bool(c.join_s.max() < 10.0), bool(c.flyable()["n_unflyable"] == 0)
    (True, True)
    """
    from ..data import as_trajectories

    swarm = as_trajectories(data, times=times)
    clock = swarm.times - swarm.times[0]
    dt = float(clock[1] - clock[0])
    if not np.allclose(np.diff(clock), dt, rtol=1e-9, atol=1e-12):
        raise InputError("the climb-first profile needs a uniform clock")
    h = real(height, "height", minimum=0.0)
    lim = trackable_limits() if limits is None else _limits(limits)
    step = real(sample_step, "sample_step", minimum=0.0, maximum=0.1, strict_minimum=True)
    q = int(round(dt / step))
    if abs(q * step - dt) > 1e-9 * dt:
        raise InputError(f"sample_step must divide the data's sample period {dt:g} s a whole "
                         f"number of times, got {step:g}")
    m = clock.size
    half = clock[-1] / 2
    j0 = _join_index(join_time, "join_time", dt, half)
    j0_land = j0 if landing_join_time is None else _join_index(landing_join_time,
                                                               "landing_join_time", dt, half)
    pos = swarm.positions
    n = swarm.n_uavs
    t_climb = _climb_time(h, lim)
    pad, dest = pos[:, 0], pos[:, -1]
    up = np.array([0.0, 0.0, h])
    first = int(np.floor(t_climb / dt + 1e-9)) + 1
    last = (m - 1) // 2
    if j0 < first or j0_land < first:
        raise InputError(f"join_time must come after the climb ({t_climb:.2f} s), at "
                         f"{first * dt:g} s or later")
    j_up, k_up, c_up = _shortest_joins(swarm, pad + up, lim, t_climb, dt, first,
                                       _targets(j0, first, last), pad[:, 2] + h, False)
    j_dn, k_dn, c_dn = _shortest_joins(swarm, dest + up, lim, t_climb, dt, first,
                                       _targets(j0_land, first, last), dest[:, 2] + h, True)
    # flight in samples: the take-off join, the kept part, the landing join
    kept_lo, kept_hi = j_up, m - 1 - j_dn
    flight_k = k_up + (kept_hi - kept_lo) + k_dn
    fine = _fine_clock(flight_k, k_up, k_dn, q)
    t = _times(clock, fine, q, step)
    out = _positions(swarm, t, fine, q, h, t_climb, dt, k_up, k_dn, kept_lo, flight_k,
                     c_up, c_dn)
    head = np.moveaxis(c_up, 0, 1)
    tail = np.moveaxis(c_dn, 0, 1)
    flight = flight_k * dt
    return ClimbPaths(out, t, flight, h, j_up * dt, j_dn * dt, float(t_climb), k_up * dt,
                      k_dn * dt, np.column_stack([kept_lo, kept_hi]),
                      _length(pos, t=clock, upto=np.full(n, clock[-1])),
                      _length(out, t=t, upto=flight),
                      _kept_length(pos, kept_lo, kept_hi), head, tail, dict(lim), step,
                      j0 * dt, swarm)


def _limits(limits: dict) -> dict:
    missing = [k for k in LIMIT_KEYS if k not in limits]
    if missing:
        raise InputError(f"limits must give {', '.join(LIMIT_KEYS)}; missing "
                         f"{', '.join(missing)} (see trackable_limits)")
    return {k: positive(limits[k], k) for k in LIMIT_KEYS}


def _join_index(value, name: str, dt: float, half: float) -> int:
    t = real(value, name, minimum=dt, maximum=half)
    k = int(round(t / dt))
    if abs(k * dt - t) > 1e-9 * max(1.0, t):
        raise InputError(f"{name} must be a sample of the clock (a multiple of {dt:g} s), "
                         f"got {t:g}")
    return k


def _climb_time(h: float, lim: dict) -> float:
    """The shortest rest-to-rest quintic climb of ``h`` within the limits (0 for none)."""
    if h <= 0:
        return 0.0
    accel = min(lim["climb_acceleration"], lim["descent_acceleration"])
    return float(max(1.875 * h / (_SPARE * lim["vertical_speed"]),
                     np.sqrt(10.0 / np.sqrt(3.0) * h / (_SPARE * accel)),
                     np.cbrt(60.0 * h / (_SPARE * lim["vertical_jerk"]))))


