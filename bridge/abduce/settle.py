"""The settled past: an online step whose cost does not grow with the log.

With misperception on, every online step re-optimises the explanation of
*every* visit so far: each visit's choice (a new place, an earlier place
under a rotation, or a misperception alternative: causal.lp's choice,
misperception.lp's ``mp_choice``, ``mp_depart``, ``mp_arrive``,
``mp_passed``) stays free, so the proof that no explanation with fewer
misread items exists grows with the number of items the map carries
(Intel with the crossed-doors rule: 4-40 s a step from visit 55 on, 40
items; docs/results/real-logs.md, session 9).

A visit older than ``window`` visits whose choices have been the same in
the preferred map of the last ``stable`` steps is *settled*: later solves
take its choices as assumptions (every ground choice atom of that visit
true or false as that map had it), so they search only the recent visits.
Settling is a contiguous prefix (visits 0..S), so it is said in one line.
A step whose facts leave no map under the settled past releases it (the
step is solved with the whole past free, as without settling) and the
run says so; later steps settle again. Only the online driver settles:
the encoding, single-shot solving and ``solve`` are unchanged, and with
``Settle`` off (None) the online driver is as before. The preferred map
of a settled run is optimal *given the settled choices*, not necessarily
the optimum of the whole log; the candidate count is the count under them.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import clingo

from bridge.abduce.abducer import Assumptions, IncrementalAbducer
from bridge.abduce.topomap import Result


@dataclass
class Settle:
    """When a visit's choices are settled: older than ``window`` visits
    behind the latest, and the same in the preferred map of the last
    ``stable`` steps."""

    window: int = 20
    stable: int = 3
    #: clasp's optimisation strategy for the run's solves: "bb" (clasp's
    #: default, branch and bound) or "usc" (core-guided: with nothing settled
    #: it proved develop Intel's optima (crossed doors) in half the time, the
    #: same optima; settled, the replay was no faster: 167 s against 145 s)
    opt_strategy: str = "bb"
    #: the end sweep frees the visits this close to the revisit it tries
    sweep_window: int = 5
    #: which of the others the end sweep holds: "prefix", the visits the online
    #: steps held at the end (the settled prefix); "all", every one (session 9:
    #: on develop Freiburg with strong drift and loop closure that kept 6 revisits
    #: apart that the free sweep merges, same-place recall 0.70 -> 0.09;
    #: docs/results/issue11-session10-loop.md)
    sweep_held: str = "prefix"
    #: visit -> (its true choice atoms, steps they have stayed the same)
    seen: dict[int, tuple[frozenset, int]] = field(default_factory=dict)
    upto: int = -1          # the settled prefix: visits 0..upto
    releases: list[int] = field(default_factory=list)   # steps that released it


def _by_visit(chosen: frozenset) -> dict[int, frozenset]:
    """The true choice atoms of a model, by the visit (first argument) they are about."""
    out: dict[int, set] = {}
    for s in chosen:
        out.setdefault(s.arguments[0].number, set()).add(s)
    return {v: frozenset(a) for v, a in out.items()}


def observe(settle: Settle, result: Result, visits: list[int]) -> None:
    """Record the preferred map after a step: how long each visit's choices
    have stayed as they are."""
    if result.map is None:
        return
    now = _by_visit(result.chosen)
    for v in visits:
        mine = now.get(v, frozenset())
        before = settle.seen.get(v)
        settle.seen[v] = (mine, before[1] + 1 if before and before[0] == mine else 1)


def settled_prefix(settle: Settle, visits: list[int]) -> int:
    """The last visit of the longest prefix of ``visits`` that may be settled
    (older than the window, stable long enough), or -1."""
    upto = -1
    if len(visits) <= settle.window:
        return upto
    for v in visits[:len(visits) - settle.window]:
        if settle.seen.get(v, (None, 0))[1] < settle.stable:
            break
        upto = v
    return upto


def choice_literals(atoms: list[clingo.Symbol], chosen: dict[int, frozenset],
                    fixed: set[int]) -> Assumptions:
    """Every choice atom of ``atoms`` about the visits ``fixed``, true when
    ``chosen`` (by visit) has it, else false."""
    return [(atom, atom in chosen.get(atom.arguments[0].number, frozenset()))
            for atom in atoms if atom.arguments[0].number in fixed]


def _hold_prefix(settle: Settle, abducer: IncrementalAbducer) -> None:
    """The abducer's assumptions: the choices of the settled prefix (visits
    0..settle.upto), each visit's as recorded; none when nothing is settled."""
    fixed = {v for v in abducer.visits if v <= settle.upto}
    chosen = {v: settle.seen[v][0] for v in fixed}
    abducer.assumptions = choice_literals(abducer.choice_atoms(), chosen, fixed) if fixed else []


def hold(settle: Settle, abducer: IncrementalAbducer) -> int:
    """Before a step's solve: set the abducer's assumptions to the settled
    prefix's choices (each visit's as recorded) and its optimisation
    strategy. Returns the prefix's last visit, -1 for none."""
    abducer.set_opt_strategy(settle.opt_strategy)
    settle.upto = settled_prefix(settle, abducer.visits)
    _hold_prefix(settle, abducer)
    return settle.upto


def release(settle: Settle, abducer: IncrementalAbducer, visit: int) -> int:
    """No map under the settled past: settle a window less of it (all of it
    when that is nothing). Returns the new settled prefix's last visit, -1
    when everything is free."""
    settle.releases.append(visit)
    keep = [v for v in abducer.visits if v <= settle.upto - settle.window]
    settle.upto = keep[-1] if keep else -1
    _hold_prefix(settle, abducer)
    return settle.upto


def hold_around(abducer: IncrementalAbducer, result: Result, visit: int, window: int,
                upto: int | None = None) -> None:
    """For the end sweep: every visit further than ``window`` from ``visit``
    (and, given ``upto``, in the settled prefix 0..upto) fixed to ``result``'s
    choices (always satisfiable: ``result`` is a model), the others free."""
    fixed = {v for v in abducer.visits if abs(v - visit) > window and (upto is None or v <= upto)}
    abducer.assumptions = choice_literals(abducer.choice_atoms(), _by_visit(result.chosen), fixed)
