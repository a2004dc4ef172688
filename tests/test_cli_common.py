"""The shared command-line dialect: seeds, aliases, JSON records and closed pipes."""
import json
import subprocess
import sys

import pytest

from uavstudy import InputError
from uavstudy._checks import as_rng, seed_list
from uavstudy.cli import Parser
from uavstudy.cli._common import emit_json, seeds_arg


@pytest.mark.parametrize("text, expected", [("0:5", [0, 1, 2, 3, 4]), ("3,7", [3, 7]), ("4", [4]),
                                            (range(2, 4), [2, 3]), ([1, 5], [1, 5])])
def test_seed_list_reads_ranges_and_lists(text, expected):
    assert seed_list(text) == expected


@pytest.mark.parametrize("bad, message", [("5:0", "reversed"), ("3:3", "empty"), ("-1:2", "negative"),
                                          ("", "must not be empty"), ("a,b", "START:STOP"),
                                          ([2, 2], "repeat"), ([-1], ">= 0"), (1.5, "START:STOP")])
def test_seed_list_refuses_bad_seeds_in_one_line(bad, message):
    with pytest.raises(InputError, match=message) as info:
        seed_list(bad)
    assert "\n" not in str(info.value)


def test_as_rng_accepts_int_generator_and_none():
    g = as_rng(3)
    assert as_rng(g) is g
    assert as_rng(3).random() == as_rng(3).random()
    assert as_rng(None).random() != as_rng(None).random()
    with pytest.raises(InputError, match="rng must be an int >= 0"):
        as_rng("seed")
    with pytest.raises(InputError, match=">= 0"):
        as_rng(-1)


def test_seeds_arg_is_one_line_for_argparse():
    p = Parser(prog="t")
    p.add_argument("--seeds", type=seeds_arg)
    assert p.parse_args(["--seeds", "0:3"]).seeds == [0, 1, 2]


def test_emit_json_puts_the_schema_version_first(capsys):
    import numpy as np

    emit_json({"n_pairs": np.int64(3), "ok": np.bool_(True)})
    text = capsys.readouterr().out
    assert list(json.loads(text)) == ["schema_version", "n_pairs", "ok"]
    assert json.loads(text) == {"schema_version": 1, "n_pairs": 3, "ok": True}


def test_a_closed_pipe_ends_quietly(tmp_path):
    script = tmp_path / "loud.py"
    script.write_text(
        "import sys\n"
        "import uavstudy.cli as cli\n"
        "real = cli.build_parser\n"
        "def build():\n"
        "    p = real()\n"
        "    parse = p.parse_args\n"
        "    def loud(argv=None):\n"
        "        a = parse(argv)\n"
        "        a.func = lambda args: [print('x' * 1000) for _ in range(20000)] and 0\n"
        "        return a\n"
        "    p.parse_args = loud\n"
        "    return p\n"
        "cli.build_parser = build\n"
        "sys.exit(cli.main(['book']))\n")
    proc = subprocess.run(f"{sys.executable} {script} | head -c 10; exit ${{PIPESTATUS[0]}}",
                          shell=True, executable="/bin/bash", capture_output=True, text=True)
    assert proc.stdout == "x" * 10
    assert proc.stderr == "" and proc.returncode == 0
