"""The classic view-based SSH (SPEC section 3) through the API: preferred
identification of steps with dstates, and the capped candidate count.

The encoding is ``asp/views.lp``; this module only runs it and reads the
answers, the way :mod:`bridge.abducer` runs the LPM mode.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import clingo

from bridge.abducer import ASP_DIR, DEFAULT_CAP, count_models
from bridge.schema import Observations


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
