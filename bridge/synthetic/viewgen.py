"""Classic-exploration view facts for the view-based SSH mode (SPEC section 3).

The ACES floor in the classic view model (:mod:`bridge.synthetic.viewworld`):

* :func:`aces_world`, :data:`ACES_ROUTE`: the perfectly symmetric ACES floor,
  a 3x3 grid of hallways (9 places, 36 dstates, 6 paths, 12 segments), and a
  14-travel route covering all 12 segments; :func:`grid_world` builds such
  grids, :func:`grid_view` their views.
* :func:`aces_exploration`: the classic exploration
  (:func:`bridge.synthetic.viewworld.classic_exploration`) of that route.

Command line (writes the facts of the ACES route, or its first N travels)::

    python -m bridge.synthetic.viewgen [--travels N] [--out FILE]
    python -m bridge.synthetic.viewgen --measure [--cap 100000]   # candidate counts per travel
"""
from __future__ import annotations

import argparse
import sys
from typing import Iterable, Sequence

from bridge.synthetic.viewmeasure import measure
from bridge.synthetic.viewworld import (
    Node,
    ViewPlace,
    ViewTrace,
    ViewWorld,
    ViewWorldError,
    classic_exploration,
)

#: Compass dstates of a grid place, clockwise from north.
COMPASS: tuple[str, ...] = ("n", "e", "s", "w")
_STEP = {"n": (0, 1), "e": (1, 0), "s": (0, -1), "w": (-1, 0)}
_OPPOSITE = {"n": "s", "s": "n", "e": "w", "w": "e"}
#: Place names of the 3x3 grid by (x, y), y = 0 the south row.
ACES_NAMES: dict[tuple[int, int], str] = {
    (0, 0): "sw", (1, 0): "s", (2, 0): "se",
    (0, 1): "w", (1, 1): "c", (2, 1): "e",
    (0, 2): "nw", (1, 2): "n", (2, 2): "ne",
}

#: A 14-travel route covering all 12 segments of :func:`aces_world`, the
#: optimum (a Chinese-postman route: an open walk must start and end at two of
#: the four T junctions and repeat one 2-segment walk between the other two).
#: It starts at the south T junction: from a corner, 15 travels are needed.
ACES_ROUTE: tuple[str, ...] = ("s", "c", "w", "sw", "s", "se", "e", "c",
                               "n", "nw", "w", "c", "n", "ne", "e")
#: The dstate the robot faces at the start of :data:`ACES_ROUTE`.
ACES_START_FACING = "n"


def grid_view(open_dirs: Iterable[str], facing: str) -> str:
    """The discrete view facing ``facing``: which of left, ahead, right are open
    corridors, as the letters ``l``, ``a``, ``r`` in that order (``blocked``
    when none is)."""
    i = COMPASS.index(facing)
    left, right = COMPASS[(i - 1) % 4], COMPASS[(i + 1) % 4]
    is_open = set(open_dirs)
    text = "".join(ch for ch, d in (("l", left), ("a", facing), ("r", right)) if d in is_open)
    return text or "blocked"


def grid_world(size_x: int, size_y: int,
               corridors: Iterable[tuple[tuple[int, int], tuple[int, int]]],
               names: dict[tuple[int, int], str] | None = None) -> ViewWorld:
    """A grid world: a place at every (x, y) with the four compass dstates
    n, e, s, w (clockwise), n/s and e/w the two directions of a path, views by
    :func:`grid_view`, and a segment along each corridor between grid
    neighbours."""
    def name(xy: tuple[int, int]) -> str:
        return names[xy] if names else f"p{xy[0]}_{xy[1]}"

    open_at: dict[tuple[int, int], set[str]] = {(x, y): set() for x in range(size_x)
                                                for y in range(size_y)}
    segments: list[tuple[Node, Node]] = []
    for a, b in corridors:
        if a not in open_at or b not in open_at:
            raise ViewWorldError(f"corridor {a}-{b} leaves the {size_x}x{size_y} grid")
        d = next((d for d, s in _STEP.items() if (a[0] + s[0], a[1] + s[1]) == b), None)
        if d is None:
            raise ViewWorldError(f"corridor {a}-{b} does not join grid neighbours")
        open_at[a].add(d)
        open_at[b].add(_OPPOSITE[d])
        segments.append(((name(a), d), (name(b), d)))
    places = {name(xy): ViewPlace(name(xy), COMPASS,
                                  tuple(grid_view(dirs, d) for d in COMPASS),
                                  dict(_OPPOSITE))
              for xy, dirs in sorted(open_at.items(), key=lambda kv: (kv[0][1], kv[0][0]))}
    return ViewWorld(places, segments)


def aces_world() -> ViewWorld:
    """The symmetric ACES floor: 3x3 places, every grid neighbour pair joined
    (the square ring and the cross through the centre): 9 places, 36 dstates,
    6 paths (3 rows, 3 columns), 12 segments.  Corners have 2 open corridors,
    T junctions 3, the centre 4."""
    corridors = [((x, y), (x + 1, y)) for y in range(3) for x in range(2)]
    corridors += [((x, y), (x, y + 1)) for x in range(3) for y in range(2)]
    return grid_world(3, 3, corridors, ACES_NAMES)


def aces_exploration() -> ViewTrace:
    """The classic exploration of :data:`ACES_ROUTE` in :func:`aces_world`."""
    return classic_exploration(aces_world(), ACES_ROUTE, ACES_START_FACING)


def main(argv: Sequence[str] | None = None) -> int:
    """Write the ACES classic-exploration facts (optionally its first N travels)."""
    parser = argparse.ArgumentParser(prog="python -m bridge.synthetic.viewgen", description=__doc__.split("\n")[0])
    parser.add_argument("--travels", type=int, default=None,
                        help="keep the first N travels (and the turns after the last)")
    parser.add_argument("--out", default="-", help="fact file to write (default: stdout)")
    parser.add_argument("--measure", action="store_true",
                        help="instead of writing facts, count the candidate maps (asp/views.lp) "
                             "after each travel and compare the preferred map with the true one")
    parser.add_argument("--cap", type=int, default=100_000, help="count cap for --measure")
    args = parser.parse_args(argv)
    trace = aces_exploration()
    if args.measure:
        last = trace.travels if args.travels is None else args.travels
        print("| travels | steps | candidate maps | count s | preferred (places, dstates, paths) "
              "| optimal maps | preferred is true | true map (places, dstates, paths) | optimize s |")
        print("|---|---|---|---|---|---|---|---|---|")
        for k in range(last + 1):
            m = measure(trace.prefix(k), cap=args.cap)
            count = f">= {m.candidates} (cap)" if m.capped else str(m.candidates)
            print(f"| {m.travels} | {m.steps} | {count} | {m.count_seconds:.2f} | {m.optimum} "
                  f"| {m.optimal_maps} | {'yes' if m.preferred_is_true else 'no'} "
                  f"| {m.true_cost if m.true_consistent else 'inconsistent'} "
                  f"| {m.optimize_seconds:.2f} |", flush=True)
        return 0
    if args.travels is not None:
        try:
            trace = trace.prefix(args.travels)
        except ViewWorldError as exc:
            parser.error(str(exc))
    text = (f"% ACES (symmetric 3x3 grid), classic exploration, {trace.travels} travels, "
            f"{len(trace.views)} steps.  Generated by python -m bridge.synthetic.viewgen.\n"
            + trace.to_text())
    if args.out == "-":
        sys.stdout.write(text)
    else:
        with open(args.out, "w", encoding="utf-8") as handle:
            handle.write(text)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
