import math
from pathlib import Path

import pytest

from perception.carmen import (
    CarmenFormatError,
    LaserRecord,
    OdomRecord,
    flaser_angles,
    read_carmen,
    read_laser,
)
from perception.lpm import OCCUPIED, LocalPerceptualModel

DATA = Path(__file__).resolve().parent.parent / "data"


def test_flaser_beam_angles_follow_the_readme():
    a180 = flaser_angles(180)
    assert a180[0] == pytest.approx(-math.pi / 2) and a180[90] == pytest.approx(0.0)
    a361 = flaser_angles(361)
    assert a361[0] == pytest.approx(-math.pi / 2) and a361[-1] == pytest.approx(math.pi / 2)


def test_reads_flaser_and_odom_lines(tmp_path):
    log = tmp_path / "t.log"
    ranges = " ".join(["1.5"] * 180)
    log.write_text("# comment\nPARAM x 1\n"
                   f"FLASER 180 {ranges} 1.0 2.0 0.5 1.1 2.1 0.6 12.5 host 12.6\n"
                   "ODOM 3.0 4.0 0.1 0 0 0 13.0 host 13.0\n")
    recs = list(read_carmen(log))
    assert isinstance(recs[0], LaserRecord) and isinstance(recs[1], OdomRecord)
    assert recs[0].pose == (1.0, 2.0, 0.5) and recs[0].odom == (1.1, 2.1, 0.6)
    assert recs[0].scan.ranges.shape == (180,) and recs[0].timestamp == 12.5
    assert recs[1].pose == (3.0, 4.0, 0.1)


def test_malformed_line_names_file_and_line(tmp_path):
    log = tmp_path / "bad.log"
    log.write_text("FLASER 180 1.0 2.0\n")
    with pytest.raises(CarmenFormatError, match=r"bad.log:1"):
        list(read_carmen(log))


def test_missing_file_is_reported(tmp_path):
    with pytest.raises(FileNotFoundError):
        read_laser(tmp_path / "nope.log")


def test_real_log_head_builds_walls():
    recs = read_laser(DATA / "intel-head.log.gz")
    assert len(recs) == 30
    assert all(r.scan.ranges.size == 180 for r in recs)
    assert recs[0].scan.max_range > 80  # this log marks no return with 81.83 m
    lpm = LocalPerceptualModel(recs[0].pose[:2])
    for r in recs:
        lpm.update(r.scan, r.pose)
    occ = lpm.occupancy()
    assert (occ == OCCUPIED).sum() > 200
    assert (occ == 1).sum() > 10 * (occ == OCCUPIED).sum()  # mostly free space, walls at the ends
