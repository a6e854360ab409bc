"""A robot started at the corner of a wide corridor sees a place there (issue 13,
session 11: ``bridge.agents.seeing.TURNS_WHERE_NONE``).

Hand-drawn world: a corridor 3 m wide arriving from the west at the origin and
leaving it turned 63 degrees left, its outer walls mitred (the true turn of
develop ``wild-office:4:12001:3``'s start, where the run ended "perception
finds no place"). By the ground truth's rule the corner is a place with two
paths, each ending there: a midline dstate along each arm and a dead end the
other way. (Perception's fixed-window rule does find the same corner 2.4 m
wide; at 3 m it measures the bend at about 46 degrees, below its 50.)
"""
from __future__ import annotations

import math

import numpy as np
import pytest

from bridge.agents import seeing
from bridge.agents.robot import ExploreError, SimRobotAgent
from perception.angles import angle_diff
from sim.corridors import corridor, network_world, side_room
from sim.geometry import Pose, union_boundary
from sim.truth import truth_from_graph
from sim.world import World

TURN = math.radians(63.0)
WIDTH = 3.0
NODES = [(0.0, 0.0), (-10.0, 0.0), (10.0 * math.cos(TURN), 10.0 * math.sin(TURN))]


@pytest.fixture
def corner() -> World:
    """The two arms (overlapping by 0.1 m, as union_boundary needs) and the wedge that
    mitres their outer walls."""
    h = WIDTH / 2
    mitre = (h * math.tan(TURN / 2) + 0.05, -h - 0.05)
    wedge = np.array([(-0.1, 0.0), (-0.1, -h), mitre,
                      (h * math.sin(TURN) + 0.1 * math.cos(TURN), -h * math.cos(TURN) + 0.1 * math.sin(TURN)),
                      (0.0, 0.1)])
    walls = union_boundary([corridor(NODES[1], NODES[0], WIDTH, extend=0.1),
                            corridor(NODES[0], NODES[2], WIDTH, extend=0.1), wedge])
    return World("corner", walls, Pose(0.0, 0.0, TURN), truth_from_graph(walls, NODES, [(0, 1), (0, 2)]))


def test_the_truth_calls_the_corner_a_place(corner) -> None:
    star = corner.truth.places[0].star
    assert sorted(d.law for d in star) == ["deadend", "deadend", "midline", "midline"]


def test_without_the_corner_rule_the_start_shows_no_place(corner, monkeypatch) -> None:
    monkeypatch.setattr(seeing, "TURNS_WHERE_NONE", False)
    with pytest.raises(ExploreError, match="finds no place"):
        SimRobotAgent(corner, 0).perceive(None)


def test_with_it_the_start_is_the_corner_with_its_true_star(corner, monkeypatch) -> None:
    monkeypatch.setattr(seeing, "TURNS_WHERE_NONE", True)
    star = SimRobotAgent(corner, 0).perceive(None)
    laws = sorted(d.law for d in star.dstates)
    assert laws == ["deadend", "deadend", "midline", "midline"]
    # the travelable dstates leave along the two arms (west, and 63 degrees left of east)
    out = [d.heading_rad for d in star.dstates if d.law == "midline"]
    for arm in (math.pi, TURN):
        assert min(angle_diff(h, arm) for h in out) < math.radians(10.0)
    assert math.dist(star.center, (0.0, 0.0)) < 1.5


def test_a_narrow_corridors_dead_end_is_a_place_only_with_the_rules_where_none(monkeypatch) -> None:
    # a 1.2 m corridor (the wild offices' narrowest): its dead end's gateway measures about
    # 0.5 m half-width, under perception's 0.55 m, so the start shows no place by the usual rules
    world = network_world("narrow", [(0.0, 0.0), (12.0, 0.0)], [(0, 1)], widths=1.2,
                          start=Pose(0.0, 0.0, 0.0))
    monkeypatch.setattr(seeing, "TURNS_WHERE_NONE", False)
    with pytest.raises(ExploreError, match="finds no place"):
        SimRobotAgent(world, 0).perceive(None)
    monkeypatch.setattr(seeing, "TURNS_WHERE_NONE", True)
    star = SimRobotAgent(world, 0).perceive(None)
    assert sorted(d.law for d in star.dstates) == ["deadend", "midline"]
    out = next(d for d in star.dstates if d.law == "midline")
    assert angle_diff(out.heading_rad, 0.0) < math.radians(10.0)


@pytest.mark.parametrize("opening, depth, room", [
    (1.0, 0.6, None), (0.9, 0.15, (4.0, 4.0)), (1.1, 0.15, (4.0, 4.0))])
@pytest.mark.parametrize("x", [9.0, 10.0, 11.0])
def test_beside_an_alcove_or_a_door_the_start_reads_alike(monkeypatch, opening, depth, room, x) -> None:
    # a 1.8 m comfort-band corridor with an alcove (1.0 m wide, 0.6 m deep) or a door (0.9, 1.1 m)
    # into a 4 m room at x = 10: started beside it, the robot reads what it read before
    extras = side_room(10.0, 0.0, "x", 1, 0.9, opening, depth, room)
    world = network_world("side", [(0.0, 0.0), (20.0, 0.0)], [(0, 1)], widths=1.8, extras=extras,
                          start=Pose(x, 0.0, 0.0))

    def seen(flag: bool) -> tuple[str, ...]:
        monkeypatch.setattr(seeing, "TURNS_WHERE_NONE", flag)
        try:
            return tuple(d.law for d in SimRobotAgent(world, 0).perceive(None).dstates)
        except ExploreError:
            return ("no place",)
    assert seen(True) == seen(False)
