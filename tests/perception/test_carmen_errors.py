"""Regression tests of issue 14 for CARMEN logs: each bad line is one error
naming the file and line; gzip is told by its bytes; a pose far away cannot
make the run map allocate a grid sized by it."""
import gzip
import math

import pytest

from perception.carmen import CarmenFormatError, read_laser
from perception.runmap import MAX_SIDE_CELLS, MAX_TICKS, build_run_map, tick_spacing


def flaser(ranges, pose="1.0 2.0 0.5 1.0 2.0 0.5", n=None) -> str:
    return f"FLASER {len(ranges) if n is None else n} {' '.join(map(str, ranges))} {pose} 12.5 host 12.6\n"


def error_of(path) -> str:
    with pytest.raises(CarmenFormatError) as info:
        read_laser(path)
    assert "\n" not in str(info.value)
    return str(info.value)


def test_negative_range_is_rejected_with_its_line(tmp_path):
    log = tmp_path / "neg.log"
    log.write_text(flaser([1.5] * 180) + flaser([1.5] * 90 + [-1.0] + [1.5] * 89))
    assert error_of(log) == f"{log}:2: bad FLASER line (range 90 is negative (-1 m))"


def test_flaser_claiming_fewer_beams_than_it_carries_is_rejected(tmp_path):
    log = tmp_path / "count.log"
    log.write_text(flaser([1.5] * 180, n=170))
    msg = error_of(log)
    assert msg.startswith(f"{log}:1: bad FLASER line (the line claims 170 beams but has 19 fields")


def test_flaser_claiming_more_beams_than_it_carries_is_rejected(tmp_path):
    log = tmp_path / "count.log"
    log.write_text(flaser([1.5] * 180, n=181))
    assert error_of(log).startswith(f"{log}:1: bad FLASER line")


def test_gzip_log_without_gz_suffix_is_read_by_its_magic(tmp_path):
    plain = tmp_path / "run.log"
    plain.write_text(flaser([1.5] * 180) * 3)
    packed = tmp_path / "run.clf"
    packed.write_bytes(gzip.compress(plain.read_bytes()))
    assert len(read_laser(packed)) == 3
    assert [r.pose for r in read_laser(packed)] == [r.pose for r in read_laser(plain)]


def test_truncated_gzip_names_the_file(tmp_path):
    data = gzip.compress((flaser([1.5] * 180) * 50).encode())
    log = tmp_path / "cut.log.gz"
    log.write_bytes(data[: len(data) // 2])
    msg = error_of(log)
    assert msg.startswith(f"{log}:") and "gzip stream is truncated or corrupt" in msg


@pytest.mark.parametrize("pose", ["nan 2.0 0.5 1.0 2.0 0.5", "1.0 inf 0.5 1.0 2.0 0.5",
                                  "1.0 2.0 0.5 1.0 2.0 nan"])
def test_non_finite_pose_is_rejected_with_its_line(tmp_path, pose):
    log = tmp_path / "nan.log"
    log.write_text(flaser([1.5] * 180) + flaser([1.5] * 180, pose=pose))
    assert error_of(log).startswith(f"{log}:2: bad FLASER line (pose ")


def test_nan_range_is_rejected(tmp_path):
    log = tmp_path / "nanr.log"
    log.write_text(flaser([1.5] * 10 + ["nan"] + [1.5] * 169))
    assert error_of(log) == f"{log}:1: bad FLASER line (range 10 is not a number)"


def test_pose_beyond_ten_thousand_km_is_rejected(tmp_path):
    log = tmp_path / "far.log"
    log.write_text(flaser([1.5] * 180, pose="1e12 2.0 0.5 1.0 2.0 0.5"))
    assert "lies beyond" in error_of(log)


def test_a_pose_100_km_away_keeps_the_run_map_small(tmp_path):
    log = tmp_path / "far.log"
    log.write_text(flaser([1.5] * 180) * 3 + flaser([1.5] * 180, pose="100000.0 2.0 0.5 100000.0 2.0 0.5"))
    records = read_laser(log)
    grid = build_run_map(records)
    assert grid.n <= MAX_SIDE_CELLS + 1
    assert grid.n * grid.resolution > 100_000          # it still covers every pose
    assert 100_016 / tick_spacing(100_016, 2.0) <= MAX_TICKS


def test_ordinary_run_map_keeps_its_resolution_and_ticks():
    assert tick_spacing(60.0, 2.0) == 2.0
    assert math.isclose(tick_spacing(1000.0, 2.0), 50.0)
