"""rovlib's modules import one way: the graph of their imports of one another, those for type checking included,
has no cycle, so each concept lives in one module that the modules built on it import."""

import ast
import graphlib
import pathlib

import rovlib

PACKAGE = pathlib.Path(rovlib.__file__).parent


def _module_name(path: pathlib.Path) -> str:
    parts = path.relative_to(PACKAGE.parent).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def _imports(path: pathlib.Path, modules: set[str]) -> set[str]:
    """The rovlib modules that the module at `path` imports, wherever the import statement stands."""
    name = _module_name(path)
    package = name if path.name == "__init__.py" else name.rpartition(".")[0]
    found = set()
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.ImportFrom):
            base = package
            for _ in range(node.level - 1):
                base = base.rpartition(".")[0]
            target = (f"{base}.{node.module}" if node.module else base) if node.level else node.module
            candidates = [target] + [f"{target}.{alias.name}" for alias in node.names]
        elif isinstance(node, ast.Import):
            candidates = [alias.name for alias in node.names]
        else:
            continue
        found |= {c for c in candidates if c in modules}
    return found - {name}


def import_graph() -> dict[str, set[str]]:
    paths = sorted(PACKAGE.rglob("*.py"))
    modules = {_module_name(p) for p in paths}
    # A package's __init__ re-exports its modules; the modules' own imports are what must not go round.
    return {_module_name(p): _imports(p, modules) - {m for m in modules if m.startswith(_module_name(p) + ".")}
            for p in paths if p.name != "__init__.py"} | {
        _module_name(p): set() for p in paths if p.name == "__init__.py"}


def test_the_import_graph_has_no_cycle():
    graph = import_graph()
    try:
        order = list(graphlib.TopologicalSorter(graph).static_order())
    except graphlib.CycleError as error:
        raise AssertionError(f"rovlib's modules import each other in a circle: {' -> '.join(error.args[1])}")
    assert set(order) >= set(graph)


def test_the_graph_sees_the_imports_of_parts_and_digital():
    # The oracle above is only as good as the graph: it must see these edges, written in three styles.
    graph = import_graph()
    assert {"rovlib.estimation", "rovlib._validate"} <= graph["rovlib.parts"]
    assert {"rovlib.parts", "rovlib.estimation", "rovlib.simulation"} <= graph["rovlib.digital"]
    assert "rovlib.estimation" in graph["rovlib.labs.web"]
    assert "rovlib.digital" not in graph["rovlib.parts"]
