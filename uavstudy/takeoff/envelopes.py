"""The operating envelope: the air a take-off is flown in, as named parameters (beyond the paper).

"Safe as flown" is a statement about risk in a stated air, never a count
from one flight. An :class:`Envelope` names that air: the gusts (standard
deviation, time constant and how much of them the UAVs share), a mean
wind, the navigation error the autopilot flies on (a slowly varying bias
plus white noise on every fix) and the launch-time jitter. It is one small
frozen structure built by :func:`envelope` with documented defaults, and
the study names three (:data:`ENVELOPES`):

``calm``
    No wind, no navigation error, no jitter: the autopilot's own error.
``default``
    The study's air: gusts of 0.5 m/s (3 s), 2 cm white navigation noise
    (RTK-class), no bias, no jitter.
``gusty``
    Gusts of 1.5 m/s, a navigation error of about 3 cm (a 2 cm bias that
    drifts over a minute and 2 cm of noise), launches that err by 0.1 s.

*The gust field: a shared component plus a local one.* Every UAV's gust is
``w_i = sqrt(rho) W + sqrt(1 - rho) w_i'``, where ``W`` is one gust the
whole swarm feels and ``w_i'`` one of its own, each component of each an
Ornstein-Uhlenbeck process of standard deviation ``gust_sd_m_s`` and time
constant ``gust_time_constant_s``; ``rho`` (``gust_correlation``) is then
the correlation of any two UAVs' gusts, and each UAV's gust keeps exactly
the stated standard deviation and time constant. Why not a correlation
length: what separation feels is the *relative* gust of two neighbours a
metre or two apart, of variance ``2 (1 - rho) sigma^2`` here. Turbulence
theory with the length scales of the lowest 50 m of air (100-200 m) would
correlate two such neighbours at 0.95 or more, but a swarm of rotorcraft
also flies in its own wakes, which no such model describes. The study
therefore keeps half of the gust variance local (``rho = 0.5`` in its
named envelopes, so the relative gust of two neighbours has the variance
of one UAV's gust): pessimistic against turbulence theory, less so than
independent gusts, and one number that a reader may change. The shared
part still moves every UAV off its path, and it costs one draw per swarm.

*Rates.* The autopilot runs at the flight model's 50 Hz. Navigation fixes
come at ``fix_rate_hz`` (10 Hz, an RTK receiver's rate) and the autopilot
flies on the last fix; the gusts are drawn on the same grid, by their exact
Gauss-Markov step, and interpolated linearly between fixes (at 10 Hz this
leaves out under 1 % of a 3 s gust's variance, at frequencies the vehicle's
drag does not pass).

The command line tabulates the envelopes in ``uavstudy fly --help``; the
book tabulates them from :func:`envelope_table`.
"""
from __future__ import annotations

import math
from dataclasses import asdict, dataclass

from .._checks import InputError, choice, real

__all__ = [
    "ENVELOPES",
    "ENVELOPE_FIELDS",
    "Envelope",
    "envelope",
    "envelope_table",
]

#: Each field of an envelope: (unit, meaning), in the order the tables show them.
ENVELOPE_FIELDS = {
    "gust_sd_m_s": ("m/s", "standard deviation of each gust component"),
    "gust_time_constant_s": ("s", "correlation time of the gusts"),
    "gust_correlation": ("", "share of the gust variance every UAV feels alike (rho)"),
    "wind_speed_m_s": ("m/s", "mean wind, horizontal"),
    "wind_from_deg": ("deg", "direction the mean wind blows from, clockwise from north (+y)"),
    "nav_noise_m": ("m", "white navigation noise on each axis of every fix"),
    "nav_bias_m": ("m", "standard deviation of the slowly varying navigation bias, each axis"),
    "nav_bias_time_constant_s": ("s", "correlation time of the navigation bias"),
    "fix_rate_hz": ("Hz", "navigation fixes per second (the gusts are drawn on the same grid)"),
    "launch_jitter_s": ("s", "standard deviation of each launch's error"),
}

#: The defaults of :func:`envelope` (the ``default`` envelope).
_DEFAULTS = {"gust_sd_m_s": 0.5, "gust_time_constant_s": 3.0, "gust_correlation": 0.5,
             "wind_speed_m_s": 0.0, "wind_from_deg": 0.0, "nav_noise_m": 0.02,
             "nav_bias_m": 0.0, "nav_bias_time_constant_s": 60.0, "fix_rate_hz": 10.0,
             "launch_jitter_s": 0.0}

#: The named envelopes: what each changes from the defaults.
ENVELOPES = {
    "calm": {"gust_sd_m_s": 0.0, "nav_noise_m": 0.0},
    "default": {},
    "gusty": {"gust_sd_m_s": 1.5, "nav_noise_m": 0.02, "nav_bias_m": 0.02,
              "launch_jitter_s": 0.1},
}

# field: (minimum, maximum, minimum excluded)
_RANGES = {
    "gust_sd_m_s": (0.0, 20.0, False),
    "gust_time_constant_s": (0.0, 1000.0, True),
    "gust_correlation": (0.0, 1.0, False),
    "wind_speed_m_s": (0.0, 30.0, False),
    "wind_from_deg": (-360.0, 360.0, False),
    "nav_noise_m": (0.0, 10.0, False),
    "nav_bias_m": (0.0, 10.0, False),
    "nav_bias_time_constant_s": (0.0, 1e5, True),
    "fix_rate_hz": (0.0, 1000.0, True),
    "launch_jitter_s": (0.0, 10.0, False),
}


@dataclass(frozen=True)
class Envelope:
    """The air a take-off is flown in (the module notes; beyond the paper).

    Attributes
    ----------
    name : str
        ``calm``, ``default``, ``gusty``, or ``custom`` for changed values.
    gust_sd_m_s, gust_time_constant_s, gust_correlation, wind_speed_m_s, wind_from_deg,
    nav_noise_m, nav_bias_m, nav_bias_time_constant_s, fix_rate_hz, launch_jitter_s : float
        See ``ENVELOPE_FIELDS`` (this module) and :func:`envelope`.
    """

    name: str
    gust_sd_m_s: float
    gust_time_constant_s: float
    gust_correlation: float
    wind_speed_m_s: float
    wind_from_deg: float
    nav_noise_m: float
    nav_bias_m: float
    nav_bias_time_constant_s: float
    fix_rate_hz: float
    launch_jitter_s: float

    @property
    def mean_wind(self) -> tuple:
        """The mean wind's velocity ``(east, north, up)``, m/s; it blows from ``wind_from_deg``."""
        a = math.radians(self.wind_from_deg)
        return (-self.wind_speed_m_s * math.sin(a), -self.wind_speed_m_s * math.cos(a), 0.0)

    @property
    def nav_error_m(self) -> float:
        """Standard deviation of the navigation error on each axis, bias and noise together."""
        return math.hypot(self.nav_noise_m, self.nav_bias_m)

    @property
    def quiet(self) -> bool:
        """True when nothing random is left: no gusts, no navigation error, no jitter."""
        return (self.gust_sd_m_s == 0 and self.nav_noise_m == 0 and self.nav_bias_m == 0
                and self.launch_jitter_s == 0)

    def parameters(self) -> dict:
        """Every field, JSON-able (what ``summary.json`` records)."""
        return asdict(self)


def envelope(name: str | Envelope = "default", **overrides: float) -> Envelope:
    """A named envelope, with any field changed (the module notes; beyond the paper).

    Parameters
    ----------
    name : {'calm', 'default', 'gusty'} or Envelope
        The envelope to start from (an :class:`Envelope` is taken as it is).
    **overrides
        Any field of ``ENVELOPE_FIELDS`` (this module); the others keep the named
        envelope's values. The defaults (the ``default`` envelope):

        ``gust_sd_m_s`` (m/s, [0, 20])
            0.5, chapter 1's gusts.
        ``gust_time_constant_s`` (s, > 0)
            3.
        ``gust_correlation`` ([0, 1])
            0.5: half of the gust variance is shared by every UAV.
        ``wind_speed_m_s`` (m/s, [0, 30]), ``wind_from_deg`` (degrees)
            0 and 0: no mean wind.
        ``nav_noise_m`` (m, [0, 10])
            0.02, white, on each axis of every fix (RTK-class).
        ``nav_bias_m`` (m, [0, 10]), ``nav_bias_time_constant_s`` (s, > 0)
            0 and 60: a Gauss-Markov bias of that standard deviation and
            correlation time (0.5 m would be GNSS-class).
        ``fix_rate_hz`` (Hz)
            10; the autopilot's 50 Hz must be a whole number of steps per fix.
        ``launch_jitter_s`` (s, [0, 10])
            0: each launch errs by a normal error of this standard deviation.

    Returns
    -------
    Envelope
        Named ``name`` when nothing changed, else ``custom``.

    Raises
    ------
    InputError
        An unknown name or field, or a value outside its range (a negative
        jitter or wind speed among them), one line.

    Examples
    --------
    >>> e = envelope("gusty")
    >>> e.gust_sd_m_s, e.launch_jitter_s, round(e.nav_error_m, 4)
    (1.5, 0.1, 0.0283)
    >>> envelope("calm").quiet, envelope("default", wind_speed_m_s=3.0).name
    (True, 'custom')
    """
    if isinstance(name, Envelope):
        base, label = name.parameters(), name.name
        base.pop("name")
    else:
        label = choice(name, "envelope", ENVELOPES)
        base = {**_DEFAULTS, **ENVELOPES[label]}
    unknown = sorted(set(overrides) - set(_DEFAULTS))
    if unknown:
        raise InputError(f"unknown envelope field(s) {', '.join(unknown)}; "
                         f"valid: {', '.join(_DEFAULTS)}")
    values = {}
    for key in _DEFAULTS:
        lo, hi, strict = _RANGES[key]
        values[key] = real(overrides.get(key, base[key]), key, minimum=lo, maximum=hi,
                           strict_minimum=strict)
    changed = any(values[k] != base[k] for k in _DEFAULTS)
    return Envelope(name="custom" if changed else label, **values)


def envelope_table():
    """The named envelopes, one row each, one column per field (a pandas DataFrame).

    Examples
    --------
    >>> t = envelope_table()
    >>> list(t.index), float(t.loc["gusty", "gust_sd_m_s"])
    (['calm', 'default', 'gusty'], 1.5)
    """
    import pandas as pd

    rows = {name: {k: v for k, v in envelope(name).parameters().items() if k != "name"}
            for name in ENVELOPES}
    return pd.DataFrame.from_dict(rows, orient="index")[list(ENVELOPE_FIELDS)]
