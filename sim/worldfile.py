"""Checks of world files: the JSON world format and whether a world can be explored.

Every bad world file ends in one :class:`WorldFileError` whose message names
the file and what is wrong ("FILE: walls[3]: not 4 numbers"), so that the
command lines print one line and exit 2 instead of a traceback or a run that
fails seconds later with "perception finds no place".

Two levels:

- :func:`check_world_dict` (the format: required keys, types, finite numbers,
  coordinates within :data:`COORD_LIMIT_M`, a ground truth that refers only to
  places and dstates it has), called by :meth:`sim.world.World.load`;
- :func:`check_explorable` (walls exist, the start pose is finite, clear of
  every wall by the robot's radius and enclosed by walls), called by
  :func:`sim.worlds.load` for the worlds a robot is to explore.
"""
from __future__ import annotations

import math
import os
from typing import Any

import numpy as np

from .geometry import cast_rays

#: Largest coordinate magnitude (metres) a world may use: a building is far
#: smaller, and beyond it the physics and the wall index lose precision.
COORD_LIMIT_M = 1.0e6
#: The simulated robot's radius (``sim.robot.Robot``'s default): the start
#: pose must be at least this far from every wall.
ROBOT_RADIUS_M = 0.25
#: Control-law names a ground-truth dstate may carry (SPEC section 1).
LAWS = ("midline", "leftwall", "rightwall", "deadend", "none")


class WorldFileError(ValueError):
    """A world file (JSON, ROS map YAML or its image) that cannot be used;
    the message starts with the file name (and line, where there is one)."""


def is_number(value: Any) -> bool:
    """A JSON number (int or float, not a bool)."""
    return isinstance(value, (int, float)) and not isinstance(value, bool)


def finite(value: Any, where: str) -> float:
    """``value`` as a finite float within the coordinate limit, or ValueError naming ``where``."""
    if not is_number(value):
        raise ValueError(f"{where}: {value!r} is not a number")
    x = float(value)
    if not math.isfinite(x):
        raise ValueError(f"{where}: {value!r} is not a finite number")
    if abs(x) > COORD_LIMIT_M:
        raise ValueError(f"{where}: {x:g} lies beyond the {COORD_LIMIT_M:g} m a world may span")
    return x


def _list(value: Any, where: str, min_len: int = 0) -> list:
    if not isinstance(value, list):
        raise ValueError(f"{where}: expected a list, got {type(value).__name__}")
    if len(value) < min_len:
        raise ValueError(f"{where}: needs at least {min_len} entries, has {len(value)}")
    return value


def _numbers(value: Any, where: str, sizes: tuple[int, ...]) -> list[float]:
    """A list of ``sizes`` finite numbers."""
    items = _list(value, where)
    if len(items) not in sizes:
        raise ValueError(f"{where}: expected {' or '.join(map(str, sizes))} numbers, got {len(items)}")
    return [finite(v, f"{where}[{i}]") for i, v in enumerate(items)]


def _points(value: Any, where: str, min_len: int) -> None:
    for i, p in enumerate(_list(value, where, min_len)):
        _numbers(p, f"{where}[{i}]", (2,))


def check_world_dict(data: Any) -> None:
    """Raise ValueError (naming the key) unless ``data`` is a valid world document
    (``sim/README.md``, "World files"): an object whose shapes are lists of finite
    points, an optional start ``[x, y]`` or ``[x, y, theta]`` and optional truth."""
    if not isinstance(data, dict):
        raise ValueError(f"a world file holds a JSON object, not a {type(data).__name__}")
    for key in ("name", "format"):
        if key in data and not isinstance(data[key], str):
            raise ValueError(f"{key}: expected a string, got {type(data[key]).__name__}")
    for i, s in enumerate(_list(_present(data, "walls"), "walls")):
        _numbers(s, f"walls[{i}]", (4,))
    for key, min_len in (("polylines", 2), ("polygons", 3), ("free", 3)):
        for i, chain in enumerate(_list(_present(data, key), key)):
            _points(chain, f"{key}[{i}]", min_len)
            if key == "free":
                check_convex(np.asarray(chain, dtype=float), f"free[{i}]")
    if "start" in data:
        _numbers(data["start"], "start", (2, 3))
    if data.get("meta") is not None and not isinstance(data["meta"], dict):
        raise ValueError(f"meta: expected an object, got {type(data['meta']).__name__}")
    if data.get("truth") is not None:
        check_truth_dict(data["truth"])


def check_convex(poly: np.ndarray, where: str) -> None:
    """Raise ValueError unless ``poly`` is a convex polygon with edges of positive
    length and a positive area (free space is a union of convex pieces: another
    outline would give wrong walls without an error)."""
    edges = np.roll(poly, -1, axis=0) - poly
    lengths = np.hypot(edges[:, 0], edges[:, 1])
    if lengths.min() < 1e-6:
        raise ValueError(f"{where}: two consecutive corners coincide")
    cross = edges[:, 0] * np.roll(edges[:, 1], -1) - edges[:, 1] * np.roll(edges[:, 0], -1)
    scale = 1e-9 * float(lengths.max()) ** 2
    if not (np.all(cross >= -scale) or np.all(cross <= scale)) or abs(float(cross.sum())) <= scale:
        raise ValueError(f"{where}: not a convex polygon of positive area (free space is a union "
                         "of convex pieces)")


def _present(data: dict, key: str) -> Any:
    """``data[key]``, with an absent key or null read as an empty list."""
    value = data.get(key)
    return [] if value is None else value


def check_truth_dict(truth: Any) -> None:
    """Raise ValueError unless ``truth`` is a ground-truth object whose places are
    numbered 0.. in order, whose stars name known laws and partners, and whose
    segments join existing dstates."""
    if not isinstance(truth, dict):
        raise ValueError(f"truth: expected an object, got {type(truth).__name__}")
    places = _list(truth.get("places"), "truth.places")
    stars: list[int] = []
    for i, p in enumerate(places):
        where = f"truth.places[{i}]"
        if not isinstance(p, dict):
            raise ValueError(f"{where}: expected an object")
        if p.get("id") != i or isinstance(p.get("id"), bool):
            raise ValueError(f"{where}: id must be {i} (places are numbered in order)")
        finite(p.get("x"), f"{where}.x")
        finite(p.get("y"), f"{where}.y")
        star = _list(p.get("star"), f"{where}.star")
        for j, d in enumerate(star):
            _check_dstate(d, f"{where}.star[{j}]", len(star))
        stars.append(len(star))
    for k, s in enumerate(_list(truth.get("segments", []), "truth.segments")):
        where = f"truth.segments[{k}]"
        if not (isinstance(s, list) and len(s) == 4 and all(_is_int(v) for v in s)):
            raise ValueError(f"{where}: expected [place, dstate, place, dstate] integers")
        a, da, b, db = s
        for place, dstate in ((a, da), (b, db)):
            if not (0 <= place < len(stars) and 0 <= dstate < stars[place]):
                raise ValueError(f"{where}: no dstate {dstate} at place {place}")


def _is_int(value: Any) -> bool:
    return isinstance(value, int) and not isinstance(value, bool)


def _check_dstate(d: Any, where: str, size: int) -> None:
    if not isinstance(d, dict):
        raise ValueError(f"{where}: expected an object")
    finite(d.get("heading"), f"{where}.heading")
    if d.get("law") not in LAWS:
        raise ValueError(f"{where}.law: {d.get('law')!r} is not one of {', '.join(LAWS)}")
    r = d.get("reverse")
    if not (_is_int(r) and 0 <= r < size):
        raise ValueError(f"{where}.reverse: {r!r} is not a dstate of this star (0..{size - 1})")


def check_walls(walls: np.ndarray) -> None:
    """Raise ValueError unless every wall coordinate is finite and within the limit
    (walls computed from free polygons or a map grid, after loading)."""
    if walls.size and not np.all(np.isfinite(walls)):
        raise ValueError("a wall has a coordinate that is not a finite number")
    if walls.size and float(np.abs(walls).max()) > COORD_LIMIT_M:
        raise ValueError(f"a wall lies beyond the {COORD_LIMIT_M:g} m a world may span")


def check_explorable(world) -> None:
    """Raise ValueError unless a robot can start exploring ``world``: it has walls,
    and its start pose is finite, at least the robot's radius from every wall and
    enclosed (a ray in each of four directions meets a wall)."""
    if len(world.walls) == 0:
        raise ValueError("the world has no walls: there is nothing to perceive")
    check_walls(world.walls)
    x, y, theta = world.start
    if not all(math.isfinite(v) for v in (x, y, theta)):
        raise ValueError(f"start {tuple(world.start)} is not finite")
    clear = world.clearance(x, y, reach=ROBOT_RADIUS_M + 1.0)
    if clear <= ROBOT_RADIUS_M:
        raise ValueError(f"start ({x:g}, {y:g}) is {clear:.2f} m from a wall: the robot "
                         f"({ROBOT_RADIUS_M} m radius) does not fit there")
    rays = cast_rays((x, y), np.arange(4) * math.pi / 2, world.walls)
    if not np.all(np.isfinite(rays)):
        raise ValueError(f"start ({x:g}, {y:g}) is outside the walls (a ray from it meets no wall)")


def output_png_problem(path: str) -> str | None:
    """Why a picture cannot be written to ``path`` (checked before the work that
    draws it), or None: it must end in .png, lie in an existing writable folder
    and not be a folder itself."""
    folder = os.path.dirname(os.path.abspath(path))
    if not path.lower().endswith(".png"):
        return f"{path}: a picture is written as .png"
    if os.path.isdir(path):
        return f"{path}: is a folder, not a picture file"
    if not os.path.isdir(folder) or not os.access(folder, os.W_OK):
        return f"{path}: the folder {folder} does not exist or is not writable"
    return None
