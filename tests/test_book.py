"""``uavstudy reproduce``: parameters are checked, custom runs never touch the record."""
import json

import nbformat
import pytest

from uavstudy import InputError
from uavstudy.book import chapter_notebooks, declared_parameters, parse_params, reproduce


def _tiny_study(root, body="print('value', x * 2)"):
    (root / "_config.yml").write_text("title: tiny\n")
    (root / "notebooks").mkdir()
    (root / "data").mkdir()
    (root / "data" / "keep.txt").write_text("data")
    nb = nbformat.v4.new_notebook()
    params = nbformat.v4.new_code_cell("x = 1")
    params.metadata["tags"] = ["parameters"]
    nb.cells = [params, nbformat.v4.new_code_cell(body)]
    nb.metadata["kernelspec"] = {"name": "python3", "display_name": "Python 3", "language": "python"}
    path = root / "notebooks" / "01_tiny.ipynb"
    nbformat.write(nb, path)
    return path


def _printed(path):
    nb = nbformat.read(path, as_version=4)
    return "".join(o.get("text", "") for o in nb.cells[-1].outputs)


def test_parse_params_reads_yaml_values():
    assert parse_params(["n_uavs=200", "seed=7", "values=[0.5, 0.7]", "name=flight"]) == {
        "n_uavs": 200, "seed": 7, "values": [0.5, 0.7], "name": "flight"}
    with pytest.raises(InputError, match="KEY=VALUE"):
        parse_params(["n_uavs"])
    with pytest.raises(InputError, match="KEY=VALUE"):
        parse_params(["2x=1"])


def test_every_chapter_declares_parameters():
    from uavstudy.book import project_root

    notebooks = chapter_notebooks(project_root())
    assert notebooks, "the book has chapters"
    for nb in notebooks:
        assert declared_parameters(nb), f"{nb.name} has no parameters cell"


@pytest.mark.slow
def test_custom_run_goes_elsewhere_and_default_run_is_in_place(tmp_path):
    path = _tiny_study(tmp_path)
    before = path.read_bytes()
    out = tmp_path / "custom"
    done = reproduce(params={"x": 21}, out=out, root=tmp_path, log=lambda *_: None)
    assert done == [out / "notebooks" / "01_tiny.ipynb"]
    assert "value 42" in _printed(done[0])
    assert (out / "data" / "keep.txt").read_text() == "data"
    assert path.read_bytes() == before  # the record is untouched
    reproduce(root=tmp_path, log=lambda *_: None)
    assert "value 2" in _printed(path)


def test_unknown_parameter_is_refused_before_anything_runs(tmp_path):
    _tiny_study(tmp_path)
    with pytest.raises(InputError, match=r"declares parameter\(s\) y; valid: x"):
        reproduce(params={"y": 1}, root=tmp_path)
    assert not (tmp_path / "reruns").exists()


@pytest.mark.slow
def test_failed_notebook_keeps_the_stored_one(tmp_path):
    path = _tiny_study(tmp_path, body="raise ValueError('broken on purpose')")
    before = path.read_bytes()
    with pytest.raises(InputError, match="01_tiny.ipynb failed in cell .*ValueError: broken on purpose"):
        reproduce(root=tmp_path, log=lambda *_: None)
    assert path.read_bytes() == before
    assert sorted(p.name for p in (tmp_path / "notebooks").iterdir()) == ["01_tiny.ipynb"]


def test_nonempty_out_folder_is_refused(tmp_path):
    _tiny_study(tmp_path)
    (tmp_path / "busy").mkdir()
    (tmp_path / "busy" / "x").write_text("")
    with pytest.raises(InputError, match="not empty"):
        reproduce(params={"x": 2}, out=tmp_path / "busy", root=tmp_path)
    with pytest.raises(InputError, match="no chapter notebook 'zz'"):
        reproduce(only=["zz"], root=tmp_path)
