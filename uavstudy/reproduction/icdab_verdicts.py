"""The claims of the paper's abstract, section 1 and section 4.2 (ICDAB), each with its verdict.

The numbers come from chapter 4's records: ``data/results/icdab_seeds.csv`` (one
row per swarm, twenty swarms: Tables 8 and 9 in both time models, the take-off
strategies, the pad floor, the cascade, flyability) and
``data/results/icdab_strategies.csv`` (the take-off table of one swarm). A value
over the swarms is read by the ``value`` rule (the paper's number inside our
5-95 % range and within 10 % of our median), a comparison by the paired rule.

The counting rule and the threshold are the text's: a collision is two
collision spheres of radius R intersecting, a distance below 2R, and the
standard procedure builds "a list of colliding pairs", so the count is of
colliding pairs at 2R, at the samples (the paper's rule). The second readings
are the policy's: the authors' detection script (each UAV once, at 0.5 m) for
the 262, whose counting rule the text leaves open; the paper's run as one draw
of ours (inside our 5-95 % range) for every other count; the median alone for
a comparison; Spearman's rho for a ranking. Continuous time, for straight
flight between samples, the pads left out of every check (``airborne_only``)
and the study's flyable padding are labelled sensitivity readings, in a
column of their own, with their numbers beside them.

Claim 1-2 (the limit against unlimited avoidance) is read, as every claim, in
the paper's setting, with the pads in; there standard avoidance cannot end, so
:func:`~uavstudy.reproduction.icdab_evidence` runs both avoidances on every swarm of the record and
measures the paths where the unlimited one stops at its budget.
"""
from __future__ import annotations

import numpy as np
import pandas as pd

from ..paper import ICDAB_RESULTS, safe_distance_table
from .._stats import observed_range
from .policy import VERDICTS, comparison_verdict, property_verdict, ranking_verdict
from .policy import best_of, spearman_interval, value_verdict, verdict
from ._claims import _ordinal
from .swarm_evidence import IcdabEvidence
from .table import Claim, comparison_numbers

__all__ = ["icdab_claims"]

_CH4 = "doc:/notebooks/04_icdab_safe_radius"
_FLY = "flyable-avoidance"
_LIMIT = "ch4-limit-unlimited"


def _range(v, digits: int | None = None) -> str:
    """Median [5th, 95th percentile] over the swarms (``digits``: fixed decimals)."""
    med, lo, hi = observed_range(v)
    f = (lambda x: f"{x:g}") if digits is None else (lambda x: f"{x:.{digits}f}")
    return f"{f(med)} [{f(lo)}, {f(hi)}]"


def _diff(c: dict, digits: int | None = None) -> str:
    """A comparison's paired differences as median [5th, 95th percentile]."""
    f = (lambda x: f"{x:g}") if digits is None else (lambda x: f"{x:.{digits}f}")
    return f"{f(c['median_difference'])} [{f(c['low_difference'])}, {f(c['high_difference'])}]"


def _numbers(paper, main, second=None) -> dict:
    """A value row's numbers: the paper's, ours (median, 5-95 %), and a second reading's."""
    med, lo, hi = observed_range(main)
    out = {"quantity": "count", "paper_value": float(paper), "ours_median": med,
           "ours_low": lo, "ours_high": hi, "n_seeds": int(np.isfinite(main).sum())}
    if second is not None:
        out.update(zip(("second_median", "second_low", "second_high"), observed_range(second)))
    return out


def _count(ev, id, section, claim, paper, main, *, rule, evidence, note="", second=None,
           sensitivity=None, level="claim", ours_words="over {n} swarms", part_of=""):
    """A count over the swarms by the ``value`` rule.

    ``second`` is ``(words, values)`` for a count whose rule the text leaves open
    (the authors' coded rule, by the main rule); without it the second reading is
    the paper's run as one draw of ours. ``sensitivity`` is ``(words, values)``, read
    by the main rule and shown apart.
    """
    v = value_verdict(paper, main, "count")
    if second is None:
        second_verdict = v["alternative_verdict"]
        second_reading = "the paper's run as one draw of ours: inside our 5-95 % range"
    else:
        second_verdict = value_verdict(paper, second[1], "count")["verdict"]
        second_reading = f"{second[0]}: {_range(second[1])}"
    sens = {}
    if sensitivity is not None:
        med, lo, hi = observed_range(sensitivity[1])
        sens = {"sensitivity_verdict": value_verdict(paper, sensitivity[1], "count")["verdict"],
                "sensitivity_reading": f"{sensitivity[0]}: {_range(sensitivity[1])}",
                "sensitivity_median": med, "sensitivity_low": lo, "sensitivity_high": hi}
    return Claim(id=id, section=section, claim=claim, kind="value", level=level,
                 part_of=part_of,
                 paper=f"{paper:g}",
                 ours=f"{_range(main)} " + ours_words.format(n=len(main)),
                 verdict=v["verdict"], second_verdict=second_verdict,
                 second_reading=second_reading, rule=rule, evidence=evidence,
                 evidence_ref=_CH4,
                 note=(f"the paper's value sits at the {_ordinal(v['percentile'])} percentile "
                       f"of ours" + (f"; {note}" if note else "")),
                 **_numbers(paper, main, None if second is None else second[1]), **sens)


def _both(*comparisons) -> tuple:
    """The main and second verdicts of claims that need every comparison to hold."""
    return (verdict(all(c["verdict"] == VERDICTS[0] for c in comparisons)),
            verdict(all(c["alternative_verdict"] == VERDICTS[0] for c in comparisons)))


def icdab_claims(ev: IcdabEvidence) -> list:
    """Every ICDAB claim (abstract, sections 1 and 4.2), with its verdicts, and Table 9's cells.

    Returns
    -------
    list of Claim
        The claims of sections 1 and 4.2; Table 9's 24 cells
        (``level='table cell'``) last.
    """
    p = ev.parameters
    n = p["n_swarms"]
    swarms = f"{n} swarms"
    col = ev.column
    claims = []
    # --- abstract and section 1 ---------------------------------------------------------------
    manip = col("t9/0.5/manipulations")
    m = comparison_verdict(manip, np.full(n, float(p["standard_budget"])))
    claims.append(Claim(
        id="1-1", section="abstract, 1",
        claim="The manipulation limit reduces the number of trajectory manipulations",
        kind="comparison", paper="fewer manipulations than standard avoidance",
        ours=f"{_range(manip)} manipulations, at most {p['limit']} per UAV; standard "
             f"avoidance cannot end on any swarm ({_range(col('standard/unremovable_pairs'))} "
             f"pairs collide where no lift reaches) and stops at its budget of "
             f"{p['standard_budget']}",
        verdict=m["verdict"], second_verdict=m["alternative_verdict"],
        second_reading="the median alone",
        rule=f"fewer manipulations with the limit than without it (standard avoidance stops "
             f"at its budget), paired over {swarms}: the paired difference of the "
             f"manipulations, limit minus unlimited, below 0 in the median and in 80 % of the "
             f"swarms",
        evidence="chapter 4, Modified avoidance", evidence_ref=_CH4,
        **comparison_numbers(m)))
    claims += _convoluted(ev)
    claims.append(_takeoff(ev))
    # --- section 4.2 --------------------------------------------------------------------------
    at = p["authors_threshold"]
    pairs = col("detection/n_pairs/samples")
    note = (f"at 2R: {_range(col('detection/n_uavs/samples'))} UAVs, "
            f"{_range(col('detection/n_events/samples'))} events")
    c = _count(ev, "4.2-1", "4.2", "Collision detection finds 262 collisions (R = 0.5)",
               ICDAB_RESULTS["collisions_detected"], pairs, note=note,
               second=(f"the authors' script's rule (each UAV once, when it collides with a "
                       f"later one) at {at:g} m", ev.authors_list),
               sensitivity=("in continuous time, colliding pairs at 2R",
                            col("detection/n_pairs/linear")),
               rule="colliding pairs at 2R at the samples (the text: spheres of radius R "
                    "intersect; the standard procedure lists colliding pairs): inside our "
                    "5-95 % range and within 10 % of our median",
               evidence="chapter 4, How many collisions")
    if ev.authors_file_list is not None:
        on_file = value_verdict(ICDAB_RESULTS["collisions_detected"], ev.authors_file_list,
                                "count")["verdict"]
        c = Claim(**{**c.__dict__, "authors_data": f"the authors' rule at {at:g} m on their "
                                                   f"file: {ev.authors_file_list} ({on_file})"})
    claims.append(c)
    unremovable = col("standard/unremovable_pairs")
    conv = col("standard_airborne/converged")
    claims.append(Claim(
        id="4.2-2", section="4.2 (and 1)",
        claim="Standard collision avoidance (no limit) gets stuck in a loop",
        kind="property", paper="stuck in a loop",
        ours=f"on every swarm {_range(unremovable)} pairs collide at a fixed take-off or "
             f"landing sample, which no lift can separate, so it never ends; without them it "
             f"converges on {int(conv.sum())} of {n} swarms",
        verdict=property_verdict(bool(np.all(unremovable > 0))),
        second_verdict=property_verdict(not bool(np.all(conv == 1))),
        second_reading="the pad collisions taken out: the loop is theirs, not the "
                       "algorithm's (the number: the swarms on which standard avoidance "
                       "does not end without them)",
        rule="standard avoidance cannot end: some pair collides where no padding reaches, "
             f"on each of the {swarms} (the number: the fewest such pairs on any swarm, "
             f"above 0)",
        evidence="chapter 4, Standard avoidance never ends -- because of the pads",
        evidence_ref=_CH4, quantity="count", better="higher", threshold=0.0,
        ours_value=float(unremovable.min()), second_value=float(np.sum(conv != 1)),
        n_seeds=n))
    claims.append(Claim(
        id="4.2-3", section="4.2", claim="Modified avoidance (at most ten manipulations per "
                                         "UAV) converges",
        kind="property", paper="converges",
        ours="it ends on swarm 0 (each UAV's manipulations are bounded)",
        verdict=property_verdict(ev.converged), second_verdict=property_verdict(ev.converged),
        second_reading="none: it ends or not",
        rule="the modified mode ends with every remaining collision on the batching list "
             "(the number: 1 when it ended on swarm 0, 0 when not; above 0)",
        evidence="chapter 4, Modified avoidance", evidence_ref=_CH4, quantity="count",
        better="higher", threshold=0.0, ours_value=float(ev.converged),
        second_value=float(ev.converged), n_seeds=1))
    claims.append(_count(
        ev, "4.2-4", "4.2", "Modified avoidance leaves 41 possible collisions (safe distance 0.5)",
        ICDAB_RESULTS["collisions_after_modified_avoidance_text"],
        col("t8/pairs_after_avoidance/samples"),
        sensitivity=("the pads left out of every check (airborne_only), at the samples",
                     col("airborne/pairs_after_avoidance/samples")),
        rule="colliding pairs at 2R after avoidance, at the samples: inside our 5-95 % range "
             "and within 10 % of our median",
        evidence="chapter 4, The floor under 41 / 47",
        note=f"the paper's Table 9 gives "
             f"{ICDAB_RESULTS['collisions_after_modified_avoidance_table']} for the same "
             f"setting; {_range(col('pads/either_pairs'))} pairs collide on their pads, "
             f"which no avoidance can remove"))
    conflict = col("takeoff/icdab/n_conflict_pairs")
    safe = col("takeoff/icdab/safe")
    claims.append(Claim(
        id="4.2-5", section="4.2", claim="Batching brings these collisions down to zero",
        kind="property", paper="0",
        ours=f"{int(conflict.max())} colliding pairs inside any batch on any of the {swarms}, "
             f"in continuous time (so at the samples too); the whole schedule is free of "
             f"collisions at its delay on {int(safe.sum())} of {n}",
        verdict=property_verdict(bool(np.all(conflict == 0))),
        second_verdict=property_verdict(bool(np.all(safe == 1))),
        second_reading="the whole time-shifted schedule, not only each batch (the number: "
                       "the swarms whose schedule is not free of collisions at its delay)",
        rule="no colliding pair inside any batch, at the samples (the paper's rule), on each "
             f"of the {swarms} (the number: the most such pairs on any swarm, below 1)",
        evidence="chapter 4, Batching, and a schedule checked in continuous time",
        evidence_ref=_CH4, quantity="count", better="lower", threshold=1.0,
        ours_value=float(conflict.max()), second_value=float(np.sum(safe != 1)),
        n_seeds=n))
    for cid, name, key, rec in (
            ("4.2-6", "batches before ICDAB (standard batching)", "batches_before",
             "batches_before"),
            ("4.2-7", "batches after ICDAB", "batches_after", "batches_after"),
            ("4.2-8", "largest batch before ICDAB", "largest_batch_before", "largest_before"),
            ("4.2-9", "largest batch after ICDAB", "largest_batch_after", "largest_after")):
        claims.append(_count(ev, cid, "4.2, Table 8", f"Table 8: {name}", ICDAB_RESULTS[key],
                             col(f"t8/{rec}/samples"),
                             sensitivity=("in continuous time, for straight flight between "
                                          "samples", col(f"t8/{rec}/linear")),
                             rule="at the samples: inside our 5-95 % range and within 10 % "
                                  "of our median (below 10, exactly)",
                             evidence="chapter 4, Table 8: before and after collision "
                                      "avoidance"))
    before, after = col("t8/batches_before/samples"), col("t8/batches_after/samples")
    lb, la = col("t8/largest_before/samples"), col("t8/largest_after/samples")
    fewer = comparison_verdict(after, before)
    larger = comparison_verdict(la, lb, "higher")
    fewer_lin = comparison_verdict(col("t8/batches_after/linear"),
                                   col("t8/batches_before/linear"))
    larger_lin = comparison_verdict(col("t8/largest_after/linear"),
                                    col("t8/largest_before/linear"), "higher")
    main, second = _both(fewer, larger)
    lin, _ = _both(fewer_lin, larger_lin)
    base = dict(section="4.2", kind="comparison", second_reading="the median alone",
                evidence="chapter 4, Table 8: before and after collision avoidance",
                evidence_ref=_CH4)
    claims.append(Claim(
        id="4.2-10", claim="ICDAB reduces the number of batches (7 to 5) and "
                           "raises the largest batch (38 to 315)",
        paper="7 to 5; 38 to 315",
        ours=f"{_range(before)} to {_range(after)} batches; largest {_range(lb)} to "
             f"{_range(la)} (medians [5-95 %] over {swarms})",
        verdict=main, second_verdict=second,
        sensitivity_verdict=lin, sensitivity_reading="in continuous time",
        rule="fewer batches and a larger largest batch after ICDAB than with the standard "
             f"batching, each paired over {swarms} (median and 80 %): reproduced when both "
             f"parts are", **base))
    for suffix, words, c, c_lin in (
            ("batches", "fewer batches after ICDAB than with the standard batching", fewer,
             fewer_lin),
            ("largest", "a larger largest batch after ICDAB than with the standard batching",
             larger, larger_lin)):
        claims.append(Claim(
            id=f"4.2-10/{suffix}", level="part", part_of="4.2-10", claim=words,
            paper="7 to 5" if suffix == "batches" else "38 to 315",
            ours=f"after minus before: {_diff(c)}, better in "
                 f"{c['share_better']:.0%} of the {n} swarms",
            verdict=c["verdict"], second_verdict=c["alternative_verdict"],
            sensitivity_verdict=c_lin["verdict"], sensitivity_reading="in continuous time",
            rule=f"the paired difference after minus before, "
                 f"{'below' if c['better'] == 'lower' else 'above'} 0 in the median and in "
                 f"80 % of the swarms", **comparison_numbers(c, c_lin), **base))
    claims += _table9(ev)
    return claims


def _convoluted(ev: IcdabEvidence) -> list:
    """Claim 1-2: the limit against unlimited avoidance, with the pads in, and its two parts.

    In the paper's setting (the pads in) standard avoidance cannot end (claim 4.2-2):
    its paths are those at its budget, measured by :func:`icdab_evidence`. The pads
    left out of every check, where unlimited avoidance ends, is the sensitivity
    reading (chapter 4's record).
    """
    col, n = ev.column, ev.parameters["n_swarms"]
    g = "limit_vs_unlimited"
    budget = ev.parameters["standard_budget"]
    measures = (("lifts", "max_lifts_per_uav", "lifts stacked on the most-lifted UAV", None,
                 "fewer lifts stacked on the most-lifted UAV"),
                ("path", "path_increase_total_m", "path length added, m", 0,
                 "less path length added"))
    parts, results, shown = [], [], []
    for suffix, key, words, digits, fewer in measures:
        main = comparison_verdict(ev.pads_in["modified"][key], ev.pads_in["unlimited"][key])
        air = {m: col(f"{g}/{m}/{key}") for m in ("modified", "unlimited")}
        sens = comparison_verdict(air["modified"], air["unlimited"])
        results.append((main, sens))
        shown.append(f"{words}: {_range(ev.pads_in['modified'][key], digits)} with the limit "
                     f"against {_range(ev.pads_in['unlimited'][key], digits)} without it")
        parts.append(Claim(
            id=f"1-2/{suffix}", section="abstract, 1", level="part", part_of="1-2",
            by_construction=True,
            claim=f"with the limit, {fewer} than without it",
            kind="comparison", paper="paths kept simpler by the limit than without it",
            ours=f"limit minus unlimited: {_diff(main, digits)}, with the pads in; "
                 f"{_diff(sens, digits)} with the pads left out",
            verdict=main["verdict"], second_verdict=main["alternative_verdict"],
            second_reading="the median alone",
            sensitivity_verdict=sens["verdict"],
            sensitivity_reading=f"the pads left out of every check (airborne_only), where "
                                f"unlimited avoidance ends: {_range(air['modified'], digits)} "
                                f"against {_range(air['unlimited'], digits)}",
            rule=f"the paired difference, limit minus unlimited (at its budget of {budget} "
                 f"manipulations), below 0 in the median and in 80 % of the {n} swarms",
            evidence="chapter 4, The limit against unlimited avoidance", evidence_ref=_LIMIT,
            **comparison_numbers(main, sens)))
    (m_l, s_l), (m_p, s_p) = results
    main, second = _both(m_l, m_p)
    sens, _ = _both(s_l, s_p)
    tri = col("flyability/triangle/share_unflyable")
    fly = {m: col(f"{g}/{m}/share_unflyable") for m in ("modified", "unlimited")}
    beside = col(f"{g}/modified/unflyable_beside_pads")
    claim = Claim(
        id="1-2", section="abstract, 1",
        claim="The manipulation limit avoids overly convoluted paths (compared with unlimited "
              "avoidance)",
        kind="comparison", paper="paths kept simpler by the limit than without it",
        ours=f"with the pads in, where unlimited avoidance cannot end and stops at its "
             f"budget of {budget} manipulations: {shown[0]}; {shown[1]}; fewer in "
             f"{m_l['share_better']:.0%} and {m_p['share_better']:.0%} of the {n} swarms",
        verdict=main, second_verdict=second, second_reading="the median alone",
        sensitivity_verdict=sens,
        sensitivity_reading=f"the pads left out of every check (airborne_only), where "
                            f"unlimited avoidance ends on every swarm: fewer lifts and less "
                            f"added path with the limit in {s_l['share_better']:.0%} and "
                            f"{s_p['share_better']:.0%} of the swarms",
        rule="with the limit, fewer lifts stacked on the most-lifted UAV and less added path "
             "length than standard (unlimited) avoidance, each paired over the swarms "
             "(median and 80 %), in the paper's setting, the pads in: reproduced when both "
             "parts are",
        evidence="chapter 4, The limit against unlimited avoidance", evidence_ref=_LIMIT,
        note=f"the flight model's limits (every avoided path flyable), beside the verdict: "
             f"{np.median(tri):.0%} of the UAVs break them with the pads in, "
             f"{np.median(fly['modified']):.0%} with the pads left out (unlimited: "
             f"{np.median(fly['unlimited']):.0%}), {np.median(beside):.0%} of those with a "
             f"lift beside a pad, where a UAV is still slow")
    return [claim, *parts]


def _takeoff(ev: IcdabEvidence) -> Claim:
    """Claim 1-3: fewer batches reduce the take-off time, and what the record says beside it."""
    col, n = ev.column, ev.parameters["n_swarms"]

    def t(name):
        return col(f"takeoff/{name}/takeoff_makespan_s")

    names = ("all_at_once", "standard", "greedy_all", "dsatur", "icdab", "icdab_dsatur",
             "icdab_smooth")
    t_i, t_s, t_f = t("icdab"), t("standard"), t("icdab_smooth")
    tri = comparison_verdict(t_i, t_s)
    smooth = comparison_verdict(t_f, t_s)
    safe = [m for m in names if m != "all_at_once"]
    meds = {m: float(np.median(t(m))) for m in safe}
    best = min(meds, key=meds.get)
    fewer = comparison_verdict(col("takeoff/icdab/n_batches"), col("takeoff/standard/n_batches"))
    words = {"dsatur": "DSatur colouring without avoidance", "standard": "standard batching",
             "icdab_smooth": "ICDAB with the flyable padding", "icdab": "ICDAB",
             "greedy_all": "greedy batching of all UAVs", "icdab_dsatur": "ICDAB with DSatur"}
    return Claim(
        id="1-3", section="abstract, 1",
        claim="Fewer batches reduce the overall take-off time",
        kind="comparison", paper="ICDAB's take-off shorter than the standard batching's",
        ours=f"ICDAB with the paper's triangle padding {_range(t_i)} s against "
             f"{_range(t_s)} s for the standard batching, shorter on "
             f"{tri['share_better']:.0%} of the {n} swarms; with the study's flyable padding "
             f"{_range(t_f)} s, shorter on {smooth['share_better']:.0%}; the shortest of the "
             f"six safe strategies is {words.get(best, best)}, {_range(t(best))} s",
        verdict=tri["verdict"], second_verdict=tri["alternative_verdict"],
        second_reading="the median alone",
        sensitivity_verdict=smooth["verdict"],
        sensitivity_reading=f"the study's flyable (smooth) padding in place of the paper's "
                            f"triangle: shorter on {smooth['share_better']:.0%} of the swarms "
                            f"(paired difference {_diff(smooth)} s)",
        rule="ICDAB's take-off makespan shorter than the standard batching's, each at its "
             "smallest delay that keeps the whole schedule free of collisions in continuous "
             f"time, paired over {n} swarms: the difference, ICDAB minus standard, in "
             f"seconds, below 0 in the median and in 80 % of the swarms",
        evidence="chapter 4, Take-off time as the outcome", evidence_ref=_CH4,
        **comparison_numbers(tri, smooth),
        note="the triangle's lifts need a longer delay between batches: they cross more of "
             "the other batches' paths; fewer batches is a shorter take-off only at a fixed "
             f"delay (fewer batches on {fewer['share_better']:.0%} of the swarms)")


def _table9(ev: IcdabEvidence) -> list:
    paper = safe_distance_table()
    col = ev.column
    n = ev.parameters["n_swarms"]
    cols = (("collisions", "paper_collisions", "pairs_after_avoidance",
             "collisions after avoidance"),
            ("batches", "paper_batches", "batches", "batches"),
            ("largest", "paper_largest_batch", "largest", "largest batch"))
    claims, cells = [], []
    for short, pcol, rec, words in cols:
        counts = {"main": 0, "second": 0, "pads left out": 0}
        air = ", ".join(f"{np.median(col(f't9_airborne/{d:g}/{rec}/samples')):g}"
                        for d in paper.index)
        parent = f"4.2-{11 + len(claims)}"
        for d in paper.index:
            c = _count(ev, f"4.2-T9-{d:g}-{short}", "4.2, Table 9",
                       f"Table 9 at safe distance {d:g} m: {words}", paper.loc[d, pcol],
                       col(f"t9/{d:g}/{rec}/samples"), level="table cell", part_of=parent,
                       ours_words="at the samples",
                       sensitivity=("the pads left out of every check (airborne_only), at "
                                    "the samples", col(f"t9_airborne/{d:g}/{rec}/samples")),
                       rule="inside our 5-95 % range over the swarms and within 10 % of our "
                            "median (below 10, exactly)",
                       evidence="chapter 4, Table 9: the safe distance",
                       note=f"in continuous time {_range(col(f't9/{d:g}/{rec}/linear'))}")
            counts["main"] += c.verdict == VERDICTS[0]
            counts["second"] += c.second_verdict == VERDICTS[0]
            counts["pads left out"] += c.sensitivity_verdict == VERDICTS[0]
            cells.append(c)
        claims.append(Claim(
            id=parent, section="4.2, Table 9",
            claim=f"Table 9: {words} at the eight safe distances", kind="value",
            quantity="other", paper="8 values", ours=f"{counts['main']} of 8 reproduced",
            verdict=verdict(counts["main"] == 8), second_verdict=verdict(counts["second"] == 8),
            second_reading=f"each cell by its second reading ({counts['second']} of 8)",
            sensitivity_verdict=verdict(counts["pads left out"] == 8),
            sensitivity_reading=f"the pads left out of every check "
                                f"({counts['pads left out']} of 8): {air} (medians, "
                                f"{paper.index.min():g} to {paper.index.max():g} m)",
            rule="reproduced when every cell is (the cells are listed below)",
            evidence="chapter 4, Table 9: the safe distance", evidence_ref=_CH4))
    claims += _optimum(ev, paper)
    claims.append(_cascade(ev, paper))
    return claims + cells


def _optimum(ev: IcdabEvidence, paper: pd.DataFrame) -> list:
    """Claim 4.2-14: the safe distance with the fewest collisions left, and the U shape.

    Returns the claim and its ranked items, one part per safe distance.
    """
    col, n = ev.column, ev.parameters["n_swarms"]

    def medians(group):
        return pd.Series({d: float(np.median(col(f"{group}/{d:g}/pairs_after_avoidance/"
                                                 f"samples"))) for d in paper.index})

    med, air = medians("t9"), medians("t9_airborne")
    per_seed = pd.DataFrame({d: col(f"t9/{d:g}/pairs_after_avoidance/samples")
                             for d in paper.index})
    rho = spearman_interval(per_seed, paper["paper_collisions"].astype(float))
    best_p = best_of(paper["paper_collisions"].astype(float), 1, measure="count")
    best, best_a = best_of(med, 1, measure="count"), best_of(air, 1, measure="count")
    falls = int(np.sum(np.diff(air.to_numpy()) < 0))
    main, sens = ranking_verdict(best, best_p), ranking_verdict(best_a, best_p)
    words = dict(section="4.2, Table 9", kind="ranking", second_verdict=rho["verdict"],
                 sensitivity_verdict=sens, evidence="chapter 4, Table 9: the safe distance",
                 evidence_ref=_CH4)
    claim = Claim(
        id="4.2-14",
        claim="Increasing the safe distance first improves every outcome, with the optimum "
              "at 2.3 m, then reverses",
        paper=f"fewest collisions at {', '.join(f'{d:g}' for d in best_p)} m",
        ours=f"fewest pairs left (median over {n} swarms) at "
             f"{', '.join(f'{d:g}' for d in best)} m; {med.min():g} to {med.max():g} over "
             f"the eight distances",
        verdict=main,
        second_reading=f"Spearman's rho of our ranking of the eight safe distances with the "
                       f"paper's: {rho['rho']:+.2f} [{rho['low']:+.2f}, {rho['high']:+.2f}] "
                       f"(95 % bootstrap interval over the swarms)",
        sensitivity_reading=f"the pads left out of every check: fewest at "
                            f"{', '.join(f'{d:g}' for d in best_a)} m, "
                            f"from {air.iloc[0]:g} at {paper.index.min():g} m "
                            f"to {air.iloc[-1]:g} at {paper.index.max():g} m, "
                            f"lower at {falls} of the {len(air) - 1} steps",
        rule="the safe distance with the fewest collisions left (median over the swarms, "
             "ties kept) is the paper's (its parts rank the eight distances)",
        quantity="count", better="lower", threshold=1.0, n_seeds=n,
        second_median=rho["rho"], second_low=rho["low"], second_high=rho["high"], **words)
    parts = [Claim(
        id=f"4.2-14/{d:g}", level="part", part_of="4.2-14",
        claim=f"collisions left after avoidance at safe distance {d:g} m",
        paper=f"{paper.loc[d, 'paper_collisions']:g}",
        ours=f"{_range(col(f't9/{d:g}/pairs_after_avoidance/samples'))} pairs",
        verdict=main, second_reading="the ranking's", quantity="count", better="lower",
        paper_value=float(paper.loc[d, "paper_collisions"]), ours_median=float(med[d]),
        n_seeds=n, sensitivity_reading="the pads left out of every check",
        sensitivity_median=float(air[d]),
        rule="a ranked item: the median over the swarms; it carries its ranking's verdicts",
        **words) for d in paper.index]
    return [claim, *parts]


def _cascade(ev: IcdabEvidence, paper: pd.DataFrame) -> Claim:
    """Claim 4.2-15: knock-on lifts grow with the safe distance, with the pads in and out."""
    col, n = ev.column, ev.parameters["n_swarms"]
    lo, hi = paper.index.min(), paper.index.max()
    c_lo, c_hi = col(f"t9/{lo:g}/cascade_manipulations"), col(f"t9/{hi:g}/cascade_manipulations")
    a_lo = col(f"t9_airborne/{lo:g}/cascade_manipulations")
    a_hi = col(f"t9_airborne/{hi:g}/cascade_manipulations")
    p_lo, p_hi = col(f"t9/{lo:g}/new_pairs"), col(f"t9/{hi:g}/new_pairs")
    grow = comparison_verdict(c_hi, c_lo, better="higher")
    grow_a = comparison_verdict(a_hi, a_lo, better="higher")
    return Claim(
        id="4.2-15", section="4.2, Table 9",
        claim="The reverse trend has a cause: at a large safe distance a lift creates new "
              "collisions with other UAVs, a cascade",
        kind="comparison", paper="knock-on collisions grow with the safe distance",
        ours=f"manipulations against a UAV the mover did not collide with at first: "
             f"{_range(c_lo)} at {lo:g} m, {_range(c_hi)} at {hi:g} m; more at {hi:g} m in "
             f"{grow['share_better']:.0%} of the {n} swarms",
        verdict=grow["verdict"], second_verdict=grow["alternative_verdict"],
        second_reading="the median alone",
        sensitivity_verdict=grow_a["verdict"],
        sensitivity_reading=f"the pads left out of every check: {_range(a_lo)} at {lo:g} m, "
                            f"{_range(a_hi)} at {hi:g} m, more in "
                            f"{grow_a['share_better']:.0%} of the swarms",
        rule=f"more cascade manipulations at {hi:g} m than at {lo:g} m (the ends of Table 9), "
             f"paired over the swarms: the difference, {hi:g} m minus {lo:g} m, above 0 in "
             f"the median and in 80 % of the swarms",
        evidence="chapter 4, The cascade, counted", evidence_ref=_CH4,
        **comparison_numbers(grow, grow_a),
        note=f"pairs colliding after avoidance that did not before: {_range(p_lo)} at "
             f"{lo:g} m, {_range(p_hi)} at {hi:g} m")
