"""``python -m perception.rosbag_write LOG OUT``: a CARMEN log as a ROS bag, read
back as the same records (the way docs/own-data.md turns a shared log into a
bag a user's tools can open); the output's folder is made when missing, as
docs/own-data.md's first command needs."""
from __future__ import annotations

from pathlib import Path

import pytest

from perception.carmen import read_laser
from perception.rosbag import read_bag
from perception.rosbag_write import main

LOG = Path(__file__).resolve().parents[1] / "data" / "intel-head.log.gz"


@pytest.mark.parametrize("name, extra", [("head.bag", []), ("head_ros2", ["--odom-topic", "tf"]),
                                         ("head_mcap", ["--storage", "mcap"]),
                                         ("new/folder/head.bag", [])])
def test_a_log_written_as_a_bag_reads_back_as_its_records(tmp_path, name, extra) -> None:
    out = tmp_path / name
    assert main([str(LOG), str(out), *extra]) == 0
    records, _ = read_bag(out)
    source = read_laser(LOG)
    assert len(records) == len(source)
    for got, want in zip(records, source):
        assert got.pose == pytest.approx(want.pose, abs=1e-9)
        assert list(got.scan.ranges) == list(want.scan.ranges)


def test_an_existing_output_or_a_bad_log_is_one_input_error(tmp_path, capsys) -> None:
    out = tmp_path / "exists.bag"
    out.write_text("")
    assert main([str(LOG), str(out)]) == 2
    bad = tmp_path / "bad.log"
    bad.write_text("FLASER 3 1 2\n")
    assert main([str(bad), str(tmp_path / "b.bag")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 2 and "exists already" in err[0] and str(bad) in err[1]
