"""Running the book: papermill executions and the Jupyter Book build (SPEC section 4).

``uavstudy reproduce`` executes every chapter notebook in order with its
default parameters, in place: the stored outputs are the study's record.
With parameters, the chapters run on copies in a separate folder (their own
``data/`` included), so a custom run never overwrites the committed record.
"""
from __future__ import annotations

import shutil
import subprocess
import sys
import time
from datetime import datetime, timezone
from pathlib import Path

from ._checks import InputError

__all__ = ["project_root", "chapter_notebooks", "parse_params", "declared_parameters",
           "reproduce", "build_book"]

KERNEL = "python3"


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
    """The chapter notebooks in book order (``notebooks/NN_*.ipynb``)."""
    return sorted((root / "notebooks").glob("[0-9][0-9]_*.ipynb"))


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


def declared_parameters(notebook: Path) -> dict:
    """The parameters a notebook's ``parameters`` cell declares, with their defaults."""
    pm = _require("papermill")
    return {name: info["default"] for name, info in pm.inspect_notebook(str(notebook)).items()}


def _select(notebooks: list[Path], only) -> list[Path]:
    if not only:
        return notebooks
    chosen = []
    for name in only:
        match = [nb for nb in notebooks if name in (nb.name, nb.stem) or nb.stem.startswith(name)]
        if not match:
            raise InputError(f"no chapter notebook {name!r}; valid: {', '.join(nb.stem for nb in notebooks)}")
        chosen.extend(m for m in match if m not in chosen)
    return [nb for nb in notebooks if nb in chosen]


def reproduce(params: dict | None = None, out=None, only=None, root=None, log=print) -> list[Path]:
    """Execute the chapter notebooks in order with papermill.

    Parameters
    ----------
    params : dict, optional
        Parameter overrides. Each must be declared by at least one chosen
        notebook; a notebook receives the ones it declares. With overrides the
        run happens in ``out`` (default ``reruns/<UTC time>``), on copies.
    out : path, optional
        Folder for a custom run; must not exist yet or be empty.
    only : list of str, optional
        Notebook names or stems to run (default: all, in book order).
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
    notebooks = _select(chapter_notebooks(root), only)
    if not notebooks:
        raise InputError(f"no chapter notebooks in {root / 'notebooks'}")
    params = dict(params or {})
    declared = {nb: declared_parameters(nb) for nb in notebooks}
    unknown = sorted(set(params) - set().union(*map(set, declared.values())))
    if unknown:
        valid = ", ".join(sorted(set().union(*map(set, declared.values()))))
        raise InputError(f"no chosen notebook declares parameter(s) {', '.join(unknown)}; valid: {valid}")
    if out is not None and not params:
        raise InputError("--out is for runs with --param; a run at the defaults updates the record in place")

    if params:
        stamp = datetime.now(timezone.utc).strftime("%Y%m%dT%H%M%SZ")
        out = Path(out) if out is not None else root / "reruns" / stamp
        if out.exists() and any(out.iterdir()):
            raise InputError(f"output folder {str(out)!r} exists and is not empty")
        (out / "notebooks").mkdir(parents=True, exist_ok=True)
        if (root / "data").is_dir():
            shutil.copytree(root / "data", out / "data", dirs_exist_ok=True)
        log(f"custom run into {out} (the committed notebooks are left as they are)")
        work = out / "notebooks"
    else:
        work = root / "notebooks"

    done = []
    total = len(notebooks)
    for number, nb in enumerate(notebooks, start=1):
        mine = {k: v for k, v in params.items() if k in declared[nb]}
        target = work / nb.name
        tmp = work / f".{nb.stem}.running.ipynb"
        shown = ", ".join(f"{k}={v!r}" for k, v in mine.items())
        log(f"[{number}/{total}] {nb.name}" + (f" with {shown}" if shown else ""))
        started = time.perf_counter()
        try:
            pm.execute_notebook(str(nb), str(tmp), parameters=mine or None, kernel_name=KERNEL,
                                cwd=str(work), progress_bar=sys.stderr.isatty())
        except pm.PapermillExecutionError as exc:
            tmp.unlink(missing_ok=True)
            raise InputError(f"{nb.name} failed in cell {exc.exec_count}: {exc.ename}: "
                             f"{str(exc.evalue).splitlines()[0] if exc.evalue else ''}") from None
        except BaseException:
            tmp.unlink(missing_ok=True)
            raise
        tmp.replace(target)  # a failed run never replaces the stored notebook
        log(f"      done in {time.perf_counter() - started:.1f} s")
        done.append(target)
    return done


def build_book(root=None, strict: bool = True) -> Path:
    """Build the HTML book with Jupyter Book 1 (execution off) and return its index page.

    With ``strict`` (default) warnings are errors: ``jupyter-book build . -W -n --keep-going``.
    """
    _require("jupyter_book")
    root = Path(root).resolve() if root else project_root()
    exe = Path(sys.executable).with_name("jupyter-book")
    cmd = [str(exe) if exe.exists() else "jupyter-book", "build", str(root)]
    if strict:
        cmd += ["-W", "-n", "--keep-going"]
    done = subprocess.run(cmd, cwd=root)
    if done.returncode != 0:
        raise InputError(f"the book build failed (exit {done.returncode}); see the messages above")
    index = root / "_build" / "html" / "index.html"
    print(f"book built: {index}")
    return index
