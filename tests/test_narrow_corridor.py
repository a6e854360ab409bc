"""A 1.2 m corridor's dead end is a place with the ``narrow`` wild setting
(issue 13, session 10: ``bridge.agents.seeing.WALLED_GATEWAY_HALFWIDTH_M``);
an alcove and a door into a room beside a comfort-band corridor still open no
path fragment with it."""
from __future__ import annotations

import pytest

from bridge.agents import seeing
from bridge.agents.robot import ExploreError, SimRobotAgent
from sim.corridors import network_world, side_room
from sim.geometry import Pose
from sim.laws import TRAVEL_LAWS
from sim.robot import Robot


def _star(world, pose: Pose, settings: frozenset[str], monkeypatch):
    monkeypatch.setattr(seeing, "WIDE", settings)
    # the setting as a usual rule: not the rules asked where none is seen (session 11)
    monkeypatch.setattr(seeing, "TURNS_WHERE_NONE", False)
    agent = SimRobotAgent(world, 0)
    agent.robot = Robot(world, pose=pose, seed=0)
    return agent.perceive(None)


def test_a_narrow_corridors_dead_end_is_a_place_only_with_the_setting(monkeypatch) -> None:
    world = network_world("narrow", [(0.0, 0.0), (14.0, 0.0)], [(0, 1)], widths=1.2)
    with pytest.raises(ExploreError):
        _star(world, Pose(0.0, 0.0, 0.0), frozenset(), monkeypatch)
    star = _star(world, Pose(0.0, 0.0, 0.0), frozenset({"narrow"}), monkeypatch)
    assert sorted(star.laws) == sorted(d.law for d in world.truth.places[0].star) == ["deadend", "midline"]


def _seen(world, pose: Pose, settings: frozenset[str], monkeypatch) -> tuple[str, ...]:
    """The star's laws, or ("no place",)."""
    try:
        return tuple(_star(world, pose, settings, monkeypatch).laws)
    except ExploreError:
        return ("no place",)


@pytest.mark.parametrize("opening, depth, room", [
    (1.0, 0.6, None), (0.9, 0.15, (4.0, 4.0)), (1.0, 0.15, (4.0, 4.0))])
@pytest.mark.parametrize("x", [9.0, 10.0, 11.0])
def test_an_alcove_or_a_door_reads_alike_with_the_setting(monkeypatch, opening, depth, room, x) -> None:
    # a 1.8 m corridor with an alcove (1.0 m wide, 0.6 m deep) or a door (0.9-1.0 m) into a 4 m room
    # at x = 10: standing beside it, the robot reads what it reads without the setting
    # (a plain corridor is no place; no fragment opens into the alcove or the room)
    extras = side_room(10.0, 0.0, "x", 1, 0.9, opening, depth, room)
    world = network_world("side", [(0.0, 0.0), (20.0, 0.0)], [(0, 1)], widths=1.8, extras=extras)
    pose = Pose(x, 0.0, 0.0)
    before = _seen(world, pose, frozenset(), monkeypatch)
    assert _seen(world, pose, frozenset({"narrow"}), monkeypatch) == before
    assert sum(law in TRAVEL_LAWS for law in before) <= 2


@pytest.mark.xfail(strict=True, reason=("not solved (session 10): through a 1.1 m door the room is "
                                        "seen as a cone that does not widen within 3 m, so with the "
                                        "setting, 1 m before the door, it opens a fragment"))
def test_a_wider_door_reads_alike_with_the_setting(monkeypatch) -> None:
    extras = side_room(10.0, 0.0, "x", 1, 0.9, 1.1, 0.15, (4.0, 4.0))
    world = network_world("side", [(0.0, 0.0), (20.0, 0.0)], [(0, 1)], widths=1.8, extras=extras)
    pose = Pose(9.0, 0.0, 0.0)
    assert _seen(world, pose, frozenset({"narrow"}), monkeypatch) == _seen(world, pose, frozenset(), monkeypatch)
