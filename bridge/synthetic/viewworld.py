"""The world model of the classic, view-based SSH (SPEC section 3) and its
exploration.

The classic SSH of the seed paper (Beeson et al., sections 3.3 and 4.4) does
not build local perceptual models: at each distinctive state (dstate) it only
sees a *view*, and between two views it does one action.  Its exploration
turns to every dstate of a place, joining the two directions of each path
through the place with a ``turn_around``, before it travels on; this is what
makes the view-based map search branch after turns as well as after travels.

* :class:`ViewPlace`, :class:`ViewWorld`: places with their dstates in
  clockwise order, one view per dstate, the ``turn_around`` partner of each
  dstate, and segments (leaving one dstate of a place arrives at a dstate of
  another place, facing along the travel).
* :func:`classic_exploration`: the exploration that turns a route of travels
  into ``view/2`` and ``act/2`` facts (records from
  :mod:`bridge.facts.schema`), a :class:`ViewTrace` that also keeps the
  ground truth (which world dstate every step faced), so a caller can check
  a map.

The ACES floor in this model is :mod:`bridge.synthetic.viewgen`; the count of
candidate maps of a trace, :mod:`bridge.synthetic.viewmeasure`.
"""
from __future__ import annotations

from collections import deque
from dataclasses import dataclass, field
from typing import Sequence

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
