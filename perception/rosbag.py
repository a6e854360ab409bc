"""Reader for ROS bags: laser scans and odometry as the records of :mod:`perception.carmen`.

ROS 1 ``.bag`` files and ROS 2 bags (a directory with ``metadata.yaml``, or a
bare ``.db3`` / ``.mcap`` file) are read through the ``rosbags`` library (pure
Python, no ROS install). A bag gives

- the scans: ``sensor_msgs/LaserScan`` on one topic (``--scan-topic``; the
  default is the bag's only LaserScan topic, or ``/scan`` among several);
- the robot's odometry: ``nav_msgs/Odometry`` on one topic (``--odom-topic``;
  the default is the only one, or ``/odom``), or, when the bag has none, the
  ``tf`` transform odom -> base_link (``odom_topic="tf"`` asks for it);
- where the laser sits on the robot: the chain of ``/tf_static`` (or unchanging
  ``/tf``) transforms from the base frame to the scans' ``frame_id``.

Each scan becomes a :class:`perception.carmen.LaserRecord`: the scan with beam
angles relative to the laser's heading, the laser's pose in the odometry frame
(the base pose at the scan's stamp, interpolated between odometry messages,
composed with the mount), the base's odometry pose and the stamp (seconds).
So replay consumes a bag exactly as it consumes a CARMEN log.

A laser mounted off the centre or turned is handled by the mount; one mounted
upside down (its z axis pointing down) sees the world mirrored: its beam angles
are negated (and put back in increasing order). A laser tilted out of the
horizontal plane, or moving on the robot, or in a frame tf does not link to the
base, is refused with a :class:`BagError` (one line naming the bag): a 2-D scan
cannot be placed then. ``laser_mount`` states the mount by hand instead.
"""
from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path
from typing import Iterable, NamedTuple

import numpy as np
from rosbags.highlevel import AnyReader, AnyReaderError
from rosbags.typesys import Stores, get_typestore

from perception.angles import wrap_angle
from perception.carmen import LaserRecord
from perception.lpm import LpmError, Pose, make_scan

SCAN_TYPE = "sensor_msgs/msg/LaserScan"
ODOM_TYPE = "nav_msgs/msg/Odometry"
TF_TYPES = ("tf2_msgs/msg/TFMessage", "tf/msg/tfMessage")
TF_FROM_BAG = "tf"            #: ``odom_topic`` value: odometry from the tf transform odom -> base
LEVEL_TOLERANCE_RAD = math.radians(5.0)   #: a laser's z axis may lean this much from vertical
STATIC_TOLERANCE = (0.01, math.radians(1.0))   #: metres, radians a "static" transform may wander


class BagError(ValueError):
    """A bag that cannot give scans with poses (the message names the bag and why)."""


class Mount(NamedTuple):
    """The laser on the robot, in the base frame: position (m), heading (rad), and
    whether it is upside down (beam angles then turn clockwise)."""

    x: float = 0.0
    y: float = 0.0
    yaw: float = 0.0
    upside_down: bool = False


class BagChoice(NamedTuple):
    """What :func:`read_bag` used: topics, frames, the mount, scans left out."""

    scan_topic: str
    odom_source: str            # an Odometry topic, or "tf odom->base_link"
    laser_frame: str
    base_frame: str
    mount: Mount
    scans_outside_odometry: int


def rigid(translation, quaternion) -> np.ndarray:
    """4x4 homogeneous transform of a translation (x, y, z) and a quaternion (x, y, z, w)."""
    x, y, z, w = quaternion
    n = math.sqrt(x * x + y * y + z * z + w * w) or 1.0
    x, y, z, w = x / n, y / n, z / n, w / n
    m = np.eye(4)
    m[:3, :3] = [[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                 [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                 [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]]
    m[:3, 3] = translation
    return m


def yaw_of(quaternion) -> float:
    """Heading (rad) of a quaternion (x, y, z, w) about the vertical axis."""
    x, y, z, w = quaternion
    return math.atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z))


def mount_of(transform: np.ndarray, bag: str, frame: str) -> Mount:
    """The planar mount of a base -> laser transform, or BagError when the laser is tilted."""
    up = float(transform[2, 2])          # the laser's z axis, projected on the base's
    lean = math.acos(max(-1.0, min(1.0, abs(up))))
    if lean > LEVEL_TOLERANCE_RAD:
        raise BagError(f"{bag}: laser frame {frame!r} is tilted {math.degrees(lean):.0f} degrees out of "
                       f"the horizontal plane: its scans are not a 2-D slice of the floor")
    yaw = math.atan2(transform[1, 0], transform[0, 0])
    return Mount(float(transform[0, 3]), float(transform[1, 3]), yaw, up < 0)


def compose(base: Pose, mount: Mount) -> Pose:
    """The laser's pose in the odometry frame, for the base at ``base``."""
    c, s = math.cos(base.theta), math.sin(base.theta)
    return Pose(base.x + c * mount.x - s * mount.y, base.y + s * mount.x + c * mount.y,
                base.theta if mount.yaw == 0 else float(wrap_angle(base.theta + mount.yaw)))


class _Series(NamedTuple):
    """Base poses in time order: stamps (s) and x, y, theta arrays."""

    t: np.ndarray
    x: np.ndarray
    y: np.ndarray
    theta: np.ndarray

    def at(self, stamp: float) -> Pose | None:
        """The pose at ``stamp``, linear between neighbours; None outside the series."""
        t = self.t
        if not len(t) or stamp < t[0] or stamp > t[-1]:
            return None
        j = int(np.searchsorted(t, stamp))
        if t[j] == stamp:
            return Pose(float(self.x[j]), float(self.y[j]), float(self.theta[j]))
        i = j - 1
        w = (stamp - t[i]) / (t[j] - t[i])
        turn = wrap_angle(self.theta[j] - self.theta[i])
        th = self.theta[i] + w * turn
        return Pose(float(self.x[i] + w * (self.x[j] - self.x[i])),
                    float(self.y[i] + w * (self.y[j] - self.y[i])), float(wrap_angle(th)))


def _series(samples: list[tuple[float, float, float, float]]) -> _Series:
    samples = sorted(samples, key=lambda s: s[0])
    arr = np.array(samples, dtype=float).reshape(-1, 4)
    return _Series(arr[:, 0], arr[:, 1], arr[:, 2], arr[:, 3])


def stamp_seconds(header, receive_ns: int) -> float:
    """A header stamp in seconds, or the bag's receive time when the stamp is zero."""
    sec, nsec = header.stamp.sec, header.stamp.nanosec
    return sec + nsec * 1e-9 if (sec or nsec) else receive_ns * 1e-9


class _Frames:
    """The tf tree of a bag apart from the moving odom -> base edge: each child
    frame's parent and transform, and whether it stayed put."""

    def __init__(self) -> None:
        self.parent: dict[str, tuple[str, np.ndarray, bool]] = {}

    def add(self, parent: str, child: str, transform: np.ndarray) -> None:
        old = self.parent.get(child)
        if old is None:
            self.parent[child] = (parent, transform, True)
            return
        moved = (np.linalg.norm(old[1][:3, 3] - transform[:3, 3]) > STATIC_TOLERANCE[0]
                 or math.acos(max(-1.0, min(1.0, (np.trace(old[1][:3, :3].T @ transform[:3, :3]) - 1) / 2)))
                 > STATIC_TOLERANCE[1])
        self.parent[child] = (old[0], old[1], old[2] and not moved)

    def chain(self, frame: str) -> list[tuple[str, np.ndarray, bool]]:
        """``frame`` and its ancestors, each with the transform ancestor -> ``frame``
        and whether every edge up to it stayed put."""
        out = [(frame, np.eye(4), True)]
        while frame in self.parent and len(out) <= len(self.parent):
            parent, edge, still = self.parent[frame]
            _, below, static = out[-1]
            out.append((parent, edge @ below, static and still))
            frame = parent
        return out

    def base_to(self, base: str, laser: str) -> tuple[np.ndarray | None, bool]:
        """Transform base -> laser through their nearest common ancestor (None when unlinked)."""
        up_laser = {f: (t, s) for f, t, s in self.chain(laser)}
        for frame, to_base, static_b in self.chain(base):
            if frame in up_laser:
                to_laser, static_l = up_laser[frame]
                return np.linalg.inv(to_base) @ to_laser, static_l and static_b
        return None, True


def _pick(found: list[str], preferred: str, what: str, flag: str, bag: str) -> str:
    if len(found) == 1:
        return found[0]
    for name in found:
        if name.strip("/") == preferred:
            return name
    raise BagError(f"{bag}: {len(found)} {what} topics ({', '.join(sorted(found))}): choose one with {flag}")


def choose_topics(topics: dict[str, str], bag: str, scan_topic: str | None = None,
                  odom_topic: str | None = None) -> tuple[str, str]:
    """The scan topic and the odometry source (an Odometry topic or ``"tf"``),
    from the flags or from what the bag holds (``topics``: name -> message type)."""
    listing = ", ".join(f"{t} ({m.split('/')[-1]})" for t, m in sorted(topics.items())) or "none"
    if scan_topic is not None:
        if topics.get(scan_topic) != SCAN_TYPE:
            raise BagError(f"{bag}: --scan-topic {scan_topic}: no LaserScan topic of that name (topics: {listing})")
    else:
        scans = [t for t, m in topics.items() if m == SCAN_TYPE]
        if not scans:
            raise BagError(f"{bag}: no sensor_msgs/LaserScan topic (topics: {listing})")
        scan_topic = _pick(scans, "scan", "LaserScan", "--scan-topic", bag)
    has_tf = any(m in TF_TYPES for m in topics.values())
    if odom_topic is not None and odom_topic != TF_FROM_BAG:
        if topics.get(odom_topic) != ODOM_TYPE:
            raise BagError(f"{bag}: --odom-topic {odom_topic}: no Odometry topic of that name (topics: {listing})")
        return scan_topic, odom_topic
    odoms = [t for t, m in topics.items() if m == ODOM_TYPE]
    if odom_topic is None and odoms:
        return scan_topic, _pick(odoms, "odom", "Odometry", "--odom-topic", bag)
    if not has_tf:
        raise BagError(f"{bag}: no nav_msgs/Odometry topic and no tf: the robot's motion is unknown "
                       f"(topics: {listing})")
    return scan_topic, TF_FROM_BAG


def _open(path: Path):
    """An open AnyReader (ROS 1 or ROS 2, with the standard message types as fallback)."""
    if not path.exists():
        raise BagError(f"{path}: no such bag")
    try:
        reader = AnyReader([path], default_typestore=get_typestore(Stores.ROS2_HUMBLE))
        reader.open()
    except (AnyReaderError, OSError, ValueError, KeyError) as exc:
        raise BagError(f"{path}: not a readable ROS bag ({str(exc).splitlines()[0] if str(exc) else type(exc).__name__})") from None
    return reader


class _Raw(NamedTuple):
    scans: list            # (stamp s, LaserScan message)
    odom: list             # (stamp s, x, y, theta)
    frames: _Frames
    base_frame: str | None


def _collect(reader, scan_topic: str, odom_source: str, odom_frame: str, base_frame: str | None) -> _Raw:
    """One pass over the bag: scans, base poses, and the rest of the tf tree."""
    wanted = [c for c in reader.connections
              if c.topic in (scan_topic, odom_source) or c.msgtype in TF_TYPES]
    scans, odom, frames = [], [], _Frames()
    for conn, t_ns, raw in reader.messages(connections=wanted):
        msg = reader.deserialize(raw, conn.msgtype)
        if conn.topic == scan_topic:
            scans.append((stamp_seconds(msg.header, t_ns), msg))
        elif conn.topic == odom_source:
            base_frame = base_frame or msg.child_frame_id.strip("/") or "base_link"
            p, q = msg.pose.pose.position, msg.pose.pose.orientation
            odom.append((stamp_seconds(msg.header, t_ns), p.x, p.y, yaw_of((q.x, q.y, q.z, q.w))))
        else:
            for tr in msg.transforms:
                parent, child = tr.header.frame_id.strip("/"), tr.child_frame_id.strip("/")
                v, q = tr.transform.translation, tr.transform.rotation
                if odom_source == TF_FROM_BAG and parent == odom_frame and child == (base_frame or "base_link"):
                    odom.append((stamp_seconds(tr.header, t_ns), v.x, v.y, yaw_of((q.x, q.y, q.z, q.w))))
                elif not (parent == odom_frame and child == base_frame):
                    frames.add(parent, child, rigid((v.x, v.y, v.z), (q.x, q.y, q.z, q.w)))
    return _Raw(scans, odom, frames, base_frame or "base_link")


def _mount(raw: _Raw, bag: str, laser_mount: Mount | None) -> tuple[str, Mount]:
    """The scans' frame and where it sits on the base."""
    names = {m.header.frame_id.strip("/") for _, m in raw.scans}
    if len(names) > 1:
        raise BagError(f"{bag}: the scans come in {len(names)} frames ({', '.join(sorted(names))}): one laser only")
    laser = names.pop() if names else ""
    if laser_mount is not None:
        return laser, laser_mount
    if laser in ("", raw.base_frame):
        return laser, Mount()
    transform, static = raw.frames.base_to(raw.base_frame, laser)
    if transform is None:
        raise BagError(f"{bag}: laser frame {laser!r} is not linked to {raw.base_frame!r} by /tf_static or "
                       f"/tf: where the laser sits on the robot is unknown (state it with --laser-mount X,Y,YAW)")
    if not static:
        raise BagError(f"{bag}: laser frame {laser!r} moves relative to {raw.base_frame!r}: a moving laser "
                       f"is not supported")
    return laser, mount_of(transform, bag, laser)


def decimal_ranges(ranges32: np.ndarray, max_digits: int = 9) -> np.ndarray:
    """float32 ranges as the float64 of their shortest decimal (at most
    ``max_digits`` after the point) that is the same float32: what a driver that
    measured 2.35 m wrote, not 2.3499999046. (Ranges quantised to centimetres,
    as in CARMEN logs, often end exactly on an LPM cell boundary; the float32
    rounding would move them across it.)"""
    exact = ranges32.astype(np.float64)
    out = exact.copy()
    done = ~np.isfinite(exact)
    for digits in range(max_digits + 1):
        candidate = np.round(exact, digits)
        hit = ~done & (candidate.astype(np.float32) == ranges32)
        out[hit] = candidate[hit]
        done |= hit
    return out


def decimal_degrees(angle32: float, max_digits: int = 6) -> float:
    """A float32 angle (radians) as the radians of its shortest decimal number
    of degrees (at most ``max_digits`` after the point) that is the same
    float32: a driver's 0.25-degree increment, not 0.25 degrees plus noise.
    An angle no such decimal matches stays as it is."""
    target = np.float32(angle32)
    degrees = math.degrees(float(target))
    for digits in range(max_digits + 1):
        candidate = round(degrees, digits)
        if np.float32(math.radians(candidate)) == target:
            return math.radians(candidate)
    return float(target)


def scan_of(msg, mount: Mount, bag: str):
    """A perception Scan of a LaserScan message, beam angles relative to the laser heading."""
    n = len(msg.ranges)
    ranges = decimal_ranges(np.asarray(msg.ranges, dtype=np.float32))
    angles = decimal_degrees(msg.angle_min) + np.arange(n) * decimal_degrees(msg.angle_increment)
    if msg.range_min > 0:
        ranges = np.where(ranges < msg.range_min, np.inf, ranges)
    if mount.upside_down:
        ranges, angles = ranges[::-1].copy(), -angles[::-1]
    try:
        return make_scan(ranges, angles, float(msg.range_max))
    except LpmError as exc:
        raise BagError(f"{bag}: bad LaserScan message ({exc})") from None


def read_bag(path, *, scan_topic: str | None = None, odom_topic: str | None = None,
             odom_frame: str = "odom", base_frame: str | None = None,
             laser_mount: Mount | None = None) -> tuple[list[LaserRecord], BagChoice]:
    """The laser records of a bag, in the bag's order, and what was chosen to read them.

    ``odom_topic="tf"`` takes the base poses from tf ``odom_frame`` ->
    ``base_frame`` (default base_link); scans before the first or after the
    last base pose have no pose and are left out (counted in the choice)."""
    path = Path(path)
    bag = str(path)
    reader = _open(path)
    try:
        topics = {c.topic: c.msgtype for c in reader.connections}
        scan_topic, source = choose_topics(topics, bag, scan_topic, odom_topic)
        raw = _collect(reader, scan_topic, source, odom_frame, base_frame)
    finally:
        reader.close()
    if not raw.scans:
        raise BagError(f"{bag}: topic {scan_topic} has no messages")
    if not raw.odom:
        raise BagError(f"{bag}: no odometry ({source if source != TF_FROM_BAG else f'tf {odom_frame} -> {raw.base_frame}'}"
                       f" has no messages)")
    laser, mount = _mount(raw, bag, laser_mount)
    series = _series(raw.odom)
    records, outside = [], 0
    for stamp, msg in raw.scans:           # in the bag's (receive) order
        base = series.at(stamp)
        if base is None:
            outside += 1
            continue
        records.append(LaserRecord(scan_of(msg, mount, bag), compose(base, mount), base, stamp))
    if not records:
        raise BagError(f"{bag}: no scan falls within the odometry's time span")
    odom_source = source if source != TF_FROM_BAG else f"tf {odom_frame}->{raw.base_frame}"
    return records, BagChoice(scan_topic, odom_source, laser, raw.base_frame, mount, outside)


BAG_SUFFIXES = (".bag", ".db3", ".mcap")


def is_bag(path) -> bool:
    """A ROS bag by its name: .bag, .db3, .mcap, or a directory with metadata.yaml."""
    path = Path(path)
    return path.suffix in BAG_SUFFIXES or (path.is_dir() and (path / "metadata.yaml").exists())


def describe(choice: BagChoice, records: Iterable[LaserRecord]) -> str:
    """One line on what a bag gave."""
    records = list(records)
    m = choice.mount
    where = ("at the base" if m == Mount() else
             f"at ({m.x:.2f}, {m.y:.2f}) m, {math.degrees(m.yaw):.0f} deg"
             + (", upside down" if m.upside_down else ""))
    left = f", {choice.scans_outside_odometry} outside the odometry left out" if choice.scans_outside_odometry else ""
    return (f"{len(records)} scans from {choice.scan_topic} (frame {choice.laser_frame or '-'}, {where}), "
            f"odometry from {choice.odom_source}{left}")


def main(argv: list[str] | None = None) -> int:
    """``python -m perception.rosbag BAG [--scan-topic T] [--odom-topic T|tf]``: what the bag gives."""
    parser = argparse.ArgumentParser(prog="python -m perception.rosbag",
                                     description="Read a ROS 1 / ROS 2 bag's LaserScan and odometry as "
                                                 "perception records and say what was read.")
    parser.add_argument("bag", help="a .bag file, a ROS 2 bag directory, or a .db3 / .mcap file")
    parser.add_argument("--scan-topic", default=None, help="LaserScan topic (default: the bag's only one, or /scan)")
    parser.add_argument("--odom-topic", default=None,
                        help="Odometry topic, or 'tf' for tf odom -> base_link (default: the only one, or /odom)")
    args = parser.parse_args(argv)
    try:
        records, choice = read_bag(args.bag, scan_topic=args.scan_topic, odom_topic=args.odom_topic)
    except BagError as exc:
        print(f"input error: {exc}", file=sys.stderr)
        return 2
    print(describe(choice, records))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
