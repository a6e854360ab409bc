"""Travels closed to kind M7 online, and reopening them for a revisit.

Online, every new travel is closed to M7 (a travel that passed a place
unseen, asp/misperception.lp's external ``mp_closed``): M7 is the last
resort. The revisit searches of :mod:`bridge.abduce.online` and
:mod:`bridge.abduce.agreeing` open a few closed travels, keep the map only
when it is cheaper and recognises the revisit, and close the rest again.
(Moved here from bridge.abduce.online in issue 11, session 12, unchanged but
for the message, so that both modules share it.)
"""
from __future__ import annotations

from typing import Callable, TextIO

import clingo

from bridge.abduce.abducer import IncrementalAbducer
from bridge.abduce.topomap import Result

#: What :func:`_reopen` says when it keeps a map (the revisit found by its position).
BY_POSITION = "a revisit by its position"


def _closed(visit: int) -> clingo.Symbol:
    """misperception.lp's external: the travel arriving at ``visit`` may not pass a place (M7)."""
    return clingo.Function("mp_closed", [clingo.Number(visit)])


def _closed_travels(abducer: IncrementalAbducer) -> list[int]:
    """The visits whose arriving travels are closed to M7 now, latest first."""
    return sorted((a.arguments[0].number for a, on in abducer.externals.items()
                   if on and a.name == "mp_closed"), reverse=True)


def _reopen(abducer: IncrementalAbducer, visit: int, result: Result, tries: list[list[int]],
            recognised: Callable[[Result], bool], out: TextIO | None, says: str = BY_POSITION) -> Result:
    """Open each set of closed travels of ``tries`` to M7 in turn; keep the
    cheapest map cheaper than ``result`` of which ``recognised`` holds (the
    revisit ``visit`` recognised; its passed travels stay open), else leave
    everything as it was. ``says``: how the revisit was found (the message)."""
    best, best_opened = result, []
    for opened in tries:
        for u in opened:
            abducer.assign(_closed(u), False)
        tried = abducer.preferred()
        if (tried.map is not None and tried.priority == best.priority and tried.cost < best.cost
                and recognised(tried)):
            best, best_opened = tried, opened
        for u in opened:
            abducer.assign(_closed(u), True)
    if not best_opened:
        abducer.last = result
        return result
    passed = {m.visit for m in best.map.misperceived if m.kind == "passed"} & set(best_opened)
    for u in passed:
        abducer.assign(_closed(u), False)
    if out:
        print(f"visit {visit}: {says}; recognised with the travel into visit(s) "
              f"{sorted(passed)} passing a place unseen (M7)", file=out)
    return abducer.preferred()
