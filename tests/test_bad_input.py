"""Regression tests of issue 14 on the bridge side: integers the encoding
multiplies are bounded, fact files that are not facts are named with their
line, flags and --out are checked before a run, outputs are all or nothing."""
import json
import os
import time

import pytest

from bridge.cli.main import main
from bridge.facts.range_checks import MAX_DSTATE, MAX_TRAVEL_CM, MAX_VISIT
from bridge.report.outputs import OutputFolder

STAR = "dstate({v},0,midline). dstate({v},1,deadend). reverse({v},0,1). reverse({v},1,0).\n"


def corridor(first_cm: int, second_cm: int, extra: str = "") -> str:
    """Dead end A, along the corridor to dead end B and back to A."""
    return (extra + "".join(STAR.format(v=v) for v in range(3))
            + f"travel(0,0,1). travel_length(0,{first_cm}).\n"
            + f"travel(1,0,1). travel_length(1,{second_cm}).\n")


def solve_text(tmp_path, capsys, text: str, name: str = "f.lp") -> tuple[int, str, str]:
    path = tmp_path / name
    path.write_text(text) if isinstance(text, str) else path.write_bytes(text)
    code = main(["solve", str(path)])
    out, err = capsys.readouterr()
    return code, out, err.strip()


def test_a6_product_bound_fits_32_bits():
    # |L-M| * 200 and len_rel * (L + M + |L-M|) = len_rel * 2 max(L, M), len_rel <= 100
    assert 200 * MAX_TRAVEL_CM <= 2**31 - 1 and 100 * 2 * MAX_TRAVEL_CM <= 2**31 - 1
    assert 2 * MAX_VISIT + MAX_DSTATE <= 2**31 - 1


def test_a6_at_the_length_bound_still_decides_right(tmp_path, capsys):
    code, out, _ = solve_text(tmp_path, capsys, corridor(MAX_TRAVEL_CM, MAX_TRAVEL_CM - 1000))
    assert code == 0 and out.startswith("preferred map: 2 places, 1 paths, 1 segments")
    code, out, _ = solve_text(tmp_path, capsys, corridor(MAX_TRAVEL_CM, MAX_TRAVEL_CM // 2))
    assert code == 1 and "no map explains" in out          # a true length clash


def test_lengths_that_would_overflow_a6_are_input_errors(tmp_path, capsys):
    code, _, err = solve_text(tmp_path, capsys, corridor(45_000_000, 45_001_000))
    assert code == 2 and "travel_length(0,45000000): the length 45000000 cm is beyond" in err


def test_travel_length_beyond_32_bits_is_rejected_with_its_line(tmp_path, capsys):
    code, _, err = solve_text(tmp_path, capsys, corridor(1000, 1000) + "travel_length(0,99999999999).\n")
    assert code == 2 and err == (f"input error: {tmp_path / 'f.lp'}:6: the integer 99999999999 is "
                                 "beyond 2147483647, the largest clingo holds")


def test_visit_4000000000_is_quoted_as_written_not_wrapped(tmp_path, capsys):
    code, _, err = solve_text(tmp_path, capsys, "dstate(4000000000,0,midline).\n")
    assert code == 2 and "4000000000" in err and "-294967296" not in err


def test_visit_beyond_the_bound_is_an_input_error(tmp_path, capsys):
    code, _, err = solve_text(tmp_path, capsys, corridor(1000, 1000) + STAR.format(v=2000000000))
    assert code == 2 and "visit 2000000000 is outside 0..100000" in err


def test_fact_file_not_utf8_is_named_with_its_line(tmp_path, capsys):
    code, _, err = solve_text(tmp_path, capsys, b"dstate(0,0,midline).\n% caf\xe9\n")
    assert code == 2 and err == f"input error: {tmp_path / 'f.lp'}:2: not UTF-8 text (byte 26: b'\\xe9')"


def test_clingo_lexer_error_cites_the_file_and_line(tmp_path, capsys):
    code, _, err = solve_text(tmp_path, capsys, "dstate(0,0,midline).\ndstate(1,0,$).\n")
    assert code == 2 and "<block>" not in err
    assert err.startswith(f"input error: {tmp_path / 'f.lp'}:2:12")


def test_a_rule_in_a_fact_file_is_rejected_not_grounded_for_ever(tmp_path, capsys):
    start = time.perf_counter()
    code, _, err = solve_text(tmp_path, capsys, "p(0).\np(X+1) :- p(X).\n")
    assert code == 2 and time.perf_counter() - start < 5
    assert err.startswith(f"input error: {tmp_path / 'f.lp'}:2: a rule with a body")


def test_solve_uses_the_constants_a_fact_file_records(tmp_path, capsys):
    clash = corridor(MAX_TRAVEL_CM, MAX_TRAVEL_CM // 2, extra="#const a6=0. [override]\n")
    code, out, _ = solve_text(tmp_path, capsys, clash)
    assert code == 0, out                                   # A6 off, as recorded
    path = tmp_path / "f.lp"
    assert main(["solve", str(path), "-c", "a6=1"]) == 1    # -c overrides the file


@pytest.mark.parametrize("flags, message", [
    (["--seed", "-1"], "--seed -1: a seed is 0..4294967295"),
    (["--max-travels", "-3"], "--max-travels -3: 0..100000 travels"),
    (["--robots", "0"], "--robots 0: a team has 1..64 robots"),
])
def test_bad_run_flags_are_input_errors_before_the_run(tmp_path, capsys, flags, message):
    assert main(["explore", "--world", "tmaze", "--out", str(tmp_path / "o"), *flags]) == 2
    out, err = capsys.readouterr()
    assert err.strip().startswith(f"input error: {message}") and "exploring" not in out


def test_out_naming_a_file_or_an_unwritable_place_is_checked_before_the_run(tmp_path, capsys):
    afile = tmp_path / "afile"
    afile.write_text("mine")
    for out in (str(afile), "/proc/no/such/folder"):
        assert main(["explore", "--world", "tmaze", "--out", out]) == 2
        stdout, err = capsys.readouterr()
        assert err.startswith(f"input error: --out {out}: ") and "exploring" not in stdout
    assert afile.read_text() == "mine"


def test_exploration_with_no_travel_writes_a_one_visit_map_and_clears_stale_outputs(tmp_path, capsys):
    out = tmp_path / "o"
    out.mkdir()
    for stale in ("lpm_42.png", "run.png"):
        (out / stale).write_bytes(b"older run")
    (out / "notes.txt").write_text("not ours")
    assert main(["explore", "--world", "tmaze", "--out", str(out), "--max-travels", "0"]) == 0
    data = json.loads((out / "map.json").read_text())
    assert data["visits"] == 1 and data["travels"] == 0 and data["num_places"] == 1
    names = set(os.listdir(out))
    assert {"facts.lp", "map.json", "map.png", "counts.png", "world.png", "lpm_0.png"} <= names
    assert not names & {"lpm_42.png", "run.png", ".partial"} and "notes.txt" in names
    assert data["interrupted"] is None and data["constants"]["a6"] == 1


def test_a_failed_write_leaves_the_older_outputs_untouched(tmp_path):
    (tmp_path / "facts.lp").write_text("older\n")
    folder = OutputFolder(str(tmp_path))
    (tmp_path / ".partial" / "facts.lp").write_text("half of a new run\n")
    folder.discard()
    assert (tmp_path / "facts.lp").read_text() == "older\n"
    assert sorted(os.listdir(tmp_path)) == ["facts.lp"]
