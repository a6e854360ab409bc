"""Team exploration (issue 6, "A team of robots"): robots in unrelated frames share one abducer."""
from __future__ import annotations

import argparse
import json
import math

import numpy as np
import pytest

from bridge.agents.team.loop import explore_team
from bridge.agents.team.members import TeamError, start_places
from bridge.agents.team.scoring import score
from bridge.agents.team.verification import eligible_auction
from bridge.cli.common import load_world
from bridge.cli.team import run_team
from bridge.facts.validate import validate
from perception.angles import angle_diff


@pytest.fixture(scope="module")
def tmaze_pair():
    world = load_world("tmaze")
    return world, explore_team(world, 2, seed=0, out=None)


def test_two_robots_cover_the_tmaze_and_give_the_true_map(tmaze_pair) -> None:
    world, run = tmaze_pair
    s = score(world, run, "dispersed")
    assert run.stopped.startswith("the preferred map has no travelable dstate without a segment")
    assert s.sizes_true and s.partition_true and s.unique
    assert run.covered == set(world.truth.segments) and s.cover_time is not None
    assert all(m.travels > 0 and not m.lost for m in run.members)
    assert len({m.start_place for m in run.members}) == 2


def test_travel4_facts_appear_and_validate(tmaze_pair) -> None:
    _, run = tmaze_pair
    text = run.obs.to_text()
    assert any(t.to_visit != t.visit + 1 for t in run.obs.travels)
    assert any(line.startswith("travel(") and line.count(",") == 3 for line in text.splitlines())
    assert validate(run.obs) == []
    # Two robots' visits interleave in one numbering.
    assert set(run.robot_of) == {0, 1} and run.robot_of != sorted(run.robot_of)


def test_frames_of_the_robots_are_unrelated(tmaze_pair) -> None:
    _, run = tmaze_pair
    a, b = (m.frame for m in run.members)
    turn = angle_diff(a[2], b[2])
    assert turn > math.radians(10) and math.hypot(a[0] - b[0], a[1] - b[1]) > 1.0
    # The odometry pose at the start is the frame applied to the true pose, not the true pose.
    m = run.members[0]
    true0, odom0 = m.agent.robot.trajectory[0], m.agent.robot.odom_trajectory[0]
    assert math.hypot(true0.x - odom0.x, true0.y - odom0.y) > 1.0


def test_kidnapped_robot_is_split_off_and_merged_back() -> None:
    world = load_world("tmaze")
    run = explore_team(world, 2, seed=0, kidnap=(0, 1), out=None)
    assert run.kidnap_visit is not None
    assert run.cuts == [run.kidnap_visit]          # caught at the very visit after the kidnap
    kidnapped = run.members[0].agent.robot
    assert len(kidnapped.kidnaps) == 1
    s = score(world, run, "dispersed")
    assert s.sizes_true and s.partition_true      # the new trace merged into the true map
    assert validate(run.obs) == []


def test_same_seed_same_run() -> None:
    world = load_world("tmaze")
    a = explore_team(world, 2, seed=4, start="same", out=None)
    b = explore_team(world, 2, seed=4, start="same", out=None)
    assert a.obs.to_text() == b.obs.to_text() and a.robot_of == b.robot_of
    assert len({m.start_place for m in a.members}) == 1


def test_start_places_and_errors() -> None:
    world = load_world("aces")
    places = start_places(world, 4, "dispersed", np.random.default_rng(0))
    assert len(set(places)) == 4
    same = start_places(world, 3, "same", np.random.default_rng(0))
    assert len(same) == 3 and len(set(same)) == 1
    with pytest.raises(TeamError, match="only 9 places"):
        start_places(world, 10, "dispersed", np.random.default_rng(0))
    with pytest.raises(TeamError, match="start mode"):
        start_places(world, 2, "clustered", np.random.default_rng(0))


def test_eligible_auction_skips_segments_the_robots_trace_travelled() -> None:
    graph = {0: {1: 5.0}, 1: {0: 5.0, 2: 5.0}, 2: {1: 5.0}}
    checks = [(0, ((0, 0), (1, 1)), frozenset({10})), (1, ((1, 2), (2, 0)), frozenset({20}))]
    # robot 0 (trace 10) stands at the first segment's end but may not take it.
    awards = eligible_auction(graph, {0: (0, 10), 1: (2, 20)}, checks)
    assert sorted(awards) == [(0, (1, 2)), (1, (1, 1))]


def test_run_team_writes_outputs_and_rejects_bad_input(tmp_path, capsys) -> None:
    args = argparse.Namespace(world="tmaze", out=str(tmp_path / "run"), robots=2, seed=0,
                              max_travels=40, count_cap=1000, mode="lpm")
    assert run_team(args) == 0
    data = json.loads((tmp_path / "run" / "map.json").read_text())
    assert data["truth"]["correct"] and data["unique"] and data["candidates"] >= 1
    for name in ("facts.lp", "map.png", "trajectories.png"):
        assert (tmp_path / "run" / name).stat().st_size > 0
    bad = argparse.Namespace(**{**vars(args), "robots": 7})
    assert run_team(bad) == 2
    assert "only 4 places" in capsys.readouterr().err
    assert run_team(argparse.Namespace(**{**vars(args), "mode": "views"})) == 2


def test_team_with_appearance_writes_a9_facts_that_agree_with_the_truth() -> None:
    """``appearance="soft"``: one camera renders at every robot's arrivals; the
    facts pair visits of different robots too, none contradicts the truth on
    the T maze, and the true map is kept."""
    world = load_world("tmaze")
    run = explore_team(world, 2, seed=0, appearance="soft", out=None)
    s = score(world, run, "dispersed")
    assert s.sizes_true and s.partition_true
    facts = [*run.obs.looks_same, *run.obs.looks_different]
    assert facts and validate(run.obs) == []
    assert any(run.robot_of[u] != run.robot_of[v] for u, v in facts)
    assert all((run.true_place_of[u] == run.true_place_of[v]) == (f in run.obs.looks_same)
               for f in facts for u, v in [f])
    assert set(run.appearance_scores) >= {(min(f), max(f)) for f in facts}
    with pytest.raises(ValueError, match="appearance must be one of off, hard, soft"):
        explore_team(world, 2, appearance="sometimes", out=None)
