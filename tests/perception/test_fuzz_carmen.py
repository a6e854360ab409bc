"""Fuzzing the CARMEN log reader: every log, plain or gzip (whole or cut short,
under any suffix), with well-formed, mutated and garbage lines, ends in
records that are valid (finite poses, non-negative ranges, one angle per
range) or in one CarmenFormatError line naming the file and line; the run
map built from the records stays within its cell bound whatever the poses."""
import gzip
import math

import numpy as np
from fuzzing import assert_one_line_error, fuzz_settings, limits
from hypothesis import event, given
from hypothesis import strategies as st

from perception.carmen import CarmenFormatError, LaserRecord, read_carmen
from perception.runmap import MAX_SIDE_CELLS, build_run_map

EXAMPLES = 200

BAD_NUMBERS = ["nan", "-nan", "inf", "-inf", "1e400", "-1", "-0.5", "1e300", "-1e12", "9e6", "x", "0x1"]
TAILS = [[], ["12.5"], ["12.5", "host", "12.6"]]


def numbers(rng: np.random.Generator, low: float, high: float, count: int) -> list[str]:
    return [f"{v:.4f}" for v in rng.uniform(low, high, count)]


@st.composite
def mutated(draw, tokens: list[str]) -> str:
    """``tokens`` joined, most often as they are, else with one token replaced by
    a bad number, deleted or doubled (a count that no longer matches)."""
    kind = draw(st.sampled_from(["none", "none", "none", "replace", "replace", "delete", "insert"]))
    i = draw(st.integers(1, len(tokens) - 1))
    if kind == "replace":
        tokens[i] = draw(st.sampled_from(BAD_NUMBERS))
    elif kind == "delete":
        del tokens[i]
    elif kind == "insert":
        tokens.insert(i, tokens[i])
    return " ".join(tokens)


@st.composite
def flaser_line(draw) -> str:
    n = draw(st.sampled_from([1, 5, 180, 181, 360]))
    rng = np.random.default_rng(draw(st.integers(0, 2**16)))
    tokens = (["FLASER", str(n)] + numbers(rng, 0.05, 85.0, n) + numbers(rng, -20.0, 20.0, 6)
              + draw(st.sampled_from(TAILS)))
    return draw(mutated(tokens))


@st.composite
def robotlaser_line(draw) -> str:
    n = draw(st.sampled_from([1, 3, 90]))
    rng = np.random.default_rng(draw(st.integers(0, 2**16)))
    tokens = (["ROBOTLASER1", "0", "-1.57", "3.14", f"{3.14 / n:.4f}", "50", "0.1", "0", str(n)]
              + numbers(rng, 0.05, 60.0, n) + ["2", "0.5", "0.5"] + numbers(rng, -20.0, 20.0, 6)
              + ["0"] * 5 + draw(st.sampled_from(TAILS)))
    return draw(mutated(tokens))


@st.composite
def odom_line(draw) -> str:
    rng = np.random.default_rng(draw(st.integers(0, 2**16)))
    return draw(mutated(["ODOM"] + numbers(rng, -20.0, 20.0, 6) + ["12.5", "host", "12.6"]))


garbage_line = st.text(st.characters(codec="utf-8", exclude_categories=("Cs",)), max_size=40)
line = st.one_of(flaser_line(), flaser_line(), robotlaser_line(), odom_line(), garbage_line,
                 st.just("# comment"), st.just("PARAM robot_x 1"))


@st.composite
def log_file(draw) -> tuple[bytes, str]:
    text = "\n".join(draw(st.lists(line, max_size=12))) + draw(st.sampled_from(["\n", ""]))
    data = text.encode("utf-8")
    if draw(st.booleans()):
        data = gzip.compress(data, mtime=0)
        if draw(st.booleans()):
            data = data[: draw(st.integers(0, len(data)))]
    return data, draw(st.sampled_from(["run.log", "run.log.gz", "run.clf", "run"]))


def check_records(records) -> None:
    for r in records:
        assert all(math.isfinite(v) for v in (*r.pose, *(r.odom if isinstance(r, LaserRecord) else ())))
        if isinstance(r, LaserRecord):
            ranges = r.scan.ranges
            assert ranges.shape == r.scan.angles.shape and ranges.size > 0
            assert not np.isnan(ranges).any() and (ranges >= 0).all()
            assert r.scan.max_range > 0 and np.isfinite(r.scan.angles).all()


@fuzz_settings(EXAMPLES)
@given(log_file())
def test_every_log_reads_to_valid_records_or_one_line_error(tmp_path, log):
    data, name = log
    path = tmp_path / name
    path.write_bytes(data)
    with limits(seconds=10.0):
        try:
            records = list(read_carmen(path))
        except CarmenFormatError as exc:
            assert_one_line_error(str(exc), str(path), line=True)
            event("rejected")
            return
        check_records(records)
        lasers = [r for r in records if isinstance(r, LaserRecord)]
        event(f"read, {'some' if lasers else 'no'} laser records")
        if lasers:
            grid = build_run_map(lasers)
            assert grid.n <= MAX_SIDE_CELLS + 1
