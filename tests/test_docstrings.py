"""Every rovlib module has a docstring and __all__; every public object a numpydoc docstring that parses."""

import importlib
import inspect
import pkgutil
import warnings

import pytest
from numpydoc.docscrape import ClassDoc, FunctionDoc

import rovlib

MODULES = [importlib.import_module(f"rovlib.{info.name}") for info in pkgutil.iter_modules(rovlib.__path__)
           if not info.name.startswith("_")]


@pytest.mark.parametrize("module", MODULES, ids=lambda m: m.__name__)
def test_module_has_docstring_and_all(module):
    assert module.__doc__ and module.__doc__.strip()
    assert isinstance(module.__all__, list) and module.__all__
    for name in module.__all__:
        assert hasattr(module, name), f"{module.__name__}.__all__ lists missing {name}"


PUBLIC = [(module.__name__, name, getattr(module, name)) for module in MODULES for name in module.__all__
          if inspect.isfunction(getattr(module, name)) or inspect.isclass(getattr(module, name))]


@pytest.mark.parametrize("module_name, name, obj", PUBLIC, ids=[f"{m}.{n}" for m, n, _ in PUBLIC])
def test_public_docstring_parses_as_numpydoc(module_name, name, obj):
    assert obj.__doc__ and obj.__doc__.strip(), f"{module_name}.{name} has no docstring"
    with warnings.catch_warnings():
        warnings.simplefilter("error", UserWarning)  # numpydoc reports malformed sections as UserWarning
        doc = ClassDoc(obj) if inspect.isclass(obj) else FunctionDoc(obj)
    if inspect.isfunction(obj):
        documented = {p.name.split(":")[0].strip() for p in doc["Parameters"]}
        documented = {n.strip() for entry in documented for n in entry.split(",")}
        signature = [p for p in inspect.signature(obj).parameters if p not in ("self",)]
        missing = [p for p in signature if p not in documented]
        assert not missing, f"{module_name}.{name}: parameters not documented: {missing}"
        assert doc["Returns"] or doc["Yields"], f"{module_name}.{name} has no Returns section"
