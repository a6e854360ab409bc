"""Disambiguating exploration (issue 13, session 6): when the abducer has more
than one equally preferred map, the robot drives a travel whose outcome the
maps predict differently, and a run that ends still ambiguous says so.

The recorded case is a development-set world (``random-office:4:3004``),
never one of the held-out lists of ``benchmarks/bench_heldout.py``.
"""
from __future__ import annotations

import dataclasses
from pathlib import Path

import pytest

from bridge.abduce.abducer import solve
from bridge.abduce.topomap import Result, Segment, TopoMap, path_classes
from bridge.agents.disambiguate import STOP_AMBIGUOUS, ambiguity_departure, star_from, telling_departure
from bridge.agents.explore import explore_world, stop_reason
from bridge.agents.navigation import STOP_DONE, next_departure
from bridge.facts.schema import Observations, parse_file
from bridge.report.truth import partition_is_true, visit_true_places
from sim.worlds import load

RECORDED = Path(__file__).parent / "data" / "disambiguation" / "random-office-4-3004.lp"
#: The visit after which the recorded run's preferred map had nothing left to explore.
AMBIGUOUS_AT = 20

T = ("midline", "midline", "midline")     # a T junction's three ways
END = ("midline", "deadend")                # a dead end, entered along its corridor


def _map(place_of: dict[int, int], segments: list[Segment], stars: dict[int, tuple[str, ...]]) -> TopoMap:
    """A map with every visit at rotation 0; reverses pair dstate i with i + n/2 (n even),
    or a star's first two dstates (a dead end)."""
    reverses = {}
    for p, laws in stars.items():
        n = len(laws)
        for i in range(n):
            reverses[(p, i)] = (i + n // 2) % n if n % 2 == 0 else (1 - i if i < 2 else i)
    segs = tuple(sorted(segments))
    return TopoMap(place_of=place_of, rotation={v: 0 for v in place_of}, segments=segs,
                   paths=path_classes(stars, reverses, segs), stars=stars, reverses=reverses)


def _two_maps() -> tuple[TopoMap, TopoMap]:
    """Visit 0 at a 4-way place 0; in map A its dstate 1 leads to a dead end
    (place 1), in map B to a T (place 2); both agree on dstate 0 (to place 3)."""
    four = ("midline",) * 4
    stars = {0: four, 1: END, 2: T, 3: END}
    both = [Segment(0, 0, 3, 0)]
    a = _map({0: 0, 1: 1, 2: 2, 3: 3}, both + [Segment(0, 1, 1, 0)], stars)
    b = _map({0: 0, 1: 1, 2: 2, 3: 3}, both + [Segment(0, 1, 2, 0)], stars)
    return a, b


def test_a_travel_to_a_different_star_tells_two_maps_apart() -> None:
    a, b = _two_maps()
    tell = telling_departure(a, b, 0)
    assert tell is not None and (tell.dstate, tell.travels, tell.sure) == (1, 1, True)


def test_equal_maps_have_no_telling_travel() -> None:
    a, _ = _two_maps()
    assert telling_departure(a, a, 0) is None
    assert ambiguity_departure([a], 0) is None          # one optimal map: nothing to tell


def test_a_segment_only_one_map_has_is_the_fallback() -> None:
    a, b = _two_maps()
    b = dataclasses.replace(b, segments=tuple(s for s in b.segments if s.dstate != 1))
    tell = telling_departure(a, b, 0)
    assert tell is not None and (tell.dstate, tell.travels, tell.sure) == (1, 1, False)


def test_the_difference_may_lie_two_travels_on() -> None:
    """A and B both put dstate 1 at a same-looking T (places 2 and 4), whose
    onward ways differ: a dead end (A) against another T (B)."""
    four = ("midline",) * 4
    stars = {0: four, 1: END, 2: T, 3: END, 4: T}
    common = [Segment(0, 0, 3, 0), Segment(2, 1, 1, 0), Segment(4, 1, 2, 0)]
    a = _map({v: v for v in range(5)}, common + [Segment(0, 1, 2, 0)], stars)
    b = _map({v: v for v in range(5)}, common + [Segment(0, 1, 4, 0)], stars)
    tell = telling_departure(a, b, 0)
    assert tell is not None and (tell.dstate, tell.travels, tell.sure) == (1, 2, True)
    assert telling_departure(a, b, 0, max_route=1) is None      # beyond the route's reach


def test_a_run_that_ends_ambiguous_says_so_never_done() -> None:
    """A corridor between two dead ends, fully explored: the old stop is
    "done"; not unique, the run says it is ambiguous instead."""
    a = _map({0: 0, 1: 1}, [Segment(0, 0, 1, 0), Segment(1, 0, 0, 0)], {0: END, 1: END})
    assert stop_reason(Result(map=a, unique=True, optimal=[a]), a) == STOP_DONE
    result = Result(map=a, unique=False, optimal=[a, a])
    reason = stop_reason(result, a)
    assert reason == STOP_AMBIGUOUS and not reason.startswith(STOP_DONE)


def _recorded() -> tuple[Observations, list[int]]:
    text = RECORDED.read_text(encoding="utf-8")
    line = next(x for x in text.splitlines() if x.startswith("% true_places"))
    return parse_file(str(RECORDED)), [int(p) for p in line.split()[2:]]


def _upto(obs: Observations, last: int) -> Observations:
    part = Observations()
    for v in obs.visits():
        if v <= last:
            part.extend(obs.for_visit(v))
    return part


def test_recorded_ambiguity_the_old_stop_and_the_telling_travel() -> None:
    """After visit 20 the preferred map has nothing left to explore (the old
    explorer stopped there) but is not unique: two 4-way junctions swapped.
    The planner's travel is one along which the two maps predict different
    stars, and it is the one the recorded run drove; after it (visits 21, 22)
    the preferred map is unique and groups the visits as the true places."""
    obs, true_places = _recorded()
    before = solve(_upto(obs, AMBIGUOUS_AT))
    a, b = before.optimal[:2]
    assert not before.unique and next_departure(a, a.place_of[AMBIGUOUS_AT]) is None
    assert a.place_of != b.place_of
    tell = ambiguity_departure(before.optimal, AMBIGUOUS_AT)
    assert tell is not None and tell.sure
    left = next(t for t in obs.travels if t.visit == AMBIGUOUS_AT)
    assert left.dstate == tell.dstate
    seg_a = {(s.place, s.dstate): (s.to_place, s.to_dstate) for s in a.segments}
    seg_b = {(s.place, s.dstate): (s.to_place, s.to_dstate) for s in b.segments}
    start_a = (a.place_of[AMBIGUOUS_AT], a.place_dstate(AMBIGUOUS_AT, tell.dstate))
    start_b = (b.place_of[AMBIGUOUS_AT], b.place_dstate(AMBIGUOUS_AT, tell.dstate))
    if tell.travels == 1:
        assert star_from(a, *seg_a[start_a]) != star_from(b, *seg_b[start_b])
    after = solve(obs)
    assert after.unique and partition_is_true(after.map, true_places)


@pytest.mark.slow
def test_exploring_the_recorded_world_ends_unique_and_true() -> None:
    """The simulated run itself (about a minute): the telling travels were driven."""
    world = load("random-office:4:3004")
    run = explore_world(world, seed=0, max_travels=150, count=False, out=None)
    result = run.results[-1]
    assert run.telling >= 1 and result.unique
    assert partition_is_true(result.map, visit_true_places(world, [v.true_xy for v in run.visits]))
