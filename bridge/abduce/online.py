"""Online abduction over a stream of visits, with progress and outputs.

:func:`abduce_online` feeds visits one at a time to the incremental abducer,
prints a live progress line after each (step, places, paths, candidate maps),
and splits the trace when no map explains the latest visit (a kidnapping;
with misperception on some map always exists, so it never splits).
Used by ``explore``, ``replay`` and the team explorer.
"""
from __future__ import annotations

import dataclasses
import sys
from dataclasses import dataclass, field
from typing import Callable, Sequence, TextIO

from bridge.abduce.abducer import IncrementalAbducer
from bridge.abduce.agreeing import sweep_agreeing
from bridge.abduce.program import DEFAULT_CAP
from bridge.abduce.progress import step_line
from bridge.abduce.reopen import _closed, _closed_travels, _reopen
from bridge.abduce.reread import reread_laws
from bridge.abduce.settle import Settle, hold, hold_around, observe, release
from bridge.abduce.topomap import Result
from bridge.facts.schema import Observations


@dataclass
class OnlineRun:
    """Everything an online run learnt: the facts fed, the last result, and
    the candidate count and preferred-map size after every visit."""

    obs: Observations = field(default_factory=Observations)
    result: Result | None = None
    counts: list[int | None] = field(default_factory=list)
    capped: list[bool] = field(default_factory=list)
    cuts: list[int] = field(default_factory=list)
    interrupted: str = ""            # why a signal stopped the run early, or ""
    laws_open: list[int] = field(default_factory=list)  # visits named mp_open (M1o re-read): facts too
    abducer: IncrementalAbducer | None = None   # the online abducer, after the last visit (and the sweep)


def add_visit_online(abducer: IncrementalAbducer, part: Observations, *, count: bool,
                     cap: int, out: TextIO | None,
                     so_far: Observations | None = None,
                     settle: Settle | None = None,
                     reread: bool = False) -> tuple[Result, Observations, bool]:
    """Add one visit to the online abducer; when no map explains it, first
    drop the fewest looks_different facts that allow one
    (:meth:`IncrementalAbducer.repair_appearance`; the dropped facts of
    earlier visits are also removed from ``so_far``, the facts merged so far,
    when given), then, with misperception on, let the latest travels pass a
    place unseen (kind M7, :func:`open_passes`), and when a travel arrives at
    it and there is still no map, split the trace there (a kidnapping;
    never with misperception on). Counts the candidate maps when ``count``
    and prints the progress line. With ``settle``, the visits it settles
    keep their choices (bridge.abduce.settle), released when no map explains
    the visit under them. With ``reread`` (the one-robot explorer), before
    a split the latest visits' laws may be judged misread (:func:`bridge.abduce.reread.reread_laws`, kind M1o). Returns
    the result, the visit's facts as kept, and whether the trace was split."""
    v = part.visits()[0]
    if settle is not None:
        hold(settle, abducer)
    result = add_visit_closed(abducer, part)
    split = False
    if not result.limited:     # a solve the conflict limit stopped is no proof that no map exists
        result, part, split = _explain(abducer, result, part, so_far, settle, out, reread)
    if settle is not None:
        observe(settle, result, abducer.visits)
    _count(abducer, result, count, cap)
    if out:
        topo = result.map
        if topo is None:
            step_line(out, f"step {v:3d}: " + ("the solve stopped at the conflict limit, no map found"
                                               if result.limited else "no map explains the observations"))
        else:
            more = "+" if result.capped else ""
            more += ", the solve stopped at the conflict limit" if result.limited else ""
            wrong = f", {len(topo.misperceived)} misperceived" if topo.misperceived else ""
            wrong += f", settled to visit {settle.upto}" if settle is not None and settle.upto >= 0 else ""
            step_line(out, f"step {v:3d}: {topo.num_places} places, {topo.num_paths} paths, "
                           f"{topo.num_segments} segments{wrong}, candidates {result.candidates}{more}"
                           + ("" if result.unique or result.limited else " (preferred map not unique)"))
    return result, part, split


def _explain(abducer: IncrementalAbducer, result: Result, part: Observations, so_far: Observations | None,
             settle: Settle | None, out: TextIO | None, reread: bool = False) -> tuple[Result, Observations, bool]:
    """What :func:`add_visit_online` does after the first solve of visit
    ``part``: appearance repair, M7's passes, the revisit search, with
    ``reread`` the misread laws (M1o), and the trace split when still no map
    explains it (the result, the visit's facts as kept, and whether the
    trace was split)."""
    v = part.visits()[0]
    if result.map is None and (part.looks_different or (so_far is not None and so_far.looks_different)):
        result, part = _repair_appearance(abducer, part, so_far, out)
    if result.map is None:
        result = _open_passes_settled(abducer, v, settle, out)
    for back in range(min(REVISIT_BACK, len(abducer.visits))):
        result = open_for_revisit(abducer, abducer.visits[-1 - back], result, out)
    if result.map is None and part.travels and reread and not result.limited:
        result = reread_laws(abducer, v, out)
    if result.map is None and part.travels and not result.limited:
        if out:
            print(f"visit {v}: no map explains it; splitting the trace here "
                  f"(the robot was moved without notice)", file=out)
        return abducer.cut(v), dataclasses.replace(part, travels=[], lengths=[]), True
    return result, part, False


def _repair_appearance(abducer: IncrementalAbducer, part: Observations, so_far: Observations | None,
                       out: TextIO | None) -> tuple[Result, Observations]:
    """Appearance (A9) is a fallible sensor: before believing in a kidnapping
    or a place passed unseen, drop the fewest looks_different facts that
    allow a map. The result, and the visit's facts without the dropped ones."""
    before = set(abducer.dropped)
    result = abducer.repair_appearance()
    gone = abducer.dropped - before
    if gone:
        if out:
            print(f"visit {part.visits()[0]}: no map explains it with the appearance facts; dropping "
                  f"looks_different {sorted(gone)}", file=out)
        part = part.without_different(gone)
        if so_far is not None:
            so_far.looks_different[:] = so_far.without_different(gone).looks_different
    return result, part


def add_visit_closed(abducer: IncrementalAbducer, part: Observations) -> Result:
    """Add one visit and solve; with misperception on, the travel arriving at
    it is first closed to kind M7 (a travel that passed a place unseen,
    asp/misperception.lp), which online is a last resort (:func:`open_passes`)."""
    if not abducer.consts.get("misperception") or not part.travels:
        return abducer.add_visit(part)
    abducer.add_visit(part, solve=False)
    abducer.assign(_closed(part.visits()[0]), True)
    return abducer.preferred()


def open_passes(abducer: IncrementalAbducer, visit: int, out: TextIO | None = None) -> Result:
    """When no map explains the visits up to ``visit``: open the latest
    travels closed to M7, 1, 2, 4, ... of them, until a map does. The ones
    its preferred map passes stay open (later visits may still explain them
    otherwise), the others are closed again. Single-shot, M7 is one more
    kind at its cost; online this bounds its search to the visits where
    nothing else explains (dropping any of many travels would do)."""
    closed = _closed_travels(abducer)
    result, n, opened = abducer.last, 1, []
    while (result is None or result.map is None) and len(opened) < len(closed):
        opened = closed[:n]
        for u in opened:
            abducer.assign(_closed(u), False)
        result = abducer.preferred()
        n *= 2
    if result is None or result.map is None or not opened:
        return result if result is not None else abducer.preferred()
    passed = {m.visit for m in result.map.misperceived if m.kind == "passed"}
    for u in opened:
        if u not in passed:
            abducer.assign(_closed(u), True)
    if out:
        print(f"visit {visit}: no map explains it by misread places; the travel into visit(s) "
              f"{sorted(passed & set(opened))} passed a place unseen (M7)", file=out)
    return abducer.preferred()


def _open_passes_settled(abducer: IncrementalAbducer, visit: int, settle: Settle | None,
                         out: TextIO | None) -> Result:
    """:func:`open_passes` under the settled past; when even that leaves no
    map, the travels it opened are closed again and the settled past is
    released (bridge.abduce.settle.release: first the window before it, then
    all of it) before opening passes again."""
    closed = _closed_travels(abducer)
    result = open_passes(abducer, visit, out)
    while result.map is None and settle is not None and abducer.assumptions:
        for u in closed:
            abducer.assign(_closed(u), True)
        upto = release(settle, abducer, visit)
        if out:
            print(f"visit {visit}: no map with the settled past; now settled to visit {upto}"
                  if upto >= 0 else f"visit {visit}: no map with the settled past; released it", file=out)
        result = abducer.preferred()
        if result.map is None:
            result = open_passes(abducer, visit, out)
    return result


def unrecognised(result: Result, visit: int) -> bool:
    """The preferred map says ``visit`` is a revisit it did not recognise (P2/P4)."""
    return any(m.visit == visit and m.kind == "unrecognised" for m in result.map.misperceived)


#: How many of the latest travels open_for_revisit may open to M7 at most
#: (8 in session 6; with P6's cheaper passes the 8-travel solve took up to
#: 86 s on Intel, docs/results/real-logs.md (session 7)).
REVISIT_OPEN_MOST = 4

#: How many of the latest visits open_for_revisit is asked about after each
#: visit: the latest, and the one before it, whose revisit a passed travel
#: *out of* it may be what keeps apart (a place missed on the way on: Intel's
#: kept-apart revisits that one opened travel frees are the one into the
#: revisit or the one out of it; docs/results/real-logs.md (session 7)). 1: the
#: latest only (session 6).
REVISIT_BACK = 2


def open_for_revisit(abducer: IncrementalAbducer, visit: int, result: Result,
                     out: TextIO | None = None, most: int | None = None) -> Result:
    """With visit positions (asp/position.lp), the preferred map may say that
    ``visit`` stood where an earlier place's visit stood but is elsewhere (kind
    P2, a revisit not recognised). A place passed unseen (M7) on one of the
    latest travels, closed to M7 online, may be what keeps the revisit apart:
    open the latest closed travels, 1, 2, 4, ... of them (at most ``most``,
    default REVISIT_OPEN_MOST) and
    keep the cheapest map that is cheaper (priority 4 first) and recognises
    the revisit; the travels its map passes stay open. Otherwise nothing
    changes. A cheaper map that still leaves the revisit unrecognised is not
    taken: the travels were opened for the revisit, and such a map is cheaper
    only by something else the opening allowed (a merge the positions do not
    support, Freiburg's visit 18 before session 6's fix)."""
    if result.map is None or not unrecognised(result, visit):
        return result
    closed = _closed_travels(abducer)
    most = REVISIT_OPEN_MOST if most is None else most
    sizes = [n for n in (1, 2, 4, 8, 16, 32) if n <= min(most, len(closed))]
    return _reopen(abducer, visit, result, [closed[:n] for n in sizes],
                   lambda tried: not unrecognised(tried, visit), out)


def sweep_revisits(abducer: IncrementalAbducer, result: Result, coincide: Sequence[tuple[int, int]] = (),
                   out: TextIO | None = None, settle: Settle | None = None) -> Result:
    """After the last visit: every visit the preferred map still leaves an
    unrecognised revisit (P2/P4), and with SWEEP_PAIRS every later visit of a
    ``coincide`` pair (U, T) that the map keeps apart from U, earliest first,
    gets the travel into it, the travel out of it, and both opened to M7
    (:func:`_reopen`: kept only when cheaper and the revisit is then
    recognised: no P2 item for it, and it is at the place of a visit it
    coincides with). Online, the travel out of a revisit is closed before a
    later visit shows that a place was passed on it; of Intel's kept-apart
    revisits, one opened travel next to the revisit is what most forced
    merges need (docs/results/real-logs.md (session 7)). A no-op without
    positions. With ``settle``, each revisit is tried with the visits
    further than ``settle.sweep_window`` from it held as the map has them
    (``settle.sweep_held``: those of the settled prefix, or all of them)."""
    if result.map is None:
        return result
    partners: dict[int, set[int]] = {}
    for u, t in coincide:
        partners.setdefault(t, set()).add(u)

    def recognised(tried: Result, visit: int) -> bool:
        here = tried.map.place_of.get(visit)
        return not unrecognised(tried, visit) and (
            visit not in partners or any(here is not None and tried.map.place_of.get(u) == here
                                         for u in partners[visit]))
    flagged = {m.visit for m in result.map.misperceived if m.kind == "unrecognised"}
    apart = {t for t in partners if SWEEP_PAIRS and not recognised(result, t)}
    for visit in sorted(flagged | apart):
        if recognised(result, visit) or not (unrecognised(result, visit) or visit in apart):
            continue
        closed = set(_closed_travels(abducer))
        near = [u for u in (visit, visit + 1) if u in closed]
        tries = [[u] for u in near] + ([near] if len(near) == 2 else [])
        if settle is not None:
            hold_around(abducer, result, visit, settle.sweep_window,
                        settle.upto if settle.sweep_held == "prefix" else None)
        result = _reopen(abducer, visit, result, tries, lambda tried, v=visit: recognised(tried, v), out)
    return result


def abduce_online(visits: list[Observations], *, count: bool = True, cap: int = DEFAULT_CAP,
                  consts: dict[str, int] | None = None, out: TextIO | None = sys.stdout,
                  on_step: Callable[[int, Result], None] | None = None,
                  stop: Callable[[], str] | None = None, settle: Settle | None = None,
                  search: tuple[str, ...] | None = None, agreeing: bool | None = None) -> OnlineRun:
    """Add each visit's facts in turn; after each, the preferred map and (when
    ``count``) the candidate count. A visit no map explains starts a new trace.
    ``stop``, asked after each visit, returns why to stop early (a signal) or
    "": the run then ends there, with ``interrupted`` set. ``settle``: settle
    the past (bridge.abduce.settle; None, the default: every visit stays free).
    ``search``: clasp's options of the one thread (IncrementalAbducer's).
    ``agreeing``: end with the star sweep too (None: SWEEP_AGREEING)."""
    abducer = IncrementalAbducer(consts, search=search)
    run = OnlineRun(abducer=abducer)
    for part in visits:
        result, part, split = add_visit_online(abducer, part, count=count, cap=cap, out=out,
                                               so_far=run.obs, settle=settle)
        v = part.visits()[0]
        if split:
            run.cuts.append(v)
        run.obs.extend(part)
        run.counts.append(result.candidates)
        run.capped.append(result.capped)
        run.result = result
        if on_step:
            on_step(v, result)
        run.interrupted = interruption(stop, v)
        if run.interrupted:
            break
    if SWEEP and run.result is not None and not run.interrupted:
        _sweep_end(abducer, run, count, cap, out, settle, SWEEP_AGREEING if agreeing is None else agreeing)
    return run


#: Whether abduce_online ends with :func:`sweep_revisits` (False: session 6),
#: whether the sweep also takes the coincident pairs the map keeps apart, and
#: whether it then sweeps the pairs whose stars agree as read
#: (bridge.abduce.agreeing; issue 11, session 12; replay passes its own choice).
SWEEP = True
SWEEP_PAIRS = True
SWEEP_AGREEING = False


def _sweep_end(abducer: IncrementalAbducer, run: OnlineRun, count: bool, cap: int,
               out: TextIO | None, settle: Settle | None = None, agreeing: bool = False) -> None:
    """The last visit's result after :func:`sweep_revisits`, recounted when it changed."""
    before = run.result
    result = sweep_revisits(abducer, before, run.obs.coincides, out, settle)
    if agreeing:
        result = sweep_agreeing(abducer, result, run.obs, out)
    if result is before:
        return
    _count(abducer, result, count, cap)
    run.result, run.counts[-1], run.capped[-1] = result, result.candidates, result.capped


def _count(abducer: IncrementalAbducer, result: Result, count: bool, cap: int) -> None:
    """``result``'s candidate count (up to ``cap``) when ``count`` and it has a map, else none."""
    result.candidates, result.capped = (abducer.count(cap) if count and result.map is not None
                                        else (None, False))


def interruption(stop: Callable[[], str] | None, visit: int) -> str:
    """Why ``stop`` (asked after ``visit``; None never stops) ends a run early,
    as the run records it (``"SIGINT after visit 3"``), or ""."""
    why = stop() if stop is not None else ""
    return f"{why} after visit {visit}" if why else ""


def earliest_failure(obs: Observations, consts: dict[str, int] | None = None) -> int | None:
    """The first visit after which no map explains the observations, or None."""
    abducer = IncrementalAbducer(consts)
    for v in obs.visits():
        result = abducer.add_visit(obs.for_visit(v))
        if result is None or result.map is None:
            return v
    return None
