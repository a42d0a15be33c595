"""Keep every page light on a slow line: the theme's icons as inline SVG, the search scripts only on the search page.

pydata-sphinx-theme draws its few icons (``<i class="fa-solid fa-bars">`` and the like) with Font Awesome's script,
``_static/scripts/fontawesome.js``: 1.49 MB (542 kB gzipped) that every page loads, for about fifteen icons, and that
the labs' deferred scripts wait behind. The theme also loads Sphinx's search (``searchtools.js``, ``language_data.js``
and the whole ``searchindex.js``) in every page's head, for a search-as-you-type that the book does not turn on
(``search_as_you_type`` is off: the search field opens ``search.html``, which loads them itself).

After the build, this extension rewrites each HTML page:

- each ``<i class="... fa-NAME ...">`` becomes the inline ``<svg>`` that Font Awesome's script would have put there
  (same classes plus ``svg-inline--fa``, the same path taken from the theme's own ``fontawesome.js``), and the page
  no longer loads that script; ``rov-book.css`` has the few rules of Font Awesome's style sheet that the icons use;
- pages other than ``search.html`` no longer load the three search scripts;
- images load when the reader scrolls near them (``loading="lazy"``), so that a chapter's figures do not share a
  slow line with the lab's scripts at first.

An icon that the theme's script does not have is a build warning (an error with ``-W``).
"""

from __future__ import annotations

import html
import re
from pathlib import Path
from typing import Any

from sphinx.application import Sphinx
from sphinx.util import logging

logger = logging.getLogger(__name__)

_ICON = re.compile(r'<i class="(?P<classes>[^"]*\bfa-[^"]*)"(?P<rest>[^>]*)>\s*</i>')
_ENTRY = re.compile(r'(?:"(?P<quoted>[\w-]+)"|(?P<bare>\w+)):\[(?P<w>\d+),(?P<h>\d+),\[(?P<aliases>[^\]]*)\],'
                    r'"\w+","(?P<path>[^"]*)"\]')
_PACK = re.compile(r'var p=\{(?P<body>.*?)\};.{0,400}?d\("(?P<prefix>fa[brs])",p\)', re.DOTALL)
_FA_SCRIPT = re.compile(r'\s*<script defer src="[^"]*_static/scripts/fontawesome\.js[^"]*"></script>')
_SEARCH_SCRIPTS = re.compile(r'\s*<script src="[^"]*(?:_static/searchtools\.js|_static/language_data\.js|'
                             r'searchindex\.js)"></script>')
_EAGER_IMG = re.compile(r"<img (?![^>]*\bloading=)")
_STYLE_CLASSES = {"fa", "fas", "far", "fab", "fa-solid", "fa-regular", "fa-brands", "fa-fw", "fa-lg", "fa-xs",
                  "fa-sm", "fa-xl", "fa-2xs", "fa-2xl", "fa-spin", "fa-pulse", *(f"fa-{n}x" for n in range(1, 11))}
_PREFIX = {"fab": "fab", "fa-brands": "fab", "far": "far", "fa-regular": "far"}

Icons = dict[str, dict[str, tuple[int, int, str]]]


def read_icons(script: str) -> Icons:
    """Font Awesome's icon packs in ``fontawesome.js``: prefix (fab, far, fas) -> name or alias -> (w, h, path)."""
    packs: Icons = {}
    for pack in _PACK.finditer(script):
        icons = packs.setdefault(pack.group("prefix"), {})
        for entry in _ENTRY.finditer(pack.group("body")):
            value = (int(entry.group("w")), int(entry.group("h")), entry.group("path"))
            icons[entry.group("quoted") or entry.group("bare")] = value
            for alias in re.findall(r'"([\w-]+)"', entry.group("aliases")):
                icons.setdefault(alias, value)
    return packs


def inline_icons(page: str, packs: Icons, where: str) -> str:
    """``page`` with each Font Awesome ``<i>`` replaced by its inline SVG."""

    def svg(m: re.Match[str]) -> str:
        classes = m.group("classes").split()
        prefix = next((_PREFIX[c] for c in classes if c in _PREFIX), "fas")
        names = [c[3:] for c in classes if c.startswith("fa-") and c not in _STYLE_CLASSES]
        found = next((packs.get(prefix, {}).get(n) for n in names if n in packs.get(prefix, {})), None)
        if found is None:
            logger.warning(f"light_pages: no Font Awesome icon {' '.join(classes)!r} in the theme's "
                           "fontawesome.js", location=where)
            return m.group(0)
        width, height, path = found
        return (f'<svg class="svg-inline--fa {html.escape(" ".join(classes))}"{m.group("rest")} aria-hidden="true" '
                f'focusable="false" role="img" xmlns="http://www.w3.org/2000/svg" viewBox="0 0 {width} {height}">'
                f'<path fill="currentColor" d="{path}"></path></svg>')

    return _ICON.sub(svg, page)


def lighten(app: Sphinx, exception: Exception | None) -> None:
    """Rewrite every HTML page of the build (see the module docstring)."""
    if exception is not None or app.builder is None or app.builder.format != "html":
        return
    out = Path(app.builder.outdir)
    script = out / "_static" / "scripts" / "fontawesome.js"
    packs = read_icons(script.read_text(encoding="utf-8")) if script.is_file() else {}
    if not packs.get("fas"):
        logger.warning("light_pages: no icons read from _static/scripts/fontawesome.js; the pages keep loading it")
    for page in out.rglob("*.html"):
        text = page.read_text(encoding="utf-8")
        new = text
        if packs.get("fas"):
            new = _FA_SCRIPT.sub("", inline_icons(new, packs, str(page.relative_to(out))))
        if page != out / "search.html":
            new = _SEARCH_SCRIPTS.sub("", new)
        new = _EAGER_IMG.sub('<img loading="lazy" ', new)
        if new != text:
            page.write_text(new, encoding="utf-8")


def setup(app: Sphinx) -> dict[str, Any]:
    """Rewrite the pages once the build has written them (and the theme's static files)."""
    app.connect("build-finished", lighten, priority=900)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
