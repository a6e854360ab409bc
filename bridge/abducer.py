"""The map abducer: the SSH axioms of ``asp/`` solved by clingo, single-shot or online.

The encoding writes every per-visit rule with the body literal ``step(T)``
(see ``asp/ssh.lp``). For online use this module parses the same files with
clingo's AST and moves those rules into a ``#program step(t)`` part, with
``step(T)`` replaced by ``T = t``: one :class:`clingo.Control` then grounds a
single new visit per call and never an earlier one (Gebser et al.'s
multi-shot solving). The single-shot :func:`solve` grounds the very same
parts at once, so both give the same candidate maps by construction.

Answers come back as :class:`TopoMap` objects: the place of every visit, its
rotation, the segments and the paths in order (SPEC sections 2 and 4).

>>> from bridge.schema import parse_file
>>> result = solve(parse_file(str(ASP_DIR / "examples" / "tmaze.lp")), count=True)
>>> (result.map.num_places, result.map.num_paths, result.map.num_segments)
(4, 2, 3)
>>> result.unique, result.candidates
(True, 1)
"""
from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field
from pathlib import Path as FsPath
from typing import Iterable, NamedTuple, Sequence

import clingo
from clingo import ast

from bridge.schema import Observations

ASP_DIR = FsPath(__file__).resolve().parent.parent / "asp"
#: The files holding the axioms and the preference (display.lp is for the CLI).
CORE_FILES = ("input.lp", "local.lp", "causal.lp", "topology.lp", "metrical.lp",
              "preference.lp", "appearance.lp")
#: Constants and axiom switches, defined in ssh.lp, restated here for online use.
DEFAULT_CONSTS: dict[str, int] = {"head_tol": 30, "head_drift": 10, "len_abs": 100,
                                  "len_rel": 25, "a1": 1, "a2": 1, "a3": 1, "a4": 1,
                                  "a5": 1, "a6": 1, "a7": 1,
                                  "appearance": 1}  # A9 extension: 0 off, 1 hard, 2 soft
DEFAULT_CAP = 100_000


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


@dataclass(frozen=True)
class TopoMap:
    """One candidate map: where every visit is, and what follows from it."""

    place_of: dict[int, int]
    rotation: dict[int, int]
    segments: tuple[Segment, ...]          # directed: observed and implied (A3)
    paths: tuple[MapPath, ...]             # every A4 class, untravelled included
    stars: dict[int, tuple[str, ...]]      # place -> control laws by dstate
    reverses: dict[tuple[int, int], int]   # (place, dstate) -> its reverse dstate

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
    candidates: int | None = None
    capped: bool = False

    @property
    def satisfiable(self) -> bool:
        return self.map is not None


class _StepTransformer(ast.Transformer):
    """Turn ``step(T)`` body literals into ``T = t`` (the part's parameter)."""

    def __init__(self) -> None:
        self.found = False

    def visit_Literal(self, node: ast.AST) -> ast.AST:
        atom = node.atom
        if (node.sign == ast.Sign.NoSign and atom.ast_type == ast.ASTType.SymbolicAtom
                and atom.symbol.ast_type == ast.ASTType.Function
                and atom.symbol.name == "step" and len(atom.symbol.arguments) == 1):
            self.found = True
            param = ast.Function(node.location, "t", [], False)
            guard = ast.Guard(ast.ComparisonOperator.Equal, param)
            return ast.Literal(node.location, ast.Sign.NoSign,
                               ast.Comparison(atom.symbol.arguments[0], [guard]))
        return node.update(**self.visit_children(node))


def _defines_step(stm: ast.AST) -> bool:
    """The rule ``step(T) :- ...`` of the single-shot program."""
    if stm.ast_type != ast.ASTType.Rule or stm.head.ast_type != ast.ASTType.Literal:
        return False
    atom = stm.head.atom
    return (atom.ast_type == ast.ASTType.SymbolicAtom
            and atom.symbol.ast_type == ast.ASTType.Function and atom.symbol.name == "step")


def load_program(ctl: clingo.Control, *, online: bool, extra: str = "") -> None:
    """Add the core axioms to ``ctl``: per-visit rules into ``step(t)`` when
    ``online``, else as written (into ``base``, with ``step(T)`` from facts)."""
    files = [str(ASP_DIR / f) for f in CORE_FILES]
    with ast.ProgramBuilder(ctl) as builder:
        if not online:
            ast.parse_string("step(T) :- dstate(T,_,_).", builder.add)
            ast.parse_files(files, builder.add)
            if extra:
                ast.parse_string(extra, builder.add)
            return
        loc = ast.Location(ast.Position("<step>", 1, 1), ast.Position("<step>", 1, 1))
        stepped: list[ast.AST] = []
        base: list[ast.AST] = []

        def collect(stm: ast.AST) -> None:
            if stm.ast_type == ast.ASTType.Program or _defines_step(stm):
                return
            tr = _StepTransformer()
            new = tr.visit(stm)
            (stepped if tr.found else base).append(new)

        ast.parse_files(files, collect)
        if extra:
            ast.parse_string(extra, collect)
        builder.add(ast.Program(loc, "base", []))
        for stm in base:
            builder.add(stm)
        builder.add(ast.Program(loc, "step", [ast.Id(loc, "t")]))
        for stm in stepped:
            builder.add(stm)


_SHOW = "#show at_place/3. #show src/4. #show dst/4."


def _control(consts: dict[str, int] | None, extra_args: Sequence[str] = ()) -> clingo.Control:
    args = ["--warn=none", *extra_args]
    for name, value in {**DEFAULT_CONSTS, **(consts or {})}.items():
        args += ["-c", f"{name}={int(value)}"]
    return clingo.Control(args)


class _Decoder:
    """Turns models into TopoMaps, knowing the stars of the visits seen."""

    def __init__(self) -> None:
        self.laws: dict[int, dict[int, str]] = {}
        self.reverse: dict[int, dict[int, int]] = {}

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
        for s in symbols:
            a = [x.number for x in s.arguments]
            if s.name == "at_place":
                place_of[a[0]], rotation[a[0]] = a[1], a[2]
            elif s.name == "src":
                src[(a[0], a[1])] = (a[2], a[3])
            elif s.name == "dst":
                dst[(a[0], a[1])] = (a[2], a[3])
        segments = sorted({Segment(*src[o], *dst[o]) for o in src if o in dst})
        stars = {p: tuple(self.laws[p][i] for i in sorted(self.laws[p]))
                 for p in set(place_of.values())}
        reverses = {(p, i): j for p in stars for i, j in self.reverse[p].items()}
        paths = _paths(stars, reverses, segments)
        return TopoMap(place_of=place_of, rotation=rotation, segments=tuple(segments),
                       paths=paths, stars=stars, reverses=reverses)


def _paths(stars: dict[int, tuple[str, ...]], reverses: dict[tuple[int, int], int],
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


def _solve_preferred(ctl: clingo.Control, decoder: _Decoder) -> Result:
    """Optimal models: the preferred map and whether it is unique."""
    ctl.configuration.solve.opt_mode = "optN"
    ctl.configuration.solve.models = 0
    optimal: list[TopoMap] = []
    cost: tuple[int, ...] = ()
    with ctl.solve(yield_=True) as handle:
        for model in handle:
            if model.optimality_proven:
                optimal.append(decoder.decode(model.symbols(shown=True)))
                cost = tuple(model.cost)
                if len(optimal) >= 2:
                    break
    if not optimal:
        return Result(map=None)
    return Result(map=optimal[0], unique=len(optimal) == 1, optimal=optimal, cost=cost)


def count_models(ctl: clingo.Control, cap: int) -> tuple[int, bool]:
    """Every consistent candidate map (opt-mode ignore), up to ``cap``."""
    ctl.configuration.solve.opt_mode = "ignore"
    ctl.configuration.solve.models = cap + 1
    n = 0
    with ctl.solve(yield_=True) as handle:
        for _ in handle:
            n += 1
            if n > cap:
                return cap, True
    return n, False


def solve(obs: Observations, *, count: bool = False, cap: int = DEFAULT_CAP,
          consts: dict[str, int] | None = None) -> Result:
    """Single-shot: ground all visits at once, find the preferred map, and
    count the candidate maps when ``count``."""
    ctl = _control(consts)
    load_program(ctl, online=False, extra=_SHOW)
    ctl.add("base", [], obs.to_text())
    ctl.ground([("base", [])])
    decoder = _Decoder()
    decoder.add(obs)
    result = _solve_preferred(ctl, decoder)
    if count and result.map is not None:
        result.candidates, result.capped = count_models(ctl, cap)
    elif count:
        result.candidates = 0
    return result


class IncrementalAbducer:
    """Online abduction: add one visit (with the travel arriving at it) at a
    time and get the preferred map after each, on one clingo.Control that
    grounds only the new visit's ``step(t)`` part.

    ``ground_log`` records every ground call (part names and arguments), so a
    test can check that no part is ever ground twice. The one exception is
    :meth:`cut` (a kidnapping), which rebuilds the Control once.
    """

    def __init__(self, consts: dict[str, int] | None = None) -> None:
        self._consts = consts
        self._history: list[Observations] = []
        self._ctl = _control(consts)
        load_program(self._ctl, online=True, extra=_SHOW)
        self._decoder = _Decoder()
        self.ground_log: list[list[tuple[str, tuple[int, ...]]]] = []
        self._ground([("base", [])])
        self.visits: list[int] = []
        self.cuts: set[int] = set()
        self.dropped: set[tuple[int, int]] = set()   # looks_different pairs dropped by repair
        self.last: Result | None = None

    def _ground(self, parts: list[tuple[str, list[clingo.Symbol]]]) -> None:
        self.ground_log.append([(name, tuple(a.number for a in args)) for name, args in parts])
        self._ctl.ground(parts)

    def add_visit(self, obs: Observations, *, solve: bool = True) -> Result | None:
        """Ground visit ``v`` (the only visit with dstates in ``obs``) and solve."""
        visits = obs.visits()
        if len(visits) != 1:
            raise ValueError(f"add_visit takes the facts of exactly one visit, got visits {visits}")
        v = visits[0]
        if self.visits and v <= self.visits[-1]:
            raise ValueError(f"visit {v} added after visit {self.visits[-1]}: visits come in order")
        obs = self._kept(obs) if self.cuts or self.dropped else obs
        self._history.append(obs)
        self._decoder.add(obs)
        part = f"obs_{v}"
        self._ctl.add(part, [], obs.to_text())
        self._ground([(part, []), ("step", [clingo.Number(v)])])
        self.visits.append(v)
        if not solve:
            return None
        self.last = _solve_preferred(self._ctl, self._decoder)
        return self.last

    def cut(self, visit: int) -> Result:
        """Drop the travel arriving at ``visit``: the visit starts a new trace
        (the robot was kidnapped). The trace structure is part of every
        ground step after it, so this is the one operation that rebuilds the
        Control: it replays the visits so far, once, without that travel."""
        if visit not in self.visits:
            raise ValueError(f"visit {visit} has not been added")
        self.cuts.add(visit)
        return self._rebuild("rebuilt after cut", visit)

    def repair_appearance(self) -> Result:
        """When hard appearance (A9) leaves no map: drop the fewest
        ``looks_different`` facts that make a map possible, and re-solve.

        The camera is a fallible sensor. The visits so far are solved once
        more with ``appearance=3`` (fewest one-place pairs that look
        different first, then the SPEC's policy); the pairs its preferred
        map puts at one place are dropped for good (:attr:`dropped`) and the
        Control is rebuilt once, as :meth:`cut` does. When even that mode
        finds no map, the travels or stars themselves contradict each other
        and nothing is dropped. Returns the new preferred result."""
        if not self.visits:
            raise ValueError("no visit has been added")
        everything = Observations()
        for obs in self._history:
            everything.extend(obs)
        repair = solve(everything, consts={**(self._consts or {}), "appearance": 3})
        if repair.map is None:
            return self.last if self.last is not None else repair
        place = repair.map.place_of
        clashes = {(min(f), max(f)) for f in everything.looks_different if place[f[0]] == place[f[1]]}
        if not clashes:
            return self.last if self.last is not None else repair
        self.dropped |= clashes
        return self._rebuild("rebuilt without looks_different", self.visits[-1])

    def _rebuild(self, why: str, visit: int) -> Result:
        history = [self._kept(o) for o in self._history]
        fresh = IncrementalAbducer(self._consts)
        fresh.cuts = set(self.cuts)
        fresh.dropped = set(self.dropped)
        for obs in history:
            fresh.add_visit(obs, solve=False)
        self.__dict__.update(fresh.__dict__)
        self.ground_log.append([(why, (visit,))])
        self.last = _solve_preferred(self._ctl, self._decoder)
        return self.last

    def _kept(self, obs: Observations) -> Observations:
        """``obs`` without the travels into cut visits and the dropped
        looks_different facts."""
        keep = [t for t in obs.travels if t.to_visit not in self.cuts]
        sources = {t.visit for t in keep}
        return dataclasses.replace(obs.without_different(self.dropped), travels=keep,
                                   lengths=[x for x in obs.lengths if x.visit in sources])

    def preferred(self) -> Result:
        self.last = _solve_preferred(self._ctl, self._decoder)
        return self.last

    def count(self, cap: int = DEFAULT_CAP) -> tuple[int, bool]:
        """Candidate maps of the visits so far (capped count, and whether capped)."""
        return count_models(self._ctl, cap)


def earliest_failure(obs: Observations, consts: dict[str, int] | None = None) -> int | None:
    """The first visit after which no map explains the observations, or None."""
    abducer = IncrementalAbducer(consts)
    for v in obs.visits():
        result = abducer.add_visit(obs.for_visit(v))
        if result is None or result.map is None:
            return v
    return None
