"""Keep every page light on a slow line: the theme's icons as inline SVG or from small fonts, the search scripts
only on the search page, no script of a feature the page does not use.

pydata-sphinx-theme draws its few icons (``<i class="fa-solid fa-bars">`` and the like) with Font Awesome's script,
``_static/scripts/fontawesome.js``: 1.49 MB (542 kB gzipped) that every page loads, for about fifteen icons, and that
the labs' deferred scripts wait behind. The theme also loads Sphinx's search (``searchtools.js``, ``language_data.js``
and the whole ``searchindex.js``) in every page's head, for a search-as-you-type that the book does not turn on
(``search_as_you_type`` is off: the search field opens ``search.html``, which loads them itself).

While the pages are written, a page does not load sphinx-design's tab script when it has no tabs, nor
sphinx-thebe's files (the launch buttons do not offer thebe). After the build, this extension rewrites each HTML
page:

- each ``<i class="... fa-NAME ...">`` becomes the inline ``<svg>`` that Font Awesome's script would have put there
  (same classes plus ``svg-inline--fa``, the same path taken from the theme's own ``fontawesome.js``), and the page
  no longer loads that script; ``rov-book.css`` has the few rules of Font Awesome's style sheet that the icons use;
- pages other than ``search.html`` no longer load the three search scripts;
- images load when the reader scrolls near them (``loading="lazy"``), so that a chapter's figures do not share a
  slow line with the lab's scripts at first;
- the icons still drawn with Font Awesome's fonts (an icon the theme writes as ``<span class="fa-...">``, the
  admonitions' marks, which its style sheet takes from the font) come from a subset of each font with only the
  glyphs the book uses: ``fa-solid-900.woff2`` weighs 156 kB, its subset about 2 kB. The theme's style sheet then
  names the subsets (``webfonts/*-book.woff``, WOFF: fontTools writes WOFF2 only with brotli, which the book does not
  install).

An icon that the theme's script does not have is a build warning (an error with ``-W``).
"""

from __future__ import annotations

import html
import re
from pathlib import Path
from typing import Any

from sphinx.application import Sphinx
from sphinx.util import logging

FONTS = ("fa-solid-900", "fa-regular-400", "fa-brands-400")
"""Font Awesome's fonts in the theme's ``_static/vendor/fontawesome/webfonts/``."""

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
_RULE = re.compile(r"([^{}]+)\{([^{}]*)\}")
_CLASS_GLYPH = re.compile(r"\.fa-([\w-]+):{1,2}(?:before|after)")
_GLYPH = re.compile(r"[\ue000-\uf8ff]|\\([0-9a-fA-F]{4,6})")
_FA_CLASS = re.compile(r"\bfa-([a-z0-9-]+)")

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


def _glyphs(text: str) -> set[int]:
    found = {int(m.group(1), 16) if m.group(1) else ord(m.group(0)) for m in _GLYPH.finditer(text)}
    return {c for c in found if 0xE000 <= c <= 0xF8FF}


def icon_glyphs(css: str, classes: set[str]) -> set[int]:
    """The private-use code points that a style sheet draws from an icon font: those of its rules other than Font
    Awesome's class map (``.fa-NAME:before {content: ...}``), and those the map gives the icon `classes` (NAME)."""
    glyphs = set()
    for selectors, body in _RULE.findall(css):
        names = [_CLASS_GLYPH.fullmatch(s.strip()) for s in selectors.split(",")]
        if all(names):
            if any(n.group(1) in classes for n in names):
                glyphs |= _glyphs(body)
        else:
            glyphs |= _glyphs(body)
    return glyphs


def subset_icon_fonts(static: Path, texts: list[str]) -> None:
    """Replace the theme's Font Awesome fonts by subsets holding the glyphs that the style sheets and `texts` (the
    pages and the theme's scripts, which name icons by class) use; point the theme's style sheet at them."""
    from fontTools import subset
    from fontTools.ttLib import TTFont

    sheet = static / "styles" / "pydata-sphinx-theme.css"
    webfonts = static / "vendor" / "fontawesome" / "webfonts"
    if not sheet.is_file() or not webfonts.is_dir():
        logger.warning("light_pages: no pydata-sphinx-theme.css or Font Awesome webfonts; the fonts stay whole")
        return
    css = sheet.read_text(encoding="utf-8")
    classes = {name for text in texts for name in _FA_CLASS.findall(text)}
    others = "".join(p.read_text(encoding="utf-8") for p in static.rglob("*.css") if p != sheet)
    glyphs = icon_glyphs(css + others, classes)
    options = subset.Options()
    options.flavor = "woff"
    options.notdef_outline = True
    options.name_IDs = ["*"]
    for font in FONTS:
        original = (f'url(../vendor/fontawesome/webfonts/{font}.woff2) format("woff2"),'
                    f'url(../vendor/fontawesome/webfonts/{font}.ttf) format("truetype")')
        book = f'url(../vendor/fontawesome/webfonts/{font}-book.woff) format("woff")'
        if original not in css and book not in css:  # (book: an earlier build's sheet, kept by Sphinx)
            logger.warning(f"light_pages: pydata-sphinx-theme.css does not load {font} as expected; it stays whole")
            continue
        outline = TTFont(webfonts / f"{font}.ttf")
        subsetter = subset.Subsetter(options)
        subsetter.populate(unicodes=sorted(glyphs))
        subsetter.subset(outline)
        outline.flavor = "woff"
        outline.save(webfonts / f"{font}-book.woff")
        css = css.replace(original, book)
    sheet.write_text(css, encoding="utf-8")


def lighten(app: Sphinx, exception: Exception | None) -> None:
    """Rewrite every HTML page of the build (see the module docstring)."""
    if exception is not None or app.builder is None or app.builder.format != "html":
        return
    out = Path(app.builder.outdir)
    script = out / "_static" / "scripts" / "fontawesome.js"
    packs = read_icons(script.read_text(encoding="utf-8")) if script.is_file() else {}
    if not packs.get("fas"):
        logger.warning("light_pages: no icons read from _static/scripts/fontawesome.js; the pages keep loading it")
    texts = []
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
        texts.append(new)
    # the theme's and the extensions' scripts, which may add an icon by class (not the vendored packages: the widget
    # manager bundles its own icons' names)
    scripts = [*(out / "_static").glob("*.js"), *(out / "_static" / "scripts").glob("*.js")]
    texts += [p.read_text(encoding="utf-8") for p in scripts if p.name != "fontawesome.js"]
    subset_icon_fonts(out / "_static", texts)


_THEBE_CONFIG = re.compile(r'\s*<script type="text/x-thebe-config">.*?</script>\s*(<script>kernelName = [^<]*</script>)?',
                           re.DOTALL)


def drop_unused_assets(app: Sphinx, pagename: str, templatename: str, context: dict[str, Any],
                       doctree: Any) -> None:
    """Take off a page the files of features it does not use: sphinx-design's tab script (a page without tabs) and
    sphinx-thebe's script, style sheet and inline configuration (the book's launch buttons do not offer thebe's live
    code, and its default configuration names an unrelated example repository)."""
    drop = set()
    if "sd-tab-set" not in str(context.get("body", "")):
        drop.add("design-tabs.js")
    thebe = app.config.html_theme_options.get("launch_buttons", {}).get("thebe") is True
    if not thebe:
        drop |= {"sphinx-thebe.js", "sphinx-thebe.css"}
    for key in ("script_files", "css_files"):
        files = context.get(key)
        if isinstance(files, list):
            files[:] = [f for f in files if Path(str(getattr(f, "filename", f))).name not in drop
                        and (thebe or "THEBE_JS_URL" not in str(getattr(f, "attributes", {}).get("body", "")))]
    body = context.get("body")
    if not thebe and isinstance(body, str):
        context["body"] = _THEBE_CONFIG.sub("", body)


def setup(app: Sphinx) -> dict[str, Any]:
    """Rewrite the pages once the build has written them (and the theme's static files)."""
    app.connect("html-page-context", drop_unused_assets, priority=850)
    app.connect("build-finished", lighten, priority=900)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
