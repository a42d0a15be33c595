"""book/_ext/exercise_numbers.py: each chapter numbers its exercises from 1, prefixed with the chapter's number.

A two-chapter Sphinx project with sphinx-exercise is built in a temporary folder; the oracle is what a reader sees,
the titles of the exercises and solutions in the written HTML ("Exercise 8.2", "Solution to Exercise 8.2").
"""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

CHAPTER = """# Chapter {n}

```{{exercise}}
:label: ex-{n}-first

First.
```

```{{solution}} ex-{n}-first
Answer.
```

```{{exercise}}
:label: ex-{n}-second

Second.
```
"""


def test_exercises_are_numbered_per_chapter(tmp_path: Path) -> None:
    source = tmp_path / "src"
    (source / "notebooks").mkdir(parents=True)
    (source / "index.md").write_text("# Book\n\n```{toctree}\nnotebooks/07-a\nnotebooks/08-b\n```\n")
    for n, name in ((7, "07-a"), (8, "08-b")):
        (source / "notebooks" / f"{name}.md").write_text(CHAPTER.format(n=n))
    (source / "conf.py").write_text(
        f"import sys\nsys.path.insert(0, {str(ROOT / 'book' / '_ext')!r})\n"
        "extensions = ['myst_parser', 'sphinx_exercise', 'exercise_numbers']\n"
        "myst_enable_extensions = ['colon_fence']\nnumfig = True\n")
    out = tmp_path / "html"
    # In its own process: another Sphinx build in this one (tests/test_answers_book.py) has registered
    # sphinx-exercise's nodes already, and -W would turn Sphinx's warning about that into an error.
    build = subprocess.run([sys.executable, "-m", "sphinx", "-q", "-W", "-b", "html", str(source), str(out)],
                           capture_output=True, text=True, timeout=300)
    assert build.returncode == 0, build.stderr
    titles = {}
    for name in ("07-a", "08-b"):
        text = (out / "notebooks" / f"{name}.html").read_text(encoding="utf-8")
        titles[name] = re.findall(r"(Solution to\s*<a[^>]*>\s*Exercise [\d.]+|Exercise [\d.]+)", text)
    assert [t for t in titles["07-a"] if t.startswith("Exercise")] == ["Exercise 7.1", "Exercise 7.2"]
    assert [t for t in titles["08-b"] if t.startswith("Exercise")] == ["Exercise 8.1", "Exercise 8.2"]
    assert any(re.search(r"Solution to.*Exercise 8\.1$", t) for t in titles["08-b"])
