"""Every page of the built book, opened in headless Chromium (Debian's, driven by Playwright).

The book is served from ``_build/html`` by a localhost ``http.server`` (``file://`` blocks
some scripts); every request to another host is refused and reported. Build the book
first: the test command is ``jupyter-book build . -W -n --keep-going && python -m pytest``.

Checks, each reporting every offending page and element in one message:

* every image loads;
* no mathematics is left as raw TeX (``\\(``, ``\\[``, ``$$``, ``\\begin{``) outside code;
* no error output (a traceback, or stderr carrying one);
* every internal link reaches an existing page, and its ``#anchor`` an element there;
* no code cell or table is wider than its box (``scrollWidth > clientWidth``);
* no JavaScript console error, and nothing fetched from another host.

Screenshots of the front page and of each chapter go to ``_build/screenshots/``.
"""
from __future__ import annotations

import functools
import re
import shutil
import threading
import time
import urllib.parse
import warnings
from http.server import SimpleHTTPRequestHandler, ThreadingHTTPServer
from pathlib import Path

import pytest

CHROMIUM_FLAGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic",
                  "--no-first-run", "--disable-background-networking",
                  "--disable-component-update", "--disable-sync"]
VIEWPORT = {"width": 1280, "height": 900}
SKIPPED_DIRS = {"_static", "_sources", "_images", "jupyter_execute", "_downloads"}

PAGE_CHECKS = r"""
async () => {
  if (window.MathJax && MathJax.startup && MathJax.startup.promise) {
    await MathJax.startup.promise;
  }
  const root = document.querySelector('article') || document.body;
  const snippet = (el) => (el.textContent || '').trim().replace(/\s+/g, ' ').slice(0, 70);
  const where = (el) => {
    const cell = el.closest('.cell, section');
    const id = cell && (cell.id || (cell.querySelector('[id]') || {}).id);
    return id ? '#' + id : '';
  };

  const images = [...document.images];
  await Promise.all(images.map((img) => {
    img.loading = 'eager';
    if (img.complete) return null;
    return new Promise((done) => {
      img.addEventListener('load', done, {once: true});
      img.addEventListener('error', done, {once: true});
      setTimeout(done, 10000);
    });
  }));
  const brokenImages = images.filter((img) => !(img.complete && img.naturalWidth > 0))
                             .map((img) => img.getAttribute('src'));

  const rawTex = [];
  const skip = 'pre, code, script, style, textarea, kbd, samp, mjx-container, .highlight, ' +
               '.MathJax, mjx-assistive-mml';
  const walker = document.createTreeWalker(document.body, NodeFilter.SHOW_TEXT);
  const tex = /\\\(|\\\[|\$\$|\\begin\{|\$\\[a-zA-Z]/;
  for (let node = walker.nextNode(); node; node = walker.nextNode()) {
    if (!tex.test(node.nodeValue)) continue;
    const parent = node.parentElement;
    if (!parent || parent.closest(skip)) continue;
    rawTex.push(node.nodeValue.trim().replace(/\s+/g, ' ').slice(0, 80) + ' ' + where(parent));
  }

  const errors = [];
  for (const el of root.querySelectorAll('.output.error, .output.traceback, div.traceback')) {
    errors.push('error output: ' + snippet(el) + ' ' + where(el));
  }
  for (const el of root.querySelectorAll('.output.stderr')) {
    if (/Traceback \(most recent call last\)/.test(el.textContent)) {
      errors.push('stderr with a traceback: ' + snippet(el) + ' ' + where(el));
    }
  }

  const wide = [];
  for (const el of root.querySelectorAll('pre')) {
    if (el.clientWidth > 0 && el.scrollWidth > el.clientWidth + 1) {
      wide.push(`code ${el.scrollWidth} px in a ${el.clientWidth} px box: ` +
                `"${snippet(el).slice(0, 50)}" ${where(el)}`);
    }
  }
  for (const table of root.querySelectorAll('table')) {
    const box = table.parentElement;
    if (!box || box.clientWidth === 0) continue;
    const width = Math.max(table.scrollWidth, table.getBoundingClientRect().width);
    if (width > box.clientWidth + 1 || box.scrollWidth > box.clientWidth + 1) {
      const head = table.querySelector('th, td');
      wide.push(`table ${Math.round(width)} px in a ${box.clientWidth} px box: ` +
                `"${head ? snippet(head).slice(0, 40) : ''}" ${where(table)}`);
    }
  }

  const ids = [...document.querySelectorAll('[id]')].map((el) => el.id)
      .concat([...document.querySelectorAll('a[name]')].map((el) => el.getAttribute('name')));
  const links = [...document.querySelectorAll('a[href]')]
      .filter((a) => !a.getAttribute('href').startsWith('javascript:'))
      .map((a) => a.href);
  return {brokenImages, rawTex, errors, wide, ids, links};
}
"""


class _QuietHandler(SimpleHTTPRequestHandler):
    def log_message(self, *args):  # the test reports what matters
        pass


def _chromium() -> str:
    exe = shutil.which("chromium") or shutil.which("chromium-browser")
    if exe is None:
        message = ("BROWSER TEST SKIPPED: no chromium on this machine "
                   "(apt-get install -y --no-install-recommends chromium)")
        warnings.warn(message)
        pytest.skip(message)
    try:
        import playwright.sync_api  # noqa: F401
    except ImportError:
        message = "BROWSER TEST SKIPPED: playwright is not installed (pip install -e '.[test]')"
        warnings.warn(message)
        pytest.skip(message)
    return exe


def _redirect_target(path: Path) -> str | None:
    """Where a meta-refresh page (Jupyter Book's index.html) sends the reader, or None."""
    text = path.read_text(encoding="utf-8", errors="replace")[:2000]
    match = re.search(r'http-equiv="Refresh"\s+content="\d+;\s*url=([^"]+)"', text, re.I)
    return match.group(1) if match else None


def book_pages(html_dir: Path) -> list[Path]:
    """Every HTML page of the book (not the theme's templates or the notebooks' sources)."""
    return [p for p in sorted(html_dir.rglob("*.html"))
            if not SKIPPED_DIRS & set(p.relative_to(html_dir).parts)]


@pytest.fixture(scope="module")
def visits(html_dir):
    """Open every page once; return what the checks need, per page."""
    exe = _chromium()
    from playwright.sync_api import sync_playwright

    handler = functools.partial(_QuietHandler, directory=str(html_dir))
    server = ThreadingHTTPServer(("127.0.0.1", 0), handler)
    thread = threading.Thread(target=server.serve_forever, daemon=True)
    thread.start()
    base = f"http://127.0.0.1:{server.server_port}/"
    shots = html_dir.parent / "screenshots"
    shots.mkdir(exist_ok=True)
    found, events = {}, {}
    current = {"page": None}
    started = time.perf_counter()

    def note(kind, text):
        events.setdefault(current["page"], {}).setdefault(kind, []).append(text)

    def route(route):
        url = route.request.url
        if url.startswith(base) or url.startswith("data:") or url.startswith("blob:"):
            route.continue_()
        else:
            note("remote", url)
            route.abort()

    try:
        with sync_playwright() as pw:
            # Playwright gives every launch a new, empty --user-data-dir.
            browser = pw.chromium.launch(executable_path=exe, headless=True,
                                         args=CHROMIUM_FLAGS)
            context = browser.new_context(viewport=VIEWPORT)
            context.route("**/*", route)
            page = context.new_page()
            page.on("console", lambda msg: msg.type == "error" and note(
                "console", f"{msg.text} ({msg.location.get('url', '')})"))
            page.on("pageerror", lambda exc: note("console", f"uncaught: {exc}"))
            page.on("response", lambda r: r.status >= 400 and r.url.startswith(base) and note(
                "missing", f"HTTP {r.status} {r.url[len(base):]}"))
            front = _redirect_target(html_dir / "index.html") or "index.html"
            for path in book_pages(html_dir):
                rel = path.relative_to(html_dir).as_posix()
                current["page"] = rel
                target = _redirect_target(path)
                if target is not None:  # a redirect page: its target must exist
                    found[rel] = {"brokenImages": [], "rawTex": [], "errors": [], "wide": [],
                                  "ids": [], "links": [urllib.parse.urljoin(base + rel, target)]}
                    continue
                page.goto(base + rel, wait_until="load")
                found[rel] = page.evaluate(PAGE_CHECKS)
                if rel == front or rel.startswith("notebooks/"):
                    name = "front_page" if rel == front else Path(rel).stem
                    page.screenshot(path=str(shots / f"{name}.png"))
            browser.close()
    finally:
        server.shutdown()
        server.server_close()
    return {"pages": found, "events": events, "base": base, "html": html_dir,
            "seconds": time.perf_counter() - started, "screenshots": shots}


def _report(visits, check: str, offenders: dict[str, list[str]]) -> None:
    """Fail with every offender in one message."""
    offenders = {page: items for page, items in offenders.items() if items}
    if not offenders:
        return
    lines = [f"{sum(map(len, offenders.values()))} problem(s) on {len(offenders)} page(s):"]
    for page, items in sorted(offenders.items()):
        lines += [f"  {page}: {item}" for item in items]
    message = "\n".join(lines)
    pytest.fail(message, pytrace=False)


def test_every_page_was_opened_in_time(visits):
    pages = visits["pages"]
    assert "index.html" in pages and any(p.startswith("notebooks/") for p in pages)
    print(f"browser pass: {len(pages)} pages in {visits['seconds']:.1f} s")
    assert visits["seconds"] < 120, f"the browser pass took {visits['seconds']:.0f} s"


def test_images_load(visits):
    missing = {p: [f"image {src}" for src in v["brokenImages"]]
               for p, v in visits["pages"].items()}
    for page, kinds in visits["events"].items():
        missing.setdefault(page, []).extend(kinds.get("missing", []))
    _report(visits, "images", missing)


def test_math_is_typeset(visits):
    _report(visits, "math", {p: [f"raw TeX: {t}" for t in v["rawTex"]]
                             for p, v in visits["pages"].items()})


def test_no_error_outputs(visits):
    _report(visits, "errors", {p: v["errors"] for p, v in visits["pages"].items()})


def test_internal_links_and_anchors_resolve(visits):
    base, html = visits["base"], visits["html"]
    ids = {page: set(v["ids"]) for page, v in visits["pages"].items()}
    broken = {}
    for page, v in visits["pages"].items():
        for href in sorted(set(v["links"])):
            if not href.startswith(base):
                continue
            parsed = urllib.parse.urlsplit(href)
            target = urllib.parse.unquote(parsed.path[1:]) or "index.html"
            if target.endswith("/"):
                target += "index.html"
            if not (html / target).is_file():
                broken.setdefault(page, []).append(f"link to a missing page: {href[len(base):]}")
            elif parsed.fragment and target in ids and \
                    urllib.parse.unquote(parsed.fragment) not in ids[target]:
                broken.setdefault(page, []).append(f"link to a missing anchor: {href[len(base):]}")
    _report(visits, "links", broken)


def test_code_cells_and_tables_fit_their_boxes(visits):
    _report(visits, "fit", {p: v["wide"] for p, v in visits["pages"].items()})


def test_no_console_errors_and_nothing_remote(visits):
    problems = {}
    for page, kinds in visits["events"].items():
        problems[page] = ([f"console error: {t}" for t in kinds.get("console", [])]
                          + [f"request to another host: {u}" for u in kinds.get("remote", [])])
    _report(visits, "console", problems)


def test_screenshots_of_the_front_page_and_each_chapter(visits):
    shots = visits["screenshots"]
    chapters = [p for p in visits["pages"] if p.startswith("notebooks/")]
    expected = ["front_page"] + [Path(p).stem for p in chapters]
    for name in expected:
        png = shots / f"{name}.png"
        assert png.is_file() and png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n", png
        assert png.stat().st_size > 10_000, f"{png} looks blank"
