"""Simulated explorations recorded as ROS bags, replayed: does the replay give
the map of the run? For each world: explore (seed 0) while recording every
scan and odometry pose, write them as a ROS 2 bag (mcap), replay the bag
through perception's log segmentation and the online abducer, and compare
(the same places, paths and segments counts; the same grouping of visits;
the same segments between those places; the stars up to rotation).

    PYTHONPATH=. python benchmarks/bench_bag_replay.py [--worlds tmaze around-the-block aces]
    PYTHONPATH=. python benchmarks/bench_bag_replay.py --carmen ../shared/data/logs/intel-corrected.log.gz

``--carmen LOG`` instead writes a CARMEN log as a ROS 1 bag and compares the
facts of the two replays (they must be the same: LaserScan keeps ranges as
float32, everything else at full precision).
"""
from __future__ import annotations

import argparse
import sys
import tempfile
import time
from pathlib import Path

sys.path.append(str(Path(__file__).resolve().parent.parent / "tests"))

from sim_recording import recording  # noqa: E402
from test_bag_replay import joins, partition  # noqa: E402
from tqdm import tqdm  # noqa: E402

from bridge.abduce.online import abduce_online  # noqa: E402
from bridge.agents.explore import explore_world  # noqa: E402
from bridge.replay.replay import segmentation_facts  # noqa: E402
from bridge.report.mapjson import map_json  # noqa: E402
from perception.carmen import read_laser  # noqa: E402
from perception.rosbag import read_bag  # noqa: E402
from perception.rosbag_write import write_bag  # noqa: E402
from perception.segment import segment_run  # noqa: E402
from sim.worlds import load  # noqa: E402


def stars(data: dict) -> list[tuple]:
    return sorted(min(tuple(s[i:] + s[:i]) for i in range(len(s))) if s else ()
                  for s in (list(p["star"]) for p in data["places"]))


def one(world: str, folder: Path) -> str:
    t0 = time.perf_counter()
    with recording() as records:
        run = explore_world(load(world), seed=0, max_travels=60, out=None)
    explored = map_json(run.results[-1], visits=len(run.obs.visits()), travels=len(run.obs.travels))
    t1 = time.perf_counter()
    bag = write_bag(records, folder / world.replace(":", "_"), storage="mcap")
    got, _ = read_bag(bag)
    obs, _ = segmentation_facts(segment_run(got))
    online = abduce_online([obs.for_visit(v) for v in obs.visits()], out=None)
    replayed = map_json(online.result, visits=len(online.obs.visits()), travels=len(online.obs.travels))
    t2 = time.perf_counter()
    size = lambda d: f"{d['num_places']}/{d['num_paths']}/{d['num_segments']}"  # noqa: E731
    same = (size(explored) == size(replayed) and partition(explored) == partition(replayed)
            and joins(explored) == joins(replayed))
    return (f"| {world} | {len(records)} | {size(explored)} ({explored['visits']} visits) | "
            f"{size(replayed)} ({replayed['visits']} visits) | {'yes' if same else 'no'} | "
            f"{'yes' if stars(explored) == stars(replayed) else 'no'} | {t1 - t0:.0f} / {t2 - t1:.0f} |")


def carmen_against_bag(log: str, folder: Path) -> str:
    """Facts of a CARMEN log's replay and of its bag's replay: the same?"""
    t0 = time.perf_counter()
    records = read_laser(log)
    direct, _ = segmentation_facts(segment_run(records))
    t1 = time.perf_counter()
    got, _ = read_bag(write_bag(records, folder / "log.bag"))
    via_bag, _ = segmentation_facts(segment_run(got))
    t2 = time.perf_counter()
    same = direct.to_text() == via_bag.to_text()
    return (f"{log}: {len(records)} scans, {len(direct.visits())} visits, {len(direct.travels)} travels; "
            f"facts from the bag {'identical' if same else 'DIFFERENT'} ({t1 - t0:.0f} s / {t2 - t1:.0f} s)")


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--worlds", nargs="+", default=["tmaze", "around-the-block", "aces"])
    parser.add_argument("--carmen", default=None, help="a CARMEN log: compare its replay with its bag's")
    args = parser.parse_args()
    if args.carmen:
        with tempfile.TemporaryDirectory() as tmp:
            print(carmen_against_bag(args.carmen, Path(tmp)))
        return 0
    print("| world | scans in the bag | explored: places/paths/segments | bag replayed | same map | "
          "same stars | explore / replay s |")
    print("|---|---:|---|---|---|---|---|")
    with tempfile.TemporaryDirectory() as tmp:
        for world in tqdm(args.worlds, desc="worlds", file=sys.stderr, disable=None):
            tqdm.write(one(world, Path(tmp)), file=sys.stdout)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
