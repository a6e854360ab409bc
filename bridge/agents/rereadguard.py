"""Which control laws a re-read judged misread a finished map may not rest on
(kind M1o, :mod:`bridge.abduce.reread`; issue 13, session 12).

The re-read lets a visit sit at a place whose star differs from its own in
one control law, the place's law (its first visit's) taken for the true one.
A map that would be done rests on that judgement, and two judgements are not
safe to finish on:

- the visit read a **travel law where the map holds a terminal one** (M1b,
  e.g. ``midline`` judged ``none``): the corridor the visit saw is one the
  map never lets the robot drive, so a place beyond it may be unseen;
- the place's law was **never re-observed**: no visit of the place but its
  first one and the judged visit read that dstate, so it is one reading
  against another, and the map is no more right than the one it refused.

:func:`unconfirmed` names them; :func:`reread_reason` says, for
:func:`bridge.agents.explore.stop_reason`, that the map may be wrong rather
than done (with :data:`REREAD_GUARD`). A judged law read terminal where the
map holds a travel law is driven by the map's law
(:func:`bridge.agents.explore.judged_dstate`), so it is confirmed or refuted
by the travel itself.
"""
from __future__ import annotations

from typing import Collection, Sequence

from bridge.abduce.reread import LAW_KINDS
from bridge.abduce.topomap import Misperceived
from bridge.facts.schema import TRAVEL_LAWS

#: Whether a map that would be done is refused while it rests on a misread
#: law :func:`unconfirmed` names.
REREAD_GUARD = True


def _law(stars: dict, visit: int, dstate: int) -> str | None:
    """The law visit ``visit`` read at its dstate ``dstate`` (``stars``: visit -> star)."""
    star = stars.get(visit)
    return star.dstates[dstate].law if star is not None and dstate < len(star.dstates) else None


def _reobserved(topo, stars: dict, item: Misperceived, place_dstate: int, held: str) -> bool:
    """Whether a visit of the item's place, other than its first and the judged
    one, read the place's dstate ``place_dstate`` as the map holds it."""
    place = topo.place_of[item.visit]
    judged = {(m.visit, m.dstate) for m in topo.misperceived}
    for w in topo.visits_of(place)[1:]:
        if w == item.visit:
            continue
        try:
            i = topo.visit_dstate(w, place_dstate)
        except ValueError:
            continue
        if (w, i) not in judged and _law(stars, w, i) == held:
            return True
    return False


def unconfirmed(topo, visits: Sequence, laws_open: Collection[int]) -> list[tuple[Misperceived, str, str]]:
    """(item, law read, law the map holds) for each law of ``topo`` judged
    misread at a ``laws_open`` visit (M1o's kinds) that a finished map may
    not rest on (module docstring); ``visits``: the run's
    :class:`bridge.agents.explore.VisitRecord`."""
    stars = {rec.visit: rec.star for rec in visits}
    out = []
    for item in topo.misperceived:
        if item.kind not in LAW_KINDS or item.visit not in laws_open or item.visit not in topo.place_of \
                or item.dstate is None:
            continue
        d = topo.place_dstate(item.visit, item.dstate)
        held = topo.stars[topo.place_of[item.visit]][d]
        read = _law(stars, item.visit, item.dstate)
        way_on_judged_absent = read in TRAVEL_LAWS and held not in TRAVEL_LAWS
        if way_on_judged_absent or not _reobserved(topo, stars, item, d, held):
            out.append((item, str(read), held))
    return out


def reread_reason(topo, visits: Sequence, laws_open: Collection[int]) -> str | None:
    """Why a map that would be done may be wrong (with :data:`REREAD_GUARD`), or None."""
    doubts = unconfirmed(topo, visits, laws_open) if REREAD_GUARD and laws_open else []
    if not doubts:
        return None
    named = ", ".join(f"visit {m.visit} {m.kind}({m.dstate}) read {read}, held {held}"
                      for m, read, held in doubts)
    return (f"the preferred map may be wrong: {len(doubts)} control law(s) judged misread (M1o) "
            f"and not confirmed by another visit or a travel: {named}")
