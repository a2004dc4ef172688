"""The claims of the paper's abstract, section 1 and section 4.2 (ICDAB), each with its verdict.

Computed on one swarm, the study's default dataset, with the functions chapter
4 uses (:mod:`uavstudy.icdab`), at the paper's R = 0.5, safe distance 0.5 and
limit 10. The counting rule and the threshold are the text's: a collision is
two collision spheres of radius R intersecting, a distance below 2R, and the
standard procedure builds "a list of colliding pairs", so the count is of
colliding pairs at 2R. The authors' detection script (its own counting rule, at
0.5 m) is the second reading, never the main one.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import pandas as pd

from ..paper import ICDAB_RESULTS, safe_distance_table
from .policy import VERDICTS, comparison_verdict, property_verdict, ranking_verdict
from .policy import value_verdict, verdict
from .table import Claim

__all__ = ["IcdabEvidence", "icdab_claims", "icdab_evidence"]

_CH4 = "doc:/notebooks/04_icdab_safe_radius"


@dataclass
class IcdabEvidence:
    """What the ICDAB claims rest on: the runs at 2R and at the authors' threshold, the sweeps."""

    result: object                  # run_icdab at the text's threshold (2R)
    authors_run: object             # run_icdab at the authors' detection threshold
    standard: object                # standard avoidance (no limit) at 2R
    baseline_schedule: object       # smallest safe delay of the standard batching
    sweep: pd.DataFrame             # Table 9's safe distances at 2R
    sweep_authors: pd.DataFrame     # the same at the authors' threshold
    counts: dict = field(default_factory=dict)
    within_samples: int = 0         # colliding pairs inside ICDAB's batches, at the samples
    within_linear: int = 0          # the same in continuous time
    authors_list_count: int | None = None
    parameters: dict = field(default_factory=dict)


def icdab_evidence(swarm, authors=None, *, collision_radius: float = 0.5,
                   safe_distance: float = 0.5, limit: int = 10,
                   authors_threshold: float = 0.5, standard_budget: int = 20000) -> IcdabEvidence:
    """Run what the ICDAB claims need, on one swarm (and the authors' file, where given)."""
    from ..icdab import avoid_collisions, detect_collisions, run_icdab, sweep_safe_distance
    from ..icdab.schedule import smallest_safe_delay

    thr = 2 * collision_radius
    counts = {}
    for t in (thr, authors_threshold):
        r = detect_collisions(swarm, collision_radius, threshold=t)
        counts[t] = {"pairs": r.n_pairs, "uavs": r.n_uavs, "events": r.n_events,
                     "list": r.list_count}
    result = run_icdab(swarm, collision_radius, safe_distance, limit=limit)
    authors_run = run_icdab(swarm, collision_radius, safe_distance, limit=limit,
                            threshold=authors_threshold, verify=False)
    standard = avoid_collisions(swarm, collision_radius, safe_distance, mode="standard",
                                budget=standard_budget)
    baseline_schedule = smallest_safe_delay(swarm, result.baseline,
                                            collision_radius=collision_radius)
    distances = safe_distance_table().index.tolist()
    sweep = sweep_safe_distance(swarm, distances, collision_radius, limit=limit, verify=False)
    sweep_a = sweep_safe_distance(swarm, distances, collision_radius, limit=limit,
                                  threshold=authors_threshold, verify=False)
    pos = result.avoidance.positions
    within = {"samples": 0, "linear": 0}
    for batch in result.batches.batches:
        idx = np.asarray(batch, dtype=int)
        if idx.size > 1:
            for model in within:
                within[model] += detect_collisions(pos[idx], collision_radius, times=swarm.times,
                                                   time_model=model).n_pairs
    auth = None
    if authors is not None:
        auth = detect_collisions(authors, collision_radius, threshold=authors_threshold).list_count
    return IcdabEvidence(result, authors_run, standard, baseline_schedule, sweep, sweep_a,
                         counts, within["samples"], within["linear"], auth,
                         {"collision_radius": collision_radius, "safe_distance": safe_distance,
                          "limit": limit, "authors_threshold": authors_threshold,
                          "standard_budget": standard_budget})


def _count(id, section, claim, paper, main, alt, *, rule, evidence, note="", authors=""):
    v, a = value_verdict(paper, main, "count"), value_verdict(paper, alt, "count")
    return Claim(id=id, section=section, claim=claim, kind="value", paper=f"{paper:g}",
                 ours=f"{main:g} at 2R", verdict=v["verdict"],
                 alternative_verdict=a["verdict"],
                 alternative_reading=f"the authors' threshold: {alt:g}", rule=rule,
                 evidence=evidence, evidence_ref=_CH4, authors_data=authors, note=note)


def icdab_claims(ev: IcdabEvidence) -> list:
    """Every ICDAB claim (abstract, sections 1 and 4.2), with its verdicts, and Table 9's cells.

    Returns
    -------
    list of Claim
        The claims of sections 1 and 4.2; Table 9's 24 cells
        (``level='table cell'``) last.
    """
    p = ev.parameters
    at = p["authors_threshold"]
    res, alt, std = ev.result, ev.authors_run, ev.standard
    one_swarm = "one swarm (the study's default dataset, seed 0)"
    claims = []
    # --- abstract and section 1 ---------------------------------------------------------------
    inc = res.path_increase()
    m = comparison_verdict([res.avoidance.total_manipulations], [std.total_manipulations])
    claims.append(Claim(
        id="1-1", section="abstract, 1",
        claim="The manipulation limit reduces the trajectory manipulations, which avoids "
              "overly convoluted paths",
        kind="comparison", paper="fewer manipulations than standard avoidance",
        ours=f"{res.avoidance.total_manipulations} manipulations, at most {p['limit']} per UAV; "
             f"standard avoidance stopped at its budget of {std.total_manipulations} without "
             f"converging",
        verdict=m["verdict"], alternative_verdict=m["alternative_verdict"],
        alternative_reading="the median alone (one swarm: the same)",
        rule="fewer manipulations with the limit than without it, on " + one_swarm,
        evidence="chapter 4, Modified avoidance", evidence_ref=_CH4,
        note=f"the paths lengthen by {inc.mean():.1f} m on average, {inc.max():.1f} m at most"))
    sched, base = res.schedule, ev.baseline_schedule
    have = sched is not None and sched.delta is not None and base.delta is not None
    ours_t = (f"ICDAB {res.batches.n_batches} batches at {sched.delta:g} s: take-off "
              f"{sched.takeoff_makespan:g} s; standard batching {res.baseline.n_batches} at "
              f"{base.delta:g} s: {base.takeoff_makespan:g} s" if have else "no safe delay found")
    t = comparison_verdict([sched.takeoff_makespan], [base.takeoff_makespan]) if have else \
        {"verdict": VERDICTS[2]}
    b = comparison_verdict([res.batches.n_batches], [res.baseline.n_batches])
    claims.append(Claim(
        id="1-2", section="abstract, 1",
        claim="Fewer batches reduce the overall take-off time",
        kind="comparison", paper="ICDAB's take-off shorter than the standard batching's",
        ours=ours_t, verdict=t["verdict"], alternative_verdict=b["verdict"],
        alternative_reading="a fixed delay between batches (such as Sastre et al.'s 3.5 s), "
                            "where fewer batches is a shorter take-off: "
                            f"{res.batches.n_batches} against {res.baseline.n_batches}",
        rule="ICDAB's take-off makespan shorter than the standard batching's, each at its "
             "smallest delay that keeps the whole schedule free of collisions at the samples, "
             "on " + one_swarm,
        evidence="chapter 4, A schedule that is proven safe", evidence_ref=_CH4,
        note="the avoided paths need a longer delay between batches: their lifts cross more "
             "of the other batches' paths"))
    # --- section 4.2 --------------------------------------------------------------------------
    c2, ca = ev.counts[2 * p["collision_radius"]], ev.counts[at]
    auth = ""
    if ev.authors_list_count is not None:
        on_file = value_verdict(ICDAB_RESULTS["collisions_detected"], ev.authors_list_count,
                                "count")["verdict"]
        auth = (f"the authors' rule at {at:g} m on their file: {ev.authors_list_count} "
                f"({on_file})")
    claims.append(_count(
        "4.2-1", "4.2", "Collision detection finds 262 collisions (R = 0.5)",
        ICDAB_RESULTS["collisions_detected"], c2["pairs"], ca["list"],
        rule="colliding pairs at 2R (the text: spheres of radius R intersect; the standard "
             "procedure lists colliding pairs), within 10 %",
        evidence="chapter 4, How many", authors=auth,
        note=f"at 2R: {c2['pairs']} pairs, {c2['uavs']} UAVs, {c2['events']} events; the "
             f"second reading is the authors' script's list (each UAV once, when it collides "
             f"with a later one) at {at:g} m"))
    claims.append(Claim(
        id="4.2-2", section="4.2 (and 1)",
        claim="Standard collision avoidance (no limit) gets stuck in a loop",
        kind="property", paper="stuck in a loop",
        ours=f"not converged after {std.total_manipulations} manipulations; "
             f"{std.unremovable_pairs.shape[0]} pairs collide at a fixed take-off or landing "
             f"sample, which no lift can separate",
        verdict=property_verdict(not std.converged),
        alternative_verdict=property_verdict(not std.converged),
        alternative_reading="none: the run either converges or not",
        rule=f"the standard mode does not converge within a budget of {p['standard_budget']} "
             "manipulations",
        evidence="chapter 4, Standard avoidance never ends", evidence_ref=_CH4))
    claims.append(Claim(
        id="4.2-3", section="4.2", claim="Modified avoidance (at most ten manipulations per "
                                         "UAV) converges",
        kind="property", paper="converges",
        ours=f"{'converged' if res.avoidance.converged else 'did not converge'} after "
             f"{res.avoidance.total_manipulations} manipulations",
        verdict=property_verdict(res.avoidance.converged),
        alternative_verdict=property_verdict(alt.avoidance.converged),
        alternative_reading=f"at the authors' threshold, {at:g} m",
        rule="the modified mode ends with no collision left outside the batching list",
        evidence="chapter 4, Modified avoidance", evidence_ref=_CH4))
    claims.append(_count(
        "4.2-4", "4.2", "Modified avoidance leaves 41 possible collisions (safe distance 0.5)",
        ICDAB_RESULTS["collisions_after_modified_avoidance_text"],
        res.avoidance.remaining.n_pairs, alt.avoidance.remaining.n_pairs,
        rule="colliding pairs at 2R after avoidance, within 10 %",
        evidence="chapter 4, Modified avoidance",
        note=f"the paper's Table 9 gives "
             f"{ICDAB_RESULTS['collisions_after_modified_avoidance_table']} for the same setting"))
    claims.append(Claim(
        id="4.2-5", section="4.2", claim="Batching brings these collisions down to zero",
        kind="property", paper="0",
        ours=f"{ev.within_samples} colliding pairs inside the {res.batches.n_batches} batches "
             f"at the samples; {ev.within_linear} in continuous time for straight flight "
             f"between samples",
        verdict=property_verdict(ev.within_samples == 0),
        alternative_verdict=property_verdict(ev.within_linear == 0),
        alternative_reading="in continuous time, for straight flight between samples",
        rule="no colliding pair inside any batch, checked at the samples (the paper's rule) "
             "independently of the batching",
        evidence="chapter 4, A schedule that is proven safe", evidence_ref=_CH4))
    for cid, name, key, ours, ours_a in (
            ("4.2-6", "batches before ICDAB (standard batching)", "batches_before",
             res.baseline.n_batches, alt.baseline.n_batches),
            ("4.2-7", "batches after ICDAB", "batches_after", res.batches.n_batches,
             alt.batches.n_batches),
            ("4.2-8", "largest batch before ICDAB", "largest_batch_before", res.baseline.largest,
             alt.baseline.largest),
            ("4.2-9", "largest batch after ICDAB", "largest_batch_after", res.batches.largest,
             alt.batches.largest)):
        claims.append(_count(cid, "4.2, Table 8", f"Table 8: {name}", ICDAB_RESULTS[key], ours,
                             ours_a, rule="within 10 % (below 10, exactly), at 2R",
                             evidence="chapter 4, Table 8"))
    fewer = comparison_verdict([res.batches.n_batches], [res.baseline.n_batches])
    fewer_a = comparison_verdict([alt.batches.n_batches], [alt.baseline.n_batches])
    claims.append(Claim(
        id="4.2-10", section="4.2", claim="ICDAB reduces the number of batches (7 to 5) and "
                                          "raises the largest batch (38 to 315)",
        kind="comparison", paper="7 to 5; 38 to 315",
        ours=f"{res.baseline.n_batches} to {res.batches.n_batches}; {res.baseline.largest} to "
             f"{res.batches.largest}",
        verdict=verdict(fewer["verdict"] == VERDICTS[0]
                        and res.batches.largest > res.baseline.largest),
        alternative_verdict=verdict(fewer_a["verdict"] == VERDICTS[0]
                                    and alt.batches.largest > alt.baseline.largest),
        alternative_reading=f"at the authors' threshold, {at:g} m: {alt.baseline.n_batches} to "
                            f"{alt.batches.n_batches}; {alt.baseline.largest} to "
                            f"{alt.batches.largest}",
        rule="fewer batches and a larger largest batch after ICDAB than with the standard "
             "batching, on " + one_swarm,
        evidence="chapter 4, Table 8", evidence_ref=_CH4))
    claims += _table9(ev)
    return claims


def _table9(ev: IcdabEvidence) -> list:
    paper = safe_distance_table()
    s, sa = ev.sweep, ev.sweep_authors
    cols = (("collisions", "paper_collisions", "n_remaining_pairs",
             "collisions after avoidance"),
            ("batches", "paper_batches", "n_batches", "batches"),
            ("largest", "paper_largest_batch", "largest_batch", "largest batch"))
    claims, cells = [], []
    for short, pcol, ocol, words in cols:
        n_main = n_alt = 0
        for d in paper.index:
            v = value_verdict(paper.loc[d, pcol], s.loc[d, ocol], "count")
            a = value_verdict(paper.loc[d, pcol], sa.loc[d, ocol], "count")
            n_main += v["verdict"] == VERDICTS[0]
            n_alt += a["verdict"] == VERDICTS[0]
            cells.append(Claim(
                id=f"4.2-T9-{d:g}-{short}", section="4.2, Table 9", level="table cell",
                claim=f"Table 9 at safe distance {d:g} m: {words}", kind="value",
                paper=f"{paper.loc[d, pcol]:g}", ours=f"{s.loc[d, ocol]:g} at 2R",
                verdict=v["verdict"], alternative_verdict=a["verdict"],
                alternative_reading=f"the authors' threshold: {sa.loc[d, ocol]:g}",
                rule="within 10 % (below 10, exactly), at 2R",
                evidence="chapter 4, The safe-distance study (Table 9)", evidence_ref=_CH4))
        claims.append(Claim(
            id=f"4.2-{11 + len(claims)}", section="4.2, Table 9",
            claim=f"Table 9: {words} at the eight safe distances", kind="value",
            paper="8 values", ours=f"{n_main} of 8 reproduced",
            verdict=verdict(n_main == 8), alternative_verdict=verdict(n_alt == 8),
            alternative_reading=f"the authors' threshold ({n_alt} of 8)",
            rule="reproduced when every cell is (the cells are listed below)",
            evidence="chapter 4, The safe-distance study (Table 9)", evidence_ref=_CH4))
    best_p = paper["paper_collisions"].idxmin()
    best, best_a = s["n_remaining_pairs"].idxmin(), sa["n_remaining_pairs"].idxmin()
    claims.append(Claim(
        id="4.2-14", section="4.2, Table 9",
        claim="Increasing the safe distance first improves every outcome, with the optimum "
              "at 2.3 m, then reverses",
        kind="ranking", paper=f"fewest collisions at {best_p:g} m",
        ours=f"fewest pairs left at {best:g} m; {s['n_remaining_pairs'].min():g} to "
             f"{s['n_remaining_pairs'].max():g} over the eight distances",
        verdict=ranking_verdict([best], [best_p]),
        alternative_verdict=ranking_verdict([best_a], [best_p]),
        alternative_reading=f"the authors' threshold: fewest at {best_a:g} m",
        rule="the safe distance with the fewest collisions left is the paper's",
        evidence="chapter 4, The safe-distance study (Table 9)", evidence_ref=_CH4))
    from scipy.stats import spearmanr

    def rises(t):
        c = t["n_cascade_manipulations"].to_numpy(dtype=float)
        rho = float(spearmanr(t.index.to_numpy(dtype=float), c).statistic)
        return rho, bool(rho > 0 and c[-1] > c[0]), c
    rho, ok, c = rises(s)
    rho_a, ok_a, c_a = rises(sa)
    claims.append(Claim(
        id="4.2-15", section="4.2, Table 9",
        claim="The reverse trend has a cause: at a large safe distance a lift creates new "
              "collisions with other UAVs, a cascade",
        kind="property", paper="knock-on collisions grow with the safe distance",
        ours=f"manipulations answering collisions that avoidance created: {c[0]:g} at "
             f"{s.index[0]:g} m, {c[-1]:g} at {s.index[-1]:g} m; Spearman's rho with the safe "
             f"distance {rho:+.2f}",
        verdict=property_verdict(ok), alternative_verdict=property_verdict(ok_a),
        alternative_reading=f"the authors' threshold: rho {rho_a:+.2f}, {c_a[0]:g} to "
                            f"{c_a[-1]:g}",
        rule="the cascade manipulations rise with the safe distance over Table 9's eight "
             "values (rho > 0) and are more at 2.9 m than at 0.5 m",
        evidence="chapter 4, The cascade: small and large safe distance", evidence_ref=_CH4))
    return claims + cells
