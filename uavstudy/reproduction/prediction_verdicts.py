"""The claims of the paper's sections 2, 3.2, 4 and 4.1, each with its verdict, from the records.

Sections 3.2 and 4.1's own (AdaptoSwelliGauss) are in
:mod:`uavstudy.reproduction.ablation_verdicts`; :func:`prediction_claims` gathers all.

Every number comes from a record a chapter wrote (chapter 2's
``activation_comparison.csv``, chapter 3's ``adaptoswelligauss_ablations.csv``)
or from a function of the package (the shape of AdaptoSwelliGauss); the rules
are those of :mod:`uavstudy.reproduction.policy`. Nothing here is typed from a
result: the paper's values come from :mod:`uavstudy.paper`.
"""
from __future__ import annotations

from typing import Optional

import numpy as np
import pandas as pd

from .._checks import InputError
from ..paper import ACTIVATION_TABLES, EARLIER_WORK
from .._stats import TRAINING_RESOLUTION_M2, stable_number, stable_range
from .policy import (ACCIDENT_DECADES, VERDICTS, best_of, comparison_verdict,
                     property_verdict, ranking_verdict, smape_verdict, spearman_interval,
                     value_verdict, verdict)
from ._claims import _ASG, _SEEDS_NOTE, _TABLES, NAMES, STANDARD, _claim, _names, _ordinal
from ._claims import _ranking, _versus_part
from .ablation_verdicts import _alpha_claim, _hyperparameter_claims, _shape_claims
from .table import Claim

__all__ = ["CONCLUSIONS", "NAMES", "STANDARD", "prediction_claims", "seed_matrix",
           "sensitivity_summary", "test_rows"]

def test_rows(record: pd.DataFrame, dataset: str = "minjerk", setting: str = "default",
              split: str = "test") -> pd.DataFrame:
    """The rows of one dataset, setting and split of a record."""
    r = record[(record["dataset"] == dataset) & (record["split"] == split)]
    if "setting" in r.columns:
        r = r[r["setting"] == setting]
    return r


def seed_matrix(rows: pd.DataFrame, axis: str, activations, metric: str = "mse") -> pd.DataFrame:
    """One row per seed, one column per activation: ``metric`` on one axis (seeds in common)."""
    sub = rows[(rows["axis"] == axis) & rows["activation"].isin(list(activations))]
    m = sub.pivot_table(index="seed", columns="activation", values=metric, aggfunc="first")
    return m.reindex(columns=list(activations)).dropna()


def _values(rows, axis, activation, metric) -> np.ndarray:
    sub = rows[(rows["axis"] == axis) & (rows["activation"] == activation)].sort_values("seed")
    return sub[metric].to_numpy(dtype=float)


def _best(rows, axis, activations, k=1) -> list:
    """The k best by median test MSE, with every one tied (below the training resolution)."""
    return best_of(seed_matrix(rows, axis, activations).median(), k)


def _numbers(quantity: str, paper: float, ours, literal=None) -> dict:
    """A cell's numbers for the record: the paper's, ours over the seeds, and the literal SMAPE."""
    from .._stats import observed_range

    med, lo, hi = observed_range(ours)
    out = {"quantity": quantity, "paper_value": float(paper), "ours_median": med,
           "ours_low": lo, "ours_high": hi, "n_seeds": int(np.isfinite(ours).sum())}
    if literal is not None:
        out.update(zip(("second_median", "second_low", "second_high"), observed_range(literal)))
    return out


def _versus(a: float, b: float, name: str) -> str:
    """'x against NAME's y', both in stable form."""
    return f"{stable_number(a)} against {name}'s {stable_number(b)}"


# --- section 2, Table 1 -----------------------------------------------------------------------
def _table1(rows, flight) -> Claim:
    nets = (*STANDARD, _ASG)
    bests = {a: _best(rows, a, nets) for a in "xyz"}
    meds = {a: float(np.median(_values(rows, a, bests[a][0], "mse"))) for a in "xyz"}
    ceiling = 1e-11 * 10.0  # the claimed order's upper end, widened by the MSE tolerance
    linear = [float(np.median(_values(rows, a, "linear", "mse"))) for a in "xyz"]
    ours = "; ".join(f"{a.upper()} {_names(bests[a])} {stable_number(meds[a])}" for a in "xyz")
    note = (f"The linear least-squares map reaches {stable_number(max(linear), floor=1e-20)} "
            f"m² on every axis of the same data, so the gap to the earlier work is the "
            f"data's: these positions are exactly linear in the waypoints.")
    on_ours = verdict(all(v <= ceiling for v in meds.values()))
    sens = (f"Read against the claimed order alone (at most {ceiling:.0e} m², not a verdict "
            f"of this row): on the minjerk data {on_ours}")
    if flight is not None and len(flight):
        fl = {a: float(seed_matrix(flight, a, nets).median().min()) for a in "xyz"}
        lin_fl = [float(np.median(_values(flight, a, "linear", "mse"))) for a in "xyz"]
        on_flight = verdict(all(v <= ceiling for v in fl.values()))
        sens += (f"; on the flight data (gusts, sensor noise) {on_flight}, the best network "
                 "per axis: " + ", ".join(f"{a.upper()} {stable_number(v)}"
                                           for a, v in fl.items())
                 + f" m², the linear map {stable_number(min(lin_fl))} to "
                   f"{stable_number(max(lin_fl))}: the order of the earlier work")
    earlier = "; ".join(f"{w['work']} {w['metric']} {w['value']:g}" for w in EARLIER_WORK)
    return _claim(
        id="2-1", section="2, Table 1",
        claim="The activations reach errors of the order of 1e-11 to 1e-14, against 1e-3 in "
              "earlier work",
        kind="comparison", paper=f"1e-11 to 1e-14 (earlier: {earlier})",
        ours=f"best network's median test MSE, m²: {ours}",
        verdict=VERDICTS[2], second_verdict=VERDICTS[2],
        second_reading="the median alone: the same two numbers, from other data",
        rule="not determinable: the earlier work measured other data, so no pair of "
             "errors on the same data can be compared (the row has no paired numbers); a "
             "better error here is not a better method. Our own errors are read against "
             f"the claimed order in the note (at most 1e-11 m² widened by the MSE "
             f"tolerance to {ceiling:.0e} m²; below the training resolution, "
             f"{TRAINING_RESOLUTION_M2:.0e} m², errors cannot be told apart, so the lower "
             "end, 1e-14, cannot be checked)",
        evidence="chapter 2, What the linearity of the minjerk data means",
        evidence_ref="ch2-linearity", note=f"{note} {sens}.")


# --- section 4 ----------------------------------------------------------------------------------
def _below(value: float, floor: float = 1e-9) -> str:
    """A rounding-level difference as the bound chapter 1 states it ('< 1e-9 m').

    Examples
    --------
    >>> _below(5e-11)
    '< 1e-9 m'
    """
    if not value < floor:
        return f"{value:.1e} m"
    return f"< {floor:.0e} m".replace("e-0", "e-")


def _outside(ts) -> int:
    """Waypoint values outside the paper's ranges, plus one for a size that is not 500 x 201."""
    wp = ts.waypoints
    return int((ts.n_uavs != 500) + (ts.n_samples != 201)
               + np.sum(~((wp[:, 0, :2] >= 10) & (wp[:, 0, :2] <= 50)))
               + np.sum(wp[:, [0, 2], 2] != 0)
               + np.sum(~((wp[:, 2, :2] >= 200) & (wp[:, 2, :2] <= 300)))
               + np.sum(~((wp[:, 1, 2] >= 30) & (wp[:, 1, 2] <= 40))))


def _in_ranges(ts) -> bool:
    return _outside(ts) == 0


def _data_claims(swarm, authors, z_note: str) -> list:
    from ..data import minimum_jerk_trajectory

    simulator = dict(
        id="4-1", section="4", claim="The trajectories come from a UAV simulator built with "
                                     "Simulink's UAV Toolbox",
        kind="property", paper="Simulink UAV Toolbox simulator",
        ours="the study cannot see which data the paper's runs used; its minjerk generator is "
             "the authors' published pipeline (minjerkpolytraj through three waypoints)",
        verdict=VERDICTS[2],
        second_reading="the authors' published dataset: made by a simulator when its "
                       "positions differ from minjerkpolytraj through its own waypoints by "
                       "more than 1e-8 m (the number: the largest difference, m)",
        rule="not determinable without the data the paper used: only the authors' file could "
             "show what made it, and a main verdict never rests on an optional file",
        quantity="other", better="higher", threshold=1e-8,
        evidence="chapter 1, The proof against the authors' dataset",
        evidence_ref="doc:/notebooks/01_data_generation")
    if authors is not None:
        q, _ = minimum_jerk_trajectory(authors.waypoints, authors.time_points, authors.n_samples)
        gap = float(np.abs(q - authors.positions).max())
        simulator.update(
            second_verdict=property_verdict(gap > 1e-8), second_value=gap,
            authors_data=f"contradicted by the published data: the published file is "
                         f"minjerkpolytraj through three waypoints, to {_below(gap)} over "
                         f"all 500 x 201 x 3 values (the largest difference, as chapter 1 "
                         f"gives it), not a flight simulation. Caveat: the file is "
                         f"dated 30 December 2024, seven months after arXiv v1 (May 2024), and "
                         f"the authors' repository also holds a Simulink model and other "
                         f"datasets, so the paper's runs may have used other data.")
    else:
        simulator["second_verdict"] = VERDICTS[2]
    out = [_claim(**simulator)]
    ranges = dict(
        id="4-2", section="4",
        claim="500 UAVs with 201 waypoints; start x, y in [10, 50], destination x, y in "
              "[200, 300], z = 0 at both, maximum altitude in [30, 40]; split 70 / 15 / 15",
        kind="property", paper="500 x 201, the ranges above",
        ours=f"{swarm.n_uavs} x {swarm.n_samples}, every waypoint in the ranges",
        verdict=property_verdict(_in_ranges(swarm)),
        second_verdict=property_verdict(_in_ranges(swarm)),
        second_reading="none: the study's generator draws from the stated ranges",
        rule="the generated set has the stated size and every waypoint in the stated ranges "
             "(the number: the waypoint values outside them, and one for a wrong size; "
             "below 1)",
        evidence="chapter 1, The waypoints", evidence_ref="doc:/notebooks/01_data_generation",
        quantity="count", better="lower", threshold=1.0, ours_value=float(_outside(swarm)),
        second_value=float(_outside(swarm)))
    if authors is not None:
        ranges["authors_data"] = ("the published file has the same size and ranges"
                                  if _in_ranges(authors) else
                                  "the published file does not have the stated size and ranges")
    out.append(_claim(**ranges))
    out.append(_claim(
        id="4-3", section="4",
        claim="SMAPE, used with MSE, offers a better comparison in certain scenarios",
        kind="property", paper="SMAPE beside MSE", ours=z_note, verdict=VERDICTS[2],
        second_verdict=VERDICTS[2],
        second_reading="none: an opinion, with no consequence stated that could be measured",
        rule="not determinable: no measurable consequence is stated",
        evidence="chapter 2, Why SMAPE is large for z", evidence_ref="ch2-smape-z"))
    return out


# --- section 4.1 --------------------------------------------------------------------------------
def _cells(rows, authors_rows) -> tuple:
    """The 48 cells of Tables 5-7 and the six table claims."""
    cells, tables = [], []
    for axis in "xyz":
        results = {"mse": [], "smape": []}
        for act in (*STANDARD, _ASG):
            paper_mse, paper_smape = ACTIVATION_TABLES[axis][act]
            mse = _values(rows, axis, act, "mse")
            smape = _values(rows, axis, act, "smape")
            literal = _values(rows, axis, act, "smape_with_near_zero")
            vm = value_verdict(paper_mse, mse, "mse")
            vs = smape_verdict(paper_smape, smape, paper_mse, mse, literal)
            results["mse"].append(vm)
            results["smape"].append(vs)
            auth_m = auth_s = ""
            if authors_rows is not None:
                am = _values(authors_rows, axis, act, "mse")
                asv = _values(authors_rows, axis, act, "smape")
                if am.size:
                    auth_m = (f"{value_verdict(paper_mse, am, 'mse')['verdict']}: "
                              f"{stable_range(am)}")
                    s = smape_verdict(paper_smape, asv, paper_mse, am)
                    auth_s = (f"{s['verdict']}{' (accidental)' if s['accidental'] else ''}: "
                              f"{stable_range(asv, percent=True)}")
            name = NAMES[act]
            table = _TABLES[axis]
            cells.append(_claim(
                id=f"4.1-T{table[-1]}-mse-{act}", section=f"4.1, {table}", level="table cell",
                part_of=f"4.1-T{table[-1]}-mse",
                claim=f"{table}: test MSE of {name} on {axis.upper()}", kind="value",
                paper=f"{paper_mse:.3e}", ours=stable_range(mse),
                **_numbers("mse", paper_mse, mse),
                verdict=vm["verdict"], second_verdict=vm["alternative_verdict"],
                second_reading="the paper's run as one draw of ours: inside our range",
                rule=f"inside our {_SEEDS_NOTE} and our median within a factor 10",
                evidence="chapter 2, The comparison on the minjerk data",
                evidence_ref="ch2-tables", authors_data=auth_m,
                note=f"the paper's value sits at the {_ordinal(vm['percentile'])} percentile "
                     f"of ours"))
            note = (f"accidental agreement: our MSE is {vs['mse_decades']:.1f} decades from the "
                    f"paper's" if vs["accidental"] or vs["accidental_alternative"] else "")
            cells.append(_claim(
                id=f"4.1-T{table[-1]}-smape-{act}", section=f"4.1, {table}",
                level="table cell", part_of=f"4.1-T{table[-1]}-smape",
                claim=f"{table}: test SMAPE of {name} on {axis.upper()}", kind="value",
                paper=f"{paper_smape:.2f} %", ours=stable_range(smape, percent=True)
                + f"; with the near-zero terms {stable_range(literal, percent=True)}",
                **_numbers("percent", paper_smape, smape, literal),
                verdict=vs["verdict"], second_verdict=vs["alternative_verdict"],
                second_reading="the literal formula, the near-zero targets kept",
                rule=f"inside our {_SEEDS_NOTE} and our median within a factor 2, unless our "
                     f"MSE is more than {ACCIDENT_DECADES:g} decades from the paper's "
                     f"(an accidental agreement)",
                evidence="chapter 2, Why SMAPE is large for z", evidence_ref="ch2-smape-z",
                authors_data=auth_s, note=note))
        for metric, vs in results.items():
            n_main = sum(v["verdict"] == VERDICTS[0] for v in vs)
            n_alt = sum(v["alternative_verdict"] == VERDICTS[0] for v in vs)
            acc = sum(bool(v.get("accidental")) for v in vs)
            table = _TABLES[axis]
            tables.append(_claim(
                id=f"4.1-T{table[-1]}-{metric}", section=f"4.1, {table}",
                claim=f"{table}: the test {metric.upper()} of the eight activations on "
                      f"{axis.upper()}",
                kind="value", quantity="other", paper="8 values",
                ours=f"{n_main} of 8 reproduced"
                     + (f"; {acc} SMAPE agreement(s) accidental" if acc else ""),
                verdict=verdict(n_main == 8), second_verdict=verdict(n_alt == 8),
                second_reading="each cell by its second reading"
                                    f" ({n_alt} of 8 reproduced)",
                rule="reproduced when every cell of the table is (the cells are listed "
                     "below)",
                evidence="chapter 2, The comparison on the minjerk data",
                evidence_ref="ch2-tables"))
    return cells, tables


def _consistency(swarm) -> Claim:
    from ..prediction.metrics import smape_upper_bound

    ratios, worst = [], []
    for axis in "xy":
        for act in (*STANDARD, _ASG):
            mse, smape = ACTIVATION_TABLES[axis][act]
            ratios.append(smape / smape_upper_bound(mse, swarm.axis(axis)))
            # any dataset in the paper's ranges: x, y >= 10 m everywhere
            worst.append(smape / (200.0 * np.sqrt(mse) / 10.0))
    ratios, worst = np.array(ratios), np.array(worst)
    return _claim(
        id="4.1-1", section="4.1, Tables 5 and 6",
        claim="Each MSE and the SMAPE beside it describe the same test predictions (X and Y)",
        kind="property", paper="16 pairs (MSE, SMAPE)",
        ours=f"all {len(ratios)} SMAPEs exceed the largest their MSE allows on these "
             f"positions, by {ratios.min():.1f}x to {ratios.max():.1e}x",
        verdict=property_verdict(bool((ratios < 1).all())),
        second_verdict=property_verdict(bool((worst < 1).all())),
        second_reading=f"the bound for any dataset in the paper's ranges (x, y >= 10 m): "
                            f"{int((worst >= 1).sum())} of 16 still break it",
        rule="SMAPE below 200 % sqrt(MSE) sqrt(mean(1/y²)) for every pair (the number: the "
             "largest ratio of a SMAPE to its bound; below 1)",
        quantity="other", better="lower", threshold=1.0, ours_value=float(ratios.max()),
        second_value=float(worst.max()),
        evidence="chapter 2, The paper's MSE and SMAPE do not fit together",
        evidence_ref="ch2-bound")


def _per_axis_claims(rows) -> list:
    out = []
    said = {"x": (("relu", "elliott"), "demonstrate the best performance", "substantially "
                  "surpasses both"),
            "y": (("swish", "elliott"), "exhibit very good performance", "outperforms them"),
            "z": (("swish", "maxout"), "stand out with superior performance",
                  "slightly surpasses these")}
    for i, (axis, (pair, best_words, asg_words)) in enumerate(said.items()):
        ours_best = _best(rows, axis, STANDARD, k=len(pair))
        mat = seed_matrix(rows, axis, STANDARD)
        paper = pd.Series({a: ACTIVATION_TABLES[axis][a][0] for a in STANDARD})
        rho = spearman_interval(mat, paper, clip=TRAINING_RESOLUTION_M2)
        tied = " (tied below the training resolution)" if len(ours_best) > len(pair) else ""
        rid = f"4.1-{2 + 2 * i}"
        out += _ranking(
            rid, claim=f"{axis.upper()}: among the standard activations, {_names(pair)} "
                       f"{best_words}",
            paper_best=pair, paper_values=paper, ours=mat.median(), n_seeds=len(mat),
            quantity="mse", item_words=f"median test MSE on {axis.upper()}, m²",
            ours_text=f"our best by median: {_names(ours_best)}{tied}",
            verdict=ranking_verdict(ours_best, pair), rho=rho,
            second_reading=f"Spearman's rho of the seven standard activations' ranking "
                           f"with the paper's: {rho['rho']:+.2f} [{rho['low']:+.2f}, "
                           f"{rho['high']:+.2f}] (95 % bootstrap interval)",
            rule="our two best standard activations by median test MSE are the paper's two "
                 "(MSEs below the training resolution tie; the paper's two must then be among "
                 "them)",
            evidence="chapter 2, The ranking, ours against the paper's",
            evidence_ref="ch2-ranking")
        comps = [comparison_verdict(_values(rows, axis, _ASG, "mse"),
                                    _values(rows, axis, a, "mse")) for a in pair]
        asg = float(np.median(_values(rows, axis, _ASG, "mse")))
        theirs = [float(np.median(_values(rows, axis, a, "mse"))) for a in pair]
        cid = f"4.1-{3 + 2 * i}"
        base = dict(section="4.1", kind="comparison", second_reading="the median alone",
                    evidence="chapter 2, The comparison on the minjerk data",
                    evidence_ref="ch2-tables")
        out.append(_claim(
            id=cid, claim=f"{axis.upper()}: AdaptoSwelliGauss {asg_words}",
            paper=", ".join(
                f"{ACTIVATION_TABLES[axis][_ASG][0]:.3e} against {NAMES[a]}'s "
                f"{ACTIVATION_TABLES[axis][a][0]:.3e}" for a in pair),
            ours="median MSE " + "; ".join(f"{_versus(asg, t, NAMES[a])}, lower in "
                                           f"{c['share_better']:.0%} of seeds"
                                           for a, t, c in zip(pair, theirs, comps)),
            verdict=verdict(all(c["verdict"] == VERDICTS[0] for c in comps)),
            second_verdict=verdict(all(c["alternative_verdict"] == VERDICTS[0]
                                            for c in comps)),
            rule=f"AdaptoSwelliGauss's test MSE lower than each of {_names(pair)}'s in the "
                 f"median and in 80 % of the paired seeds: reproduced when every part is",
            **base))
        out += [_versus_part(cid, axis, a, c, base) for a, c in zip(pair, comps)]
    return out


def _mean_ranks(rows, activations) -> pd.DataFrame:
    # MSEs below the training resolution tie at it before they are ranked
    ranks = [seed_matrix(rows, a, activations).clip(lower=TRAINING_RESOLUTION_M2).rank(axis=1)
             for a in "xyz"]
    seeds = sorted(set.intersection(*(set(r.index) for r in ranks)))
    return sum(r.loc[seeds] for r in ranks) / 3.0


def _across_claims(rows, sensitivity: Optional[pd.DataFrame]) -> list:
    three = ("relu", "swish", "elliott")
    mean = _mean_ranks(rows, STANDARD)
    ours_best = best_of(mean.median(), 3, measure="count")
    paper_rank = pd.Series({a: np.mean([pd.Series({b: ACTIVATION_TABLES[ax][b][0]
                                                   for b in STANDARD}).rank()[a]
                                        for ax in "xyz"]) for a in STANDARD})
    rho = spearman_interval(mean, paper_rank)
    out = _ranking(
        "4.1-8", claim="Across all three coordinates, among the standard activations, ReLU, "
                       "Swish and Elliott give the best results",
        paper_best=three, paper_values=paper_rank, ours=mean.median(), n_seeds=len(mean),
        quantity="rank", item_words="rank among the seven averaged over X, Y and Z (median "
                                    "over the seeds; the paper's: its tables' ranks)",
        ours_text=f"our best three by mean rank over the axes: {_names(ours_best)}",
        verdict=ranking_verdict(ours_best, three), rho=rho,
        second_reading=f"Spearman's rho of the mean ranks with the paper's: "
                       f"{rho['rho']:+.2f} [{rho['low']:+.2f}, {rho['high']:+.2f}]",
        rule="our three best standard activations by the median over seeds of their rank "
             "averaged over X, Y and Z are the paper's three",
        evidence="chapter 2, The ranking, ours against the paper's", evidence_ref="ch2-ranking")
    comps, lowest, pairs = [], 0, []
    for axis in "xyz":
        others = [a for a in STANDARD]
        comps += [comparison_verdict(_values(rows, axis, _ASG, "mse"),
                                     _values(rows, axis, a, "mse")) for a in others]
        pairs += [(axis, a) for a in others]
        lowest += int(_best(rows, axis, (*STANDARD, _ASG))[0] == _ASG)
    n_main = sum(c["verdict"] == VERDICTS[0] for c in comps)
    n_alt = sum(c["alternative_verdict"] == VERDICTS[0] for c in comps)
    ranks = [int(seed_matrix(rows, a, (*STANDARD, _ASG)).median().clip(lower=TRAINING_RESOLUTION_M2)
                 .rank(method="max")[_ASG]) for a in "xyz"]
    note = ""
    if sensitivity is not None and len(sensitivity):
        held = []
        for setting, sub in sensitivity.groupby("setting", sort=False):
            for axis in sorted(set(sub["axis"])):
                m = seed_matrix(sub, axis, (*STANDARD, _ASG)).median()
                held.append(int(m.clip(lower=TRAINING_RESOLUTION_M2).rank(method="max")[_ASG]))
        where = (f"{min(held)} of 8 in every setting" if min(held) == max(held)
                 else f"{min(held)} to {max(held)} of 8")
        note = (f"In the sensitivity grid (other hidden sizes, inputs, scaling, "
                f"initialisation and epochs), AdaptoSwelliGauss ranks {where}.")
    base = dict(section="4.1 (and abstract, 1, 5)", kind="comparison",
                evidence="chapter 2, The ranking, ours against the paper's",
                evidence_ref="ch2-ranking")
    out.append(_claim(
        id="4.1-9",
        claim="AdaptoSwelliGauss consistently gives substantially better accuracy than all "
              "the other activations, on every axis",
        paper="lowest MSE of the eight on X, Y and Z",
        ours=f"lowest on {lowest} of 3 axes; its rank by median: "
             + ", ".join(f"{a.upper()} {r} of 8" for a, r in zip("xyz", ranks))
             + f"; it beats {n_main} of the 21 (axis, activation) pairs",
        verdict=verdict(n_main == len(comps)), second_verdict=verdict(n_alt == len(comps)),
        second_reading=f"the median alone ({n_alt} of 21)",
        rule="AdaptoSwelliGauss's test MSE lower than every other activation's on every axis, "
             "in the median and in 80 % of the paired seeds: reproduced when every one of its "
             "21 parts is",
        note=note, **base))
    out += [_versus_part("4.1-9", axis, a, c, {**base, "second_reading": "the median alone"},
                         suffix=f"{axis}-{a}") for (axis, a), c in zip(pairs, comps)]
    return out


def prediction_claims(record: pd.DataFrame, swarm, *, ablations: Optional[pd.DataFrame] = None,
                      authors=None, net_input_medians: Optional[pd.Series] = None) -> list:
    """Every claim of sections 2, 3.2, 4 and 4.1, with its verdicts, and the 48 table cells.

    Parameters
    ----------
    record : pandas.DataFrame
        Chapter 2's record (``data/results/activation_comparison.csv``).
    swarm : uavstudy.data.TrajectorySet
        The study's dataset (the positions the SMAPE bound is computed on).
    ablations : pandas.DataFrame, optional
        Chapter 3's record (``data/results/adaptoswelligauss_ablations.csv``).
    authors : uavstudy.data.TrajectorySet, optional
        The authors' published dataset, for the ``authors_data`` column only.
    net_input_medians : pandas.Series, optional
        :func:`uavstudy.prediction.net_input_medians`.

    Returns
    -------
    list of Claim
        In the order of the paper's sections; the cells (``level='table cell'``) last.
    """
    rows = test_rows(record)
    if rows.empty:
        raise InputError("the record has no test rows of the minjerk dataset")
    flight = test_rows(record, "flight")
    authors_rows = test_rows(record, "authors") if authors is not None else None
    if authors_rows is not None and authors_rows.empty:
        authors_rows = None
    sens = None
    if "setting" in record.columns:
        s = record[(record["dataset"] == "minjerk") & (record["split"] == "test")]
        sens = s if s["setting"].nunique() > 1 else None
    noise = sweeps = None
    parts_note = "chapter 3's record is absent"
    if ablations is not None and len(ablations):
        noise = ablations[ablations["experiment"] == "noise"]
        sweeps = ablations[ablations["experiment"] == "sweeps"]
        parts = ablations[(ablations["experiment"] == "parts") & (ablations["split"] == "test")]
        if len(parts):
            beat = sum(bool(seed_matrix(parts, a, ("swish", "elliott", _ASG)).median()
                            .drop(_ASG).max() < seed_matrix(parts, a, (_ASG,)).median()[_ASG])
                       for a in "xyz")
            parts_note = (f"each part alone (swish, Elliott) beats the whole function on "
                          f"{beat} of 3 axes (chapter 3)")
    z = rows[(rows["axis"] == "z") & (rows["activation"] == "tanh")]
    z_note = (f"for tanh on z, SMAPE is {stable_range(z['smape_with_near_zero'], percent=True)} "
              f"with the targets below 1e-9 m and {stable_range(z['smape'], percent=True)} "
              f"without them, for errors of micrometres")
    claims = [_table1(rows, flight)]
    claims += _shape_claims(noise, parts_note)
    claims.append(_alpha_claim(net_input_medians))
    claims += _data_claims(swarm, authors, z_note)
    cells, tables = _cells(rows, authors_rows)
    claims.append(_consistency(swarm))
    claims += _per_axis_claims(rows)
    claims += _across_claims(rows, sens)
    claims += _hyperparameter_claims(sweeps, net_input_medians)
    claims += tables
    return claims + cells


# --- the sensitivity of the comparison to the decisions the paper leaves open -----------------
#: The conclusions the sensitivity grid tests, in the words the chapters use.
CONCLUSIONS = {
    "not_best": "AdaptoSwelliGauss is not the best of the eight",
    "last": "AdaptoSwelliGauss is the last of the eight",
    "far_from_paper": "AdaptoSwelliGauss's median MSE is more than 100 times the paper's",
    "linear_best": "no network beats the linear map",
    "rho_not_positive": "our ranking does not follow the paper's (rho's interval reaches 0)",
}


def sensitivity_summary(record: pd.DataFrame, dataset: str = "minjerk",
                        n_boot: int = 2000) -> pd.DataFrame:
    """Which conclusions survive each setting of the decisions the paper leaves open.

    Parameters
    ----------
    record : pandas.DataFrame
        Chapter 2's record with a ``setting`` column (``'default'`` the study's
        defaults, other values the sensitivity grid's settings).
    dataset : str
    n_boot : int
        Bootstrap resamples of rho's interval.

    Returns
    -------
    pandas.DataFrame
        One row per (setting, axis) of the sensitivity grid: ``asg_rank`` (of
        8, by median, ties below the training resolution counted against it),
        ``best`` (our best by median, ties listed), ``rho``, ``rho_low``,
        ``rho_high`` (Spearman's rho of our eight medians with the paper's
        ranking and its 95 % bootstrap interval over seeds), ``n_seeds``, and
        one boolean column per :data:`CONCLUSIONS` key.
    """
    if "setting" not in record.columns:
        raise InputError("the record has no setting column; chapter 2 writes one")
    rows = record[(record["dataset"] == dataset) & (record["split"] == "test")]
    settings = [s for s in dict.fromkeys(rows["setting"]) if s != "default"]
    if not settings:
        raise InputError("the record holds no sensitivity setting")
    axes = sorted(set(rows.loc[rows["setting"].isin(settings), "axis"]))
    nets = (*STANDARD, _ASG)
    out = []
    for setting in ["default", *settings]:
        sub = rows[rows["setting"] == setting]
        for axis in axes:
            mat = seed_matrix(sub, axis, nets)
            if mat.empty:
                continue
            med = mat.median().clip(lower=TRAINING_RESOLUTION_M2)
            paper = pd.Series({a: ACTIVATION_TABLES[axis][a][0] for a in nets})
            rho = spearman_interval(mat, paper, n_boot=n_boot, clip=TRAINING_RESOLUTION_M2)
            lin = _values(sub, axis, "linear", "mse")
            lin_med = max(float(np.median(lin)), TRAINING_RESOLUTION_M2) if lin.size else np.nan
            rank = int(med.rank(method="max")[_ASG])
            out.append({
                "setting": setting, "axis": axis, "asg_rank": rank,
                "best": _names(best_of(mat.median(), 1)), "rho": rho["rho"],
                "rho_low": rho["low"], "rho_high": rho["high"], "n_seeds": len(mat),
                "not_best": rank > 1, "last": rank == len(nets),
                "far_from_paper": bool(med[_ASG] > 100 * paper[_ASG]),
                "linear_best": bool(np.isfinite(lin_med) and (med >= lin_med).all()),
                "rho_not_positive": bool(rho["low"] <= 0)})
    return pd.DataFrame(out).set_index(["setting", "axis"])
