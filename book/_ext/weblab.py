"""Serve the static labs (``weblab/``) from the built book, and keep the widget manager off pages without widgets.

A lab in a chapter is a Markdown cell holding ``<div class="rov-lab" data-lab="flc"></div>`` (or ``pid``,
``pole_placement``, ``lqr``), right after the ipywidgets lab's code cell, whose output the book removes (myst-nb's
``remove-output`` tag). In Jupyter the div is an empty line and the ipywidgets lab is live; in the HTML book the
div becomes the live JavaScript lab. This extension

- writes into ``_static/weblab/``: ``rov-lab.js``, one classic script made of the ES modules of `SOURCES`: the
  numerics (``laws.js``, ``designs.js``, ... ``labs.js``, with ``open_loop.js`` and ``comparison.js``, chapters 1 and
  6's labs, and ``qp.js``, ``mpc.js`` and ``mpc_lab.js``, chapter 12's: its QP solver, law and lab), then the page
  (``format.js``, ``dom.js``, ``controls.js``, ``plots.js``, ``readout.js`` and ``page.js``, the entry). Browsers refuse module scripts on pages opened from ``file://``, so their ``export``
  keywords and their imports of one another (``import {...} from "./name.js"``) are dropped and all are wrapped in
  one function, in the order of `SOURCES`, each module after those it imports; minified by terser, with
  ``rov-lab.src.js``, the readable bundle, beside it and named by its source map), ``page.css``, and
  ``rov-lab-config.js``, the configuration from `rovlib.labs.web.config_script`
  (vehicles, slider ranges and defaults, run-length rule, specification, palette: Python is their one source),
  and ``rov-lab-noise.js``, the seeded depth noise of the sampled labs (`rovlib.labs.web.noise_script`);
- adds to each page that has a lab, and only to those, uPlot (vendored by ``make book`` into ``_vendor/uplot/``
  from the pinned npm package), the configuration and the labs' script and style, and the noise to the pages of
  the labs that read it (`rovlib.labs.web.NOISY_LABS`);
- removes the widget manager (require.js, the HTML manager, its shim) and the stored widget state from every page
  that shows no widget: executing a notebook stores the labs' widget state in its metadata even when the book
  hides their outputs, and myst-nb would then load 3.6 MB of widget manager for nothing.
"""

from __future__ import annotations

import re
import shutil
import subprocess
from pathlib import Path
from typing import Any

from docutils import nodes
from sphinx.application import Sphinx
from sphinx.util import logging

logger = logging.getLogger(__name__)

ROOT = Path(__file__).resolve().parents[2]
WEBLAB = ROOT / "weblab"
# each module after the modules it imports (open_loop.js registers its lab in labs.js's LAB_RUNNERS as it loads);
# engine.js, which only re-exports the numerics for Node, is not one of them
SOURCES = ("laws.js", "designs.js", "optimal.js", "twodof.js", "references.js", "parts.js", "simulation.js",
           "metrics.js", "specification.js", "cycles.js", "smc.js", "comparison.js", "labs.js", "open_loop.js",
           "qp.js", "mpc.js", "mpc_lab.js", "format.js", "dom.js", "controls.js", "plots.js", "readout.js", "page.js")
STATIC = "weblab"
UPLOT = ("uplot/uPlot.iife.min.js", "uplot/uPlot.min.css")
TERSER = ROOT / "node_modules" / "terser" / "bin" / "terser"
_LAB_DIV = re.compile(r'<div\b[^>]*\bclass="rov-lab"[^>]*\bdata-lab="([a-z_]+)"')
_IMPORT = re.compile(r'^import \{[^}]*\} from "\./([\w-]+\.js)";[^\n]*\n', re.MULTILINE)
_EXPORT = re.compile(r"^export (?=(function|const|let|class) )", re.MULTILINE)
_WIDGET_VIEW = "application/vnd.jupyter.widget-view+json"
_WIDGET_STATE = "application/vnd.jupyter.widget-state+json"


def bundle(sources: dict[str, str]) -> str:
    """One classic script from the ES modules: their imports of one another and ``export`` keywords dropped.

    Raises
    ------
    ValueError
        If a module uses another import or export form than these (it would not work as a classic script), or
        imports a module that does not come before it in `sources` (its definitions would not be there yet).
    """
    parts = []
    for name, text in sources.items():
        earlier = list(sources)[:list(sources).index(name)]
        missing = [m for m in _IMPORT.findall(text) if m not in earlier]
        if missing:
            raise ValueError(f"weblab/{name} imports {', '.join(missing)}, which must come before it in SOURCES")
        text = _EXPORT.sub("", _IMPORT.sub("", text))
        leftover = re.search(r"^\s*(import|export)\b.*$", text, re.MULTILINE)
        if leftover:
            raise ValueError(f"weblab/{name}: {leftover.group(0).strip()!r} has no classic-script form; use "
                             "`export function|const|class` and `import {...} from \"./name.js\"` only")
        parts.append(f"// ---- weblab/{name}\n{text}")
    body = "\n".join(parts)
    return ("// The book's static labs: the ES modules of weblab/ in one classic script "
            "(book/_ext/weblab.py).\n(function () {\n\"use strict\";\n" + body +
            "\n// the answer boxes' design checks run the lab's engine (book/_ext/answers.py)\n"
            "window.ROV_LAB_ENGINE = {runLab, publicMetrics};\n"
            "function start() {\n  if (!window.ROV_LAB_CONFIG || !window.uPlot) {\n"
            "    console.error(\"rov-lab: the configuration or uPlot did not load\");\n    return;\n  }\n"
            "  const config = window.ROV_LAB_CONFIG;\n"
            "  if (window.ROV_LAB_NOISE) config.noise = window.ROV_LAB_NOISE;\n"
            "  mountAll(document, config, window.uPlot);\n}\n"
            "if (document.readyState === \"loading\") document.addEventListener(\"DOMContentLoaded\", start);\n"
            "else start();\n})();\n")


def _labs_in(doctree: nodes.Node | None) -> list[str]:
    if doctree is None:
        return []
    found = []
    for node in doctree.findall(nodes.raw):
        if "html" in node.get("format", "").split():
            found += _LAB_DIV.findall(node.astext())
    return found


def _has_widgets(doctree: nodes.Node | None) -> bool:
    if doctree is None:
        return False
    return any(_WIDGET_VIEW in node.astext() for node in doctree.findall(nodes.raw))


def check_labs(app: Sphinx, doctree: nodes.document, docname: str) -> None:
    """Warn (an error with -W) about a lab div whose data-lab names no lab of the configuration."""
    from rovlib.labs import settings

    for name in _labs_in(doctree):
        if name not in settings.LABS:
            logger.warning(f"{docname}: <div class=\"rov-lab\" data-lab=\"{name}\">: no such lab; one of "
                           f"{sorted(settings.LABS)}", location=docname)


def add_lab_assets(app: Sphinx, pagename: str, templatename: str, context: dict[str, Any],
                   doctree: Any) -> None:
    """Give pages with labs their scripts; take the widget manager off pages without widgets."""
    labs = _labs_in(doctree)
    if labs:
        from rovlib.labs import web

        app.add_css_file(UPLOT[1])
        app.add_css_file(f"{STATIC}/page.css")
        noise = [f"{STATIC}/rov-lab-noise.js"] if set(labs) & set(web.NOISY_LABS) else []
        for script in (UPLOT[0], f"{STATIC}/rov-lab-config.js", *noise, f"{STATIC}/rov-lab.js"):
            app.add_js_file(script, defer="defer")  # in order, after parsing: nothing blocks the text
    if not _has_widgets(doctree):
        manager = {f"_static/{name}" for name in app.config.nb_ipywidgets_js} | set(app.config.nb_ipywidgets_js)
        scripts = context.get("script_files")
        if isinstance(scripts, list):
            scripts[:] = [s for s in scripts if not (
                str(getattr(s, "filename", s)) in manager
                or getattr(s, "attributes", {}).get("type") == _WIDGET_STATE)]


def minify(source: Path, target: Path) -> bool:
    """Minify the labs' script with terser (pinned in package-lock.json), beside its source map ``target.map``,
    which holds ``source`` (the readable bundle, kept beside it) for a browser's developer tools. False, and nothing
    written, without Node or terser (`make book` installs it with npm): the page then serves the readable bundle."""
    node = shutil.which("node")
    if node is None or not TERSER.is_file():
        logger.info("weblab: no terser in node_modules/ (run `make book`); the labs' script is served unminified")
        return False
    subprocess.run([node, str(TERSER), source.name, "--compress", "--mangle", "--output", target.name,
                    "--source-map", f"url='{target.name}.map'"], cwd=target.parent, check=True, capture_output=True,
                   timeout=300)
    return True


def write_lab_files(app: Sphinx, exception: Exception | None) -> None:
    """Write the labs' script, style and configuration into ``_static/weblab/``."""
    if exception is not None or app.builder is None or app.builder.format != "html":
        return
    from rovlib.labs import web

    out = Path(app.builder.outdir) / "_static" / STATIC
    out.mkdir(parents=True, exist_ok=True)
    sources = {name: (WEBLAB / name).read_text(encoding="utf-8") for name in SOURCES}
    readable = out / "rov-lab.src.js"
    readable.write_text(bundle(sources), encoding="utf-8")
    if not minify(readable, out / "rov-lab.js"):
        readable.replace(out / "rov-lab.js")
    (out / "page.css").write_text((WEBLAB / "page.css").read_text(encoding="utf-8"), encoding="utf-8")
    (out / "rov-lab-config.js").write_text(web.config_script(), encoding="utf-8")
    (out / "rov-lab-noise.js").write_text(web.noise_script(), encoding="utf-8")
    if not (Path(app.builder.outdir) / "_static" / UPLOT[0]).is_file():
        logger.warning("weblab: _vendor/uplot/ is missing (run `make book`, which vendors uPlot with npm); the "
                       "static labs cannot draw")


def setup(app: Sphinx) -> dict[str, Any]:
    """Register the lab check, the per-page assets and the files written after the build."""
    app.connect("doctree-resolved", check_labs)
    app.connect("html-page-context", add_lab_assets, priority=800)
    app.connect("build-finished", write_lab_files)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
