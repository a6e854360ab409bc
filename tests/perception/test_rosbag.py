"""ROS bags through perception.rosbag: bags written with rosbags' own writers
(perception.rosbag_write) from a real CARMEN log excerpt and from a simulated
run read back as the records they were written from, in ROS 1 and both ROS 2
storages, with odometry on a topic or from tf, with the laser off the centre
or upside down; bad bags give one-line errors."""
import math
from pathlib import Path

import numpy as np
import pytest
from rosbags.highlevel import AnyReader
from rosbags.rosbag1 import Writer
from rosbags.typesys import Stores, get_types_from_msg, get_typestore

from perception.carmen import LaserRecord, read_laser
from perception.lpm import Pose, make_scan
from perception.rosbag import (
    BagError,
    Mount,
    _series,
    choose_topics,
    decimal_degrees,
    decimal_ranges,
    is_bag,
    main,
    read_bag,
)
from perception.rosbag_write import TF_MSG, transform_message, write_bag
from sim.robot import Robot
from sim.worlds import load

DATA = Path(__file__).resolve().parent.parent / "data"


@pytest.fixture(scope="module")
def carmen_records():
    return read_laser(DATA / "intel-head.log.gz")


@pytest.fixture(scope="module")
def sim_records():
    """A simulated drive in the T-maze: 360-degree scans (inf = no return) and drifting odometry."""
    robot = Robot(load("tmaze"), seed=3)
    out = []
    for k in range(40):
        scan = robot.step(0.6, 0.3 if 15 <= k < 22 else 0.0)
        o = robot.odom
        out.append(LaserRecord(make_scan(scan.ranges, scan.angles, scan.max_range),
                               Pose(o.x, o.y, o.theta), Pose(o.x, o.y, o.theta), scan.stamp))
    return out


def assert_same_scans(source, got, odom_too=True):
    assert len(got) == len(source)
    decimal = all(np.array_equal(np.round(r.scan.ranges, 2), r.scan.ranges, equal_nan=True) for r in source)
    for a, b in zip(source, got):
        # LaserScan ranges are float32; read back as their shortest decimal:
        # the very values of a log written in centimetres, else the same float32
        if decimal:
            assert np.array_equal(b.scan.ranges, a.scan.ranges)
        assert np.array_equal(b.scan.ranges.astype(np.float32), a.scan.ranges.astype(np.float32))
        np.testing.assert_allclose(b.scan.angles, a.scan.angles, atol=1e-12)   # whole-degree beams
        assert b.scan.max_range == np.float32(a.scan.max_range)
        np.testing.assert_allclose(b.pose, a.pose, atol=1e-9)
        if odom_too:
            np.testing.assert_allclose(b.odom, a.odom, atol=1e-9)
        assert b.timestamp == pytest.approx(a.timestamp, abs=1e-6)


@pytest.mark.parametrize("name, storage, odom_topic", [
    ("run.bag", "sqlite3", "/odom"),          # ROS 1
    ("run_db3", "sqlite3", "/odom"),          # ROS 2 sqlite3
    ("run_mcap", "mcap", None),               # ROS 2 mcap, odometry as tf odom -> base_link
])
def test_carmen_excerpt_reads_back_from_every_bag_kind(tmp_path, carmen_records, name, storage, odom_topic):
    bag = write_bag(carmen_records, tmp_path / name, storage=storage, odom_topic=odom_topic)
    got, choice = read_bag(bag)
    assert_same_scans(carmen_records, got)
    assert choice.scan_topic == "/scan" and choice.mount == Mount()
    assert choice.odom_source == ("/odom" if odom_topic else "tf odom->base_link")


def test_bare_ros2_storage_files_are_read(tmp_path, carmen_records):
    for storage, suffix in (("sqlite3", ".db3"), ("mcap", ".mcap")):
        folder = write_bag(carmen_records[:5], tmp_path / storage, storage=storage)
        inner = folder / f"{storage}{suffix}"
        assert inner.exists() and is_bag(inner) and is_bag(folder)
        got, _ = read_bag(inner)
        assert_same_scans(carmen_records[:5], got)


@pytest.mark.parametrize("mount", [Mount(0.25, -0.1, math.radians(30)),
                                   Mount(0.2, 0.05, math.radians(-10), upside_down=True),
                                   Mount(0.0, 0.0, math.pi, upside_down=True)])
def test_simulated_run_with_an_off_centre_or_upside_down_laser(tmp_path, sim_records, mount):
    """The bag holds the base's odometry and the laser's own scans; the reader
    puts the laser back where it was: the records it was written from."""
    bag = write_bag(sim_records, tmp_path / "sim.bag", mount=mount)
    got, choice = read_bag(bag)
    assert choice.laser_frame == "base_laser" and choice.mount.upside_down == mount.upside_down
    assert choice.mount.x == pytest.approx(mount.x) and choice.mount.y == pytest.approx(mount.y)
    assert math.cos(choice.mount.yaw - mount.yaw) == pytest.approx(1.0)
    assert_same_scans(sim_records, got, odom_too=False)        # odom is the base's, not the laser's
    for rec in got:
        assert math.dist(rec.odom[:2], rec.pose[:2]) == pytest.approx(math.hypot(mount.x, mount.y))


def test_an_upside_down_laser_read_as_upright_would_be_mirrored(tmp_path, sim_records):
    """The flip matters: an upside-down laser's scan taken as upright is the
    mirror image of what was seen, far from it in the T-maze."""
    bag = write_bag(sim_records[-3:], tmp_path / "flip.bag", mount=Mount(upside_down=True))
    right, _ = read_bag(bag)
    wrong, _ = read_bag(bag, laser_mount=Mount())          # told, wrongly, that it is upright
    src = sim_records[-1].scan
    assert np.array_equal(right[-1].scan.ranges.astype(np.float32), src.ranges.astype(np.float32))
    ok = np.isfinite(src.ranges) & np.isfinite(wrong[-1].scan.ranges)
    assert np.median(np.abs(wrong[-1].scan.ranges[ok] - src.ranges[ok])) > 0.2


def test_topics_default_from_the_bag_and_flags_choose():
    topics = {"/front/scan": "sensor_msgs/msg/LaserScan", "/odom": "nav_msgs/msg/Odometry",
              "/tf": "tf2_msgs/msg/TFMessage"}
    assert choose_topics(topics, "b") == ("/front/scan", "/odom")
    assert choose_topics(topics, "b", odom_topic="tf") == ("/front/scan", "tf")
    two = dict(topics, **{"/rear/scan": "sensor_msgs/msg/LaserScan"})
    with pytest.raises(BagError, match="2 LaserScan topics.*--scan-topic"):
        choose_topics(two, "b")
    assert choose_topics(two, "b", scan_topic="/rear/scan")[0] == "/rear/scan"
    assert choose_topics(dict(two, **{"/scan": "sensor_msgs/msg/LaserScan"}), "b")[0] == "/scan"
    with pytest.raises(BagError, match="--odom-topic /wheel"):
        choose_topics(topics, "b", odom_topic="/wheel")
    with pytest.raises(BagError, match="no nav_msgs/Odometry topic and no tf"):
        choose_topics({"/scan": "sensor_msgs/msg/LaserScan"}, "b")
    with pytest.raises(BagError, match="no sensor_msgs/LaserScan topic"):
        choose_topics({"/odom": "nav_msgs/msg/Odometry"}, "b")


def test_a_second_odometry_topic_is_chosen_by_flag(tmp_path, carmen_records):
    bag = write_bag(carmen_records[:4], tmp_path / "w.bag", scan_topic="/base_scan", odom_topic="/wheel_odom")
    got, choice = read_bag(bag)
    assert choice.scan_topic == "/base_scan" and choice.odom_source == "/wheel_odom"
    with pytest.raises(BagError, match="--odom-topic /odom: no Odometry topic"):
        read_bag(bag, odom_topic="/odom")


def _tilted_bag(tmp_path, records):
    """A bag whose laser leans 30 degrees forward (a pitch about y)."""
    bag = write_bag(records, tmp_path / "level.bag", laser_frame="base_link")   # no tf_static
    store = get_typestore(Stores.ROS1_NOETIC)
    store.register(get_types_from_msg(TF_MSG, "tf2_msgs/msg/TFMessage"))
    out = tmp_path / "tilted.bag"
    half = math.radians(15)
    with AnyReader([bag]) as reader, Writer(out) as writer:
        conns = {c.topic: writer.add_connection(c.topic, c.msgtype, typestore=store) for c in reader.connections}
        static = writer.add_connection("/tf_static", "tf2_msgs/msg/TFMessage", typestore=store)
        tr = transform_message(store.types, True, records[0].timestamp, "base_link", "tilted_laser", (0.1, 0, 0.3),
                        (0.0, math.sin(half), 0.0, math.cos(half)))
        writer.write(static, 1, store.serialize_ros1(store.types["tf2_msgs/msg/TFMessage"](transforms=[tr]),
                                                     "tf2_msgs/msg/TFMessage"))
        for conn, t, raw in reader.messages():
            msg = reader.deserialize(raw, conn.msgtype)
            if conn.topic == "/scan":
                msg.header.frame_id = "tilted_laser"
            writer.write(conns[conn.topic], t, store.serialize_ros1(msg, conn.msgtype))
    return out


def test_a_tilted_or_unlinked_laser_is_refused_in_one_line(tmp_path, carmen_records, capsys):
    with pytest.raises(BagError, match=r"tilted\.bag: laser frame 'tilted_laser' is tilted 30 degrees"):
        read_bag(_tilted_bag(tmp_path, carmen_records[:3]))
    bag = write_bag(carmen_records[:3], tmp_path / "nolink.bag", laser_frame="laser", static_tf=False)
    with pytest.raises(BagError, match="nolink.bag: laser frame 'laser' is not linked to 'base_link'.*--laser-mount"):
        read_bag(bag)
    got, _ = read_bag(bag, laser_mount=Mount())     # stated by hand
    assert len(got) == 3
    assert main([str(tmp_path / "tilted.bag")]) == 2
    err = capsys.readouterr().err
    assert err.startswith("input error: ") and err.count("\n") == 1


def test_not_a_bag_and_missing_bag(tmp_path, capsys):
    junk = tmp_path / "junk.bag"
    junk.write_bytes(b"not a bag at all")
    with pytest.raises(BagError, match="junk.bag: not a readable ROS bag"):
        read_bag(junk)
    with pytest.raises(BagError, match="nope.db3: no such bag"):
        read_bag(tmp_path / "nope.db3")
    assert main([str(junk)]) == 2
    assert capsys.readouterr().err.count("\n") == 1


def test_float32_ranges_read_back_as_their_shortest_decimal():
    """2.35 m stored as float32 is 2.3499999 m; the reader gives 2.35 back (a log in
    centimetres has many beam ends exactly on LPM cell boundaries)."""
    src = np.array([2.35, 81.83, 0.05, 12.345678, np.inf, 1 / 3])
    got = decimal_ranges(src.astype(np.float32))
    assert np.array_equal(got[:5], src[:5])
    assert np.float32(got[5]) == np.float32(1 / 3) and got[5] != 1 / 3     # no short decimal: the float32
    assert decimal_degrees(np.float32(math.pi / 180)) == math.radians(1.0)
    assert decimal_degrees(np.float32(math.radians(0.25))) == math.radians(0.25)
    assert decimal_degrees(np.float32(-math.pi / 2)) == math.radians(-90)


def test_the_bag_keeps_the_logs_order_when_stamps_run_backwards(tmp_path, carmen_records):
    """Real logs have stamps out of order now and then (Intel: 8 times); the
    bag's receive time runs forward, and the reader keeps its order."""
    swapped = list(carmen_records[:6])
    swapped[2], swapped[3] = swapped[3], swapped[2]
    got, _ = read_bag(write_bag(swapped, tmp_path / "order.bag"))
    assert [r.timestamp for r in got] == pytest.approx([r.timestamp for r in swapped])
    np.testing.assert_allclose([r.pose for r in got], [r.pose for r in swapped], atol=1e-9)


def test_scans_outside_the_odometry_span_are_left_out(tmp_path, carmen_records):
    """Odometry interpolated to each scan's stamp; a scan before the first pose has none."""
    shifted = [r._replace(timestamp=r.timestamp + 0.5) for r in carmen_records[:6]]
    bag = write_bag(shifted, tmp_path / "s.bag")
    got, choice = read_bag(bag)
    assert len(got) == 6 and choice.scans_outside_odometry == 0
    a, b = carmen_records[0], carmen_records[1]
    mid = Pose((a.pose.x + b.pose.x) / 2, (a.pose.y + b.pose.y) / 2, 0)
    series = _series([(r.timestamp, *r.pose) for r in carmen_records[:2]])
    half = series.at((a.timestamp + b.timestamp) / 2)
    assert half.x == pytest.approx(mid.x) and half.y == pytest.approx(mid.y)
    assert series.at(a.timestamp - 1) is None and series.at(b.timestamp + 1) is None
