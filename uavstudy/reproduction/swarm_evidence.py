"""What the ICDAB claims rest on: chapter 4's records, and the counts and runs they do not hold.

Beyond chapter 4's records (``data/results/icdab_seeds.csv``, one row per swarm, and
``data/results/icdab_strategies.csv``), :func:`icdab_evidence` counts the authors' list
rule at their threshold on every swarm, runs modified avoidance once to see that it ends,
and runs modified and standard (unlimited) avoidance with the pads in on every swarm, for
claim 1-2; :mod:`uavstudy.reproduction.icdab_verdicts` reads it by the policy's rules.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import pandas as pd

from .._checks import InputError

__all__ = ["IcdabEvidence", "icdab_evidence"]


@dataclass
class IcdabEvidence:
    """What the ICDAB claims rest on: chapter 4's records and a few counts made here."""

    seeds: pd.DataFrame             # one row per swarm (icdab_seeds.csv)
    strategies: pd.DataFrame        # the take-off table of one swarm (icdab_strategies.csv)
    authors_list: np.ndarray        # the authors' list count at their threshold, per swarm
    converged: bool                 # modified avoidance ended on swarm 0
    authors_file_list: int | None = None
    parameters: dict = field(default_factory=dict)
    #: per swarm, with the pads in: ``{mode: {"max_lifts_per_uav", "path_increase_total_m"}}``
    #: for ``modified`` (the limit) and ``unlimited`` (standard avoidance, at its budget)
    pads_in: dict = field(default_factory=dict)

    def column(self, name: str) -> np.ndarray:
        """One measure over the swarms (a column of the seeds record)."""
        if name not in self.seeds.columns:
            raise InputError(f"chapter 4's record has no column {name!r}")
        return self.seeds[name].to_numpy(dtype=float)


def icdab_evidence(seeds: pd.DataFrame, strategies: pd.DataFrame, authors=None, *,
                   authors_threshold: float = 0.5) -> IcdabEvidence:
    """Read chapter 4's records and add what they do not hold.

    The authors' list rule at their threshold is counted here on every swarm of
    the record (drawn again from its seed), and on the authors' file where
    given; modified avoidance is run once, on swarm 0, to see that it ends. On
    every swarm, modified avoidance and standard (unlimited) avoidance, which
    stops at its budget, are run with the pads in, for claim 1-2: the most lifts
    stacked on one UAV and the path length they add.
    """
    from ..data.swarm import generate_swarm
    from ..icdab import (SafetyParams, Swarm, avoid_collisions, detect_collisions,
                         path_lengths, run_icdab)

    if seeds.empty:
        raise InputError("chapter 4's record of swarms is empty")
    first = seeds.iloc[0]
    radius = float(first["collision_radius"])
    safety = SafetyParams(radius, float(first["safe_distance"]))
    lists = []
    pads_in = {m: {"max_lifts_per_uav": [], "path_increase_total_m": []}
               for m in ("modified", "unlimited")}
    for row in seeds.itertuples():
        swarm = generate_swarm(int(row.n_uavs), seed=int(row.seed), generator=row.generator)
        lists.append(detect_collisions(swarm, threshold=authors_threshold,
                                       time_model="samples").list_count)
        one = Swarm(swarm, SafetyParams(float(row.collision_radius), float(row.safe_distance)))
        before = path_lengths(swarm)
        for mode, run in (
                ("modified", avoid_collisions(one, limit=int(row.limit), k=int(row.k))),
                ("unlimited", avoid_collisions(one, mode="standard", k=int(row.k),
                                               budget=int(row.standard_budget)))):
            pads_in[mode]["max_lifts_per_uav"].append(float(np.max(run.manipulations)))
            pads_in[mode]["path_increase_total_m"].append(
                float((path_lengths(run.positions) - before).sum()))
    swarm0 = generate_swarm(int(first["n_uavs"]), seed=int(first["seed"]),
                            generator=first["generator"])
    run = run_icdab(Swarm(swarm0, safety), limit=int(first["limit"]), verify=False)
    auth = None
    if authors is not None:
        auth = detect_collisions(authors, threshold=authors_threshold,
                                 time_model="samples").list_count
    return IcdabEvidence(seeds.reset_index(drop=True), strategies, np.asarray(lists, float),
                         bool(run.avoidance.converged), auth,
                         {"collision_radius": radius,
                          "safe_distance": float(first["safe_distance"]),
                          "limit": int(first["limit"]), "authors_threshold": authors_threshold,
                          "standard_budget": int(first["standard_budget"]),
                          "n_swarms": len(seeds)},
                         {m: {k: np.asarray(v, float) for k, v in d.items()}
                          for m, d in pads_in.items()})
