"""The module as a whole: the stub lists what the module has, every function is documented, Error."""
import ast
import inspect
import pathlib

import vsrrt

STUB = pathlib.Path(vsrrt.__file__).with_name("__init__.pyi")


def stub_names():
    tree = ast.parse(STUB.read_text())
    names = {}
    for node in tree.body:
        if isinstance(node, (ast.FunctionDef, ast.ClassDef)):
            members = {n.name for n in node.body if isinstance(n, ast.FunctionDef)}
            members |= {n.target.id for n in node.body if isinstance(n, ast.AnnAssign)}
            names[node.name] = members
        elif isinstance(node, ast.AnnAssign):
            names[node.target.id] = set()
    return names


def public(obj):
    return {n for n in dir(obj) if not n.startswith("_")}


def test_the_stub_lists_every_public_name_and_member():
    stub = stub_names()
    assert public(vsrrt) - {"annotations"} <= set(stub), "missing in the stub"
    for name, members in stub.items():
        assert hasattr(vsrrt, name), f"the stub names {name}, the module has none"
        obj = getattr(vsrrt, name)
        if inspect.isclass(obj) and not issubclass(obj, Exception):
            ours = public(obj) - {"name", "value"}  # pybind11's enum machinery
            if hasattr(obj, "__members__"):
                ours -= set(obj.__members__)
                members = members - set(obj.__members__)
            assert ours <= members, f"{name}: {sorted(ours - members)} missing in the stub"
            members = {m for m in members if not m.startswith("_")}
            assert members <= public(obj), f"{name}: the stub has {sorted(members - public(obj))}"


def test_every_function_and_class_is_documented():
    for name in public(vsrrt):
        obj = getattr(vsrrt, name)
        if callable(obj):
            doc = (obj.__doc__ or "").strip()
            # pybind11 puts the signature first; a docstring follows it.
            lines = [line for line in doc.splitlines() if line.strip() and not line.startswith(name + "(")]
            assert lines, f"{name} has no docstring"


def test_error_is_a_value_error():
    assert issubclass(vsrrt.Error, ValueError)
    try:
        vsrrt.Robot.from_config("no_such_robot.yaml")
    except ValueError as e:
        assert "no_such_robot.yaml" in str(e)
    else:
        raise AssertionError("no error")
