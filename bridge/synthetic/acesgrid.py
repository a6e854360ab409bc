"""The ACES floor as a graph world (a 3x3 grid of 20 m hallways) and the routes
that travel all of its corridors."""
from __future__ import annotations

from typing import Iterator

from bridge.synthetic.graphworld import GraphWorld, Place, corridor

ACES_SPACING_M = 20.0


def aces_grid(spacing: float = ACES_SPACING_M) -> GraphWorld:
    """The perfectly symmetric ACES floor: a 3x3 grid of places ``3 * row + col``
    at (col * spacing, row * spacing), all corridors midline and equally long.
    Ground truth: 9 places, 6 paths, 12 segments."""
    places = tuple(Place(col * spacing, row * spacing) for row in range(3) for col in range(3))
    pairs = [(3 * r + c, 3 * r + c + 1) for r in range(3) for c in range(2)]
    pairs += [(3 * r + c, 3 * (r + 1) + c) for r in range(2) for c in range(3)]
    return GraphWorld(places, tuple(corridor(places, a, b) for a, b in pairs), name="aces")


def covering_routes(world: GraphWorld, start: int, travels: int) -> Iterator[tuple[int, ...]]:
    """Every walk of exactly ``travels`` travels from ``start`` that travels every
    corridor at least once, in lexicographic order of place indices."""
    total = len(world.corridors)
    nbrs = [world.neighbours(p) for p in range(len(world.places))]
    walk = [start]
    count = [0] * total

    def extend(left: int, uncovered: int) -> Iterator[tuple[int, ...]]:
        if uncovered > left:
            return
        if left == 0:
            yield tuple(walk)
            return
        here = walk[-1]
        for q in nbrs[here]:
            c = world.corridor_between(here, q)
            count[c] += 1
            walk.append(q)
            yield from extend(left - 1, uncovered - (count[c] == 1))
            walk.pop()
            count[c] -= 1

    yield from extend(travels, total)


def aces_routes(start: int | None = None, travels: int = 14) -> list[tuple[int, ...]]:
    """All ``travels``-travel ACES routes that travel all 12 corridors, from
    ``start`` (a place 0..8) or, when ``None``, from every place in turn.

    Note: a 14-travel covering route cannot start at a corner. The floor has
    four odd-degree places (the edge midpoints 1, 3, 5, 7), so a walk from a
    corner repeats at least 3 corridors (15 travels at least), while a walk
    from an edge midpoint to another one repeats as few as 2 (14 travels:
    580 routes from each midpoint, none from a corner or the centre).
    """
    world = aces_grid()
    starts = range(len(world.places)) if start is None else [start]
    for s in starts:
        if not 0 <= s < len(world.places):
            raise ValueError(f"ACES has places 0..8, not {s}")
    return [r for s in starts for r in covering_routes(world, s, travels)]
