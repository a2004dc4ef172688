"""Running the book: papermill executions, their records, and the Jupyter Book builds.

``uavstudy reproduce`` executes every chapter notebook in order with its
default parameters, in place: the stored outputs are the study's record (see
the book's "Methods and decisions", section on the record). Each executed
notebook keeps, in its metadata under ``uavstudy``, what the reproducibility
page states: the commit, the environment (Python, packages, BLAS, machine)
and the SHA-256 of the data files when it finished. nbval ignores notebook
metadata, so the record stays checkable.

A rerun (``--param`` or ``--out-dir``) works in a folder of its own: a copy
of the book (notebooks, ``data/``, pages, configuration) with a
``rerun.json`` that names the chapters rerun and the parameters that differ
from the record. The folder can be reused (chapter 1, then chapter 4): each
run keeps what the earlier ones wrote. Its book carries that list as a
banner on every page.
"""
from __future__ import annotations

import ast
import contextlib
import json
import numbers
import os
import shutil
import subprocess
import sys
import tempfile
import time
from datetime import datetime, timezone
from pathlib import Path

from ._checks import InputError

__all__ = ["project_root", "chapter_notebooks", "parse_params", "declared_parameters",
           "parameter_table", "select_chapters", "reproduce", "build_book", "built_html",
           "execution_environment", "git_state", "data_digests", "write_findings",
           "RECORD_KEY", "RERUN_FILE", "RECORD_CHECKS"]

KERNEL = "python3"
#: Metadata key of the execution record in every executed notebook.
RECORD_KEY = "uavstudy"
#: The file that marks a rerun folder and lists what was rerun.
RERUN_FILE = "rerun.json"
#: The chapter parameter that asserts what the stored text says of the record's numbers.
#: A rerun whose parameters differ from the record's passes it as False to every chapter
#: that declares it (unless given), for other data need not bear out that text.
RECORD_CHECKS = "check_record"
#: What a rerun folder copies from the study besides its notebooks and data.
BOOK_FILES = ("_config.yml", "_toc.yml", "book")
#: The verdicts the findings record counts (uavstudy.reproduction.VERDICTS).
FINDINGS_VERDICTS = ("reproduced", "not reproduced", "not determinable")
#: Debian's packages for ``uavstudy book --pdf`` (xelatex, Sphinx's LaTeX, its fonts).
TEX_PACKAGES = ("latexmk", "texlive-xetex", "texlive-latex-recommended", "texlive-latex-extra",
                "texlive-fonts-recommended", "fonts-freefont-otf")


def project_root(start=None) -> Path:
    """The study's folder: the nearest of ``start`` (default: cwd) and its parents with
    ``_config.yml`` and ``notebooks/``."""
    here = Path(start or Path.cwd()).resolve()
    for folder in (here, *here.parents):
        if (folder / "_config.yml").is_file() and (folder / "notebooks").is_dir():
            return folder
    source = Path(__file__).resolve().parents[1]
    if (source / "_config.yml").is_file() and (source / "notebooks").is_dir():
        return source
    raise InputError("cannot find the study's folder (with _config.yml and notebooks/); "
                     "run this from the uavstudy repository")


def chapter_notebooks(root: Path) -> list[Path]:
    """The chapter notebooks in run order: by number, the summary last (it reads the others)."""
    found = sorted((Path(root) / "notebooks").glob("[0-9][0-9]_*.ipynb"))
    return sorted(found, key=lambda nb: nb.stem.endswith("_reproduction_summary"))


def _require(module: str):
    import importlib

    try:
        return importlib.import_module(module)
    except ImportError:
        raise InputError(f"this command needs {module}; install the book extras: "
                         "pip install -e '.[book]'") from None


def parse_params(pairs) -> dict:
    """Parse ``KEY=VALUE`` strings; VALUE is read as YAML (``3``, ``0.5``, ``[1, 2]``, ``text``)."""
    yaml = _require("yaml")
    params = {}
    for pair in pairs:
        key, sep, value = pair.partition("=")
        key = key.strip()
        if not sep or not key.isidentifier():
            raise InputError(f"--param must be KEY=VALUE with KEY a Python name, got {pair!r}")
        try:
            params[key] = yaml.safe_load(value)
        except yaml.YAMLError:
            raise InputError(f"--param {key}: cannot read the value {value!r}") from None
    return params


def parameter_table(notebook: Path) -> list[dict]:
    """The ``parameters`` cell of a notebook: name, default (as written) and comment, in order."""
    pm = _require("papermill")
    return [{"name": name, "default": info["default"], "help": info.get("help") or ""}
            for name, info in pm.inspect_notebook(str(notebook)).items()]


def declared_parameters(notebook: Path) -> dict:
    """The parameters a notebook's ``parameters`` cell declares, with their defaults."""
    return {row["name"]: row["default"] for row in parameter_table(notebook)}


def select_chapters(notebooks: list[Path], only, argument: str = "only") -> list[Path]:
    """The chapters named by ``only``: each name matches a chapter exactly or by unique prefix.

    ``argument`` is how the error messages name the choice (``--only`` on the command line).
    """
    if not only:
        return list(notebooks)
    stems = [nb.stem for nb in notebooks]
    chosen = []
    for name in only:
        exact = [nb for nb in notebooks if name in (nb.name, nb.stem)]
        match = exact or [nb for nb in notebooks if nb.stem.startswith(name)]
        if not match:
            raise InputError(f"{argument} {name!r} names no chapter; valid: {', '.join(stems)}")
        if len(match) > 1:
            raise InputError(f"{argument} {name!r} is ambiguous: it begins "
                             f"{', '.join(nb.stem for nb in match)}; valid: {', '.join(stems)}")
        chosen.extend(m for m in match if m not in chosen)
    return [nb for nb in notebooks if nb in chosen]


# --- what a record states ----------------------------------------------------------------

_ENVIRONMENT_SCRIPT = r"""
import json, os, platform, re, sys
from importlib import metadata

def version(name):
    try:
        return metadata.version(name)
    except metadata.PackageNotFoundError:
        return None

names = ["uavstudy"]
for req in metadata.requires("uavstudy") or []:
    if "extra ==" not in req:
        names.append(re.match(r"[A-Za-z0-9_.-]+", req).group(0))
names += ["papermill", "nbclient", "ipykernel", "jupyter_client"]
packages = {n: version(n) for n in names if version(n)}
blas = []
try:
    import numpy, threadpoolctl
    blas = [{k: info.get(k) for k in ("internal_api", "version", "architecture", "num_threads")}
            for info in threadpoolctl.threadpool_info() if info.get("user_api") == "blas"]
except Exception:
    pass
model = None
try:
    with open("/proc/cpuinfo") as fh:
        model = next((l.split(":", 1)[1].strip() for l in fh if l.startswith("model name")), None)
except OSError:
    pass
try:
    memory = round(os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES") / 2**30, 1)
except (ValueError, OSError, AttributeError):
    memory = None
print(json.dumps({
    "python": platform.python_version() + " (" + platform.python_implementation() + ")",
    "packages": packages,
    "blas": blas,
    "machine": {"platform": platform.platform(), "machine": platform.machine(),
                "processor": model or platform.processor() or None,
                "cpu_count": os.cpu_count(), "memory_gib": memory},
}))
"""


def _kernel_python(kernel: str = KERNEL) -> str:
    """The interpreter the notebooks' kernel runs (its kernelspec), or this one."""
    try:
        from jupyter_client.kernelspec import KernelSpecManager

        argv = KernelSpecManager().get_kernel_spec(kernel).argv
    except Exception:  # no such kernelspec: papermill will say so when it starts
        return sys.executable
    exe = argv[0] if argv else sys.executable
    if exe in ("python", "python3", "{python}"):
        return sys.executable
    return shutil.which(exe) or exe


def execution_environment(kernel: str = KERNEL) -> dict:
    """Python, packages, BLAS and machine, as seen by the interpreter of the kernel."""
    done = subprocess.run([_kernel_python(kernel), "-c", _ENVIRONMENT_SCRIPT],
                          capture_output=True, text=True)
    if done.returncode != 0:
        raise InputError(f"cannot read the kernel's environment: "
                         f"{(done.stderr.strip().splitlines() or ['no message'])[-1]}")
    return json.loads(done.stdout)


def git_state(root: Path) -> dict:
    """The commit of ``root`` and whether tracked files differ from it (None outside git)."""
    def git(*args):
        return subprocess.run(["git", "-C", str(root), *args], capture_output=True, text=True)

    try:
        head = git("rev-parse", "HEAD")
    except OSError:
        return {"commit": None, "worktree_clean": None}
    if head.returncode != 0:
        return {"commit": None, "worktree_clean": None}
    status = git("status", "--porcelain", "--untracked-files=no")
    return {"commit": head.stdout.strip(), "worktree_clean": not status.stdout.strip()}


def data_digests(data_dir: Path) -> dict:
    """SHA-256 of every file in ``data_dir`` (recursively), by path relative to it."""
    from ._io import sha256

    data_dir = Path(data_dir)
    if not data_dir.is_dir():
        return {}
    return {p.relative_to(data_dir).as_posix(): sha256(p)
            for p in sorted(data_dir.rglob("*")) if p.is_file() and p.name != "MANIFEST.json"
            and not any(part.startswith(".") for part in p.relative_to(data_dir).parts)}


def _record_execution(path: Path, record: dict) -> None:
    """Store ``record`` in the notebook's metadata (in place; the file is a temporary one)."""
    nbformat = _require("nbformat")
    nb = nbformat.read(str(path), as_version=4)
    nb.metadata[RECORD_KEY] = record
    nbformat.write(nb, str(path))


# --- running the notebooks ---------------------------------------------------------------

@contextlib.contextmanager
def _ipc_kernels():
    """A kernel manager class whose kernels talk over local sockets (IPC), not TCP.

    ipykernel warns at every start that a TCP kernel without CurveZMQ keys is
    unencrypted; local sockets in a private folder need no such warning.
    """
    from jupyter_client.manager import KernelManager

    folder = tempfile.mkdtemp(prefix="uavstudy-kernel-")

    class IPCKernelManager(KernelManager):
        def __init__(self, **kwargs):
            kwargs.setdefault("transport", "ipc")
            kwargs.setdefault("ip", os.path.join(folder, "kernel"))
            super().__init__(**kwargs)

    try:
        yield IPCKernelManager
    finally:
        shutil.rmtree(folder, ignore_errors=True)


def _literal(source: str):
    """The value of a default as written in a parameters cell, or the text if not a literal."""
    try:
        return ast.literal_eval(source)
    except (ValueError, SyntaxError):
        return source


def _outside_paths(declared: dict, root: Path) -> dict:
    """Defaults that are relative paths out of the study's folder, made absolute.

    A rerun runs in another folder, so ``../../shared/...`` would point elsewhere; the
    same file, named absolutely, is not a changed parameter.
    """
    fixed = {}
    for name, source in declared.items():
        value = _literal(source)
        if isinstance(value, str) and value.startswith("../"):
            target = (root / "notebooks" / value).resolve()
            if root not in target.parents:
                fixed[name] = str(target)
    return fixed


def _copy_book(root: Path, dest: Path) -> None:
    """Copy the book's pages, configuration, ``data/`` and rerun record into ``dest`` (not its
    notebooks, nor the package: the book documents the package that is installed)."""
    dest.mkdir(parents=True, exist_ok=True)
    if (root / RERUN_FILE).is_file():  # a rerun's student edition keeps its banner
        shutil.copy2(root / RERUN_FILE, dest / RERUN_FILE)
    if (root / "data").is_dir():
        shutil.copytree(root / "data", dest / "data", dirs_exist_ok=True,
                        ignore=shutil.ignore_patterns(".*"))
    ignore = shutil.ignore_patterns("__pycache__", ".*")
    for name in BOOK_FILES:
        source = root / name
        if source.is_dir():
            shutil.copytree(source, dest / name, ignore=ignore, dirs_exist_ok=True)
        elif source.is_file():
            shutil.copy2(source, dest / name)


def _prepare_rerun_folder(root: Path, out_dir: Path, log) -> dict:
    """Create the rerun folder (a copy of the book) or reopen one; return its rerun record."""
    own = [root / name for name in ("notebooks", "data", "book")]
    if out_dir == root or any(folder == out_dir or folder in out_dir.parents for folder in own):
        raise InputError(f"output folder {str(out_dir)!r} is inside the study's own record")
    marker = out_dir / RERUN_FILE
    if marker.is_file():
        log(f"rerun into {out_dir} (reusing it: earlier chapters and data are kept)")
        return json.loads(marker.read_text(encoding="utf-8"))
    if out_dir.exists() and any(out_dir.iterdir()):
        raise InputError(f"output folder {str(out_dir)!r} exists, is not empty and is not a "
                         f"rerun folder (no {RERUN_FILE}); choose a new or empty folder")
    (out_dir / "notebooks").mkdir(parents=True, exist_ok=True)
    for nb in chapter_notebooks(root):
        shutil.copy2(nb, out_dir / "notebooks" / nb.name)
    _copy_book(root, out_dir)
    log(f"rerun into {out_dir} (the committed notebooks are left as they are)")
    return {"schema_version": 1, "record": {"folder": str(root), **git_state(root)},
            "chapters": {}}


def reproduce(params: dict | None = None, out_dir=None, only=None, root=None,
              log=print) -> list[Path]:
    """Execute the chapter notebooks in order with papermill.

    Parameters
    ----------
    params : dict, optional
        Parameter overrides. Each must be declared by at least one chosen
        notebook; a notebook receives the ones it declares. With overrides the
        run happens in a rerun folder (``out_dir``, default ``reruns/<UTC time>``).
        When an override differs from its default, here or in an earlier run
        into the same folder, every chapter that declares :data:`RECORD_CHECKS`
        runs with it False (unless it is given): the assertions that guard the
        stored text hold for the record's inputs only.
    out_dir : path, optional
        A rerun folder: new, empty, or one an earlier rerun made (it is reused:
        its other chapters and data are kept). Without ``params`` the chosen
        chapters rerun there at their defaults.
    only : list of str, optional
        Chapters to run, each named exactly (file name or stem) or by a unique
        prefix (default: all, in run order, the summary last).
    root : path, optional
        The study's folder (default: found from the current directory).
    log : callable
        Progress messages.

    Returns
    -------
    list of Path
        The executed notebooks.
    """
    pm = _require("papermill")
    root = Path(root).resolve() if root else project_root()
    notebooks = select_chapters(chapter_notebooks(root), only)
    if not notebooks:
        raise InputError(f"no chapter notebooks in {root / 'notebooks'}")
    params = dict(params or {})
    declared = {nb: declared_parameters(nb) for nb in notebooks}
    valid = set().union(*map(set, declared.values()))
    unknown = sorted(set(params) - valid)
    if unknown:
        raise InputError(f"no chosen notebook declares parameter(s) {', '.join(unknown)}; "
                         f"valid: {', '.join(sorted(valid))}")

    rerun = None
    if params and out_dir is None:
        stamp = datetime.now(timezone.utc).strftime("%Y%m%dT%H%M%SZ")
        out_dir = root / "reruns" / stamp
    if out_dir is not None:
        out_dir = Path(out_dir).resolve()
        rerun = _prepare_rerun_folder(root, out_dir, log)
        work = out_dir / "notebooks"
    else:
        work = root / "notebooks"

    # Does this run, or an earlier one into the same folder, differ from the record?
    differs = any(k in declared[nb] and _literal(declared[nb][k]) != v
                  for nb in notebooks for k, v in params.items())
    if rerun is not None:
        differs = differs or any(c.get("parameters") for c in rerun["chapters"].values())

    state = git_state(root)
    environment = execution_environment()
    done = []
    total = len(notebooks)
    with _ipc_kernels() as kernel_manager:
        for number, nb in enumerate(notebooks, start=1):
            mine = {k: v for k, v in params.items() if k in declared[nb]}
            changed = {k: v for k, v in mine.items() if _literal(declared[nb][k]) != v}
            run_params = dict(mine)
            if rerun is not None:
                run_params = {**_outside_paths(declared[nb], root), **mine}
            if differs and RECORD_CHECKS in declared[nb] and RECORD_CHECKS not in params:
                run_params[RECORD_CHECKS] = False
            target = work / nb.name
            tmp = work / f".{nb.stem}.running.ipynb"
            shown = ", ".join(f"{k}={v!r}" for k, v in mine.items())
            log(f"[{number}/{total}] {nb.name}" + (f" with {shown}" if shown else ""))
            started = time.perf_counter()
            try:
                pm.execute_notebook(str(nb), str(tmp), parameters=run_params or None,
                                    kernel_name=KERNEL, cwd=str(work),
                                    progress_bar=sys.stderr.isatty(),
                                    kernel_manager_class=kernel_manager)
                _record_execution(tmp, {**state, "environment": environment,
                                        "data_sha256": data_digests(work.parent / "data")})
            except pm.PapermillExecutionError as exc:
                tmp.unlink(missing_ok=True)
                raise InputError(f"{nb.name} failed in cell {exc.exec_count}: {exc.ename}: "
                                 f"{str(exc.evalue).splitlines()[0] if exc.evalue else ''}"
                                 ) from None
            except BaseException:
                tmp.unlink(missing_ok=True)
                raise
            tmp.replace(target)  # a failed run never replaces the stored notebook
            log(f"      done in {time.perf_counter() - started:.1f} s")
            done.append(target)
            if rerun is not None:
                from ._io import write_text_atomic

                rerun["chapters"][nb.stem] = {
                    "parameters": changed,
                    "executed_at": datetime.now(timezone.utc).isoformat(timespec="seconds")}
                write_text_atomic(out_dir / RERUN_FILE, json.dumps(rerun, indent=2) + "\n")
    return done


# --- building the book -------------------------------------------------------------------

def built_html(root=None) -> Path | None:
    """The built HTML book of ``root`` (``_build/html``), or None if it is not built."""
    root = Path(root).resolve() if root else project_root()
    html = root / "_build" / "html"
    return html if (html / "index.html").is_file() else None


def _sphinx_build(source: Path, outdir: Path, builder: str, overrides: dict,
                  strict: bool) -> int:
    """Jupyter Book's Sphinx build of ``source`` into ``outdir`` (run in a fresh process)."""
    from jupyter_book.sphinx import build_sphinx

    confoverrides = {"external_toc_path": str(source / "_toc.yml"),
                     "latex_individualpages": False, **overrides}
    if strict:
        confoverrides["nitpicky"] = True
    result = build_sphinx(source, outdir, noconfig=True, path_config=str(source / "_config.yml"),
                          confoverrides=confoverrides, builder=builder,
                          warningiserror=strict, keep_going=strict)
    if isinstance(result, Exception):
        return 1
    return int(result or 0)


def _tex_missing() -> list[str]:
    return [tool for tool in ("latexmk", "xelatex") if shutil.which(tool) is None]


def build_book(root=None, strict: bool = True, *, student: bool = False, pdf: bool = False,
               log=print) -> Path:
    """Build the book with Jupyter Book 1 (execution off) and return what it made.

    Parameters
    ----------
    root : path, optional
        The book's folder: the study (default) or a rerun folder.
    strict : bool
        Warnings are errors, and references are checked (``-W -n --keep-going``).
    student : bool
        The student edition, into ``_build/student``: the HTML (``html/``) and the
        notebooks to hand out (``notebooks/``, with the ``data/`` they read). It is built
        from a copy of the book without solutions and instructor notes
        (:mod:`uavstudy.edition` says which cells and passages those are), so that no
        file of it (pages, downloads, search index) holds one.
    pdf : bool
        A PDF with Jupyter Book's LaTeX builder, into ``_build/latex``; needs
        a TeX installation (Debian: the packages of ``TEX_PACKAGES``).

    Returns
    -------
    Path
        The index page of the HTML book, or the PDF.
    """
    _require("jupyter_book")
    root = Path(root).resolve() if root else project_root()
    if pdf:
        missing = _tex_missing()
        if missing:
            raise InputError(f"--pdf needs a TeX installation ({', '.join(missing)} not found); "
                             f"on Debian: apt-get install {' '.join(TEX_PACKAGES)}")
        exe = Path(sys.executable).with_name("jupyter-book")
        cmd = [str(exe) if exe.exists() else "jupyter-book", "build", str(root),
               "--builder", "pdflatex"]
        if subprocess.run(cmd, cwd=root).returncode != 0:
            raise InputError("the PDF build failed; see the messages above")
        found = sorted((root / "_build" / "latex").glob("*.pdf"))
        if not found:
            raise InputError("the PDF build wrote no PDF; see the messages above")
        log(f"PDF built: {found[0]}")
        return found[0]
    if student:
        from .edition import EDITION_FOLDER, hand_out, strip_book

        edition, work = root / EDITION_FOLDER, root / "_build" / ".student"
        shutil.rmtree(work, ignore_errors=True)  # a new edition, built whole, from scratch
        try:
            _copy_book(root, work / "source")
            strip_book(work / "source", chapter_notebooks(root))
            _html_build(work / "source", work / "edition" / "html", {"hide_solutions": True},
                        strict, root)
            log(f"student edition built: {edition / 'html' / 'index.html'}; notebooks to "
                f"hand out: {hand_out(work / 'source', work / 'edition', edition)}")
        finally:
            shutil.rmtree(work, ignore_errors=True)
        return edition / "html" / "index.html"
    index = _html_build(root, root / "_build" / "html", {}, strict, root)
    log(f"book built: {index}")
    return index


def _html_build(source: Path, outdir: Path, overrides: dict, strict: bool, cwd: Path) -> Path:
    """The HTML build of ``source`` into ``outdir``, in a process of its own."""
    args = json.dumps({"source": str(source), "outdir": str(outdir), "builder": "html",
                       "overrides": overrides, "strict": strict})
    done = subprocess.run([sys.executable, "-m", "uavstudy.book", args], cwd=cwd)
    if done.returncode != 0:
        raise InputError(f"the book build failed (exit {done.returncode}); "
                         "see the messages above")
    return outdir / "index.html"


# --- the findings record -----------------------------------------------------------------

def write_findings(path, headlines, verdict_counts: dict, *, source: str = "") -> Path:
    """Write the findings record that the introduction's box renders (``{findings}``).

    Parameters
    ----------
    path : path
        The JSON file (conventionally ``data/results/findings.json``).
    headlines : list of str
        Five or six headline results, each one sentence of MyST text whose numbers
        come from the computation (format them where they are computed).
    verdict_counts : dict
        Count of claims per verdict: ``reproduced``, ``not reproduced``,
        ``not determinable`` (missing verdicts count 0).
    source : str
        What wrote the record (a notebook name), stated in the record.

    Returns
    -------
    Path
    """
    from ._io import write_text_atomic

    headlines = list(headlines)
    if not 1 <= len(headlines) <= 8 or not all(isinstance(h, str) and h.strip()
                                                for h in headlines):
        raise InputError("headlines must be 1 to 8 non-empty strings")
    unknown = sorted(set(verdict_counts) - set(FINDINGS_VERDICTS))
    if unknown:
        raise InputError(f"verdict_counts has unknown verdict(s) {', '.join(unknown)}; valid: "
                         f"{', '.join(FINDINGS_VERDICTS)}")
    counts = {}
    for verdict in FINDINGS_VERDICTS:
        value = verdict_counts.get(verdict, 0)
        if isinstance(value, bool) or not isinstance(value, numbers.Integral) or value < 0:
            raise InputError(f"verdict_counts[{verdict!r}] must be an integer >= 0, got {value!r}")
        counts[verdict] = int(value)
    record = {"schema_version": 1, "source": source, "verdict_counts": counts,
              "headlines": [h.strip() for h in headlines]}
    Path(path).parent.mkdir(parents=True, exist_ok=True)
    return write_text_atomic(path, json.dumps(record, indent=2) + "\n")


def _main(argv) -> int:
    """``python -m uavstudy.book '{json}'``: one Sphinx build in a process of its own."""
    args = json.loads(argv[0])
    return _sphinx_build(Path(args["source"]), Path(args["outdir"]), args["builder"],
                         args["overrides"], args["strict"])


if __name__ == "__main__":  # pragma: no cover - run by build_book in a subprocess
    sys.exit(_main(sys.argv[1:]))
