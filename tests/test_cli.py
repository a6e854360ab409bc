"""``python -m bridge solve``: output, exit codes 0 / 1 / 2 (SPEC section 5)."""
from __future__ import annotations

import subprocess
import sys

from bridge.abduce.program import ASP_DIR
from bridge.synthetic.viewgen import aces_exploration


def _solve(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "bridge", "solve", *args],
                          capture_output=True, text=True, timeout=120)


def test_solve_prints_the_preferred_map_and_exits_0() -> None:
    proc = _solve(str(ASP_DIR / "examples" / "tmaze.lp"), "--count")
    assert proc.returncode == 0
    assert "preferred map: 4 places, 2 paths, 3 segments" in proc.stdout
    assert "unique: yes" in proc.stdout
    assert "candidate maps: 1" in proc.stdout


def test_solve_names_the_visit_after_which_no_map_exists_and_exits_1() -> None:
    proc = _solve(str(ASP_DIR / "examples" / "inconsistent.lp"))
    assert proc.returncode == 1
    assert "after visit 2" in proc.stdout


def test_solve_reports_input_errors_with_the_fact_and_exits_2(tmp_path) -> None:
    bad = tmp_path / "bad.lp"
    bad.write_text("dstate(0,0,midline). dstate(0,1,deadend). reverse(0,0,1).\n")
    proc = _solve(str(bad))
    assert proc.returncode == 2
    assert "reverse(0,0,1)" in proc.stderr
    assert "Traceback" not in proc.stderr


def test_solve_rejects_missing_and_unreadable_files(tmp_path) -> None:
    assert _solve(str(tmp_path / "nothing.lp")).returncode == 2
    garbage = tmp_path / "garbage.lp"
    garbage.write_text("dstate(0,0,midline\n")
    proc = _solve(str(garbage))
    assert proc.returncode == 2 and "not a readable fact file" in proc.stderr


def test_solve_count_cap_reports_a_lower_bound() -> None:
    proc = _solve(str(ASP_DIR / "examples" / "aces_route.lp"), "--count", "--count-cap", "5")
    assert proc.returncode == 0
    assert "candidate maps: 5 (cap reached: a lower bound)" in proc.stdout


def test_solve_constants_are_checked() -> None:
    proc = _solve(str(ASP_DIR / "examples" / "tmaze.lp"), "-c", "head_tol=abc")
    assert proc.returncode == 2 and "head_tol" in proc.stderr
    ok = _solve(str(ASP_DIR / "examples" / "aces_route.lp"), "-c", "a7=0")
    assert "preferred map: 5 places" in ok.stdout


def test_solve_runs_the_classic_view_mode_on_view_facts(tmp_path) -> None:
    facts = tmp_path / "views.lp"
    facts.write_text(aces_exploration().prefix(3).to_text())
    proc = _solve(str(facts), "--count", "--count-cap", "1000")
    assert proc.returncode == 0, proc.stderr
    assert "classic view mode" in proc.stdout
    assert "candidate maps: 6" in proc.stdout
