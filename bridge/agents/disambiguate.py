"""Disambiguating exploration: when the abducer has more than one equally
preferred (optimal) map, a travel whose outcome the maps predict differently.

Kuipers' SSH builds the map by abduction: the preferred map is a minimal
model of the observations under the circumscription policy, and "the
exploration routine" goes on while the observations leave more than one
minimal model (Beeson et al., "Exploiting Local Perceptual Models for
Topological Map-Building", section 3.3: the best-first search keeps every
consistent map and a new observation "may be discarded due to an
inconsistent observation"). A robot that stops as soon as *one* preferred
map has nothing left to explore can stop with two junctions of the same
star swapped between equally simple maps: both explain everything seen, and
only a further travel tells them apart.

The plan is a breadth-first search over the *product* of the two maps: a
state is (place, arrival dstate) in map A beside (place, arrival dstate) in
map B for the same physical history. A route is named in the robot's own
terms, as the first dstate of the current visit and then, at each arrival,
the turn ``k`` (dstates clockwise from the arrival dstate; the numbering of a
star is cyclic, so the same ``k`` is the same physical dstate in both maps).
A route *tells the maps apart* when at some arrival the two maps predict a
different star (its laws read from the arrival dstate): the robot's own star
there refutes at least one of them. Failing that, a route that one map
travels along a segment and the other has no segment for (an unexplored
dstate of the other map) adds a fact the other map must explain. The robot
drives only the route's first travel, then plans again from what the
abducer says at the next visit (deterministic: dstates in order, the
shortest route first).
"""
from __future__ import annotations

from collections import deque
from typing import NamedTuple

from bridge.abduce.topomap import TopoMap
from bridge.agents.navigation import STOP_DONE
from bridge.facts.schema import TRAVEL_LAWS

#: Why a run ends when equally preferred maps remain and no travel through
#: the maps tells them apart (never "done": the map is not known to be unique).
STOP_AMBIGUOUS = ("the preferred map is not unique: no travel through the maps tells the "
                  "equally preferred maps apart")
#: Why it ends when the disambiguating travels ran out before the maps agreed.
STOP_AMBIGUOUS_BUDGET = ("the preferred map is not unique: the disambiguating travels "
                         "(at most {n}) are spent")
#: Travels a run may spend on telling equally preferred maps apart, in all.
MAX_DISAMBIGUATING_TRAVELS = 40
#: Longest route (in travels) the planner looks along.
MAX_ROUTE = 12


class Departure(NamedTuple):
    """The dstate of the current visit to leave along, and why."""

    dstate: int          # the visit's own dstate index
    travels: int         # travels until the maps' predictions differ
    sure: bool           # True: the maps predict different stars (one is refuted)

    def why(self) -> str:
        """What the maps predict differently, for the run's progress line."""
        kind = "a different star" if self.sure else "a segment only one of them has"
        return f"the maps predict {kind} {self.travels} travel(s) on"


def not_unique_reason(reason: str, ambiguous: str = STOP_AMBIGUOUS) -> str:
    """The stop reason of a run whose preferred map is not unique: ``ambiguous``
    instead of STOP_DONE, or after any other ``reason`` (never "done")."""
    return ambiguous if reason == STOP_DONE else f"{reason}; and {ambiguous}"


_State = tuple[int, int, int, int]     # (place A, arrival dstate A, place B, arrival dstate B)


def _segment_from(topo: TopoMap) -> dict[tuple[int, int], tuple[int, int]]:
    """(place, dstate) -> (place, arrival dstate) of the map's segments."""
    return {(s.place, s.dstate): (s.to_place, s.to_dstate) for s in topo.segments}


def star_from(topo: TopoMap, place: int, dstate: int) -> tuple[str, ...]:
    """The laws of ``place``'s star read clockwise from ``dstate``: what the
    robot perceives on arriving there along ``dstate`` (the arrival dstate
    numbered 0)."""
    laws = topo.stars[place]
    return tuple(laws[(dstate + i) % len(laws)] for i in range(len(laws)))


class _Product:
    """The two maps side by side: one travel from a state of both."""

    def __init__(self, a: TopoMap, b: TopoMap) -> None:
        self.a, self.b = a, b
        self.seg_a, self.seg_b = _segment_from(a), _segment_from(b)

    def step(self, pa: int, da: int, pb: int, db: int) -> tuple[str, _State | None]:
        """Leave place ``pa`` along ``da`` in A and ``pb`` along ``db`` in B:
        ("differ", None) when the maps predict different stars on arrival;
        ("one-sided", None) when exactly one map has the segment; ("none",
        None) when neither has; ("same", next state) when both arrive at the
        same-looking star."""
        ta, tb = self.seg_a.get((pa, da)), self.seg_b.get((pb, db))
        if ta is None and tb is None:
            return "none", None
        if ta is None or tb is None:
            return "one-sided", None
        if star_from(self.a, *ta) != star_from(self.b, *tb):
            return "differ", None
        return "same", (ta[0], ta[1], tb[0], tb[1])

    def turns(self, state: _State) -> list[tuple[int, int]]:
        """The place dstates (A, B) of every travelable turn from an arrival."""
        qa, ea, qb, eb = state
        n = len(self.a.stars[qa])
        return [((ea + k) % n, (eb + k) % n) for k in range(n)
                if self.a.stars[qa][(ea + k) % n] in TRAVEL_LAWS]


def _first_moves(a: TopoMap, b: TopoMap, visit: int) -> list[tuple[int, int, int]]:
    """(visit dstate, place dstate in A, in B) of every travelable dstate of ``visit``."""
    pa = a.place_of[visit]
    n = len(a.stars[pa])
    out = []
    for i in range(n):
        try:
            da, db = a.place_dstate(visit, i), b.place_dstate(visit, i)
        except ValueError:        # a dstate judged spurious (misperception)
            continue
        if a.stars[pa][da] in TRAVEL_LAWS:
            out.append((i, da, db))
    return out


def telling_departure(a: TopoMap, b: TopoMap, visit: int, max_route: int = MAX_ROUTE) -> Departure | None:
    """The first travel, from ``visit``, of the shortest route whose outcome
    maps ``a`` and ``b`` predict differently (a different star on some
    arrival, or one that one map has a segment for and the other has not:
    the shortest, and of one length a sure one first); None when no route of at most ``max_route`` travels does,
    or when either map has no place for ``visit``. Both maps explain the same
    visits, so they agree on the star of ``visit`` itself."""
    if visit not in a.place_of or visit not in b.place_of:
        return None
    product = _Product(a, b)
    pa, pb = a.place_of[visit], b.place_of[visit]
    queue: deque[tuple[_State, int]] = deque()     # (state reached, the route's first dstate)
    seen: set[_State] = set()
    weak: Departure | None = None
    moves = [(first, pa, da, pb, db) for first, da, db in _first_moves(a, b, visit)]
    depth = 1
    while moves and depth <= max_route:
        for first, qa, da, qb, db in moves:
            outcome, state = product.step(qa, da, qb, db)
            if outcome == "differ":
                return Departure(first, depth, True)
            if outcome == "one-sided" and weak is None:
                weak = Departure(first, depth, False)
            if state is not None and state not in seen:
                seen.add(state)
                queue.append((state, first))
        if weak is not None:
            return weak             # the shortest route wins; at one length, a sure one
        moves = []
        while queue:
            state, first = queue.popleft()
            moves += [(first, state[0], da, state[2], db) for da, db in product.turns(state)]
        depth += 1
    return None


def ambiguity_departure(optimal: list[TopoMap], visit: int) -> Departure | None:
    """A telling departure between the first optimal map and any other, the
    shortest first (of one length, a sure one); None when the
    maps are one or no route tells them apart."""
    if len(optimal) < 2:
        return None
    found = [d for other in optimal[1:] if (d := telling_departure(optimal[0], other, visit)) is not None]
    if not found:
        return None
    return min(found, key=lambda d: (d.travels, not d.sure, d.dstate))
