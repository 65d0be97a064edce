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


def _stub_shape(node):
    """(positional names, keyword-only names, **kwargs name) of a stub function."""
    args = [a.arg for a in node.args.posonlyargs + node.args.args]
    if args and args[0] in ("self", "cls"):
        args = args[1:]
    kwonly = [a.arg for a in node.args.kwonlyargs]
    return args, kwonly, node.args.kwarg.arg if node.args.kwarg else None


def _runtime_shape(obj):
    params = [p for p in inspect.signature(obj).parameters.values() if p.name != "self"]
    args = [p.name for p in params if p.kind not in (p.KEYWORD_ONLY, p.VAR_KEYWORD)]
    kwonly = [p.name for p in params if p.kind == p.KEYWORD_ONLY]
    kwargs = next((p.name for p in params if p.kind == p.VAR_KEYWORD), None)
    return args, kwonly, kwargs


def test_stub_signatures_match_runtime():
    """Parameter names and kinds (positional / keyword-only) of every public method and
    function agree between the stub and the module."""
    checked = 0
    for top in _stub_tree().body:
        if isinstance(top, ast.FunctionDef) and _public(top.name):
            assert _stub_shape(top) == _runtime_shape(getattr(_core, top.name)), top.name
            checked += 1
        if not (isinstance(top, ast.ClassDef) and _public(top.name)):
            continue
        cls = getattr(_core, top.name)
        for node in top.body:
            if not isinstance(node, ast.FunctionDef) or node.name.startswith("_"):
                continue
            if any(isinstance(d, ast.Name) and d.id == "property" for d in node.decorator_list):
                continue
            assert _stub_shape(node) == _runtime_shape(getattr(cls, node.name)), (
                f"{top.name}.{node.name}"
            )
            checked += 1
    assert checked > 40


def test_constructor_signatures_match_runtime():
    """``__new__`` of the classes with keyword constructors."""
    for name in ("OnyshkoWinter", "HuLinAbelAllaire"):
        node = next(
            n for n in _stub_tree().body if isinstance(n, ast.ClassDef) and n.name == name
        )
        new = next(n for n in node.body if isinstance(n, ast.FunctionDef) and n.name == "__new__")
        assert _stub_shape(new) == _runtime_shape(getattr(_core, name)), name


def test_package_reexports_everything_public():
    runtime = {n for n in dir(_core) if _public(n)}
    # Everything public in _core, plus the pure-Python helpers of __init__.py.
    assert set(gaitdyn.__all__) == runtime | {"sweep_scenario"}


def test_package_docstring_example_runs():
    import doctest

    result = doctest.testmod(gaitdyn, raise_on_error=False)
    assert result.attempted > 0 and result.failed == 0
