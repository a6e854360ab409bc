"""A 360-degree panoramic camera: an unwrapped cylinder image rendered by ray casting.

The omnidirectional robot of paper 002 (section 4.1) looks at a convex mirror
whose axis is vertical, so vertical edges of the scene become radial lines and
a rotation of the robot only shifts the image in azimuth (section 3). Its
unwrapped equivalent is a cylinder around the robot: column = azimuth, row =
elevation, and a vertical edge is a column. This module renders that image
directly: one ray per column, cast in the floor plane against the world's
walls, and every row of the column shaded from where the ray met the wall
(its :class:`~sim.appearance.Appearance`), or from the floor or ceiling above
and below it.

Image geometry (:class:`CameraConfig`, defaults 720 x 120):

* **columns**: column ``c`` looks at bearing ``(W/2 - c) * 2 pi / W`` radians
  from the heading, counter-clockwise: the centre column ``W/2`` is straight
  ahead, bearings grow to the left of it, column 0 looks straight back
  (bearing pi) and the last column just right of straight back.
  :func:`column_bearings` gives them; ``perception.radial`` uses the same rule.
* **rows**: a cylindrical projection with square pixels at the horizon: focal
  length ``f = W / (2 pi)`` pixels per unit of ``tan(elevation)``; row ``r``
  looks at ``tan(elevation) = (H/2 - r - 0.5) / f`` (the horizon lies between
  rows ``H/2 - 1`` and ``H/2``). A wall at horizontal distance ``d`` spans
  rows from ``H/2 - f (wall_height - camera_height) / d`` to
  ``H/2 + f camera_height / d``: its apparent height is ``f * wall_height / d``
  pixels (cut at the image border).
* **shading**: wall paint times a Lambertian term from a fixed light azimuth
  (so two walls meeting at a corner differ in brightness) times a distance
  attenuation ``1 / (1 + d / attenuation)`` (so an occluding edge stands out
  from the wall behind it); floor and ceiling are uniform, attenuated by
  their own distance.
* **noise and brightness**: the image is multiplied by ``brightness`` (a
  global illumination change) and Gaussian noise of ``noise`` grey levels
  (out of 255) is added per pixel and channel, then clipped to uint8.

Images are ``(H, W, 3)`` uint8 RGB arrays. ``python -m sim.camera WORLD OUT.png
[--place N | --pose X Y THETA] [--seed S] [--noise SIGMA] [--brightness B]``
writes a panorama PNG (default: the world's start pose).
"""
from __future__ import annotations

import argparse
import math
import sys
from typing import NamedTuple, Sequence

import cv2
import numpy as np

from perception.angles import TAU, wrap_angle

from .appearance import Appearance
from .geometry import Pose, as_segments, beam_crossings
from .worldfile import output_png_problem
from .worlds import load_or_report


class CameraConfig(NamedTuple):
    """Panoramic camera parameters (metres, radians, grey levels of 255)."""

    width: int = 720            # columns: 0.5 degree each
    height: int = 120           # rows
    camera_height: float = 1.0  # optical centre above the floor
    wall_height: float = 2.5    # floor to ceiling
    max_range: float = 60.0     # rays meeting no wall within this see floor and ceiling only
    noise: float = 2.0          # Gaussian sigma, grey levels
    brightness: float = 1.0     # global gain (1 = as lit)
    light_azimuth: float = math.radians(35.0)  # direction of the (horizontal) light, world frame
    attenuation: float = 20.0   # distance at which brightness halves, metres

    @property
    def focal(self) -> float:
        """Pixels per unit of tan(elevation): square pixels at the horizon."""
        return self.width / TAU


class Panorama(NamedTuple):
    """One rendered image with what each column saw.

    ``image`` (H, W, 3) uint8 RGB; ``bearings`` (W,) robot-frame radians of
    the columns; ``ranges`` (W,) metres to the wall each column's ray met
    (inf: none); ``surface`` (W,) the appearance surface it met (-1: none);
    ``pose`` the camera pose (world frame).
    """

    image: np.ndarray
    bearings: np.ndarray
    ranges: np.ndarray
    surface: np.ndarray
    pose: Pose


def column_bearings(width: int) -> np.ndarray:
    """Robot-frame bearing (radians CCW from straight ahead) of each column's centre:
    ``(W/2 - c) * 2 pi / W``; the centre column looks straight ahead."""
    return (width / 2.0 - np.arange(width)) * (TAU / width)


def row_tangents(config: CameraConfig) -> np.ndarray:
    """tan(elevation) of each row's centre, top row first."""
    return (config.height / 2.0 - np.arange(config.height) - 0.5) / config.focal


def cast_panorama(origin: Sequence[float], start: float, step: float, count: int,
                  segments: np.ndarray, max_range: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Like :func:`sim.geometry.cast_fan` for a full circle of ``count`` beams at world
    angles ``start + k * step`` (``step * count == 2 pi``), but also returning
    which segment each beam met and where along it.

    Returns ``(ranges, segment, u)``: metres (inf: no wall within
    ``max_range``), the segment's row in ``segments`` (-1: none) and the
    hit's parameter 0..1 from the segment's first end point. Each segment is
    paired only with the beams inside its angular extent, as in ``cast_fan``.
    """
    if count <= 0 or step <= 0 or abs(step * count - TAU) > 1e-9:
        raise ValueError(f"cast_panorama needs a full circle of beams, got {count} x {step} rad")
    ox, oy = float(origin[0]), float(origin[1])
    segs = as_segments(segments)
    ranges = np.full(count, np.inf)
    which = np.full(count, -1, dtype=np.int64)
    where = np.zeros(count)
    if len(segs) == 0:
        return ranges, which, where
    x1, y1 = segs[:, 0] - ox, segs[:, 1] - oy
    x2, y2 = segs[:, 2] - ox, segs[:, 3] - oy
    a1 = np.arctan2(y1, x1)
    span = wrap_angle(np.arctan2(y2, x2) - a1)
    lo = (np.where(span >= 0, a1, a1 + span) - start) % TAU
    k0 = np.floor(lo / step).astype(np.int64)
    k1 = np.floor((lo + np.abs(span)) / step).astype(np.int64) + 1
    n = np.maximum(k1 - k0 + 1, 0)
    idx = np.repeat(np.arange(len(segs)), n)
    k = (np.repeat(k0, n) + np.arange(int(n.sum())) - np.repeat(np.cumsum(n) - n, n)) % count
    ok, t, u = beam_crossings(start + k * step, x1[idx], y1[idx], x2[idx], y2[idx], max_range)
    k, idx, t, u = k[ok], idx[ok], t[ok], u[ok]
    if len(k) == 0:
        return ranges, which, where
    order = np.lexsort((t, k))                 # by beam, nearest first
    k, idx, t, u = k[order], idx[order], t[order], u[order]
    first = np.ones(len(k), dtype=bool)
    first[1:] = k[1:] != k[:-1]
    ranges[k[first]] = t[first]
    which[k[first]] = idx[first]
    where[k[first]] = np.clip(u[first], 0.0, 1.0)
    return ranges, which, where


class Camera:
    """A panoramic camera in one world.

    ``Camera(world, appearance=None, config=CameraConfig(), seed=0)``: the
    appearance defaults to ``Appearance.for_world(world, seed)``; the noise
    generator is seeded with ``seed`` too, so the same seed and the same
    sequence of renders give the same images.
    """

    def __init__(self, world, appearance: Appearance | None = None,
                 config: CameraConfig = CameraConfig(), seed: int = 0):
        if config.width < 8 or config.height < 4:
            raise ValueError(f"camera image too small: {config.width} x {config.height}")
        if not 0 < config.camera_height < config.wall_height:
            raise ValueError(f"camera height {config.camera_height} m must lie between the floor "
                             f"and the ceiling ({config.wall_height} m)")
        self.world = world
        self.config = config
        self.appearance = appearance if appearance is not None else Appearance.for_world(world, seed)
        walls = as_segments(world.walls)
        if len(self.appearance.surface) != len(walls):
            raise ValueError(f"appearance has {len(self.appearance.surface)} segments, "
                             f"the world {len(walls)}")
        self.walls = walls
        self.rng = np.random.default_rng(seed)
        self.bearings = column_bearings(config.width)
        self.tangents = row_tangents(config)
        self.lambert = surface_lambert(walls, self.appearance.surface, config.light_azimuth)
        decs = self.appearance.decorations
        self._dec_surface = np.array([d.surface for d in decs], dtype=np.int64)

    def cast(self, pose: Sequence[float]) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Per column: range (metres), segment hit (-1: none) and its parameter along the segment."""
        x, y, theta = float(pose[0]), float(pose[1]), float(pose[2])
        w = self.config.width
        step = TAU / w
        start = theta + self.bearings[-1]            # the last column has the smallest bearing
        r, seg, u = cast_panorama((x, y), start, step, w, self.walls, self.config.max_range)
        return r[::-1], seg[::-1], u[::-1]

    def render(self, pose: Sequence[float], brightness: float | None = None,
               noise: float | None = None) -> Panorama:
        """The panorama at ``pose`` (x, y metres; theta radians), with the configured
        brightness and noise unless given here."""
        cfg = self.config
        gain = cfg.brightness if brightness is None else float(brightness)
        sigma = cfg.noise if noise is None else float(noise)
        if gain < 0 or sigma < 0:
            raise ValueError(f"brightness and noise must be non-negative, got {gain}, {sigma}")
        ranges, seg, u = self.cast(pose)
        hit = seg >= 0
        app = self.appearance
        surf = np.where(hit, app.surface[np.maximum(seg, 0)], -1)
        s = np.where(hit, app.s_start[np.maximum(seg, 0)] + u * app.s_step[np.maximum(seg, 0)], 0.0)
        d = np.where(hit, ranges, np.inf)
        z = cfg.camera_height + self.tangents[:, None] * d[None, :]       # height seen on the wall
        albedo = self._wall_albedo(surf, s, z)
        rip = app.ripple[np.maximum(surf, 0)]
        ripple = 1.0 + rip[:, 0] * np.sin(TAU * s / rip[:, 1] + rip[:, 2])
        shade = np.where(hit, ripple * self.lambert[np.maximum(surf, 0)] / (1.0 + d / cfg.attenuation), 0.0)
        img = albedo * shade[None, :, None]
        self._floor_and_ceiling(img, z)
        img *= 255.0 * gain
        if sigma > 0:
            img += self.rng.normal(0.0, sigma, img.shape)
        image = np.clip(img + 0.5, 0, 255).astype(np.uint8)
        return Panorama(image, self.bearings.copy(), ranges, surf, Pose(*map(float, pose[:3])))

    def _wall_albedo(self, surf: np.ndarray, s: np.ndarray, z: np.ndarray) -> np.ndarray:
        """(H, W, 3) paint colour where each pixel's ray meets a wall, decorations included."""
        app = self.appearance
        albedo = np.broadcast_to(app.colours[np.maximum(surf, 0)][None, :, :],
                                 (self.config.height, len(surf), 3)).copy()
        if len(self._dec_surface) == 0:
            return albedo
        visible = np.flatnonzero(np.isin(self._dec_surface, surf[surf >= 0]))
        for i in visible:
            dec = app.decorations[i]
            cols = np.flatnonzero((surf == dec.surface) & (s >= dec.s0) & (s <= dec.s1))
            if len(cols) == 0:
                continue
            zc = z[:, cols]
            rows, sub = np.nonzero((zc >= dec.z0) & (zc <= dec.z1))
            albedo[rows, cols[sub]] = dec.colour
        return albedo

    def _floor_and_ceiling(self, img: np.ndarray, z: np.ndarray) -> None:
        """Paint the pixels above the wall (ceiling) and below it (floor) in place."""
        cfg = self.config
        tan = self.tangents[:, None]
        above = z > cfg.wall_height
        below = z < 0.0
        with np.errstate(divide="ignore"):
            ceiling_dist = np.broadcast_to((cfg.wall_height - cfg.camera_height) / np.abs(tan), z.shape)
            floor_dist = np.broadcast_to(cfg.camera_height / np.abs(tan), z.shape)
        ceiling = 0.92 / (1.0 + ceiling_dist / cfg.attenuation)
        floor = 0.42 / (1.0 + floor_dist / cfg.attenuation)
        img[above] = ceiling[above][:, None] * np.array([1.0, 1.0, 0.97])
        img[below] = floor[below][:, None] * np.array([0.9, 0.85, 0.8])


DEFAULTS = CameraConfig._field_defaults


def surface_lambert(walls: np.ndarray, surface: np.ndarray, light_azimuth: float) -> np.ndarray:
    """Flat Lambertian shading factor per surface, 0.55..1: ``0.55 + 0.45 |cos|`` of the
    angle between the light and the surface's length-weighted mean normal (a
    round wall of many segments is shaded as one, so its facets make no edges)."""
    normal = np.arctan2(walls[:, 3] - walls[:, 1], walls[:, 2] - walls[:, 0]) + math.pi / 2
    per_seg = 0.55 + 0.45 * np.abs(np.cos(normal - light_azimuth))
    length = np.hypot(walls[:, 2] - walls[:, 0], walls[:, 3] - walls[:, 1])
    count = int(surface.max()) + 1 if len(surface) else 0
    total = np.bincount(surface, weights=per_seg * length, minlength=count)
    weight = np.bincount(surface, weights=length, minlength=count)
    return total / np.maximum(weight, 1e-12)


def write_png(path: str, image: np.ndarray) -> str:
    """Write an RGB (or grey) uint8 image as PNG; returns ``path``."""
    arr = np.asarray(image)
    if arr.ndim == 3:
        arr = cv2.cvtColor(arr, cv2.COLOR_RGB2BGR)
    if not cv2.imwrite(path, arr):
        raise ValueError(f"could not write {path}")
    return path


#: Largest panorama side (pixels) the command line renders.
MAX_SIDE_PX = 4096


def _bad_camera_args(args: argparse.Namespace) -> str | None:
    """What is wrong with the command line's numbers, or None."""
    for key in ("width", "height"):
        if not 1 <= getattr(args, key) <= MAX_SIDE_PX:
            return f"--{key} {getattr(args, key)}: a panorama side is 1..{MAX_SIDE_PX} pixels"
    for key in ("noise", "brightness"):
        value = getattr(args, key)
        if not (math.isfinite(value) and value >= 0):
            return f"--{key} {value}: not a finite number >= 0"
    if args.pose is not None and not all(map(math.isfinite, args.pose)):
        return f"--pose {' '.join(map(str, args.pose))}: not finite numbers"
    return None


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m sim.camera", description="Write a panorama PNG.")
    ap.add_argument("world")
    ap.add_argument("out")
    where = ap.add_mutually_exclusive_group()
    where.add_argument("--place", type=int, help="a ground-truth place id (facing the start heading)")
    where.add_argument("--pose", type=float, nargs=3, metavar=("X", "Y", "THETA"))
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--noise", type=float, default=DEFAULTS["noise"])
    ap.add_argument("--brightness", type=float, default=DEFAULTS["brightness"])
    ap.add_argument("--width", type=int, default=DEFAULTS["width"])
    ap.add_argument("--height", type=int, default=DEFAULTS["height"])
    args = ap.parse_args(argv)
    problem = _bad_camera_args(args) or output_png_problem(args.out)
    if problem:
        ap.error(problem)
    world = load_or_report(args.world)
    if world is None:
        return 2
    pose = world.start
    if args.pose is not None:
        pose = Pose(*args.pose)
    elif args.place is not None:
        if world.truth is None or not 0 <= args.place < len(world.truth.places):
            print(f"no place {args.place} in {world.name}", file=sys.stderr)
            return 2
        p = world.truth.places[args.place]
        pose = Pose(p.x, p.y, world.start.theta)
    cfg = CameraConfig(width=args.width, height=args.height, noise=args.noise, brightness=args.brightness)
    pano = Camera(world, config=cfg, seed=args.seed).render(pose)
    write_png(args.out, pano.image)
    print(f"wrote {args.out}: {world.name} at ({pose.x:.2f}, {pose.y:.2f}, {pose.theta:.2f}), "
          f"{cfg.width} x {cfg.height}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
