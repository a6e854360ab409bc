"""Built-in worlds with ground truth, and the world loader.

Every built-in world is a network of straight corridors between places: the
free space is a union of corridor rectangles (each extended by half its width
past its end places, so corners and dead ends close 1 m or so behind the place),
plus rooms, halls, an atrium and the small openings real hallways have
(doors, alcoves, cubicles), which are not places. Walls are the boundary of
that union; the ground truth follows from the place graph and the walls
(:func:`sim.truth.truth_from_graph`).

- ``aces``: the seed paper's floor (Beeson et al. 2005, section 4.4, paper
  000): a square ring of 2 m hallways 40 m on a side, a cross of hallways
  through the middle meeting in a round atrium (radius 4 m). 3x3 grid
  topology: 9 places, 6 paths, 12 segments, 36 dstates.
- ``tmaze``: a stem and two arms ending in dead ends: 4 places.
- ``around-the-block``: one square loop of four identical corners.
- ``aliased-office``: a 3x3 grid of identical crossings, each border stub
  ending in an identical dead end.
- ``random_office(size, seed)`` (name ``random-office:SIZE:SEED``): a random
  corridor network on a size x size lattice with varied spacing and corridor
  widths, dead ends, loops and open halls.

The first four are also stored as JSON world files in ``sim/worlds/``
(regenerate with ``python -m sim.worlds --write``). ``load(name)`` takes a
built-in name, a JSON world file or a ROS map YAML.

``python -m sim.worlds`` lists the built-in worlds with their ground truth.
"""
from __future__ import annotations

import math
import os
import random
import sys

import numpy as np

from .corridors import boxes_within, corridor, grid_edges, network_world, side_room, tree_and_loops
from .geometry import Pose, rectangle, regular_polygon, union_boundary
from .truth import truth_from_graph
from .wildoffice import wild_office
from .world import World
from .worldfile import WorldFileError, check_explorable

HERE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "worlds")










def aces() -> World:
    """The ACES floor: places numbered row by row from the north-west corner."""
    coords = (-20.0, 0.0, 20.0)
    nodes = [(x, y) for y in coords[::-1] for x in coords]
    edges = grid_edges(3, 3)
    extras = [regular_polygon(0.0, 0.0, 4.0, 48)]
    # north hallway: two alcoves and a closed-door recess on its north side
    extras += side_room(-12.0, 20.0, "x", +1, 1.0, 1.0, 0.6)
    extras += side_room(8.0, 20.0, "x", +1, 1.0, 1.2, 0.5)
    extras += side_room(13.0, 20.0, "x", -1, 1.0, 0.9, 0.15)
    # south hallway: cubicle openings into small rooms on its south side
    for x in (-14.0, -10.0, 10.0):
        extras += side_room(x, -20.0, "x", -1, 1.0, 1.0, 0.5, room=(2.4, 1.8))
    # west hallway: an open office door on its outer side, a closed door inside
    extras += side_room(-20.0, 10.0, "y", -1, 1.0, 0.9, 0.6, room=(3.0, 3.0))
    extras += side_room(-20.0, -8.0, "y", +1, 1.0, 0.9, 0.15)
    # east hallway and the cross: doors and an alcove
    extras += side_room(20.0, -11.0, "y", +1, 1.0, 0.9, 0.6, room=(2.5, 2.5))
    extras += side_room(0.0, 12.0, "y", +1, 1.0, 1.0, 0.6)
    extras += side_room(-11.0, 0.0, "x", -1, 1.0, 0.9, 0.15)
    extras += side_room(11.0, 0.0, "x", +1, 1.0, 1.0, 0.5, room=(2.4, 1.8))
    return network_world("aces", nodes, edges, 2.0, extras, Pose(-20.0, 20.0, 0.0))


def tmaze() -> World:
    nodes = [(0.0, 0.0), (0.0, 10.0), (-8.0, 10.0), (8.0, 10.0)]
    edges = [(0, 1), (1, 2), (1, 3)]
    return network_world("tmaze", nodes, edges, 2.0, (), Pose(0.0, 0.0, math.pi / 2))


def around_the_block() -> World:
    nodes = [(0.0, 0.0), (14.0, 0.0), (14.0, 14.0), (0.0, 14.0)]
    edges = [(0, 1), (1, 2), (2, 3), (3, 0)]
    return network_world("around-the-block", nodes, edges, 2.0, (), Pose(0.0, 0.0, 0.0))


def aliased_office() -> World:
    """A 3x3 grid of identical crossings 10 m apart; every border crossing has
    stubs out to identical dead ends 5 m away."""
    spacing, stub = 10.0, 5.0
    nodes = [(c * spacing, -r * spacing) for r in range(3) for c in range(3)]
    edges = grid_edges(3, 3)
    for r in range(3):
        for c in range(3):
            i = r * 3 + c
            x, y = nodes[i]
            for dx, dy, edge in ((-1, 0, c == 0), (1, 0, c == 2), (0, 1, r == 0), (0, -1, r == 2)):
                if edge:
                    nodes.append((x + dx * stub, y + dy * stub))
                    edges.append((i, len(nodes) - 1))
    return network_world("aliased-office", nodes, edges, 2.0, (), Pose(0.0, 0.0, 0.0))


def random_office(size: int = 3, seed: int = 0) -> World:
    """A random office: corridors on a size x size lattice with random spacing
    (9..14 m) and widths (1.6..2.4 m, so walls are within 1.5 m of the axis
    with room to spare), a random spanning tree plus a few loops, some nodes
    made open halls (7 m square), doors and alcoves along corridors. Places:
    lattice nodes that are junctions, corners, dead ends or halls (a corridor
    running straight through a plain node is not a place)."""
    rng = random.Random(seed)
    size = max(2, int(size))
    xs = np.concatenate([[0.0], np.cumsum([rng.uniform(9.0, 14.0) for _ in range(size - 1)])])
    ys = np.concatenate([[0.0], np.cumsum([rng.uniform(9.0, 14.0) for _ in range(size - 1)])])
    lattice = [(float(xs[c]), float(ys[r])) for r in range(size) for c in range(size)]
    chosen = tree_and_loops(size, rng)
    halls = set(rng.sample(range(len(lattice)), k=max(1, len(lattice) // 6)))
    degree = {i: [] for i in range(len(lattice))}
    for a, b in chosen:
        degree[a].append(b)
        degree[b].append(a)
    halls = {h for h in halls if degree[h]}

    def straight(i):
        nb = degree[i]
        if len(nb) != 2 or i in halls:
            return False
        (x, y), (ax, ay), (bx, by) = lattice[i], lattice[nb[0]], lattice[nb[1]]
        return abs((ax - x) * (by - y) - (ay - y) * (bx - x)) < 1e-9

    keep = [i for i in range(len(lattice)) if degree[i] and not straight(i)]
    index = {old: new for new, old in enumerate(keep)}
    widths_of = {}
    for a, b in chosen:
        widths_of[(a, b)] = widths_of[(b, a)] = round(rng.uniform(1.6, 2.4), 2)
    # contract straight-through nodes into longer corridors, one width per corridor
    edges, widths, seen = [], [], set()
    for a in keep:
        for nb in degree[a]:
            prev, cur, w = a, nb, widths_of[(a, nb)]
            while cur not in index:
                nxt = [n for n in degree[cur] if n != prev][0]
                prev, cur = cur, nxt
            key = tuple(sorted((a, cur)))
            if key in seen:
                continue
            seen.add(key)
            edges.append((index[a], index[cur]))
            widths.append(w)
    nodes = [lattice[i] for i in keep]
    corridors = [corridor(nodes[a], nodes[b], w) for (a, b), w in zip(edges, widths)]
    extras = [rectangle(nodes[index[h]][0] - 3.5, nodes[index[h]][1] - 3.5,
                        nodes[index[h]][0] + 3.5, nodes[index[h]][1] + 3.5) for h in halls]
    # small openings along corridors, away from places and other free space
    for (a, b), w in zip(edges, widths):
        (ax, ay), (bx, by) = nodes[a], nodes[b]
        L = math.hypot(bx - ax, by - ay)
        if L < 8.0 or rng.random() < 0.4:
            continue
        t = rng.uniform(4.5, L - 4.5) / L
        x, y = ax + t * (bx - ax), ay + t * (by - ay)
        kind = rng.choice(["door", "alcove"])
        opening, depth = (0.9, 0.15) if kind == "door" else (1.0, 0.6)
        side = rng.choice([1, -1])
        recess = side_room(x, y, "x" if abs(by - ay) < 1e-9 else "y", side, w / 2, opening, depth)
        if not any(boxes_within(recess[0], p, 0.4) for p in corridors + extras
                   if not boxes_within(p, rectangle(x - 0.01, y - 0.01, x + 0.01, y + 0.01), 0.0)):
            extras += recess
    name = f"random-office:{size}:{seed}"
    walls = union_boundary(corridors + extras)
    truth = truth_from_graph(walls, nodes, edges)
    (ax, ay), (bx, by) = nodes[edges[0][0]], nodes[edges[0][1]]
    return World(name, walls, Pose(ax, ay, math.atan2(by - ay, bx - ax)), truth,
                 {"halls": sorted(index[h] for h in halls)})




BUILTIN = {"aces": aces, "tmaze": tmaze, "around-the-block": around_the_block,
           "aliased-office": aliased_office}


#: Lattice sizes a ``random-office:SIZE:SEED`` name may ask for (the union of
#: free space grows with the fourth power of the size: 16 takes seconds).
RANDOM_OFFICE_SIZES = range(2, 17)


class NoSuchWorld(KeyError):
    """A world name that is no built-in world, random office or file."""

    def __str__(self) -> str:
        return str(self.args[0])


def build(name: str) -> World:
    """Build a built-in world from code (``load`` reads the stored JSON instead)."""
    if name.startswith("wild-office"):
        size, seed, width = wild_office_args(name)
        return wild_office(size, seed) if width is None else wild_office(size, seed, width)
    if name.startswith("random-office"):
        return random_office(*random_office_args(name))
    return BUILTIN[name]()


def random_office_args(name: str) -> tuple[int, int]:
    """(size, seed) of a ``random-office[:SIZE[:SEED]]`` name (defaults 3 and 0)."""
    parts = name.split(":")
    if parts[0] != "random-office" or len(parts) > 3:
        raise NoSuchWorld(f"no such world: {name!r} (random offices are named random-office:SIZE:SEED)")
    try:
        size = int(parts[1]) if len(parts) > 1 else 3
        seed = int(parts[2]) if len(parts) > 2 else 0
    except ValueError:
        raise NoSuchWorld(f"no such world: {name!r} (SIZE and SEED of random-office:SIZE:SEED "
                          "are integers)") from None
    if size not in RANDOM_OFFICE_SIZES:
        raise NoSuchWorld(f"no such world: {name!r} (SIZE is {RANDOM_OFFICE_SIZES.start}.."
                          f"{RANDOM_OFFICE_SIZES.stop - 1})")
    return size, seed


def wild_office_args(name: str) -> tuple[int, int, float | None]:
    """(size, seed, max width or None) of a ``wild-office[:SIZE[:SEED[:MAXWIDTH]]]`` name."""
    parts = name.split(":")
    want = "wild-office:SIZE:SEED[:MAXWIDTH]"
    if parts[0] != "wild-office" or len(parts) > 4:
        raise NoSuchWorld(f"no such world: {name!r} (wild offices are named {want})")
    try:
        size = int(parts[1]) if len(parts) > 1 else 3
        seed = int(parts[2]) if len(parts) > 2 else 0
        width = float(parts[3]) if len(parts) > 3 else None
    except ValueError:
        raise NoSuchWorld(f"no such world: {name!r} ({want}: integers, and a width in metres)") from None
    if size not in RANDOM_OFFICE_SIZES or (width is not None and not width >= 1.2):
        raise NoSuchWorld(f"no such world: {name!r} (SIZE is {RANDOM_OFFICE_SIZES.start}.."
                          f"{RANDOM_OFFICE_SIZES.stop - 1}, MAXWIDTH at least 1.2 m)")
    return size, seed, width


def load(name: str) -> World:
    """A world by built-in name, JSON world file path or ROS map YAML path, checked
    to be explorable (:func:`sim.worldfile.check_explorable`). An unknown name
    raises :class:`NoSuchWorld`; a bad file :class:`WorldFileError` naming it."""
    if name in BUILTIN:
        path = os.path.join(HERE, f"{name}.json")
        world = World.load(path) if os.path.exists(path) else build(name)
    elif name.startswith(("random-office", "wild-office")):
        world = build(name)
    elif os.path.exists(name):
        world = World.load(name)
    else:
        raise NoSuchWorld(f"no such world: {name!r} (built-in: {', '.join(BUILTIN)}, "
                          "random-office:SIZE:SEED, wild-office:SIZE:SEED, or a .json / .yaml file)")
    try:
        check_explorable(world)
    except ValueError as exc:
        raise WorldFileError(f"{name}: cannot be explored: {exc}") from None
    return world


def load_or_report(name: str) -> World | None:
    """:func:`load`, or None after printing its one-line error (for the mains)."""
    try:
        return load(name)
    except (NoSuchWorld, WorldFileError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return None


def names() -> list[str]:
    return list(BUILTIN) + ["random-office:SIZE:SEED", "wild-office:SIZE:SEED"]


def main(argv: list[str] | None = None) -> int:
    args = sys.argv[1:] if argv is None else argv
    if args and args[0] == "--write":
        os.makedirs(HERE, exist_ok=True)
        for name in BUILTIN:
            build(name).save(os.path.join(HERE, f"{name}.json"))
            print(f"wrote {os.path.join(HERE, name + '.json')}")
        return 0
    for name in (args or list(BUILTIN) + ["random-office:3:0"]):
        w = load_or_report(name)
        if w is None:
            return 2
        if w.truth is None:
            print(f"{w.name}: {len(w.walls)} walls, no ground truth")
            continue
        t = w.truth
        print(f"{w.name}: {len(w.walls)} walls, {len(t.places)} places, {t.num_paths()} paths, "
              f"{t.num_segments()} segments, {sum(len(p.star) for p in t.places)} dstates")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
