"""The claims of the paper's sections 3.2 and 4.1 (AdaptoSwelliGauss), each with its verdict.

Chapter 3's record (``adaptoswelligauss_ablations.csv``) and the shape of the
function (:mod:`uavstudy.prediction.shape`), read by the rules of
:mod:`uavstudy.reproduction.policy`; :func:`~uavstudy.reproduction.prediction_claims`
gathers them with chapter 2's.
"""
from __future__ import annotations

from typing import Optional

import numpy as np
import pandas as pd

from ..paper import ACTIVATION_HYPERPARAMETERS
from ._claims import _ASG, _claim, _names
from .._stats import observed_range
from .policy import VERDICTS, comparison_verdict, property_verdict, verdict
from .table import Claim, comparison_numbers

__all__: list = []


# --- section 3.2, AdaptoSwelliGauss ---------------------------------------------------------
def _shape_claims(noise: Optional[pd.DataFrame], parts_note: str) -> list:
    from ..prediction.shape import branch_jump, shape_properties

    alpha = ACTIVATION_HYPERPARAMETERS["alpha"]
    p = shape_properties(_ASG)
    c = shape_properties("adaptoswelligauss_beta014")
    j = branch_jump(_ASG, alpha)
    jc = branch_jump("adaptoswelligauss_beta014", alpha)
    # the one number each property's test reads, for the formula and the coded variant
    low = [min(q["min"], q["far_minus"][1]) for q in (p, c)]
    jumps = [max(abs(q["jump"]), abs(q["slope_jump"])) for q in (j, jc)]
    turns = [_rise_and_fall(a) for a in (_ASG, "adaptoswelligauss_beta014")]
    coded = "the authors' sigma(0.14 x) in swish (the elementwise one of their coded variants)"
    out = [
        _claim(id="3.2-1", section="3.2", claim="AdaptoSwelliGauss is unbounded above",
               kind="property", paper="unbounded above",
               ours=f"at most {p['max']:.3f} (at x = {p['argmax']:.2f}); f(1e6) = "
                    f"{p['far_plus'][1] + 0.0:g}",
               verdict=property_verdict(p["far_plus"][1] > 1e3),
               second_verdict=property_verdict(c["far_plus"][1] > 1e3),
               second_reading=coded,
               rule="unbounded above when f(1e6) > 1e3; the Elliott branch times a Gaussian "
                    "tends to 0 (the number: f(1e6))",
               evidence="chapter 3, Unbounded above, bounded below", evidence_ref="ch3-bounds",
               quantity="other", better="higher", threshold=1e3,
               ours_value=float(p["far_plus"][1]) + 0.0,
               second_value=float(c["far_plus"][1]) + 0.0),
        _claim(id="3.2-2", section="3.2", claim="AdaptoSwelliGauss is bounded below",
               kind="property", paper="bounded below",
               ours=f"smallest value {p['min']:.3f} (swish's minimum, at x = {p['argmin']:.2f})",
               verdict=property_verdict(low[0] > -1e3),
               second_verdict=property_verdict(low[1] > -1e3),
               second_reading=coded,
               rule="bounded below when the smallest value on [-20, 20] and f(-1e6) are both "
                    "above -1e3 (the number: the smaller of the two)",
               evidence="chapter 3, Unbounded above, bounded below", evidence_ref="ch3-bounds",
               quantity="other", better="higher", threshold=-1e3, ours_value=low[0],
               second_value=low[1]),
        _claim(id="3.2-3", section="3.2",
               claim="AdaptoSwelliGauss is smooth, facilitating differentiability",
               kind="property", paper="smooth",
               ours=f"jumps by {j['jump']:+.4f} at alpha = {alpha:g}, its slope by "
                    f"{j['slope_jump']:+.3f}",
               verdict=property_verdict(jumps[0] < 1e-12),
               second_verdict=property_verdict(jumps[1] < 1e-12),
               second_reading=coded,
               rule="smooth when neither the value nor the slope jumps where the branches meet "
                    "(the number: the larger of the two jumps, in absolute value; below 1e-12)",
               evidence="chapter 3, Smooth, facilitating differentiability",
               evidence_ref="ch3-smooth", quantity="other", better="lower", threshold=1e-12,
               ours_value=jumps[0], second_value=jumps[1]),
        _claim(id="3.2-4", section="3.2", claim="AdaptoSwelliGauss is non-monotonic",
               kind="property", paper="non-monotonic",
               ours="falls to swish's minimum, rises to alpha, drops at the jump, peaks near "
                    f"x = {p['argmax']:.2f}, decays to 0",
               verdict=property_verdict(turns[0] > 1e-12),
               second_verdict=property_verdict(turns[1] > 1e-12),
               second_reading=coded,
               rule="non-monotonic when the function both rises and falls on [-20, 20] (the "
                    "number: the smaller of its largest rise and its largest fall between "
                    "neighbouring points of the grid; above 1e-12)",
               evidence="chapter 3, Non-monotonic", evidence_ref="ch3-monotonic",
               quantity="other", better="higher", threshold=1e-12, ours_value=turns[0],
               second_value=turns[1]),
    ]
    out.append(_noise_claim(noise))
    out.append(_claim(
        id="3.2-6", section="3.2",
        claim="Swish captures smooth transitions and maintains continuity; Elliott captures "
              "abrupt changes of direction, altitude or velocity",
        kind="property", paper="the parts' roles", ours=parts_note,
        verdict=VERDICTS[2], second_verdict=VERDICTS[2],
        second_reading="none: no consequence is stated that could be measured",
        rule="not determinable: the paper states no measurable consequence, and the minjerk "
             "trajectories have no abrupt changes (they are polynomials)",
        evidence="chapter 3, Its parts", evidence_ref="ch3-parts"))
    return out


def _rise_and_fall(activation: str) -> float:
    """The smaller of the largest rise and the largest fall of ``activation`` on
    :func:`~uavstudy.prediction.shape_properties`' grid: above 1e-12 where it both rises and
    falls."""
    from ..prediction import get_activation

    x = np.linspace(-20.0, 20.0, 200_001)
    step = np.diff(np.asarray(get_activation(activation)(x), dtype=float))
    return float(min(step.max(), -step.min()))


def _noise_claim(noise: Optional[pd.DataFrame]) -> Claim:
    base = dict(id="3.2-5", section="3.2 (and 1)",
                claim="The scaled and shifted Gaussian makes AdaptoSwelliGauss robust against "
                      "noisy data (mitigates the impact of noisy data points)",
                kind="comparison", paper="mitigates noise (no experiment reported)",
                second_reading="the median alone",
                rule="Elliott x Gaussian against Elliott alone, on the same noisy targets and "
                     "seeds: the increase of the clean-target test MSE over the same seed's "
                     "noise-free run must be smaller with the Gaussian, in the median and in "
                     "80 % of the (noise level, seed) pairs (the numbers: the paired "
                     "difference of the increases, m², with the Gaussian minus without)",
                evidence="chapter 3, Mitigating the impact of noisy data points",
                evidence_ref="ch3-noise")
    if noise is None or not len(noise):
        return _claim(**base, ours="chapter 3's record is absent", verdict=VERDICTS[2],
                      second_verdict=VERDICTS[2])
    clean = noise[(noise["split"] == "test_clean")]
    piv = clean.pivot_table(index=["noise", "seed"], columns="activation", values="mse",
                            aggfunc="first")
    if not {"elliott", "elliott_gauss"} <= set(piv.columns) or 0.0 not in piv.index.levels[0]:
        return _claim(**base, ours="the record lacks Elliott, Elliott x Gaussian or the "
                                   "noise-free run", verdict=VERDICTS[2],
                      second_verdict=VERDICTS[2])
    quiet = piv.xs(0.0, level="noise")
    noisy = piv[piv.index.get_level_values("noise") > 0]
    seeds = noisy.index.get_level_values("seed")
    inc = {a: noisy[a].to_numpy() - quiet.loc[seeds, a].to_numpy()
           for a in ("elliott", "elliott_gauss")}
    main = comparison_verdict(inc["elliott_gauss"], inc["elliott"])
    alt = comparison_verdict(noisy["elliott_gauss"].to_numpy(), noisy["elliott"].to_numpy())
    levels = sorted(set(noisy.index.get_level_values("noise")))
    per_level = []
    for lv in levels:
        sub = noisy.xs(lv, level="noise")
        q = quiet.loc[sub.index]
        e, g = sub["elliott"] - q["elliott"], sub["elliott_gauss"] - q["elliott_gauss"]
        per_level.append(f"sigma {lv:g} m: {int((g < e).sum())} of {len(sub)} seeds")
    note = ""
    if _ASG in piv.columns:
        others = [a for a in piv.columns if a not in (_ASG, "linear")]
        best = sum(bool(noisy.xs(lv, level="noise").median()[_ASG]
                        < noisy.xs(lv, level="noise").median()[others].min()) for lv in levels)
        note = (f"AdaptoSwelliGauss itself learns less noise than "
                f"{_names(o for o in others)} at {best} of {len(levels)} noise levels "
                f"(median clean-target test MSE).")
        if "linear" in piv.columns:
            lin = sum(bool(noisy.xs(lv, level="noise").median().idxmin() == "linear")
                      for lv in levels)
            note += f" The linear map learns the least at {lin} of {len(levels)}."
    return _claim(**base, ours=f"the Gaussian lowers the increase in {main['share_better']:.0%} "
                               f"of {main['n']} pairs ({'; '.join(per_level)})",
                  verdict=main["verdict"], second_verdict=main["alternative_verdict"],
                  **comparison_numbers(main, alt),
                  sensitivity_verdict=alt["verdict"],
                  sensitivity_reading=f"the clean-target test MSE itself, not its increase "
                                      f"over the noise-free run: lower with the Gaussian in "
                                      f"{alt['share_better']:.0%} of the pairs",
                  note=note)


def _alpha_claim(medians: Optional[pd.Series]) -> Claim:
    base = dict(id="3.2-7", section="3.2",
                claim="AdaptoSwelliGauss adapts: alpha is adjusted during training",
                kind="property", paper="alpha adjusted during training; 0.14 reported",
                second_reading="the authors' code: the switch is the median of the "
                                    "net-input matrix, which moves with the weights",
                rule="not determinable: the paper gives no rule that adjusts alpha and reports "
                     "one fixed value (the second reading's number: how far the switch moves "
                     "over the seeds, max minus min; above 1e-6)",
                evidence="chapter 3, The authors' coded variants", evidence_ref="ch3-coded",
                verdict=VERDICTS[2])
    if medians is None or not len(medians):
        return _claim(**base, ours="no trained networks measured",
                      second_verdict=VERDICTS[2])
    moves = float(medians.max() - medians.min())
    return _claim(**base, ours=f"the median of the trained networks' net inputs, where the "
                               f"authors' code switches, is {medians.min():+.2f} to "
                               f"{medians.max():+.2f} over the seeds",
                  second_verdict=property_verdict(moves > 1e-6), quantity="other",
                  better="higher", threshold=1e-6, second_value=moves,
                  n_seeds=len(medians))


def _hyperparameter_claims(sweeps: Optional[pd.DataFrame],
                           medians: Optional[pd.Series]) -> list:
    paper = dict(ACTIVATION_HYPERPARAMETERS)
    out = []
    base = dict(id="4.1-10", section="4.1",
                claim="The hyperparameters beta, alpha, scale and shift, 0.5, 0.14, 0.5 and 0.25, "
                      "work best",
                kind="comparison", paper="0.5, 0.14, 0.5, 0.25",
                second_reading="the median alone",
                rule="each of the paper's values gives a lower test MSE than every other value "
                     "of its one-at-a-time sweep (axis X), in the median and in 80 % of the "
                     "paired seeds",
                evidence="chapter 3, Its hyperparameters", evidence_ref="ch3-hyperparameters")
    if sweeps is None or not len(sweeps):
        out.append(_claim(**base, ours="chapter 3's record is absent", verdict=VERDICTS[2],
                          second_verdict=VERDICTS[2]))
    else:
        test = sweeps[sweeps["split"] == "test"]
        main = alt = True
        words, parts = [], []
        for p, v0 in paper.items():
            sub = test[test["parameter"] == p]
            if sub.empty:
                continue
            piv = sub.pivot_table(index="seed", columns="value", values="mse", aggfunc="first")
            at = [c for c in piv.columns if np.isclose(c, v0)]
            if not at:
                continue
            col = piv[at[0]]
            med = piv.median()
            rank = int((med < med[at[0]]).sum()) + 1
            best = float(med.idxmin())
            words.append(f"{p}: {v0:g} ranks {rank} of {len(med)}"
                         + ("" if rank == 1 else f" ({best:g} is "
                            f"{med[at[0]] / med.min():.2g} times lower)"))
            for c in piv.columns:
                if c == at[0]:
                    continue
                r = comparison_verdict(col.to_numpy(), piv[c].to_numpy())
                main &= r["verdict"] == VERDICTS[0]
                alt &= r["alternative_verdict"] == VERDICTS[0]
                parts.append(_claim(
                    **{**base, "id": f"4.1-10/{p}-{c:g}",
                       "claim": f"{p} = {v0:g} gives a lower test MSE than {p} = {c:g} (X)",
                       "rule": f"the paired difference of the test MSEs, {p} = {v0:g} minus "
                               f"{p} = {c:g}, m², below 0 in the median and in 80 % of the "
                               f"seeds", "paper": f"{p} = {v0:g} works best"},
                    level="part", part_of="4.1-10",
                    ours=f"lower in {r['share_better']:.0%} of {r['n']} seeds",
                    verdict=r["verdict"], second_verdict=r["alternative_verdict"],
                    **comparison_numbers(r)))
        base["rule"] += ": reproduced when every part is"
        out.append(_claim(**base, ours="; ".join(words), verdict=verdict(main),
                          second_verdict=verdict(alt)))
        out += parts
    base = dict(id="4.1-11", section="4.1",
                claim="These values are the median of the input to the activation functions",
                kind="property", paper="0.5, 0.14, 0.5, 0.25 are the median of the input",
                second_reading="alpha alone is that median (the authors' code switches at "
                               "the median of the net inputs; the number: 1 when alpha lies "
                               "outside the range, 0 inside)",
                rule="each value within the 5-95 % range over seeds of the median hidden net "
                     "input of the trained networks (the formula, axis X) (the number: how "
                     "many of the four lie outside it; below 1)",
                evidence="chapter 3, The median of the input", evidence_ref="ch3-median",
                quantity="count", better="lower", threshold=1.0,
                note="three different numbers cannot all be one median, whatever the range")
    if medians is None or not len(medians):
        out.append(_claim(**base, ours="no trained networks measured", verdict=VERDICTS[2],
                          second_verdict=VERDICTS[2]))
    else:
        _, lo, hi = observed_range(medians)

        def inside(v):
            return lo <= v <= hi

        outside = sum(not inside(v) for v in paper.values())
        out.append(_claim(**base, ours=f"the median net input is {lo:+.2f} to {hi:+.2f} over "
                                       f"{len(medians)} seeds",
                          verdict=property_verdict(outside == 0),
                          second_verdict=property_verdict(inside(paper["alpha"])),
                          ours_value=float(outside),
                          second_value=float(not inside(paper["alpha"])),
                          ours_low=float(lo), ours_high=float(hi), n_seeds=len(medians)))
    return out
