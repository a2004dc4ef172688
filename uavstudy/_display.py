"""Short notebook displays for result objects: a repr of a few lines and an HTML table.

A result class lists what it shows in ``_display_items()``: (label, value)
pairs of scalars or short text. :class:`SummaryDisplay` turns them into a
one-line ``repr`` and a small ``_repr_html_`` table, so a result never prints
its arrays.
"""
from __future__ import annotations

import html

__all__ = ["SummaryDisplay"]


def _short(value) -> str:
    if isinstance(value, float):
        return f"{value:.4g}"
    text = str(value)
    return text if len(text) <= 60 else text[:57] + "..."


class SummaryDisplay:
    """Mixin: ``repr`` and ``_repr_html_`` from ``_display_items()``."""

    def _display_items(self) -> list:  # pragma: no cover - each class defines it
        raise NotImplementedError

    def __repr__(self) -> str:
        body = ", ".join(f"{k}={_short(v)}" for k, v in self._display_items())
        return f"{type(self).__name__}({body})"

    def _repr_html_(self) -> str:
        rows = "".join(f"<tr><th style='text-align:left'>{html.escape(str(k))}</th>"
                       f"<td style='text-align:left'>{html.escape(_short(v))}</td></tr>"
                       for k, v in self._display_items())
        return (f"<table><caption style='text-align:left'><b>{type(self).__name__}</b></caption>"
                f"{rows}</table>")
