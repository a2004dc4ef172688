"""The verdict chapter reads whatever findings the chapters beyond the paper have written
(every ``NN_findings.json``, chapter 10's too), and nothing else."""
import json

import pandas as pd
import pytest

from uavstudy._checks import InputError
from uavstudy.reproduction import (Claim, beside_claims, findings_markdown, read_findings,
                                   verdict_table, write_summary_findings)


def _finding(**kw):
    base = {"id": "T5-1", "contribution": "take-off", "paper_claim": "1-3",
            "title": "One launch time per UAV", "statement": "57 s against DSatur's 100 s.",
            "rule": "median take-off makespan over the swarms", "quantity": "seconds",
            "ours_median": 57.0, "ours_low": 55.0, "ours_high": 60.0, "n_seeds": 20,
            "reference": "DSatur batching", "reference_median": 100.0, "verdict": "shorter"}
    return {**base, **kw}


def _write(folder, name, findings, chapter="notebooks/05_takeoff_planner.ipynb"):
    (folder / name).write_text(json.dumps({"chapter": chapter, "findings": findings}))


def _table():
    return verdict_table([Claim(id="1-3", section="abstract, 1", claim="Fewer batches reduce "
                                "the take-off time", kind="comparison", paper="p", ours="o",
                                verdict="not reproduced", second_verdict="not reproduced",
                                second_reading="the median alone", rule="r", evidence="e")])


def test_no_file_is_an_empty_table_and_a_sentence(tmp_path):
    found = read_findings(tmp_path)
    assert found.empty and "id" in found.columns
    assert findings_markdown(found).startswith("No chapter beyond the paper")
    assert beside_claims(found, _table()).empty


def test_every_existing_file_of_a_chapter_is_read_in_order(tmp_path):
    _write(tmp_path, "06_findings.json", [_finding(id="T6-1", paper_claim=None,
                                                   contribution="ICDAB", quantity="count",
                                                   ours_low=None, ours_high=None,
                                                   reference=None, reference_median=None)],
           chapter="notebooks/06_safe_as_flown.ipynb")
    _write(tmp_path, "05_findings.json", [_finding()])
    _write(tmp_path, "10_findings.json", [_finding(id="T10-1", paper_claim=None)],
           chapter="notebooks/10_more.ipynb")  # a later chapter beyond the paper
    _write(tmp_path, "findings.json", [_finding(id="not-read")])  # the summary record
    _write(tmp_path, "5_findings.json", [_finding(id="not-read-either")])  # not NN_
    found = read_findings(tmp_path)
    assert found["id"].tolist() == ["T5-1", "T6-1", "T10-1"]
    found = found[found["id"] != "T10-1"]
    md = findings_markdown(found)
    assert "{doc}`/notebooks/05_takeoff_planner`" in md and "57 s [55 s, 60 s], 20 seeds" in md
    assert "DSatur batching: 100 s" in md and "| – |" in md  # a finding with no reference
    side = beside_claims(found, _table())
    assert side[["claim_id", "finding", "verdict"]].values.tolist() == [
        ["1-3", "T5-1", "not reproduced"]]


@pytest.mark.parametrize("bad, match", [
    ({"contribution": "batching"}, "contribution"),
    ({"n_seeds": 0}, "n_seeds"),
    ({"ours_median": "57"}, "ours_median"),
    ({"quantity": "minutes"}, "quantity"),
])
def test_a_bad_finding_is_refused_in_one_line(tmp_path, bad, match):
    _write(tmp_path, "05_findings.json", [_finding(**bad)])
    with pytest.raises(InputError, match=match) as err:
        read_findings(tmp_path)
    assert "\n" not in str(err.value) and "05_findings.json" in str(err.value)


def test_a_finding_naming_an_unknown_claim_is_refused(tmp_path):
    _write(tmp_path, "05_findings.json", [_finding(paper_claim="9-9")])
    with pytest.raises(InputError, match="9-9"):
        beside_claims(read_findings(tmp_path), _table())


def test_the_summary_record_counts_per_contribution_apart_from_construction(tmp_path):
    rows = [Claim(id=i, section="1", claim="c", kind="property", paper="p", ours="o",
                  verdict=v, second_verdict=v, second_reading="r", rule="r", evidence="e")
            for i, v in (("1-1", "reproduced"), ("4.2-4", "not reproduced"),
                         ("1-3", "not reproduced"), ("3.2-1", "not reproduced"))]
    path = write_summary_findings(tmp_path / "f.json", ["One."], verdict_table(rows),
                                  source="nb")
    rec = json.loads(path.read_text())
    assert rec["verdict_counts"] == {"reproduced": 0, "not reproduced": 3,
                                     "not determinable": 0}  # 1-1 holds by construction
    assert rec["by_construction"] == ["1-1"]
    assert rec["by_contribution"]["ICDAB"]["claim"] == {
        "reproduced": 0, "not reproduced": 1, "not determinable": 0,
        "holds by construction": 1}
    assert rec["by_contribution"]["take-off"]["claim"]["not reproduced"] == 1
    with pytest.raises(InputError, match="headlines"):
        write_summary_findings(tmp_path / "g.json", [], verdict_table(rows))
    assert not (tmp_path / "g.json").exists()
    assert isinstance(pd.DataFrame(rec["by_contribution"]), pd.DataFrame)
