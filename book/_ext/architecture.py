"""The architecture page's figure and table, drawn from the package's import graph at build time.

``.. uavstudy-layers::`` draws the layers of the import-linter contract in
``pyproject.toml`` (one band each, top to bottom) with one box per top-level
package or module, and one arrow for every pair of them that import each other,
found by grimp from the source (module level and inside functions alike). The figure is
a PNG drawn by matplotlib and written into the page itself (a ``data:`` image), so the
build needs no network and no graphviz. ``.. uavstudy-modules::`` tables every module of
the package by layer: where each concept lives, with the first line of its docstring and
its length.

Both describe the package the build imports, so the contract is read from that package's
own source tree (the ``pyproject.toml`` beside it), not from the book's folder: a rerun
folder or the student edition's source is a copy of the pages, not of the package, and a
contract read from elsewhere than the graph could disagree with it. Only a package
installed without its source tree (a wheel) falls back on the book folder's file.
"""
from __future__ import annotations

import base64
import io
import re
from pathlib import Path

from docutils import nodes
from sphinx.util.docutils import SphinxDirective

PACKAGE = "uavstudy"


class ContractNotFound(Exception):
    """No ``pyproject.toml`` of the package, beside it or in the book's folder."""


def _project_file(folder: Path):
    """``folder/pyproject.toml`` and its configuration, if it is the package's project."""
    import tomllib

    path = folder / "pyproject.toml"
    if not path.is_file():
        return None
    config = tomllib.loads(path.read_text(encoding="utf-8"))
    if config.get("project", {}).get("name") != PACKAGE:
        return None
    return path, config


def contract_source(srcdir=None) -> tuple:
    """The ``pyproject.toml`` that holds the package's contracts, and its configuration.

    The file beside the package the build imports (its source tree, as an editable install
    or a checkout has it); else ``srcdir``'s, the book's folder.
    """
    import importlib.util

    spec = importlib.util.find_spec(PACKAGE)
    tried = []
    if spec is not None and spec.origin:
        tried.append(Path(spec.origin).resolve().parents[1])
    if srcdir is not None:
        tried.append(Path(srcdir))
    for folder in tried:
        found = _project_file(folder)
        if found is not None:
            return found
    raise ContractNotFound(
        f"no pyproject.toml of {PACKAGE} in {' or '.join(map(str, tried))}; the architecture "
        f"page reads the package's import contract from its source tree (pip install -e .)")


def contract_layers(srcdir=None) -> list:
    """The layers of the ``layers`` contract, top first: each a list of (name, optional)."""
    _, config = contract_source(srcdir)
    contract = next(c for c in config["tool"]["importlinter"]["contracts"] if c["id"] == "layers")
    out = []
    for layer in contract["layers"]:
        names = [t.strip() for t in re.split(r"[|:]", layer)]
        out.append([(n.strip("()"), n.startswith("(")) for n in names])
    return out


def package_edges() -> tuple:
    """The top-level modules of the package and which import which (grimp, every import)."""
    import grimp

    graph = grimp.build_graph(PACKAGE, cache_dir=None)
    top = {m: m.split(".")[1] for m in graph.modules if m.count(".") >= 1}
    edges = set()
    for module, a in top.items():
        for other in graph.find_modules_directly_imported_by(module):
            b = top.get(other)
            if b is not None and b != a:
                edges.add((a, b))
    return sorted(set(top.values())), edges


def _rows(layers, present):
    """Rows to draw: the two base layers as one band."""
    rows = [[(n, opt) for n, opt in layer if n != "__main__"] for layer in layers]
    base = [n for layer in layers[-2:] for n in layer]
    rows = rows[:-2] + [base]
    return [[(n, opt, n in present) for n, opt in row] for row in rows if row]


# where a lone box of a row sits, so that long arrows do not run through the boxes between
_X = {"cli": 0.5, "__main__": 0.5, "book": 0.3, "edition": 0.14, "reproduction": 0.62,
      "studies": 0.4, "takeoff": 0.8, "sweep": 0.56, "data": 0.35}


def draw(layers, present, edges) -> bytes:
    """The figure, PNG bytes."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.patches import FancyArrowPatch, FancyBboxPatch

    rows = _rows(layers, present)
    height = 0.72 * len(rows) + 0.3
    fig, ax = plt.subplots(figsize=(8.0, height), dpi=150)
    ax.set_xlim(0, 1)
    ax.set_ylim(-0.6, len(rows) - 0.4)
    ax.axis("off")
    where, row_of = {}, {}
    for r, row in enumerate(rows):
        y = len(rows) - 1 - r
        ax.axhspan(y - 0.42, y + 0.42, color="0.96" if r % 2 else "0.91", zorder=0, lw=0)
        width = min(0.2, 0.94 / len(row) - 0.012)
        for i, (name, optional, here) in enumerate(row):
            x = _X.get(name, (i + 0.5) / len(row))
            where[name], row_of[name] = (x, y, width), r
            style = dict(fc="white", ec="0.2", lw=1.0)
            if optional and not here:
                style = dict(fc="white", ec="0.45", lw=1.0, ls="--")
            ax.add_patch(FancyBboxPatch((x - width / 2, y - 0.2), width, 0.4,
                                        boxstyle="round,pad=0.01,rounding_size=0.04",
                                        zorder=2, **style))
            label = name + (" (to come)" if optional and not here else "")
            ax.text(x, y, label, ha="center", va="center", zorder=3,
                    fontsize=7.5 if len(row) > 4 else 9, family="monospace")
    bottom = len(rows) - 1
    to_base = sorted({a for a, b in edges if a in where and b in where
                      and row_of[b] == bottom and row_of[a] != bottom})
    for a in to_base:  # one grey arrow per package into the base, not one per base module
        xa, ya, _ = where[a]
        ax.add_patch(FancyArrowPatch((xa, ya - 0.2), (xa, 0.0 + 0.42), arrowstyle="-|>",
                                     mutation_scale=6, lw=0.6, color="0.72", zorder=1))
    for a, b in sorted(edges):
        if a not in where or b not in where or row_of[b] == bottom:
            continue
        (xa, ya, _), (xb, yb, _) = where[a], where[b]
        colour = "tab:red" if row_of[b] < row_of[a] else "tab:blue"
        # drawn over the boxes, so that an arrow crossing a box is not read as ending there
        ax.add_patch(FancyArrowPatch((xa, ya - 0.2), (xb, yb + 0.2), arrowstyle="-|>",
                                     mutation_scale=8, lw=0.9, color=colour, alpha=0.8,
                                     zorder=2.5, connectionstyle="arc3,rad=0.12"))
    fig.tight_layout(pad=0.2)
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png")
    plt.close(fig)
    return buffer.getvalue()


class Layers(SphinxDirective):
    """``.. uavstudy-layers::``: the figure of the layers, with the caption as content."""

    has_content = True

    def run(self):
        try:
            layers = contract_layers(self.env.srcdir)
        except ContractNotFound as exc:
            self.state.document.reporter.warning(f"uavstudy-layers: {exc}", line=self.lineno)
            return []
        names, edges = package_edges()
        upward = _upward(layers, edges)
        if upward:
            self.state.document.reporter.warning(
                f"uavstudy-layers: imports against the layers: {sorted(upward)}",
                line=self.lineno)
        figure = nodes.figure(classes=["uavstudy-layers"])
        if self.env.app.builder.format == "html":
            data = base64.b64encode(draw(layers, set(names), edges)).decode("ascii")
            figure += nodes.raw("", f'<img src="data:image/png;base64,{data}" '
                                    'alt="the layers of uavstudy and the imports between '
                                    'them" style="max-width: 100%; height: auto;">',
                                format="html")
        caption = nodes.caption()
        self.state.nested_parse(self.content, self.content_offset, caption)
        for child in caption.children:
            if isinstance(child, nodes.paragraph):
                figure += nodes.caption("", "", *child.children)
                break
        return [figure]


def _upward(layers, edges) -> set:
    level = {n: i for i, layer in enumerate(layers) for n, _ in layer}
    return {(a, b) for a, b in edges if a in level and b in level and level[b] < level[a]}


class Modules(SphinxDirective):
    """``.. uavstudy-modules::``: every module by layer, its first docstring line and length."""

    def run(self):
        import importlib
        import pkgutil

        try:
            layers = contract_layers(self.env.srcdir)
        except ContractNotFound as exc:
            self.state.document.reporter.warning(f"uavstudy-modules: {exc}", line=self.lineno)
            return []
        rows = []
        for layer in layers:
            for name, optional in layer:
                if name == "__main__":  # importing it would run the command line
                    continue
                full = f"{PACKAGE}.{name}"
                try:
                    module = importlib.import_module(full)
                except ImportError:
                    if optional:
                        rows.append((name, name, "(to come: the take-off planner)", ""))
                    continue
                subs = [full]
                if hasattr(module, "__path__"):
                    subs += [f"{full}.{i.name}" for i in pkgutil.iter_modules(module.__path__)
                             if i.name != "__main__"]
                for sub in subs:
                    mod = importlib.import_module(sub)
                    doc = (mod.__doc__ or "").strip().splitlines()
                    length = len(Path(mod.__file__).read_text(encoding="utf-8").splitlines())
                    # the package's name is left out, so that the table fits the page
                    rows.append((name, sub.split(".", 1)[1], doc[0] if doc else "",
                                 str(length)))
        table = nodes.table(classes=["uavstudy-modules"])
        group = nodes.tgroup(cols=3)
        table += group
        for width in (34, 58, 8):
            group += nodes.colspec(colwidth=width)
        head = nodes.thead()
        group += head
        head += _row(("module (in uavstudy, layer by layer)", "what it holds", "lines"))
        body = nodes.tbody()
        group += body
        for _, module, doc, length in rows:  # the layers are in the order above
            body += _row((module, re.sub(r":\w+:`~?([^`]+)`", r"\1", doc), length),
                         literal=(0,))
        return [table]


def _row(cells, literal=()):
    row = nodes.row()
    for i, text in enumerate(cells):
        entry = nodes.entry()
        entry += nodes.paragraph("", "", nodes.literal(text=text) if i in literal and text
                                 else nodes.Text(text))
        row += entry
    return row


def setup(app):
    app.add_directive("uavstudy-layers", Layers)
    app.add_directive("uavstudy-modules", Modules)
    return {"version": "1", "parallel_read_safe": True, "parallel_write_safe": True}
