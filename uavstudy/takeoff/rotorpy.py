r"""Chapter 1's flight model against a maintained simulator: RotorPy (beyond the paper).

Every "as flown" figure of the study rests on chapter 1's reduced-order
multirotor (:mod:`uavstudy.data.flight`), which is the study's own. Here the
same commanded paths are flown through RotorPy (Folk et al. 2023; the
optional extra ``rotorpy``: ``pip install 'uavstudy[rotorpy]'``): its
:class:`rotorpy.vehicles.multirotor.Multirotor` -- a rigid body with four
rotors, motor lag, and its aerodynamics (parasitic drag, rotor drag, induced
inflow, translational lift) -- with the AscTec Hummingbird parameters it
ships, flown by its geometric SE(3) controller
(:class:`rotorpy.controllers.quadrotor_control.SE3Control`, Lee, Leok and
McClamroch 2010) at its default gains, ground contact on.

*The same commands, the same air.* Both models are given the same reference:
the straight segments between the path's samples, each at its velocity
(chapter 1's :func:`uavstudy.data.flight.track_path`; zero acceleration
feed-forward). Both fly through the same gusts: chapter 1's flight of each
UAV is run first, from that UAV's own stream (:func:`.flown.uav_streams`),
and the wind it met at every 0.02 s step is RotorPy's wind too (held over
each step). Positions are compared as they truly are, without the position
sensor's noise, at the path's samples.

*What differs, by construction.* The vehicles (chapter 1: 1.5 kg, linear drag
0.3 /s per unit mass, 30 degree tilt limit, speed limits; the Hummingbird:
0.5 kg, thrust-to-weight about 10, no speed limits) and above all the
controllers: chapter 1's PX4-like cascade has a position loop of 1.4 rad/s
(:math:`k_p` = 1 /s, :math:`k_v` = 2 /s), RotorPy's SE(3) controller a PD
loop of :math:`k_p` = 6.5 /s^2 and :math:`k_d` = 4 /s horizontally (15 and 9
vertically), about 2.5 rad/s; the gusts push it less far off its path. But
it has no drag feed-forward (chapter 1's autopilot compensates the drag it
expects at the commanded velocity), so at a steady speed :math:`v` it lags
along its path by the drag over its gain, :math:`(4\,\omega_h k_d + c_D v)\,
v / (m\,k_p)` (rotor drag at the hover rotor speed :math:`\omega_h`, parasitic
drag; ``tests/test_takeoff_rotorpy.py``). :func:`compare_with_rotorpy`
measures both parts -- the lag along the path and the error off it -- and what
they do to the closest approach: a lag that two neighbours share at the same
speed moves them together.

*The tracking autopilot's cross-check* (:func:`compare_tracking_with_rotorpy`):
every take-off is flown by the tracking autopilot (:mod:`.autopilot`), whose
reference is smooth and whose acceleration is fed forward, as RotorPy's SE(3)
controller does. There both fly the same cubic spline through the path's
samples, RotorPy's controller with its jerk too, through the same gusts (the
air the tracking autopilot met at every 0.02 s step), without navigation
error, and both are checked at every step (:mod:`.flight_check`).

RotorPy integrates each step with ``scipy.integrate.solve_ivp`` (RK45), one
UAV at a time in Python: of the order of a minute per UAV and 200 s of
flight, which is why the chapters cache these runs in their record.
"""
from __future__ import annotations

import time
from dataclasses import dataclass
from typing import Any

import numpy as np

from .._checks import InputError, finite_array
from ..paper import COLLISION_RADIUS
from .._display import SummaryDisplay

__all__ = [
    "RotorpyComparison",
    "TrackingComparison",
    "closest_flown_uavs",
    "compare_tracking_with_rotorpy",
    "compare_with_rotorpy",
    "fly_rotorpy",
    "fly_rotorpy_smooth",
    "lag_and_off",
]

_SIM_RATE = 100.0    # Hz, RotorPy's default simulation rate


def _rotorpy():
    try:
        from rotorpy.controllers.quadrotor_control import SE3Control
        from rotorpy.vehicles.hummingbird_params import quad_params
        from rotorpy.vehicles.multirotor import Multirotor
    except ImportError:
        raise InputError("the RotorPy cross-check needs rotorpy: "
                         "pip install 'uavstudy[rotorpy]'") from None
    return Multirotor, SE3Control, quad_params


class _Polyline:
    """The commanded path as RotorPy's flat outputs: straight segments at their velocity."""

    def __init__(self, path: np.ndarray, times: np.ndarray):
        self.path, self.times = path, times
        self.vel = np.diff(path, axis=0) / np.diff(times)[:, None]

    def update(self, t: float) -> dict:
        k = int(np.clip(np.searchsorted(self.times, t, side="right") - 1, 0, len(self.vel) - 1))
        u = (t - self.times[k]) / (self.times[k + 1] - self.times[k])
        zero = np.zeros(3)
        return {"x": self.path[k] + u * (self.path[k + 1] - self.path[k]),
                "x_dot": self.vel[k].copy(), "x_ddot": zero, "x_dddot": zero,
                "x_ddddot": zero, "yaw": 0.0, "yaw_dot": 0.0, "yaw_ddot": 0.0}


def fly_rotorpy(path: Any, times: Any, wind: Any = None, wind_step: float = 0.02,
                sim_rate: float = _SIM_RATE) -> tuple:
    """Fly one UAV along a sampled path with RotorPy's multirotor and SE(3) controller.

    Beyond the paper (the module notes).

    Parameters
    ----------
    path : array_like, shape (n_samples, 3)
        The commanded path, metres; the UAV starts at rest on its first
        sample (on the ground at altitude 0, hovering above it).
    times : array_like, shape (n_samples,)
        Its clock, seconds, strictly increasing, from 0.
    wind : array_like, shape (n_steps, 3), optional
        The air's velocity, m/s, held over steps of ``wind_step`` seconds
        (default: still air).
    wind_step : float
        Seconds per row of ``wind``.
    sim_rate : float
        RotorPy's steps per second (100, its default).

    Returns
    -------
    positions : numpy.ndarray, shape (n_samples, 3)
        The true positions at the path's sample times.
    seconds : float
        Run time.
    """
    Multirotor, SE3Control, params = _rotorpy()
    p = finite_array(path, "path")
    t = finite_array(times, "times", ndim=1)
    if p.ndim != 2 or p.shape != (t.size, 3) or t.size < 2 or t[0] != 0 or np.any(np.diff(t) <= 0):
        raise InputError("path must have shape (n_samples, 3) on strictly increasing times from 0")
    w = np.zeros((1, 3)) if wind is None else finite_array(wind, "wind")
    dt = 1.0 / float(sim_rate)
    steps = int(round(t[-1] / dt))
    record = np.rint(t / dt).astype(np.int64)
    if np.any(np.abs(record * dt - t) > 1e-9):
        raise InputError(f"the path's times must be whole RotorPy steps of {dt:g} s")
    hover = np.sqrt(params["mass"] * 9.81 / (params["num_rotors"] * params["k_eta"]))
    state = {"x": p[0].copy(), "v": np.zeros(3), "q": np.array([0.0, 0.0, 0.0, 1.0]),
             "w": np.zeros(3), "wind": np.zeros(3), "rotor_speeds": np.full(4, hover)}
    vehicle = Multirotor(params, initial_state=state, aero=True, enable_ground=True)
    control = SE3Control(params)
    reference = _Polyline(p, t)
    out = np.empty((t.size, 3))
    out[0] = p[0]
    nxt = 1
    started = time.perf_counter()
    for k in range(steps):
        now = k * dt
        state["wind"] = w[min(int(now / wind_step + 1e-9), len(w) - 1)]
        state = vehicle.step(state, control.update(now, state, reference.update(now)), dt)
        while nxt < t.size and record[nxt] == k + 1:
            out[nxt] = state["x"]
            nxt += 1
    return out, time.perf_counter() - started


def lag_and_off(planned: np.ndarray, flown: np.ndarray, times: np.ndarray,
                moving: float = 0.5) -> tuple:
    """Mean lag along the planned velocity and RMS error off it, where the plan moves.

    Beyond the paper. Where the planned speed exceeds ``moving`` m/s, the
    error ``planned - flown`` is split along the planned velocity (its mean:
    the lag, positive behind the plan) and across it (its RMS).

    Examples
    --------
    >>> t = np.arange(5.0); p = np.zeros((1, 5, 3)); p[0, :, 0] = t
    >>> q = p.copy(); q[0, :, 0] -= 0.2; q[0, :, 1] += 0.1
    >>> [round(v, 6) for v in lag_and_off(p, q, t)]
    [0.2, 0.1]
    """
    vel = np.gradient(planned, times, axis=1)
    speed = np.linalg.norm(vel, axis=-1)
    mask = speed > moving
    if not mask.any():
        return 0.0, 0.0
    unit = vel[mask] / speed[mask, None]
    err = (planned - flown)[mask]
    along = (err * unit).sum(-1)
    off = np.linalg.norm(err - along[:, None] * unit, axis=-1)
    return float(along.mean()), float(np.sqrt((off ** 2).mean()))


@dataclass(frozen=True, eq=False, repr=False)
class RotorpyComparison(SummaryDisplay):
    """The same commanded paths flown by chapter 1's model and by RotorPy.

    Attributes
    ----------
    uavs : numpy.ndarray of int
        The UAVs flown (indices into the schedule).
    times : numpy.ndarray
        Their flight clock, seconds.
    planned, model, rotorpy : numpy.ndarray, shape (k, m, 3)
        Their commanded paths and their true positions as flown by chapter 1's
        model and by RotorPy, at the samples.
    error_max_m, error_rms_m : dict
        ``{'model': ..., 'rotorpy': ...}``: tracking error over the UAVs and
        their samples in the air.
    closest_m : dict
        ``{'planned', 'model', 'rotorpy'}``: closest approach among these
        UAVs, each at its launch time, in continuous time.
    pairs_below_2r : dict
        The same, the number of pairs closer than ``2R``.
    seconds_per_uav : float
        RotorPy's run time per UAV.

    The summary also splits the tracking error where the path moves (above
    0.5 m/s): the mean lag along the path, ``*_lag_along_mean_m`` (planned
    minus flown, along the planned velocity), and the RMS error off it,
    ``*_error_off_rms_m``.
    """

    uavs: np.ndarray
    times: np.ndarray
    planned: np.ndarray
    model: np.ndarray
    rotorpy: np.ndarray
    error_max_m: dict
    error_rms_m: dict
    closest_m: dict
    pairs_below_2r: dict
    seconds_per_uav: float

    def summary(self) -> dict:
        """JSON-able figures, one key per model and figure."""
        out = {"n_uavs": int(len(self.uavs)), "seconds_per_uav": self.seconds_per_uav}
        tables = (("error_max_m", self.error_max_m), ("error_rms_m", self.error_rms_m),
                  ("closest_m", self.closest_m), ("pairs_below_2r", self.pairs_below_2r))
        for name, table in tables:
            out.update({f"{key}_{name}": value for key, value in table.items()})
        for key, flown in (("model", self.model), ("rotorpy", self.rotorpy)):
            lag, off = lag_and_off(self.planned, flown, self.times)
            out[f"{key}_lag_along_mean_m"], out[f"{key}_error_off_rms_m"] = lag, off
        return out

    def _display_items(self) -> list:
        return [("UAVs", len(self.uavs)),
                ("error max model / RotorPy (m)",
                 f"{self.error_max_m['model']:.3f} / {self.error_max_m['rotorpy']:.3f}"),
                ("closest planned / model / RotorPy (m)",
                 f"{self.closest_m['planned']:.3f} / {self.closest_m['model']:.3f} / "
                 f"{self.closest_m['rotorpy']:.3f}"),
                ("RotorPy s per UAV", self.seconds_per_uav)]


def compare_with_rotorpy(schedule: Any, uavs: Any = None,
                         collision_radius: float = COLLISION_RADIUS, *,
                         seed: int = 0, n_uavs: int = 20, **flight_params: float
                         ) -> RotorpyComparison:
    """Fly some UAVs of a schedule through chapter 1's model and through RotorPy; compare.

    Beyond the paper (the module notes).

    Parameters
    ----------
    schedule : TakeoffSchedule or tuple
        See :func:`.flown.schedule_arrays`: any launch times (the closest
        approaches are exact, :func:`.flown.closest_exact`; to choose the
        closest UAVs, launches are rounded to the sample grid).
    uavs : array_like of int, optional
        Which UAVs to fly (default: the ``n_uavs`` whose planned paths come
        closest, :func:`.flown.closest_uavs`). Any set of paths can be given.
    collision_radius : float
        ``R``, metres: pairs closer than ``2R`` are counted.
    seed : int
        The schedule's flight seed: UAV ``i`` meets the gusts of stream ``i``,
        as in :func:`.flown.fly_takeoff`.
    n_uavs : int
        How many to pick when ``uavs`` is not given.
    **flight_params
        Chapter 1's flight parameters (its defaults otherwise); the sensor
        noise is left out of both (true positions are compared).

    Returns
    -------
    RotorpyComparison
    """
    from ..data.flight import flight_parameters, track_path
    from ..icdab.flown import tracking_error
    from .flown import closest_exact, closest_uavs, schedule_arrays, uav_streams

    _rotorpy()
    launch, pos, t, flight = schedule_arrays(schedule)
    n = pos.shape[0]
    # the choice ranks pairs on one clock: launches off the sample grid are rounded to it
    # for the choice only (every closest approach below is exact at the true launches)
    period = float(t[1] - t[0])
    grid = np.rint(launch / period) * period
    chosen = (closest_uavs(grid, pos, t, np.rint(flight / period) * period, n_uavs)
              if uavs is None else np.asarray(uavs, dtype=np.int64).ravel())
    if (chosen.size == 0 or chosen.min() < 0 or chosen.max() >= n
            or np.unique(chosen).size != chosen.size):
        raise InputError(f"uavs must be distinct indices in [0, {n - 1}]")
    params = {**flight_parameters(**flight_params), "sensor_noise": 0.0}
    streams = uav_streams(seed, n)
    model, hist = track_path(pos[chosen], t, [streams[i] for i in chosen], history=True, **params)
    flown = np.empty_like(model)
    seconds = 0.0
    for k in range(chosen.size):
        flown[k], took = fly_rotorpy(pos[chosen[k]], t, hist["wind"][:, :, k],
                                     params["time_step"])
        seconds += took
    in_air = t[None, :] <= flight[chosen, None] * (1 + 1e-12)
    err_max, err_rms, closest, below = {}, {}, {}, {}
    sub = (launch[chosen], None, t, flight[chosen])
    for name, q in (("planned", pos[chosen]), ("model", model), ("rotorpy", flown)):
        if name != "planned":
            e = tracking_error(pos[chosen], q, in_air)
            err_max[name], err_rms[name] = e["error_max_m"], e["error_rms_m"]
        c = closest_exact(sub[0], q, sub[2], sub[3], 2.0 * collision_radius)
        closest[name], below[name] = c["closest_m"], int(c["n_pairs"])
    return RotorpyComparison(chosen, t, pos[chosen], model, flown, err_max, err_rms, closest,
                             below, seconds / chosen.size)


# --- the tracking autopilot against RotorPy's SE(3) controller --------------------------------
class _Smooth:
    """A UAV's smooth reference (:class:`.autopilot.SmoothReference`) as RotorPy's flat outputs.

    Position, velocity, acceleration and jerk of the cubic spline; RotorPy's
    SE(3) controller feeds the acceleration forward, as the tracking
    autopilot does. ``phase`` is the flight clock at the launch step.
    """

    def __init__(self, reference, uav: int, phase: float = 0.0):
        self.reference, self.uav, self.phase = reference, int(uav), float(phase)
        self.breaks, self.coef = reference.pieces(uav)
        self.flight = float(reference.flight_s[self.uav])

    def update(self, t: float) -> dict:
        tau = t + self.phase
        pos, vel, acc = (a[0] for a in self.reference.at(self.uav, [tau]))
        if tau >= self.flight:
            jerk = np.zeros(3)
        else:
            k = int(np.clip(np.searchsorted(self.breaks, tau, side="right") - 1, 0,
                            self.coef.shape[0] - 1))
            jerk = 6.0 * self.coef[k, 3]
        return {"x": pos, "x_dot": vel, "x_ddot": acc, "x_dddot": jerk, "x_ddddot": np.zeros(3),
                "yaw": 0.0, "yaw_dot": 0.0, "yaw_ddot": 0.0}


def fly_rotorpy_smooth(reference, uav: int, n_steps: int, time_step: float = 0.02,
                       wind: Any = None, phase: float = 0.0, sim_rate: float = _SIM_RATE) -> tuple:
    """Fly one UAV's smooth reference with RotorPy's multirotor and SE(3) controller.

    Beyond the paper: the cross-check of the tracking autopilot
    (:mod:`.autopilot`). The UAV starts at rest on its reference's first
    point (on the ground at altitude 0) and flies ``n_steps`` steps of
    ``time_step`` (RotorPy steps ``1 / sim_rate`` seconds, a whole number of
    them per step), through ``wind`` (the air's velocity, held over each step).

    Returns
    -------
    positions : numpy.ndarray, shape (n_steps + 1, 3)
        The true positions at the steps.
    seconds : float
        Run time.
    """
    Multirotor, SE3Control, params = _rotorpy()
    dt = 1.0 / float(sim_rate)
    per = int(round(time_step / dt))
    if per < 1 or abs(per * dt - time_step) > 1e-12:
        raise InputError(f"time_step {time_step:g} s must be a whole number of RotorPy steps "
                         f"of {dt:g} s")
    w = np.zeros((1, 3)) if wind is None else finite_array(wind, "wind")
    ref = _Smooth(reference, uav, phase)
    start = ref.update(0.0)["x"]
    hover = np.sqrt(params["mass"] * 9.81 / (params["num_rotors"] * params["k_eta"]))
    state = {"x": start.copy(), "v": np.zeros(3), "q": np.array([0.0, 0.0, 0.0, 1.0]),
             "w": np.zeros(3), "wind": np.zeros(3), "rotor_speeds": np.full(4, hover)}
    vehicle = Multirotor(params, initial_state=state, aero=True, enable_ground=True)
    control = SE3Control(params)
    out = np.empty((int(n_steps) + 1, 3))
    out[0] = start
    started = time.perf_counter()
    for j in range(int(n_steps)):
        state["wind"] = w[min(j, len(w) - 1)]
        for k in range(per):
            now = j * time_step + k * dt
            state = vehicle.step(state, control.update(now, state, ref.update(now)), dt)
        out[j + 1] = state["x"]
    return out, time.perf_counter() - started


@dataclass(frozen=True, eq=False, repr=False)
class TrackingComparison(SummaryDisplay):
    """The same UAVs flown by the tracking autopilot and by RotorPy's SE(3) controller.

    Attributes
    ----------
    uavs : numpy.ndarray of int
        The UAVs flown (indices into the schedule).
    launch_s : numpy.ndarray
        Their launches as flown (on the 0.02 s steps), seconds.
    times : numpy.ndarray
        The global clock of both flights, seconds.
    tracking, rotorpy : numpy.ndarray, shape (k, m, 3)
        Their true positions at every step (NaN outside their flights).
    error_max_m, error_rms_m, closest_m, pairs_below_2r : dict
        ``{'tracking': ..., 'rotorpy': ...}``: the largest and RMS distance to
        the planned paths, the closest approach among these UAVs and their
        pairs closer than ``2R`` (the 50 Hz check, :func:`.flight_check.check_tracked`).
    seconds_per_uav : float
        RotorPy's run time per UAV.
    envelope : str
    """

    uavs: np.ndarray
    launch_s: np.ndarray
    times: np.ndarray
    tracking: np.ndarray
    rotorpy: np.ndarray
    error_max_m: dict
    error_rms_m: dict
    closest_m: dict
    pairs_below_2r: dict
    seconds_per_uav: float
    envelope: str

    def summary(self) -> dict:
        """JSON-able figures, one key per model and figure."""
        out = {"n_uavs": int(len(self.uavs)), "envelope": self.envelope,
               "seconds_per_uav": self.seconds_per_uav}
        for name, table in (("error_max_m", self.error_max_m), ("error_rms_m", self.error_rms_m),
                            ("closest_m", self.closest_m), ("pairs_below_2r", self.pairs_below_2r)):
            out.update({f"{key}_{name}": value for key, value in table.items()})
        return out

    def _display_items(self) -> list:
        return [("UAVs", len(self.uavs)), ("envelope", self.envelope),
                ("error max tracking / RotorPy (m)",
                 f"{self.error_max_m['tracking']:.3f} / {self.error_max_m['rotorpy']:.3f}"),
                ("closest tracking / RotorPy (m)",
                 f"{self.closest_m['tracking']:.3f} / {self.closest_m['rotorpy']:.3f}"),
                ("RotorPy s per UAV", self.seconds_per_uav)]


def closest_flown_uavs(schedule: Any, n_uavs: int = 40, collision_radius: float = COLLISION_RADIUS
                       ) -> np.ndarray:
    """The UAVs of the pairs that come closest when the schedule is flown in calm air.

    Beyond the paper. The schedule is flown by the tracking autopilot in the
    ``calm`` envelope and checked at every 50 Hz step
    (:func:`.flight_check.check_tracked`); its pairs are ranked by their
    closest approach, and their UAVs taken in turn until ``n_uavs`` are found
    (the reach doubles until enough pairs are). Any time grid of the paths.
    """
    from .._checks import positive_int
    from .flight_check import check_tracked
    from .tracked import fly_tracked

    flight = fly_tracked(schedule, "calm", 0)
    want = min(positive_int(n_uavs, "n_uavs"), flight.n_uavs)
    reach = 2.0 * collision_radius + 1.0
    while True:
        check = check_tracked(flight, collision_radius, reach=reach)
        if np.unique(check.pairs).size >= want or reach > 1e3:
            break
        reach *= 2.0
    chosen: list = []
    for k in np.argsort(check.pair_min_m, kind="stable"):
        for u in check.pairs[k].tolist():
            if u not in chosen and len(chosen) < want:
                chosen.append(u)
    return np.array(chosen, dtype=np.int64)


def compare_tracking_with_rotorpy(schedule: Any, uavs: Any = None, envelope: Any = "default",
                                  collision_radius: float = COLLISION_RADIUS, *,
                                  flight_seed: int = 0, n_uavs: int = 40) -> TrackingComparison:
    """Fly some UAVs of a schedule with the tracking autopilot and with RotorPy; compare.

    Beyond the paper: RotorPy's SE(3) controller (Lee, Leok and McClamroch
    2010), at its default gains, on the AscTec Hummingbird it ships, is the
    cross-check of the tracking autopilot. Both fly the same smooth reference
    (the cubic spline through the samples, :func:`.autopilot.smooth_reference`,
    with its acceleration fed forward, and its jerk for RotorPy) through the
    same gusts: the tracking autopilot's flight is run first, and the air it
    met at every step is RotorPy's too. The envelope's navigation error is
    left out of both (RotorPy's controller flies on the true state), and the
    launches are rounded to the 0.02 s steps for both. The UAVs flown are by
    default those of the pairs that come closest (:func:`closest_flown_uavs`).

    Returns
    -------
    TrackingComparison
    """
    from dataclasses import replace

    from .autopilot import smooth_reference
    from .envelopes import envelope as make_envelope
    from .flight_check import check_tracked
    from .flown import schedule_arrays
    from .tracked import fly_tracked

    _rotorpy()
    launch, pos, t, flight_s = schedule_arrays(schedule)
    n = pos.shape[0]
    chosen = (closest_flown_uavs(schedule, n_uavs, collision_radius) if uavs is None
              else np.asarray(uavs, dtype=np.int64).ravel())
    if (chosen.size == 0 or chosen.min() < 0 or chosen.max() >= n
            or np.unique(chosen).size != chosen.size):
        raise InputError(f"uavs must be distinct indices in [0, {n - 1}]")
    given = make_envelope(envelope)
    env = replace(make_envelope(given, nav_noise_m=0.0, nav_bias_m=0.0, launch_jitter_s=0.0),
                  name=f"{given.name} without navigation error or jitter")
    h = 0.02
    sub = (np.round(launch[chosen] / h) * h, pos[chosen], t, flight_s[chosen])
    reference = smooth_reference(sub[1], t, sub[3])
    winds = {k: None for k in range(chosen.size)}
    ours = fly_tracked(sub, env, flight_seed, reference=reference, winds=winds)
    theirs = np.empty_like(ours.positions)
    seconds = 0.0
    for k in range(chosen.size):
        track, took = fly_rotorpy_smooth(reference, k, int(ours.n_steps[k]), h, winds[k])
        theirs[ours.start[k]:ours.start[k + 1]] = track
        seconds += took
    err_max, err_rms, closest, below = {}, {}, {}, {}
    for name, flat in (("tracking", ours.positions), ("rotorpy", theirs)):
        flown = replace(ours, positions=flat)
        e = _error_to_plan(flown, sub[1], t)
        err_max[name], err_rms[name] = float(e.max()), float(np.sqrt((e ** 2).mean()))
        check = check_tracked(flown, collision_radius)
        closest[name], below[name] = float(check.closest_m), int(check.n_pairs_below_2r)
    return TrackingComparison(chosen, ours.launch_s, ours.times, ours.dense(),
                              replace(ours, positions=theirs).dense(), err_max, err_rms,
                              closest, below, seconds / chosen.size, env.name)


def _error_to_plan(flight, positions: np.ndarray, times: np.ndarray) -> np.ndarray:
    """Every step's distance to the planned path (straight between samples), UAV after UAV."""
    out = []
    for i in range(flight.n_uavs):
        tau = np.minimum(np.arange(flight.n_steps[i] + 1) * flight.time_step, flight.flight_s[i])
        plan = np.stack([np.interp(tau, times, positions[i, :, c]) for c in range(3)], axis=-1)
        out.append(np.sqrt(((flight.track(i) - plan) ** 2).sum(-1)))
    return np.concatenate(out)
