"""The flown acceptance test: a plan flown over many draws of the air, with its risk (beyond the paper).

A plan that keeps ``2R`` as planned is not therefore safe in the air. The
acceptance test flies it (any planner's ``launch.json`` and ``paths.npz``,
:func:`.schedule.read_schedule`) with the tracking autopilot
(:mod:`.autopilot`) over ``N`` independent draws of an envelope's air
(:mod:`.envelopes`; draw ``d`` has flight seed ``S + d``, :mod:`.air`),
checks every draw on the true state at every 50 Hz step, exactly between
steps, at ``2R`` (:mod:`.flight_check`), and reports

* per draw (:data:`DRAW_COLUMNS`): its closest approach, the pairs below
  ``2R`` and how deep they went, the largest tracking error, and the
  take-off and mission as flown;
* over the draws (:func:`acceptance_summary`): how many failed (a draw
  fails when any pair comes closer than ``2R``), the risk of a mission
  losing ``2R`` with its exact Clopper-Pearson bounds (:mod:`.risk`), and
  quantiles of the draws' closest approaches.

"Safe as flown" is only ever said with that risk and its envelope
(:func:`safety_statement`). :func:`write_acceptance` writes ``draws.csv``,
``summary.json`` and the kept draws' ``draw_K.npz`` (every UAV's true
position at every step, from which any checker can recount that draw's
pairs) into a folder that appears whole or not at all.
"""
from __future__ import annotations

import json
import math
import os
import tempfile
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .._checks import InputError, choice, positive_int
from .._display import SummaryDisplay

__all__ = [
    "DRAW_COLUMNS",
    "Acceptance",
    "acceptance_summary",
    "draw_record",
    "fly_plan",
    "safety_statement",
    "write_acceptance",
    "write_draw",
]

#: One row of ``draws.csv`` per draw.
DRAW_COLUMNS = ("draw", "flight_seed", "min_separation_m", "pairs_below_2r",
                "depth_p50_m", "depth_p90_m", "depth_max_m", "max_tracking_error_m",
                "rms_tracking_error_m", "takeoff_s", "mission_end_s", "flight_seconds",
                "check_seconds")

#: What the check covers, in words (summary.json quotes it).
CHECKED = ("on the true state at every step of the autopilot (50 Hz), in continuous time for "
           "straight flight between steps, at 2R; the navigation error is in the loop, never "
           "in what is checked")

DRAWS_FILE = "draws.csv"
SUMMARY_FILE = "summary.json"


def draw_record(draw: int, flight, check) -> dict:
    """One draw's row of :data:`DRAW_COLUMNS` from its flight and its check."""
    depths = check.depths_m
    q = (np.quantile(depths, [0.5, 0.9]).tolist() if depths.size else [math.nan, math.nan])
    return {"draw": int(draw), "flight_seed": int(flight.flight_seed),
            "min_separation_m": float(check.closest_m),
            "pairs_below_2r": int(check.n_pairs_below_2r),
            "depth_p50_m": q[0], "depth_p90_m": q[1],
            "depth_max_m": float(depths.max()) if depths.size else math.nan,
            "max_tracking_error_m": float(flight.error_max_m.max()),
            "rms_tracking_error_m": float(flight.error_rms_m),
            "takeoff_s": flight.takeoff_s, "mission_end_s": flight.mission_s,
            "flight_seconds": float(flight.seconds), "check_seconds": float(check.seconds)}


@dataclass(frozen=True, eq=False, repr=False)
class Acceptance(SummaryDisplay):
    """A plan flown over many draws of an envelope's air (the module notes).

    Attributes
    ----------
    draws : pandas.DataFrame
        One row per draw, the columns of ``uavstudy.takeoff.acceptance.DRAW_COLUMNS``.
    summary : dict
        ``uavstudy.takeoff.acceptance.acceptance_summary``.
    kept : dict
        Draw -> ``(TrackedFlight, FlightCheck)`` of the draws asked to be kept.
    """

    draws: object
    summary: dict
    kept: dict = field(default_factory=dict)

    @property
    def n_failed(self) -> int:
        """Draws in which some pair came closer than ``2R``."""
        return int(self.summary["n_failed"])

    @property
    def passed(self) -> bool:
        """No draw failed."""
        return self.n_failed == 0

    def _display_items(self) -> list:
        s = self.summary
        return [("envelope", s["envelope"]["name"]), ("draws", s["n_draws"]),
                ("failed", s["n_failed"]),
                ("risk, 95 % one-sided bound", s["risk"]["upper_95_one_sided"]),
                ("closest, median over draws (m)", s["min_separation_quantiles_m"]["p50"])]


def safety_statement(n_failed: int, n_draws: int, envelope_name: str) -> str:
    """The one sentence the study allows about a flown plan: its failures, risk and envelope.

    Examples
    --------
    >>> safety_statement(0, 1000, "default")
    "0 of 1000 missions lost 2R in the 'default' envelope: a risk below 0.30 % per mission (one-sided 95 %, Clopper-Pearson)"
    """
    from .risk import clopper_pearson

    upper = clopper_pearson(n_failed, n_draws)["upper_one_sided"]
    return (f"{n_failed} of {n_draws} missions lost 2R in the {envelope_name!r} envelope: "
            f"a risk below {100 * upper:.2f} % per mission (one-sided 95 %, Clopper-Pearson)")


def acceptance_summary(draws, envelope, *, collision_radius: float, ground: str,
                       flight_seed: int, plan: dict | None = None) -> dict:
    """The acceptance test's record over its draws, JSON-able (the module notes).

    Parameters
    ----------
    draws : pandas.DataFrame
        One row per draw (:data:`DRAW_COLUMNS`).
    envelope : Envelope
    collision_radius, ground, flight_seed
        As flown.
    plan : dict, optional
        What to record of the plan (planner, settings, planned makespans).

    Returns
    -------
    dict
        ``envelope`` (every parameter), ``n_draws``, ``n_failed``, ``risk``
        (:func:`.risk.mission_risk`), ``statement`` (:func:`safety_statement`),
        ``min_separation_quantiles_m`` (``p0_1``, ``p1``, ``p50``, the 0.1, 1 and 50 %: numpy's
        linear quantiles of the draws' closest approaches), the tracking
        error and the take-off and mission as flown (median, low, high),
        and what was checked.
    """
    from .risk import mission_risk

    n = int(len(draws))
    failed = int((draws["pairs_below_2r"] > 0).sum())
    sep = draws["min_separation_m"].to_numpy(dtype=float)
    q = np.quantile(sep, [0.001, 0.01, 0.5]) if n else [math.nan] * 3

    def spread(column):
        v = draws[column].to_numpy(dtype=float)
        return {"median": float(np.median(v)), "low": float(v.min()), "high": float(v.max())}

    return {"plan": plan or {}, "envelope": envelope.parameters(), "ground": ground,
            "collision_radius_m": float(collision_radius), "flight_seed": int(flight_seed),
            "flight_seeds": [int(flight_seed), int(flight_seed) + n - 1],
            "n_draws": n, "n_failed": failed, "risk": mission_risk(failed, n),
            "statement": safety_statement(failed, n, envelope.name),
            "min_separation_m": float(sep.min()),
            "min_separation_quantiles_m": {"p0_1": float(q[0]), "p1": float(q[1]),
                                           "p50": float(q[2])},
            "pairs_below_2r_total": int(draws["pairs_below_2r"].sum()),
            "max_tracking_error_m": spread("max_tracking_error_m"),
            "takeoff_s": spread("takeoff_s"), "mission_end_s": spread("mission_end_s"),
            "checked": CHECKED}


def _fly_draws(schedule: tuple, env, draws, radius: float, ground: str, reach: float,
               keep, reference, autopilot: dict, seed: int) -> tuple:
    """Fly and check the given draws of one plan: their rows, and the kept flights and checks."""
    from .autopilot import smooth_reference
    from .flight_check import check_tracked
    from .tracked import fly_tracked

    launch, pos, t, flight_s = schedule
    if reference is None:
        reference = smooth_reference(pos, t, flight_s)
    rows, kept = [], {}
    for d in draws:
        flight = fly_tracked(schedule, env, seed + d, reference=reference, **autopilot)
        check = check_tracked(flight, radius, ground, reach=reach)
        rows.append(draw_record(d, flight, check))
        if d in keep:
            kept[d] = (flight, check)
    return rows, kept


def fly_plan(schedule, envelope="default", draws: int = 10, flight_seed: int = 0, *,
             ground: str = "absent", collision_radius: float | None = None, keep=(),
             workers: int = 1, **autopilot: float) -> Acceptance:
    """Fly a plan over ``draws`` independent draws of an envelope's air and check each.

    Beyond the paper (the module notes).

    Parameters
    ----------
    schedule : TakeoffSchedule or tuple
        The plan (:func:`.schedule.read_schedule` reads one from its files).
    envelope : str or Envelope
    draws : int
        >= 1; draw ``d`` is flown with flight seed ``flight_seed + d``.
    flight_seed : int
        >= 0, independent of the planner's search seed.
    ground : {'absent', 'present'}
    collision_radius : float, optional
        ``R`` (default: the schedule's ``collision_radius_m``, else 0.5).
    keep : sequence of int
        Draws whose flight and check are kept in memory (for
        ``uavstudy.takeoff.acceptance.write_draw``).
    workers : int
        Processes that share the draws (each draw depends on its seed only, so
        the result is the same for any number).
    **autopilot
        :func:`.autopilot.autopilot_parameters`.

    Returns
    -------
    Acceptance
    """
    import pandas as pd

    from .autopilot import smooth_reference
    from .envelopes import envelope as make_envelope
    from .flown import schedule_arrays

    n_draws = positive_int(draws, "draws")
    seed = positive_int(flight_seed, "flight_seed", minimum=0)
    n_workers = positive_int(workers, "workers")
    env = make_envelope(envelope)
    ground = choice(ground, "ground", ("absent", "present"))
    settings = getattr(schedule, "settings", {}) or {}
    radius = float(collision_radius if collision_radius is not None
                   else settings.get("collision_radius_m", 0.5))
    keep = sorted({positive_int(k, "keep", minimum=0) for k in keep})
    if keep and keep[-1] >= n_draws:
        raise InputError(f"keep must name draws in [0, {n_draws - 1}], got {keep[-1]}")
    arrays = schedule_arrays(schedule)
    launch, pos, t, flight_s = arrays
    reach = 2.0 * radius + max(0.5, float(settings.get("margin_m", 0.0)))
    common = (env, radius, ground, reach, set(keep))
    if n_workers == 1 or n_draws == 1:
        rows, kept = _fly_draws(arrays, env, range(n_draws), radius, ground, reach, set(keep),
                                smooth_reference(pos, t, flight_s), autopilot, seed)
    else:
        import multiprocessing
        from concurrent.futures import ProcessPoolExecutor

        context = multiprocessing.get_context("fork" if "fork" in
                                              multiprocessing.get_all_start_methods() else None)
        chunks = [list(range(w, n_draws, n_workers)) for w in range(min(n_workers, n_draws))]
        with ProcessPoolExecutor(len(chunks), mp_context=context) as pool:
            futures = [pool.submit(_fly_draws, arrays, common[0], chunk, *common[1:], None,
                                   autopilot, seed) for chunk in chunks]
            rows, kept = [], {}
            for f in futures:
                got_rows, got_kept = f.result()
                rows += got_rows
                kept.update(got_kept)
        rows.sort(key=lambda r: r["draw"])
    table = pd.DataFrame(rows, columns=list(DRAW_COLUMNS))
    plan = {"planner": getattr(schedule, "planner", None), "n_uavs": int(launch.size),
            "settings": dict(settings),
            "takeoff_makespan_s": float(launch.max() - launch.min()),
            "mission_makespan_s": float((launch + flight_s).max() - launch.min()),
            "n_samples": int(t.size)}
    summary = acceptance_summary(table, env, collision_radius=radius, ground=ground,
                                 flight_seed=seed, plan=plan)
    return Acceptance(table, summary, kept)


def write_draw(path, flight, check, ground: str = "absent") -> Path:
    """Write one kept draw as ``.npz``: what any checker needs to recount its pairs.

    Keys: ``times`` (m,) on one global clock (seconds), ``positions`` (n, m,
    3) the true state at every step (NaN where a UAV does not take part
    under ``absent``; its pad before its launch and its landing point after
    under ``present``), ``launch_s`` and ``landing_s`` as flown,
    ``collision_radius_m``, ``ground``, ``flight_seed`` and ``envelope``
    (its name). About 120-230 MB for 500 UAVs: never commit one.
    """
    from .._io import atomic_path

    arrays = {"times": flight.times, "positions": flight.dense(ground),
              "launch_s": flight.launch_s, "landing_s": flight.landing_s,
              "collision_radius_m": np.array(check.collision_radius),
              "ground": np.array(ground), "flight_seed": np.array(flight.flight_seed),
              "envelope": np.array(getattr(flight.envelope, "name", ""))}
    with atomic_path(path, ".npz") as tmp:
        with open(tmp, "wb") as fh:
            np.savez(fh, **arrays)
    return Path(path)


def write_acceptance(result: Acceptance, out_dir, *, ground: str = "absent",
                     force: bool = False) -> list:
    """Write ``draws.csv``, ``summary.json`` and each kept ``draw_K.npz`` into ``out_dir``.

    A new folder appears whole (written under a temporary name beside it,
    then renamed); an existing one is refused unless ``force``, and then each
    file is renamed into place once all are written. Returns the files.
    """
    from .._io import json_default

    folder = Path(out_dir)
    if folder.exists() and not folder.is_dir():
        raise InputError(f"output folder {str(folder)!r} is not a folder")
    if folder.exists() and not force:
        raise InputError(f"output folder {str(folder)!r} exists; give a new folder or --force "
                         f"to replace its files")
    parent = folder.parent if str(folder.parent) else Path(".")
    if not parent.is_dir():
        raise InputError(f"the parent of output folder {str(folder)!r} does not exist")
    names = [DRAWS_FILE, SUMMARY_FILE] + [f"draw_{k}.npz" for k in sorted(result.kept)]
    summary = {**result.summary, "written_files": [str(folder / n) for n in names]}
    tmp = Path(tempfile.mkdtemp(prefix=f".{folder.name}.", dir=parent))
    try:
        result.draws.to_csv(tmp / DRAWS_FILE, index=False)
        (tmp / SUMMARY_FILE).write_text(json.dumps(summary, indent=1, default=json_default)
                                        + "\n", encoding="utf-8")
        for k, (flight, check) in sorted(result.kept.items()):
            write_draw(tmp / f"draw_{k}.npz", flight, check, ground)
        mode = 0o777 & ~_umask()
        if folder.exists():
            for name in names:
                os.chmod(tmp / name, 0o666 & ~_umask())
                os.replace(tmp / name, folder / name)
            tmp.rmdir()
        else:
            os.chmod(tmp, mode)
            os.rename(tmp, folder)
    except BaseException:
        for p in tmp.glob("*"):
            p.unlink()
        if tmp.exists():
            tmp.rmdir()
        raise
    return [folder / n for n in names]


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def read_draw(path) -> dict:
    """A kept draw's arrays (:func:`write_draw`), as a dict of numpy arrays."""
    with np.load(path, allow_pickle=False) as z:
        return {k: z[k] for k in z.files}
