"""book/_ext/weblab.py's bundle: the labs' ES modules as one classic script that runs as the modules do.

The oracle is the ES modules themselves, which the Node tests check against rovlib (``weblab/fixtures.json``): run
in Node as a classic script, the bundle must give every lab at its defaults the metrics the modules give.
"""

from __future__ import annotations

import json
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
EXT = ROOT / "book" / "_ext"
WEBLAB = ROOT / "weblab"

# Node: evaluate the bundle with a window and a loaded document, then run each lab both ways
COMPARE = """
import {readFileSync} from "node:fs";
import vm from "node:vm";
import {runLab} from "./engine.js";
import {publicMetrics} from "./readout.js";
const config = JSON.parse(readFileSync("fixtures.json", "utf8")).config;
const errors = [];
const context = {window: {}, document: {readyState: "complete"}, console: {error: m => errors.push(m)}};
vm.runInNewContext(readFileSync(process.argv[2], "utf8"), context);
const bundled = context.window.ROV_LAB_ENGINE;
const out = {errors, labs: {}};
for (const [name, lab] of Object.entries(config.labs)) {
  const values = Object.fromEntries(lab.parameters.map(p => [p.name, p.default]));
  const metrics = run => JSON.stringify(run.publicMetrics(run.runLab(config, name, values)));
  out.labs[name] = [metrics(bundled), metrics({runLab, publicMetrics})];
}
console.log(JSON.stringify(out));
"""


@pytest.fixture(scope="module")
def weblab():
    sys.path.insert(0, str(EXT))
    import weblab

    return weblab


def _sources(weblab) -> dict[str, str]:
    return {name: (WEBLAB / name).read_text(encoding="utf-8") for name in weblab.SOURCES}


def test_sources_hold_every_module_the_page_imports(weblab) -> None:
    """SOURCES is the page's entry and every module it imports, directly or through another, each once."""
    found, todo = set(), ["page.js"]
    while todo:
        name = todo.pop()
        if name not in found:
            found.add(name)
            todo += re.findall(r'^import \{[^}]*\} from "\./([\w-]+\.js)";', (WEBLAB / name).read_text(), re.MULTILINE)
    assert sorted(weblab.SOURCES) == sorted(found) and len(set(weblab.SOURCES)) == len(weblab.SOURCES)


def test_bundle_drops_the_imports_and_exports_and_refuses_a_module_before_its_imports(weblab) -> None:
    text = weblab.bundle(_sources(weblab))
    assert not re.search(r"^\s*(import|export)\b", text, re.MULTILINE)
    a = 'export function f() { return 1; }\n'
    b = 'import {f} from "./a.js";\nexport const g = () => f();\n'
    assert "const g = () => f();" in weblab.bundle({"a.js": a, "b.js": b})
    with pytest.raises(ValueError, match="b.js imports a.js, which must come before it in SOURCES"):
        weblab.bundle({"b.js": b, "a.js": a})
    with pytest.raises(ValueError, match="no classic-script form"):
        weblab.bundle({"c.js": 'import x from "jsep";\n'})


def test_bundle_runs_every_lab_as_the_modules_do(weblab, tmp_path: Path) -> None:
    if shutil.which("node") is None:
        if os.environ.get("BROWSER_TESTS_REQUIRED", "").strip().lower() not in ("", "0", "false", "no"):
            pytest.fail("node is not installed, and BROWSER_TESTS_REQUIRED is set")
        pytest.skip("node is not installed: the bundle did not run")
    script = tmp_path / "rov-lab.src.js"
    script.write_text(weblab.bundle(_sources(weblab)), encoding="utf-8")
    compare = WEBLAB / f".bundle-compare-{os.getpid()}.mjs"   # beside the modules, which it imports
    compare.write_text(COMPARE, encoding="utf-8")
    try:
        result = subprocess.run(["node", compare.name, str(script)], cwd=WEBLAB, capture_output=True, text=True,
                                timeout=300)
    finally:
        compare.unlink()
    assert result.returncode == 0, result.stderr[-3000:]
    out = json.loads(result.stdout)
    # without uPlot and the configuration the page's start says so and mounts nothing
    assert out["errors"] == ["rov-lab: the configuration or uPlot did not load"]
    labs = json.loads((WEBLAB / "fixtures.json").read_text())["config"]["labs"]
    assert sorted(out["labs"]) == sorted(labs)
    for name, (bundled, modules) in out["labs"].items():
        assert json.loads(modules), name
        assert bundled == modules, name
