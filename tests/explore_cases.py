"""Shared helpers of the exploration tests: a world explored by one robot and
scored against its truth (SPEC section 6's partition)."""
from __future__ import annotations

from bridge.agents import explore
from bridge.report.truth import truth_counts, truth_score, visit_true_places


def explore_scored(world, max_travels: int = 150):
    """``world`` explored by one robot (seed 0, no counts); (the run, its truth score)."""
    run = explore.explore_world(world, seed=0, max_travels=max_travels, count=False, cap=1000)
    score = truth_score(run.results[-1].map, truth_counts(world),
                        visit_true_places(world, [v.true_xy for v in run.visits]))
    return run, score
