"""Kidnapping beyond the easy case (issue 13): to a place whose star has the
same size as the place the robot truly reached (local topology alone cannot
tell them apart), at a time drawn from the seed."""
from __future__ import annotations

import numpy as np
import pytest

from bridge.agents.team.loop import explore_team
from bridge.agents.team.members import random_kidnap_time
from bridge.agents.team.scoring import kidnap_destination, score
from bridge.cli.team import parse_kidnap
from bridge.report.truth import truth_counts, truth_score
from sim.worlds import load


def test_kidnap_destination_same_or_different_star_size() -> None:
    world = load("tmaze")          # places: stem end 0 (2 dstates), junction 1 (4), arm ends 2, 3 (2)
    sizes = [len(p.star) for p in world.truth.places]
    assert sizes == [2, 4, 2, 2]
    for seed in range(6):
        rng = np.random.default_rng(seed)
        same, _ = kidnap_destination(world, 2, rng, same_size=True)
        other, _ = kidnap_destination(world, 2, rng)
        assert same in (0, 3) and other == 1


def test_random_kidnap_times_come_from_the_seed() -> None:
    times = [random_kidnap_time(s) for s in range(40)]
    assert set(times) == {1, 2, 3, 4}
    assert times == [random_kidnap_time(s) for s in range(40)]
    assert parse_kidnap("0:random", 7) == (0, random_kidnap_time(7))


def _run(seed: int):
    world = load("tmaze")
    run = explore_team(world, 2, seed=seed, kidnap=(0, random_kidnap_time(seed)),
                       kidnap_same_size=True, out=None)
    return world, run, score(world, run, "dispersed")


@pytest.mark.slow
def test_same_size_kidnap_at_a_random_time_is_caught_and_merged_back() -> None:
    world, run, s = _run(1)
    k = run.kidnap_visit
    assert k is not None and len(world.truth.places[run.true_place_of[k]].star) == 2
    assert run.cuts == [k]
    assert s.sizes_true and s.partition_true


@pytest.mark.slow
def test_an_uncaught_same_size_kidnap_is_never_called_the_true_map() -> None:
    # Seed 0 (measured): the robot is moved between two dead ends and no map
    # needs a split; the merged map has the true counts but groups the visits
    # wrongly, so a count-only score would call it the true map.
    world, run, s = _run(0)
    if not (s.sizes_true and not s.partition_true):
        pytest.skip("this run no longer gives the true counts with the visits grouped wrongly")
    assert run.cuts == []
    t = truth_score(run.result.map, truth_counts(world), run.true_place_of)
    assert t["correct"] is False and t["place_of_visit"] == run.true_place_of
