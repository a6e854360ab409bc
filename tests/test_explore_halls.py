"""Where a travel ends in a random office beyond the tuned seeds (issue 13).

Each case drives the simulated robot from a true place along one fragment by
its control law, as :meth:`SimRobotAgent.leave` does in an exploration, and
checks the star it reads where the travel ends against the world's ground
truth (same size, same laws, the place it ends at within a metre of the true
one). The worlds are random offices of the development set (seeds 3001 and
up), never the held-out lists of ``benchmarks/bench_heldout.py``.
"""
from __future__ import annotations

import math

import numpy as np
import pytest

from bridge.abduce.topomap import Segment, TopoMap
from bridge.agents.navigation import STOP_DONE, STOP_UNTRAVELABLE, no_departure_reason, untravelable
from bridge.agents.robot import SimRobotAgent, detector_config, star_config
from perception.detector import DetectorConfig, star_from_scans
from perception.grid_rays import GridFrame
from perception.lpm import build_lpm
from perception.places import PlaceCoreConfig, find_place_cores
from perception.skeleton import build_skeleton_graph
from sim.geometry import Pose as SimPose
from sim.robot import Robot
from sim.worlds import load
from tests.sim_recording import straight_scans


def _travel(world_name: str, place: int, heading: float):
    """Leave true place ``place`` of the world along ``heading`` (rad, world
    frame) by midline; the robot (true pose) and the star it arrived at."""
    world = load(world_name)
    p = world.truth.places[place]
    agent = SimRobotAgent(world, 0)
    agent.robot = Robot(world, pose=SimPose(p.x, p.y, heading), seed=0)
    agent.leave(heading, "midline")
    return world, agent


def _true_place_near(world, xy, radius: float = 1.0):
    return world.truth.place_at(xy[0], xy[1], radius)


@pytest.mark.parametrize("world_name, start, heading, end", [
    # a hall at the end of its one corridor: star (midline, none), the far wall stops the robot
    ("random-office:3:3002", 7, 0.0, 8),
    # a hall the corridor runs straight through: star (midline, midline)
    ("random-office:4:3002", 1, 0.0, 2),
])
def test_a_travel_into_a_hall_ends_at_the_hall_with_its_true_star(world_name, start, heading, end) -> None:
    world, agent = _travel(world_name, start, heading)
    pose = agent.robot.pose
    assert _true_place_near(world, (pose.x, pose.y)) == end       # it drove to the hall's centre
    true_laws = sorted(d.law for d in world.truth.places[end].star)
    assert sorted(agent.star.laws) == true_laws


def test_a_hall_crossed_straight_is_no_place_under_the_old_rule() -> None:
    """The same stop read with perception's defaults (hall_ratio 0): a plain
    corridor, as before this issue; the robot's configuration says place."""
    world, agent = _travel("random-office:4:3002", 1, 0.0)
    old = star_from_scans(agent.buffer, agent.star.center, 0.0,
                          star_config()._replace(hall_ratio=0.0))
    assert old is not None and old.is_plain_corridor() and not old.is_place()
    assert old.is_open_place(star_config().hall_ratio)


def _dead_end_scans():
    """Scans of a robot driving east into the dead end of random-office:3:3001
    (true place 2), robot seed 3 (its range noise leaves a few cells of a side
    wall unseen near the end); returned with the last odometry position."""
    world = load("random-office:3:3001")
    robot = Robot(world, pose=SimPose(16.0, 0.0, 0.0), seed=3)
    return straight_scans(robot, lambda r: r.pose.x < 21.4)


def _dead_ends(scans, here, rule: PlaceCoreConfig, lpm_m: float | None = None, skeleton=None) -> list:
    """The dead-end cores that ``rule`` finds in the robot's LPM of ``scans`` centred at ``here``
    (with the robot's skeleton configuration, or ``skeleton``)."""
    cfg = detector_config()
    lpm = build_lpm(scans, here, cfg.lpm if lpm_m is None else cfg.lpm._replace(size_m=lpm_m))
    graph = build_skeleton_graph(lpm.occupancy(), lpm.resolution, skeleton or cfg.skeleton)
    frame = GridFrame(lpm.origin, lpm.resolution)
    return [c for c in find_place_cores(graph, frame, rule) if c.kind == "deadend"]


def test_a_dead_end_is_the_end_wall_seen_ahead() -> None:
    scans, here = _dead_end_scans()
    assert any(math.dist(c.xy, here) < 1.5 for c in _dead_ends(scans, here, detector_config().cores))
    # the old rule (no frontier near the end, in any direction) misses it here, with the
    # frontier of session 4 (the wall seen in bits beside the end is frontier there; the
    # frontier_wall_m rule of session 5 drops it, and the old core rule then finds the end too)
    old_frontier = detector_config().skeleton._replace(frontier_wall_m=0.0)
    assert not _dead_ends(scans, here, PlaceCoreConfig(), skeleton=old_frontier)
    assert _dead_ends(scans, here, PlaceCoreConfig())
    star = star_from_scans(scans, here, 0.0, star_config())
    assert star is not None and sorted(star.laws) == ["deadend", "midline"]


def test_a_corridor_into_unexplored_space_is_no_dead_end() -> None:
    """The rule that finds the dead end must not call a corridor whose end the
    scans have not reached one: the same drive stopped 6 m before the end."""
    scans, _ = _dead_end_scans()
    scans = scans[:8]
    here = (scans[-1][1].x, scans[-1][1].y)
    for rule in (PlaceCoreConfig(), detector_config().cores):
        assert not [c for c in _dead_ends(scans, here, rule, lpm_m=6.0) if c.xy[0] > here[0]]


def test_defaults_keep_the_old_perception() -> None:
    """The new rules are configuration fields off by default (log replay shares these modules)."""
    base = DetectorConfig()
    assert base.hall_ratio == 0.0 and not base.cores.deadend_ahead
    assert base.skeleton.min_frontier_m == 0.0
    robot = detector_config()
    assert robot.hall_ratio > 1.0 and robot.cores.deadend_ahead
    assert robot.skeleton.min_frontier_m > 0
    assert np.isclose(star_config().lpm.size_m, 16.0)


def _two_place_map(far_star: tuple[str, ...], reverses: dict) -> "TopoMap":
    """Place 0 (a dead end) joined to place 1 by one segment along dstate 1 of each."""
    return TopoMap(place_of={0: 0, 1: 1}, rotation={0: 0, 1: 0},
                   segments=(Segment(0, 1, 1, 1), Segment(1, 1, 0, 1)), paths=(),
                   stars={0: ("deadend", "midline"), 1: far_star},
                   reverses={(0, 0): 1, (0, 1): 0, **reverses})


def test_a_run_left_with_fragments_no_law_follows_does_not_say_it_is_done() -> None:
    """A star reading ``none`` both ways along a fragment (a corridor wider than
    the law band) leaves the map possibly incomplete: the stop says so."""
    wide = _two_place_map(("none", "midline", "none", "deadend"),
                          {(1, 0): 2, (1, 2): 0, (1, 1): 3, (1, 3): 1})
    assert untravelable(wide) == [(1, 0), (1, 2)]
    assert no_departure_reason(wide).startswith(STOP_UNTRAVELABLE)
    # a path that ends in a hall: its inward ``none`` has a travelable reverse; done
    hall = _two_place_map(("none", "midline"), {(1, 0): 1, (1, 1): 0})
    assert untravelable(hall) == [] and no_departure_reason(hall) == STOP_DONE
