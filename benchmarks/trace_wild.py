"""One exploration traced visit by visit with wild-office settings on (issue 13,
session 10): what perception read against the ground truth, and where the wide
settings acted.

``PYTHONPATH=. .venv/bin/python benchmarks/trace_wild.py --wide band,pairing --follower --world WORLD``:
explore ``WORLD`` as a sweep task does (robot seed 0, the landed noise, 150
travels, models not counted) and print, per visit, its true place and that
place's true star, the star the robot used, and the star re-read from the same
scans with the narrow law band (``DIFF`` where the laws or pairing differ);
at the end, how many travel steps the law follower's robot-band fit found
walls the narrow fit did not (one wall alone, a parallel pair, an unparallel
pair; only pairs are followed since session 10), the trace splits and the score.

Use development worlds only: never the lists of ``benchmarks/bench_heldout.py``.
"""
from __future__ import annotations

import argparse
import math
import sys

from benchmarks.ablate_wild import add_wide_arguments, switched
from bridge.agents import robot as robot_module
from bridge.agents import seeing
from bridge.agents.explore import explore_world
from bridge.report.truth import truth_counts, truth_score, visit_true_places
from perception.detector import star_from_scans
from perception.lawband import LAW_OPEN_M, LAW_WALL_M
from sim import control
from sim.laws import ROBOT_BAND
from sim.scanview import fit_walls, fit_walls_wide
from sim.worlds import load

STATS = {"one wall": 0, "parallel pair": 0, "unparallel pair": 0}


def _short(star) -> str:
    return " ".join(f"{math.degrees(d.heading_rad):.0f}:{d.law[:2]}/{d.reverse_index}"
                    for d in star.dstates) if star else "-"


def _pairing(star) -> list:
    return [] if star is None else [(d.law, d.reverse_index) for d in star.dstates]


def traced_perceive(original):
    """SimRobotAgent.perceive, printing the visit's trace line."""
    count = [0]

    def perceive(self, arrival_heading):
        star = original(self, arrival_heading)
        centre = self.core if self.core is not None else (self.robot.odom.x, self.robot.odom.y)
        cfg = seeing.star_config()
        narrow = cfg._replace(star=cfg.star._replace(law_wall_m=LAW_WALL_M, law_open_m=LAW_OPEN_M,
                                                     wide_band_m=None))
        again = star_from_scans(self.buffer, centre, arrival_heading, narrow)
        pose, truth = self.robot.pose, self.robot.world.truth
        place = truth.place_at(pose.x, pose.y, radius=2.0)
        true_star = " ".join(f"{math.degrees(d.heading):.0f}:{d.law[:2]}"
                             for d in truth.places[place].star) if place is not None else "-"
        flag = "" if _pairing(again) == _pairing(star) else "  DIFF narrow: " + _short(again)
        print(f"visit {count[0]:3d} true {place} [{true_star}] at ({pose.x:.1f},{pose.y:.1f}) "
              f"used [{_short(star)}]{flag}", flush=True)
        count[0] += 1
        return star
    return perceive


def counted_walls(original):
    """LawFollower._walls, counting where the robot band's fit adds walls."""
    def walls(self, scan):
        narrow = [w if w is not None and w.distance < LAW_WALL_M + 0.3 else None for w in fit_walls(scan)]
        if self.wide and None in narrow:
            wide = [w if w is not None and w.distance < ROBOT_BAND.wall_m + 0.3 else None
                    for w in fit_walls_wide(scan)]
            if wide != narrow:
                kind = ("one wall" if None in wide else
                        "parallel pair" if control.wide_pair(*wide) else "unparallel pair")
                STATS[kind] += 1
        return original(self, scan)
    return walls


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    add_wide_arguments(ap)
    ap.add_argument("--world", required=True)
    ap.add_argument("--seed", type=int, default=0)
    args = ap.parse_args(argv)
    if not switched(args):
        return 2
    robot_module.SimRobotAgent.perceive = traced_perceive(robot_module.SimRobotAgent.perceive)
    control.LawFollower._walls = counted_walls(control.LawFollower._walls)
    world = load(args.world)
    run = explore_world(world, seed=args.seed, max_travels=150, count=False, cap=1000, out=sys.stdout)
    result = run.results[-1]
    score = truth_score(result.map, truth_counts(world), visit_true_places(world, [v.true_xy for v in run.visits]))
    print(f"follower, robot-band walls beyond the narrow fit (travel steps): {STATS}")
    print(f"{args.world}: {result.map.num_places} places of {score['num_places']}, true map {score['correct']}, "
          f"unique {result.unique}, trace splits at visits {run.cuts}; {run.stopped}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
