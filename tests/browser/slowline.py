"""The built book as a static host serves it (gzip), and a chapter's weight and its lab's response on a slow line.

Used by tests/browser/test_reader.py and bench/weblab.py. `serve_gzip` serves a folder on 127.0.0.1 with text files
(HTML, JavaScript, CSS, SVG, JSON) gzipped when the browser accepts it, as GitHub Pages, Netlify or nginx's
``gzip on`` do. `slow_line_visit` opens a page in a fresh context (nothing cached) under Chromium's DevTools
Protocol emulation of slow 4G (400 ms latency, 1.6 Mbit/s down, 750 kbit/s up) and a 4x slower CPU, and times how
long after navigation the page's lab answers a key press on its first slider.
"""

from __future__ import annotations

import dataclasses
import functools
import gzip
import http.server
import threading
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any

TEXT = {".html", ".js", ".css", ".svg", ".json", ".txt", ".map", ".xml", ".ttf"}
SLOW_4G = {"offline": False, "latency": 400, "downloadThroughput": 1.6e6 / 8, "uploadThroughput": 750e3 / 8}
CPU_SLOWDOWN = 4

WEIGHT_JS = """() => {
  // bytes on the wire of the page and of everything it loaded (fresh context: nothing cached), and the requests
  const entries = [...performance.getEntriesByType('navigation'), ...performance.getEntriesByType('resource')];
  return {bytes: entries.reduce((s, e) => s + (e.encodedBodySize || 0), 0), requests: entries.length,
          files: entries.map(e => [e.name.split('/').slice(-2).join('/'), e.encodedBodySize || 0])
            .sort((a, b) => b[1] - a[1]).slice(0, 8)};
}"""

# After the lab mounted: press End on its first slider and wait for the readout to change; the time is
# performance.now(), milliseconds since the navigation started.
RESPONSE_JS = """async () => {
  const root = document.querySelector('div.rov-lab');
  const mounted = performance.now();
  const readout = root.querySelector('.rov-lab-readout'), before = readout.innerHTML;
  const slider = root.querySelector('input[type=range]');
  slider.focus();
  slider.value = slider.max;
  slider.dispatchEvent(new Event('input', {bubbles: true}));
  while (readout.innerHTML === before) await new Promise(r => requestAnimationFrame(r));
  return {mounted, responded: performance.now()};
}"""


class _GzipHandler(http.server.SimpleHTTPRequestHandler):
    cache: dict[Path, bytes] = {}

    def log_message(self, format: str, *args: object) -> None:  # noqa: A002 - the base class's name
        pass

    def do_GET(self) -> None:  # noqa: N802 - the base class's name
        path = Path(self.translate_path(self.path))
        if path.is_dir():
            path = path / "index.html"
        accepts = "gzip" in self.headers.get("Accept-Encoding", "")
        if not (accepts and path.is_file() and path.suffix in TEXT):
            super().do_GET()
            return
        if path not in self.cache:
            self.cache[path] = gzip.compress(path.read_bytes(), compresslevel=6)
        body = self.cache[path]
        self.send_response(200)
        self.send_header("Content-Type", self.guess_type(str(path)))
        self.send_header("Content-Encoding", "gzip")
        self.send_header("Content-Length", str(len(body)))
        self.end_headers()
        self.wfile.write(body)


@contextmanager
def serve_gzip(folder: Path) -> Iterator[str]:
    """Serve ``folder`` with gzip on 127.0.0.1 (a free port) from a thread; yields the base URL."""
    handler = functools.partial(_GzipHandler, directory=str(folder))
    server = http.server.ThreadingHTTPServer(("127.0.0.1", 0), handler)
    threading.Thread(target=server.serve_forever, daemon=True).start()
    try:
        yield f"http://127.0.0.1:{server.server_address[1]}/"
    finally:
        server.shutdown()
        server.server_close()


@dataclasses.dataclass(frozen=True)
class SlowVisit:
    """One visit on the slow line: milliseconds after navigation, and the page's weight once it settled."""

    mounted_ms: float
    responded_ms: float
    bytes: int
    requests: int
    files: list[Any]


def weigh(browser: Any, url: str) -> dict[str, Any]:
    """The page's weight on the wire (unthrottled, fresh context), after the network went quiet."""
    context = browser.new_context(viewport={"width": 1280, "height": 900}, service_workers="block")
    try:
        page = context.new_page()
        page.goto(url, wait_until="load")
        try:
            page.wait_for_load_state("networkidle", timeout=15_000)
        except Exception:  # noqa: BLE001 - a loaded machine may give no quiet; then weigh what has loaded
            pass
        return page.evaluate(WEIGHT_JS)
    finally:
        context.close()


def slow_line_visit(browser: Any, url: str, timeout_ms: float = 60_000) -> SlowVisit:
    """Open ``url`` on emulated slow 4G with a 4x slower CPU; time the lab's mount and its first response."""
    context = browser.new_context(viewport={"width": 390, "height": 844}, service_workers="block")
    context.set_default_timeout(timeout_ms)
    try:
        page = context.new_page()
        cdp = context.new_cdp_session(page)
        cdp.send("Network.enable")
        cdp.send("Network.setCacheDisabled", {"cacheDisabled": True})
        cdp.send("Network.emulateNetworkConditions", SLOW_4G)
        cdp.send("Emulation.setCPUThrottlingRate", {"rate": CPU_SLOWDOWN})
        page.goto(url, wait_until="commit")
        page.wait_for_function("() => { const d = document.querySelector('div.rov-lab'); return d && d.rovLab; }",
                               polling=50)
        times = page.evaluate(RESPONSE_JS)
        cdp.send("Emulation.setCPUThrottlingRate", {"rate": 1})
        cdp.send("Network.emulateNetworkConditions", {**SLOW_4G, "latency": 0, "downloadThroughput": -1,
                                                      "uploadThroughput": -1})
        try:
            page.wait_for_load_state("networkidle", timeout=20_000)
        except Exception:  # noqa: BLE001 - then weigh what has loaded
            pass
        weight = page.evaluate(WEIGHT_JS)
        return SlowVisit(times["mounted"], times["responded"], weight["bytes"], weight["requests"], weight["files"])
    finally:
        context.close()
