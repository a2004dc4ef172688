"""The built book reads offline: nothing a page loads comes from another host.

Scans ``_build/html`` (build it first: ``jupyter-book build . -W -n --keep-going``, the
first half of the test command): every ``<script src>``, every ``<link href>`` that loads
(stylesheets, fonts, preloads, icons), images and frames, inline styles and scripts, and
every ``@import`` and ``url()`` of the built CSS. Links a reader clicks (``<a href>``)
may point anywhere.
"""
from __future__ import annotations

import re
from html.parser import HTMLParser

REMOTE = re.compile(r"^\s*(?:[a-zA-Z][a-zA-Z0-9+.-]*:)?//")
CSS_URL = re.compile(r"""url\(\s*(['"]?)([^'")]+)\1\s*\)|@import\s+(['"])([^'"]+)\3""")
# A remote script, stylesheet or font named inside an inline script (a loader's target).
SCRIPT_URL = re.compile(r"""['"]((?:https?:)?//[^'"\s]+\.(?:m?js|css|woff2?|ttf|otf))['"]""")
LOADING_RELS = {"stylesheet", "preload", "modulepreload", "prefetch", "icon", "shortcut",
                "apple-touch-icon", "manifest", "font"}


def _remote(url: str | None) -> bool:
    return bool(url) and bool(REMOTE.match(url)) and not url.strip().startswith("data:")


def remote_loads_in_css(text: str) -> list[str]:
    """Remote targets of ``url()`` and ``@import`` in a stylesheet."""
    found = []
    for match in CSS_URL.finditer(text):
        url = match.group(2) or match.group(4)
        if _remote(url):
            found.append(url.strip())
    return found


class _LoadScanner(HTMLParser):
    def __init__(self):
        super().__init__(convert_charrefs=True)
        self.found: list[str] = []
        self._inline = None

    def handle_starttag(self, tag, attrs):
        attrs = {k: v or "" for k, v in attrs}
        if tag == "script":
            if attrs.get("src"):
                self._check(f"<script src={attrs['src']}>", attrs["src"])
            elif attrs.get("type", "text/javascript") in ("text/javascript", "module", ""):
                self._inline = "script"
        elif tag == "link":
            rels = set(attrs.get("rel", "").lower().split())
            if rels & LOADING_RELS:
                self._check(f"<link rel={attrs.get('rel')} href={attrs.get('href')}>",
                            attrs.get("href"))
        elif tag in ("img", "iframe", "source", "video", "audio", "embed", "track", "input"):
            self._check(f"<{tag} src={attrs.get('src')}>", attrs.get("src"))
            for part in attrs.get("srcset", "").split(","):
                self._check(f"<{tag} srcset>", part.strip().split(" ")[0])
        elif tag == "object":
            self._check(f"<object data={attrs.get('data')}>", attrs.get("data"))
        elif tag == "style":
            self._inline = "style"
        if "style" in attrs:
            self.found += [f"style attribute of <{tag}>: {u}"
                           for u in remote_loads_in_css(attrs["style"])]

    def handle_endtag(self, tag):
        if tag in ("script", "style"):
            self._inline = None

    def handle_data(self, data):
        if self._inline == "style":
            self.found += [f"<style>: {u}" for u in remote_loads_in_css(data)]
        elif self._inline == "script":
            self.found += [f"inline <script> names {m.group(1)}"
                           for m in SCRIPT_URL.finditer(data)]

    def _check(self, what, url):
        if _remote(url):
            self.found.append(what)


def remote_loads_in_html(text: str) -> list[str]:
    """What an HTML page would fetch from another host when it loads."""
    scanner = _LoadScanner()
    scanner.feed(text)
    scanner.close()
    return scanner.found


# --- the scanner itself catches what it must ---------------------------------------------

def test_scanner_finds_every_kind_of_remote_load():
    page = """<html><head>
    <script src="https://cdn.example.org/mathjax.js"></script>
    <script src="_static/local.js"></script>
    <link rel="stylesheet" href="//fonts.example.org/css?family=Lato">
    <link rel="preload" as="font" href="http://fonts.example.org/a.woff2">
    <link rel="next" href="https://example.org/next.html">
    <style>@import url("https://fonts.example.org/b.css"); body {color: red}</style>
    <script>const X = "https://unpkg.com/thebe@0.8.2/lib/index.js"</script>
    </head><body><img src="https://example.org/i.png"><img src="_images/ok.png">
    <div style="background: url(//example.org/bg.png)"></div>
    <a href="https://arxiv.org/abs/2405.11722">the paper</a></body></html>"""
    found = remote_loads_in_html(page)
    assert len(found) == 7, found
    joined = "\n".join(found)
    for needle in ("cdn.example.org", "fonts.example.org/css", "a.woff2", "b.css", "thebe",
                   "i.png", "bg.png"):
        assert needle in joined
    assert "arxiv" not in joined and "next.html" not in joined and "local.js" not in joined


def test_css_scanner():
    css = """@import "../basic.css"; @import 'https://x.org/y.css';
    @font-face {src: url(fonts/a.woff2) format("woff2"), url("https://x.org/b.woff2")}
    .a {background: url(data:image/png;base64,AAAA)}"""
    assert remote_loads_in_css(css) == ["https://x.org/y.css", "https://x.org/b.woff2"]


# --- the built book ----------------------------------------------------------------------

def test_no_page_or_stylesheet_loads_from_another_host(html_dir):
    problems = []
    pages = sorted(html_dir.rglob("*.html"))
    assert len(pages) >= 5, "the built book has pages"
    for page in pages:
        for what in remote_loads_in_html(page.read_text(encoding="utf-8", errors="replace")):
            problems.append(f"{page.relative_to(html_dir)}: {what}")
    sheets = sorted(html_dir.rglob("*.css"))
    assert sheets, "the built book has stylesheets"
    for sheet in sheets:
        for url in remote_loads_in_css(sheet.read_text(encoding="utf-8", errors="replace")):
            problems.append(f"{sheet.relative_to(html_dir)}: {url}")
    assert not problems, (f"{len(problems)} remote loads in the built book:\n"
                          + "\n".join(problems))


def test_mathjax_is_served_by_the_book(html_dir):
    with_math = [p for p in sorted(html_dir.rglob("*.html"))
                 if 'class="math' in p.read_text(encoding="utf-8", errors="replace")]
    assert with_math, "some page has mathematics"
    for page in with_math:
        text = page.read_text(encoding="utf-8")
        sources = re.findall(r'<script[^>]*src="([^"]*mathjax[^"]*)"', text)
        assert sources, f"{page.relative_to(html_dir)} has math but loads no MathJax"
        for src in sources:
            target = (page.parent / src.split("?")[0]).resolve()
            assert target.is_file(), f"{page.relative_to(html_dir)} loads {src}, not in the build"
    fonts = html_dir / "_static" / "mathjax" / "output" / "chtml" / "fonts" / "woff-v2"
    assert any(fonts.glob("*.woff")), "MathJax's fonts are in the build"
