"""No exploration may hang: the explorers' bound on one solve, and the stop it says.

The abducer's solve after a visit proves its preferred map optimal (clasp's
optN: the best model, then the proof that no map with fewer places or
paths exists, then a second optimal model or the proof that there is none).
That proof grows exponentially with the number of visits the map may put
at alike places: on `random-office:6:12001` (a lattice of 4-way junctions
all read ``midline`` on every arm, the map at 45 places for 33 after 74
visits) one visit's solve went from 24 000 conflicts (1 s) to 540 000
(31 s), and the next ones stayed at 230 000-330 000 (24-28 s): the map is
found at once, the time goes to proving it optimal (clasp's ``bb``; main's
``usc`` with core shrinking: 448 000 conflicts, 25 s); the run had not
finished after 2 h 30 min (docs/results/heldout-and-noise.md, "no exploration may hang").

So the explorers (one robot, teams, views) give their abducer a conflict
limit per solve (clasp's solve-limit, :class:`IncrementalAbducer`
``conflicts``): counted in conflicts, not seconds, it stops the same solve
at the same point on every machine and every load, so the same seed still
gives the same run byte for byte, and a run whose solves all stay under it
is exactly the run without it. A solve it stops ends the exploration with
:func:`solve_limit_reason` (never "done", never a trace split: a stopped
search proves nothing).
"""
from __future__ import annotations

from bridge.abduce.topomap import Result

#: Conflicts one solve of an explorer's abducer may take. Chosen on develop
#: runs: the most one solve took on the develop random offices is in
#: docs/results/heldout-and-noise.md, "no exploration may hang" (far below this); on
#: `6:12001` the solves that blew up took 228 000-540 000 (24-41 s of CPU
#: each) and the healthy ones at most 24 000; develop solves at most 31.
SOLVE_CONFLICTS = 200_000

#: The start of the stop reason (bench_heldout's ENDINGS matches it).
STOP_SOLVE_LIMIT = "the abducer did not finish the solve of visit"


def solve_limit_reason(visit: int, result: Result, conflicts: int = SOLVE_CONFLICTS) -> str:
    """Why the run stopped at ``visit``'s ``limited`` solve, and what its map is."""
    if result.map is None:
        what = "no map was found before it"
    elif result.optimal:
        what = "the map is proven preferred, whether it is the only one is not known"
    else:
        what = "the map is the best found before it, not proven preferred"
    return f"{STOP_SOLVE_LIMIT} {visit} within {conflicts} conflicts (the solve limit): {what}"


def solve_stop(visit: int, result: Result, conflicts: int, unexplained: str) -> str | None:
    """Why an explorer ends at ``visit``'s solve, or None when it goes on: the
    solve limit stopped it (:func:`solve_limit_reason`), or no map explains the
    visits (``unexplained``, the explorer's own words)."""
    if result.limited:
        return solve_limit_reason(visit, result, conflicts)
    return unexplained if result.map is None else None
