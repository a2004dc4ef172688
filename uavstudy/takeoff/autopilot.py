r"""The tracking autopilot every take-off is flown with (beyond the paper).

Chapter 1's autopilot tracks the 1 s polyline of a path with velocity
feed-forward only: it lags a reference that accelerates, and the velocity
of a polyline jumps at every sample. Real autopilots (PX4's multicopter
position controller, RotorPy's and Crazyswarm's SE(3) controllers) track a
smooth reference with velocity *and* acceleration feed-forward. This one
does, on chapter 1's same vehicle (the thrust vector and its saturations,
the roll, pitch and thrust loops, the drag, the ground:
:mod:`uavstudy.data.flight_model`, at its 50 Hz):

.. math::

   v_c = \operatorname{sat}_v\big(v_r + k_p (p_r - \hat p)\big), \qquad
   f = a_r + k_v (v_c - v) + k_i \textstyle\int (v_c - v)\,dt + \tfrac{c}{m} v_c + g e_3,

then chapter 1's thrust-vector command. ``p_r, v_r, a_r``: the smooth
reference; ``\hat p``: the measured position (the true one plus the
envelope's navigation error, :mod:`.envelopes`), on which the autopilot
flies; its velocity is the true one (a navigation filter's velocity, from the
accelerometers, is far better than its position). The gains and limits
(:func:`autopilot_parameters`): chapter 1's PX4-like ``k_p`` = 1 /s and ``k_v`` = 2 /s, an integral gain of 0.4 /s^2
(PX4's ``MPC_XY_VEL_I_ACC``) whose contribution is limited to 2 m/s^2 on
each axis and frozen on the ground, and chapter 1's limits: 5 m/s
horizontal and 2 m/s vertical commanded speed, 30 degree tilt, a
thrust-to-weight ratio of 2.

*The smooth reference: a spline through the path's samples.* A plan's files
hold samples only (``paths.npz``, any planner), not the polynomial they
came from, so the reference is the cubic spline through each UAV's samples
from its launch to its landing (:func:`smooth_reference`), clamped (at
rest at both ends), twice continuously differentiable. On the study's
minimum-jerk paths sampled at 1 s it is within 1e-6 m of their own
polynomial and its acceleration within 3e-5 m/s^2; the 1 s polyline is 6 mm
away. The planned path, the object every planner's safety statement is
about, stays the polyline: the tracking error is measured against it.

The compiled loop is :mod:`._autopilot_kernel`; :func:`fly_draw`
(:mod:`.acceptance`) flies a whole schedule through one draw of the air.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .._checks import InputError, finite_array, real

__all__ = [
    "AUTOPILOT_DEFAULTS",
    "SmoothReference",
    "autopilot_parameters",
    "smooth_reference",
]

#: The tracking autopilot's own gains, beside chapter 1's (``position_gain``, ``velocity_gain``).
AUTOPILOT_DEFAULTS = {
    "velocity_integral_gain": 0.4,   # 1/s^2, k_i (PX4's MPC_XY_VEL_I_ACC)
    "integral_limit": 2.0,           # m/s^2, the most the integral adds on each axis
}

# chapter 1's knobs that are the air's, not the vehicle's or the autopilot's (the envelope's now)
_AIR_KEYS = ("wind_gust", "gust_time_constant", "sensor_noise")


def autopilot_parameters(**overrides: float) -> dict:
    """The vehicle, the gains and the limits the tracking autopilot flies with.

    Beyond the paper. Chapter 1's flight parameters
    (:func:`uavstudy.data.flight_model.flight_parameters`: the vehicle, its
    limits, ``position_gain`` and ``velocity_gain``) without the air's
    (gusts and sensor noise: the envelope's), and :data:`AUTOPILOT_DEFAULTS`.

    Parameters
    ----------
    **overrides
        Any of those keys; ``velocity_integral_gain`` (1/s^2, [0, 10]) and
        ``integral_limit`` (m/s^2, [0, 20]).

    Returns
    -------
    dict

    Examples
    --------
    >>> p = autopilot_parameters()
    >>> p["position_gain"], p["velocity_gain"], p["velocity_integral_gain"], p["time_step"]
    (1.0, 2.0, 0.4, 0.02)
    """
    from ..data.flight_model import flight_parameters

    air = sorted(set(overrides) & set(_AIR_KEYS))
    if air:
        raise InputError(f"{', '.join(air)} belong to the envelope (uavstudy.takeoff.envelopes), "
                         f"not to the autopilot")
    own = {k: overrides.pop(k) for k in list(overrides) if k in AUTOPILOT_DEFAULTS}
    vehicle = {k: v for k, v in flight_parameters(**overrides).items() if k not in _AIR_KEYS}
    gains = {"velocity_integral_gain": real(own.get("velocity_integral_gain",
                                                    AUTOPILOT_DEFAULTS["velocity_integral_gain"]),
                                            "velocity_integral_gain", minimum=0.0, maximum=10.0),
             "integral_limit": real(own.get("integral_limit", AUTOPILOT_DEFAULTS["integral_limit"]),
                                    "integral_limit", minimum=0.0, maximum=20.0)}
    return {**vehicle, **gains}


def _kernel_parameters(p: dict, sig_loc: float, a_w: float, sig_n: float, sig_b: float,
                       a_b: float, ticks_per_fix: int) -> np.ndarray:
    """The constant vector of the compiled loop (:mod:`._autopilot_kernel`), in its order."""
    from ..data.flight_model import _MIN_VERTICAL_FORCE, GRAVITY, attitude_loop, thrust_loop

    h = p["time_step"]
    tilt = math.radians(p["max_tilt_deg"])
    Phi, Gamma = attitude_loop(p["attitude_frequency"], p["attitude_damping"], h)
    a_t, b_t = thrust_loop(p["thrust_time_constant"], h)
    return np.array([h, p["drag_coefficient"] / p["mass"], p["position_gain"],
                     p["velocity_gain"], p["velocity_integral_gain"], p["integral_limit"],
                     p["max_horizontal_speed"], p["max_vertical_speed"], math.tan(tilt) ** 2,
                     _MIN_VERTICAL_FORCE * GRAVITY,
                     p["thrust_to_weight"] * GRAVITY * math.cos(tilt), a_t, b_t, GRAVITY,
                     Phi[0, 0], Phi[0, 1], Phi[1, 0], Phi[1, 1], Gamma[0], Gamma[1],
                     sig_loc, a_w, sig_n, sig_b, a_b, float(ticks_per_fix)])


@dataclass(frozen=True, eq=False)
class SmoothReference:
    """Every UAV's smooth reference: a cubic spline through its samples (the module notes).

    Attributes
    ----------
    breaks : numpy.ndarray, shape (sum K_i + n,)
        Each UAV's breakpoints on its flight clock, one UAV after another.
    coef : numpy.ndarray, shape (sum K_i, 4, 3)
        Each piece's coefficients in the time into the piece, constant first.
    break_start, piece_start : numpy.ndarray of int, shape (n + 1,)
        Where UAV ``i``'s breakpoints and pieces begin (and the end).
    flight_s : numpy.ndarray, shape (n,)
        After its flight a UAV's reference holds its landing point, at rest.
    """

    breaks: np.ndarray
    coef: np.ndarray
    break_start: np.ndarray
    piece_start: np.ndarray
    flight_s: np.ndarray

    @property
    def n_uavs(self) -> int:
        """Number of UAVs."""
        return int(self.flight_s.size)

    def pieces(self, uav: int) -> tuple:
        """UAV ``uav``'s breakpoints (K + 1,) and coefficients (K, 4, 3)."""
        i = int(uav)
        return (self.breaks[self.break_start[i]:self.break_start[i + 1]],
                self.coef[self.piece_start[i]:self.piece_start[i + 1]])

    def at(self, uav: int, tau) -> tuple:
        """Position, velocity and acceleration of UAV ``uav`` at flight times ``tau`` (s).

        Returns three arrays of shape (len(tau), 3); after the flight the
        reference holds its end, at rest.

        Examples
        --------
        >>> p = np.zeros((1, 3, 3)); p[0, :, 2] = [0.0, 1.0, 1.0]
        >>> ref = smooth_reference(p, [0.0, 1.0, 2.0], [2.0])
        >>> pos, vel, acc = ref.at(0, [0.0, 1.0, 5.0])
        >>> pos[:, 2].round(6).tolist(), vel[[0, 2], 2].tolist()
        ([0.0, 1.0, 1.0], [0.0, 0.0])
        """
        bk, c = self.pieces(uav)
        tau = np.atleast_1d(np.asarray(tau, dtype=float))
        after = tau >= self.flight_s[int(uav)]
        k = np.clip(np.searchsorted(bk, tau, side="right") - 1, 0, c.shape[0] - 1)
        s = np.where(after, bk[-1] - bk[k], tau - bk[k])[:, None]
        c0, c1, c2, c3 = (c[k, m] for m in range(4))
        pos = c0 + s * (c1 + s * (c2 + s * c3))
        vel = c1 + s * (2.0 * c2 + s * 3.0 * c3)
        acc = 2.0 * c2 + s * 6.0 * c3
        vel[after] = 0.0
        acc[after] = 0.0
        return pos, vel, acc


def smooth_reference(positions, times, flight_s) -> SmoothReference:
    """The cubic spline through each UAV's samples, from its launch to its landing.

    Beyond the paper (the module notes). UAV ``i``'s knots are its samples
    before ``flight_s[i]`` and ``flight_s[i]`` itself (where the path is
    interpolated); the spline is clamped, at rest at both ends
    (``scipy.interpolate.CubicSpline``, ``bc_type='clamped'``). UAVs with the
    same flight duration share one solve.

    Parameters
    ----------
    positions : array_like, shape (n, m, 3)
        The planned paths on their flight clock, metres.
    times : array_like, shape (m,)
        The flight clock, seconds, strictly increasing from 0.
    flight_s : array_like, shape (n,)
        Each flight's duration, in ``(0, times[-1]]``.

    Returns
    -------
    SmoothReference
    """
    from scipy.interpolate import CubicSpline

    pos = finite_array(positions, "positions", shape=(None, None, 3))
    n, m, _ = pos.shape
    t = finite_array(times, "times", shape=(m,))
    flight = finite_array(flight_s, "flight_s", shape=(n,))
    if m < 2 or t[0] != 0.0 or np.any(np.diff(t) <= 0):
        raise InputError("times must be the flight clock: at least 2 strictly increasing values "
                         "from 0")
    if np.any(flight <= 0) or np.any(flight > t[-1] * (1 + 1e-12)):
        raise InputError(f"flight_s must lie in (0, {t[-1]:g}] s")
    flight = np.minimum(flight, t[-1])
    groups: dict = {}
    for i, f in enumerate(flight.tolist()):
        groups.setdefault(f, []).append(i)
    knots_of, coef_of = {}, {}
    for f, members in groups.items():
        inside = int(np.searchsorted(t, f, side="left"))  # samples strictly before f
        knots = np.r_[t[:inside], f]
        rows = pos[members]
        if knots[-1] == t[min(inside, m - 1)]:
            values = rows[:, :inside + 1]
        else:
            end = np.stack([[np.interp(f, t, r[:, c]) for c in range(3)] for r in rows])
            values = np.concatenate([rows[:, :inside], end[:, None, :]], axis=1)
        spline = CubicSpline(knots, values, axis=1, bc_type="clamped")
        c = spline.c  # (4, K, len(members), 3), highest power first
        for k, i in enumerate(members):
            knots_of[i] = knots
            coef_of[i] = np.ascontiguousarray(c[::-1, :, k, :].transpose(1, 0, 2))
    breaks = np.concatenate([knots_of[i] for i in range(n)])
    coef = np.concatenate([coef_of[i] for i in range(n)])
    break_start = np.r_[0, np.cumsum([knots_of[i].size for i in range(n)])].astype(np.int64)
    piece_start = np.r_[0, np.cumsum([coef_of[i].shape[0] for i in range(n)])].astype(np.int64)
    return SmoothReference(breaks, coef, break_start, piece_start, flight)


def polyline_reference(positions, times, flight_s) -> SmoothReference:
    """The straight segments between the samples as a reference (chapter 1's, no acceleration).

    Beyond the paper: what chapter 1's :func:`uavstudy.data.flight.track_path`
    tracks, in the same piecewise form, so that the tracking autopilot with
    it and without integral action flies chapter 1's closed loop.
    """
    pos = finite_array(positions, "positions", shape=(None, None, 3))
    n, m, _ = pos.shape
    t = finite_array(times, "times", shape=(m,))
    flight = finite_array(flight_s, "flight_s", shape=(n,))
    coef = np.zeros((n, m - 1, 4, 3))
    coef[:, :, 0] = pos[:, :-1]
    coef[:, :, 1] = np.diff(pos, axis=1) / np.diff(t)[None, :, None]
    return SmoothReference(np.tile(t, n), coef.reshape(-1, 4, 3),
                           np.arange(n + 1, dtype=np.int64) * m,
                           np.arange(n + 1, dtype=np.int64) * (m - 1), flight)
