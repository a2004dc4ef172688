"""The records chapters 2-4 and 8 write, and the notebooks' shape: what readers and chapter 8 read.

These read the committed files: ``data/results/*.csv``, ``findings.json`` and the three
notebooks. The verdict table must hold every claim the referee asked for, each with its
rule, both verdicts and a link that resolves; the records must keep what chapter 8 reads.
"""
import json
import re
from pathlib import Path

import nbformat
import pandas as pd
import pytest

from uavstudy.reproduction import LEVELS, VERDICT_COLUMNS, VERDICTS, verdict_counts

ROOT = Path(__file__).resolve().parents[1]
RESULTS = ROOT / "data" / "results"
AUTHORS = ROOT.parent / "shared" / "data" / "authors" / "Data_generate_30_12_24.mat"
CHAPTERS = ("02_activation_comparison", "03_adaptoswelligauss_ablations",
            "08_reproduction_summary")


@pytest.fixture(scope="module")
def verdicts():
    return pd.read_csv(RESULTS / "verdicts.csv", keep_default_na=False)


def _notebook(name):
    return nbformat.read(ROOT / "notebooks" / f"{name}.ipynb", as_version=4)


def _labels():
    """Every MyST label ``(name)=`` of the book's notebooks."""
    found = set()
    for path in (ROOT / "notebooks").glob("*.ipynb"):
        nb = nbformat.read(path, as_version=4)
        for cell in nb.cells:
            if cell.cell_type == "markdown":
                found |= set(re.findall(r"^\(([\w-]+)\)=", cell.source, flags=re.M))
    return found


def test_the_verdict_table_has_its_columns_and_every_row_its_rule(verdicts):
    assert tuple(verdicts.columns) == VERDICT_COLUMNS
    assert verdicts["id"].is_unique
    assert set(verdicts["verdict"]) <= set(VERDICTS)
    assert set(verdicts["second_verdict"]) <= set(VERDICTS)
    assert set(verdicts["sensitivity_verdict"]) <= set(VERDICTS) | {""}
    assert ((verdicts["sensitivity_verdict"] == "")
            == (verdicts["sensitivity_reading"] == "")).all()
    assert set(verdicts["level"]) == set(LEVELS)
    for column in ("claim", "paper", "ours", "rule", "evidence", "evidence_ref",
                   "second_reading", "contribution"):
        assert (verdicts[column].str.len() > 0).all(), column
    assert not verdicts.apply(lambda r: r.str.contains(r"\.\.\.$").any(), axis=1).any()


def test_every_claim_the_referee_named_is_in_the_table(verdicts):
    claims = verdicts[verdicts["level"] == "claim"].set_index("id")["claim"]
    wanted = {
        "2-1": "1e-11 to 1e-14",            # Table 1 against earlier work
        "3.2-5": "noisy data",               # mitigates noisy data
        "4.1-8": "ReLU, Swish and Elliott",  # best among the standard
        "4.1-11": "median of the input",     # alpha etc. are the median of the input
        "4.2-1": "262",                      # the collision count
        "4.2-15": "cascade",                 # the explanation of Table 9
        "1-3": "take-off",                   # ICDAB reduces the take-off time
        "4-1": "Simulink",                   # the data's origin
    }
    for cid, words in wanted.items():
        assert words in claims[cid], cid
    # the per-axis sentences of section 4.1, and the three tables, both metrics
    assert {"4.1-2", "4.1-3", "4.1-4", "4.1-5", "4.1-6", "4.1-7"} <= set(claims.index)
    for t in "567":
        assert {f"4.1-T{t}-mse", f"4.1-T{t}-smape"} <= set(claims.index)
    cells = verdicts[verdicts["level"] == "table cell"]
    assert len(cells) == 48 + 24  # Tables 5-7 (8 x 3 x 2) and Table 9 (8 x 3)


def test_the_262_verdict_uses_the_texts_rule_and_the_authors_file_only_aside(verdicts):
    row = verdicts.set_index("id").loc["4.2-1"]
    assert "pairs at 2R" in row["rule"] and row["ours"].endswith("over 20 swarms")
    assert row["verdict"] == "not reproduced"          # about 1,400 pairs, not 262
    assert row["second_verdict"] == "not reproduced"  # the authors' rule on our data
    assert "the authors' script's rule" in row["second_reading"]
    if AUTHORS.is_file():
        assert "(reproduced)" in row["authors_data"]       # 252 on their file: -3.8 %


def test_an_accidental_smape_agreement_is_not_a_reproduction(verdicts):
    cells = verdicts[verdicts["id"].str.contains("-smape-")]
    accidental = cells[cells["note"].str.startswith("accidental")]
    assert len(accidental) >= 1
    assert (accidental["verdict"] == "not reproduced").all()
    asg_y = verdicts.set_index("id").loc["4.1-T6-smape-adaptoswelligauss"]
    assert asg_y["verdict"] == "not reproduced" and "decades" in asg_y["note"]


def test_every_evidence_link_resolves(verdicts):
    labels = _labels()
    for ref in set(verdicts["evidence_ref"]):
        if ref.startswith("doc:"):
            assert (ROOT / f"{ref[4:].lstrip('/')}.ipynb").is_file(), ref
        else:
            assert ref in labels, ref


def test_the_findings_agree_with_the_verdict_table(verdicts):
    findings = json.loads((RESULTS / "findings.json").read_text())
    assert findings["verdict_counts"] == verdict_counts(verdicts).to_dict()
    assert 5 <= len(findings["headlines"]) <= 8
    claims = verdicts[verdicts["level"] == "claim"]
    n = int((claims["by_construction"].astype(str) == "False").sum())
    assert findings["headlines"][0].startswith(f"Of the paper's {n} claims")
    assert findings["table_cells"] == verdict_counts(verdicts, level="table cell").to_dict()


def test_the_takeoff_headline_says_what_the_record_says(verdicts):
    # triangle padding against the flyable one, the standard batching and DSatur
    seeds = pd.read_csv(RESULTS / "icdab_seeds.csv")
    headline = [h for h in json.loads((RESULTS / "findings.json").read_text())["headlines"]
                if h.startswith("Take-off time")][0]
    t = {s: seeds[f"takeoff/{s}/takeoff_makespan_s"] for s in
         ("icdab", "icdab_smooth", "standard", "dsatur", "greedy_all", "icdab_dsatur")}
    flyable = float((t["icdab_smooth"] < t["standard"]).mean())
    triangle = float((t["icdab"] < t["standard"]).mean())
    assert f"shorter on {triangle:.0%} of the {len(seeds)} swarms" in headline
    assert f"shorter on {flyable:.0%}" in headline and "triangle" in headline
    fastest = min(t, key=lambda s: t[s].median())
    assert fastest == "dsatur" and "DSatur" in headline and "shortest" in headline
    row = verdicts.set_index("id").loc["1-3"]
    assert row["verdict"] == "not reproduced" and row["sensitivity_verdict"] == (
        "reproduced" if flyable >= 0.8 and t["icdab_smooth"].median()
        < t["standard"].median() else "not reproduced")


def test_the_pads_left_out_control_is_recorded_for_table_9(verdicts):
    seeds = pd.read_csv(RESULTS / "icdab_seeds.csv")
    distances = (0.5, 0.7, 1.9, 2.1, 2.3, 2.5, 2.7, 2.9)
    left = [seeds[f"t9_airborne/{d:g}/pairs_after_avoidance/samples"].median()
            for d in distances]
    assert left[-1] < left[0]  # with the pads left out, the pairs left fall
    by_id = verdicts.set_index("id")
    for cid in ("4.2-11", "4.2-13", "4.2-15"):
        assert "pads left out" in by_id.loc[cid, "sensitivity_reading"], cid


def test_chapter_2s_record_keeps_every_dataset_and_setting():
    record = pd.read_csv(RESULTS / "activation_comparison.csv")
    datasets = {"minjerk", "flight"} | ({"authors"} if AUTHORS.is_file() else set())
    assert datasets <= set(record["dataset"])
    assert record.columns[1] == "setting" and "default" in set(record["setting"])
    assert record["setting"].nunique() >= 6  # the default and five changed decisions
    for column in ("smape_with_near_zero", "smape_left_out", "stop_reason", "epochs"):
        assert column in record.columns
    default = record[(record["setting"] == "default") & (record["split"] == "test")]
    per = default.groupby(["dataset", "axis", "activation"])["seed"].nunique()
    assert (per.drop(index="authors", level="dataset", errors="ignore") >= 5).all()
    assert (per >= 3).all()
    sens = record[(record["setting"] != "default") & (record["split"] == "test")]
    assert (sens.groupby(["setting", "activation"])["seed"].nunique() >= 5).all()


def test_chapter_3s_record_holds_the_controls():
    record = pd.read_csv(RESULTS / "adaptoswelligauss_ablations.csv")
    assert {"parts", "noise", "flight noise", "sweeps", "variants"} == set(record["experiment"])
    noise = record[record["experiment"] == "noise"]
    assert {"elliott", "elliott_gauss"} <= set(noise["activation"])
    assert noise["noise"].nunique() >= 3 and noise["seed"].nunique() >= 5
    parts = record[record["experiment"] == "parts"]
    assert {"adaptoswelligauss_continuous", "adaptoswelligauss_continuous_scale"} <= set(
        parts["activation"])


@pytest.mark.parametrize("name", CHAPTERS)
def test_nbval_leaves_only_timings_unchecked(name):
    # the share left unchecked is tests/test_notebooks.py's; here, what it may be
    cells = [c for c in _notebook(name).cells if c.cell_type == "code" and c.get("outputs")]
    ignored = [c for c in cells if "nbval-ignore-output" in c.metadata.get("tags", [])]
    for cell in ignored:
        assert "this record" in cell.source or "seconds" in cell.source, cell.source


@pytest.mark.parametrize("name", CHAPTERS)
def test_every_glued_figure_is_numbered_and_captioned(name):
    nb = _notebook(name)
    text = "\n".join(c.source for c in nb.cells if c.cell_type == "markdown")
    glued = set(re.findall(r'glue_figure\("(\w+)"', "\n".join(
        c.source for c in nb.cells if c.cell_type == "code")))
    for fig in glued:
        block = re.search(r"```\{glue:figure\} " + fig + r"\n:name: ([\w-]+)\n(.*?)```",
                          text, flags=re.S)
        assert block, fig
        caption = block.group(2).split("\n\n", 1)[-1].strip()
        assert caption.startswith("**") and len(caption) > 60, fig
