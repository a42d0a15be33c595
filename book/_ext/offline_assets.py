"""Serve MathJax's fonts, require.js and the widget manager from the book itself, so that it works offline.

``make book`` installs the pinned npm packages (``package.json``, ``package-lock.json``) with ``npm ci`` and copies
the few files the pages use into ``_vendor/`` (ignored by git). ``_config.yml`` points Sphinx at them:
``html_static_path: [_vendor]``, ``mathjax_path`` and myst-nb's ``nb_ipywidgets_js``, which are relative to
``_static/`` in the built HTML.

This extension does two things when the configuration is read:

- if ``_vendor/`` is missing or incomplete (npm is not installed), it restores the CDN defaults of Sphinx and myst-nb
  and says so in one line, so the build still works;
- Jupyter Book 1 adds every ``.js`` and ``.css`` file found under ``html_static_path`` to every page once the book has
  a ``_static`` folder; it removes the vendored ones again, so that each page loads only what it uses.

It also drops duplicate ``<script>`` entries of a page: sphinx-thebe 0.3.1 registers its inline configuration
(``const THEBE_JS_URL = ...``) twice in this build, and the second copy is a redeclaration error in the console.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from sphinx.application import Sphinx
from sphinx.config import Config
from sphinx.ext.mathjax import MATHJAX_URL
from sphinx.util import logging

logger = logging.getLogger(__name__)

VENDOR = "_vendor"
"""Folder (relative to the book's root) that ``make book`` fills with the vendored files."""


def _name(entry: Any) -> str:
    return entry[0] if isinstance(entry, (tuple, list)) else str(entry)


def configure_offline_assets(app: Sphinx, config: Config) -> None:
    """Check the vendored files; fall back to the CDN defaults when they are missing."""
    import build_math

    vendor = Path(app.confdir) / VENDOR
    # with the math typeset at build time (build_math) no page loads MathJax: only its fonts are vendored
    mathjax = [build_math.FONTS.removeprefix("_static/") + "/MathJax_Main-Regular.woff"
               if build_math.available(app) else config.mathjax_path]
    wanted = [*mathjax, *config.nb_ipywidgets_js]
    local = [name for name in wanted if "://" not in name]
    missing = [name for name in local if not (vendor / name).is_file()]
    if missing:
        from myst_nb.core.config import ipywidgets_js_factory

        config.mathjax_path = MATHJAX_URL
        config.nb_ipywidgets_js = ipywidgets_js_factory()
        config.html_static_path = [p for p in config.html_static_path if Path(p).as_posix() != VENDOR]
        logger.info(f"offline assets: {VENDOR}/ lacks {missing[0]} (npm not installed?); the pages load MathJax, "
                    "require.js and the widget manager from public CDNs")
        return
    vendored = {p.relative_to(vendor).as_posix() for p in vendor.rglob("*") if p.is_file()}
    config.html_js_files = [e for e in config.html_js_files if _name(e) not in vendored]
    config.html_css_files = [e for e in config.html_css_files if _name(e) not in vendored]


def drop_duplicate_scripts(app: Sphinx, pagename: str, templatename: str, context: dict[str, Any],
                           doctree: Any) -> None:
    """Keep each script of a page once (same file or inline body, same attributes; inline ones come as None or "")."""
    scripts = context.get("script_files")
    if isinstance(scripts, list):
        seen: set[tuple[str, tuple[tuple[str, Any], ...]]] = set()
        kept = []
        for script in scripts:
            attributes = tuple(sorted(getattr(script, "attributes", {}).items()))
            key = (getattr(script, "filename", str(script)) or "", attributes)
            if key not in seen:
                seen.add(key)
                kept.append(script)
        context["script_files"] = kept


def setup(app: Sphinx) -> dict[str, Any]:
    """Register the configuration check (before Sphinx validates ``html_static_path``) and the script dedup.

    Also loads the sibling extensions ``weblab`` (book/_ext/weblab.py), which serves the static labs,
    ``build_math`` (the math typeset at build time), ``light_pages`` (the theme's icons inline, the search scripts on
    the search page only) and ``bib_labels`` (the bibliography's author-year labels).
    """
    for extension in ("weblab", "build_math", "light_pages", "bib_labels"):
        app.setup_extension(extension)
    app.connect("config-inited", configure_offline_assets, priority=400)
    app.connect("html-page-context", drop_duplicate_scripts, priority=900)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
