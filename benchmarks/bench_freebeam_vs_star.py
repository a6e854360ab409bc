"""Free-beam nodes (paper 001) against the LPM star on the same simulated runs, and SIFT node matching.

Issue 6, "Free-beam nodes": compare the free-beam node with the LPM star at
every visit of an exploration run, and match nodes by SIFT features of the
camera views along their openings.

For each world, ``bridge.agents.explore.explore_world`` explores it once (seed
``--seed``) and every visit (:class:`bridge.agents.explore.VisitRecord`) is
analysed twice from its own scans (the ``(Scan, Pose)`` pairs behind its
LPM, odometry frame):

* **scan**: ``perception.freebeam.find_openings`` on the one scan whose pose
  is nearest the star's centre (the place centre the LPM gives);
* **detector**: ``perception.freebeam.detect_nodes`` over all the visit's
  scans (its approach and the drive into the place), the detected node
  nearest the star's centre (within :data:`NODE_REACH_M`) taken as the
  visit's node; "-" when the detector reports none there.

Settings (one for all worlds):

* ``max_range`` of the free-beam analysis, :data:`ANALYSIS_RANGE_M` = 5 m: a
  beam reading at least 5 m is a free beam. The simulated lidar reaches 10 m,
  but a route whose far wall lies within the max range shows no opening at
  all: at 6 m and more the 5 m dead-end spurs of ``aliased-office`` vanish
  from its crossings, and corridors shorter than 10 m do elsewhere. At 3 and
  4 m the wall of the 4 m atrium of ``aces`` (place 4; the robot stands off
  its centre) is out of range on some sides and neighbouring openings merge
  (3 of its visits wrong). 5 m lies between the two; it was chosen
  with ``--sweep`` (type agreement for 3..10 m) **on these same runs**, so
  its agreement figures are in-sample; the sweep table shows the others.
* ``min_gap_m`` = 1.1 m: an opening narrower than that (a door, a cubicle)
  is dropped, as perception drops gateways narrower than 1.1 m.
* ``min_beams`` = 3 (of 360), ``side_beams`` = 6: the module's defaults.
* detector: ``window`` 5 scans, ``tolerance`` 1, ``corner_angle`` 150
  degrees, ``angle_variation`` 0.3 rad (the paper's), and ``dead_end_m`` =
  1.5 m: a one-opening stretch is a type I node only when the wall opposite
  its opening comes within 1.5 m (the simulator's own dead-end rule: a
  robot-wide sweep meeting a wall within 1.5 m); without it the approach to
  every corner looks like a dead end.

Comparison: node type I / II / III (one, two, three or more openings) against
the star's number of travelable dstates (midline, leftwall, rightwall: 1 ->
I, 2 -> II, >= 3 -> III); opening directions (robot frame + the scan's
odometry heading) against the travelable dstates' headings (odometry frame),
paired one-to-one, nearest first, when within :data:`MATCH_DEG` degrees; the
directions agree when every opening and every travelable heading is paired.
The true place (``world.truth.place_at(*true_xy, radius=2.0)``) and its true
type (travelable dstates of the ground-truth star) are listed beside each
disagreement, to show which side is wrong.

SIFT: the panorama (``sim.camera.Camera``, 720 x 120, the world's default
appearance) is rendered at each visit's true pose; each node is described
(``perception.nodeview.describe_node``) by one 60-degree view
(``view_along``) along each of its openings from the **scan** analysis
(turned into the robot frame of the visit's final pose). Every pair of
visits whose true places are known is matched (``match_nodes``, default
``SiftConfig``: ratio 0.75, C_th = 8): same-place pairs should be ``.same``,
different-place pairs not. ``.same`` needs both nodes to have as many views,
so the different-place pairs of equal view counts are counted apart.
``--sift-sweep`` repeats this with 90-degree views, SIFT contrast threshold
0.02 and C_th 5 or 3 (the simulator's pastel walls give 9..30 keypoints per
60-degree view, so C_th = 8 is seldom reached).

Run::

    PYTHONPATH=. .venv/bin/python benchmarks/bench_freebeam_vs_star.py            # all five worlds
    PYTHONPATH=. .venv/bin/python benchmarks/bench_freebeam_vs_star.py --worlds tmaze --no-sift
    PYTHONPATH=. .venv/bin/python benchmarks/bench_freebeam_vs_star.py --sweep --sift-sweep  # + variants

Everything is deterministic (fixed seeds; OpenCV's SIFT is deterministic).
"""
from __future__ import annotations

import argparse
import math
import os
import sys
import time
from typing import NamedTuple, Sequence

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))

import numpy as np  # noqa: E402

from bridge.agents.explore import explore_world  # noqa: E402
from bridge.report.freebeam_vs_star import (  # noqa: E402
    ANALYSIS_RANGE_M,
    SUMMARY_HEADER,
    Settings,
    VisitComparison,
    compare_run,
    rate_text,
    summary_row,
    world_table,
)
from perception.angles import wrap_angle  # noqa: E402
from perception.nodeview import SiftConfig, describe_node, match_nodes, view_along  # noqa: E402
from sim.camera import Camera  # noqa: E402
from sim.worlds import load  # noqa: E402

#: The five worlds of the issue's table.
WORLDS = ("aces", "tmaze", "around-the-block", "aliased-office", "random-office:3:1")
#: Width of each SIFT view cut out of the panorama (radians).
VIEW_FOV = math.radians(60.0)
#: (view width degrees, SIFT contrast threshold, C_th) tried by ``--sift-sweep``.
SIFT_VARIANTS = ((60.0, 0.04, 8), (60.0, 0.04, 5), (60.0, 0.04, 3), (90.0, 0.04, 8), (90.0, 0.04, 5),
                 (60.0, 0.02, 8), (90.0, 0.02, 8), (90.0, 0.02, 5))
#: Max ranges tried by ``--sweep`` (metres).
SWEEP_M = (3.0, 4.0, 5.0, 6.0, 8.0, 10.0)

# ------------------------------------------------------------------ SIFT
class SiftResult(NamedTuple):
    """Pairs of visits matched by SIFT node matching.

    same_pairs / same_matched: pairs of visits of one true place, and how many
    of them ``match_nodes(...).same`` accepts; diff_pairs / diff_rejected:
    pairs of different true places, and how many it rejects; alike_pairs /
    alike_rejected: those of them whose nodes have as many views (``same``
    needs equal counts, so the others are rejected by their type alone). described: visits
    with at least one opening (a view); skipped: visits without (no node) or
    without a true place.
    """

    same_pairs: int
    same_matched: int
    diff_pairs: int
    diff_rejected: int
    alike_pairs: int
    alike_rejected: int
    described: int
    skipped: int
    seconds: float


def visit_views(world, run, rows: Sequence[VisitComparison], camera, fov: float = VIEW_FOV,
                config=None) -> list[tuple[int | None, object]]:
    """(true place, NodeDescription or None) per visit: views along the scan's openings,
    cut from the panorama rendered at the visit's true pose."""
    config = SiftConfig() if config is None else config
    out: list[tuple[int | None, object]] = []
    for rec, row in zip(run.visits, rows):
        if not row.scan_dirs or row.true_place is None:
            out.append((row.true_place, None))
            continue
        true_pose = run.robot.trajectory[rec.trajectory_index]
        odom_theta = rec.scans[-1][1].theta  # the odometry heading at the visit (its last scan)
        pano = camera.render((true_pose.x, true_pose.y, true_pose.theta)).image
        bgr = np.ascontiguousarray(pano[:, :, ::-1])  # the camera gives RGB, OpenCV wants BGR
        robot_dirs = [wrap_angle(d - odom_theta) for d in row.scan_dirs]
        images = [view_along(bgr, d, fov, column0_angle=math.pi, clockwise=True) for d in robot_dirs]
        out.append((row.true_place, describe_node(images, robot_dirs, config)))
    return out


def sift_match(world, run, rows: Sequence[VisitComparison], seed: int = 0, fov: float = VIEW_FOV,
               config=None) -> SiftResult:
    """SIFT node matching over every pair of described visits of one run (a fresh camera
    seeded ``seed``, so every call renders the same images)."""
    config = SiftConfig() if config is None else config
    t0 = time.process_time()
    described = visit_views(world, run, rows, Camera(world, seed=seed), fov, config)
    same = same_ok = diff = diff_ok = alike = alike_ok = 0
    for i in range(len(described)):
        pi, ni = described[i]
        if ni is None:
            continue
        for j in range(i + 1, len(described)):
            pj, nj = described[j]
            if nj is None:
                continue
            ok = match_nodes(ni, nj, config).same
            if pi == pj:
                same += 1
                same_ok += ok
            else:
                diff += 1
                diff_ok += not ok
                if len(ni.views) == len(nj.views):
                    alike += 1
                    alike_ok += not ok
    n_desc = sum(1 for _, n in described if n is not None)
    return SiftResult(same, same_ok, diff, diff_ok, alike, alike_ok, n_desc, len(described) - n_desc,
                      time.process_time() - t0)


SIFT_HEADER = ("| world | visits described | same-place pairs matched | different-place pairs rejected "
               "| ... of them with as many views | CPU s |\n|---|---|---|---|---|---|")


def pooled(results: Sequence[SiftResult]) -> SiftResult:
    """Several worlds' SIFT results added up."""
    return SiftResult(*(sum(getattr(r, f) for r in results) for f in SiftResult._fields))


def sift_row(name: str, res: SiftResult) -> str:
    """One markdown row of the SIFT table."""
    return (f"| {name} | {res.described} (skipped {res.skipped}) | {rate_text(res.same_matched, res.same_pairs)} | "
            f"{rate_text(res.diff_rejected, res.diff_pairs)} | {rate_text(res.alike_rejected, res.alike_pairs)} | "
            f"{res.seconds:.1f} |")


# ------------------------------------------------------------------ main
def explore(name: str, seed: int):
    """The world and one exploration run of it (no counting, silent)."""
    world = load(name)
    return world, explore_world(world, seed=seed, out=None, count=False)


def main(argv: list[str] | None = None) -> int:
    """Print the per-world agreement tables, the overall row, and the SIFT table."""
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--worlds", nargs="+", default=list(WORLDS))
    ap.add_argument("--seed", type=int, default=0, help="exploration (robot) seed; camera seed too")
    ap.add_argument("--range", type=float, default=ANALYSIS_RANGE_M, dest="max_range",
                    help="free-beam max range, metres (default %(default)s)")
    ap.add_argument("--sweep", action="store_true", help="also print type agreement for max range 3..10 m")
    ap.add_argument("--no-sift", action="store_true", help="skip the SIFT matching")
    ap.add_argument("--sift-sweep", action="store_true",
                    help="also try wider views, a lower SIFT contrast threshold and lower C_th")
    args = ap.parse_args(argv)
    settings = Settings(max_range=args.max_range)
    print(f"# Free-beam nodes vs LPM star (seed {args.seed}; max range {settings.max_range:g} m, "
          f"min gap {settings.min_gap_m:g} m, dead_end_m {settings.dead_end_m:g} m, "
          f"directions within {settings.match_deg:g} deg)\n")
    runs = []
    all_rows: list[VisitComparison] = []
    for name in args.worlds:
        t0 = time.process_time()
        world, run = explore(name, args.seed)
        rows = compare_run(world, run, settings)
        runs.append((name, world, run, rows))
        all_rows += rows
        print(world_table(name, rows))
        print(f"\n(run: {len(run.visits)} visits, stopped: {run.stopped}; {time.process_time() - t0:.1f} s CPU)\n",
              flush=True)
    print("### all worlds\n")
    print(SUMMARY_HEADER)
    for name, _, _, rows in runs:
        print(summary_row(name, rows))
    print(summary_row("**all**", all_rows))
    if args.sweep:
        print("\n### max range sweep (type agreement, scan / detector, all worlds)\n")
        print("| max range m | type agree (scan) | directions agree (scan) | type agree (detector) "
              "| directions agree (detector) |\n|---|---|---|---|---|")
        for r in SWEEP_M:
            s = Settings(max_range=r)
            rows = [row for _, world, run, _ in runs for row in compare_run(world, run, s)]
            n = len(rows)
            print(f"| {r:g} | {rate_text(sum(x.scan_type_ok for x in rows), n)} | "
                  f"{rate_text(sum(x.scan_dirs_ok for x in rows), n)} | {rate_text(sum(x.det_type_ok for x in rows), n)} | "
                  f"{rate_text(sum(x.det_dirs_ok for x in rows), n)} |", flush=True)
    if not args.no_sift:
        print("\n### SIFT node matching (views along the scan's openings, panorama at the true pose)\n")
        print(SIFT_HEADER)
        results = []
        for name, world, run, rows in runs:
            res = sift_match(world, run, rows, seed=args.seed)
            results.append(res)
            print(sift_row(name, res), flush=True)
        print(sift_row("**all**", pooled(results)))
        if args.sift_sweep:
            print("\n### SIFT variants (all worlds pooled)\n")
            print("| view width deg | contrast threshold | C_th | same-place pairs matched "
                  "| different-place pairs rejected | ... of them with as many views |\n"
                  "|---|---|---|---|---|---|")
            for fov_deg, contrast, c_th in SIFT_VARIANTS:
                config = SiftConfig(contrast_threshold=contrast, min_matches=c_th)
                res = pooled([sift_match(world, run, rows, args.seed, math.radians(fov_deg), config)
                              for _, world, run, rows in runs])
                print(f"| {fov_deg:g} | {contrast:g} | {c_th} | {rate_text(res.same_matched, res.same_pairs)} | "
                      f"{rate_text(res.diff_rejected, res.diff_pairs)} | "
                      f"{rate_text(res.alike_rejected, res.alike_pairs)} |", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
