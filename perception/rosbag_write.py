"""Write laser records as a ROS bag (rosbags' own writers): the inverse of
:mod:`perception.rosbag`, for tests and for turning a CARMEN log or a
simulated run into a bag.

A ``.bag`` path gives a ROS 1 bag; any other path a ROS 2 bag directory
(storage ``sqlite3`` or ``mcap``). Each record gives one ``LaserScan`` (frame
``laser_frame``) and one base pose at the same stamp, on an ``Odometry`` topic
or (``odom_topic=None``) as a ``tf`` transform odom -> base. The mount (where
the laser sits on the base, possibly upside down) goes to ``/tf_static``, and
the base pose written is the record's laser pose with the mount taken off, so
reading the bag back gives the records again.
"""
from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path
from typing import Sequence

import numpy as np
from rosbags.rosbag1 import Writer as Writer1
from rosbags.rosbag2 import StoragePlugin
from rosbags.rosbag2 import Writer as Writer2
from rosbags.typesys import Stores, get_types_from_msg, get_typestore

from perception.angles import wrap_angle
from perception.carmen import CarmenFormatError, LaserRecord, read_laser
from perception.lpm import Pose
from perception.rosbag import Mount

TF_MSG = "geometry_msgs/TransformStamped[] transforms\n"


def base_pose(laser: Pose, mount: Mount) -> Pose:
    """The base pose that puts the laser at ``laser`` (inverse of rosbag.compose)."""
    th = laser.theta - mount.yaw
    c, s = math.cos(th), math.sin(th)
    return Pose(laser.x - c * mount.x + s * mount.y, laser.y - s * mount.x - c * mount.y,
                laser.theta if mount.yaw == 0 else float(wrap_angle(th)))


def _quaternion(yaw: float, upside_down: bool = False) -> tuple[float, float, float, float]:
    """(x, y, z, w) of a turn by ``yaw`` about z, after a half turn about x when upside down."""
    if not upside_down:
        return 0.0, 0.0, math.sin(yaw / 2), math.cos(yaw / 2)
    return math.cos(yaw / 2), math.sin(yaw / 2), 0.0, 0.0


def _stamp(types, seconds: float):
    ns = int(round(seconds * 1e9))
    return types["builtin_interfaces/msg/Time"](sec=ns // 1_000_000_000, nanosec=ns % 1_000_000_000)


def _header(types, ros1: bool, seconds: float, frame: str, seq: int = 0):
    kw = {"seq": seq} if ros1 else {}
    return types["std_msgs/msg/Header"](stamp=_stamp(types, seconds), frame_id=frame, **kw)


def _laser_scan(types, ros1: bool, rec: LaserRecord, frame: str, mount: Mount, seq: int):
    """The LaserScan a laser mounted as ``mount`` would have published for ``rec``."""
    ranges, angles = np.asarray(rec.scan.ranges, float), np.asarray(rec.scan.angles, float)
    if mount.upside_down:
        ranges, angles = ranges[::-1], -angles[::-1]
    step = float(np.mean(np.diff(angles))) if len(angles) > 1 else 0.0
    if len(angles) > 2 and not np.allclose(np.diff(angles), step, atol=1e-6):
        raise ValueError("LaserScan needs evenly spaced beams")
    return types["sensor_msgs/msg/LaserScan"](
        header=_header(types, ros1, rec.timestamp, frame, seq), angle_min=float(angles[0]),
        angle_max=float(angles[-1]), angle_increment=step, time_increment=0.0, scan_time=0.0,
        range_min=0.0, range_max=float(rec.scan.max_range),
        ranges=ranges.astype(np.float32), intensities=np.zeros(0, dtype=np.float32))


def transform_message(types, ros1: bool, seconds: float, parent: str, child: str,
                      xyz: tuple[float, float, float], quat: tuple[float, float, float, float]):
    v3, q4 = types["geometry_msgs/msg/Vector3"], types["geometry_msgs/msg/Quaternion"]
    return types["geometry_msgs/msg/TransformStamped"](
        header=_header(types, ros1, seconds, parent), child_frame_id=child,
        transform=types["geometry_msgs/msg/Transform"](translation=v3(x=xyz[0], y=xyz[1], z=xyz[2]),
                                                       rotation=q4(x=quat[0], y=quat[1], z=quat[2], w=quat[3])))


def _odometry(types, ros1: bool, seconds: float, pose: Pose, odom_frame: str, base_frame: str, seq: int):
    g = types
    q = _quaternion(pose.theta)
    pose_msg = g["geometry_msgs/msg/PoseWithCovariance"](
        pose=g["geometry_msgs/msg/Pose"](position=g["geometry_msgs/msg/Point"](x=pose.x, y=pose.y, z=0.0),
                                         orientation=g["geometry_msgs/msg/Quaternion"](x=q[0], y=q[1], z=q[2], w=q[3])),
        covariance=np.zeros(36))
    zero = g["geometry_msgs/msg/Vector3"](x=0.0, y=0.0, z=0.0)
    twist = g["geometry_msgs/msg/TwistWithCovariance"](
        twist=g["geometry_msgs/msg/Twist"](linear=zero, angular=zero), covariance=np.zeros(36))
    return g["nav_msgs/msg/Odometry"](header=_header(g, ros1, seconds, odom_frame, seq),
                                      child_frame_id=base_frame, pose=pose_msg, twist=twist)


def _writer(path: Path, storage: str):
    """(writer, typestore, serialize, ros1) for the bag at ``path``."""
    if path.suffix == ".bag":
        store = get_typestore(Stores.ROS1_NOETIC)
        store.register(get_types_from_msg(TF_MSG, "tf2_msgs/msg/TFMessage"))
        return Writer1(path), store, store.serialize_ros1, True
    plugin = {"sqlite3": StoragePlugin.SQLITE3, "mcap": StoragePlugin.MCAP}[storage]
    store = get_typestore(Stores.ROS2_HUMBLE)
    return Writer2(path, version=9, storage_plugin=plugin), store, store.serialize_cdr, False


def write_bag(records: Sequence[LaserRecord], path, *, storage: str = "sqlite3",
              scan_topic: str = "/scan", odom_topic: str | None = "/odom",
              laser_frame: str = "base_laser", base_frame: str = "base_link", odom_frame: str = "odom",
              mount: Mount = Mount(), mount_z: float = 0.3, static_tf: bool = True) -> Path:
    """Write ``records`` to a new bag at ``path`` (see the module docstring); returns the path.
    ``static_tf=False`` leaves the mount out (a bag whose laser frame tf does not link)."""
    path = Path(path)
    writer, store, serialize, ros1 = _writer(path, storage)
    types = store.types
    tf_type = "tf2_msgs/msg/TFMessage"
    with writer:
        scans = writer.add_connection(scan_topic, "sensor_msgs/msg/LaserScan", typestore=store)
        odom = (writer.add_connection(odom_topic, "nav_msgs/msg/Odometry", typestore=store)
                if odom_topic else writer.add_connection("/tf", tf_type, typestore=store))
        first = records[0].timestamp if records else 0.0
        if laser_frame != base_frame and static_tf:
            static = writer.add_connection("/tf_static", tf_type, typestore=store)
            mounted = transform_message(types, ros1, first, base_frame, laser_frame, (mount.x, mount.y, mount_z),
                                 _quaternion(mount.yaw, mount.upside_down))
            writer.write(static, int(round(first * 1e9)), serialize(types[tf_type](transforms=[mounted]), tf_type))
        t_ns = 0
        for seq, rec in enumerate(records):
            # the bag's (receive) time never runs backwards; the header keeps the record's stamp
            t_ns = max(t_ns + 1, int(round(rec.timestamp * 1e9)))
            base = base_pose(rec.pose, mount)
            if odom_topic:
                msg = _odometry(types, ros1, rec.timestamp, base, odom_frame, base_frame, seq)
                writer.write(odom, t_ns, serialize(msg, "nav_msgs/msg/Odometry"))
            else:
                tr = transform_message(types, ros1, rec.timestamp, odom_frame, base_frame, (base.x, base.y, 0.0),
                                _quaternion(base.theta))
                writer.write(odom, t_ns, serialize(types[tf_type](transforms=[tr]), tf_type))
            scan = _laser_scan(types, ros1, rec, laser_frame, mount, seq)
            writer.write(scans, t_ns, serialize(scan, "sensor_msgs/msg/LaserScan"))
    return path


def main(argv: list[str] | None = None) -> int:
    """``python -m perception.rosbag_write LOG OUT [--storage sqlite3|mcap] [--odom-topic T|tf]``:
    a CARMEN log as a ROS bag (``OUT.bag``: ROS 1; any other name: a ROS 2 bag directory)."""
    parser = argparse.ArgumentParser(prog="python -m perception.rosbag_write",
                                     description="Write a CARMEN log's scans and laser poses as a ROS bag "
                                                 "(LaserScan on /scan, Odometry on /odom or tf).")
    parser.add_argument("log", help="a CARMEN log (FLASER / ROBOTLASER1 lines, optionally .gz)")
    parser.add_argument("out", help="OUT.bag for ROS 1, any other path for a ROS 2 bag directory (must not exist)")
    parser.add_argument("--storage", choices=["sqlite3", "mcap"], default="sqlite3", help="ROS 2 storage")
    parser.add_argument("--odom-topic", default="/odom", help="Odometry topic, or 'tf' for tf odom -> base_link")
    args = parser.parse_args(argv)
    if Path(args.out).exists():
        print(f"input error: {args.out}: exists already (a bag is never overwritten)", file=sys.stderr)
        return 2
    try:
        records = read_laser(args.log)
    except (OSError, CarmenFormatError, ValueError) as exc:
        print(f"input error: {args.log}: {exc}", file=sys.stderr)
        return 2
    if not records:
        print(f"input error: {args.log}: no FLASER/ROBOTLASER1 lines", file=sys.stderr)
        return 2
    odom = None if args.odom_topic == "tf" else args.odom_topic
    Path(args.out).parent.mkdir(parents=True, exist_ok=True)
    write_bag(records, args.out, storage=args.storage, odom_topic=odom)
    print(f"wrote {args.out}: {len(records)} scans on /scan, odometry on {args.odom_topic}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
