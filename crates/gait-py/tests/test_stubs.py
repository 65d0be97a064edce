"""The stub file `_core.pyi` lists exactly the public names of the extension module (a
stubtest-free check, parsing the stub with `ast`)."""

import ast
import importlib.resources
import inspect
from pathlib import Path

import gaitdyn
from gaitdyn import _core

STUB = Path(_core.__file__).with_name("_core.pyi")


def _public(name):
    return not name.startswith("_") or name == "__version__"


def _stub_tree():
    return ast.parse(STUB.read_text(encoding="utf-8"))


def _names(body):
    """Names a stub body defines (classes, functions, annotated or plain assignments)."""
    out = set()
    for node in body:
        if isinstance(node, (ast.ClassDef, ast.FunctionDef, ast.AsyncFunctionDef)):
            out.add(node.name)
        elif isinstance(node, ast.AnnAssign) and isinstance(node.target, ast.Name):
            out.add(node.target.id)
        elif isinstance(node, ast.Assign):
            out.update(t.id for t in node.targets if isinstance(t, ast.Name))
    return {n for n in out if _public(n)}


def test_stub_and_py_typed_are_installed():
    assert STUB.is_file()
    assert (importlib.resources.files("gaitdyn") / "py.typed").is_file()


def test_module_names_match_stub():
    runtime = {n for n in dir(_core) if _public(n)}
    assert _names(_stub_tree().body) == runtime


def test_class_members_match_stub():
    classes = {n.name: n for n in _stub_tree().body if isinstance(n, ast.ClassDef)}
    for name, node in classes.items():
        if not _public(name):
            continue
        cls = getattr(_core, name)
        runtime = {m for m in vars(cls) if not m.startswith("_")}
        if issubclass(cls, BaseException):
            runtime = set()  # exceptions add no members of their own
        assert _names(node.body) == runtime, name


def test_stub_signatures_match_runtime():
    """Parameter names and kinds (positional / keyword-only) of every method agree."""
    stub_cls = next(
        n for n in _stub_tree().body if isinstance(n, ast.ClassDef) and n.name == "OnyshkoWinter"
    )
    for node in stub_cls.body:
        if not isinstance(node, ast.FunctionDef) or node.name.startswith("_"):
            continue
        if any(isinstance(d, ast.Name) and d.id == "property" for d in node.decorator_list):
            continue
        stub_args = [a.arg for a in node.args.posonlyargs + node.args.args]
        if stub_args and stub_args[0] == "self":
            stub_args = stub_args[1:]
        stub_kwonly = [a.arg for a in node.args.kwonlyargs]
        stub_kwargs = node.args.kwarg.arg if node.args.kwarg else None
        sig = inspect.signature(getattr(gaitdyn.OnyshkoWinter, node.name))
        params = [p for p in sig.parameters.values() if p.name != "self"]
        runtime_args = [
            p.name for p in params if p.kind not in (p.KEYWORD_ONLY, p.VAR_KEYWORD)
        ]
        runtime_kwonly = [p.name for p in params if p.kind == p.KEYWORD_ONLY]
        runtime_kwargs = next((p.name for p in params if p.kind == p.VAR_KEYWORD), None)
        assert (stub_args, stub_kwonly, stub_kwargs) == (
            runtime_args,
            runtime_kwonly,
            runtime_kwargs,
        ), node.name


def test_package_reexports_everything_public():
    runtime = {n for n in dir(_core) if _public(n)}
    # Everything public in _core, plus the pure-Python helpers of __init__.py.
    assert set(gaitdyn.__all__) == runtime | {"sweep_scenario"}


def test_package_docstring_example_runs():
    import doctest

    result = doctest.testmod(gaitdyn, raise_on_error=False)
    assert result.attempted > 0 and result.failed == 0
