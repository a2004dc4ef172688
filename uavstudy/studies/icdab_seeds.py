"""ICDAB over many swarms: one record per swarm, and its distribution (beyond the paper).

A single swarm is an example, not a result: the paper's Tables 8 and 9 rest on
one draw. :func:`swarm_record` is a pure function of (parameters, swarm) that
measures on one swarm every figure of Tables 8 and 9 -- at the samples (the
paper's reading) and in continuous time, for straight flight between samples
--, the whole take-off table of :func:`uavstudy.icdab.takeoff_strategies`, the
pad floor, the airborne-only sensitivity case, standard avoidance without the
pad collisions, the cascade of Table 9 and the flyability of both paddings.
Its parameters are one :class:`SeedParams`; it returns a :class:`SeedRecord`,
a tidy table (:meth:`SeedRecord.to_frame`). The swarm is one
:class:`~uavstudy.icdab.Swarm`, so its paths are checked once per time model
for every figure. :func:`seed_record` draws the swarm from a seed; the sweep
task ``"icdab_seeds"`` (:mod:`uavstudy.studies.tasks`) runs it on a grid of
seeds, on one machine or a cluster, storing each record flat
(:meth:`SeedRecord.flat`), and :func:`distribution` reads the sweep's table
back as median, 5-95 % range, the paper's percentile and seed 0.

Record keys are paths, ``group/item/.../measure``:

``detection/<count>/<time model>``
    Detection of the input paths (all UAVs taking off together):
    ``n_pairs``, ``n_uavs``, ``n_events``, ``list_count``; ``samples`` or
    ``linear``.
``t8/<figure>/<time model>``
    Table 8 at ``safe_distance``: ``batches_before`` and ``largest_before``
    (the standard baseline), ``batches_after`` and ``largest_after`` (ICDAB),
    ``pairs_after_avoidance``, ``uavs_after_avoidance``, ``listed_uavs``.
``t9/<safe distance>/<figure>[/<time model>]``
    Table 9 at every safe distance of ``safe_distances``:
    ``pairs_after_avoidance``, ``batches``, ``largest`` per time model, and
    ``manipulations``, ``cascade_manipulations`` (manipulations against a UAV
    the mover did not collide with at first, at the samples) and
    ``new_pairs`` (pairs colliding after avoidance, at the samples, that did
    not before).
``takeoff/<strategy>/<column>``
    The take-off table in continuous time (:data:`.takeoff.STRATEGIES`, the
    numeric columns of :data:`.takeoff.STRATEGY_COLUMNS`).
``pads/<figure>``
    ``takeoff_pairs``, ``landing_pairs``, ``either_pairs`` (pairs closer than
    the threshold on their fixed take-off or landing points), their
    closed-form expectations ``expected_takeoff_pairs`` and
    ``expected_landing_pairs`` (:mod:`.pads`), and ``pairs_left_on_pads``:
    pairs left after avoidance that collide at a pad sample.
``airborne/<figure>[/<time model>]``
    The sensitivity case without the fixed take-off and landing samples:
    ``n_pairs`` (before avoidance), ``pairs_after_avoidance``, ``batches``,
    ``largest``, ``listed_uavs``, ``manipulations``.
``t9_airborne/<safe distance>/<figure>[/<time model>]``
    Table 9 with the pads left out of every check (``airborne_only=True``),
    the control of the paper's explanation of Table 9: the figures of ``t9``.
``limit_vs_unlimited/<mode>/<figure>``
    Modified (``modified``) against standard, unlimited avoidance
    (``unlimited``) on the airborne collisions (claim 1-2):
    ``max_lifts_per_uav``, ``mean_lifts_per_lifted_uav``,
    ``path_increase_total_m``, ``path_increase_max_m``, ``share_unflyable``
    and ``unflyable_beside_pads`` (the share of the unflyable UAVs with a lift
    within ``2k`` samples of a pad).
``standard_airborne/<figure>``
    Standard avoidance (no limit) with only the pad collisions taken out:
    ``converged``, ``manipulations``, ``max_per_uav``, ``passes``,
    ``pairs_left``; and ``standard/unremovable_pairs`` (pairs that collide
    where no padding reaches, which keep the full standard avoidance from
    ending).
``flyability/<padding>/<figure>``
    ``share_unflyable`` and ``max_vertical_speed`` (m/s) of the paths after
    modified avoidance with the ``triangle`` and the ``smooth`` padding.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, Mapping, Sequence

import numpy as np

from .._checks import InputError, choice, positive, positive_int
from ..data.convert import Trajectories
from ..icdab import (SafetyParams, Swarm, avoid_collisions, avoidance_sweep, icdab_batches,
                     takeoff_plans, takeoff_strategies)
from ..icdab.avoidance import DEFAULT_BUDGET, path_lengths
from ..icdab.run import knock_on
from ..icdab.safety import TIME_MODELS
from ..icdab.takeoff import STRATEGY_COLUMNS
from ..paper import (COLLISION_RADIUS, MANIPULATION_LIMIT, PADDING_HALF_WIDTH, SAFE_DISTANCE,
                     SAFE_DISTANCE_TABLE)

if TYPE_CHECKING:
    import pandas as pd

__all__ = [
    "PAPER_SAFE_DISTANCES",
    "SEED_DEFAULTS",
    "SeedParams",
    "SeedRecord",
    "check_seed_params",
    "distribution",
    "key",
    "seed_record",
    "swarm_record",
]

#: The safe distances of the paper's Table 9, metres.
PAPER_SAFE_DISTANCES = tuple(row[0] for row in SAFE_DISTANCE_TABLE)


@dataclass(frozen=True)
class SeedParams:
    """The parameters of one swarm's record (:func:`swarm_record`), the paper's by default.

    Attributes
    ----------
    n_uavs : int
        UAVs of a generated swarm (:func:`seed_record`; >= 2).
    generator : str
        Its generator (:func:`uavstudy.data.generate_swarm`).
    collision_radius, safe_distance, threshold
        The safety parameters (:class:`~uavstudy.icdab.SafetyParams`).
    limit, k, ground
        Modified avoidance and the schedule, as :func:`uavstudy.icdab.run_icdab`.
    safe_distances : tuple of float
        The safe distances of Table 9, metres.
    standard_budget : int
        Manipulation budget of standard avoidance (>= 1).

    Examples
    --------
    >>> SeedParams().safety.distance, SeedParams(limit=4).limit
    (1.0, 4)
    """

    n_uavs: int = 500
    generator: str = "minjerk"
    collision_radius: float = COLLISION_RADIUS
    safe_distance: float = SAFE_DISTANCE
    limit: int = MANIPULATION_LIMIT
    k: int = PADDING_HALF_WIDTH
    threshold: float | None = None
    ground: str = "absent"
    safe_distances: tuple = PAPER_SAFE_DISTANCES
    standard_budget: int = DEFAULT_BUDGET

    def __post_init__(self) -> None:
        from ..data.swarm import GENERATORS
        from ..icdab.schedule import GROUND_RULES

        values = self.safe_distances
        if isinstance(values, (str, bytes)) or not hasattr(values, "__iter__"):
            raise InputError(f"safe_distances must be a list of safe distances, got {values!r}")
        values = tuple(positive(v, "each of safe_distances") for v in values)
        if not values:
            raise InputError("safe_distances must hold at least one safe distance")
        checked = {"n_uavs": positive_int(self.n_uavs, "n_uavs", minimum=2),
                   "generator": choice(self.generator, "generator", GENERATORS),
                   "limit": positive_int(self.limit, "limit"), "k": positive_int(self.k, "k"),
                   "ground": choice(self.ground, "ground", GROUND_RULES),
                   "safe_distances": values,
                   "standard_budget": positive_int(self.standard_budget, "standard_budget")}
        for name, value in checked.items():
            object.__setattr__(self, name, value)
        safety = self.safety  # checks the radius, the safe distance and the threshold
        object.__setattr__(self, "collision_radius", safety.collision_radius)
        object.__setattr__(self, "safe_distance", safety.safe_distance)
        object.__setattr__(self, "threshold", safety.threshold)

    @classmethod
    def from_mapping(cls, params: Mapping[str, Any]) -> "SeedParams":
        """From the keys of :data:`SEED_DEFAULTS` (a sweep cell's); missing ones take defaults."""
        unknown = sorted(set(params) - set(SEED_DEFAULTS))
        if unknown:
            raise InputError(f"unknown parameter(s) {', '.join(unknown)}; valid: "
                             f"{', '.join(SEED_DEFAULTS)}")
        return cls(**params)

    @property
    def safety(self) -> SafetyParams:
        """The safety parameters of every check."""
        return SafetyParams(self.collision_radius, self.safe_distance, self.threshold)

    def to_dict(self) -> dict:
        """The parameters as JSON values (``safe_distances`` a list), the keys in order."""
        out = dataclasses.asdict(self)
        out["safe_distances"] = list(self.safe_distances)
        return out


#: The parameters of :func:`seed_record` and their defaults (the paper's setting).
SEED_DEFAULTS = SeedParams().to_dict()


def key(*parts: Any) -> str:
    """A record key from its parts (the flat form the sweep stores).

    Examples
    --------
    >>> key("t9", 0.5, "batches", "linear")
    't9/0.5/batches/linear'
    """
    return "/".join(f"{p:g}" if isinstance(p, float) else str(p) for p in parts)


@dataclass(frozen=True)
class SeedRecord:
    """Every figure of chapter 4 on one swarm (keys: the module notes).

    Attributes
    ----------
    values : dict
        ``(group, ..., measure) -> value`` (an int, a float, a bool or None),
        in the record's order.
    """

    values: dict

    def __getitem__(self, parts: tuple) -> Any:
        return self.values[parts]

    def flat(self) -> dict:
        """The record as one flat row, ``'group/item/.../measure' -> value`` (the sweep's cell)."""
        return {key(*parts): value for parts, value in self.values.items()}

    def to_frame(self) -> "pd.DataFrame":
        """The record as a tidy table: ``group``, ``item``, ``measure``, ``time_model``, ``value``.

        ``item`` is a safe distance, a strategy or a padding where the figure
        has one; ``time_model`` is ``'samples'`` or ``'linear'`` where it
        applies; otherwise they are missing.
        """
        import pandas as pd

        rows = []
        for parts, value in self.values.items():
            group, rest = parts[0], list(parts[1:])
            model = rest.pop() if rest[-1] in TIME_MODELS else None
            rows.append({"group": group, "item": rest[0] if len(rest) == 2 else None,
                         "measure": rest[-1], "time_model": model, "value": value})
        return pd.DataFrame(rows, columns=["group", "item", "measure", "time_model", "value"])


def check_seed_params(params: dict) -> dict:
    """The parameters of :func:`seed_record` as a sweep cell holds them, defaults filled in.

    Each checked (one line if bad): :class:`SeedParams`.

    Examples
    --------
    >>> check_seed_params({"limit": 4})["limit"], check_seed_params({})["safe_distances"][:2]
    (4, [0.5, 0.7])
    """
    return SeedParams.from_mapping(params).to_dict()


def seed_record(params: SeedParams, seed: int) -> SeedRecord:
    """:func:`swarm_record` of the swarm drawn from ``seed`` (the sweep task's function).

    Parameters
    ----------
    params : SeedParams
        The record's parameters.
    seed : int
        The swarm's seed (:func:`uavstudy.data.generate_swarm`).

    Returns
    -------
    SeedRecord
    """
    from ..data import generate_swarm

    if not isinstance(params, SeedParams):
        raise InputError(f"params must be a SeedParams, got {type(params).__name__}")
    swarm = generate_swarm(params.n_uavs, seed=positive_int(seed, "seed", minimum=0),
                           generator=params.generator)
    return swarm_record(swarm, params)


def swarm_record(data: Swarm | Trajectories, params: SeedParams | None = None) -> SeedRecord:
    """Every figure of chapter 4 on one swarm, as one record (keys: the module notes).

    Parameters
    ----------
    data : Swarm, TrajectorySet, path or array_like (n_uavs, n_samples, 3)
        The paths (a Swarm's safety parameters must be those of ``params``).
    params : SeedParams, optional
        Default: the paper's (``n_uavs`` and ``generator`` are not used: the
        swarm is given). Modified avoidance, the paper's padding, direction
        and alignment, as :func:`uavstudy.icdab.run_icdab`.

    Returns
    -------
    SeedRecord
        Text-free keys; int, float, bool or None values.
    """
    p = SeedParams() if params is None else params
    if isinstance(data, Swarm):
        if data.safety != p.safety:
            raise InputError("the swarm's safety parameters differ from the record's "
                             "(SeedParams: collision_radius, safe_distance, threshold)")
        swarm = data
    else:
        swarm = Swarm(data, p.safety)
    return SeedRecord(_figures(swarm, p))


def _figures(swarm: Swarm, p: SeedParams) -> dict:
    from ..icdab.flyability import flyability
    from ..icdab.pads import expected_pad_pairs, pad_pairs

    pos, n, thr = swarm.positions, swarm.n_uavs, swarm.threshold
    out: dict = {}

    # the paper's ICDAB (continuous time) and the flyable one, from the take-off plans
    plans = takeoff_plans(swarm, limit=p.limit, k=p.k, ground=p.ground)
    tri, smooth = plans["icdab"].result, plans["icdab_smooth"].result
    for tm in TIME_MODELS:
        det = swarm.conflicts(tm)
        for name in ("n_pairs", "n_uavs", "n_events", "list_count"):
            out[("detection", name, tm)] = int(getattr(det, name))
    for tm in TIME_MODELS:
        view = tri.view(tm)
        base, after, left = view.baseline, view.batches, view.remaining
        out.update({("t8", "batches_before", tm): base.n_batches,
                    ("t8", "largest_before", tm): base.largest,
                    ("t8", "batches_after", tm): after.n_batches,
                    ("t8", "largest_after", tm): after.largest,
                    ("t8", "pairs_after_avoidance", tm): left.n_pairs,
                    ("t8", "uavs_after_avoidance", tm): left.n_uavs,
                    ("t8", "listed_uavs", tm): len(view.listed) + len(after.extra_listed)})

    # Table 9 and its cascade
    before = tri.detection.pairs
    others = [v for v in p.safe_distances if v != p.safe_distance]
    sweep = avoidance_sweep(swarm, others, limit=p.limit, k=p.k) if others else {}
    for sd in p.safe_distances:
        av = tri.avoidance if sd == p.safe_distance else sweep[sd]
        for tm in TIME_MODELS:
            left = av.swarm.conflicts(tm)
            listed = list(av.batching_list)
            if not av.converged:
                listed += [int(u) for u in left.uavs if int(u) not in set(listed)]
            b = (tri.view(tm).batches if sd == p.safe_distance else
                 icdab_batches(av.swarm, listed, time_model=tm))
            out.update({("t9", sd, "pairs_after_avoidance", tm): left.n_pairs,
                        ("t9", sd, "batches", tm): b.n_batches,
                        ("t9", sd, "largest", tm): b.largest})
        out.update({("t9", sd, "manipulations"): av.total_manipulations,
                    ("t9", sd, "cascade_manipulations"): knock_on(av.log, before, n),
                    ("t9", sd, "new_pairs"): _new_pairs(av.remaining.pairs, before, n)})

    # take-off time as the outcome, in continuous time
    table = takeoff_strategies(swarm, limit=p.limit, k=p.k, ground=p.ground, plans=plans)
    for strategy, row in table.iterrows():
        for col in STRATEGY_COLUMNS[1:]:
            out[("takeoff", strategy, col)] = _plain(row[col])

    # the pad floor, observed and expected
    pads = pad_pairs(pos, thr)
    meta = swarm.trajectories.metadata or {}
    out.update({("pads", "takeoff_pairs"): len(pads["takeoff"]),
                ("pads", "landing_pairs"): len(pads["landing"]),
                ("pads", "either_pairs"): len(pads["either"]),
                ("pads", "expected_takeoff_pairs"): _expected(meta, "start_range", n, thr,
                                                              expected_pad_pairs),
                ("pads", "expected_landing_pairs"): _expected(meta, "destination_range", n,
                                                              thr, expected_pad_pairs),
                ("pads", "pairs_left_on_pads"): _on_pads(tri.avoidance.remaining,
                                                         swarm.n_samples)})

    # the sensitivity case without the pad collisions, and Table 9 with the pads left out
    air_sweep = avoidance_sweep(swarm, p.safe_distances, limit=p.limit, k=p.k,
                                airborne_only=True)
    air_before = swarm.conflicts("samples", airborne_only=True).pairs
    for sd, run in air_sweep.items():
        for tm in TIME_MODELS:
            left = run.swarm.conflicts(tm, airborne_only=True)
            b = icdab_batches(run.swarm, run.batching_list, time_model=tm,
                              airborne_only=True)
            out.update({("t9_airborne", sd, "pairs_after_avoidance", tm): left.n_pairs,
                        ("t9_airborne", sd, "batches", tm): b.n_batches,
                        ("t9_airborne", sd, "largest", tm): b.largest})
        out.update({("t9_airborne", sd, "manipulations"): run.total_manipulations,
                    ("t9_airborne", sd, "cascade_manipulations"):
                        knock_on(run.log, air_before, n),
                    ("t9_airborne", sd, "new_pairs"):
                        _new_pairs(run.remaining.pairs, air_before, n)})
    air = (air_sweep[p.safe_distance] if p.safe_distance in air_sweep else
           avoid_collisions(swarm, limit=p.limit, k=p.k, airborne_only=True))
    out[("airborne", "n_pairs", "samples")] = air_before.shape[0]
    for tm in TIME_MODELS:
        left = air.swarm.conflicts(tm, airborne_only=True)
        b = icdab_batches(air.swarm, air.batching_list, time_model=tm, airborne_only=True)
        out.update({("airborne", "pairs_after_avoidance", tm): left.n_pairs,
                    ("airborne", "batches", tm): b.n_batches,
                    ("airborne", "largest", tm): b.largest})
    out.update({("airborne", "listed_uavs"): len(air.batching_list),
                ("airborne", "manipulations"): air.total_manipulations})
    std = avoid_collisions(swarm, mode="standard", k=p.k, budget=p.standard_budget,
                           airborne_only=True)
    out.update({("standard_airborne", "converged"): bool(std.converged),
                ("standard_airborne", "manipulations"): std.total_manipulations,
                ("standard_airborne", "max_per_uav"): int(std.manipulations.max()),
                ("standard_airborne", "passes"): int(std.passes),
                ("standard_airborne", "pairs_left"): std.remaining.n_pairs,
                ("standard", "unremovable_pairs"):
                    int(tri.avoidance.unremovable_pairs.shape[0])})
    # the manipulation limit against unlimited avoidance, on the airborne collisions
    lengths = path_lengths(swarm.positions)
    for name, run in (("modified", air), ("unlimited", std)):
        out.update(_convolution(run, lengths, swarm, p.k, name))

    # can the avoided paths be flown?
    for name, result in (("triangle", tri), ("smooth", smooth)):
        f = flyability(result.avoidance.positions, times=swarm.trajectories.times)
        out[("flyability", name, "share_unflyable")] = f["share_unflyable"]
        out[("flyability", name, "max_vertical_speed")] = f["worst"]["vertical_speed"]
    return out


def _convolution(run, lengths: np.ndarray, swarm: Swarm, k: int, name: str) -> dict:
    """How convoluted one avoidance leaves the paths (beyond the paper, claim 1-2).

    Lifts stacked on one UAV (the most, and the mean over the UAVs lifted),
    the path-length increase (total and largest, metres), and the share of
    UAVs whose paths break the flight model's limits, with the share of those
    that have a lift within ``2k`` samples of a pad.
    """
    from ..icdab.flyability import flyability

    counts = np.asarray(run.manipulations)
    lifted = counts > 0
    inc = path_lengths(run.positions) - lengths
    f = flyability(run.positions, times=swarm.trajectories.times)
    bad = f["breaks"].any(axis=1).to_numpy()
    log = np.asarray(run.log).reshape(-1, 3)
    last = swarm.n_samples - 1
    near = log[(log[:, 2] <= 2 * k) | (log[:, 2] >= last - 2 * k), 0]
    beside = np.isin(np.flatnonzero(bad), near)
    g = "limit_vs_unlimited"
    return {(g, name, "max_lifts_per_uav"): int(counts.max()),
            (g, name, "mean_lifts_per_lifted_uav"):
                float(counts[lifted].mean()) if lifted.any() else 0.0,
            (g, name, "path_increase_total_m"): float(inc.sum()),
            (g, name, "path_increase_max_m"): float(inc.max()),
            (g, name, "share_unflyable"): float(f["share_unflyable"]),
            (g, name, "unflyable_beside_pads"):
                float(beside.mean()) if beside.size else 0.0}


def _new_pairs(after: np.ndarray, before: np.ndarray, n: int) -> int:
    """Pairs of ``after`` that are not in ``before`` (both sorted (i, j), i < j)."""
    return int(np.count_nonzero(~np.isin(after[:, 0] * n + after[:, 1],
                                         before[:, 0] * n + before[:, 1])))


def _on_pads(report, n_samples: int) -> int:
    """Pairs of a report that collide at a fixed take-off or landing sample."""
    ev = report.events
    hit = np.isin(ev[:, 2], [0, n_samples - 1])
    return int(np.unique(ev[hit, 0] * report.n_total + ev[hit, 1]).size)


def _expected(meta: dict, name: str, n: int, thr: float, expected) -> float:
    """The closed-form expectation of close pads in the square ``meta[name]`` (NaN: unknown)."""
    span = (meta.get("parameters") or {}).get(name, meta.get(name))
    if span is None:
        return math.nan
    lo, hi = (float(v) for v in span)
    return float(expected(n, thr, hi - lo))


def _plain(value):
    """A numpy scalar as a plain int, float or bool (JSON-able; NaN as None)."""
    if isinstance(value, (bool, np.bool_)):
        return bool(value)
    if isinstance(value, (int, np.integer)):
        return int(value)
    value = float(value)
    return None if math.isnan(value) else value


def distribution(table: "pd.DataFrame", keys: Sequence[str] | None = None,
                 paper: dict | None = None, seed0: int = 0) -> "pd.DataFrame":
    """Median, 5-95 % range, the paper's percentile and the seed-0 value of every key, over seeds.

    Parameters
    ----------
    table : pandas.DataFrame
        One row per seed (a ``seed`` column) and the record's keys as columns
        (the sweep's table, or ``data/results/icdab_seeds.csv``).
    keys : sequence of str, optional
        The columns to summarise (default: every record column).
    paper : dict, optional
        ``key -> the paper's value``; its percentile in our distribution
        (:func:`uavstudy._stats.percentile_of`) is given where known.
    seed0 : int
        The seed whose value is marked.

    Returns
    -------
    pandas.DataFrame
        Indexed by key: ``median``, ``p5``, ``p95`` (observed values, the one
        method of :func:`uavstudy._stats.observed_range`), ``min``, ``max``,
        ``n_seeds``, ``seed0``, ``paper`` and ``paper_percentile`` (NaN where the
        paper gives no value).

    Examples
    --------
    >>> import pandas as pd
    >>> t = pd.DataFrame({"seed": [0, 1, 2, 3], "t8/batches_after/samples": [6, 5, 7, 6]})
    >>> d = distribution(t, paper={"t8/batches_after/samples": 5})
    >>> d.loc["t8/batches_after/samples", ["median", "seed0", "paper_percentile"]].tolist()
    [6.0, 6.0, 12.5]
    """
    import pandas as pd

    from .._stats import observed_range, percentile_of

    if "seed" not in table.columns:
        raise InputError("table must have a 'seed' column (one row per seed)")
    skip = {"seed", "package_version", "wall_time_s", "error"} | set(SEED_DEFAULTS)
    cols = [c for c in table.columns if c not in skip] if keys is None else list(keys)
    missing = [c for c in cols if c not in table.columns]
    if missing:
        raise InputError(f"table has no column {missing[0]!r}")
    paper = paper or {}
    at0 = table[table["seed"] == seed0]
    rows = {}
    for c in cols:
        v = pd.to_numeric(table[c], errors="coerce").astype(float).to_numpy()
        ok = v[np.isfinite(v)]
        p = paper.get(c)
        med, p5, p95 = observed_range(ok) if ok.size else (math.nan,) * 3
        rows[c] = {
            "median": med,
            "p5": p5,
            "p95": p95,
            "min": float(ok.min()) if ok.size else math.nan,
            "max": float(ok.max()) if ok.size else math.nan,
            "n_seeds": int(ok.size),
            "seed0": (float(pd.to_numeric(at0[c], errors="coerce").iloc[0]) if len(at0)
                      else math.nan),
            "paper": math.nan if p is None else float(p),
            "paper_percentile": math.nan if p is None else percentile_of(p, ok),
        }
    out = pd.DataFrame.from_dict(rows, orient="index")
    out.index.name = "key"
    return out
