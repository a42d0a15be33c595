"""The README's example runs as it is printed (a doctest), and the README stays a front door.

The example's printed numbers have an analytic oracle, stated beside it in the README: FLC alone makes the depth
loop a double pole at -lambda, whose 8 m step settles into the 2 % band at t = 58.3 s, where
(1 + lambda t) exp(-lambda t) = 0.02, without overshoot, and peaks in speed at 8 lambda / e = 0.29 m/s.
"""

from __future__ import annotations

import doctest
import math
import re
from pathlib import Path

from scipy.optimize import brentq

ROOT = Path(__file__).resolve().parents[1]
README = ROOT / "README.md"


def test_readme_example_runs_as_printed():
    blocks = re.findall(r"^```python\n(.*?)^```$", README.read_text(encoding="utf-8"), re.MULTILINE | re.DOTALL)
    assert len(blocks) == 1
    test = doctest.DocTestParser().get_doctest(blocks[0], {}, "README.md", str(README), 0)
    assert len(test.examples) == 5, "the README's example is five lines"
    runner = doctest.DocTestRunner(optionflags=doctest.ELLIPSIS)
    runner.run(test)
    assert runner.summarize(verbose=False).failed == 0


def test_readme_example_prints_the_analytic_answer():
    lam, step = 0.1, 8.0
    settling = brentq(lambda t: (1 + lam * t) * math.exp(-lam * t) - 0.02, 1.0, 200.0)
    expected = f"settles in {settling:.0f} s, overshoot 0 %, peak speed {step * lam / math.e:.2f} m/s"
    printed = re.search(r"^settles in .*$", README.read_text(encoding="utf-8"), re.MULTILINE).group(0)
    assert printed == expected
    assert f"t = {settling:.1f} s" in README.read_text(encoding="utf-8")


def test_readme_is_a_front_door():
    text = README.read_text(encoding="utf-8")
    assert len(text.splitlines()) <= 125
    assert text.index("make book") < text.index("## rovlib") and text.index("make test") < text.index("## rovlib")
    assert not re.search(r"\bissue \d+|\bbranch i\d+|\bi\d+-notebooks", text)
