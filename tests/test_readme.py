"""The README says what the record says, and its commands and code run as shown.

The verdict counts of "What the study finds" must be chapter 5's, the test command must be
the one ``.ci/run`` runs, every ``uavstudy`` line must parse with the command line's own
parser, and the Python quickstart must run.
"""
import re
import shlex
import subprocess
import sys
from pathlib import Path

import pandas as pd
import pytest
import yaml

from uavstudy.cli import build_parser
from uavstudy.reproduction import verdict_counts

ROOT = Path(__file__).resolve().parents[1]
README = (ROOT / "README.md").read_text(encoding="utf-8")


def _blocks(language):
    return re.findall(r"```" + language + r"\n(.*?)```", README, flags=re.S)


def _commands():
    """The shell lines of the README's bash blocks, continuations joined, comments cut."""
    lines = []
    for block in _blocks("bash"):
        for line in block.replace("\\\n", " ").splitlines():
            line = line.split(" #", 1)[0].strip()
            if line and not line.startswith("#"):
                lines.append(line)
    return lines


def test_the_findings_give_chapter_5s_verdict_counts():
    verdicts = pd.read_csv(ROOT / "data" / "results" / "verdicts.csv",
                           keep_default_na=False)
    counts = verdict_counts(verdicts)
    text = " ".join(README.split("## What the study finds", 1)[1].split("##", 1)[0].split())
    expected = (f"Of the paper's {counts.sum()} claims, {counts['reproduced']} are "
                f"reproduced, {counts['not reproduced']} are not reproduced and "
                f"{counts['not determinable']} are not determinable")
    assert expected in text


def test_the_readme_test_command_is_the_one_ci_runs():
    readme = [c for c in _commands() if "pytest" in c]
    ci = [line.strip() for line in (ROOT / ".ci" / "run").read_text().splitlines()
          if "pytest" in line and not line.lstrip().startswith("#")]
    assert readme == ci == ["jupyter-book build . -W -n --keep-going && python -m pytest"]


def test_every_uavstudy_command_in_the_readme_parses():
    parser = build_parser()
    commands = [part.strip() for line in _commands() for part in line.split("&&")
                if part.strip().startswith("uavstudy ")]
    assert len(commands) >= 8
    for command in commands:
        try:
            parser.parse_args(shlex.split(command)[1:])
        except SystemExit as exc:  # argparse's way of refusing
            pytest.fail(f"the README's {command!r} does not parse ({exc.code})")


@pytest.mark.slow
def test_the_python_quickstart_runs(tmp_path):
    (code,) = _blocks("python")
    assert len(code.strip().splitlines()) <= 16
    done = subprocess.run([sys.executable, "-c", code], cwd=tmp_path, text=True,
                          capture_output=True, timeout=300)
    assert done.returncode == 0, done.stderr
    printed = done.stdout.splitlines()
    assert printed[0].startswith("ICDABResult(n_uavs=100,")
    assert [line.split(",")[1] for line in printed[1:]] == [" activation=tanh",
                                                           " activation=softplus"]


def test_environment_yml_lists_every_dependency_of_the_package():
    tomllib = pytest.importorskip("tomllib")  # Python 3.11+
    project = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
    wanted = list(project["dependencies"])
    for extra in ("book", "test", "cluster"):
        wanted += project["optional-dependencies"][extra]
    env = yaml.safe_load((ROOT / "environment.yml").read_text())["dependencies"]
    listed = [d for d in env if isinstance(d, str)]
    listed += [d for d in env if isinstance(d, dict) for d in d["pip"]]

    def name(spec):
        return re.split(r"[<>=!\[ ]", spec, maxsplit=1)[0].lower().replace("_", "-")

    have = {name(d) for d in listed} | {"dask"}  # conda's dask + distributed = dask[distributed]
    missing = sorted({name(d) for d in wanted} - have)
    assert not missing, f"in pyproject.toml but not in environment.yml: {missing}"


def test_the_takeoff_answer_is_the_records():
    """The README's figures of chapters 5-7 are those their records hold."""
    import json

    results = ROOT / "data" / "results"
    found = {f["id"]: f for n in (5, 6, 7)
             for f in json.loads((results / f"0{n}_findings.json").read_text())["findings"]}
    big = json.loads((results / "swarm_scaling_10000.json").read_text())["summary"]
    text = " ".join(README.split("Chapters 5-7 go beyond the paper", 1)[1]
                    .split("##", 1)[0].split())
    launch = found["T5-1"]["statement"]
    passing = found["T6-3"]["statement"].split(": ", 1)[1].rstrip(".")
    icdab = found["T6-1"]["statement"].split("loses 2R in ")[1].split(" missions")[0]
    wanted = [
        f"takes off in {launch.split('take off in ')[1].split(' ')[0]} s",
        f"DSatur's {launch.split('against DSatur')[1].split(' ')[1]} s",
        f"within {found['T5-2']['ours_median']:.3f} of a proven lower bound",
        f"({found['T5-2']['reference_median']:.0f} s)",
        f"climb-first profile takes off in "
        f"{found['T5-3']['statement'].split(' in ')[1].split(' ')[0]} s as planned",
        f"ICDAB's own schedule ({icdab} missions)",
        # the study's answer: only take-offs that pass the flown test, with air and risk
        *[" ".join(part.split()) for part in passing.split("; ")],
        # and the searches the record did not finish, said as such
        *([" ".join(found["T6-6"]["statement"].split())] if "T6-6" in found else []),
        f"a take-off of {big['takeoff_makespan_s']:.0f} s against a bound of "
        f"{big['lower_bound_s']:.0f} s",
    ]
    missing = [w for w in wanted if w not in text]
    assert not missing, missing
