"""Every chapter prints the same numbers on another machine (emulated).

Each chapter is executed by nbval once more, in a kernel whose trajectory sets
are all changed by 1e-12 relative as they are made (``tests/emulation``), and
its outputs must equal the record's: a number that moves with the last digit
of the inputs would move on another processor too. The thread count alone
does not exercise this (the study's compiled loops and its planners do not
depend on it), and the tests never set ``OPENBLAS_CORETYPE``.
"""
import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
EMULATION = Path(__file__).resolve().parent / "emulation"
#: The chapters whose key computations run live at their defaults (the others read
#: their records, which nbval already checks as they are).
LIVE = ("01", "04", "05", "06", "07", "09")
CHAPTERS = [nb for nb in sorted((ROOT / "notebooks").glob("[0-9][0-9]_*.ipynb"))
            if nb.name[:2] in LIVE]


def run_emulated(notebook: Path, tmp_path: Path, seed: int = 1):
    """nbval of ``notebook`` with every trajectory set changed; (process, sets changed)."""
    startup = tmp_path / "ipython" / "profile_default" / "startup"
    startup.mkdir(parents=True)
    log = tmp_path / "emulation.json"
    (startup / "00-another-machine.py").write_text(
        f"import sys\nsys.path.insert(0, {str(EMULATION)!r})\n"
        f"import another_machine\nanother_machine.install({seed}, {str(log)!r})\n")
    env = {**os.environ, "IPYTHONDIR": str(tmp_path / "ipython")}
    done = subprocess.run(
        [sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider", "--nbval",
         "--nbval-current-env", "--nbval-sanitize-with",
         str(ROOT / "tests" / "nbval_sanitize.cfg"), "-o", "addopts=", str(notebook)],
        cwd=ROOT, env=env, capture_output=True, text=True)
    changed = json.loads(log.read_text())["sets"] if log.is_file() else 0
    return done, changed


@pytest.mark.slow
@pytest.mark.parametrize("notebook", CHAPTERS, ids=lambda p: p.stem[:2])
def test_a_chapter_prints_the_same_on_another_machine(notebook, tmp_path):
    done, changed = run_emulated(notebook, tmp_path)
    assert changed > 0, "the emulation changed no trajectory set: it did not run"
    tail = "\n".join(done.stdout.splitlines()[-60:])
    assert done.returncode == 0, f"{notebook.name} prints other numbers:\n{tail}"
