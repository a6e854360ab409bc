"""One definition of every encoding constant (issue 12): the library reads the
``#const`` lines of ``asp/`` (default and ``[LO..HI]`` range), and ``-c``
names or values it does not allow are an input error (exit 2)."""
from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import clingo
import pytest

from bridge.abduce.abducer import IncrementalAbducer, solve
from bridge.abduce.constants import CONSTANTS, DEFAULT_CONSTS, check_consts, read_constants
from bridge.abduce.program import ASP_DIR
from bridge.facts.schema import parse_file

ROOT = Path(__file__).resolve().parent.parent


def _clingo_values(names: list[str]) -> dict[str, int]:
    """The values clingo itself gives the constants when it loads asp/ssh.lp."""
    ctl = clingo.Control(["--warn=none"])
    ctl.load(str(ASP_DIR / "ssh.lp"))
    ctl.add("base", [], " ".join(f'const_value("{n}",{n}).' for n in names))
    ctl.ground([("base", [])])
    return {a.symbol.arguments[0].string: a.symbol.arguments[1].number
            for a in ctl.symbolic_atoms.by_signature("const_value", 2)}


def test_the_library_defaults_are_the_values_clingo_reads() -> None:
    assert _clingo_values(sorted(DEFAULT_CONSTS)) == DEFAULT_CONSTS
    assert {"head_tol", "head_drift", "len_abs", "len_rel", "appearance",
            *(f"a{i}" for i in range(1, 8))} <= set(DEFAULT_CONSTS)


def test_every_constant_declares_its_range_and_its_default_is_in_it() -> None:
    for const in CONSTANTS.values():
        assert const.low is not None, f"{const.file}: #const {const.name} has no [LO..HI]"
        assert const.allows(const.default), const


def test_an_extension_file_with_its_own_constant_is_read(tmp_path: Path) -> None:
    (tmp_path / "ssh.lp").write_text("#const a1 = 1.  #const a2 = 1.  % [0..1] switches\n")
    (tmp_path / "extra.lp").write_text("% #const ignored = 3. in a comment\n"
                                       "#const misread = 2.  % [0..5] an extension\n")
    found = read_constants(tmp_path)
    assert set(found) == {"a1", "a2", "misread"}
    assert (found["misread"].default, found["misread"].low, found["misread"].high) == (2, 0, 5)
    (tmp_path / "twice.lp").write_text("#const a1 = 0.\n")
    with pytest.raises(ValueError, match="also defined"):
        read_constants(tmp_path)


@pytest.mark.parametrize("pair, message", [
    ({"a7": 5}, "a7 must be in 0..1"), ({"appearance": 7}, "appearance must be in 0..3"),
    ({"head_tol": -5}, "head_tol must be in 0..180"), ({"len_rel": 101}, "len_rel must be in 0..100"),
    ({"no_such": 1}, "unknown constant 'no_such'")])
def test_check_consts_names_the_constant_and_its_range(pair: dict[str, int], message: str) -> None:
    with pytest.raises(ValueError, match=message):
        check_consts(pair)
    check_consts({"a7": 0, "head_tol": 180, "appearance": 3})


def _bridge(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "bridge", *args], capture_output=True,
                          text=True, cwd=ROOT, timeout=120)


@pytest.mark.parametrize("command", ["solve", "pathmerge"])
@pytest.mark.parametrize("const, message", [("a7=5", "a7 must be in 0..1"),
                                            ("head_tol=-5", "head_tol must be in 0..180"),
                                            ("hed_tol=20", "unknown constant 'hed_tol'")])
def test_commands_taking_c_reject_bad_constants(command: str, const: str, message: str) -> None:
    proc = _bridge(command, str(ASP_DIR / "examples" / "two_robots.lp"), "-c", const)
    assert proc.returncode == 2
    assert message in proc.stderr and "Traceback" not in proc.stderr
    assert len(proc.stderr.strip().splitlines()) == 1


def test_the_library_rejects_bad_constants_too() -> None:
    obs = parse_file(str(ASP_DIR / "examples" / "tmaze.lp"))
    with pytest.raises(ValueError, match="appearance must be in 0..3"):
        solve(obs, consts={"appearance": 7})
    with pytest.raises(ValueError, match="unknown constant"):
        IncrementalAbducer({"a8": 1})
