"""Types: mypy is clean on the cores, and every public function of the cores is annotated.

The configuration is the root pyproject.toml's `[tool.mypy]`: `files` lists each package's
src dir (the cores are its modules but `ros_*.py`), and the overrides with
``ignore_errors = true`` list the modules not annotated yet, which both checks skip.
Public: a function or method whose name does not start with ``_`` (a dunder method that
takes arguments too), in a module whose name does not start with ``_``. Fully annotated:
every parameter (but a method's ``self``/``cls``) and the return.
"""

import ast
import subprocess
import sys
import textwrap
import tomllib
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[4]
CONFIG = tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))["tool"]["mypy"]


def exempt_modules():
    """The modules of the overrides with ``ignore_errors = true`` (not annotated yet)."""
    out = set()
    for override in CONFIG.get("overrides", []):
        if override.get("ignore_errors"):
            names = override["module"]
            out.update([names] if isinstance(names, str) else names)
    return out


def core_files():
    """(dotted module name, path) of every core module of the configured packages."""
    for src in CONFIG["files"]:
        top = ROOT / src
        for path in sorted(top.rglob("*.py")):
            if path.name.startswith("ros_"):
                continue
            parts = list(path.relative_to(top).with_suffix("").parts)
            if parts[-1] == "__init__":
                parts.pop()
            yield ".".join(parts), path


def unannotated(tree):
    """(line, qualified name, what is missing) of each public function of the module `tree`
    lacking an annotation; functions nested in functions are not public."""
    out = []

    def visit(body, prefix, in_class):
        for node in body:
            if isinstance(node, ast.ClassDef):
                visit(node.body, f"{prefix}{node.name}.", True)
            elif isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
                check(node, prefix, in_class)
            elif isinstance(node, (ast.If, ast.Try, ast.With)):
                for block in ("body", "orelse", "finalbody"):
                    visit(getattr(node, block, []), prefix, in_class)
                for handler in getattr(node, "handlers", []):
                    visit(handler.body, prefix, in_class)

    def check(node, prefix, in_class):
        a = node.args
        params = a.posonlyargs + a.args
        static = any(isinstance(d, ast.Name) and d.id == "staticmethod" for d in node.decorator_list)
        if in_class and not static and params:
            params = params[1:]                          # self, cls
        params = params + a.kwonlyargs + [p for p in (a.vararg, a.kwarg) if p is not None]
        name = node.name
        dunder = name.startswith("__") and name.endswith("__")
        if name.startswith("_") and not (dunder and params):
            return
        missing = [p.arg for p in params if p.annotation is None]
        if node.returns is None:
            missing.append("return")
        if missing:
            out.append((node.lineno, prefix + name, ", ".join(missing)))

    visit(tree.body, "", False)
    return out


def test_mypy_is_clean():
    """`mypy` with the configuration of pyproject.toml (what `make lint` runs) finds nothing."""
    proc = subprocess.run([sys.executable, "-m", "mypy"], cwd=ROOT, capture_output=True,
                          text=True, timeout=300)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    assert proc.stdout.startswith("Success: no issues found"), proc.stdout


def test_every_public_function_of_the_cores_is_annotated():
    exempt = exempt_modules()
    missing, checked = [], 0
    for module, path in core_files():
        if module in exempt or module.rsplit(".", 1)[-1].startswith("_"):
            continue
        checked += 1
        tree = ast.parse(path.read_text(encoding="utf-8"), str(path))
        for line, name, what in unannotated(tree):
            missing.append(f"{path.relative_to(ROOT)}:{line}: {name}: no annotation for {what}")
    assert checked > 0, CONFIG["files"]
    assert missing == [], "\n".join(missing)


def test_the_exempt_modules_exist():
    """A module named in an exemption list is a module of the cores (no stale names)."""
    cores = {module for module, _ in core_files()}
    stale = sorted(exempt_modules() - cores)
    assert stale == [], stale


@pytest.mark.parametrize("source, want", [
    ("def f(x): pass", [(1, "f", "x, return")]),
    ("def f(x: int) -> None: pass", []),
    ("def f(*a, **k) -> None: pass", [(1, "f", "a, k")]),
    ("def _f(x): pass", []),
    ("def f() -> int:\n    def g(y): pass\n    return 1", []),
    ("class C:\n    def m(self, y) -> None: pass", [(2, "C.m", "y")]),
    ("class C:\n    @classmethod\n    def m(cls) -> 'C': pass", []),
    ("class C:\n    @staticmethod\n    def m(y) -> None: pass", [(3, "C.m", "y")]),
    ("class C:\n    def __init__(self, y) -> None: pass", [(2, "C.__init__", "y")]),
    ("class C:\n    def __repr__(self): pass", []),
    ("class _C:\n    def m(self): pass", [(2, "_C.m", "return")]),
    ("if True:\n    def f(): pass", [(2, "f", "return")]),
])
def test_the_annotation_check_itself(source, want):
    got = unannotated(ast.parse(textwrap.dedent(source)))
    assert got == want, got
