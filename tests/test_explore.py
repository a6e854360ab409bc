"""End to end: explore a small simulated world online, from scans to map.json."""
from __future__ import annotations

import copy
import json
import subprocess
import sys

from bridge.abduce.abducer import solve
from bridge.abduce.program import ASP_DIR
from bridge.agents.explore import explore_world
from bridge.agents.navigation import next_departure, unexplored
from bridge.cli.common import load_world
from bridge.facts.appearance import EXPLORE_CONFIG, judge
from bridge.facts.schema import parse_file
from bridge.facts.validate import validate


def test_tmaze_exploration_gives_the_true_map_and_stops_by_itself() -> None:
    world = load_world("tmaze")
    run = explore_world(world, seed=0, out=None)
    assert run.stopped == "the preferred map has no travelable dstate without a segment"
    result = run.results[-1]
    topo = result.map
    truth = world.truth
    assert (topo.num_places, topo.num_paths, topo.num_segments) == \
        (len(truth.places), truth.num_paths(), truth.num_segments())
    assert result.unique
    # Every visit's map place is the true place the robot stood at.
    true_of = [truth.place_at(*rec.true_xy, radius=2.0) for rec in run.visits]
    assert None not in true_of
    first = {}
    for v, p in enumerate(true_of):
        first.setdefault(p, v)
    assert topo.place_of == {v: first[p] for v, p in enumerate(true_of)}


def test_facts_do_not_depend_on_the_ground_truth() -> None:
    world = load_world("tmaze")
    blind = copy.copy(world)
    object.__setattr__(blind, "truth", None)
    a = explore_world(world, seed=3, out=None, count=False)
    b = explore_world(blind, seed=3, out=None, count=False)
    assert a.obs.to_text() == b.obs.to_text()


def test_same_seed_same_run_byte_for_byte() -> None:
    world = load_world("around-the-block")
    a = explore_world(world, seed=1, out=None, count=False)
    b = explore_world(world, seed=1, out=None, count=False)
    assert a.obs.to_text() == b.obs.to_text()
    assert a.results[-1].map.num_places == 4


def test_explore_command_writes_map_json_and_pictures(tmp_path) -> None:
    out = tmp_path / "run"
    proc = subprocess.run([sys.executable, "-m", "bridge", "explore", "--world", "tmaze",
                           "--out", str(out)], capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stderr
    assert "step   0:" in proc.stdout
    data = json.loads((out / "map.json").read_text())
    assert data["truth"]["correct"] is True
    assert data["num_places"] == 4 and data["candidates"] == 1 and data["unique"]
    for name in ("facts.lp", "map.png", "counts.png", "world.png", "patchwork.png"):
        assert (out / name).stat().st_size > 0
    replay = subprocess.run([sys.executable, "-m", "bridge", "solve", str(out / "facts.lp")],
                            capture_output=True, text=True, timeout=120)
    assert replay.returncode == 0 and "4 places, 2 paths, 3 segments" in replay.stdout


def test_explore_rejects_an_unknown_world(tmp_path) -> None:
    proc = subprocess.run([sys.executable, "-m", "bridge", "explore", "--world", "nowhere",
                           "--out", str(tmp_path)], capture_output=True, text=True, timeout=60)
    assert proc.returncode == 2 and "nowhere" in proc.stderr and "Traceback" not in proc.stderr


def test_next_departure_goes_to_the_nearest_unexplored_dstate() -> None:
    obs = parse_file(str(ASP_DIR / "examples" / "tmaze.lp"))
    partial = obs.__class__(**{k: [f for f in getattr(obs, k) if getattr(f, 'visit', getattr(f, 'step', 0)) <= 2]
                               for k in ("dstates", "reverses", "headings")})
    partial.travels = [t for t in obs.travels if t.to_visit <= 2]
    partial.lengths = [x for x in obs.lengths if x.visit < 2]
    topo = solve(partial).map
    todo = unexplored(topo)
    assert (1, 3) in todo                      # the junction's west corridor
    d, plan = next_departure(topo, 2)           # from the east dead end: back to the junction
    assert plan == [2, 1] and d == 1
    # A visit judged to have missed a fragment cannot leave along it: the
    # planner neither leaves nor explores here along an unseen dstate.
    assert next_departure(topo, 2, seen={d}) == (d, [2, 1])
    assert next_departure(topo, 2, seen=set()) is None
    at_junction = next_departure(topo, 1)
    assert at_junction is not None and at_junction[0] == 3
    others = {0, 1, 2, 3} - {3}
    blind = next_departure(topo, 1, seen=others)
    assert blind is None or blind[0] != 3


def test_aces_exploration_gives_the_true_map_as_unique_preferred_map() -> None:
    # SPEC section 5: the seed's floor, 9 places, 6 paths, 12 segments, found
    # online from simulated scans, doors, alcoves and offices left out.
    world = load_world("aces")
    run = explore_world(world, seed=0, out=None, count=False)
    assert run.stopped == "the preferred map has no travelable dstate without a segment"
    result = run.results[-1]
    topo = result.map
    assert (topo.num_places, topo.num_paths, topo.num_segments) == (9, 6, 12)
    assert result.unique
    true_of = [world.truth.place_at(*rec.true_xy, radius=2.0) for rec in run.visits]
    first = {}
    for v, p in enumerate(true_of):
        first.setdefault(p, v)
    assert None not in true_of
    assert topo.place_of == {v: first[p] for v, p in enumerate(true_of)}


def test_exploration_with_a_camera_writes_appearance_facts() -> None:
    # Extension A9: panoramas at the visits give looks_same / looks_different
    # pairs; as a preference (soft) they keep the true map of the T-maze.
    world = load_world("tmaze")
    run = explore_world(world, seed=0, out=None, count=False, appearance="soft")
    assert run.appearance_scores           # pairs of visits with equal star sizes were compared
    # Every compared pair outside the margin got its fact, none inside it.
    for pair, value in run.appearance_scores.items():
        verdict = judge(value, EXPLORE_CONFIG)
        assert (pair in run.obs.looks_same) == (verdict == "same")
        assert (pair in run.obs.looks_different) == (verdict == "different")
    assert validate(run.obs) == []
    topo = run.results[-1].map
    assert (topo.num_places, topo.num_paths, topo.num_segments) == (4, 2, 3)
