"""The checks a map with nothing left to travel asks before it is called
done: one copy for every mode (the one-robot explorer, teams, the views
mode's steering map; issue 13, session 13).

A preferred map that would be complete and unique may still be wrong, and
the robot has evidence the map does not use. Asked in this order, the first
that doubts names why the run is not done:

1. a revisit it may have missed: two visits it keeps apart stood at one spot
   and read one star (:mod:`bridge.agents.revisit`);
2. a control law re-read as misread and not confirmed
   (:mod:`bridge.agents.rereadguard`, ``REREAD_GUARD``), then a star without
   the way the robot came in (:mod:`bridge.agents.wayin`, ``WAY_IN_CHECK``);
3. a short cycle its travels do not close (:mod:`bridge.agents.cycles`,
   ``CHECK_CYCLES``);
4. a dead end whose own scans saw open space no dstate covers
   (:mod:`bridge.agents.deadends`, ``CHECK_DEAD_ENDS``);
5. an opening read as a door whose scans, read with the ``narrow`` rule,
   open a fragment: a corridor 1.1-1.2 m wide (:mod:`bridge.agents.narrowopenings`,
   ``CHECK_NARROW_OPENINGS``).

Checks 1 and 3 compare odometry between visits, which means something only
within one odometry frame. One robot has one frame (``frame_of`` None: every
visit compared with every other, as the explorer always did); a team's
robots each start in a frame of their own and a kidnapped robot's frame
jumps, so there the frame is the visit's trace (``frame_of``: visit -> the
first visit of its trace), the only frame the team knows: a revisit or a
cycle is checked only among the visits of one trace. Checks 2, 4 and 5 read one
visit at a time. :func:`refuted` is the explorer's step after each visit
that takes, of the maps whose short cycles close, the preferred one
(``REFUTE_MERGES``); it sums displacements of many travels, so it is for one
frame only.
"""
from __future__ import annotations

from typing import Collection, Mapping, Sequence, TextIO

from bridge.agents import cycles, deadends, narrowopenings, rereadguard, wayin
from bridge.agents.navigation import STOP_DONE
from bridge.agents.revisit import missed_revisit_reason, missed_revisits
from bridge.facts.schema import Observations


def travels_of(*parts: Observations) -> list[tuple[int, int]]:
    """(from visit, to visit) of every travel in ``parts``."""
    return [(t.visit, t.to_visit) for part in parts for t in part.travels]


def centres_of(visits: Sequence) -> dict[int, tuple[float, float]]:
    """Each visit's star centre (odometry frame, m); ``visits``: the
    explorer's :class:`bridge.agents.explore.VisitRecord`."""
    return {r.visit: r.center for r in visits}


def refuted(abducer, result, travels: Sequence[tuple[int, int]], visits: Sequence,
            out: TextIO | None = None):
    """``result``, or with :data:`bridge.agents.cycles.REFUTE_MERGES` the map
    the refuting (``REFUTE_MODE``) takes for it when a short cycle of it does
    not close by ``travels`` (one odometry frame: one robot's)."""
    if not cycles.REFUTE_MERGES:
        return result
    refute = cycles.close_open_cycles if cycles.REFUTE_MODE == "closing" else cycles.refute_open_merges
    return refute(abducer, result, travels, centres_of(visits),
                  {r.visit: len(r.star.dstates) for r in visits}, out)


def _frames(visits: Sequence, frame_of: Mapping[int, int] | None) -> list[list]:
    """``visits`` grouped by odometry frame, each group in visit order (one
    group when ``frame_of`` is None)."""
    if frame_of is None:
        return [list(visits)]
    groups: dict[int, list] = {}
    for rec in visits:
        groups.setdefault(frame_of.get(rec.visit, rec.visit), []).append(rec)
    return list(groups.values())


def missed(visits: Sequence, place_of: Mapping[int, int],
           frame_of: Mapping[int, int] | None = None) -> list[tuple[int, int]]:
    """:func:`bridge.agents.revisit.missed_revisits` within each frame, in the
    order of the later visit, then the earlier."""
    found = [p for group in _frames(visits, frame_of) for p in missed_revisits(group, place_of)]
    return found if frame_of is None else sorted(found, key=lambda p: (p[1], p[0]))


def open_short_cycles(place_of: Mapping[int, int], travels: Sequence[tuple[int, int]], visits: Sequence,
                      frame_of: Mapping[int, int] | None = None) -> list[cycles.MapCycle]:
    """:func:`bridge.agents.cycles.open_cycles` of the travels of each frame
    (a travel joins two visits of one frame), worst first."""
    if frame_of is None:
        return cycles.open_cycles(place_of, travels, centres_of(visits))
    found = []
    for group in _frames(visits, frame_of):
        here = {rec.visit for rec in group}
        own = [(u, w) for u, w in travels if u in here and w in here]
        found += cycles.open_cycles(place_of, own, centres_of(group))
    return sorted(found, key=lambda c: -c.error_m / max(c.length_m, 1e-9))


def doubt(topo, visits: Sequence, obs: Observations | None = None, laws_open: Collection[int] = (),
          frame_of: Mapping[int, int] | None = None) -> str | None:
    """Why ``topo``, with nothing left to travel, may not be done (the
    module's checks in order; ``visits``: the run's visit records, ``obs``:
    its facts, None to skip the cycles; ``laws_open``: visits whose laws the
    abducer may re-read), or None: it is done."""
    pairs = missed(visits, topo.place_of, frame_of)
    if pairs:
        return missed_revisit_reason(pairs)
    why = rereadguard.reread_reason(topo, visits, laws_open) or wayin.way_in_reason(visits)
    if why:
        return why
    if cycles.CHECK_CYCLES and obs is not None:
        still = open_short_cycles(topo.place_of, travels_of(obs), visits, frame_of)
        if still:
            return cycles.open_cycle_reason(still)
    if deadends.CHECK_DEAD_ENDS:
        seen_open = deadends.open_dead_ends(visits)
        if seen_open:
            return deadends.open_dead_end_reason(seen_open)
    if narrowopenings.CHECK_NARROW_OPENINGS:
        narrow = narrowopenings.narrow_openings(visits)
        if narrow:
            return narrowopenings.narrow_opening_reason(narrow)
    return None


def checked(reason: str, topo, visits: Sequence, obs: Observations | None = None,
            laws_open: Collection[int] = (), frame_of: Mapping[int, int] | None = None) -> str:
    """``reason`` (why nothing is left to drive), or when it is
    :data:`STOP_DONE` and :func:`doubt` doubts the map, the doubt."""
    if reason != STOP_DONE:
        return reason
    return doubt(topo, visits, obs, laws_open, frame_of) or reason
