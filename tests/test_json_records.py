"""book/json_records.md describes every key that the commands print with --json, and no other."""
import json
import re
from pathlib import Path

import pytest

from uavstudy.cli import main
from uavstudy.data import generate_swarm

DOC = Path(__file__).resolve().parents[1] / "book" / "json_records.md"
# objects whose own keys are data, not part of the record's layout
LEAVES = {"metadata", "padding_config", "direction_config", "bounds_m", "activation_config"}


def documented() -> dict:
    """``command -> set of dotted keys`` from the tables of the page."""
    out, command = {}, None
    for line in DOC.read_text(encoding="utf-8").splitlines():
        head = re.match(r"^## `uavstudy ([a-z-]+) --json`", line)
        if head:
            command = head.group(1)
            out[command] = set()
        row = re.match(r"^\| `([^`]+)` \|", line)
        if row and command:
            out[command].add(row.group(1))
    return out


def leaves_of(record: dict, prefix: str = "") -> dict:
    """``dotted key -> value`` of every leaf (objects and lists of objects are descended into)."""
    out = {}
    for k, v in record.items():
        path = prefix + k
        if isinstance(v, dict) and k not in LEAVES:
            out.update(leaves_of(v, path + "."))
        elif isinstance(v, list) and v and isinstance(v[0], dict):
            for item in v:
                out.update(leaves_of(item, path + "[]."))
        else:
            out[path] = v
    return out


@pytest.fixture(scope="module")
def records(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("json")
    data = tmp / "small.npz"
    generate_swarm(50, seed=5, start_range=(10, 20), destination_range=(40, 50)).save(data)
    runs = {
        "generate": ["generate", "--n-uavs", "3", "--out", str(tmp / "g.npz")],
        "info": ["info", "--data", str(data)],
        "icdab": ["icdab", "--data", str(data), "--out-dir", str(tmp)],
        "sweep-safe-distance": ["sweep-safe-distance", "--data", str(data), "--values", "0.5,1"],
        "train": ["train", "--data", str(data), "--axis", "z", "--activation", "tanh",
                  "--hidden", "3", "--epochs", "3"],
        "compare": ["compare", "--data", str(data), "--axes", "z", "--activations", "tanh",
                    "--seeds", "0:2", "--hidden", "3", "--epochs", "3", "--out",
                    str(tmp / "compare.csv")],
    }
    out = {}
    for name, argv in runs.items():
        import contextlib
        import io

        buf = io.StringIO()
        with contextlib.redirect_stdout(buf):
            assert main(argv + ["--json"]) == 0
        out[name] = json.loads(buf.getvalue())
    return out


@pytest.mark.parametrize("command", ["generate", "info", "icdab", "sweep-safe-distance",
                                     "train", "compare"])
def test_every_key_is_described_and_every_description_is_a_key(records, command):
    doc = documented()[command]
    emitted = set(leaves_of(records[command]))
    assert emitted - doc == set(), f"undocumented keys of {command}: {sorted(emitted - doc)}"
    # a documented container (an object described with its members) is a prefix of its members
    extra = {k for k in doc - emitted if not any(e.startswith(k + ".") for e in emitted)}
    assert extra == set(), f"documented keys that {command} does not print: {sorted(extra)}"
    assert list(records[command])[0] == "schema_version"


def test_the_names_say_what_the_values_are(records):
    for command, rec in records.items():
        for key, value in leaves_of(rec).items():
            leaf = key.rsplit(".", 1)[-1]
            if leaf.startswith("n_") or leaf == "list_count":
                assert isinstance(value, int) and not isinstance(value, bool), (command, key)
            if leaf.endswith(("_s", "_m")) and not leaf.startswith("n_"):
                assert value is None or isinstance(value, (int, float, list, dict)), (command, key)
            if leaf in ("pairs", "uavs", "sizes", "batching_list", "batched_uavs",
                        "tracking_array", "unremovable_pairs", "written_files"):
                assert isinstance(value, list), (command, key)
    icdab = records["icdab"]
    assert icdab["detection"]["n_pairs"] == len(icdab["detection"]["pairs"])
    assert icdab["avoidance"]["n_listed_uavs"] == len(icdab["avoidance"]["batching_list"])
    assert icdab["batching"]["n_batched_uavs"] == len(icdab["batching"]["batched_uavs"])
    rows = records["sweep-safe-distance"]["rows"]
    assert records["sweep-safe-distance"]["n_rows"] == len(rows) == 2
    assert rows[0]["n_listed_uavs"] == icdab["batching"]["n_batched_uavs"]
