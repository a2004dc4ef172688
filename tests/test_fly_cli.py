"""``uavstudy fly``: the flown acceptance test from the command line, and its files."""
import csv
import json

import numpy as np
import pytest

import takeoff_checker
from cli_runner import run_cli
from uavstudy.cli import fly as fly_cli
from uavstudy.data import generate_swarm
from uavstudy.takeoff import TakeoffSchedule
from uavstudy.takeoff.envelopes import ENVELOPES, envelope_table


def _plan(folder, launch, positions, times, flight):
    TakeoffSchedule(launch, positions, times, flight, "test").save(folder)
    return folder


@pytest.fixture
def crossing(tmp_path):
    """Two UAVs that pass 0.6 m apart at 10 s: below 2R in any air."""
    t = np.arange(21.0)
    p = np.zeros((2, 21, 3))
    p[:, :, 2] = np.interp(t, [0, 4, 16, 20], [0, 5, 5, 0])
    p[0, :, 0] = np.interp(t, [0, 5, 15, 20], [-10, -10, 10, 10])
    p[1, :, 1] = np.interp(t, [0, 5, 15, 20], [-10, -10, 10, 10])
    p[1, :, 0] = 0.6 / np.sqrt(2)
    p[1, :, 1] -= 0.6 / np.sqrt(2)
    return _plan(tmp_path / "crossing", [0.0, 0.0], p, t, [20.0, 20.0])


@pytest.fixture
def apart(tmp_path):
    """A small real swarm launched far apart in time: nowhere near 2R."""
    s = generate_swarm(6, seed=1)
    t = s.times - s.times[0]
    return _plan(tmp_path / "apart", 40.0 * np.arange(6), s.positions, t, np.full(6, t[-1]))


def test_a_failing_plan_exits_3_and_says_so(crossing, tmp_path, capsys):
    out = tmp_path / "out"
    code, text, err = run_cli(capsys, "fly", "--plan", crossing, "--draws", "3", "--out-dir",
                              out, "--keep", "1")
    assert code == 3 and err == ""
    assert "3 of 3 draws" in text and "risk below 100.00 %" in text
    rows = list(csv.DictReader(open(out / "draws.csv")))
    assert [int(r["draw"]) for r in rows] == [0, 1, 2]
    assert [int(r["flight_seed"]) for r in rows] == [0, 1, 2]
    assert all(int(r["pairs_below_2r"]) == 1 for r in rows)
    for r in rows:
        depth = float(r["depth_max_m"])
        assert depth == pytest.approx(1.0 - float(r["min_separation_m"]), abs=1e-12)
        assert depth > 0.2
    summary = json.loads((out / "summary.json").read_text())
    assert summary["n_failed"] == 3 and summary["risk"]["upper_95_one_sided"] == 1.0
    assert sorted(p.name for p in out.iterdir()) == ["draw_1.npz", "draws.csv", "summary.json"]


def test_a_safe_plan_exits_0_with_its_risk_and_envelope(apart, tmp_path, capsys):
    out = tmp_path / "out"
    code, text, _ = run_cli(capsys, "fly", "--plan", apart, "--draws", "4", "--envelope",
                            "gusty", "--flight-seed", "7", "--out-dir", out, "--json")
    s = json.loads(text)
    assert code == 0 and s["n_draws"] == 4 and s["n_failed"] == 0
    assert s["flight_seeds"] == [7, 10] and s["envelope"]["name"] == "gusty"
    assert s["envelope"]["launch_jitter_s"] == 0.1
    assert s["risk"]["upper_95_one_sided"] == pytest.approx(1 - 0.05 ** 0.25, rel=1e-9)
    assert s["risk"]["interval_95"][0] == 0.0
    assert "'gusty' envelope" in s["statement"] and "risk below" in s["statement"]
    q = s["min_separation_quantiles_m"]
    assert 2.0 < q["p0_1"] <= q["p1"] <= q["p50"]
    assert s["plan"]["planner"] == "test" and "true state" in s["checked"]


def test_the_same_seed_gives_the_same_draws_on_any_number_of_workers(apart, tmp_path, capsys):
    for name, workers in (("a", "1"), ("b", "2")):
        assert run_cli(capsys, "fly", "--plan", apart, "--draws", "3", "--out-dir",
                       tmp_path / name, "--workers", workers)[0] == 0
    a, b = ((tmp_path / n / "draws.csv").read_text().splitlines() for n in ("a", "b"))
    drop = slice(0, -2)  # the timing columns differ
    assert [r.split(",")[drop] for r in a] == [r.split(",")[drop] for r in b]


def test_a_kept_draw_is_recounted_from_its_file_alone(crossing, tmp_path, capsys):
    out = tmp_path / "out"
    assert run_cli(capsys, "fly", "--plan", crossing, "--draws", "2", "--keep", "0",
                   "--keep", "1", "--out-dir", out)[0] == 3
    rows = list(csv.DictReader(open(out / "draws.csv")))
    for k in (0, 1):
        recount = takeoff_checker.recount_draw(out / f"draw_{k}.npz")
        assert len(recount["pairs_below"]) == int(rows[k]["pairs_below_2r"])
        assert recount["closest_m"] == pytest.approx(float(rows[k]["min_separation_m"]),
                                                     abs=1e-9)
        with np.load(out / f"draw_{k}.npz") as z:
            assert z["positions"].shape[:2] == (2, z["times"].size)
            assert str(z["ground"]) == "absent" and float(z["collision_radius_m"]) == 0.5
            np.testing.assert_allclose(np.diff(z["times"]), 0.02, atol=1e-9)


def test_bad_input_is_one_line_and_writes_nothing(crossing, tmp_path, capsys):
    out = tmp_path / "out"
    no_launch = tmp_path / "empty"
    no_launch.mkdir()
    (tmp_path / "mismatch").mkdir()
    for name in ("paths.npz",):
        (tmp_path / "mismatch" / name).write_bytes((crossing / name).read_bytes())
    record = json.loads((crossing / "launch.json").read_text())
    record["launch_s"], record["flight_s"] = [0.0], [20.0]
    (tmp_path / "mismatch" / "launch.json").write_text(json.dumps(record))
    cases = [
        (["--envelope", "stormy"], "invalid choice"),
        (["--launch-jitter", "-0.1"], "--launch-jitter"),
        (["--wind-speed", "-2"], "--wind-speed"),
        (["--draws", "0"], "--draws"),
        (["--keep", "10"], "--keep"),  # draws 0 to 9
    ]
    for extra, message in cases:
        code, text, err = run_cli(capsys, "fly", "--plan", crossing, "--out-dir", out, *extra)
        assert code == 2 and message in err and len(err.strip().splitlines()) == 1, extra
    for plan, message in ((no_launch, "launch file"), (tmp_path / "mismatch", "holds 2 UAVs")):
        code, _, err = run_cli(capsys, "fly", "--plan", plan, "--out-dir", out)
        assert code == 2 and message in err and len(err.strip().splitlines()) == 1
    assert not out.exists()
    assert list(tmp_path.glob(".out.*")) == []


def test_an_existing_folder_is_kept_unless_forced(apart, tmp_path, capsys):
    out = tmp_path / "out"
    out.mkdir()
    (out / "draws.csv").write_text("precious\n")
    code, _, err = run_cli(capsys, "fly", "--plan", apart, "--draws", "1", "--out-dir", out)
    assert code == 2 and "--force" in err and (out / "draws.csv").read_text() == "precious\n"
    assert run_cli(capsys, "fly", "--plan", apart, "--draws", "1", "--out-dir", out,
                   "--force")[0] == 0
    assert (out / "draws.csv").read_text().startswith("draw,flight_seed")


def test_the_help_tabulates_the_library_envelopes(capsys):
    code, text, _ = run_cli(capsys, "fly", "--help")
    assert code == 0 and "Exit status: 0 when no draw fails, 3 when some draw fails" in text
    table = envelope_table()
    assert fly_cli.ENVELOPE_NAMES == tuple(ENVELOPES)
    for row in fly_cli.ENVELOPE_TABLE:
        assert list(row[1:]) == table.loc[row[0]].tolist()
        assert row[0] in text
    from uavstudy.takeoff.envelopes import ENVELOPE_FIELDS

    assert set(fly_cli.OVERRIDES.values()) <= set(ENVELOPE_FIELDS)


def test_the_json_record_is_the_one_the_book_describes(apart, tmp_path, capsys):
    from test_json_records import documented, leaves_of

    code, text, _ = run_cli(capsys, "fly", "--plan", apart, "--draws", "1", "--out-dir",
                            tmp_path / "o", "--json")
    record = json.loads(text)
    assert code == 0 and list(record)[0] == "schema_version"
    emitted = {k for k in leaves_of(record) if not k.startswith("plan.settings.")}
    emitted = (emitted | {"plan.settings"}) - {"schema_version"}
    assert emitted == documented()["fly"]
    assert json.loads((tmp_path / "o" / "summary.json").read_text())["n_draws"] == 1
