"""The safety parameters of ICDAB, held once, and the one default time model (paper section 3.3).

Every UAV carries a collision sphere of radius ``R`` (the *collision
radius*, paper: 0.5 m). Two UAVs conflict where they come closer than the
*distance threshold*: by default ``2R``, the distance at which their spheres
touch, plus a separation ``margin`` (default 0) that a planner may ask for.
Avoidance lifts a UAV by ``2R + safe distance`` at the padding array's peak
(paper: safe distance 0.5 m). :class:`SafetyParams` holds these numbers; their
defaults are the paper's (:mod:`uavstudy.paper`), written nowhere else.

Where distances are taken is the *time model* (:data:`TIME_MODELS`):
``'samples'``, the paper's rule, at the samples only; ``'linear'``, in
continuous time, for straight flight between consecutive samples, exact in
closed form (:mod:`uavstudy._kernels.continuous`). Every function of the package that makes a
safety statement -- detection, batching, the schedule's check, the take-off
strategies -- defaults to :data:`DEFAULT_TIME_MODEL`, ``'linear'``: the
study's safety reading (no conflict inside a batch, a safe schedule) is made
in continuous time, because a pair can pass through each other between two
samples, which the samples do not see. The paper's counts (its 262
collisions, Tables 8 and 9) are at the samples, and are asked for with
``time_model='samples'``; the chapters always say which one a number is.
Avoidance itself follows the paper's rule at the samples (section 3.3.2).
"""
from __future__ import annotations

import dataclasses
from dataclasses import dataclass

from .._checks import positive, real
from ..paper import COLLISION_RADIUS, SAFE_DISTANCE

__all__ = ["DEFAULT_TIME_MODEL", "TIME_MODELS", "SafetyParams"]

#: The time models: at the samples (the paper) and in continuous time (straight flight).
TIME_MODELS = ("samples", "linear")
#: The default of every safety function: continuous time, the study's safety reading.
DEFAULT_TIME_MODEL = "linear"


@dataclass(frozen=True)
class SafetyParams:
    """The distances of ICDAB's safety rules: the collision radius, the safe distance, the margin.

    Paper section 3.3 (``R`` and the safe distance; the threshold ``2R``
    from the text, 0.5 m in the authors' detection script). The margin is
    beyond the paper: extra separation, in metres, added to the distance
    threshold, for a planner that wants room to spare (default 0).

    Parameters
    ----------
    collision_radius : float
        ``R``, metres (> 0; paper 0.5).
    safe_distance : float
        Added to ``2R`` at the padding array's peak, metres (> 0; paper 0.5).
    threshold : float, optional
        The distance below which two UAVs collide, metres (> 0); default
        ``2R`` (the spheres intersect). The authors' detection script uses 0.5.
    margin : float
        Separation added to the threshold, metres (>= 0; default 0).

    Examples
    --------
    >>> p = SafetyParams()
    >>> p.distance, p.lift_height
    (1.0, 1.5)
    >>> SafetyParams(threshold=0.5, margin=0.25).distance
    0.75
    """

    collision_radius: float = COLLISION_RADIUS
    safe_distance: float = SAFE_DISTANCE
    threshold: float | None = None
    margin: float = 0.0

    def __post_init__(self) -> None:
        set_ = object.__setattr__
        set_(self, "collision_radius", positive(self.collision_radius, "collision_radius"))
        set_(self, "safe_distance", positive(self.safe_distance, "safe_distance"))
        if self.threshold is not None:
            set_(self, "threshold", positive(self.threshold, "threshold"))
        set_(self, "margin", real(self.margin, "margin", minimum=0.0))

    @property
    def distance(self) -> float:
        """The distance threshold of every check, metres: ``threshold`` (or ``2R``) + ``margin``."""
        base = 2.0 * self.collision_radius if self.threshold is None else self.threshold
        return base + self.margin if self.margin else base

    @property
    def lift_height(self) -> float:
        """The padding array's peak, ``2R + safe_distance``, metres."""
        return 2.0 * self.collision_radius + self.safe_distance

    def replace(self, **changes) -> "SafetyParams":
        """A copy with some parameters changed (each checked again)."""
        return dataclasses.replace(self, **changes)

    def summary(self) -> dict:
        """The parameters and the distance threshold, JSON-able."""
        return {**dataclasses.asdict(self), "distance": self.distance}
