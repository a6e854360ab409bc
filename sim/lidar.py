"""A planar laser range finder.

Beams are spread evenly over the field of view, counter-clockwise, beam 0 at
``-fov/2`` from the robot's heading (a 360-degree scan: beams at
``-180 + k * 360/beams`` degrees). Ranges carry Gaussian noise; a beam that
meets no wall within ``max_range`` is a *no return* and reads ``math.inf``
(``Scan.valid`` masks the returns). A scan may be *dropped* (probability
``drop``, default 0): the sensor delivers nothing new and the robot keeps its
previous scan, as a driver does when a message is lost. *Glass* walls
(``World.glass``) stop the robot but not the beams. Angles in a :class:`Scan` are relative to
the robot's heading, radians CCW.

Casting is one vectorised numpy pass over the walls near the robot
(:func:`sim.geometry.cast_fan`).

``python -m sim.lidar [WORLD]`` prints one scan from the world's start pose.
"""
from __future__ import annotations

import math
import sys
from dataclasses import dataclass

import numpy as np

from perception.angles import TAU

from .geometry import Pose, cast_fan
from .worlds import load


class Scan:
    """One sweep: ``angles`` (robot frame, rad, CCW from the heading) and
    ``ranges`` (m, ``inf`` = no return), with the sensor's ``max_range`` and
    the time ``stamp`` (s). Treat as immutable: the robot-frame points are
    computed once, on first use."""

    __slots__ = ("angles", "ranges", "max_range", "stamp", "_points")

    def __init__(self, angles: np.ndarray, ranges: np.ndarray, max_range: float, stamp: float = 0.0):
        self.angles = np.asarray(angles, dtype=float)
        self.ranges = np.asarray(ranges, dtype=float)
        self.max_range = float(max_range)
        self.stamp = float(stamp)
        self._points = None

    def __repr__(self) -> str:
        return f"Scan({len(self.ranges)} beams, {int(self.valid.sum())} returns, stamp={self.stamp:.2f})"

    @property
    def valid(self) -> np.ndarray:
        return np.isfinite(self.ranges)

    def points(self) -> np.ndarray:
        """Returns as (x, y) points in the robot frame (x ahead, y to the left)."""
        if self._points is None:
            ok = self.valid
            r, a = self.ranges[ok], self.angles[ok]
            self._points = np.stack([r * np.cos(a), r * np.sin(a)], axis=1)
        return self._points

    def walls(self, join: float = 0.3, join_per_metre: float = 0.2) -> np.ndarray:
        """The scan as wall segments (robot frame): consecutive returns joined
        when closer than ``join + join_per_metre * range`` (returns thin out
        along walls seen at a grazing angle; an opening leaves a jump)."""
        ok = self.valid
        r, a = np.where(ok, self.ranges, 0.0), self.angles
        x, y = r * np.cos(a), r * np.sin(a)
        nxt = np.roll(np.arange(len(r)), -1)
        full = abs((a[-1] - a[0]) + (a[1] - a[0]) - 2 * np.pi) < 1e-6 if len(a) > 1 else False
        pair = ok & ok[nxt]
        if not full:
            pair[-1] = False
        gap = np.hypot(x[nxt] - x, y[nxt] - y)
        limit = join + join_per_metre * np.maximum(r, r[nxt])
        sel = pair & (gap < limit)
        return np.stack([x[sel], y[sel], x[nxt][sel], y[nxt][sel]], axis=1)


@dataclass(frozen=True)
class LidarConfig:
    fov: float = TAU          # radians
    beams: int = 360
    max_range: float = 10.0   # metres
    noise: float = 0.01       # range noise standard deviation, metres
    rate: float = 10.0        # scans per second (used by the robot)
    drop: float = 0.0         # probability that a scan is dropped (the previous one is kept)


class Lidar:
    def __init__(self, config: LidarConfig = LidarConfig(), rng: np.random.Generator | None = None):
        self.config = config
        self.rng = rng if rng is not None else np.random.default_rng(0)
        full = abs(config.fov - TAU) < 1e-9
        self.step = config.fov / (config.beams if full else max(config.beams - 1, 1))
        self.first = -config.fov / 2 if not full else -math.pi
        self.angles = self.first + np.arange(config.beams) * self.step

    def scan(self, world, pose: Pose, stamp: float = 0.0) -> Scan:
        cfg = self.config
        segs = world.near(pose.x, pose.y, cfg.max_range)
        ranges = cast_fan((pose.x, pose.y), pose.theta + self.first, self.step, cfg.beams, segs, cfg.max_range)
        if cfg.noise > 0:
            hit = np.isfinite(ranges)
            ranges[hit] += self.rng.normal(0.0, cfg.noise, int(hit.sum()))
            np.maximum(ranges, 0.0, out=ranges)
        return Scan(self.angles, ranges, cfg.max_range, stamp)

    def dropped(self) -> bool:
        """Whether the next scan is lost (draws from the generator only when
        ``drop`` > 0, so the default run is unchanged)."""
        return self.config.drop > 0 and bool(self.rng.random() < self.config.drop)


def main(argv: list[str] | None = None) -> int:
    args = sys.argv[1:] if argv is None else argv
    world = load(args[0] if args else "aces")
    scan = Lidar().scan(world, world.start)
    hits = scan.valid
    print(f"{world.name}: {int(hits.sum())}/{len(hits)} returns, "
          f"nearest {np.min(scan.ranges):.2f} m, ahead {scan.ranges[len(hits) // 2]:.2f} m")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
