"""The type stubs (python/peristome.pyi) name exactly what the module defines, with the same
parameters."""

import ast
import inspect
import types
from pathlib import Path

import peristome

STUBS = ast.parse((Path(__file__).parent.parent / "peristome.pyi").read_text())


def public(names):
    return {n for n in names if not n.startswith("_") or n == "__version__"}


def stub_members(body):
    """Names defined in a stub body, with the parameters of each function."""
    out = {}
    for node in body:
        if isinstance(node, ast.FunctionDef):
            args = [a.arg for a in node.args.args if a.arg != "self"]
            out[node.name] = args
        elif isinstance(node, ast.ClassDef):
            out[node.name] = node
        elif isinstance(node, ast.AnnAssign):
            out[node.target.id] = None
    return out


def parameters(function):
    return [p for p in inspect.signature(function).parameters if p != "self"]


def test_the_module_and_its_stubs_name_the_same_things():
    stubs = stub_members(STUBS.body)
    # The package's extension submodule (maturin's layout) is not part of the interface.
    defined = [n for n in dir(peristome) if not isinstance(getattr(peristome, n), types.ModuleType)]
    assert public(stubs) == public(defined)
    for name, stub in stubs.items():
        if isinstance(stub, list):
            assert stub == parameters(getattr(peristome, name)), name


def test_the_classes_and_their_stubs_have_the_same_members():
    stubs = stub_members(STUBS.body)
    for name in ("Surface", "Capture"):
        members = stub_members(stubs[name].body)
        cls = getattr(peristome, name)
        assert public(members) == public(dir(cls)) - {"__version__"}, name
        for member, stub in members.items():
            attribute = inspect.getattr_static(cls, member)
            if isinstance(stub, list) and callable(attribute) and not member.startswith("_"):
                assert stub == parameters(getattr(cls, member)), f"{name}.{member}"
