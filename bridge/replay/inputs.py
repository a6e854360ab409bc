"""What replay reads: a CARMEN log or a ROS bag, by its name, as perception's
laser records (:class:`perception.carmen.LaserRecord`), so everything after
the reading is the same for both. With ``scan_match``, the records' poses are
corrected by matching each scan against the latest ones (perception.scanmatch),
with ``loop_close`` their loops closed too, before anything else sees them."""
from __future__ import annotations

import math
from typing import NamedTuple

from perception.carmen import CarmenFormatError, read_laser
from perception.icp import MatchConfig
from perception.rosbag import BagError, Mount, describe, is_bag, read_bag
from perception.scanmatch import scan_matched


class ReplayInput(NamedTuple):
    """How to read the input: topics and the laser mount matter for bags only;
    ``scan_match``: correct the poses by scan matching (either input);
    ``loop_close``: and close the loops after matching (perception.loopclose)."""

    path: str
    scan_topic: str | None = None
    odom_topic: str | None = None
    laser_mount: Mount | None = None
    scan_match: bool = False
    loop_close: bool = False


def parse_mount(text: str) -> Mount:
    """``X,Y,YAW`` (metres, metres, degrees), with ``,flip`` for a laser mounted
    upside down: the laser's place on the robot when a bag's tf does not say."""
    parts = [p.strip() for p in text.split(",")]
    flip = bool(parts) and parts[-1] == "flip"
    numbers = parts[:-1] if flip else parts
    try:
        x, y, yaw = (float(v) for v in numbers)
    except ValueError:
        raise ValueError(f"--laser-mount {text!r}: expected X,Y,YAW_DEG or X,Y,YAW_DEG,flip") from None
    return Mount(x, y, math.radians(yaw), flip)


def read_input(spec: ReplayInput) -> tuple[list, str]:
    """The laser records of a log or bag (scan-matched when asked) and one line on
    what was read; ValueError (one line, naming the file) when it cannot be read."""
    records, what = _read(spec)
    if not spec.scan_match:
        return records, what
    matched, report = scan_matched(records, MatchConfig(loop_close=spec.loop_close))
    return matched, f"{what}; {report.line()}"


def _read(spec: ReplayInput) -> tuple[list, str]:
    """The laser records of a log or bag as recorded, and one line on what was read."""
    if is_bag(spec.path):
        try:
            records, choice = read_bag(spec.path, scan_topic=spec.scan_topic, odom_topic=spec.odom_topic,
                                       laser_mount=spec.laser_mount)
        except BagError as exc:
            raise ValueError(str(exc)) from None
        return records, f"{spec.path}: {describe(choice, records)}"
    if spec.scan_topic or spec.odom_topic or spec.laser_mount:
        raise ValueError(f"{spec.path}: --scan-topic, --odom-topic and --laser-mount are for ROS bags "
                         f"(.bag, .db3, .mcap or a bag directory), not CARMEN logs")
    try:
        records = read_laser(spec.path)
    except (OSError, CarmenFormatError, ValueError) as exc:
        raise ValueError(f"{spec.path}: {exc}") from None
    if not records:
        raise ValueError(f"{spec.path}: no FLASER/ROBOTLASER1 lines")
    return records, f"{spec.path}: {len(records)} scans"
