"""``explore --mode views``: the classic view-based exploration in the simulator,
from the views of perceived stars to map.json, and its comparison with the
local-topology (LPM) mode on the same run."""
from __future__ import annotations

import argparse
import copy
import json
import math
import subprocess
import sys

import pytest

from bridge.abduce.views import consistent
from bridge.agents.views import explore_views_world, turn_plan, view_of, view_place
from bridge.cli.common import load_world
from bridge.cli.explore import run_explore
from perception.star import Star, StarDstate

#: map.json keys of SPEC section 6, in order (with the extension key trace_splits,
#: docs/SPEC-extensions.md, before truth).
SPEC_KEYS = ["places", "paths", "segments", "num_places", "num_paths", "num_segments",
             "unique", "candidates", "candidates_capped", "visits", "travels", "trace_splits", "truth"]


def _star(spec: list[tuple[float, str, int]]) -> Star:
    """A star from (heading degrees, law, reverse index), clockwise."""
    ds = tuple(StarDstate(math.radians(h), law, rev, None, law != "deadend", min(i, rev))
               for i, (h, law, rev) in enumerate(spec))
    return Star(ds, (0.0, 0.0), ())


#: A T junction: a corridor east-west, a branch north; the south dstate is the
#: inward direction of the branch (it ends here).
T_JUNCTION = _star([(90, "midline", 2), (0, "midline", 3), (-90, "deadend", 0),
                    (180, "midline", 1)])


def test_views_say_which_of_left_ahead_right_are_open() -> None:
    assert [view_of(T_JUNCTION, i) for i in range(4)] == ["lar", "la", "lr", "ar"]
    # A branch 25 degrees off the left still counts as left, 40 degrees off does not.
    def skewed(branch: float) -> Star:
        return _star([(branch, "midline", 2), (0, "midline", 3), (branch - 180, "deadend", 0),
                      (180, "midline", 1)])
    assert view_of(skewed(115), 1) == "la"
    assert view_of(skewed(130), 1) == "a"
    dead = _star([(0, "midline", 1), (180, "deadend", 0)])
    assert (view_of(dead, 0), view_of(dead, 1)) == ("a", "blocked")


def test_turn_plan_faces_every_dstate_joins_each_pair_and_ends_on_the_departure() -> None:
    plan = turn_plan(T_JUNCTION, facing=2, leave=3)
    faced = [2] + [d for _, d in plan]
    assert set(faced) == {0, 1, 2, 3} and faced[-1] == 3
    joined = {frozenset((a, b)) for (act, b), a in zip(plan, faced) if act == "turn_around"}
    assert joined == {frozenset((0, 2)), frozenset((1, 3))}
    for (act, b), a in zip(plan, faced):
        if act != "turn_around":      # a side turn never ends on the reverse (V7)
            assert T_JUNCTION.dstates[a].reverse_index != b
    # A dead end: one fragment, so one turn_around and nothing else.
    dead = _star([(0, "midline", 1), (180, "deadend", 0)])
    assert turn_plan(dead, 0, None) == [("turn_around", 1)]
    assert view_place(dead).reverse == {"0": "1", "1": "0"}


def test_views_mode_end_to_end_on_tmaze(tmp_path) -> None:
    out = tmp_path / "views"
    proc = subprocess.run([sys.executable, "-m", "bridge", "explore", "--world", "tmaze",
                           "--out", str(out), "--mode", "views"],
                          capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr
    assert "travel   0: step" in proc.stdout and "a candidate map" in proc.stdout
    data = json.loads((out / "map.json").read_text())
    # SPEC section 6 keys in order, then the extension keys (docs/SPEC-extensions.md E6)
    assert list(data) == SPEC_KEYS + ["interrupted"] and data["interrupted"] is None
    # The T maze's views tell its four places apart: the true map, unique.
    assert (data["num_places"], data["num_paths"], data["num_segments"]) == (4, 2, 3)
    assert data["truth"]["correct"] is True and data["unique"] is True
    assert data["travels"] == 4 and data["visits"] == 5
    assert data["candidates"] >= 1 and data["candidates_capped"] is False
    assert sorted(len(p["star"]) for p in data["places"]) == [2, 2, 2, 4]
    assert (out / "counts.png").stat().st_size > 0
    facts = (out / "facts.lp").read_text()
    assert facts.count("travel).") == 4 and "view(0," in facts
    assert "dstate(" not in facts          # only view facts are written
    replay = subprocess.run([sys.executable, "-m", "clingo", "asp/ssh.lp", str(out / "facts.lp")],
                            capture_output=True, text=True, timeout=60)
    assert "OPTIMUM FOUND" in replay.stdout and "dstate_of(" in replay.stdout


def test_views_leave_at_least_as_many_maps_as_local_topology() -> None:
    world = load_world("around-the-block")
    run = explore_views_world(world, seed=0, out=None)
    assert run.stopped == "the steering map has no travelable dstate without a segment"
    assert len(run.counts) == len(run.lpm_counts) == run.travels + 1
    for views, lpm in zip(run.counts, run.lpm_counts):
        assert views is not None and lpm is not None and views >= lpm
    assert run.counts[-1] > run.lpm_counts[-1]
    # The views contradict nothing the robot truly did: the true map is a candidate.
    truth = run.true_identification()
    assert truth is not None and consistent(run.obs, truth)
    # Every act is one of SPEC section 3's; one travel per visit but the last.
    assert {a.action for a in run.obs.acts} <= {"travel", "turn_left", "turn_right", "turn_around"}
    assert sum(a.action == "travel" for a in run.obs.acts) == run.travels == 4


def test_robots_route_to_the_team_which_runs_in_lpm_mode_only(capsys, tmp_path) -> None:
    args = argparse.Namespace(world="tmaze", out=str(tmp_path), mode="views", robots=2, seed=0,
                              max_travels=5, count_cap=10)
    assert run_explore(args) == 2
    assert "--mode lpm only" in capsys.readouterr().err
    args.robots, args.mode, args.world = 1, "views", "nowhere"
    assert run_explore(args) == 2
    err = capsys.readouterr().err
    assert "nowhere" in err and "Traceback" not in err


@pytest.mark.slow
def test_aces_views_exceed_five_thousand_before_the_eighth_travel() -> None:
    # counts[7]: after 7 travels and the turns before the 8th (its departure planned).
    run = explore_views_world(load_world("aces"), seed=0, out=None, max_travels=8)
    assert run.counts[7] > 5000 and run.lpm_counts[7] is not None and run.lpm_counts[7] < 10


def test_view_facts_are_deterministic_and_independent_of_the_ground_truth() -> None:
    world = load_world("tmaze")
    blind = copy.copy(world)
    object.__setattr__(blind, "truth", None)
    a = explore_views_world(world, seed=2, out=None, count=False, count_lpm=False)
    b = explore_views_world(blind, seed=2, out=None, count=False, count_lpm=False)
    assert a.obs.to_text() == b.obs.to_text() and a.obs.views
    assert b.true_identification() is None and a.true_identification() is not None


def test_camera_views_come_from_radial_edges_one_per_visit() -> None:
    """``--views camera``: the view of every dstate of a visit is the radial-edge
    code of the panorama there (rotation invariant, so one code per visit), and
    the same seed gives the same facts."""
    world = load_world("tmaze")
    run = explore_views_world(world, seed=0, count=False, count_lpm=False, views="camera", out=None)
    again = explore_views_world(world, seed=0, count=False, count_lpm=False, views="camera", out=None)
    assert run.obs.to_text() == again.obs.to_text()
    views = {v.step: v.view for v in run.obs.views}
    by_visit: dict[int, set[str]] = {}
    for step in run.steps:
        by_visit.setdefault(step.visit, set()).add(views[step.step])
    assert len(by_visit) == run.travels + 1 >= 4
    assert all(len(codes) == 1 and next(iter(codes)).startswith("r") for codes in by_visit.values())
    # Not the laser's letters: the codes are counts of long radial edges.
    assert all(next(iter(c))[1:].isdigit() for c in by_visit.values())
    with pytest.raises(ValueError, match="views must be one of laser, camera"):
        explore_views_world(world, views="sonar", out=None)
