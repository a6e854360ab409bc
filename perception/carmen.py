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
import zlib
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


GZIP_MAGIC = b"\x1f\x8b"
#: Largest magnitude of a pose coordinate, angle or scan parameter: 10,000 km
#: (any map frame on Earth, UTM included); beyond it a number is corrupt.
MAX_COORD_M = 1.0e7
#: Fields of a FLASER line after its ranges: x y theta odom_x odom_y odom_theta,
#: then optionally timestamp, host and logger timestamp (6 to 9 fields).
FLASER_TAIL = range(6, 10)


def _open(path: Path):
    """The log as text lines; gzip is told by its magic bytes, not the suffix."""
    with open(path, "rb") as fh:
        gzipped = fh.read(2) == GZIP_MAGIC
    if gzipped:
        return gzip.open(path, "rt", encoding="ascii", errors="replace")
    return open(path, "rt", encoding="ascii", errors="replace")


def read_carmen(path) -> Iterator[LaserRecord | OdomRecord]:
    """Yield LaserRecord for FLASER/ROBOTLASER1 lines and OdomRecord for ODOM lines, in order.

    A line that is not a well-formed message (a field that is not a finite
    number, a beam count other than the ranges the line carries, a negative
    range) and a gzip stream that is truncated or corrupt raise
    :class:`CarmenFormatError` naming the file and line."""
    path = Path(path)
    if not path.exists():
        raise FileNotFoundError(f"CARMEN log not found: {path}")
    if path.is_dir():
        raise CarmenFormatError(f"{path}: is a folder, not a CARMEN log")
    lineno = 0
    with _open(path) as fh:
        try:
            for lineno, line in enumerate(fh, 1):
                record = _parse_line(path, lineno, line)
                if record is not None:
                    yield record
        except (EOFError, OSError, zlib.error) as exc:
            raise CarmenFormatError(f"{path}:{lineno + 1}: the gzip stream is truncated or corrupt "
                                    f"({exc})") from None


def _parse_line(path: Path, lineno: int, line: str) -> LaserRecord | OdomRecord | None:
    parts = line.split()
    if not parts or parts[0].startswith("#"):
        return None
    try:
        if parts[0] == "FLASER":
            return _parse_flaser(parts)
        if parts[0] == "ROBOTLASER1":
            return _parse_robotlaser(parts)
        if parts[0] == "ODOM":
            x, y, th = _finite(parts[1:4], "pose")
            return OdomRecord(Pose(x, y, th), _finite(parts[7:8], "timestamp", math.inf)[0])
    except (IndexError, ValueError) as exc:
        raise CarmenFormatError(f"{path}:{lineno}: bad {parts[0]} line ({exc})") from None
    return None


def _finite(fields, what: str, limit: float = MAX_COORD_M) -> list[float]:
    """Fields as finite floats of magnitude at most ``limit`` (ValueError naming
    ``what`` otherwise)."""
    values = [float(v) for v in fields]
    if not values:
        raise ValueError(f"no {what}")
    if not all(math.isfinite(v) for v in values):
        raise ValueError(f"{what} {' '.join(fields)} is not finite")
    if max(abs(v) for v in values) > limit:
        raise ValueError(f"{what} {' '.join(fields)} lies beyond {limit:g} (m or rad)")
    return values


def _ranges(fields, n: int) -> np.ndarray:
    """n ranges in metres: numbers >= 0 (inf is no return), never NaN or negative."""
    ranges = np.array(fields, dtype=float)
    if ranges.size != n:
        raise ValueError(f"expected {n} ranges, found {ranges.size}")
    if np.isnan(ranges).any():
        raise ValueError(f"range {int(np.flatnonzero(np.isnan(ranges))[0])} is not a number")
    if (ranges < 0).any():
        i = int(np.flatnonzero(ranges < 0)[0])
        raise ValueError(f"range {i} is negative ({ranges[i]:g} m)")
    return ranges


def _beam_count(field: str) -> int:
    n = int(field)
    if n <= 0:
        raise ValueError(f"beam count {n}")
    return n


def _parse_flaser(parts) -> LaserRecord:
    n = _beam_count(parts[1])
    rest = parts[2 + n:]
    if len(rest) not in FLASER_TAIL:
        raise ValueError(f"the line claims {n} beams but has {max(len(rest), 0)} fields after them "
                         "(6 to 9: pose, odometry pose, timestamp, host, logger timestamp)")
    ranges = _ranges(parts[2:2 + n], n)
    x, y, th, ox, oy, oth = _finite(rest[:6], "pose")
    ts = _finite(rest[6:7], "timestamp", math.inf)[0] if len(rest) > 6 else 0.0
    return LaserRecord(Scan(ranges, flaser_angles(n), _max_range_for(ranges)), Pose(x, y, th), Pose(ox, oy, oth), ts)


def _parse_robotlaser(parts) -> LaserRecord:
    # ROBOTLASER1 type start_angle fov ang_res max_range accuracy remission_mode n r1..rn
    #   n_rem rem1..  laser_x y theta robot_x y theta tv rv fwd side turn timestamp host ts
    start, fov, res, max_range = _finite(parts[2:6], "scan parameters")
    if max_range <= 0:
        raise ValueError(f"max range {max_range:g}")
    n = _beam_count(parts[8])
    ranges = _ranges(parts[9:9 + n], n)
    k = 9 + n
    n_rem = int(parts[k])
    if n_rem < 0:
        raise ValueError(f"remission count {n_rem}")
    k += 1 + n_rem
    if len(parts) < k + 6:
        raise ValueError("too few fields remain for the poses")
    lx, ly, lth, rx, ry, rth = _finite(parts[k:k + 6], "pose")
    ts = _finite(parts[k + 11:k + 12], "timestamp", math.inf)[0] if len(parts) > k + 11 else 0.0
    angles = start + np.arange(n) * res
    return LaserRecord(Scan(ranges, angles, max_range), Pose(lx, ly, lth), Pose(rx, ry, rth), ts)


def read_laser(path) -> list[LaserRecord]:
    """All laser records of a log, in order."""
    return [r for r in read_carmen(path) if isinstance(r, LaserRecord)]
