"""The type stub of the compiled module (_core.pyi) against the module itself: the same
functions in each part, with the same parameters in the same order, taken from the
signatures pybind11 writes into each function's docstring."""
import ast
import pathlib
import re

import addedmass
from addedmass import _core

STUB = pathlib.Path(addedmass.__file__).with_name("_core.pyi")


def stub_functions():
    tree = ast.parse(STUB.read_text())
    out = {}
    for node in tree.body:
        if isinstance(node, ast.ClassDef) and node.name in ("theory", "dem", "compare"):
            for item in node.body:
                if isinstance(item, ast.FunctionDef):
                    out[(node.name, item.name)] = [a.arg for a in item.args.args]
    return out


def module_functions():
    out = {}
    for part in ("theory", "dem", "compare"):
        module = getattr(_core, part)
        for name in dir(module):
            value = getattr(module, name)
            if name.startswith("_") or isinstance(value, type):
                continue
            signature = (value.__doc__ or "").splitlines()[0]
            match = re.match(rf"{name}\((.*)\) ->", signature)
            assert match, f"{part}.{name}: no signature in {signature!r}"
            parameters = [p.split(":")[0].strip() for p in re.split(r",(?![^\[]*\])", match.group(1)) if p.strip()]
            out[(part, name)] = parameters
    return out


def test_the_stub_lists_every_function_of_the_module_with_its_parameters():
    stub, module = stub_functions(), module_functions()
    assert set(stub) == set(module)
    for key, parameters in module.items():
        assert stub[key] == parameters, key


def test_the_stub_lists_the_modules_classes_and_exceptions():
    tree = ast.parse(STUB.read_text())
    top = {node.name for node in tree.body if isinstance(node, ast.ClassDef)}
    assert {"NoSolution", "PreparationStopped", "theory", "dem", "compare"} <= top
    dem = next(node for node in tree.body if isinstance(node, ast.ClassDef) and node.name == "dem")
    classes = {item.name for item in dem.body if isinstance(item, ast.ClassDef)}
    assert classes == {name for name in dir(_core.dem) if isinstance(getattr(_core.dem, name), type)}
