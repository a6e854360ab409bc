"""Wild offices: random offices outside the comfort band the project was tuned in.

``wild_office(size, seed)`` (world name ``wild-office:SIZE:SEED``) builds a
random corridor network like :func:`sim.worlds.random_office`, but with
what real floors have and the tuned random offices avoid:

- corridor widths from 1.2 to 4 m (``WIDTHS``; above about 3 m the walls lie
  beyond the law rule's 1.5 m reach of the axis and the rule names the
  fragment ``none``: open space, by the same rule the robot uses);
- a lattice turned and sheared (rows and columns meet at 90 +- up to
  ``SHEAR_DEG`` degrees), its places moved off it by up to ``JITTER`` m, so
  corridors run diagonally, junctions meet at angles other than 90 degrees
  and corridors bend a little where they pass through a place; and some
  cells crossed by a diagonal corridor (sharp junctions);
- doors 0.7 to 1.4 m wide into rooms, and alcoves;
- open halls (``HALLS``: 6 to 8 m square, turned with the lattice) at some places;
- glass-fronted rooms: a room beside a corridor whose front is glass, a wall
  the robot bumps into and the laser sees through (``World.glass``);
- clutter: boxes against corridor walls and in hall corners;
- loops far larger than the 16 m LPM (lattice cells 10 to 15 m).

The ground truth is computed by the same rule as for every built-in world
(:func:`sim.truth.truth_from_graph` on the walls and the glass, both solid):
places are the nodes that are junctions, corners, dead ends or halls.
Junction angles are kept out of the band where that rule and perception
could disagree: at every place two corridors are either within
``PAIR_DEG`` degrees of opposite (one path continuing through the place,
which the truth is told with ``pair_tol``) or more than ``APART_DEG`` from
it, and no two corridors leave a place less than ``APART_DEG`` apart;
corridors that do not meet keep ``CLEARANCE`` m of solid wall between them.
A jitter draw that breaks this is drawn again (a bounded number of times,
then the places stay on the lattice).
"""
from __future__ import annotations

import math
import random

import numpy as np

from .corridors import boxes_within, corridor, tree_and_loops
from .geometry import TAU, Pose, point_segment_distance, polygon_edges, union_boundary
from .truth import outward_headings, truth_from_graph
from .world import World

#: Corridor widths (m), uniform.
WIDTHS = (1.2, 4.0)
#: Lattice spacing (m), uniform per row and column.
SPACING = (10.0, 15.0)
#: Largest shift (m) of a place off its lattice point, per coordinate.
JITTER = 0.6
#: Largest departure (degrees) of the lattice's columns from square to its rows.
SHEAR_DEG = 25.0
#: Degrees of margin a diagonal keeps from the angle rules before jitter.
MARGIN_DEG = 8.0
#: Two corridors within this many degrees of opposite continue through the place.
PAIR_DEG = 15.0
#: Otherwise two corridors at a place are more than this far from opposite, and apart.
APART_DEG = 40.0
#: Metres of wall between corridors that do not meet.
CLEARANCE = 1.5
#: Side of the square open halls (m), uniform (beyond 8 m the law rule's
#: support search from the hall's centre no longer reaches the corridors).
HALLS = (6.0, 8.0)
#: Door widths (m), uniform.
DOORS = (0.7, 1.4)
#: Jitter draws tried before the places stay on the lattice.
TRIES = 40


def _lattice(size: int, rng: random.Random) -> tuple[list[tuple[float, float]], float]:
    """Lattice points, row by row: random spacings along a turned row axis and
    a column axis sheared off the square; and the row axis' direction (rad)."""
    xs = np.concatenate([[0.0], np.cumsum([rng.uniform(*SPACING) for _ in range(size - 1)])])
    ys = np.concatenate([[0.0], np.cumsum([rng.uniform(*SPACING) for _ in range(size - 1)])])
    phi = rng.uniform(0.0, math.pi / 2)
    psi = phi + math.pi / 2 + math.radians(rng.uniform(-SHEAR_DEG, SHEAR_DEG))
    e1, e2 = (math.cos(phi), math.sin(phi)), (math.cos(psi), math.sin(psi))
    return [(float(xs[c] * e1[0] + ys[r] * e2[0]), float(xs[c] * e1[1] + ys[r] * e2[1]))
            for r in range(size) for c in range(size)], phi


def _choose_edges(size: int, lattice, rng: random.Random) -> list[tuple[int, int]]:
    """A random spanning tree of the lattice, a third of the other lattice
    edges (loops), and a diagonal across some cells (one per cell at most,
    kept only when it meets the angle rules with MARGIN_DEG to spare)."""
    chosen = tree_and_loops(size, rng)
    for r in range(size - 1):
        for c in range(size - 1):
            if rng.random() < 0.25:
                i = r * size + c
                diagonal = (i, i + size + 1) if rng.random() < 0.5 else (i + 1, i + size)
                if angles_ok(lattice, chosen + [diagonal], PAIR_DEG - MARGIN_DEG, APART_DEG + MARGIN_DEG):
                    chosen.append(diagonal)
    return chosen


def _contract(lattice, edges, halls) -> tuple[list[int], list[tuple[int, int]]]:
    """Drop the nodes a corridor runs straight through (not places); returns
    the kept lattice nodes and the edges between them (as kept indices)."""
    nbrs: dict[int, list[int]] = {i: [] for i in range(len(lattice))}
    for a, b in edges:
        nbrs[a].append(b)
        nbrs[b].append(a)

    def straight(i: int) -> bool:
        if len(nbrs[i]) != 2 or i in halls:
            return False
        (x, y), (ax, ay), (bx, by) = lattice[i], lattice[nbrs[i][0]], lattice[nbrs[i][1]]
        return abs((ax - x) * (by - y) - (ay - y) * (bx - x)) < 1e-9 and (ax - x) * (bx - x) < 0

    keep = [i for i in range(len(lattice)) if nbrs[i] and not straight(i)]
    index = {old: new for new, old in enumerate(keep)}
    out, seen = [], set()
    for a in keep:
        for nb in nbrs[a]:
            prev, cur = a, nb
            while cur not in index:
                prev, cur = cur, [n for n in nbrs[cur] if n != prev][0]
            key = tuple(sorted((a, cur)))
            if key not in seen:
                seen.add(key)
                out.append((index[a], index[cur]))
    return keep, out


def angles_ok(nodes, edges, pair_deg: float = PAIR_DEG, apart_deg: float = APART_DEG) -> bool:
    """Every place's corridors are paired (within ``pair_deg`` of opposite) or
    clearly apart (more than ``apart_deg`` from opposite and from each other)."""
    for hs in outward_headings(nodes, edges).values():
        for i in range(len(hs)):
            for j in range(i + 1, len(hs)):
                gap = abs((hs[i] - hs[j] + math.pi) % TAU - math.pi)   # 0..pi
                if gap < math.radians(apart_deg):
                    return False
                off = math.pi - gap                                    # from opposite
                if math.radians(pair_deg) <= off <= math.radians(apart_deg):
                    return False
    return True


def _clear(nodes, edges, widths) -> bool:
    """Corridors that share no place keep CLEARANCE m of wall between them."""
    for i, (a, b) in enumerate(edges):
        for j in range(i + 1, len(edges)):
            c, d = edges[j]
            if {a, b} & {c, d}:
                continue
            seg = np.array([[*nodes[c], *nodes[d]]])
            ends = np.array([nodes[a], nodes[b]])
            near = min(float(point_segment_distance(ends, seg).min()),
                       float(point_segment_distance(np.array([nodes[c], nodes[d]]),
                                                    np.array([[*nodes[a], *nodes[b]]])).min()))
            if _crosses(nodes[a], nodes[b], nodes[c], nodes[d]) or \
                    near < (widths[i] + widths[j]) / 2 + CLEARANCE:
                return False
    return True


def _crosses(p, q, r, s) -> bool:
    """Whether segments pq and rs properly intersect."""
    def side(a, b, c):
        return (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])
    return side(p, q, r) * side(p, q, s) < 0 and side(r, s, p) * side(r, s, q) < 0


def _jittered(base, edges, widths, rng: random.Random) -> list[tuple[float, float]]:
    """Places moved off the lattice within the angle and clearance rules
    (the lattice itself when no draw of TRIES keeps them)."""
    for _ in range(TRIES):
        nodes = [(x + rng.uniform(-JITTER, JITTER), y + rng.uniform(-JITTER, JITTER)) for x, y in base]
        if angles_ok(nodes, edges) and _clear(nodes, edges, widths):
            return nodes
    return list(base)


def _frame(a, b):
    """Unit vector along a -> b, its left normal, and the length."""
    (ax, ay), (bx, by) = a, b
    L = math.hypot(bx - ax, by - ay)
    u = np.array([(bx - ax) / L, (by - ay) / L])
    return u, np.array([-u[1], u[0]]), L


def _recess(a, b, t: float, side: int, half_width: float, opening: float, depth: float,
            room: tuple[float, float] | None = None, overlap: float = 0.05) -> list[np.ndarray]:
    """An opening in the wall of the corridor a -> b at ``t`` metres from a, on
    ``side`` (+1 left, -1 right), ``opening`` wide and ``depth`` deep, with an
    optional room (width along, depth across) behind it."""
    u, n, _ = _frame(a, b)
    mid = np.asarray(a, dtype=float) + t * u
    p0, p1 = mid + side * (half_width - overlap) * n, mid + side * (half_width + depth) * n
    polys = [corridor(p0, p1, opening, extend=0.0)]
    if room:
        rw, rd = room
        polys.append(corridor(p1 - side * overlap * n, p1 + side * rd * n, rw, extend=0.0))
    return polys


def _free_of(poly: np.ndarray, others: list[np.ndarray], margin: float = 0.4) -> bool:
    """A new opening or room keeps ``margin`` m from every other piece of free
    space but the corridor it opens from (bounding boxes: conservative)."""
    return not any(boxes_within(poly, p, margin) for p in others)


def _openings(nodes, edges, widths, free: list[np.ndarray], rng: random.Random):
    """Doors (0.7-1.4 m, some into rooms), alcoves and glass-fronted rooms along
    corridors, away from places; returns (free polygons, glass segments, kinds)."""
    extras: list[np.ndarray] = []
    glass: list[list[float]] = []
    kinds: list[str] = []
    for k, ((a, b), w) in enumerate(zip(edges, widths)):
        _, n, L = _frame(nodes[a], nodes[b])
        if L < 9.0 or rng.random() < 0.3:
            continue
        t = rng.uniform(4.5, L - 4.5)
        side = rng.choice([1, -1])
        kind = rng.choice(["door", "room", "alcove", "glass"])
        if kind == "door":
            polys = _recess(nodes[a], nodes[b], t, side, w / 2, rng.uniform(*DOORS), 0.15)
        elif kind == "room":
            polys = _recess(nodes[a], nodes[b], t, side, w / 2, rng.uniform(*DOORS), 0.3, room=(3.0, 3.0))
        elif kind == "alcove":
            polys = _recess(nodes[a], nodes[b], t, side, w / 2, 1.0, 0.6)
        else:   # a room open to the corridor over its whole 3 m front, closed by glass
            polys = _recess(nodes[a], nodes[b], t, side, w / 2, 3.0, 3.0)
        others = [p for j, p in enumerate(free) if j != k] + extras
        if not all(_free_of(p, others) for p in polys):
            continue
        extras += polys
        kinds.append(kind)
        if kind == "glass":
            u, n, _ = _frame(nodes[a], nodes[b])
            mid = np.asarray(nodes[a], dtype=float) + t * u + side * (w / 2) * n
            glass.append([*(mid - 1.5 * u), *(mid + 1.5 * u)])
    return extras, glass, kinds


def _box(cx: float, cy: float, half: float, angle: float) -> np.ndarray:
    c, s = math.cos(angle), math.sin(angle)
    corners = [(-half, -half), (half, -half), (half, half), (-half, half)]
    return np.array([[cx + c * x - s * y, cy + s * x + c * y] for x, y in corners])


def _clutter(nodes, edges, widths, halls: list[int], phi: float, rng: random.Random) -> list[np.ndarray]:
    """Boxes: against a wall of wide corridors (leaving at least 1.4 m to pass),
    4 m or more from the places, and in the corners of halls (turned by ``phi``),
    off the corridors' axes."""
    c, s = math.cos(phi), math.sin(phi)
    boxes = []
    for (a, b), w in zip(edges, widths):
        u, n, L = _frame(nodes[a], nodes[b])
        half = rng.uniform(0.15, 0.3)
        if w - 2 * half < 1.4 or L < 10.0 or rng.random() < 0.5:
            continue
        t = rng.uniform(4.0, L - 4.0)
        side = rng.choice([1, -1])
        centre = np.asarray(nodes[a], dtype=float) + t * u + side * (w / 2 - half - 0.05) * n
        boxes.append(_box(centre[0], centre[1], half, math.atan2(u[1], u[0])))
    for h in halls:
        x, y = nodes[h]
        for dx, dy in ((1, 1), (-1, 1), (1, -1), (-1, -1)):
            if rng.random() < 0.35:
                bx, by = x + dx * 2.0 * c - dy * 2.0 * s, y + dx * 2.0 * s + dy * 2.0 * c
                boxes.append(_box(bx, by, rng.uniform(0.2, 0.4), rng.uniform(0, math.pi)))
    return boxes


def wild_office(size: int = 3, seed: int = 0, max_width: float = WIDTHS[1]) -> World:
    """A wild office (see the module text): same size and seed, same world.
    ``max_width`` (m) caps the corridor widths (name ``wild-office:SIZE:SEED:W``
    when not the default 4 m): at 3 m every corridor is within the law rule's
    reach, which tells the wide corridors' effect from the rest."""
    tag = f"wild-office:{size}:{seed}" + ("" if max_width == WIDTHS[1] else f":{max_width:g}")
    rng = random.Random(tag)
    size = max(2, int(size))
    lattice, phi = _lattice(size, rng)
    chosen = _choose_edges(size, lattice, rng)
    used = sorted({i for e in chosen for i in e})
    halls_lat = set(rng.sample(used, k=max(1, len(lattice) // 6)))
    keep, edges = _contract(lattice, chosen, halls_lat)
    widths = [round(rng.uniform(WIDTHS[0], max(WIDTHS[0], max_width)), 2) for _ in edges]
    nodes = _jittered([lattice[i] for i in keep], edges, widths, rng)
    halls = sorted(keep.index(h) for h in halls_lat if h in keep)
    free = [corridor(nodes[a], nodes[b], w) for (a, b), w in zip(edges, widths)]
    along = np.array([math.cos(phi), math.sin(phi)])
    hall_polys = [corridor(np.asarray(nodes[h]) - s / 2 * along, np.asarray(nodes[h]) + s / 2 * along, s, 0.0)
                  for h, s in ((h, rng.uniform(*HALLS)) for h in halls)]
    extras, glass, kinds = _openings(nodes, edges, widths, free + hall_polys, rng)
    boxes = _clutter(nodes, edges, widths, halls, phi, rng)
    walls = np.concatenate([union_boundary(free + hall_polys + extras)]
                           + [polygon_edges(b) for b in boxes])
    glass_arr = np.array(glass, dtype=float).reshape(-1, 4)
    truth = truth_from_graph(np.concatenate([walls, glass_arr]), nodes, edges, pair_tol=math.radians(PAIR_DEG))
    (ax, ay), (bx, by) = nodes[edges[0][0]], nodes[edges[0][1]]
    diagonals = sum(1 for a, b in chosen if abs(a - b) in (size - 1, size + 1) and a // size != b // size)
    meta = {"halls": halls, "widths": widths, "openings": kinds, "glass": len(glass), "boxes": len(boxes),
            "diagonals": diagonals}
    return World(tag, walls, Pose(ax, ay, math.atan2(by - ay, bx - ax)), truth,
                 meta, glass_arr)
