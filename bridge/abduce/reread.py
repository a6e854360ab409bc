"""Re-read the laws of the latest visits before splitting a trace (issue 13).

On large random offices the one-robot explorer's losses had one shape: one
corridor's control law at a place read ``none`` once and ``midline`` on its
other visits, so A1 kept that visit from its place, A2 and A3 soon left no
map, and the explorer split its own trace (as for a kidnapping); every later
place was then new (45 places for 22). A robot that was not moved has not
been kidnapped: before the split, :func:`reread_laws` lets the abducer judge
laws of the latest visits misread (``asp/misperception.lp`` kind M1o: M1 and
M1b at the visits named ``mp_open``, constant ``mp_laws=1``) over the latest
:data:`REREAD_BACK` visits at once, fewest misread laws first, then the
SPEC's fewest places. A map that needs more than :data:`REREAD_MOST` new
misread laws is no misreading but a different place (a kidnapped robot), so
then nothing changes and the trace is split.

A map the explorer would call done while it rests on a law judged misread
here is checked (session 12): the judgement must be confirmed by another
visit of the place, and a travel law judged terminal never is
(:mod:`bridge.agents.rereadguard`); the visits left open are written to
facts.lp as ``mp_open`` facts (:attr:`IncrementalAbducer.laws_open`).
"""
from __future__ import annotations

from typing import TextIO

from bridge.abduce.abducer import IncrementalAbducer, misperception_bound
from bridge.abduce.topomap import Result

#: The most control laws one re-read may judge misread (the shape above is
#: one law at one visit; more would let a kidnapping pass as misreadings).
REREAD_MOST = 1

#: How many of the latest visits a re-read opens (at once: the misreading
#: visit may lie several visits before the one no map explains, e.g. a place
#: read wrongly, a dead end beyond it, and the way back to it; with fewer
#: open, the map may blame the visit that came back, at one place more).
REREAD_BACK = 32

#: The kinds of misperception.lp an open visit's law may be judged (M1, M1b).
LAW_KINDS = ("law", "branch")


def _misread(result: Result) -> set[int]:
    """The visits whose laws ``result``'s preferred map judges misread."""
    return {m.visit for m in result.map.misperceived if m.kind in LAW_KINDS}


def _explains(result: Result, judged_before: int) -> bool:
    """A map, with at most :data:`REREAD_MOST` misread laws more than the
    ``judged_before`` visits already judged misread."""
    bound = misperception_bound(result)
    return result.map is not None and (bound or 0) <= judged_before + REREAD_MOST


def reread_laws(abducer: IncrementalAbducer, visit: int, out: TextIO | None = None) -> Result:
    """When no map explains the visits up to ``visit``: open the laws of the
    latest :data:`REREAD_BACK` visits at once; when a map then explains them
    with at most :data:`REREAD_MOST` misread laws more than before (fewest
    first, then the
    SPEC's fewest places), only the visits it judges misread stay open (the
    same map remains, so it is still preferred) and it is the result. Else
    the open visits are as before (one more rebuild) and the result has no
    map (the caller splits the trace)."""
    before = set(abducer.laws_open)
    opened = set(abducer.visits[-REREAD_BACK:])
    result = abducer.open_laws(before | opened)
    if not _explains(result, len(before)):
        abducer.open_laws(before)
        return Result(map=None)
    result = abducer.open_laws(before | (_misread(result) or opened))
    if out:
        items = ", ".join(f"visit {m.visit} {m.kind}({m.dstate})" for m in result.map.misperceived
                          if m.kind in LAW_KINDS)
        print(f"visit {visit}: no map explains it as read; re-read as misread control "
              f"law(s): {items} (M1o)", file=out)
    return result
