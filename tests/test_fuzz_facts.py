"""Fuzzing the fact-file reader through ``python -m bridge solve``: example fact
files with numbers changed (to huge, negative, wrapped values), facts dropped
or repeated, rules, scripts, intervals, syntax errors and bytes that are not
UTF-8 put in. Every file ends in exit 0 (a map), 1 (no map explains the
facts) or 2 with an error whose first line names the file (and its line,
for a file clingo cannot read as facts); never a traceback or a hang."""
import re
from pathlib import Path

from fuzzing import assert_one_line_error, fuzz_settings, limits
from hypothesis import event, given
from hypothesis import strategies as st

from bridge.cli.main import main

EXAMPLES = 40
ASP_EXAMPLES = Path(__file__).resolve().parent.parent / "asp" / "examples"
SOURCES = {name: (ASP_EXAMPLES / name).read_text() for name in
           ("tmaze.lp", "around_block.lp", "inconsistent.lp", "views_four_turns.lp")}
NUMBER = re.compile(r"(?<![A-Za-z_\d])\d+")
ODD_NUMBERS = ["-1", "0", "360", "99999999999", "4000000000", "2147483647", "100001", "10000001",
               "45000000", "7"]
ODD_LINES = ["p(X) :- q(X).", "q(1..100000000).", "#script (python)\nimport os\n#end.",
             '#include "tmaze.lp".', "dstate(0,0,midline)", "$$", "dstate(0,(1;2),midline).",
             'travel_length(0,"far").', "dstate(0,0,2*3).", "{ dstate(9,0,midline) }.",
             "#const appearance = 2. [override]", "#const head_tol = 99999999999.",
             "#show dstate/3.", "%* an unclosed block comment", '"a string statement".']


@st.composite
def fact_file(draw) -> bytes:
    """An example fact file, changed in one to three ways (or random bytes)."""
    if draw(st.integers(0, 14)) == 0:
        return draw(st.binary(max_size=80))
    lines = SOURCES[draw(st.sampled_from(sorted(SOURCES)))].splitlines()
    for _ in range(draw(st.integers(0, 3))):
        kind = draw(st.sampled_from(["number", "number", "drop", "repeat", "insert", "bytes"]))
        i = draw(st.integers(0, len(lines) - 1))
        if kind == "number":
            hits = list(NUMBER.finditer(lines[i]))
            if hits:
                m = hits[draw(st.integers(0, len(hits) - 1))]
                lines[i] = lines[i][:m.start()] + draw(st.sampled_from(ODD_NUMBERS)) + lines[i][m.end():]
        elif kind == "drop":
            del lines[i]
        elif kind == "repeat":
            lines.insert(i, lines[i])
        elif kind == "insert":
            lines.insert(i, draw(st.sampled_from(ODD_LINES)))
        else:
            lines[i] += "\udcff"
        if not lines:
            lines = ["% empty"]
        event(f"change: {kind}")
    return "\n".join(lines).encode("utf-8", "surrogateescape") + b"\n"


@fuzz_settings(EXAMPLES)
@given(fact_file())
def test_every_fact_file_solves_or_fails_with_an_error_naming_it(tmp_path, capsys, data):
    path = tmp_path / "facts.lp"
    path.write_bytes(data)
    with limits(seconds=20.0):
        code = main(["solve", str(path)])
    out, err = capsys.readouterr()
    assert code in (0, 1, 2) and "Traceback" not in out + err
    event(f"exit {code}")
    if code == 0:
        assert out.startswith("preferred map: ")
    elif code == 1:
        assert out.startswith("no map explains the observations") and not err
    else:
        first = err.strip().splitlines()[0]
        assert first.startswith(f"input error: {path}")
        if len(err.strip().splitlines()) == 1 and "input errors in the facts" not in first:
            assert_one_line_error(err, str(path), line="no dstate/3" not in first)
