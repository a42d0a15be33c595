"""Fixtures of the headless-browser tests: the built book served on 127.0.0.1, one Chromium, one visit per page.

The tests run against the book already built in ``<book>/_build/html`` (``make test`` builds it first when it is
missing or older than its sources). They skip with a one-line reason when the book is not built or stale, when the
``playwright`` package is missing, or when Chromium is not installed; with ``BROWSER_TESTS_REQUIRED=1`` (set by
``.ci/run``) each of these is a failure instead.

Environment variables: ``BOOK_DIR`` (the book's root, default: this repository), ``BOOK_HTML`` (the built HTML,
default ``$BOOK_DIR/_build/html``; screenshots go beside it), ``CHROMIUM`` (the browser, default ``chromium`` on the
PATH, else ``/usr/bin/chromium``), ``BROWSER_TESTS_REQUIRED``.

A test marked ``one_edition`` checks what the editions share; with ``BOOK_HTML`` at another edition than the full
book it is deselected (see ``ONE_EDITION``), and so is a page's test where the page's article is the same as in the
full book (``same_article``: a page without exercises).
"""

from __future__ import annotations

import functools
import http.server
import os
import re
import shutil
import threading
from collections.abc import Callable, Iterator
from pathlib import Path

import pytest

from .visit import Visit, visit_page

BOOK_DIR = Path(os.environ.get("BOOK_DIR", Path(__file__).resolve().parents[2])).resolve()
HTML_DIR = Path(os.environ.get("BOOK_HTML", BOOK_DIR / "_build" / "html")).resolve()
SCREENSHOTS = HTML_DIR.parent / "screenshots"
REQUIRED = os.environ.get("BROWSER_TESTS_REQUIRED", "").strip().lower() not in ("", "0", "false", "no")

# Without the background-networking flags Chromium's own connections are refused by a closed network.
CHROMIUM_ARGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
                 "--disable-background-networking", "--disable-component-update", "--disable-sync"]

# What the built book is made from: the same list as BOOK_SOURCES in the Makefile.
SOURCE_GLOBS = ["_config.yml", "_toc.yml", "book/*.*", "book/_ext/*.*", "book/_ext/static/*", "notebooks/*.ipynb", "rovlib/*.py",
                "rovlib/labs/*.py", "weblab/*.js", "weblab/page.css", "package-lock.json"]


FULL_HTML = (BOOK_DIR / "_build" / "html").resolve()
ONE_EDITION = ("one_edition: checks what both HTML editions share (the labs, whose files and markup "
               "test_editions.py finds identical in both; the PDF; JupyterLab; both editions' files), so it runs "
               "on the full edition only, not again when BOOK_HTML is another edition")


def pytest_configure(config: pytest.Config) -> None:
    config.addinivalue_line("markers", ONE_EDITION)


_ARTICLE = re.compile(r'<article class="bd-article".*?</article>', re.S)
CACHE_BUSTER = re.compile(r"\?v=[0-9a-f]+")  # Sphinx adds it to a file it finds in an earlier build's output


def same_article(docname: str, edition: Path, full: Path = FULL_HTML) -> bool:
    """Whether page `docname` has the same article (the book's content, cache busters aside) in `edition` as in the
    full book: a page without exercises, such as the API reference."""
    def article(root: Path) -> str | None:
        path = root / f"{docname}.html"
        found = _ARTICLE.search(path.read_text(encoding="utf-8")) if path.is_file() else None
        return CACHE_BUSTER.sub("", found.group()) if found else None

    ours = article(edition)
    return ours is not None and ours == article(full)


def _page_of(item: pytest.Item) -> str | None:
    params = getattr(getattr(item, "callspec", None), "params", {})
    page = params.get("docname", params.get("page"))
    return page if isinstance(page, str) else None


def pytest_collection_modifyitems(config: pytest.Config, items: list[pytest.Item]) -> None:
    """On another edition than the full book (``make test-student``), leave out the ``one_edition`` tests, and a
    page's tests where its article is the same as in the full book (its tests there have checked it)."""
    if HTML_DIR == FULL_HTML:
        return
    same: dict[str, bool] = {}

    def shared(item: pytest.Item) -> bool:
        if item.get_closest_marker("one_edition"):
            return True
        page = _page_of(item)
        if page is None:
            return False
        if page not in same:
            same[page] = same_article(page, HTML_DIR)
        return same[page]

    kept: list[pytest.Item] = []
    left_out: list[pytest.Item] = []
    for item in items:
        (left_out if shared(item) else kept).append(item)
    if left_out:
        config.hook.pytest_deselected(items=left_out)
        items[:] = kept


def unavailable(reason: str) -> None:
    """Skip with ``reason``, or fail when the browser tests are required (CI)."""
    if REQUIRED:
        pytest.fail(f"{reason} [BROWSER_TESTS_REQUIRED is set, so this is a failure]", pytrace=False)
    pytest.skip(reason)


def chromium_path() -> str | None:
    """The Chromium executable to drive, or None when none is installed."""
    candidate = os.environ.get("CHROMIUM") or shutil.which("chromium") or "/usr/bin/chromium"
    return candidate if Path(candidate).is_file() and os.access(candidate, os.X_OK) else None


def stale_source(html_index: Path) -> Path | None:
    """A source file newer than the built book, or None when the build is current."""
    built = html_index.stat().st_mtime
    for pattern in SOURCE_GLOBS:
        for path in BOOK_DIR.glob(pattern):
            if path.is_file() and path.stat().st_mtime > built:
                return path
    return None


@pytest.fixture(scope="session")
def html_dir() -> Path:
    """The built HTML book, current with its sources."""
    index = HTML_DIR / "index.html"
    if not index.is_file():
        unavailable(f"browser tests: no built book at {HTML_DIR}; `make test` builds it, then runs them")
    newer = stale_source(index)
    if newer is not None:
        unavailable(f"browser tests: the built book is older than {newer.relative_to(BOOK_DIR)}; "
                    "`make test` rebuilds it, then runs them")
    return HTML_DIR


class _QuietHandler(http.server.SimpleHTTPRequestHandler):
    def log_message(self, format: str, *args: object) -> None:  # noqa: A002 - the base class's name
        pass


@pytest.fixture(scope="session")
def base_url(html_dir: Path) -> Iterator[str]:
    """The built book served over HTTP on 127.0.0.1 (a free port), from a thread."""
    handler = functools.partial(_QuietHandler, directory=str(html_dir))
    server = http.server.ThreadingHTTPServer(("127.0.0.1", 0), handler)
    thread = threading.Thread(target=server.serve_forever, daemon=True)
    thread.start()
    yield f"http://127.0.0.1:{server.server_address[1]}/"
    server.shutdown()
    server.server_close()


@pytest.fixture(scope="session")
def browser(base_url: str) -> Iterator[object]:
    """One headless Chromium (Debian's, through the playwright package) for the whole session."""
    try:
        from playwright.sync_api import sync_playwright
    except ImportError:
        unavailable("browser tests: the playwright package is missing; `make test` installs environment.txt")
    executable = chromium_path()
    if executable is None:
        unavailable("browser tests: Chromium is not installed; install it (Debian/Ubuntu: "
                    "`sudo apt-get install chromium`) or set CHROMIUM=/path/to/chromium")
    with sync_playwright() as playwright:
        browser = playwright.chromium.launch(executable_path=executable, args=CHROMIUM_ARGS)
        yield browser
        browser.close()


@pytest.fixture(scope="session")
def visit(browser: object, base_url: str) -> Callable[[str], Visit]:
    """``visit(docname)``: load a page once per session, screenshot it, and return what was observed."""
    SCREENSHOTS.mkdir(parents=True, exist_ok=True)
    cache: dict[str, Visit] = {}

    def get(docname: str) -> Visit:
        if docname not in cache:
            cache[docname] = visit_page(browser, base_url, docname, SCREENSHOTS)
        return cache[docname]

    return get
