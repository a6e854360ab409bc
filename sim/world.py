"""Worlds: static wall geometry in metres, a start pose, optional ground truth.

A :class:`World` holds its walls as an ``(N, 4)`` segment array, a grid index
over them for the range finder, and (built on first use) a pymunk space with
the walls as static segment shapes for the robot to bump into. ``glass``
(optional, same shape) are walls the laser does not see but the robot
bumps into (glass fronts of rooms); the ground truth counts them as walls.

Worlds come from the built-in library (:mod:`sim.worlds`), from a JSON world
file (:meth:`World.load`, format in ``sim/README.md``) or from a ROS
map_server occupancy grid (:meth:`World.from_ros_map`).

``python -m sim.world FILE`` prints a summary of a world file or ROS map.
"""
from __future__ import annotations

import json
import math
import os
import sys
from dataclasses import dataclass, field
from typing import Sequence

import cv2
import numpy as np
import pymunk

from .geometry import (
    Pose,
    SegmentIndex,
    as_segments,
    cast_rays,
    point_segment_distance,
    polygon_edges,
    union_boundary,
)
from .mapfile import read_map_image, read_map_yaml, read_pgm  # noqa: F401 (re-exported)
from .truth import GroundTruth
from .worldfile import WorldFileError, check_walls, check_world_dict

FORMAT = "ssh-sim-world/1"
#: Collision category of walls (robots collide with walls, not with each other).
WALL_CATEGORY = 0b01


@dataclass
class World:
    name: str
    walls: np.ndarray
    start: Pose = Pose(0.0, 0.0, 0.0)
    truth: GroundTruth | None = None
    meta: dict = field(default_factory=dict)
    glass: np.ndarray | None = None

    def __post_init__(self):
        self.walls = as_segments(self.walls)
        self.glass = as_segments(self.glass if self.glass is not None else [])
        self.start = Pose(*map(float, self.start))
        self.index = SegmentIndex(self.walls)

    # ---- geometry -----------------------------------------------------------------
    @property
    def bounds(self) -> tuple[float, float, float, float]:
        """(xmin, ymin, xmax, ymax) of the walls."""
        w = self.walls
        if len(w) == 0:
            return (-1.0, -1.0, 1.0, 1.0)
        xs, ys = w[:, [0, 2]], w[:, [1, 3]]
        return (float(xs.min()), float(ys.min()), float(xs.max()), float(ys.max()))

    def near(self, x: float, y: float, radius: float) -> np.ndarray:
        """Walls that may lie within ``radius`` of (x, y) (a superset)."""
        return self.walls[self.index.near(x, y, radius)]

    def clearance(self, x: float, y: float, reach: float = 8.0) -> float:
        """Distance from (x, y) to the nearest wall (inf beyond ``reach``)."""
        d = float(point_segment_distance(np.array([[x, y]]), self.near(x, y, reach))[0])
        return d if d <= reach else math.inf

    def is_free(self, x: float, y: float, radius: float = 0.25) -> bool:
        """Whether a disc of ``radius`` at (x, y) touches no wall and lies inside
        the walls (a ray in each of four directions meets a wall)."""
        if self.clearance(x, y, reach=radius + 1.0) <= radius:
            return False
        rays = cast_rays((x, y), np.arange(4) * math.pi / 2, self.walls)
        return bool(np.all(np.isfinite(rays)))

    def make_space(self) -> pymunk.Space:
        """A new pymunk space holding the walls as static segments (no gravity).
        Each robot gets its own unless robots are meant to meet (pass one space)."""
        space = pymunk.Space()
        space.gravity = (0.0, 0.0)
        space.collision_slop = 0.005
        body = space.static_body
        shapes = []
        for x1, y1, x2, y2 in np.concatenate([self.walls, self.glass]):
            s = pymunk.Segment(body, (x1, y1), (x2, y2), 0.01)
            s.friction = 0.0
            s.elasticity = 0.0
            s.filter = pymunk.ShapeFilter(categories=WALL_CATEGORY)
            shapes.append(s)
        space.add(*shapes)
        return space

    # ---- files --------------------------------------------------------------------
    def to_dict(self) -> dict:
        data = {"format": FORMAT, "name": self.name,
                "walls": [[round(float(v), 6) for v in s] for s in self.walls],
                "start": [float(v) for v in self.start]}
        if self.meta:
            data["meta"] = self.meta
        if len(self.glass):
            data["glass"] = [[round(float(v), 6) for v in s] for s in self.glass]
        if self.truth is not None:
            data["truth"] = self.truth.to_dict()
        return data

    @classmethod
    def from_dict(cls, data: dict, name: str | None = None) -> "World":
        """A world from a world document (``sim/README.md``); ValueError naming
        the key when the document is not one (:func:`sim.worldfile.check_world_dict`)."""
        check_world_dict(data)
        walls: list = [list(map(float, s)) for s in data.get("walls") or []]
        for chain in data.get("polylines") or []:
            pts = np.asarray(chain, dtype=float)
            walls.extend(np.concatenate([pts[:-1], pts[1:]], axis=1).tolist())
        for poly in data.get("polygons") or []:
            walls.extend(polygon_edges(np.asarray(poly, dtype=float)).tolist())
        if data.get("free"):
            walls.extend(union_boundary([np.asarray(p, dtype=float) for p in data["free"]]).tolist())
        segments = as_segments(walls)
        check_walls(segments)
        truth = GroundTruth.from_dict(data["truth"]) if data.get("truth") else None
        start = data.get("start", [0.0, 0.0, 0.0])
        if len(start) == 2:
            start = [*start, 0.0]
        return cls(name or data.get("name", "world"), segments, Pose(*start), truth,
                   dict(data.get("meta") or {}), as_segments(data.get("glass") or []))

    def save(self, path: str) -> None:
        with open(path, "w") as fh:
            json.dump(self.to_dict(), fh, indent=None, separators=(",", ":"))
            fh.write("\n")

    @classmethod
    def load(cls, path: str) -> "World":
        """A world from a JSON world file or a ROS map_server YAML; a file that is
        not one raises :class:`WorldFileError` naming it (and the line, for JSON
        syntax errors and YAML values)."""
        if path.endswith((".yaml", ".yml")):
            return cls.from_ros_map(path)
        try:
            with open(path, encoding="utf-8") as fh:
                data = json.load(fh)
        except json.JSONDecodeError as exc:
            raise WorldFileError(f"{path}:{exc.lineno}: not JSON ({exc.msg})") from None
        except UnicodeDecodeError as exc:
            raise WorldFileError(f"{path}: not UTF-8 text (byte {exc.start})") from None
        except (OSError, RecursionError) as exc:
            what = exc.strerror if isinstance(exc, OSError) and exc.strerror else "nested too deeply"
            raise WorldFileError(f"{path}: cannot read a world ({what})") from None
        try:
            return cls.from_dict(data, name=None)
        except ValueError as exc:
            raise WorldFileError(f"{path}: {exc}") from None

    @classmethod
    def from_ros_map(cls, yaml_path: str, start: Sequence[float] | None = None,
                     unknown_is_wall: bool = True) -> "World":
        """A world from a ROS map_server occupancy grid (PGM + YAML).

        Cells with occupancy probability above ``occupied_thresh`` are walls,
        and so (with ``unknown_is_wall``, the default) are the unknown cells
        between the two thresholds: many real maps (Willow Garage's) draw
        their walls mostly in the unknown grey, and a robot must not drive
        off into unmapped space. The boundary of the wall cells becomes wall
        segments, runs of cell edges merged into one segment per row or
        column run. The start pose (unless given) is the free cell farthest
        from any non-free cell, facing +x.
        """
        meta = read_map_yaml(yaml_path)
        image = os.path.join(os.path.dirname(os.path.abspath(yaml_path)), str(meta["image"]))
        pix = read_map_image(image).astype(float)
        prob = pix / 255.0 if int(meta.get("negate", 0)) else (255.0 - pix) / 255.0
        occupied = prob > float(meta.get("occupied_thresh", 0.65))
        free = prob < float(meta.get("free_thresh", 0.196))
        res = float(meta["resolution"])
        ox, oy = float(meta["origin"][0]), float(meta["origin"][1])
        walls = grid_walls(~free if unknown_is_wall else occupied, res, ox, oy)
        try:
            check_walls(walls)
        except ValueError as exc:
            raise WorldFileError(f"{yaml_path}: {exc} (resolution {res:g}, origin {ox:g}, {oy:g})") from None
        if start is None:
            if not free.any():
                raise WorldFileError(f"{image}: the map has no free cell to start in")
            start = _farthest_free(free, res, ox, oy)
        name = os.path.splitext(os.path.basename(image))[0]
        if name == "map":
            name = os.path.basename(os.path.dirname(os.path.abspath(yaml_path)))
        return cls(name, walls, Pose(*start), None,
                   {"source": os.path.basename(yaml_path), "resolution": res})


def grid_walls(occupied: np.ndarray, res: float, ox: float, oy: float) -> np.ndarray:
    """Wall segments along the boundary of the occupied cells of a grid
    (row 0 at the top, as in an image; cell (r, c) spans x in
    [ox + c res, ox + (c+1) res], y in [oy + (H-1-r) res, oy + (H-r) res])."""
    occ = np.asarray(occupied, dtype=bool)
    h, w = occ.shape
    pad = np.zeros((h + 2, w + 2), dtype=bool)
    pad[1:-1, 1:-1] = occ
    segs: list[np.ndarray] = []
    # horizontal edges: between padded rows i and i+1 (grid rows i-1 and i)
    diff_h = pad[:-1, 1:-1] != pad[1:, 1:-1]            # (h+1, w)
    for i in np.flatnonzero(diff_h.any(axis=1)):
        s, e = _runs(diff_h[i])
        y = oy + (h - i) * res
        segs.append(np.stack([ox + s * res, np.full(len(s), y), ox + e * res, np.full(len(s), y)], axis=1))
    diff_v = pad[1:-1, :-1] != pad[1:-1, 1:]             # (h, w+1)
    for j in np.flatnonzero(diff_v.any(axis=0)):
        s, e = _runs(diff_v[:, j])
        x = ox + j * res
        segs.append(np.stack([np.full(len(s), x), oy + (h - s) * res, np.full(len(s), x), oy + (h - e) * res],
                             axis=1))
    return np.concatenate(segs) if segs else np.zeros((0, 4))


def _runs(mask: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Starts and (exclusive) ends of the runs of True in a 1-D mask."""
    m = np.concatenate([[False], mask, [False]]).astype(np.int8)
    d = np.diff(m)
    return np.flatnonzero(d == 1), np.flatnonzero(d == -1)


def _farthest_free(free: np.ndarray, res: float, ox: float, oy: float) -> tuple[float, float, float]:
    dist = cv2.distanceTransform(free.astype(np.uint8), cv2.DIST_L2, 5)
    r, c = np.unravel_index(int(np.argmax(dist)), dist.shape)
    h = free.shape[0]
    return (ox + (c + 0.5) * res, oy + (h - 1 - r + 0.5) * res, 0.0)


def main(argv: list[str] | None = None) -> int:
    args = sys.argv[1:] if argv is None else argv
    if not args:
        print("usage: python -m sim.world FILE.json|MAP.yaml (built-in worlds: python -m sim.worlds NAME)",
              file=sys.stderr)
        return 2
    try:
        w = World.load(args[0])
    except WorldFileError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    xmin, ymin, xmax, ymax = w.bounds
    print(f"{w.name}: {len(w.walls)} walls, bounds x {xmin:.2f}..{xmax:.2f} y {ymin:.2f}..{ymax:.2f}, "
          f"start ({w.start.x:.2f}, {w.start.y:.2f}, {math.degrees(w.start.theta):.0f} deg)")
    if w.truth:
        print(f"truth: {len(w.truth.places)} places, {w.truth.num_paths()} paths, "
              f"{w.truth.num_segments()} segments")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
