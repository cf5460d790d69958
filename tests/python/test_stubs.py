"""The hand-written stubs (__init__.pyi, plot.pyi) name exactly what the modules export."""
import ast
import os

import pytest

hjtab = pytest.importorskip("hjtab", reason="the hjtab module is not built")
import hjtab.plot  # noqa: E402


def stub_names(path):
    tree = ast.parse(open(path, encoding="utf-8").read())
    top, classes = set(), {}
    for node in tree.body:
        if isinstance(node, (ast.FunctionDef, ast.ClassDef)):
            top.add(node.name)
        if isinstance(node, ast.ClassDef):
            members = set()
            for item in node.body:
                if isinstance(item, ast.FunctionDef):
                    members.add(item.name)
                elif isinstance(item, ast.AnnAssign):
                    members.add(item.target.id)
            classes[node.name] = members
    return top, classes


def public(names):
    return {n for n in names if not n.startswith("_")}


def test_package_stub_matches_the_module():
    top, classes = stub_names(os.path.join(os.path.dirname(hjtab.__file__), "__init__.pyi"))
    exported = set(hjtab.__all__) - {"__version__"}
    assert public(dir(hjtab._hjtab)) <= exported  # every binding is exported
    assert public(top) == exported
    for name, members in classes.items():
        cls = getattr(hjtab, name)
        if issubclass(cls, Exception):  # `code` is set on each instance
            assert members == {"code"}
            continue
        assert public(members) == public(vars(cls)), name


def test_plot_stub_matches_the_module():
    top, _ = stub_names(os.path.join(os.path.dirname(hjtab.plot.__file__), "plot.pyi"))
    assert top == set(hjtab.plot.__all__)
