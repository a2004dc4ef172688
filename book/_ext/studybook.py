"""The uavstudy book's own Sphinx extension.

What the book needs beyond Jupyter Book 1 and its extensions:

* **Offline pages.** sphinx-thebe puts a script on every page that names a
  remote copy of thebe; the book never launches thebe, so that script and its
  loader are left out of every page (``html-page-context``).
* **Exercises.** Every solution is folded (a dropdown) in the teacher's
  edition. In the student edition (sphinx-exercise's ``hide_solutions``) the
  gated solutions (``solution-start`` ... ``solution-end`` around executed
  code cells) are removed with everything between their two markers:
  sphinx-exercise 1.2 drops only the opening marker there; so are the
  instructor sections. ``uavstudy book --student`` builds from sources that
  hold neither (:mod:`uavstudy.edition`); this is the second guard, for the
  pages.
* **A rerun's banner.** A book built in a rerun folder (``rerun.json`` beside
  its ``_config.yml``, written by ``uavstudy reproduce``) carries, on every
  page, a banner naming the parameters that differ from the record.
* **Records rendered as tables.** ``execution-times``,
  ``execution-environment`` and ``data-manifest`` render what ``uavstudy
  reproduce`` stored in each notebook's metadata and ``data/MANIFEST.json``;
  ``findings`` renders the headline record that chapter 8 writes.
* **The API reference.** ``api-module`` documents a module's public names (its
  ``__all__``) after an autosummary table of them; a docstring's reference to a uavstudy
  object by its defining module's path resolves to where that object is documented.

For chapter authors, in a notebook's Markdown cells:

* an exercise: ``{exercise} Title`` with ``:label: ex-name`` and its text;
* its solution, written out: ``{solution} ex-name`` with the text;
* a solution that runs: a Markdown cell ``{solution-start} ex-name``, then
  ordinary code cells (executed by papermill, checked by nbval), then a
  Markdown cell ``{solution-end}``;
* notes for instructors only, in a page or a chapter: a section labelled
  ``(instructor-...)=`` (``(instructor-notes)=`` right above ``## Instructor
  notes``), left out of the student edition down to the next heading of its
  level;
* the findings box (the introduction): ``{findings} ../data/results/findings.json``,
  a record written by :func:`uavstudy.book.write_findings`.
"""
from __future__ import annotations

import hashlib
import html
import json
from pathlib import Path

from docutils import nodes
from docutils.parsers.rst import directives
from docutils.statemachine import StringList
from sphinx import addnodes
from sphinx.transforms import SphinxTransform
from sphinx.util import logging
from sphinx.util.docutils import SphinxDirective

logger = logging.getLogger(__name__)

#: The metadata key under which ``uavstudy reproduce`` records an execution.
RECORD_KEY = "uavstudy"
#: The verdicts of the reproduction summary, in the order the findings box gives them.
VERDICT_ORDER = ("reproduced", "not reproduced", "not determinable")


# --- offline pages ---------------------------------------------------------------------

def _is_thebe_script(script) -> bool:
    filename = getattr(script, "filename", None) or ""
    body = (getattr(script, "attributes", None) or {}).get("body", "")
    return filename.endswith("sphinx-thebe.js") or "THEBE_JS_URL" in body


def drop_thebe_scripts(app, pagename, templatename, context, doctree) -> None:
    """Leave sphinx-thebe's scripts out of the page: the book never launches thebe."""
    scripts = context.get("script_files")
    if scripts:
        context["script_files"] = [s for s in scripts if not _is_thebe_script(s)]


# --- exercises ---------------------------------------------------------------------------

class hidden_solution_marker(nodes.Element):
    """Where a gated solution began, in a build that leaves solutions out."""


def _solution_start_directive():
    from sphinx_exercise.directive import SolutionStartDirective

    class SolutionStart(SolutionStartDirective):
        """``solution-start`` that leaves a marker where the solution is hidden."""

        def run(self):
            made = super().run()
            if self.env.app.config.hide_solutions:
                return [hidden_solution_marker()]
            return made

    return SolutionStart


class RemoveHiddenSolutions(SphinxTransform):
    """Remove each hidden gated solution: its marker, what follows it, and its end marker.

    Runs before sphinx-exercise merges the gated solutions (priority 10).
    """

    default_priority = 5

    def apply(self, **kwargs) -> None:
        from sphinx_exercise.nodes import solution_end_node

        for marker in list(self.document.findall(hidden_solution_marker)):
            parent = marker.parent
            start = parent.index(marker)
            end = next((i for i in range(start, len(parent.children))
                        if isinstance(parent.children[i], solution_end_node)), None)
            if end is None:
                logger.warning("solution-start without a solution-end after it", location=marker)
                parent.remove(marker)
                continue
            for child in parent.children[start:end + 1]:
                parent.remove(child)


class RemoveInstructorSections(SphinxTransform):
    """In the student edition, remove every section labelled ``instructor-...``, with its
    labels, before the labels and the contents are collected."""

    default_priority = 300  # after docutils moves a label onto its section (260)

    def apply(self, **kwargs) -> None:
        if not self.config.hide_solutions:
            return
        from uavstudy.edition import INSTRUCTOR_LABEL

        for section in list(self.document.findall(nodes.section)):
            if section.parent is None or not any(
                    name.startswith(INSTRUCTOR_LABEL) for name in section["names"]):
                continue
            for inner in section.findall(nodes.section):
                for name in inner["names"]:
                    self.document.nameids.pop(name, None)
                    self.document.nametypes.pop(name, None)
            section.parent.remove(section)


def fold_solutions(app, doctree, docname) -> None:
    """Every solution is a dropdown, folded until the reader opens it."""
    if not app.config.uavstudy_fold_solutions:
        return
    from sphinx_exercise.nodes import solution_node

    for node in doctree.findall(solution_node):
        if "dropdown" not in node["classes"]:
            node["classes"].append("dropdown")


# --- a rerun's banner --------------------------------------------------------------------

def read_rerun(srcdir) -> dict | None:
    """The rerun record of a book folder, or None for the study's own record."""
    path = Path(srcdir) / "rerun.json"
    if not path.is_file():
        return None
    return json.loads(path.read_text(encoding="utf-8"))


def _value(value) -> str:
    return json.dumps(value) if not isinstance(value, str) else repr(value)


def rerun_banner(rerun: dict) -> str:
    """The banner's HTML: the chapters that were rerun and their parameters that differ."""
    parts = []
    for chapter, info in sorted(rerun.get("chapters", {}).items()):
        changed = info.get("parameters", {})
        shown = ", ".join(f"{k} = {_value(v)}" for k, v in sorted(changed.items()))
        parts.append(f"<b>{html.escape(chapter)}</b> "
                     + (f"with {html.escape(shown)}" if shown else "at the record's parameters"))
    if not parts:
        return "A rerun folder whose chapters have not run yet."
    return ("A rerun, not the study's record. Rerun: " + "; ".join(parts)
            + ". Every other chapter shows the record.")


STUDENT_BANNER = "Student edition: the exercises' solutions are left out."


def add_rerun_banner(app, config) -> None:
    """Announce on every page a rerun (its changed parameters) or the student edition."""
    parts = []
    rerun = read_rerun(app.srcdir)
    if rerun is not None:
        parts.append(rerun_banner(rerun))
    if config.hide_solutions:
        parts.append(STUDENT_BANNER)
    if not parts:
        return
    options = dict(config.html_theme_options or {})
    options["announcement"] = " ".join(parts)
    config.html_theme_options = options


# --- tables from the records -------------------------------------------------------------

def _table(headers, rows, classes=()) -> nodes.table:
    table = nodes.table(classes=["uavstudy-record", *classes])
    group = nodes.tgroup(cols=len(headers))
    table += group
    for _ in headers:
        group += nodes.colspec(colwidth=1)
    head = nodes.thead()
    group += head
    head += _row(headers)
    body = nodes.tbody()
    group += body
    for row in rows:
        body += _row(row)
    return table


def _row(cells) -> nodes.row:
    row = nodes.row()
    for cell in cells:
        entry = nodes.entry()
        if isinstance(cell, nodes.Node):
            entry += cell if isinstance(cell, nodes.paragraph) else nodes.paragraph("", "", cell)
        else:
            entry += nodes.paragraph(text=str(cell))
        row += entry
    return row


def _doc_link(docname: str) -> nodes.Node:
    ref = addnodes.pending_xref("", refdomain="std", reftype="doc", reftarget="/" + docname,
                                refexplicit=False, refwarn=True)
    ref += nodes.inline(text=docname)
    return ref


def _sha256(path: Path) -> str:
    digest = hashlib.sha256()
    with open(path, "rb") as handle:
        for block in iter(lambda: handle.read(1 << 20), b""):
            digest.update(block)
    return digest.hexdigest()


class _RecordDirective(SphinxDirective):
    """Shared reading of the chapter notebooks' execution records."""

    has_content = False

    def notebooks(self):
        """(docname, path, metadata) of every notebook page of the book, in file order."""
        found = []
        for docname in sorted(self.env.found_docs):
            path = Path(self.env.doc2path(docname))
            if path.suffix != ".ipynb":
                continue
            self.env.note_dependency(str(path))
            try:
                metadata = json.loads(path.read_text(encoding="utf-8")).get("metadata", {})
            except (OSError, ValueError) as exc:
                logger.warning(f"cannot read {path}: {exc}", location=self.get_location())
                metadata = {}
            found.append((docname, path, metadata))
        return found

    def manifest(self):
        path = Path(self.env.srcdir) / "data" / "MANIFEST.json"
        if not path.is_file():
            return path, None
        self.env.note_dependency(str(path))
        return path, json.loads(path.read_text(encoding="utf-8"))


class ExecutionTimes(_RecordDirective):
    """A table: each chapter's execution (when, how long, at which commit, with what)."""

    def run(self):
        _, manifest = self.manifest()
        wanted = {e["file"]: e["sha256"] for e in manifest or []}
        rows, total = [], 0.0
        for docname, _path, meta in self.notebooks():
            pm = meta.get("papermill", {})
            record = meta.get(RECORD_KEY, {})
            duration = pm.get("duration")
            total += duration or 0.0
            start = (pm.get("start_time") or "")[:19].replace("T", " ")
            commit = record.get("commit")
            commit_text = "not recorded" if not record else (
                "not a git checkout" if not commit else
                commit[:12] + ("" if record.get("worktree_clean", True) else " + local changes"))
            changed = pm.get("parameters") or {}
            params = ", ".join(f"{k} = {_value(v)}" for k, v in sorted(changed.items()))
            data = record.get("data_sha256")
            if data is None:
                data_text = "not recorded"
            else:
                checked = [name for name in data if name in wanted]
                if not checked:
                    data_text = "no file of the manifest"
                elif all(wanted[name] == data[name] for name in checked):
                    data_text = "as in the manifest"
                else:
                    data_text = "differs from the manifest"
            rows.append([_doc_link(docname), start or "unknown",
                         f"{duration:.1f}" if duration is not None else "unknown",
                         commit_text, params or "defaults", data_text])
        rows.append([nodes.strong(text="all chapters"), "", f"{total:.1f}", "", "", ""])
        return [_table(["chapter", "started (UTC)", "time (s)", "commit", "parameters",
                        "data it read"], rows)]


class ExecutionEnvironment(_RecordDirective):
    """Tables of the environment that executed the record, as each notebook stored it."""

    def run(self):
        groups: dict[str, list] = {}
        missing, pythons = [], set()
        for docname, _path, meta in self.notebooks():
            env = meta.get(RECORD_KEY, {}).get("environment")
            if env is None:
                missing.append(docname)
                version = meta.get("language_info", {}).get("version")
                if version:
                    pythons.add(version)
                continue
            groups.setdefault(json.dumps(env, sort_keys=True), []).append(docname)
        out = []
        if missing:
            text = ("These chapters were executed before the record kept its environment, so "
                    "it is not stated here: " + ", ".join(missing) + ". Their notebooks name "
                    "only the kernel's Python: " + (", ".join(sorted(pythons)) or "unknown")
                    + ". Running ")
            note = nodes.note()
            command = nodes.literal(text="uavstudy reproduce")
            note += nodes.paragraph("", "", nodes.Text(text), command,
                                    nodes.Text(" records the rest."))
            out.append(note)
        for key, docnames in groups.items():
            env = json.loads(key)
            if len(groups) > 1 or missing:
                out.append(nodes.paragraph(text="Executed in this environment: "
                                           + ", ".join(docnames) + "."))
            machine = env.get("machine", {})
            rows = [["Python", env.get("python", "unknown")],
                    ["platform", machine.get("platform", "unknown")],
                    ["processor", machine.get("processor") or machine.get("machine", "unknown")],
                    ["CPUs", machine.get("cpu_count", "unknown")],
                    ["memory (GiB)", machine.get("memory_gib", "unknown")]]
            for lib in env.get("blas", []):
                rows.append([f"BLAS ({lib.get('internal_api', '?')})",
                             f"{lib.get('version', '?')}, {lib.get('architecture', '?')}, "
                             f"{lib.get('num_threads', '?')} threads"])
            out.append(_table(["", "value"], rows))
            packages = sorted(env.get("packages", {}).items())
            out.append(_table(["package", "version"], [[n, v] for n, v in packages]))
        return out


class DataManifest(_RecordDirective):
    """The data manifest, with each file checked against the one beside this book."""

    def run(self):
        path, manifest = self.manifest()
        if manifest is None:
            logger.warning(f"no data manifest at {path}", location=self.get_location())
            return []
        rows = []
        for entry in manifest:
            data = path.parent / entry["file"]
            if data.is_file():
                self.env.note_dependency(str(data))
                state = "matches" if _sha256(data) == entry["sha256"] else "differs"
            else:
                state = "missing"
            rows.append([nodes.literal(text=entry["file"]), entry.get("generator", ""),
                         entry.get("seed", ""), entry.get("n_uavs", ""),
                         nodes.literal(text=entry["sha256"]), state])
        return [_table(["file", "generator", "seed", "UAVs", "SHA-256", "file in this book"],
                       rows, classes=["uavstudy-manifest"])]


# --- the findings box --------------------------------------------------------------------

class Findings(SphinxDirective):
    """A box with the study's headline results, from the JSON record chapter 8 writes.

    Usage: ``{findings} ../data/results/findings.json`` (path relative to the page).
    """

    required_arguments = 1
    has_content = False
    option_spec = {"title": directives.unchanged}

    def run(self):
        _, path = self.env.relfn2path(self.arguments[0])
        path = Path(path)
        self.env.note_dependency(str(path))
        try:
            record = json.loads(path.read_text(encoding="utf-8"))
            counts = record["verdict_counts"]
            headlines = list(record["headlines"])
        except (OSError, ValueError, KeyError, TypeError) as exc:
            logger.warning(f"findings: cannot read {self.arguments[0]}: {exc}",
                           location=self.get_location())
            return []
        box = nodes.admonition(classes=["findings", "important"])
        box += nodes.title(text=self.options.get("title", "What the study finds"))
        total = sum(counts.get(v, 0) for v in VERDICT_ORDER)
        summary = ", ".join(f"**{counts.get(v, 0)}** {v}" for v in VERDICT_ORDER)
        lines = [f"Of the paper's {total} claims: {summary}.", ""]
        if headlines and headlines[0].startswith(f"Of the paper's {total} claims"):
            lines = []  # the record's first headline states the counts itself
        lines += [f"- {text}" for text in headlines]
        self.state.nested_parse(StringList(lines, source=str(path)), self.content_offset, box)
        return [box]


# --- the API reference -------------------------------------------------------------------

class ApiModule(SphinxDirective):
    """A module's reference page body: a summary table of its public names, then each one.

    Usage, inside ``{eval-rst}``: ``.. api-module:: uavstudy.data``. The names are the
    module's ``__all__``; ``automodule`` documents its classes and functions, and the
    constants it re-exports (which carry no doc comment there) get an ``autodata`` entry.
    A package's public modules follow, each with the first line of its docstring (and a
    ``py:module`` target, so that ``:mod:`` references to them resolve). A module that
    has its own ``api-module`` is named in ``:documented:`` (space-separated) and listed
    without a second target.
    """

    required_arguments = 1
    has_content = False
    option_spec = {"documented": directives.unchanged}

    def run(self):
        import importlib
        import inspect

        from sphinx.pycode import ModuleAnalyzer, PycodeError

        name = self.arguments[0]
        try:
            module = importlib.import_module(name)
        except ImportError as exc:
            logger.warning(f"api-module: cannot import {name}: {exc}",
                           location=self.get_location())
            return []
        public = [n for n in getattr(module, "__all__", []) if not n.startswith("_")]
        try:
            commented = {attr for (_, attr) in ModuleAnalyzer.for_module(name).find_attr_docs()}
        except PycodeError:
            commented = set()
        constants = [n for n in public if n not in commented and not (
            inspect.isclass(getattr(module, n)) or inspect.isroutine(getattr(module, n))
            or inspect.ismodule(getattr(module, n)))]
        submodules = []
        if hasattr(module, "__path__"):
            import pkgutil

            submodules = [f"{name}.{info.name}" for info in pkgutil.iter_modules(module.__path__)
                          if not info.name.startswith("_")]
        lines = [f".. currentmodule:: {name}", "", ".. autosummary::", "   :nosignatures:", ""]
        lines += [f"   {n}" for n in public]
        lines += ["", ".. container:: api-reference", "",
                  f"   .. automodule:: {name}", "      :members:", "      :imported-members:",
                  "      :undoc-members:", "      :show-inheritance:", ""]
        for n in constants:
            value = getattr(module, n)
            shown = repr(value)
            lines += [f"   .. autodata:: {name}.{n}"]
            if len(shown) > 80:
                size = f" of {len(value)}" if hasattr(value, "__len__") else ""
                lines += ["      :no-value:", f"      :annotation: : {type(value).__name__}{size}"]
            lines.append("")
        box = nodes.container(classes=["api-module"])
        self.state.nested_parse(StringList(lines, source=name), self.content_offset, box)
        if submodules:
            box += self.module_list(submodules, set(self.options.get("documented", "").split()))
        return box.children

    def module_list(self, submodules, documented=frozenset()):
        """The package's modules, each a ``py:module`` target with its docstring's first line."""
        import importlib

        out = [nodes.rubric(text="Its modules")]
        items = nodes.bullet_list()
        for sub in submodules:
            target = nodes.container()
            if sub not in documented:
                self.state.nested_parse(StringList([f".. py:module:: {sub}"], source=sub),
                                        self.content_offset, target)
            try:
                doc = (importlib.import_module(sub).__doc__ or "").strip().splitlines()
            except ImportError:
                doc = []
            item = nodes.list_item()
            para = nodes.paragraph("", "", nodes.literal(text=sub))
            if doc:
                para += nodes.Text(": " + doc[0])
            item += target.children
            item += para
            items += item
        out.append(items)
        return out


def _import_path(path: str):
    """The object a dotted Python path names, or None."""
    import importlib

    parts = path.split(".")
    for cut in range(len(parts), 0, -1):
        try:
            obj = importlib.import_module(".".join(parts[:cut]))
        except ImportError:
            continue
        try:
            for attr in parts[cut:]:
                obj = getattr(obj, attr)
        except AttributeError:
            return None
        return obj
    return None


_PLAIN = (int, float, complex, str, bytes, bool, type(None))


def resolve_by_identity(app, env, node, contnode):
    """Resolve a reference to a uavstudy object by what it *is*, not by its spelling.

    The reference pages document the public names where users import them
    (``uavstudy.prediction.regression_metrics``); a docstring may name the same object
    where it is defined (``uavstudy.prediction.metrics.regression_metrics``) or by a
    name relative to its own module (``STOP_REASONS``). Both mean one Python object: the
    reference goes to the page that documents that object. Anything else stays broken.
    """
    if node.get("refdomain") != "py":
        return None
    target = node["reftarget"].lstrip(".~")
    module, cls = node.get("py:module"), node.get("py:class")
    candidates = [target] if target.startswith("uavstudy.") else []
    if module and module.startswith("uavstudy"):
        context = _import_path(f"{module}.{cls}") if cls else None
        defining = getattr(context, "__module__", None)
        for base in filter(None, (f"{module}.{cls}" if cls else None, module,
                                  f"{defining}.{cls}" if defining and cls else None, defining)):
            candidates.append(f"{base}.{target}")
    wanted = [obj for obj in map(_import_path, candidates)
              if obj is not None and not isinstance(obj, _PLAIN)]
    domain = env.get_domain("py")
    if not wanted:
        return _unique_by_name(app, domain, node, contnode, target)
    cache = getattr(app, "_uavstudy_objects", None)
    if cache is None:
        cache = app._uavstudy_objects = {}
    for name, entry in domain.objects.items():
        if not name.startswith("uavstudy.") or entry.aliased:
            continue
        if name not in cache:
            cache[name] = _import_path(name)
        if any(cache[name] is obj for obj in wanted):
            from sphinx.util.nodes import make_refnode

            return make_refnode(app.builder, node["refdoc"], entry.docname, entry.node_id,
                                contnode, name)
    return _unique_by_name(app, domain, node, contnode, target)


def _unique_by_name(app, domain, node, contnode, target):
    """A short name (``Trajectories``, ``InputError``) that exactly one documented uavstudy
    object ends with."""
    if "." in target:
        return None
    found = [(name, entry) for name, entry in domain.objects.items()
             if name.startswith("uavstudy") and name.rsplit(".", 1)[-1] == target
             and not entry.aliased]
    if len({id(_import_path(name)) for name, _ in found}) != 1:
        return None
    from sphinx.util.nodes import make_refnode

    name, entry = found[0]
    return make_refnode(app.builder, node["refdoc"], entry.docname, entry.node_id, contnode, name)


def add_static_files(app, config) -> None:
    """The book's stylesheet (book/_ext/static/studybook.css)."""
    config.html_static_path = [*config.html_static_path, str(Path(__file__).parent / "static")]


def setup(app):
    app.setup_extension("sphinx_exercise")
    app.setup_extension("architecture")  # the layers figure and the modules table
    app.connect("config-inited", add_static_files)
    app.add_css_file("studybook.css")
    app.add_config_value("uavstudy_fold_solutions", True, "env")
    app.add_node(hidden_solution_marker)
    app.add_directive("solution-start", _solution_start_directive(), override=True)
    app.add_transform(RemoveHiddenSolutions)
    app.add_transform(RemoveInstructorSections)
    app.connect("doctree-resolved", fold_solutions)
    app.connect("html-page-context", drop_thebe_scripts)
    app.connect("config-inited", add_rerun_banner)
    app.add_directive("execution-times", ExecutionTimes)
    app.add_directive("execution-environment", ExecutionEnvironment)
    app.add_directive("data-manifest", DataManifest)
    app.add_directive("findings", Findings)
    app.add_directive("api-module", ApiModule)
    app.connect("missing-reference", resolve_by_identity)
    return {"version": "1", "parallel_read_safe": True, "parallel_write_safe": True}
