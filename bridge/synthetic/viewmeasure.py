"""How well the view-based map search does on a classic exploration: the
candidate maps of a :class:`~bridge.synthetic.viewworld.ViewTrace` under
``asp/views.lp``, its preferred map, and the true map's cost."""
from __future__ import annotations

import time
from dataclasses import dataclass
from typing import Sequence

import clingo

from bridge.abduce.program import ASP_DIR
from bridge.synthetic.viewworld import ViewTrace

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
