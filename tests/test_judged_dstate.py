"""The explorer drives a dstate as the preferred map judges it: a law the
visit misread as ``none`` (M1o) is driven by the map's law, and a dstate no
law can follow is an honest stop, never a crash in the law follower
(held-out FRESH11 ``wild-office:4:13001`` crashed there in session 11 with
the re-read on)."""
from __future__ import annotations

from types import SimpleNamespace

import pytest

from bridge.abduce.topomap import TopoMap
from bridge.agents.explore import judged_dstate
from bridge.agents.robot import ExploreError
from perception.star import StarDstate


def _star(*laws: str) -> SimpleNamespace:
    return SimpleNamespace(dstates=[StarDstate(0.5 * k, law, k, None, True, k) for k, law in enumerate(laws)])


def _topo(place_laws: tuple[str, ...], rotation: int = 0, aligned=None) -> TopoMap:
    """Visit 4 at place 0 under ``rotation`` (or ``aligned``), no segments."""
    return TopoMap(place_of={4: 0}, rotation={4: rotation}, segments=(), paths=(), stars={0: place_laws},
                   reverses={}, aligned=aligned or {})


def test_a_read_law_is_driven_as_read():
    star = _star("midline", "none")
    assert judged_dstate(_topo(("leftwall", "midline")), 4, star, 0).law == "midline"


def test_a_misread_none_is_driven_by_the_maps_law_through_the_rotation():
    star = _star("midline", "none", "deadend")
    d = judged_dstate(_topo(("deadend", "midline", "rightwall"), rotation=1), 4, star, 1)
    assert d.law == "rightwall" and d.heading_rad == star.dstates[1].heading_rad


def test_an_aligned_visit_reads_its_place_dstate_through_the_alignment():
    star = _star("none", "midline")
    topo = _topo(("midline", "leftwall"), aligned={4: {0: 1, 1: 0}})
    assert judged_dstate(topo, 4, star, 0).law == "leftwall"


def test_no_law_either_way_is_an_explore_error():
    with pytest.raises(ExploreError, match="reads no control law"):
        judged_dstate(_topo(("none", "midline")), 4, _star("none", "midline"), 0)


def test_a_dstate_the_map_judges_spurious_is_an_explore_error():
    topo = _topo(("midline",), aligned={4: {1: 0}})
    with pytest.raises(ExploreError, match="reads no control law"):
        judged_dstate(topo, 4, _star("none", "midline"), 0)
