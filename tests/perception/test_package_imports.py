"""The top-level import rule for perception/ and sim/ (README layout table): perception never
imports sim or bridge, sim never imports bridge. Read from every import statement of every
module, those inside functions included, so a hidden import cannot slip past."""
from __future__ import annotations

import ast
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
#: package -> the top-level packages of the project it must not import
FORBIDDEN = {"perception": {"sim", "bridge"}, "sim": {"bridge"}}


def imported_packages(path: Path) -> set[str]:
    """Top-level names of the modules one file imports (relative imports stay in the package)."""
    found = set()
    for node in ast.walk(ast.parse(path.read_text(), str(path))):
        if isinstance(node, ast.Import):
            found |= {alias.name.split(".")[0] for alias in node.names}
        elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
            found.add(node.module.split(".")[0])
    return found


@pytest.mark.parametrize("package", sorted(FORBIDDEN))
def test_package_imports_only_what_the_layout_allows(package):
    files = sorted((ROOT / package).glob("*.py"))
    assert files
    wrong = {f.name: sorted(imported_packages(f) & FORBIDDEN[package]) for f in files}
    assert {name: bad for name, bad in wrong.items() if bad} == {}


def test_the_check_sees_a_forbidden_import(tmp_path):
    module = tmp_path / "m.py"
    module.write_text("def f():\n    from sim.geometry import Pose\n    import bridge.cli\n")
    assert imported_packages(module) >= {"sim", "bridge"}
