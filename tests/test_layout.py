"""The layout of the README holds: every module imports on its own, imports
only what its place in the data flow allows, at module level, no import
cycle exists among the project's modules, and bridge/'s modules and
functions stay small."""
from __future__ import annotations

import ast
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
TOP = ("sim", "perception", "bridge")
#: bridge's subpackages, low to high: a subpackage imports only those before it
#: (and itself). The README's layout table says the same.
BRIDGE_ORDER = ("facts", "abduce", "export", "report", "synthetic", "merge", "agents", "sweep", "replay", "cli")
#: Top-level packages a package may import (besides itself).
TOP_ALLOWED = {"perception": set(), "sim": {"perception"}, "bridge": {"sim", "perception"}}
#: Packages whose modules import only at module level.
NESTED_CHECKED = ("bridge", "perception", "sim")
#: Packages held to the size rule (modules and functions at most this many lines).
SIZE_CHECKED = ("bridge",)
MAX_MODULE_LINES = 400
MAX_FUNCTION_LINES = 60


def _module_name(path: Path) -> str:
    parts = list(path.relative_to(ROOT).with_suffix("").parts)
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


MODULES = {_module_name(p): p for top in TOP for p in sorted((ROOT / top).rglob("*.py"))}


def _imports(path: Path, name: str) -> tuple[set[str], list[tuple[int, str]]]:
    """Project modules imported at module level, and (line, module) of imports
    made inside a function or class."""
    tree = ast.parse(path.read_text(encoding="utf-8"))
    package = name if path.name == "__init__.py" else name.rpartition(".")[0]
    top_level: set[str] = set()
    nested: list[tuple[int, str]] = []
    outer = {id(n) for n in tree.body}

    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            targets = [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                base = ".".join(package.split(".")[: len(package.split(".")) - node.level + 1] + ([base] if base else []))
            targets = [f"{base}.{a.name}" if f"{base}.{a.name}" in MODULES else base for a in node.names]
        else:
            continue
        targets = [t for t in targets if t.split(".")[0] in TOP]
        if id(node) in outer:
            top_level.update(targets)
        else:
            nested.extend((node.lineno, t) for t in targets)
    return top_level, nested


GRAPH = {name: _imports(path, name) for name, path in MODULES.items()}


def _rank(module: str) -> int | None:
    parts = module.split(".")
    if parts[0] != "bridge" or len(parts) < 2 or parts[1] not in BRIDGE_ORDER:
        return None
    return BRIDGE_ORDER.index(parts[1])


def test_every_bridge_module_sits_in_a_subpackage_of_the_layout() -> None:
    loose = [m for m in MODULES if m.startswith("bridge.") and m.count(".") >= 1
             and m.split(".")[1] not in BRIDGE_ORDER and m != "bridge.__main__"]
    assert loose == []


def test_no_import_inside_a_function() -> None:
    nested = [(m, line, t) for m, (_, inner) in GRAPH.items() for line, t in inner
              if m.split(".")[0] in NESTED_CHECKED]
    assert nested == []


def _imports_inside_functions(path: Path) -> list[int]:
    """Lines of every import (of any module) made inside a function or class."""
    tree = ast.parse(path.read_text(encoding="utf-8"))
    scopes = [n for n in ast.walk(tree) if isinstance(n, (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef))]
    return sorted({sub.lineno for scope in scopes for sub in ast.walk(scope)
                   if isinstance(sub, (ast.Import, ast.ImportFrom))})


def test_tests_and_benchmarks_import_at_module_level() -> None:
    """The tests and benchmarks follow the same rule: every import at the top, where
    a reader sees what a file depends on."""
    files = sorted(p for top in ("tests", "benchmarks") for p in (ROOT / top).rglob("*.py"))
    nested = [(str(p.relative_to(ROOT)), lines) for p in files if (lines := _imports_inside_functions(p))]
    assert nested == []


def test_top_level_packages_import_only_downstream() -> None:
    bad = [(m, t) for m, (imports, _) in GRAPH.items() for t in imports
           if t.split(".")[0] != m.split(".")[0] and t.split(".")[0] not in TOP_ALLOWED[m.split(".")[0]]]
    assert bad == []


def test_bridge_subpackages_import_only_lower_ones() -> None:
    bad = []
    for m, (imports, _) in GRAPH.items():
        mine = _rank(m)
        if mine is None:
            continue
        bad += [(m, t) for t in imports if (_rank(t) or 0) > mine]
    assert bad == []


def _cycle() -> list[str] | None:
    """One import cycle among the project's modules, or None."""
    state: dict[str, int] = {}
    stack: list[str] = []

    def visit(m: str) -> list[str] | None:
        state[m] = 1
        stack.append(m)
        for t in sorted(GRAPH.get(m, (set(), []))[0]):
            t = t if t in GRAPH else t.rpartition(".")[0]
            if t not in GRAPH or t == m:
                continue
            if state.get(t) == 1:
                return stack[stack.index(t):] + [t]
            if t not in state:
                found = visit(t)
                if found:
                    return found
        stack.pop()
        state[m] = 2
        return None

    for m in sorted(GRAPH):
        if m not in state:
            found = visit(m)
            if found:
                return found
    return None


def test_no_import_cycle() -> None:
    assert _cycle() is None


_IMPORT_EACH = """
import importlib, sys, traceback
failed = []
for name in sys.argv[1:]:
    for loaded in [k for k in sys.modules if k.split(".")[0] in ("sim", "perception", "bridge")]:
        del sys.modules[loaded]
    try:
        importlib.import_module(name)
    except Exception:
        failed.append(name + ": " + traceback.format_exc().strip().splitlines()[-1])
print("\\n".join(failed))
"""


def test_every_module_imports_on_its_own() -> None:
    """Each module imported into an interpreter holding no other project module
    (one subprocess, so that the test session's own modules stay as they are)."""
    names = sorted(m for m in MODULES if not m.endswith("__main__"))
    done = subprocess.run([sys.executable, "-c", _IMPORT_EACH, *names], cwd=ROOT,
                          capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    assert done.stdout.strip() == ""


def _sized(top: str) -> list[tuple[str, Path]]:
    return [(m, p) for m, p in MODULES.items() if m.split(".")[0] == top]


def test_no_long_module() -> None:
    long = [f"{p.relative_to(ROOT)}: {n} lines" for top in SIZE_CHECKED for _, p in _sized(top)
            if (n := len(p.read_text(encoding="utf-8").splitlines())) > MAX_MODULE_LINES]
    assert long == [], f"modules over {MAX_MODULE_LINES} lines: " + "; ".join(long)


def test_no_long_function() -> None:
    long = []
    for top in SIZE_CHECKED:
        for _, p in _sized(top):
            for node in ast.walk(ast.parse(p.read_text(encoding="utf-8"))):
                if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
                    n = node.end_lineno - node.lineno + 1
                    if n > MAX_FUNCTION_LINES:
                        long.append(f"{p.relative_to(ROOT)}:{node.lineno} {node.name}: {n} lines")
    assert long == [], f"functions over {MAX_FUNCTION_LINES} lines: " + "; ".join(long)
