"""clasp's search for the abducer's solves (single-shot and online, one thread).

Core-guided optimisation (``usc``: lower bounds raised by unsatisfiable
cores) with core shrinking is the default. The slow part of a solve is the
proof that no map is better (the optimum is found early); model-guided
descent (clasp's ``bb``) proves it by refuting one cost after another, the
cores far sooner: online on the 14x14 office the slowest of the first 195
steps 0.5 s CPU instead of 79 s; single-shot 10x10 offices 1.8x less CPU,
and the 14x14 office's places proven in one thread. Single-threaded, so
deterministic; it changes no cost, uniqueness or count, but among equally
good maps the one reported may be another than ``bb`` reports
(docs/results/scale.md, "Issue 12, session 11").

With P7's position tie-break on (``position=1``, ``pos_tiebreak=1``: a
priority whose weights are odometry distances in cm) the cores are the slow
way: the third online step of freiburg-079-corrected's facts did not finish
in an hour with ``usc`` and takes 0.02 s with ``bb`` (docs/results/real-logs.md,
"Issue 11, session 12"), and ``bridge solve FACTS --online`` on a replay's
facts did not finish in 150 s. So those solves descend model-guided.

>>> search_for(None) == SEARCH
True
>>> search_for({"position": 1, "pos_tiebreak": 1})
('--opt-strategy=bb',)
"""
from __future__ import annotations

from typing import Mapping

#: The default: core-guided optimisation with core shrinking.
SEARCH = ("--opt-strategy=usc", "--opt-usc-shrink=min")
#: Model-guided descent (clasp's own default; the search of sessions 1-10).
MODEL_GUIDED = ("--opt-strategy=bb",)


def search_for(consts: Mapping[str, int] | None) -> tuple[str, ...]:
    """The search for a solve with these constants (absent ones at the
    encoding's defaults, both 0): :data:`MODEL_GUIDED` when P7's
    tie-break is on, else :data:`SEARCH`."""
    given = consts or {}
    return MODEL_GUIDED if given.get("position", 0) and given.get("pos_tiebreak", 0) else SEARCH
