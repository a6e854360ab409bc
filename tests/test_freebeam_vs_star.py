"""Free-beam nodes against the LPM star on a simulated run (bridge/report/freebeam_vs_star.py).

One exploration of ``tmaze`` (a T junction and three dead ends): at every
visit the free-beam node of the scan nearest the place centre has the star's
type and its openings pair with the star's travelable headings; the junction
and the dead ends are both visited; the markdown table has its header, one
summary row and nothing to list. About 4 s.
"""
from __future__ import annotations

import math

import pytest

from bridge.agents.explore import explore_world
from bridge.report.freebeam_vs_star import (
    SUMMARY_HEADER,
    Settings,
    compare_run,
    paired_directions,
    type_of_count,
    world_table,
)
from sim.worlds import load


@pytest.fixture(scope="module")
def tmaze():
    """The tmaze world, one run of it (seed 0) and its per-visit comparison."""
    world = load("tmaze")
    run = explore_world(world, seed=0, out=None, count=False)
    return world, run, compare_run(world, run, Settings())


def test_pairing_wraps_round_and_is_one_to_one():
    deg = math.radians
    assert paired_directions([deg(359.0), deg(90.0)], [deg(5.0), deg(95.0)], 20.0) == 2
    # two openings near one heading: only one of them pairs with it
    assert paired_directions([deg(0.0), deg(10.0)], [deg(5.0)], 20.0) == 1
    assert paired_directions([deg(0.0)], [deg(30.0)], 20.0) == 0
    assert [type_of_count(n) for n in (0, 1, 2, 3, 5)] == [0, 1, 2, 3, 3]


def test_types_and_directions_agree_at_the_junction_and_dead_ends(tmaze):
    world, run, rows = tmaze
    assert len(rows) == len(run.visits) >= 4
    kinds = {r.true_type for r in rows}
    assert kinds == {1, 3}, f"tmaze visits should be dead ends (I) and the junction (III), got {kinds}"
    for r in rows:
        assert r.star_type == r.true_type, f"visit {r.visit}: the star itself is wrong"
        assert r.scan_type == r.star_type, f"visit {r.visit}: free-beam type {r.scan_type}, star {r.star_type}"
        assert r.scan_dirs_ok, (f"visit {r.visit}: openings {[round(math.degrees(d)) for d in r.scan_dirs]} "
                                f"vs headings {[round(math.degrees(h)) for h in r.star_headings]}")
    # the detector over the visit's scans agrees wherever it has scans to look at (not the start)
    for r in rows[1:]:
        assert r.det_type == r.star_type and r.det_dirs_ok, f"visit {r.visit}: detector {r.det_type}"


def test_table_shape(tmaze):
    _, run, rows = tmaze
    table = world_table("tmaze", rows).splitlines()
    assert table[0] == "### tmaze"
    assert "\n".join(table[2:4]) == SUMMARY_HEADER
    summary = table[4].strip("|").split("|")
    assert len(summary) == 7
    assert summary[1].strip() == str(len(run.visits))
    n = len(run.visits)
    assert summary[2].strip() == f"{n}/{n} (100%)"   # scan type agreement
    # only the start visit (one scan, so no steady stretch for the detector) is listed
    listed = [line for line in table if line.startswith("| 0 |")]
    assert len(listed) == 1 and "detector type" in listed[0]
