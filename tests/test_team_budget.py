"""The team's travel budget (issue 13, session 14): a verifying team must travel
every segment again by a robot of a second trace before it may say done, so
its budget counts each segment twice; one robot (or no verification) keeps
the one-robot explorer's budget. Hand-made map, no simulation."""
from __future__ import annotations

from bridge.abduce.topomap import Segment, TopoMap
from bridge.agents.navigation import STOP_DONE, TRAVELS_PER_EDGE, travel_budget
from bridge.agents.team.verification import team_budget, team_budget_reason


def _ring() -> TopoMap:
    """Three corridor corners joined in a ring (3 segments, nothing unexplored)."""
    stars = {p: ("midline", "midline") for p in range(3)}
    reverses = {(p, d): 1 - d for p in range(3) for d in (0, 1)}
    # leave by dstate 0 and arrive along dstate 0 (straight on); dstate 1 is the way back
    segs = (Segment(0, 0, 1, 0), Segment(1, 1, 0, 1), Segment(1, 0, 2, 0), Segment(2, 1, 1, 1),
            Segment(2, 0, 0, 0), Segment(0, 1, 2, 1))
    return TopoMap(place_of={0: 0, 1: 1, 2: 2}, rotation={0: 0, 1: 0, 2: 0}, segments=segs,
                   paths=(), stars=stars, reverses=reverses)


def test_a_verifying_team_counts_every_segment_twice() -> None:
    topo = _ring()
    assert len(topo.undirected_segments()) == 3
    assert travel_budget(topo, 1000) == TRAVELS_PER_EDGE * 3            # one robot: 9
    assert team_budget(topo, 1000, verifying=True) == TRAVELS_PER_EDGE * 6
    assert team_budget(topo, 1000, verifying=False) == travel_budget(topo, 1000)
    assert team_budget(topo, 10, verifying=True) == 10                  # the hard cap bounds it


def test_a_run_the_team_budget_ends_says_so_never_done() -> None:
    topo = _ring()
    for verifying in (True, False):
        for travels, cap in ((18, 1000), (10, 10)):
            reason = team_budget_reason(travels, topo, cap, verifying)
            assert reason.startswith("stopped after") and "travel budget" in reason
            assert not reason.startswith(STOP_DONE)
    assert "verify" in team_budget_reason(18, topo, 1000, True)
    assert "hard cap" in team_budget_reason(10, topo, 10, True)
