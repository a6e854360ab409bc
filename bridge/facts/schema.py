"""The fact schema of SPEC sections 1 and 3, declared once as typed records.

Every predicate a fact file may hold is a NamedTuple here, with its clingo
name and arity, so the same declaration writes facts (``to_fact``), reads them
back from clingo symbols (``from_symbol``) and documents them. Units follow
the SPEC: travel lengths in integer centimetres, headings in integer degrees
0..359 counter-clockwise in the odometry frame of the visit's trace.

>>> Dstate(0, 1, "midline").to_fact()
'dstate(0,1,midline).'
>>> Travel(3, 0, 4, 2).to_fact()
'travel(3,0,2).'
>>> Travel(3, 0, 7, 2).to_fact()
'travel(3,0,7,2).'
"""
from __future__ import annotations

from dataclasses import dataclass, field, fields, replace
from typing import NamedTuple

import clingo

from bridge.facts.syntax import FactFileError, check_fact_text, clingo_message, read_fact_text

#: Control laws along which a robot can travel away from a place.
TRAVEL_LAWS: frozenset[str] = frozenset({"midline", "leftwall", "rightwall"})
#: Control laws of fragments that end at the place: no travel along them.
TERMINAL_LAWS: frozenset[str] = frozenset({"deadend", "none"})
CONTROL_LAWS: frozenset[str] = TRAVEL_LAWS | TERMINAL_LAWS
#: Actions between two steps of the classic view mode (SPEC section 3).
ACTIONS: frozenset[str] = frozenset({"travel", "turn_left", "turn_right", "turn_around"})


def _term(value: int | str) -> str:
    """Render one argument as an ASP term: integers bare, names as constants."""
    if isinstance(value, int):
        return str(value)
    text = str(value)
    if text and (text[0].islower() or text[0] == "_") and text.replace("_", "").isalnum():
        return text
    return '"' + text.replace("\\", "\\\\").replace('"', '\\"') + '"'


def _value(sym: clingo.Symbol) -> int | str:
    """The Python value of a clingo argument (number, constant or string)."""
    if sym.type == clingo.SymbolType.Number:
        return sym.number
    if sym.type == clingo.SymbolType.String:
        return sym.string
    return str(sym)


def _args(fact: tuple) -> tuple:
    """The arguments a record writes: its fields, in order."""
    return tuple(fact)


def _to_fact(fact: tuple) -> str:
    """Render a record as one ASP fact (installed as ``to_fact`` on every record)."""
    return f"{PREDICATES[type(fact)]}({','.join(_term(a) for a in fact.args())})."


class Dstate(NamedTuple):
    """``dstate(V, I, CL)``: visit V has directed path fragment I with control law CL."""

    visit: int
    index: int
    law: str


class Reverse(NamedTuple):
    """``reverse(V, I, J)``: dstates I and J of visit V are the two directions of one fragment."""

    visit: int
    first: int
    second: int


class Travel(NamedTuple):
    """A travel from visit ``visit`` along dstate ``dstate`` to visit ``to_visit``,
    arriving on its dstate ``arrival``. Written as ``travel/3`` when it arrives at
    the next visit, as ``travel/4`` otherwise (several robots numbered together)."""

    visit: int
    dstate: int
    to_visit: int
    arrival: int

    def args(self) -> tuple[int, ...]:
        """``travel/3`` arguments when it arrives at the next visit, else ``travel/4``."""
        if self.to_visit == self.visit + 1:
            return (self.visit, self.dstate, self.arrival)
        return (self.visit, self.dstate, self.to_visit, self.arrival)


class TravelLength(NamedTuple):
    """``travel_length(V, L)``: the travel leaving V was L cm long by odometry."""

    visit: int
    cm: int


class Heading(NamedTuple):
    """``heading(V, I, A)``: dstate I of visit V points at A degrees (odometry frame)."""

    visit: int
    index: int
    degrees: int


class Position(NamedTuple):
    """``position(V, X, Y)`` (extension P, docs/SPEC-extensions.md): visit V stood
    at (X, Y) cm in its trace's odometry frame."""

    visit: int
    x_cm: int
    y_cm: int


class Coincide(NamedTuple):
    """``coincide(U, V)``, U < V (extension P4, docs/SPEC-extensions.md): the
    scans of visits U and V agree in the log's frame as their poses put them
    (perception.coincide), so the poses did not drift between the two visits."""

    earlier: int
    later: int


class LooksSame(NamedTuple):
    """``looks_same(U, V)``, U < V (extension A9, docs/SPEC-extensions.md): the
    panoramas of visits U and V match under some rotation."""

    earlier: int
    later: int


class LooksDifferent(NamedTuple):
    """``looks_different(U, V)``, U < V (extension A9, docs/SPEC-extensions.md):
    the panoramas of visits U and V match under no rotation, so with the
    appearance mode hard they are never one place."""

    earlier: int
    later: int


class View(NamedTuple):
    """``view(T, W)``: classic mode, step T observed view W."""

    step: int
    view: int | str


class Act(NamedTuple):
    """``act(T, A)``: classic mode, the action between step T and T+1."""

    step: int
    action: str


#: The clingo predicate name of each record type.
PREDICATES: dict[type, str] = {}

#: (name, arity) of every input predicate, mapped to its record type.
SIGNATURES: dict[tuple[str, int], type] = {
    ("dstate", 3): Dstate,
    ("reverse", 3): Reverse,
    ("travel", 3): Travel,
    ("travel", 4): Travel,
    ("travel_length", 2): TravelLength,
    ("heading", 3): Heading,
    ("position", 3): Position,
    ("coincide", 2): Coincide,
    ("looks_same", 2): LooksSame,
    ("looks_different", 2): LooksDifferent,
    ("view", 2): View,
    ("act", 2): Act,
}


Fact = (Dstate | Reverse | Travel | TravelLength | Heading | Position | Coincide | LooksSame | LooksDifferent
        | View | Act)

for _kind, _name in ((Dstate, "dstate"), (Reverse, "reverse"), (Travel, "travel"),
                     (TravelLength, "travel_length"), (Heading, "heading"), (Position, "position"),
                     (Coincide, "coincide"),
                     (LooksSame, "looks_same"), (LooksDifferent, "looks_different"),
                     (View, "view"), (Act, "act")):
    PREDICATES[_kind] = _name
    _kind.to_fact = _to_fact  # type: ignore[attr-defined]
    if _kind is not Travel:
        _kind.args = _args  # type: ignore[attr-defined]


@dataclass
class Observations:
    """All input facts of one fact file, in file order, grouped by predicate.

    ``raw`` keeps facts whose arguments have the wrong type (a string where an
    integer belongs) so validation can name them instead of dropping them.
    """

    dstates: list[Dstate] = field(default_factory=list)
    reverses: list[Reverse] = field(default_factory=list)
    travels: list[Travel] = field(default_factory=list)
    lengths: list[TravelLength] = field(default_factory=list)
    headings: list[Heading] = field(default_factory=list)
    positions: list[Position] = field(default_factory=list)
    coincides: list[Coincide] = field(default_factory=list)
    looks_same: list[LooksSame] = field(default_factory=list)
    looks_different: list[LooksDifferent] = field(default_factory=list)
    views: list[View] = field(default_factory=list)
    acts: list[Act] = field(default_factory=list)
    malformed: list[str] = field(default_factory=list)

    @property
    def mode(self) -> str:
        """``lpm`` for local-topology facts, ``views`` for classic view facts."""
        return "views" if (self.views or self.acts) and not self.dstates else "lpm"

    def add_symbol(self, sym: clingo.Symbol) -> None:
        """File one clingo atom under its predicate (unknown predicates are ignored)."""
        key = (sym.name, len(sym.arguments))
        if key not in SIGNATURES:
            return
        vals = [_value(a) for a in sym.arguments]
        kind = SIGNATURES[key]
        ints = {Dstate: (0, 1), Reverse: (0, 1, 2), Travel: (0, 1, 2, 3),
                TravelLength: (0, 1), Heading: (0, 1, 2), Position: (0, 1, 2), Coincide: (0, 1),
                LooksSame: (0, 1),
                LooksDifferent: (0, 1), View: (0,), Act: (0,)}[kind]
        if key == ("travel", 3):
            if not all(isinstance(v, int) for v in vals):
                self.malformed.append(str(sym))
                return
            vals = [vals[0], vals[1], vals[0] + 1, vals[2]]
        elif not all(isinstance(vals[i], int) for i in ints if i < len(vals)):
            self.malformed.append(str(sym))
            return
        record = kind(*vals)
        {Dstate: self.dstates, Reverse: self.reverses, Travel: self.travels,
         TravelLength: self.lengths, Heading: self.headings, Position: self.positions,
         Coincide: self.coincides, LooksSame: self.looks_same,
         LooksDifferent: self.looks_different, View: self.views,
         Act: self.acts}[kind].append(record)

    def facts(self) -> list[Fact]:
        """Every fact, grouped by predicate."""
        return [*self.dstates, *self.reverses, *self.travels, *self.lengths,
                *self.headings, *self.positions, *self.coincides, *self.looks_same, *self.looks_different,
                *self.views, *self.acts]

    def to_text(self) -> str:
        """The observations as a fact file, one fact per line."""
        return "".join(f.to_fact() + "\n" for f in self.facts())

    def extend(self, other: "Observations") -> None:
        """Append every fact of ``other`` (each predicate to its own list)."""
        for f in fields(Observations):
            getattr(self, f.name).extend(getattr(other, f.name))

    def without_different(self, pairs: set[tuple[int, int]]) -> "Observations":
        """A copy without the looks_different facts of ``pairs`` (written
        (earlier, later)), whichever order a fact names its visits in."""
        return replace(self, looks_different=[f for f in self.looks_different
                                              if (min(f), max(f)) not in pairs])

    def trace_starts(self) -> dict[int, int]:
        """Visit -> the first visit of its trace (a visit no travel arrives at
        starts one, SPEC section 1)."""
        came = {t.to_visit: t.visit for t in self.travels}
        start: dict[int, int] = {}
        for v in self.visits():
            start[v] = start[came[v]] if v in came else v
        return start

    def visits(self) -> list[int]:
        """Visit numbers that have dstates, ascending."""
        return sorted({d.visit for d in self.dstates})

    def for_visit(self, visit: int) -> "Observations":
        """The facts that arrive with visit ``visit`` in online use: its star and
        headings, the travel that arrives at it with that travel's length, and
        the appearance facts (extension A9) and the coincide facts (P4) whose
        later visit it is."""
        arriving = [t for t in self.travels if t.to_visit == visit]
        sources = {t.visit for t in arriving}
        return Observations(
            dstates=[d for d in self.dstates if d.visit == visit],
            reverses=[r for r in self.reverses if r.visit == visit],
            travels=arriving,
            lengths=[x for x in self.lengths if x.visit in sources],
            headings=[h for h in self.headings if h.visit == visit],
            positions=[p for p in self.positions if p.visit == visit],
            coincides=[c for c in self.coincides if max(c) == visit],
            looks_same=[a for a in self.looks_same if max(a) == visit],
            looks_different=[a for a in self.looks_different if max(a) == visit],
        )


def parse_text(text: str, origin: str = "<facts>") -> Observations:
    """Read facts from ASP text: facts of any predicate, ``#const``, ``#show`` and
    comments (:mod:`bridge.facts.syntax` rejects anything else, and integers
    clingo would wrap, naming ``origin`` and the line)."""
    check_fact_text(text, origin)
    obs = Observations()
    messages: list[str] = []
    ctl = clingo.Control(["--warn=none"], logger=lambda _code, msg: messages.append(msg),
                         message_limit=1)
    try:
        ctl.add("base", [], text)
        ctl.ground([("base", [])])
    except RuntimeError:
        raise FactFileError(clingo_message(messages, origin, "not a readable fact file")) from None
    for atom in ctl.symbolic_atoms:
        obs.add_symbol(atom.symbol)
    _sort(obs)
    return obs


def parse_file(path: str) -> Observations:
    """Read the facts of a file (see :func:`parse_text`)."""
    return parse_text(read_fact_text(path), origin=path)


def _sort(obs: Observations) -> None:
    """Deterministic order, independent of clingo's atom order."""
    for name in ("dstates", "reverses", "travels", "lengths", "headings", "positions", "coincides",
                 "looks_same", "looks_different", "views", "acts"):
        getattr(obs, name).sort(key=lambda f: tuple((0, a) if isinstance(a, int) else (1, str(a)) for a in f))

