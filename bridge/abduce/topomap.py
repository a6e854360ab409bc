"""Candidate maps as Python values: the place of every visit, its rotation,
the segments and the paths in order (SPEC sections 2 and 4), decoded from the
shown atoms of a clingo model."""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Iterable, NamedTuple, Sequence

import clingo

from bridge.facts.schema import Observations


class Segment(NamedTuple):
    """Leaving ``place`` along ``dstate`` arrives at ``to_place`` on ``to_dstate``."""

    place: int
    dstate: int
    to_place: int
    to_dstate: int


class MapPath(NamedTuple):
    """A path (A4 class) named by its smallest node, with its places in order
    along its positive direction; ``travelled`` when it has a segment."""

    id: tuple[int, int]
    places: tuple[int, ...]
    travelled: bool


class Misperceived(NamedTuple):
    """One observation the map judges wrong (asp/misperception.lp, SPEC section 7):
    ``kind`` is law | branch | unseen | spurious | phantom | departure | arrival
    | passed | bent, or unrecognised | realigned | missed | misread (asp/position.lp);
    ``dstate`` is the visit's dstate it concerns (for ``unseen`` the place's
    dstate of the fragment the visit did not see, for ``missed`` the place's
    dstate no dstate of the visit matched; None for ``phantom``,
    ``unrecognised``, ``bent`` (the star as a whole) and ``passed``, the
    travel arriving at the visit passed a place unseen)."""

    visit: int
    kind: str
    dstate: int | None

    def atom(self) -> str:
        """As the encoding shows it: ``misperceived(3,unseen(1))``."""
        inner = self.kind if self.dstate is None else f"{self.kind}({self.dstate})"
        return f"misperceived({self.visit},{inner})"

    def describe(self) -> str:
        """One line for a person."""
        what = {"law": "read the control law of its dstate {d} wrongly",
                "branch": "read its dstate {d} travelable where its place's is not, or the reverse",
                "unseen": "did not see the fragment of its place's dstate {d}",
                "spurious": "saw a fragment that is not there (its dstate {d})",
                "phantom": "is no place: the travels into and out of it are one",
                "departure": "was left along its dstate {d}, not the one read",
                "arrival": "was arrived at on its dstate {d}, not the one read",
                "passed": "was reached by a travel that passed a place unseen: "
                          "the travel joins no two places",
                "bent": "read a radial angle of its star more than 30 deg off its place's "
                        "(a bent star, within mp_bend)",
                "unrecognised": "stood where an earlier place's visit stood, but the map puts it "
                                "elsewhere: a revisit not recognised",
                "realigned": "saw a fragment through its dstate {d} that its place does not have "
                             "(matched by heading)",
                "missed": "did not see its place's dstate {d} (matched by heading)",
                "misread": "read the control law of its dstate {d} wrongly (matched by heading)"}[self.kind]
        return f"visit {self.visit} " + what.format(d=self.dstate)

    def to_json(self) -> dict[str, Any]:
        out: dict[str, Any] = {"visit": self.visit, "kind": self.kind}
        if self.dstate is not None:
            out["place_dstate" if self.kind in ("unseen", "missed") else "dstate"] = self.dstate
        return out


@dataclass(frozen=True)
class TopoMap:
    """One candidate map: where every visit is, and what follows from it.
    With misperception on, a phantom visit has no place (it is not in
    ``place_of``) and a visit aligned by a missing or extra fragment maps its
    dstates to its place's through ``aligned`` rather than its rotation."""

    place_of: dict[int, int]
    rotation: dict[int, int]
    segments: tuple[Segment, ...]          # directed: observed and implied (A3)
    paths: tuple[MapPath, ...]             # every A4 class, untravelled included
    stars: dict[int, tuple[str, ...]]      # place -> control laws by dstate
    reverses: dict[tuple[int, int], int]   # (place, dstate) -> its reverse dstate
    misperceived: tuple[Misperceived, ...] = ()
    aligned: dict[int, dict[int, int]] = field(default_factory=dict)  # visit -> dstate -> place dstate

    @property
    def places(self) -> list[int]:
        return sorted(self.stars)

    @property
    def num_places(self) -> int:
        return len(self.stars)

    @property
    def num_paths(self) -> int:
        """Paths with at least one segment (as map.json counts them)."""
        return sum(1 for p in self.paths if p.travelled)

    @property
    def num_classes(self) -> int:
        """All A4 classes, untravelled fragments included (the preference's count)."""
        return len(self.paths)

    @property
    def num_segments(self) -> int:
        return len(self.undirected_segments())

    def undirected_segments(self) -> list[Segment]:
        """Each segment once: of a segment and its A3 reverse, the one whose
        start node is smaller."""
        keys = set(self.segments)
        out = []
        for s in sorted(self.segments):
            back = Segment(s.to_place, self.reverses[(s.to_place, s.to_dstate)],
                           s.place, self.reverses[(s.place, s.dstate)])
            if back not in keys or (s.place, s.dstate) <= (back.place, back.dstate):
                out.append(s)
        return out

    def place_dstate(self, visit: int, dstate: int) -> int:
        """The place dstate that dstate ``dstate`` of ``visit`` is (A1's rotation)."""
        if visit in self.aligned:
            if dstate not in self.aligned[visit]:
                raise ValueError(f"dstate {dstate} of visit {visit} is judged spurious")
            return self.aligned[visit][dstate]
        return (dstate + self.rotation[visit]) % len(self.stars[self.place_of[visit]])

    def visit_dstate(self, visit: int, place_dstate: int) -> int:
        """The dstate of ``visit`` that is dstate ``place_dstate`` of its place."""
        if visit in self.aligned:
            back = {d: i for i, d in self.aligned[visit].items()}
            if place_dstate not in back:
                raise ValueError(f"visit {visit} did not see dstate {place_dstate} of its place")
            return back[place_dstate]
        return (place_dstate - self.rotation[visit]) % len(self.stars[self.place_of[visit]])

    def visits_of(self, place: int) -> list[int]:
        return sorted(v for v, p in self.place_of.items() if p == place)

    def key(self) -> tuple:
        """What makes two candidate maps equal (SPEC: place/2 and rotation/2)."""
        return tuple(sorted((v, self.place_of[v], self.rotation[v]) for v in self.place_of))


@dataclass
class Result:
    """What a solve says: the preferred map (None when no map exists), whether
    it is the only optimal one, and the candidate count when asked for."""

    map: TopoMap | None
    unique: bool = False
    optimal: list[TopoMap] = field(default_factory=list)
    cost: tuple[int, ...] = ()
    priority: tuple[int, ...] = ()          # the priority of each cost level
    candidates: int | None = None
    capped: bool = False
    #: The true choice atoms of the preferred model (abducer.CHOICE_NAMES).
    chosen: frozenset = field(default_factory=frozenset, compare=False, repr=False)
    #: The Control's conflict limit stopped the search before it finished
    #: (IncrementalAbducer ``conflicts``): ``map`` is then the map proven
    #: optimal, its uniqueness unknown, or the best found, not proven preferred.
    limited: bool = False

    @property
    def satisfiable(self) -> bool:
        return self.map is not None

    @property
    def misperceived(self) -> tuple[Misperceived, ...]:
        """What the preferred map judged wrong (SPEC section 7)."""
        return () if self.map is None else self.map.misperceived


class Decoder:
    """Turns models into TopoMaps, knowing the stars of the visits seen."""

    def __init__(self) -> None:
        self.laws: dict[int, dict[int, str]] = {}
        self.reverse: dict[int, dict[int, int]] = {}
        # Each shown symbol read once: name and numbers through clingo's
        # C interface cost several calls a symbol, a dict lookup one hash;
        # online, nearly every symbol of a model was in the model before.
        self._read: dict[clingo.Symbol, tuple[str, tuple[int, ...]]] = {}

    def _parts(self, s: clingo.Symbol) -> tuple[str, tuple[int, ...]]:
        got = self._read.get(s)
        if got is None:
            got = (s.name, tuple(x.number for x in s.arguments)
                   if s.name not in ("misperceived", "mp_choice") else ())
            self._read[s] = got
        return got

    def add(self, obs: Observations) -> None:
        for d in obs.dstates:
            self.laws.setdefault(d.visit, {})[d.index] = d.law
        for r in obs.reverses:
            self.reverse.setdefault(r.visit, {})[r.first] = r.second

    def decode(self, symbols: Iterable[clingo.Symbol]) -> TopoMap:
        place_of: dict[int, int] = {}
        rotation: dict[int, int] = {}
        src: dict[tuple[int, int], tuple[int, int]] = {}
        dst: dict[tuple[int, int], tuple[int, int]] = {}
        wrong: list[Misperceived] = []
        aligned: dict[int, dict[int, int]] = {}
        for s in symbols:
            name, a = self._parts(s)
            if name == "misperceived":
                wrong.append(_misperceived(s))
            elif name == "mp_node":
                aligned.setdefault(a[0], {})[a[1]] = a[3]
            elif name == "at_place":
                place_of[a[0]], rotation[a[0]] = a[1], a[2]
            elif name == "src":
                src[(a[0], a[1])] = (a[2], a[3])
            elif name == "dst":
                dst[(a[0], a[1])] = (a[2], a[3])
        segments = sorted({Segment(*src[o], *dst[o]) for o in src if o in dst})
        stars = {p: tuple(self.laws[p][i] for i in sorted(self.laws[p]))
                 for p in set(place_of.values())}
        reverses = {(p, i): j for p in stars for i, j in self.reverse[p].items()}
        paths = path_classes(stars, reverses, segments)
        return TopoMap(place_of=place_of, rotation=rotation, segments=tuple(segments),
                       paths=paths, stars=stars, reverses=reverses,
                       misperceived=tuple(sorted(wrong)), aligned=aligned)


def _misperceived(symbol: clingo.Symbol) -> Misperceived:
    """``misperceived(V, KIND)`` or ``misperceived(V, KIND(I))`` as a value."""
    visit, item = symbol.arguments
    dstate = item.arguments[0].number if item.arguments else None
    return Misperceived(visit.number, item.name, dstate)


def path_classes(stars: dict[int, tuple[str, ...]], reverses: dict[tuple[int, int], int],
           segments: Sequence[Segment]) -> tuple[MapPath, ...]:
    """A4 classes of place nodes, each named by its smallest node, with its
    places in order along the direction of that node."""
    succ = {(s.place, s.dstate): (s.to_place, s.to_dstate) for s in segments}
    pred = {v: k for k, v in succ.items()}
    seen: set[tuple[int, int]] = set()
    out = []
    for node in sorted((p, d) for p, laws in stars.items() for d in range(len(laws))):
        if node in seen:
            continue
        cls = {node}
        todo = [node]
        while todo:
            n = todo.pop()
            for m in (succ.get(n), pred.get(n), (n[0], reverses[n])):
                if m is not None and m not in cls:
                    cls.add(m)
                    todo.append(m)
        seen |= cls
        root = min(cls)
        start = root
        guard = 0
        while start in pred and guard <= len(cls):
            start = pred[start]
            guard += 1
        order = [start[0]]
        n = start
        while n in succ and len(order) <= len(cls):
            n = succ[n]
            order.append(n[0])
        travelled = any(n in succ for n in cls)
        out.append(MapPath(id=root, places=tuple(order), travelled=travelled))
    return tuple(out)
