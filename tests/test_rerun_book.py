"""A real rerun with its book, as a reader runs it: ``uavstudy reproduce --only 09 --param
... --out-dir DIR`` executes chapter 9 (the fastest) with small parameters in a folder of
its own, then builds that folder's book as strictly as the study's (``-W -n``). Its pages
name the changed parameters, and the study's record is left as it was, to the byte.
"""
from __future__ import annotations

import hashlib
import html
import subprocess
from pathlib import Path

import nbformat
import pytest

from cli_runner import run_cli

REPO = Path(__file__).resolve().parents[1]
CHAPTER = "09_extending_the_study"
#: Small enough that the chapter runs in about 10 s (one seed, 30 UAVs, 20 epochs).
PARAMS = {"n_uavs": 30, "seeds": "0:1", "swarm_seeds": "0:1", "epochs": 20, "workers": 1}


def _git(*args) -> str:
    return subprocess.run(["git", "-C", str(REPO), *args], capture_output=True, text=True,
                          check=True).stdout


def _record() -> tuple:
    """What git says of the checkout, and the SHA-256 of every tracked file."""
    files = [name for name in _git("ls-files", "-z").split("\0") if name]
    digests = {name: hashlib.sha256((REPO / name).read_bytes()).hexdigest()
               for name in files if (REPO / name).is_file()}
    return _git("status", "--porcelain", "--untracked-files=no"), digests


@pytest.mark.slow
def test_a_rerun_builds_its_book_and_leaves_the_record(tmp_path, capsys, monkeypatch):
    try:
        before = _record()
    except (OSError, subprocess.CalledProcessError):
        pytest.skip("not a git checkout: the record's files cannot be listed")
    monkeypatch.chdir(REPO)
    out = tmp_path / "rerun"
    params = [arg for key, value in PARAMS.items() for arg in ("--param", f"{key}={value}")]
    code, _, err = run_cli(capsys, "reproduce", "--only", "09", *params, "--out-dir", out)
    assert code == 0, err
    assert _record() == before  # nothing tracked changed, not even by a byte

    executed = nbformat.read(out / "notebooks" / f"{CHAPTER}.ipynb", as_version=4)
    assert executed.metadata["papermill"]["parameters"] == PARAMS
    book = out / "_build" / "html"
    shown = ", ".join(f"{key} = {value!r}" if isinstance(value, str) else f"{key} = {value}"
                      for key, value in sorted(PARAMS.items()))
    banner = f"<b>{CHAPTER}</b> with {html.escape(shown)}"
    pages = [p for p in sorted(book.rglob("*.html")) if "_static" not in p.parts
             and 'http-equiv="Refresh"' not in p.read_text(encoding="utf-8")]
    assert len(pages) >= 20
    for page in pages:
        text = page.read_text(encoding="utf-8")
        assert "A rerun, not the study" in text and banner in text, page
    # the architecture page drew the package's layers, read from the installed package
    assert "data:image/png;base64," in (book / "book" / "architecture.html").read_text()
