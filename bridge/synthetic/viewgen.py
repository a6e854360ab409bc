"""Classic-exploration view facts for the view-based SSH mode (SPEC section 3).

The classic SSH of the seed paper (Beeson et al., sections 3.3 and 4.4) does
not build local perceptual models: at each distinctive state (dstate) it only
sees a *view*, and between two views it does one action.  Its exploration
turns to every dstate of a place, joining the two directions of each path
through the place with a ``turn_around``, before it travels on; this is what
makes the view-based map search branch after turns as well as after travels.

This module holds a small self-contained world model for that mode and the
exploration that turns a route of travels into ``view/2`` and ``act/2`` facts
(records from :mod:`bridge.facts.schema`), together with the ground truth (which
world dstate every step faced), so a caller can check a map.

* :class:`ViewPlace`, :class:`ViewWorld`: places with their dstates in
  clockwise order, one view per dstate, the ``turn_around`` partner of each
  dstate, and segments (leaving one dstate of a place arrives at a dstate of
  another place, facing along the travel).
* :func:`aces_world`, :data:`ACES_ROUTE`: the perfectly symmetric ACES floor,
  a 3x3 grid of hallways (9 places, 36 dstates, 6 paths, 12 segments), and a
  14-travel route covering all 12 segments.
* :func:`classic_exploration`: the exploration itself, a :class:`ViewTrace`.

Command line (writes the facts of the ACES route, or its first N travels)::

    python -m bridge.synthetic.viewgen [--travels N] [--out FILE]
    python -m bridge.synthetic.viewgen --measure [--cap 100000]   # candidate counts per travel
"""
from __future__ import annotations

import argparse
import sys
import time
from collections import deque
from dataclasses import dataclass, field
from typing import Iterable, Sequence

import clingo

from bridge.abduce.program import ASP_DIR
from bridge.facts.schema import Act, View

#: A world dstate: (place name, dstate name).
Node = tuple[str, str]

#: Turn actions, in the order the exploration prefers them on ties.
TURNS: tuple[str, ...] = ("turn_around", "turn_right", "turn_left")


class ViewWorldError(ValueError):
    """A world or route that the classic exploration cannot use."""


@dataclass(frozen=True)
class ViewPlace:
    """One place of a view world.

    ``dstates`` are the place's dstates in clockwise order seen from above, so
    ``turn_right`` goes from a dstate to the next one and ``turn_left`` to the
    previous one (cyclically).  ``views[i]`` is what the robot sees facing
    ``dstates[i]``.  ``reverse`` maps a dstate to the other direction of its
    path through the place (the ``turn_around`` target); a dstate without a
    partner cannot be turned around from.
    """

    name: str
    dstates: tuple[str, ...]
    views: tuple[str, ...]
    reverse: dict[str, str] = field(default_factory=dict, hash=False, compare=False)

    def __post_init__(self) -> None:
        if not self.dstates:
            raise ViewWorldError(f"place {self.name!r} has no dstates")
        if len(set(self.dstates)) != len(self.dstates):
            raise ViewWorldError(f"place {self.name!r} repeats a dstate: {self.dstates}")
        if len(self.views) != len(self.dstates):
            raise ViewWorldError(f"place {self.name!r}: {len(self.views)} views "
                                 f"for {len(self.dstates)} dstates")
        for d, r in self.reverse.items():
            if d not in self.dstates or r not in self.dstates or d == r:
                raise ViewWorldError(f"place {self.name!r}: bad reverse {d!r} -> {r!r}")
            if self.reverse.get(r) != d:
                raise ViewWorldError(f"place {self.name!r}: reverse {d!r} -> {r!r} "
                                     f"is not symmetric")

    def view(self, dstate: str) -> str:
        """The view seen facing ``dstate``."""
        return self.views[self.index(dstate)]

    def index(self, dstate: str) -> int:
        """Clockwise position of ``dstate`` at this place."""
        try:
            return self.dstates.index(dstate)
        except ValueError:
            raise ViewWorldError(f"place {self.name!r} has no dstate {dstate!r}") from None

    def turn(self, dstate: str, action: str) -> str | None:
        """The dstate a turn from ``dstate`` faces, or None if it is impossible."""
        i, k = self.index(dstate), len(self.dstates)
        if action == "turn_right":
            return self.dstates[(i + 1) % k]
        if action == "turn_left":
            return self.dstates[(i - 1) % k]
        if action == "turn_around":
            return self.reverse.get(dstate)
        raise ViewWorldError(f"not a turn: {action!r}")


@dataclass
class ViewWorld:
    """Places and the segments between them.

    ``segments`` are undirected: ``((P, D), (Q, E))`` says that leaving place P
    along its dstate D arrives at place Q facing its dstate E; the other
    direction, leaving (Q, reverse E) arrives at (P, reverse D), is implied.
    """

    places: dict[str, ViewPlace]
    segments: list[tuple[Node, Node]]
    _moves: dict[Node, Node] = field(init=False, repr=False, default_factory=dict)

    def __post_init__(self) -> None:
        for (a, b) in self.segments:
            for node in (a, b):
                self._check_node(node)
            if a[0] == b[0]:
                raise ViewWorldError(f"segment {a} -> {b} does not change the place")
            back_from, back_to = self._reverse(b), self._reverse(a)
            if back_from is None or back_to is None:
                raise ViewWorldError(f"segment {a} -> {b}: an end dstate has no reverse")
            for src, dst in ((a, b), (back_from, back_to)):
                if src in self._moves and self._moves[src] != dst:
                    raise ViewWorldError(f"two segments leave {src}")
                self._moves[src] = dst

    def _check_node(self, node: Node) -> None:
        place, dstate = node
        if place not in self.places:
            raise ViewWorldError(f"unknown place {place!r} in {node}")
        self.places[place].index(dstate)

    def _reverse(self, node: Node) -> Node | None:
        partner = self.places[node[0]].reverse.get(node[1])
        return None if partner is None else (node[0], partner)

    def travel(self, node: Node) -> Node | None:
        """Where leaving ``node`` arrives (facing along the travel), or None."""
        return self._moves.get(node)

    def view(self, node: Node) -> str:
        """The view at a world dstate."""
        return self.places[node[0]].view(node[1])

    def leave_towards(self, place: str, target: str) -> str:
        """The dstate of ``place`` whose segment arrives at ``target``."""
        found = [d for d in self.places[place].dstates
                 if (self.travel((place, d)) or ("", ""))[0] == target]
        if len(found) != 1:
            raise ViewWorldError(f"{len(found)} segments join {place!r} to {target!r}")
        return found[0]

    def num_segments(self) -> int:
        """Undirected segments."""
        return len(self.segments)


@dataclass
class ViewTrace:
    """The steps of a classic exploration.

    ``nodes[T]`` is the world dstate the robot faced at step T (ground truth),
    ``views[T]`` what it saw there, ``acts[T]`` the action from step T to T+1.
    """

    nodes: list[Node]
    views: list[str]
    acts: list[str]

    @property
    def travels(self) -> int:
        """Number of travel actions."""
        return self.acts.count("travel")

    def facts(self) -> list[View | Act]:
        """The ``view/2`` and ``act/2`` records, in step order."""
        out: list[View | Act] = []
        for t, w in enumerate(self.views):
            out.append(View(t, w))
            if t < len(self.acts):
                out.append(Act(t, self.acts[t]))
        return out

    def to_text(self) -> str:
        """The facts as a fact file, one step per line."""
        lines = []
        for t, w in enumerate(self.views):
            line = View(t, w).to_fact()
            if t < len(self.acts):
                line += " " + Act(t, self.acts[t]).to_fact()
            lines.append(line)
        return "\n".join(lines) + "\n"

    def prefix(self, travels: int) -> "ViewTrace":
        """The trace up to the step the ``travels + 1``-th travel leaves from:
        ``travels`` travels done, and the turns at the place they end at.
        ``prefix(self.travels)`` is the whole trace."""
        if travels < 0 or travels > self.travels:
            raise ViewWorldError(f"the trace has {self.travels} travels, not {travels}")
        done, end = 0, len(self.views) - 1
        for t, a in enumerate(self.acts):
            if a == "travel":
                if done == travels:
                    end = t
                    break
                done += 1
        return ViewTrace(self.nodes[:end + 1], self.views[:end + 1], self.acts[:end])

    def true_identification(self) -> dict[int, int]:
        """The true map: step T -> first step that faced the same world dstate."""
        first: dict[Node, int] = {}
        return {t: first.setdefault(node, t) for t, node in enumerate(self.nodes)}

    def true_places(self) -> dict[int, int]:
        """Step T -> first step at the same world place."""
        first: dict[str, int] = {}
        return {t: first.setdefault(node[0], t) for t, node in enumerate(self.nodes)}


def plan_turns(place: ViewPlace, facing: str, leave: str | None) -> list[str]:
    """The shortest turn sequence that faces every dstate of ``place``, does a
    ``turn_around`` between the two directions of every path through it, and
    ends facing ``leave`` (anywhere when ``leave`` is None).

    Breadth-first over (facing, seen, joined) with actions tried in the order
    of :data:`TURNS`, so the plan is deterministic.
    """
    pairs = frozenset(frozenset((d, r)) for d, r in place.reverse.items())
    every = frozenset(place.dstates)
    start = (facing, frozenset([facing]), frozenset())
    parent: dict[tuple, tuple | None] = {start: None}
    queue: deque[tuple] = deque([start])
    while queue:
        state = queue.popleft()
        cur, seen, joined = state
        if seen == every and joined == pairs and (leave is None or cur == leave):
            plan: list[str] = []
            while parent[state] is not None:
                state, action = parent[state]  # type: ignore[misc]
                plan.append(action)
            return plan[::-1]
        for action in TURNS:
            nxt = place.turn(cur, action)
            if nxt is None:
                continue
            new_joined = joined | {frozenset((cur, nxt))} if action == "turn_around" else joined
            new = (nxt, seen | {nxt}, new_joined)
            if new not in parent:
                parent[new] = (state, action)
                queue.append(new)
    raise ViewWorldError(f"no turn plan at {place.name!r} from {facing!r} to {leave!r}")


def classic_exploration(world: ViewWorld, route: Sequence[str],
                        start_facing: str) -> ViewTrace:
    """Explore ``route`` (a sequence of place names, consecutive ones joined by
    a segment) the classic way, starting at ``route[0]`` facing ``start_facing``.

    At every place, the last one included, the robot turns to every dstate
    (:func:`plan_turns`) before it travels on: the seed's section 4.4.
    """
    if not route:
        raise ViewWorldError("empty route")
    place = route[0]
    cur: Node = (place, start_facing)
    world._check_node(cur)
    nodes: list[Node] = [cur]
    acts: list[str] = []
    for i, place in enumerate(route):
        leave = world.leave_towards(place, route[i + 1]) if i + 1 < len(route) else None
        for action in plan_turns(world.places[place], cur[1], leave):
            nxt = world.places[place].turn(cur[1], action)
            assert nxt is not None
            cur = (place, nxt)
            acts.append(action)
            nodes.append(cur)
        if leave is not None:
            arrived = world.travel(cur)
            assert arrived is not None and arrived[0] == route[i + 1]
            cur = arrived
            acts.append("travel")
            nodes.append(cur)
    return ViewTrace(nodes, [world.view(n) for n in nodes], acts)


# ---------------------------------------------------------------------------
# ACES: the seed's floor as a perfectly symmetric 3x3 grid of hallways.
# ---------------------------------------------------------------------------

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


VIEWS_LP = ASP_DIR / "views.lp"


@dataclass
class Measurement:
    """Candidate maps of one prefix of a classic exploration (views.lp)."""

    travels: int
    steps: int
    candidates: int
    capped: bool
    count_seconds: float
    optimum: tuple[int, ...] | None      # (places, dstates, paths) of the preferred map
    preferred_is_true: bool | None        # the (first) optimal map is the true one
    optimal_maps: int | None              # optimal maps (None: not enumerated)
    true_consistent: bool
    true_cost: tuple[int, ...] | None
    optimize_seconds: float


def _control(trace: ViewTrace, args: Sequence[str]) -> "clingo.Control":
    ctl = clingo.Control(["--warn=none", "-c", "v_display=0", *args])
    ctl.load(str(VIEWS_LP))
    ctl.add("base", [], trace.to_text())
    ctl.ground([("base", [])])
    return ctl


def _identification(model: "clingo.Model") -> dict[int, int]:
    return {s.arguments[0].number: s.arguments[1].number
            for s in model.symbols(shown=True) if s.name == "dstate_of"}


def measure(trace: ViewTrace, cap: int = 100_000, optimize: bool = True) -> Measurement:
    """Count the candidate maps of ``trace`` (stopping at ``cap``), find the
    preferred map and compare it with the true one."""

    start = time.perf_counter()
    ctl = _control(trace, ["0", "--opt-mode=ignore"])
    count = 0
    with ctl.solve(yield_=True) as handle:
        for _ in handle:
            count += 1
            if count >= cap:
                break
    count_seconds = time.perf_counter() - start

    truth = trace.true_identification()
    start = time.perf_counter()
    optimum = preferred_is_true = optimal_maps = None
    if optimize:
        ctl = _control(trace, ["--opt-mode=optN", "0"])
        best: list[tuple[tuple[int, ...], dict[int, int]]] = []
        with ctl.solve(yield_=True) as handle:
            for model in handle:
                if model.optimality_proven:
                    best.append((tuple(model.cost), _identification(model)))
        if best:
            optimum = best[0][0]
            optimal_maps = len(best)
            preferred_is_true = any(ident == truth for _, ident in best) and len(best) == 1
    optimize_seconds = time.perf_counter() - start

    ctl = _control(trace, ["0", "--opt-mode=opt"])
    assumptions = [(clingo.Function("v_ds", [clingo.Number(t), clingo.Number(s)]), True)
                   for t, s in truth.items()]
    true_cost: list[tuple[int, ...]] = []
    ctl.solve(assumptions=assumptions, on_model=lambda m: true_cost.append(tuple(m.cost)))
    return Measurement(trace.travels, len(trace.views), count, count >= cap, count_seconds,
                       optimum, preferred_is_true, optimal_maps, bool(true_cost),
                       true_cost[0] if true_cost else None, optimize_seconds)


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
