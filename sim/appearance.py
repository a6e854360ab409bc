"""Wall appearance for the panoramic camera: colours, 1-D textures, doors and posters.

The camera (:mod:`sim.camera`) needs to know what a wall *looks like* where a
ray meets it. A :class:`World` has geometry only, so the appearance is a
separate value attached to it: ``Appearance.for_world(world, seed)`` draws,
deterministically from the seed,

* **surfaces**: wall segments that continue each other (they share an end
  point with no other segment there and turn by less than
  ``max_turn`` radians, so a straight wall cut into pieces by the free-space
  union, or the 48 edges of a round atrium, are one surface) get one base
  colour and one arc-length coordinate ``s`` (metres along the surface);
* a **1-D texture** per surface: a gentle sinusoidal brightness ripple along
  ``s`` (a few per cent, wavelength 0.6..2.5 m), too smooth to make edges;
* **doors** (a wooden leaf 0.9 m wide and 2.05 m tall inside a darker frame
  0.07 m wide) and **posters** (0.4..1.0 m wide, 0.5..0.9 m tall, hung with
  their bottom 0.9..1.4 m above the floor, in saturated colours) on the
  longer surfaces, never overlapping a surface end or each other.

Vertical edges in the camera's panorama then come from what the omnidirectional
paper (paper 002, section 3) names as a building's vertical edges: "door-posts,
corners between two walls, the lateral edges of furniture" (posters here).

Everything is in metres; colours are RGB floats in 0..1.
"""
from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

#: Door leaf width, leaf height and frame width (metres).
DOOR_WIDTH, DOOR_HEIGHT, FRAME_WIDTH = 0.9, 2.05, 0.07


class Decoration(NamedTuple):
    """A coloured rectangle on a surface: ``s0..s1`` along it, ``z0..z1`` above the floor (metres)."""

    surface: int
    s0: float
    s1: float
    z0: float
    z1: float
    colour: tuple[float, float, float]
    kind: str  # "door-frame" | "door" | "poster"


class Appearance(NamedTuple):
    """What every wall segment of one world looks like.

    Per segment (arrays of the world's wall count): ``surface`` (surface id),
    ``s_start`` and ``s_step`` (arc length at the segment's first end point
    and its signed length, so a point at parameter u in 0..1 along the
    segment is at ``s_start + u * s_step`` on its surface). Per surface:
    ``colours`` (S, 3), ``ripple`` (S, 3: amplitude, wavelength in metres,
    phase). ``decorations`` in drawing order (frames before their doors).
    """

    surface: np.ndarray
    s_start: np.ndarray
    s_step: np.ndarray
    colours: np.ndarray
    ripple: np.ndarray
    decorations: tuple[Decoration, ...]
    seed: int

    @classmethod
    def for_world(cls, world, seed: int = 0, door_every: float = 9.0, poster_every: float = 5.0,
                  max_turn: float = math.radians(20.0)) -> "Appearance":
        """Appearance for ``world`` (anything with a ``walls`` (N, 4) array), drawn from ``seed``.

        On average one door per ``door_every`` metres and one poster per
        ``poster_every`` metres of surface (surfaces shorter than 1.5 m get
        none). The same world and seed always give the same appearance.
        """
        if door_every <= 0 or poster_every <= 0:
            raise ValueError(f"door_every and poster_every must be positive, got {door_every}, {poster_every}")
        walls = np.asarray(world.walls, dtype=float).reshape(-1, 4)
        surface, s_start, s_step, lengths = surfaces_of(walls, max_turn)
        rng = np.random.default_rng(seed)
        n_surf = len(lengths)
        colours = pastel_colours(rng, n_surf)
        ripple = np.stack([rng.uniform(0.02, 0.05, n_surf), rng.uniform(0.6, 2.5, n_surf),
                           rng.uniform(0.0, 2 * math.pi, n_surf)], axis=1) if n_surf else np.zeros((0, 3))
        decorations: list[Decoration] = []
        for sid, length in enumerate(lengths):
            decorations.extend(decorate_surface(rng, sid, float(length), door_every, poster_every))
        return cls(surface, s_start, s_step, colours, ripple, tuple(decorations), int(seed))

    @property
    def num_surfaces(self) -> int:
        return len(self.colours)


def pastel_colours(rng: np.random.Generator, count: int) -> np.ndarray:
    """``count`` light wall colours (RGB in 0..1): off-whites, creams, light greys and pale tints."""
    base = rng.uniform(0.62, 0.9, size=(count, 1))
    tint = rng.uniform(-0.12, 0.12, size=(count, 3))
    return np.clip(base + tint, 0.0, 1.0)


def decorate_surface(rng: np.random.Generator, sid: int, length: float, door_every: float,
                     poster_every: float) -> list[Decoration]:
    """Doors and posters on one surface of ``length`` metres, placed without overlap,
    at least 0.3 m from its ends (a corner)."""
    if length < 1.5:
        return []
    out: list[Decoration] = []
    taken: list[tuple[float, float]] = []
    margin = 0.3

    def place(width: float) -> float | None:
        for _ in range(20):
            s0 = rng.uniform(margin, length - margin - width) if length - 2 * margin > width else None
            if s0 is None:
                return None
            if all(s0 + width + 0.2 < a or s0 > b + 0.2 for a, b in taken):
                taken.append((s0, s0 + width))
                return s0
        return None

    for _ in range(rng.poisson(length / door_every)):
        s0 = place(DOOR_WIDTH + 2 * FRAME_WIDTH)
        if s0 is None:
            continue
        wood = tuple(float(v) for v in np.clip(np.array([0.55, 0.36, 0.2]) * rng.uniform(0.7, 1.2), 0, 1))
        frame = tuple(float(v) for v in np.clip(np.array([0.3, 0.25, 0.22]) * rng.uniform(0.6, 1.3), 0, 1))
        out.append(Decoration(sid, s0, s0 + DOOR_WIDTH + 2 * FRAME_WIDTH, 0.0, DOOR_HEIGHT + FRAME_WIDTH,
                              frame, "door-frame"))
        out.append(Decoration(sid, s0 + FRAME_WIDTH, s0 + FRAME_WIDTH + DOOR_WIDTH, 0.0, DOOR_HEIGHT,
                              wood, "door"))
    for _ in range(rng.poisson(length / poster_every)):
        width = float(rng.uniform(0.4, 1.0))
        s0 = place(width)
        if s0 is None:
            continue
        z0 = float(rng.uniform(0.9, 1.4))
        colour = tuple(float(v) for v in rng.uniform(0.05, 0.95, 3))
        out.append(Decoration(sid, s0, s0 + width, z0, z0 + float(rng.uniform(0.5, 0.9)), colour, "poster"))
    return out


def surfaces_of(walls: np.ndarray, max_turn: float) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Group wall segments into surfaces and give each segment its arc length on its surface.

    First, segments on one line whose extents overlap or touch (to 0.1 mm; the
    free-space union leaves such pieces, some overlapping) form one straight
    surface, measured along the line. Then single-segment surfaces that share
    an end point (no third segment there) and turn by less than ``max_turn``
    (a polygonal round wall) are chained into one curved surface, measured by
    arc length. Returns per segment ``surface``, ``s_start``, ``s_step`` and per
    surface its length.
    """
    walls = np.asarray(walls, dtype=float).reshape(-1, 4)
    n = len(walls)
    surface, s_start, s_step, lengths = straight_surfaces(walls)
    chain_curved_surfaces(walls, max_turn, surface, s_start, s_step, lengths)
    # renumber surfaces densely, in order of first segment
    _, first, dense = np.unique(surface, return_index=True, return_inverse=True)
    order = np.argsort(np.argsort(first))
    surface = order[dense].reshape(n) if n else surface
    ids = np.unique(surface)
    new_len = np.zeros(len(ids))
    for sid in ids:
        members = surface == sid
        lo = np.minimum(s_start[members], s_start[members] + s_step[members]).min()
        s_start[members] -= lo
        new_len[sid] = np.maximum(s_start[members], s_start[members] + s_step[members]).max()
    return surface, s_start, s_step, new_len


def straight_surfaces(walls: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, list[float]]:
    """Surfaces made of collinear segments whose extents overlap or touch; s along the line."""
    n = len(walls)
    dx, dy = walls[:, 2] - walls[:, 0], walls[:, 3] - walls[:, 1]
    phi = np.arctan2(dy, dx) % math.pi
    phi = np.where(phi > math.pi - 5e-5, 0.0, phi)                 # 0 and pi are one direction
    ux, uy = np.cos(phi), np.sin(phi)
    rho = -uy * walls[:, 0] + ux * walls[:, 1]
    a = ux * walls[:, 0] + uy * walls[:, 1]
    b = ux * walls[:, 2] + uy * walls[:, 3]
    lines: dict[tuple[int, int], list[int]] = {}
    for i in range(n):
        lines.setdefault((int(round(phi[i] / 1e-4)), int(round(rho[i] / 1e-4))), []).append(i)
    surface = np.zeros(n, dtype=np.int64)
    s_start, s_step = np.zeros(n), np.zeros(n)
    lengths: list[float] = []
    for members in lines.values():
        members.sort(key=lambda i: min(a[i], b[i]))
        reach = -math.inf
        origin = 0.0
        for i in members:
            lo, hi = min(a[i], b[i]), max(a[i], b[i])
            if lo > reach + 1e-4:                    # a gap: a new surface on this line
                lengths.append(0.0)
                origin = lo
            sid = len(lengths) - 1
            reach = max(reach, hi) if lo <= reach + 1e-4 else hi
            surface[i] = sid
            s_start[i] = a[i] - origin
            s_step[i] = b[i] - a[i]
            lengths[sid] = max(lengths[sid], hi - origin)
    return surface, s_start, s_step, lengths


def chain_curved_surfaces(walls: np.ndarray, max_turn: float, surface: np.ndarray, s_start: np.ndarray,
                          s_step: np.ndarray, lengths: list[float]) -> None:
    """Join single-segment surfaces that meet end to end at a gentle turn into one
    surface measured by arc length (in place)."""
    n = len(walls)
    counts = np.bincount(surface, minlength=len(lengths))
    single = counts[surface] == 1
    keys = np.round(walls.reshape(n * 2, 2) / 1e-4).astype(np.int64)
    ends: dict[tuple[int, int], list[int]] = {}
    for i, key in enumerate(map(tuple, keys)):
        ends.setdefault(key, []).append(i)          # i = 2 * segment + end (0: first point)
    direction = np.arctan2(walls[:, 3] - walls[:, 1], walls[:, 2] - walls[:, 0])
    neighbour = -np.ones((n, 2), dtype=np.int64)
    for members in ends.values():
        if len(members) != 2:
            continue
        e, f = members
        sa, sb = e // 2, f // 2
        if sa == sb or not (single[sa] and single[sb]):
            continue
        turn = abs((direction[sa] - direction[sb] + math.pi / 2) % math.pi - math.pi / 2)
        if 1e-3 < turn < max_turn:
            neighbour[sa, e % 2] = f
            neighbour[sb, f % 2] = e
    seg_len = np.hypot(walls[:, 2] - walls[:, 0], walls[:, 3] - walls[:, 1])
    done = np.zeros(n, dtype=bool)
    linked = (neighbour >= 0).any(axis=1)
    order = [i for i in range(n) if linked[i] and (neighbour[i] < 0).any()] + \
        [i for i in range(n) if linked[i]]
    for first in order:
        if done[first]:
            continue
        sid = int(surface[first])
        seg, entry = first, (0 if neighbour[first, 0] < 0 or neighbour[first, 1] >= 0 else 1)
        s = 0.0
        while seg >= 0 and not done[seg]:
            done[seg] = True
            surface[seg] = sid
            forward = entry == 0                     # entered at its first point: runs forward
            s_start[seg] = s if forward else s + seg_len[seg]
            s_step[seg] = seg_len[seg] if forward else -seg_len[seg]
            s += seg_len[seg]
            nxt = neighbour[seg, 1 - entry]
            if nxt < 0:
                break
            seg, entry = int(nxt // 2), int(nxt % 2)
        lengths[sid] = s
