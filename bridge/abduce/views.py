"""The classic view-based SSH (SPEC section 3) through the API: preferred
identification of steps with dstates, and the capped candidate count.

The encoding is ``asp/views.lp``; this module only runs it and reads the
answers, the way :mod:`bridge.abduce.abducer` runs the LPM mode.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import clingo

from bridge.abduce.abducer import count_models
from bridge.abduce.constants import check_consts
from bridge.abduce.program import ASP_DIR, DEFAULT_CAP
from bridge.facts.schema import Observations


@dataclass
class ViewResult:
    """The preferred identification (step -> first step of its dstate), its
    places (step -> first step of its place), uniqueness and count."""

    dstate_of: dict[int, int] | None
    place_of: dict[int, int] = field(default_factory=dict)
    unique: bool = False
    cost: tuple[int, ...] = ()
    candidates: int | None = None
    capped: bool = False

    @property
    def num_places(self) -> int:
        return len(set(self.place_of.values()))

    @property
    def num_dstates(self) -> int:
        return len(set((self.dstate_of or {}).values()))


def _control(obs: Observations, consts: dict[str, int] | None) -> clingo.Control:
    check_consts(consts or {})
    args = ["--warn=none"] + [x for k, v in (consts or {}).items() for x in ("-c", f"{k}={v}")]
    ctl = clingo.Control(args)
    ctl.load(str(ASP_DIR / "views.lp"))
    ctl.add("base", [], obs.to_text())
    ctl.ground([("base", [])])
    return ctl


def _read(model: clingo.Model) -> tuple[dict[int, int], dict[int, int]]:
    ds, pl = {}, {}
    for s in model.symbols(shown=True):
        if s.name == "dstate_of":
            ds[s.arguments[0].number] = s.arguments[1].number
        elif s.name == "place" and len(s.arguments) == 2:
            pl[s.arguments[0].number] = s.arguments[1].number
    return ds, pl


def solve_views(obs: Observations, *, count: bool = False, cap: int = DEFAULT_CAP,
                consts: dict[str, int] | None = None) -> ViewResult:
    """Preferred map (fewest places, dstates, paths) and optionally the count."""
    ctl = _control(obs, consts)
    ctl.configuration.solve.opt_mode = "optN"
    ctl.configuration.solve.models = 0
    best: list[tuple[dict[int, int], dict[int, int]]] = []
    cost: tuple[int, ...] = ()
    with ctl.solve(yield_=True) as handle:
        for model in handle:
            if model.optimality_proven:
                best.append(_read(model))
                cost = tuple(model.cost)
                if len(best) >= 2:
                    break
    if not best:
        return ViewResult(dstate_of=None, candidates=0 if count else None)
    result = ViewResult(dstate_of=best[0][0], place_of=best[0][1], unique=len(best) == 1,
                        cost=cost)
    if count:
        result.candidates, result.capped = count_models(ctl, cap)
    return result


def print_solution(obs: Observations, *, count: bool, cap: int,
                   consts: dict[str, int] | None) -> int:
    """``bridge solve`` for view facts: print, and return the exit code."""
    result = solve_views(obs, count=count, cap=cap, consts=consts)
    if result.dstate_of is None:
        last = _earliest_failure(obs, consts)
        print("no map explains the observations"
              + (f": none exists after step {last}" if last is not None else ""))
        return 1
    print(f"preferred map: {result.num_places} places, {result.num_dstates} dstates "
          f"(classic view mode)")
    groups: dict[int, list[int]] = {}
    for t, s in sorted(result.dstate_of.items()):
        groups.setdefault(s, []).append(t)
    for s, steps in sorted(groups.items()):
        print(f"  dstate {s}: steps {', '.join(map(str, steps))} (place {result.place_of.get(s)})")
    print("unique: " + ("yes" if result.unique else "no"))
    if count:
        more = " (cap reached: a lower bound)" if result.capped else ""
        print(f"candidate maps: {result.candidates}{more}")
    return 0


def _earliest_failure(obs: Observations, consts: dict[str, int] | None) -> int | None:
    """The first step after which the view facts have no map (prefix search)."""
    steps = sorted(v.step for v in obs.views)
    for last in steps:
        prefix = Observations(views=[v for v in obs.views if v.step <= last],
                              acts=[a for a in obs.acts if a.step < last])
        if solve_views(prefix, consts=consts).dstate_of is None:
            return last
    return None


@dataclass
class ViewMap:
    """The preferred classic map with the shown atoms of ``asp/views.lp``."""

    place_of: dict[int, int]
    dstate_of: dict[int, int]
    on_path: dict[int, tuple[tuple[int, int], str]]     # dstate -> (path id, pos|neg)
    segments: list[tuple[int, int, int, int]]           # observed: (P, D, Q, E)
    unique: bool
    cost: tuple[int, ...] = ()


def preferred_view_map(obs: Observations) -> ViewMap | None:
    """Solve the view facts with the display atoms on; None when no map
    explains them. ``unique``: no second optimal map."""
    ctl = clingo.Control(["--warn=none"])
    ctl.load(str(ASP_DIR / "views.lp"))
    ctl.add("base", [], obs.to_text())
    ctl.ground([("base", [])])
    ctl.configuration.solve.opt_mode = "optN"
    ctl.configuration.solve.models = 0
    best: list[tuple[list[clingo.Symbol], tuple[int, ...]]] = []
    with ctl.solve(yield_=True) as handle:
        for model in handle:
            if model.optimality_proven:
                best.append((list(model.symbols(shown=True)), tuple(model.cost)))
                if len(best) >= 2:
                    break
    if not best:
        return None
    symbols, cost = best[0]
    vm = ViewMap({}, {}, {}, [], unique=len(best) == 1, cost=cost)
    for s in symbols:
        a = s.arguments
        if s.name == "place" and len(a) == 2:
            vm.place_of[a[0].number] = a[1].number
        elif s.name == "dstate_of":
            vm.dstate_of[a[0].number] = a[1].number
        elif s.name == "on_path":
            vm.on_path[a[1].number] = ((a[2].arguments[0].number, a[2].arguments[1].number),
                                       a[3].name)
        elif s.name == "segment":
            vm.segments.append(tuple(x.number for x in a))  # type: ignore[arg-type]
    vm.segments.sort()
    return vm


def consistent(obs: Observations, identification: dict[int, int]) -> bool:
    """Whether the identification (step -> first step of its dstate) is a
    candidate map of the view facts: V1-V9 hold for it."""
    ctl = clingo.Control(["--warn=none", "-c", "v_display=0"])
    ctl.load(str(ASP_DIR / "views.lp"))
    ctl.add("base", [], obs.to_text())
    ctl.ground([("base", [])])
    ctl.configuration.solve.opt_mode = "ignore"
    assumptions = [(clingo.Function("v_ds", [clingo.Number(t), clingo.Number(s)]), True)
                   for t, s in sorted(identification.items())]
    return bool(ctl.solve(assumptions=assumptions).satisfiable)
