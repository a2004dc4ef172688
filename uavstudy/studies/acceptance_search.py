"""The margin that passes the flown acceptance test, per planner, envelope and pads.

Beyond the paper (issue 26, item 4); :ref:`methods-flown`. For each planner, envelope
and pad layout, the smallest planning margin on a grid of :data:`MARGIN_STEP_M`
at which the flown acceptance test passes, searched and then confirmed:

1. *Search.* From a margin of 0 upwards, each step plans the swarms of
   :data:`SEARCH_SWARMS` and flies each over :data:`SEARCH_DRAWS` draws of the
   air (cells of the sweep task ``flown_acceptance``, two at a time). A step
   fails as soon as one swarm's cell has a failed draw: its other swarms are
   not flown. The first step whose every cell passes is the candidate.
2. *Confirmation.* The candidate is flown on :data:`CONFIRM_SWARMS` swarms,
   over :data:`CONFIRM_DRAWS` draws each (50 for the per-UAV and climb-first
   planners, 10 for the others): 1,000 missions with no failure bound the
   risk below 0.30 % per mission (one-sided 95 %, Clopper-Pearson). A failed
   confirmation moves the candidate one step up and confirms again.

Every draw of swarm ``s`` is flown with flight seed ``1000 s + d``, the same for
every planner, margin and envelope (common random numbers). In an envelope with
launch jitter the launch-time planners plan with a launch tolerance of
:data:`JITTER_TOLERANCE` standard deviations of the jitter. A margin that
would put neighbouring pads of a grid exactly at the planning threshold (pads
1.5 m apart and a margin of 0.5 m) is left out: whether such a pair conflicts
is decided by rounding.

The cells are kept in a sweep folder, so an interrupted search resumes where it
stopped; ``python -m uavstudy.studies.acceptance_search STORE OUT.csv`` runs the
whole grid and writes the record (:func:`uavstudy.studies.acceptance_rows`).
"""
from __future__ import annotations

import math
from typing import Iterable

from .._checks import InputError, choice
from ..paper import COLLISION_RADIUS

__all__ = ["CONFIRM_DRAWS", "MARGIN_STEP_M", "SEARCH_DRAWS", "search_passing_margin",
           "acceptance_grid"]

#: The grid of planning margins searched, metres.
MARGIN_STEP_M = 0.05
#: The largest margin searched, metres.
MAX_MARGIN_M = 2.0
#: Swarms and draws per swarm of a search step.
SEARCH_SWARMS = range(5)
SEARCH_DRAWS = 10
#: Swarms of the confirmation, and draws per swarm by planner.
CONFIRM_SWARMS = range(20)
CONFIRM_DRAWS = {"launch-offsets": 50, "climb-offsets": 50, "dsatur": 10,
                 "batch-offsets": 10, "layers": 10}
#: The launch tolerance, in standard deviations of the envelope's launch jitter.
JITTER_TOLERANCE = 3.0
#: The planners, envelopes and pads of the record.
PLANNERS = ("dsatur", "batch-offsets", "launch-offsets", "climb-offsets", "layers")
ENVELOPES = ("default", "gusty")
PADS = ("paper", "grid:1.5")


def _tolerance(planner: str, envelope: str) -> float:
    from ..takeoff.envelopes import envelope as make_envelope

    jitter = make_envelope(envelope).launch_jitter_s
    return 0.0 if planner == "layers" else round(JITTER_TOLERANCE * jitter, 6)


def _at_a_tie(pads: str, margin: float, radius: float) -> bool:
    """Whether neighbouring grid pads lie exactly at the threshold ``2R + margin``."""
    if not pads.startswith("grid:"):
        return False
    spacing = float(pads[5:])
    threshold = 2 * radius + margin
    return any(math.isclose(threshold, spacing * f, abs_tol=1e-9)
               for f in (1.0, math.sqrt(2.0), 2.0))


def _run(params: dict, seeds, store, workers: int):
    """Fly ``params`` on each swarm of ``seeds``, ``workers`` at a time; stop after a failure.

    Returns ``(rows, passed)``: the cells flown, and whether none had a failed draw.
    """
    from ..sweep import run_grid

    rows, seeds = [], list(seeds)
    for k in range(0, len(seeds), workers):
        chunk = seeds[k:k + workers]
        table = run_grid("flown_acceptance", [params], chunk, workers=len(chunk),
                         store=store).table
        errors = table["error"].fillna("").astype(str) if "error" in table else None
        if errors is not None and (errors.str.len() > 0).any():
            raise RuntimeError(f"a flown_acceptance cell failed: "
                               f"{errors[errors.str.len() > 0].iloc[0]}")
        rows += table.to_dict("records")
        if (table["n_failed"].astype(int) > 0).any():
            return rows, False
    return rows, True


def search_passing_margin(planner: str, envelope: str, pads: str, *, store=None,
                          workers: int = 2, collision_radius: float = COLLISION_RADIUS,
                          n_uavs: int = 500, confirm_draws: int | None = None,
                          log=print) -> list:
    """Search and confirm one planner's passing margin (the module notes).

    ``confirm_draws`` replaces :data:`CONFIRM_DRAWS` for every planner (a
    smaller confirmation, stated with the record that uses it).

    Returns
    -------
    list of dict
        Every cell flown, as the sweep's table rows (with the task's parameters).
    """
    from .acceptance_cells import ACCEPTANCE_PLANNERS

    planner = choice(planner, "planner", ACCEPTANCE_PLANNERS)
    tol = _tolerance(planner, envelope)
    base = {"planner": planner, "envelope": envelope, "pads": pads,
            "launch_tolerance": tol, "collision_radius": collision_radius,
            "n_uavs": n_uavs}
    rows = []
    steps = [round(k * MARGIN_STEP_M, 6) for k in range(int(MAX_MARGIN_M / MARGIN_STEP_M) + 1)]
    steps = [m for m in steps if not _at_a_tie(pads, m, collision_radius)]
    i = 0
    while i < len(steps):  # the search
        m = steps[i]
        flown, passed = _run({**base, "margin": m, "n_draws": SEARCH_DRAWS}, SEARCH_SWARMS,
                             store, workers)
        rows += flown
        log(f"{planner} {envelope} {pads}: margin {m:.2f} m "
            f"{'passes' if passed else 'fails'} the search")
        if passed:
            break
        i += 1
    while i < len(steps):  # the confirmation
        m = steps[i]
        draws = CONFIRM_DRAWS[planner] if confirm_draws is None else int(confirm_draws)
        flown, passed = _run({**base, "margin": m, "n_draws": draws}, CONFIRM_SWARMS, store,
                             workers)
        rows += flown
        log(f"{planner} {envelope} {pads}: margin {m:.2f} m "
            f"{'confirmed' if passed else 'fails the confirmation'}")
        if passed:
            return rows
        i += 1
    raise InputError(f"{planner} in {envelope} on {pads} pads passes at no margin up to "
                     f"{MAX_MARGIN_M:g} m")


def acceptance_grid(planners: Iterable[str] = PLANNERS, envelopes: Iterable[str] = ENVELOPES,
                    pads: Iterable[str] = PADS, *, store=None, workers: int = 2,
                    confirm_draws: int | None = None, log=print):
    """The record: every planner's search and confirmation, as tidy rows.

    Where a margin was flown twice for a swarm (in the search and again in the
    confirmation, whose draws include the search's), the confirmation's row is
    kept.
    """
    import pandas as pd

    from .acceptance_cells import acceptance_rows

    rows = []
    for layout in pads:
        for env in envelopes:
            for planner in planners:
                rows += search_passing_margin(planner, env, layout, store=store,
                                              workers=workers, confirm_draws=confirm_draws,
                                              log=log)
    table = pd.DataFrame(rows)
    keys = ["planner", "envelope", "pads", "margin", "seed"]
    table = table.sort_values("n_draws", kind="stable").drop_duplicates(keys, keep="last")
    return acceptance_rows(table.reset_index(drop=True), len(CONFIRM_SWARMS))


def main(argv=None) -> int:
    """``python -m uavstudy.studies.acceptance_search STORE OUT.csv [--pads ...]``."""
    import argparse

    from .._io import write_text_atomic

    p = argparse.ArgumentParser(prog="python -m uavstudy.studies.acceptance_search",
                                description=__doc__.split("\n\n")[0])
    p.add_argument("store", help="the sweep folder that keeps every cell (resumable)")
    p.add_argument("out", help="the record's CSV (data/results/flown_acceptance.csv)")
    p.add_argument("--pads", nargs="+", default=list(PADS))
    p.add_argument("--envelopes", nargs="+", default=list(ENVELOPES))
    p.add_argument("--planners", nargs="+", default=list(PLANNERS))
    p.add_argument("--workers", type=int, default=2)
    p.add_argument("--confirm-draws", type=int, default=None,
                   help="draws per swarm of every confirmation (default: 50 for the "
                        "per-UAV and climb-first planners, 10 for the others)")
    args = p.parse_args(argv)
    table = acceptance_grid(args.planners, args.envelopes, args.pads, store=args.store,
                            workers=args.workers, confirm_draws=args.confirm_draws)
    write_text_atomic(args.out, table.to_csv(index=False, lineterminator="\n"))
    print(f"wrote {args.out}: {len(table)} rows")
    return 0


if __name__ == "__main__":  # pragma: no cover - the record's long run
    raise SystemExit(main())
