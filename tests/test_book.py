"""``uavstudy reproduce`` and ``uavstudy book`` on a tiny study built like the real one.

Parameters are checked, reruns never touch the record and can reuse their folder, each
executed notebook records what the reproducibility page states, a rerun's book carries
its banner, solutions fold (teacher) or vanish (student), and the findings box renders
the record it is given.
"""
import json
import re
import shutil
from pathlib import Path

import nbformat
import pytest

from uavstudy import InputError
from uavstudy.book import (RECORD_KEY, build_book, chapter_notebooks, declared_parameters,
                           parameter_table, parse_params, reproduce, select_chapters,
                           write_findings)

REPO = Path(__file__).resolve().parents[1]

TINY_CONFIG = """\
title: tiny
only_build_toc_files: true
exclude_patterns: [_build, data, reruns, "**.ipynb_checkpoints", book/_ext]
execute:
  execute_notebooks: "off"
parse:
  myst_enable_extensions: [dollarmath, colon_fence]
sphinx:
  extra_extensions: [sphinx-mathjax-offline]
  local_extensions:
    studybook: book/_ext
"""
TINY_TOC = """\
format: jb-book
root: book/intro
chapters:
  - file: notebooks/01_tiny
  - file: book/record
"""
INTRO = """\
# Tiny

```{findings} ../data/results/findings.json
```

(instructor-tips)=
## Tips for instructors

INSTRUCTOR_TIP_TEXT.

## For everyone

EVERYONE_TEXT.
"""
RECORD_PAGE = """\
# The record

```{execution-times}
```

```{execution-environment}
```

```{data-manifest}
```
"""


def _md(text):
    return nbformat.v4.new_markdown_cell(text)


def _tiny_study(root, body="print('value', x * 2)", book=False):
    """A study with one chapter (``x``, and a second parameter ``label``)."""
    (root / "_config.yml").write_text(TINY_CONFIG if book else "title: tiny\n")
    (root / "notebooks").mkdir()
    (root / "data" / "results").mkdir(parents=True)
    (root / "data" / "keep.txt").write_text("data")
    nb = nbformat.v4.new_notebook()
    params = nbformat.v4.new_code_cell("x = 1  # the number to double\nlabel = 'plain'")
    params.metadata["tags"] = ["parameters"]
    nb.cells = [_md("# Chapter one\n\nMath $a^2$."), params, nbformat.v4.new_code_cell(body)]
    if book:
        nb.cells += [
            _md("```{exercise} Double it\n:label: ex-double\n\nWhat is twice 21?\n```"),
            _md("```{solution-start} ex-double\n```\nTHE_SOLUTION_TEXT follows."),
            nbformat.v4.new_code_cell("answer = 2 * 21\nprint('SOLUTION_OUTPUT', answer)"),
            _md("```{solution-end}\n```"),
            _md("AFTER_THE_SOLUTION."),
        ]
    nb.metadata["kernelspec"] = {"name": "python3", "display_name": "Python 3",
                                 "language": "python"}
    path = root / "notebooks" / "01_tiny.ipynb"
    nbformat.write(nb, path)
    if book:
        (root / "_toc.yml").write_text(TINY_TOC)
        shutil.copytree(REPO / "book" / "_ext", root / "book" / "_ext",
                        ignore=shutil.ignore_patterns("__pycache__"))
        (root / "book" / "intro.md").write_text(INTRO)
        (root / "book" / "record.md").write_text(RECORD_PAGE)
        import hashlib

        digest = hashlib.sha256(b"data").hexdigest()
        (root / "data" / "MANIFEST.json").write_text(json.dumps(
            [{"file": "keep.txt", "generator": "none", "seed": 0, "n_uavs": 1,
              "sha256": digest}]))
        write_findings(root / "data" / "results" / "findings.json",
                       ["HEADLINE_ONE is $x^2$ small.", "HEADLINE_TWO."],
                       {"reproduced": 7, "not reproduced": 13}, source="test")
    return path


def _printed(path):
    """Everything the notebook's code cells printed."""
    nb = nbformat.read(path, as_version=4)
    return "".join(o.get("text", "") for c in nb.cells if c.cell_type == "code"
                   for o in c.outputs)


def _quiet(*_):
    return None


# --- parameters and chapter names --------------------------------------------------------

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


def test_the_summary_runs_after_every_chapter_it_reads(tmp_path):
    # chapter 8 reads the records of chapters 1-7 and 10, so it runs last
    (tmp_path / "notebooks").mkdir()
    for n in ["10_nonlinear", "08_reproduction_summary", "01_data", "07_scale"]:
        (tmp_path / "notebooks" / f"{n}.ipynb").write_text("{}")
    order = [nb.stem for nb in chapter_notebooks(tmp_path)]
    assert order == ["01_data", "07_scale", "10_nonlinear", "08_reproduction_summary"]


def test_chapters_match_exactly_or_by_unique_prefix(tmp_path):
    names = ["01_data_generation", "02_activation_comparison", "03_ablations", "04_icdab"]
    notebooks = [tmp_path / f"{n}.ipynb" for n in names]
    pick = lambda *only: [nb.stem for nb in select_chapters(notebooks, list(only))]  # noqa: E731
    assert pick("04") == ["04_icdab"]
    assert pick("02_activation_comparison.ipynb", "01_data") == names[:2]  # book order
    assert pick() == names
    with pytest.raises(InputError, match=r"--only '0' is ambiguous: it begins 01_data_gen.*"
                                         r"04_icdab; valid: 01_data_generation"):
        select_chapters(notebooks, ["0"], argument="--only")
    with pytest.raises(InputError, match="only 'zz' names no chapter; valid: 01_data"):
        select_chapters(notebooks, ["zz"])


def test_parameter_table_keeps_defaults_and_comments(tmp_path):
    path = _tiny_study(tmp_path)
    assert parameter_table(path) == [
        {"name": "x", "default": "1", "help": "the number to double"},
        {"name": "label", "default": "'plain'", "help": ""}]


def test_list_params_prints_defaults_and_comments(capsys, monkeypatch):
    from uavstudy.cli import main

    monkeypatch.chdir(REPO)
    chapter = chapter_notebooks(REPO)[-1]
    assert main(["reproduce", "--list-params", "--only", chapter.stem[:2]]) == 0
    out = capsys.readouterr().out.splitlines()
    assert out[0] == chapter.stem
    rows = parameter_table(chapter)
    assert len(out) == 1 + len(rows)
    for line, row in zip(out[1:], rows):
        assert line.startswith(f"  {row['name']} = {row['default']}")
        assert line.endswith(f"# {row['help']}" if row["help"] else row["default"])


# --- runs --------------------------------------------------------------------------------

@pytest.mark.slow
def test_custom_run_goes_elsewhere_and_default_run_is_in_place(tmp_path, capfd):
    path = _tiny_study(tmp_path)
    before = path.read_bytes()
    out = tmp_path / "custom"
    done = reproduce(params={"x": 21}, out_dir=out, root=tmp_path, log=_quiet)
    assert done == [out / "notebooks" / "01_tiny.ipynb"]
    assert "value 42" in _printed(done[0])
    assert (out / "data" / "keep.txt").read_text() == "data"
    assert path.read_bytes() == before  # the record is untouched
    rerun = json.loads((out / "rerun.json").read_text())
    assert rerun["chapters"]["01_tiny"]["parameters"] == {"x": 21}
    reproduce(root=tmp_path, log=_quiet)
    assert "value 2\n" in _printed(path)
    # the kernels talk over local sockets: no "running over TCP without encryption" warning
    assert "encryption" not in capfd.readouterr().err


@pytest.mark.slow
def test_a_rerun_with_other_parameters_turns_the_record_checks_off(tmp_path):
    path = _tiny_study(tmp_path, body="print('checks', check_record)")
    nb = nbformat.read(path, as_version=4)
    nb.cells[1].source += "\ncheck_record = True  # assert what the text says"
    nbformat.write(nb, path)
    reproduce(root=tmp_path, log=_quiet)
    assert "checks True" in _printed(path)
    same = reproduce(params={"x": 1}, out_dir=tmp_path / "same", root=tmp_path, log=_quiet)
    assert "checks True" in _printed(same[0])  # a parameter at its default is no change
    other = tmp_path / "other"
    done = reproduce(params={"x": 3}, out_dir=other, root=tmp_path, log=_quiet)
    assert "checks False" in _printed(done[0])
    again = reproduce(out_dir=other, root=tmp_path, log=_quiet)  # the folder differs still
    assert "checks False" in _printed(again[0])
    forced = reproduce(params={"x": 3, "check_record": True}, out_dir=tmp_path / "forced",
                       root=tmp_path, log=_quiet)
    assert "checks True" in _printed(forced[0])


@pytest.mark.slow
def test_execution_is_recorded_in_the_notebook(tmp_path):
    path = _tiny_study(tmp_path)
    reproduce(root=tmp_path, log=_quiet)
    meta = nbformat.read(path, as_version=4).metadata
    record = meta[RECORD_KEY]
    assert record["data_sha256"]["keep.txt"] == (
        "3a6eb0790f39ac87c94f3856b2dd2c5d110e6811602261a9a923d3bb23adc8b7")
    env = record["environment"]
    assert env["python"].split()[0] == meta["language_info"]["version"]  # the kernel's
    assert "uavstudy" in env["packages"] and "numpy" in env["packages"]
    assert env["machine"]["cpu_count"] >= 1
    assert set(record) >= {"commit", "worktree_clean", "environment", "data_sha256"}
    assert meta["papermill"]["duration"] > 0


@pytest.mark.slow
def test_a_rerun_folder_is_reused_and_keeps_what_it_had(tmp_path):
    path = _tiny_study(tmp_path)
    second = tmp_path / "notebooks" / "02_more.ipynb"
    nb = nbformat.read(path, as_version=4)
    nb.cells[2] = nbformat.v4.new_code_cell(
        "print(open('../data/made.txt').read(), label)")
    nbformat.write(nb, second)
    first = nbformat.read(path, as_version=4)
    first.cells[2] = nbformat.v4.new_code_cell(
        "open('../data/made.txt', 'w').write(str(x))\nprint('value', x * 2)")
    nbformat.write(first, path)
    out = tmp_path / "rerun"
    reproduce(params={"x": 5}, out_dir=out, only=["01"], root=tmp_path, log=_quiet)
    reproduce(params={"label": "fancy"}, out_dir=out, only=["02"], root=tmp_path, log=_quiet)
    assert "value 10" in _printed(out / "notebooks" / "01_tiny.ipynb")  # kept
    assert "5 fancy" in _printed(out / "notebooks" / "02_more.ipynb")  # read chapter 1's data
    rerun = json.loads((out / "rerun.json").read_text())
    assert {k: v["parameters"] for k, v in rerun["chapters"].items()} == {
        "01_tiny": {"x": 5}, "02_more": {"label": "fancy"}}
    assert not (tmp_path / "data" / "made.txt").exists()  # the record's data untouched
    # at the defaults too, into a folder; a parameter given at its default is no change
    full = tmp_path / "full"
    reproduce(out_dir=full, root=tmp_path, log=_quiet)
    reproduce(params={"x": 1}, out_dir=full, only=["01_tiny"], root=tmp_path, log=_quiet)
    chapters = json.loads((full / "rerun.json").read_text())["chapters"]
    assert chapters == {k: {**v, "parameters": {}} for k, v in chapters.items()}
    assert sorted(chapters) == ["01_tiny", "02_more"]


def test_unknown_parameter_is_refused_before_anything_runs(tmp_path):
    _tiny_study(tmp_path)
    with pytest.raises(InputError, match=r"declares parameter\(s\) y; valid: label, x"):
        reproduce(params={"y": 1}, root=tmp_path)
    assert not (tmp_path / "reruns").exists()


@pytest.mark.slow
def test_failed_notebook_keeps_the_stored_one(tmp_path):
    path = _tiny_study(tmp_path, body="raise ValueError('broken on purpose')")
    before = path.read_bytes()
    with pytest.raises(InputError,
                       match="01_tiny.ipynb failed in cell .*ValueError: broken on purpose"):
        reproduce(root=tmp_path, log=_quiet)
    assert path.read_bytes() == before
    assert sorted(p.name for p in (tmp_path / "notebooks").iterdir()) == ["01_tiny.ipynb"]


def test_a_folder_that_is_no_rerun_folder_is_refused(tmp_path):
    _tiny_study(tmp_path)
    (tmp_path / "busy").mkdir()
    (tmp_path / "busy" / "x").write_text("")
    with pytest.raises(InputError, match="is not empty and is not a rerun folder"):
        reproduce(params={"x": 2}, out_dir=tmp_path / "busy", root=tmp_path)
    with pytest.raises(InputError, match="inside the study's own record"):
        reproduce(params={"x": 2}, out_dir=tmp_path / "notebooks", root=tmp_path)
    with pytest.raises(InputError, match="only 'zz' names no chapter"):
        reproduce(only=["zz"], root=tmp_path)
    assert sorted(p.name for p in (tmp_path / "busy").iterdir()) == ["x"]


# --- the findings record -----------------------------------------------------------------

def test_write_findings_checks_its_input(tmp_path):
    path = write_findings(tmp_path / "f.json", ["One."], {"reproduced": 2}, source="nb")
    assert json.loads(path.read_text()) == {
        "schema_version": 1, "source": "nb", "headlines": ["One."],
        "verdict_counts": {"reproduced": 2, "not reproduced": 0, "not determinable": 0}}
    with pytest.raises(InputError, match="unknown verdict.*maybe"):
        write_findings(tmp_path / "g.json", ["One."], {"maybe": 1})
    with pytest.raises(InputError, match=r"verdict_counts\['reproduced'\] must be an integer"):
        write_findings(tmp_path / "g.json", ["One."], {"reproduced": -1})
    with pytest.raises(InputError, match="headlines must be"):
        write_findings(tmp_path / "g.json", [], {})
    assert not (tmp_path / "g.json").exists()


# --- the tiny book, built ----------------------------------------------------------------

@pytest.fixture(scope="module")
def tiny_book(tmp_path_factory):
    """The tiny study executed in place, its teacher and student books, and a rerun's book."""
    root = tmp_path_factory.mktemp("tinybook")
    _tiny_study(root, book=True)
    reproduce(root=root, log=_quiet)
    teacher = build_book(root=root, log=_quiet).parent
    student = build_book(root=root, student=True, log=_quiet).parent
    # the same edition built from the book itself, as `jupyter-book build` would
    from uavstudy.book import _html_build

    in_place = _html_build(root, root / "_build" / "in-place" / "html", {"hide_solutions": True},
                           True, root).parent
    rerun = root / "reruns" / "r1"
    reproduce(params={"x": 21}, out_dir=rerun, root=root, log=_quiet)
    rerun_html = build_book(root=rerun, strict=False, log=_quiet).parent
    return {"root": root, "teacher": teacher, "student": student, "rerun": rerun_html,
            "in_place": in_place}


def _page(html_dir, name):
    return (html_dir / name).read_text(encoding="utf-8")


@pytest.mark.slow
def test_solutions_are_folded_for_teachers_and_absent_for_students(tiny_book):
    teacher = _page(tiny_book["teacher"], "notebooks/01_tiny.html")
    solution = re.search(r'<div class="solution[^"]*"[^>]*>.*?SOLUTION_OUTPUT 42', teacher,
                         re.S)
    assert solution, "the gated code cell and its output are inside the solution"
    assert "dropdown" in solution.group(0).split(">")[0]  # folded until opened
    assert "THE_SOLUTION_TEXT" in teacher
    student = _page(tiny_book["student"], "notebooks/01_tiny.html")
    assert tiny_book["student"] == tiny_book["root"] / "_build" / "student" / "html"
    for gone in ("SOLUTION_OUTPUT", "THE_SOLUTION_TEXT", "answer = 2", 'class="solution'):
        assert gone not in student
    assert "What is twice 21?" in student and "AFTER_THE_SOLUTION" in student
    assert "Student edition" in student and "Student edition" not in teacher


@pytest.mark.slow
def test_instructor_sections_and_solutions_are_left_out_of_every_student_file(tiny_book):
    intro = _page(tiny_book["teacher"], "book/intro.html")
    assert "INSTRUCTOR_TIP_TEXT" in intro and "EVERYONE_TEXT" in intro
    for edition in (tiny_book["student"], tiny_book["in_place"]):
        intro = _page(edition, "book/intro.html")
        assert "INSTRUCTOR_TIP_TEXT" not in intro and "Tips for instructors" not in intro
        assert "EVERYONE_TEXT" in intro
        assert "SOLUTION_OUTPUT" not in _page(edition, "notebooks/01_tiny.html")
    # the downloads of a build from the book itself still hold them; the student edition's
    # sources are stripped before the build
    sources = tiny_book["in_place"] / "_sources"
    assert "INSTRUCTOR_TIP_TEXT" in (sources / "book" / "intro.md").read_text()
    assert "SOLUTION_OUTPUT" in (sources / "notebooks" / "01_tiny.ipynb").read_text()
    files = [p for p in tiny_book["student"].parent.rglob("*") if p.is_file()]
    assert any(p.suffix == ".ipynb" for p in files)
    for path in files:
        data = path.read_bytes()
        assert b"INSTRUCTOR_TIP_TEXT" not in data and b"SOLUTION_OUTPUT" not in data, path
        assert b"THE_SOLUTION_TEXT" not in data, path
    handout = nbformat.read(tiny_book["student"].parent / "notebooks" / "01_tiny.ipynb",
                            as_version=4)
    assert [c.source for c in handout.cells][-2:] == [
        "```{exercise} Double it\n:label: ex-double\n\nWhat is twice 21?\n```",
        "AFTER_THE_SOLUTION."]


@pytest.mark.slow
def test_the_findings_box_renders_the_record(tiny_book):
    intro = _page(tiny_book["teacher"], "book/intro.html")
    box = re.search(r'<div class="findings[^"]*admonition">.*?</div>', intro, re.S).group(0)
    assert "What the study finds" in box
    assert re.search(r"Of the paper.s 20 claims: <strong>7</strong> reproduced, "
                     r"<strong>13</strong> not reproduced, <strong>0</strong> not determinable",
                     box)
    assert "HEADLINE_ONE" in box and "HEADLINE_TWO" in box
    assert 'class="math' in box  # the headline's MyST is parsed


@pytest.mark.slow
def test_the_record_page_states_the_executing_environment(tiny_book):
    page = _page(tiny_book["teacher"], "book/record.html")
    record = nbformat.read(tiny_book["root"] / "notebooks" / "01_tiny.ipynb", as_version=4)
    env = record.metadata[RECORD_KEY]["environment"]
    assert env["python"] in page
    assert f"<td><p>numpy</p></td>\n<td><p>{env['packages']['numpy']}</p></td>" in page
    assert "as in the manifest" in page and ">matches<" in page
    assert "Chapter one" in page  # the chapter's title, linked
    duration = record.metadata["papermill"]["duration"]
    assert f"{duration:.1f}" in page


@pytest.mark.slow
def test_a_rerun_book_carries_its_banner_on_every_page(tiny_book):
    pages = [p for p in sorted(tiny_book["rerun"].rglob("*.html")) if "_static" not in p.parts]
    assert len(pages) >= 4  # intro, chapter, record page, search, index
    for page in pages:
        text = page.read_text(encoding="utf-8")
        if "http-equiv=\"Refresh\"" in text:
            continue  # the index redirect
        assert "A rerun, not the study" in text and "01_tiny</b> with x = 21" in text, page
    record = _page(tiny_book["teacher"], "notebooks/01_tiny.html")
    assert "A rerun" not in record
    assert "value 42" in _page(tiny_book["rerun"], "notebooks/01_tiny.html")


def test_pdf_without_tex_says_so_in_one_line(monkeypatch, capsys):
    import uavstudy.book as book
    from uavstudy.cli import main

    monkeypatch.setattr(book.shutil, "which", lambda tool: None)
    monkeypatch.chdir(REPO)
    assert main(["book", "--pdf"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1
    assert "--pdf needs a TeX installation (latexmk, xelatex not found)" in err[0]
    assert "apt-get install latexmk texlive-xetex" in err[0]


@pytest.mark.slow
def test_a_solution_is_folded_until_the_reader_opens_it(tiny_book):
    """In a real browser: the solution's code and output are hidden until its title is clicked."""
    import functools
    import threading
    from http.server import SimpleHTTPRequestHandler, ThreadingHTTPServer

    exe = shutil.which("chromium")
    sync_api = pytest.importorskip("playwright.sync_api")
    if exe is None:
        pytest.skip("no chromium on this machine: the folding is checked in the HTML only")

    class Quiet(SimpleHTTPRequestHandler):
        def log_message(self, *args):
            pass

    server = ThreadingHTTPServer(("127.0.0.1", 0),
                                 functools.partial(Quiet, directory=str(tiny_book["teacher"])))
    threading.Thread(target=server.serve_forever, daemon=True).start()
    try:
        with sync_api.sync_playwright() as pw:
            browser = pw.chromium.launch(executable_path=exe, args=["--no-sandbox",
                                         "--disable-gpu", "--disable-background-networking"])
            page = browser.new_page()
            page.goto(f"http://127.0.0.1:{server.server_port}/notebooks/01_tiny.html")
            output = page.get_by_text("SOLUTION_OUTPUT 42")
            assert not output.is_visible()
            page.locator("div.solution .admonition-title").click()
            output.wait_for(state="visible", timeout=5000)
            browser.close()
    finally:
        server.shutdown()
        server.server_close()
