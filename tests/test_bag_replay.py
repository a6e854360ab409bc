"""A ROS bag recorded from a simulated run (every scan and odometry pose of
the exploring robot, as /scan and /odom) replays to the same map as the run,
and to the same facts as replaying the recorded scans directly: the bag
route loses nothing (the float32 ranges of LaserScan included)."""
import json
from pathlib import Path

import pytest
from sim_recording import recording

from bridge.agents.explore import explore_world
from bridge.cli.main import main
from bridge.replay.replay import segmentation_facts
from bridge.report.mapjson import map_json
from perception.rosbag_write import write_bag
from perception.segment import segment_run
from sim.worlds import load


def partition(data: dict) -> set[frozenset[int]]:
    """The map's grouping of visits into places."""
    return {frozenset(p["visits"]) for p in data["places"]}


def joins(data: dict) -> list[tuple]:
    """The segments as pairs of places, each place named by its visits."""
    name = {p["id"]: tuple(sorted(p["visits"])) for p in data["places"]}
    return sorted(tuple(sorted((name[p], name[q]))) for p, _, q, _ in data["segments"])


def same_map(a: dict, b: dict) -> bool:
    """The same numbers of places, paths and segments, the visits grouped into
    the same places, and the places joined by segments the same way."""
    sizes = ("num_places", "num_paths", "num_segments")
    return all(a[k] == b[k] for k in sizes) and partition(a) == partition(b) and joins(a) == joins(b)


@pytest.fixture(scope="module")
def recorded_run():
    with recording() as records:
        run = explore_world(load("around-the-block"), seed=0, max_travels=60, out=None)
    result = run.results[-1]
    data = map_json(result, visits=len(run.obs.visits()), travels=len(run.obs.travels))
    return records, data


def test_a_bag_of_a_simulated_run_replays_to_the_runs_map(tmp_path, recorded_run, capsys):
    records, explored = recorded_run
    bag = write_bag(records, tmp_path / "run_mcap", storage="mcap")
    assert main(["replay", str(bag), "--out", str(tmp_path / "out")]) == 0
    out = capsys.readouterr().out
    assert f"{len(records)} scans from /scan" in out
    replayed = json.loads((tmp_path / "out" / "map.json").read_text())
    assert same_map(replayed, explored), (replayed["places"], explored["places"])
    # the same facts as replaying the recorded scans without a bag
    direct, _ = segmentation_facts(segment_run(records), records)   # with positions (asp/position.lp)
    written = (tmp_path / "out" / "facts.lp").read_text().splitlines(keepends=True)
    # (beyond the comments, replay records the misperception constant it set: E6)
    assert written[1] == "#const misperception=1. [override]\n"
    assert "".join(line for line in written if not line.startswith(("%", "#const"))) == direct.to_text()
    for name in ("map.tmap2.yaml", "map.graphml", "index.html"):
        assert (tmp_path / "out" / name).stat().st_size > 0
    # every place of the replayed map has its LPM picture, for the viewer's panel
    assert {f"lpm_{p['id']}.png" for p in replayed["places"]} <= {f.name for f in (tmp_path / "out").iterdir()}


def test_same_map_tells_different_maps_apart(recorded_run):
    _, explored = recorded_run
    regrouped = json.loads(json.dumps(explored))
    first, second = regrouped["places"][0], regrouped["places"][1]
    moved = first["visits"].pop()                    # the same sizes, another grouping
    second["visits"].append(moved)
    rejoined = json.loads(json.dumps(explored))
    p, d, q, e = rejoined["segments"][0]
    others = [x["id"] for x in rejoined["places"] if x["id"] not in (p, q)]
    rejoined["segments"][0] = [p, d, others[0], e]
    assert same_map(explored, explored)
    assert not same_map(explored, regrouped) and not same_map(explored, rejoined)


def test_replay_flags_for_bags_are_refused_on_a_carmen_log(tmp_path, capsys):
    log = Path(__file__).resolve().parent / "data" / "intel-head.log.gz"
    assert main(["replay", str(log), "--scan-topic", "/scan", "--out", str(tmp_path)]) == 2
    err = capsys.readouterr().err
    assert err.startswith("input error: ") and "for ROS bags" in err and err.count("\n") == 1


def test_a_bag_without_laser_scans_is_one_line(tmp_path, recorded_run, capsys):
    records, _ = recorded_run
    bag = write_bag(records[:3], tmp_path / "b.bag")
    assert main(["replay", str(bag), "--scan-topic", "/nothing", "--out", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err
    assert "b.bag: --scan-topic /nothing: no LaserScan topic" in err and err.count("\n") == 1

