"""The library's dependencies in pyproject.toml hold the book's pins in environment.txt."""

import pathlib
import tomllib

from packaging.requirements import Requirement

ROOT = pathlib.Path(__file__).resolve().parent.parent


def _pins() -> dict[str, str]:
    pins = {}
    for line in (ROOT / "environment.txt").read_text(encoding="utf-8").splitlines():
        line = line.split("#")[0].strip()
        if "==" in line:
            name, version = line.split("==")
            pins[name.strip().lower()] = version.strip()
    return pins


def test_every_library_dependency_is_pinned_and_its_range_holds_the_pin():
    dependencies = tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))["project"]["dependencies"]
    pins = _pins()
    for text in dependencies:
        requirement = Requirement(text)
        name = requirement.name.lower()
        if name == "pillow":  # not pinned in environment.txt: it comes with matplotlib
            continue
        assert name in pins, f"{name} is a dependency of rovlib but has no pin in environment.txt"
        assert requirement.specifier.contains(pins[name]), f"{text} does not hold the pin {name}=={pins[name]}"


def test_the_qp_solver_is_a_dependency():
    names = {Requirement(t).name.lower() for t in
             tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))["project"]["dependencies"]}
    assert "daqp" in names and "daqp" in _pins()
