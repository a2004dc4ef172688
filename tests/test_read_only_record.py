"""The record is read-only under the tests: writes aimed at data/ land in a scratch folder."""
import os
from pathlib import Path

import pytest

from uavstudy._io import READ_ONLY_RECORD, record_folder, write_target, write_text_atomic

REPO = Path(__file__).resolve().parents[1]


def test_the_suite_runs_with_a_read_only_record():
    scratch = os.environ.get(READ_ONLY_RECORD)
    assert scratch and Path(scratch).is_dir()
    assert record_folder() == REPO / "data"


def test_a_write_into_the_record_lands_in_the_scratch_folder(monkeypatch, tmp_path):
    monkeypatch.setenv(READ_ONLY_RECORD, str(tmp_path / "scratch"))
    target = REPO / "data" / "results" / "verdicts.csv"
    before = target.read_bytes()
    written = write_text_atomic(target, "not the record\n")
    assert target.read_bytes() == before
    assert written == tmp_path / "scratch" / "data" / "results" / "verdicts.csv"
    assert written.read_text() == "not the record\n"
    # a path outside the record is written where it is aimed, and the rule is idempotent
    other = write_text_atomic(tmp_path / "mine.txt", "x")
    assert other == tmp_path / "mine.txt" and other.read_text() == "x"
    assert write_target(written) == written


def test_without_the_variable_writes_go_where_they_are_aimed(monkeypatch):
    monkeypatch.delenv(READ_ONLY_RECORD)
    target = REPO / "data" / "results" / "verdicts.csv"
    assert write_target(target) == target
