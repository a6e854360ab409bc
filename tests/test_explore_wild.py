"""The robot in wild offices' wide corridors and wide junctions (issue 13).

Each case drives the simulated robot as :meth:`SimRobotAgent.leave` does in an
exploration and checks the star it reads where the travel ends against the
ground truth. Worlds: hand-drawn, or wild offices of the development set
(seeds 3001-3003, 5001-5004), never the held-out lists of
``benchmarks/bench_heldout.py``.
"""
from __future__ import annotations

import math

import pytest

import sim.control as control
from bridge.agents import seeing
from bridge.agents.robot import SimRobotAgent, detector_config
from bridge.sweep.run import run_task
from bridge.sweep.tasks import expand
from perception.detector import DetectorConfig, star_from_scans
from sim.corridors import network_world
from sim.geometry import Pose as SimPose
from sim.laws import TRAVEL_LAWS
from sim.robot import Robot
from sim.worlds import load


@pytest.fixture(autouse=True)
def wide(monkeypatch):
    """Every wild-office setting (bridge.agents.seeing.WIDE holds only setting F by default)."""
    monkeypatch.setattr(seeing, "WIDE", frozenset(seeing.WIDE_SETTINGS))
    monkeypatch.setattr(control, "WIDE_LAWS", True)


def _leave(world, place: int, heading: float) -> SimRobotAgent:
    """The robot leaves true place ``place`` along ``heading`` (world frame) by midline."""
    p = world.truth.places[place]
    agent = SimRobotAgent(world, 0)
    agent.robot = Robot(world, pose=SimPose(p.x, p.y, heading), seed=0)
    agent.leave(heading, "midline")
    return agent


def _travelable(laws) -> int:
    return sum(law in TRAVEL_LAWS for law in laws)


def test_a_four_metre_corridor_is_travelled_to_its_far_end() -> None:
    # by hand: a 4 m corridor between two dead ends 14 m apart; the robot starts
    # at one, reads midline (the wide band) and stops at the other
    world = network_world("wide", [(0.0, 0.0), (14.0, 0.0)], [(0, 1)], widths=4.0)
    agent = _leave(world, 0, 0.0)
    pose = agent.robot.pose
    assert world.truth.place_at(pose.x, pose.y, 1.0) == 1
    assert abs(pose.y) < 0.5                                   # along the midline, not a wall
    assert sorted(agent.star.laws) == sorted(d.law for d in world.truth.places[1].star)


@pytest.mark.slow
@pytest.mark.xfail(strict=True, reason="not solved (session 8): the robot stops 2.8 m from the centre of "
                   "a wide oblique junction, (-2.7, -0.8), outside the true place's 1.5 m")
def test_a_wide_oblique_junction_shows_its_three_fragments() -> None:
    # by hand (as tests/sim/test_wild_truth.py): a 4 m west-east corridor with a
    # 4 m stem leaving its junction 50 degrees from the west arm; the robot comes
    # in from the east end. Truth: three travelable dstates at the junction.
    stem = (10 * math.cos(math.radians(230)), 10 * math.sin(math.radians(230)))
    world = network_world("wide-y", [(0.0, 0.0), (-12.0, 0.0), (12.0, 0.0), stem],
                          [(0, 1), (0, 2), (0, 3)], widths=4.0)
    agent = _leave(world, 2, math.pi)
    pose = agent.robot.pose
    assert world.truth.place_at(pose.x, pose.y, 1.5) == 0
    assert _travelable(agent.star.laws) == _travelable(d.law for d in world.truth.places[0].star) == 3
    # perception's defaults (the narrow band, gateways only up to the first branch
    # point, 45-degree pairing) read the same scans with no three ways on
    old = star_from_scans(agent.buffer, agent.star.center, None,
                          DetectorConfig(lpm=detector_config().lpm._replace(size_m=16.0)))
    assert old is None or _travelable(old.laws) != 3


@pytest.mark.slow
def test_a_dev_wild_office_corridor_wider_than_three_metres_is_travelled() -> None:
    # wild-office:3:3001 (development set): T0 is a dead end of a 3.6 m corridor
    # whose fragment read none before (walls beyond the 1.5 m band); the robot
    # now follows it to the next true place, T1
    world = load("wild-office:3:3001")
    assert max(world.meta["widths"]) > 3.0
    t0 = world.truth.places[0]
    out = [d for d in t0.star if d.law in TRAVEL_LAWS][0]
    agent = _leave(world, 0, out.heading)
    pose = agent.robot.pose
    assert world.truth.place_at(pose.x, pose.y, 1.5) == 1
    assert _travelable(agent.star.laws) == _travelable(d.law for d in world.truth.places[1].star)


@pytest.mark.slow
def test_clutter_is_filled_only_when_box_shaped_on_a_develop_office(monkeypatch) -> None:
    # random-office:3:3006 (development list, comfort band): with gateways read
    # through junctions and clutter filled by area alone (session 8's rule), the
    # room fronts the robot sees through their doors (lines of wall, free on both
    # sides) are filled as clutter and the run ends after 6 places of 8 ("came
    # back to the place it left, twice"); with the box-shape rule it is the true map
    monkeypatch.setattr(seeing, "WIDE", frozenset({"clutter", "junctions"}))
    monkeypatch.setattr(control, "WIDE_LAWS", False)

    def correct() -> bool:
        row = run_task(expand(["random-office:3:3006"], [0], [("default", 0.0)], [1], ["lpm"])[0])
        return bool(row["correct"])

    assert correct()
    monkeypatch.setattr(seeing, "CLUTTER_MIN_SIDE_M", 0.0)
    monkeypatch.setattr(seeing, "CLUTTER_MAX_SIDE_M", math.inf)
    assert not correct()


def test_gated_keeps_the_wide_band_out_of_the_stop_test(monkeypatch) -> None:
    # session 14: with ``gated`` the travel's stop test reads laws by the narrow band (the wide
    # band read a half-seen hall's inward projection deadend a metre early: develop
    # random-office:5:3004 stopped elsewhere); a visit's star still asks the wide band
    monkeypatch.setattr(seeing, "WIDE", frozenset({"wider", "walls", "gated"}))
    assert detector_config().star.wide_band_m is None
    assert seeing.star_config().star.wide_band_m is not None
    assert seeing.star_config().star.wide_walls_midline
    assert seeing.star_config().star.wide_min_halfwidth_m == 0.0
    monkeypatch.setattr(seeing, "WIDE", frozenset({"wider", "mouths"}))
    assert detector_config().star.wide_band_m == seeing.star_config().star.wide_band_m
    assert seeing.star_config().star.wide_min_halfwidth_m == seeing.WIDE_GATEWAY_HALFWIDTH_M
