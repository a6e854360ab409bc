"""Reader for CARMEN laser logs (FLASER, ROBOTLASER1, ODOM lines; plain or gzip).

Format (see ``../shared/data/README.md``, the shared folder beside the project root):
``FLASER n r1 .. rn x y theta odom_x odom_y odom_theta timestamp host logger_timestamp``.
Beam i of n points at theta - 90deg + i*180deg/n for n = 180 or 360, and
theta - 90deg + i*180deg/(n-1) for n = 181 or 361.  ROBOTLASER1 carries its own
start angle, field of view and angular resolution.  A reading at or above
the maximum range is "no return".
"""
from __future__ import annotations

import gzip
import math
from pathlib import Path
from typing import Iterator, NamedTuple

import numpy as np

from perception.lpm import Pose, Scan

DEFAULT_MAX_RANGE_M = 50.0


class CarmenFormatError(ValueError):
    """A malformed line in a CARMEN log (names the file and line number)."""


class LaserRecord(NamedTuple):
    """One laser message: the scan, the laser pose and the odometry pose, and its time."""

    scan: Scan
    pose: Pose
    odom: Pose
    timestamp: float


class OdomRecord(NamedTuple):
    pose: Pose
    timestamp: float


def flaser_angles(n: int) -> np.ndarray:
    """Beam angles relative to the heading for an n-beam 180-degree FLASER scan."""
    if n in (181, 361):
        return -math.pi / 2 + np.arange(n) * math.pi / (n - 1)
    return -math.pi / 2 + np.arange(n) * math.pi / n


def _max_range_for(ranges: np.ndarray) -> float:
    """The sensor's max range: 81.9 m for logs that use it as 'no return', else 50 m."""
    if ranges.size and ranges.max() > 80.0:
        return 81.0
    return DEFAULT_MAX_RANGE_M


def _open(path: Path):
    if path.suffix == ".gz":
        return gzip.open(path, "rt", encoding="ascii", errors="replace")
    return open(path, "rt", encoding="ascii", errors="replace")


def read_carmen(path) -> Iterator[LaserRecord | OdomRecord]:
    """Yield LaserRecord for FLASER/ROBOTLASER1 lines and OdomRecord for ODOM lines, in order."""
    path = Path(path)
    if not path.exists():
        raise FileNotFoundError(f"CARMEN log not found: {path}")
    with _open(path) as fh:
        for lineno, line in enumerate(fh, 1):
            parts = line.split()
            if not parts or parts[0].startswith("#"):
                continue
            try:
                if parts[0] == "FLASER":
                    yield _parse_flaser(parts)
                elif parts[0] == "ROBOTLASER1":
                    yield _parse_robotlaser(parts)
                elif parts[0] == "ODOM":
                    yield OdomRecord(Pose(float(parts[1]), float(parts[2]), float(parts[3])), float(parts[7]))
            except (IndexError, ValueError) as exc:
                raise CarmenFormatError(f"{path}:{lineno}: bad {parts[0]} line ({exc})") from None


def _parse_flaser(parts) -> LaserRecord:
    n = int(parts[1])
    if n <= 0:
        raise ValueError(f"beam count {n}")
    ranges = np.array(parts[2:2 + n], dtype=float)
    if ranges.size != n:
        raise ValueError(f"expected {n} ranges, found {ranges.size}")
    rest = parts[2 + n:]
    x, y, th, ox, oy, oth = (float(v) for v in rest[:6])
    ts = float(rest[6]) if len(rest) > 6 else 0.0
    return LaserRecord(Scan(ranges, flaser_angles(n), _max_range_for(ranges)), Pose(x, y, th), Pose(ox, oy, oth), ts)


def _parse_robotlaser(parts) -> LaserRecord:
    # ROBOTLASER1 type start_angle fov ang_res max_range accuracy remission_mode n r1..rn
    #   n_rem rem1..  laser_x y theta robot_x y theta tv rv fwd side turn timestamp host ts
    start, fov, res, max_range = (float(v) for v in parts[2:6])
    n = int(parts[8])
    ranges = np.array(parts[9:9 + n], dtype=float)
    if ranges.size != n:
        raise ValueError(f"expected {n} ranges, found {ranges.size}")
    k = 9 + n
    n_rem = int(parts[k])
    k += 1 + n_rem
    lx, ly, lth, rx, ry, rth = (float(v) for v in parts[k:k + 6])
    ts = float(parts[k + 11]) if len(parts) > k + 11 else 0.0
    angles = start + np.arange(n) * res
    return LaserRecord(Scan(ranges, angles, max_range), Pose(lx, ly, lth), Pose(rx, ry, rth), ts)


def read_laser(path) -> list[LaserRecord]:
    """All laser records of a log, in order."""
    return [r for r in read_carmen(path) if isinstance(r, LaserRecord)]
