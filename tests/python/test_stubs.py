"""The stubs of the compiled module (python/sand/_sand.pyi) against the module itself: every public
name, class member and parameter of sand._sand has its stub, and every stub names something the
module has, so neither can change without the other. And the package is marked typed (py.typed)."""
import ast
import os
import re

import pytest

import sand
from sand import _sand

SOURCE = os.environ.get("SAND_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
STUB = os.path.join(SOURCE, "python", "sand", "_sand.pyi")


def stub_tree():
    with open(STUB, encoding="utf-8") as f:
        return ast.parse(f.read(), STUB)


def members(body):
    """name -> node of the functions, classes and annotated or assigned names in a stub body."""
    out = {}
    for node in body:
        if isinstance(node, (ast.FunctionDef, ast.ClassDef)):
            out[node.name] = node
        elif isinstance(node, ast.AnnAssign) and isinstance(node.target, ast.Name):
            out[node.target.id] = node
        elif isinstance(node, ast.Assign):
            for t in node.targets:
                if isinstance(t, ast.Name):
                    out[t.id] = node
    return out


def public(obj, base):
    """The public names obj has beyond what `base` has (a class's own members, a module's names)."""
    inherited = set(dir(base))
    return {n for n in dir(obj) if not n.startswith("_") and n not in inherited}


def split_top(text):
    """Split 'a: int, b: List[int, str] = 3' at the commas outside brackets."""
    parts, depth, cur = [], 0, ""
    for ch in text:
        if ch in "([{":
            depth += 1
        elif ch in ")]}":
            depth -= 1
        if ch == "," and depth == 0:
            parts.append(cur)
            cur = ""
        else:
            cur += ch
    if cur.strip():
        parts.append(cur)
    return [p.strip() for p in parts]


def runtime_params(fn, name):
    """Parameter names from pybind11's signature line 'name(a: int, b: str = 'x') -> ...'."""
    doc = fn.__doc__ or ""
    m = re.match(re.escape(name) + r"\((.*)\) -> ", doc.splitlines()[0] if doc else "")
    assert m, f"{name}: no pybind11 signature in its docstring: {doc[:80]!r}"
    names = [re.match(r"\*{0,2}(\w+)", p).group(1) for p in split_top(m.group(1))]
    return [n for n in names if n != "self"]


def stub_params(node):
    args = [a.arg for a in node.args.args]
    return [a for a in args if a != "self"]


def check_function(fn, node, name):
    assert isinstance(node, ast.FunctionDef), f"{name}: the stub is not a function"
    assert runtime_params(fn, name.split(".")[-1]) == stub_params(node), name


def check_class(cls, node, name, base):
    assert isinstance(node, ast.ClassDef), f"{name}: the stub is not a class"
    stub = {k: v for k, v in members(node.body).items() if not k.startswith("_")}
    have = public(cls, base)
    assert have - set(stub) == set(), f"{name}: members without a stub"
    assert set(stub) - have == set(), f"{name}: stubs of members the class lacks"
    for n in sorted(have):
        attr = cls.__dict__.get(n)
        if isinstance(attr, staticmethod):
            attr = attr.__func__
        if callable(attr) and not isinstance(attr, property) and type(attr).__name__ in (
                "builtin_function_or_method", "instancemethod"):
            check_function(getattr(cls, n), stub[n], f"{name}.{n}")
        elif isinstance(attr, property):
            assert not isinstance(stub[n], ast.ClassDef), f"{name}.{n}"
    if "__init__" in cls.__dict__:
        check_function(cls.__init__, members(node.body).get("__init__"), f"{name}.__init__")


def test_every_public_name_of_the_module_has_a_stub_and_back():
    stub = members(stub_tree().body)
    have = {n for n in dir(_sand) if not n.startswith("_")}
    assert have - set(stub) == set(), "names of sand._sand without a stub in _sand.pyi"
    assert set(stub) - have == set(), "stubs in _sand.pyi of names sand._sand lacks"


def test_the_stubs_have_the_signatures_and_members_of_the_module():
    stub = members(stub_tree().body)
    checked = 0
    for n in sorted(n for n in dir(_sand) if not n.startswith("_")):
        obj = getattr(_sand, n)
        if n == "recipe":  # the submodule: a class of its members in the stub
            sub = members(stub[n].body)
            names = {x for x in dir(obj) if not x.startswith("_")}
            assert names ^ set(sub) == set(), f"recipe: {names ^ set(sub)}"
            for x in sorted(names):
                o = getattr(obj, x)
                if isinstance(o, type) and not issubclass(o, BaseException):
                    check_class(o, sub[x], f"recipe.{x}", object)
                elif callable(o) and not isinstance(o, type):
                    check_function(o, sub[x], f"recipe.{x}")
                checked += 1
        elif isinstance(obj, type) and issubclass(obj, BaseException):
            assert isinstance(stub[n], ast.ClassDef)
        elif isinstance(obj, type):
            check_class(obj, stub[n], n, object)
        else:
            check_function(obj, stub[n], n)
        checked += 1
    assert checked > 30


def test_a_stale_stub_would_fail():
    # the checks above on a stub that lost a function, a parameter and a member: each is caught
    tree = stub_tree()
    body = [n for n in tree.body if not (isinstance(n, ast.FunctionDef) and n.name == "measure")]
    assert {n for n in dir(_sand) if not n.startswith("_")} - set(members(body)) == {"measure"}
    gen = members(tree.body)["generate"]
    gen.args.args = gen.args.args[:-1]
    with pytest.raises(AssertionError):
        check_function(_sand.generate, gen, "generate")
    mat = members(tree.body)["Material"]
    mat.body = [n for n in mat.body if not (isinstance(n, ast.FunctionDef) and n.name == "m0")]
    with pytest.raises(AssertionError):
        check_class(_sand.Material, mat, "Material", object)


def test_the_package_is_typed_and_ships_its_stubs():
    pkg = os.path.dirname(sand.__file__)
    assert os.path.isfile(os.path.join(pkg, "py.typed"))
    with open(os.path.join(pkg, "_sand.pyi"), encoding="utf-8") as a, open(STUB, encoding="utf-8") as b:
        assert a.read() == b.read(), "the package's _sand.pyi is not the source's (rebuild)"
