"""Figures for perception/README.md: gateways on floor plans, places on real logs.

    python -m perception.evaluate rooms  [--rooms DIR] [--out DIR]
    python -m perception.evaluate logs   [--logs DIR] [--truth CSV] [--out DIR]
    python -m perception.evaluate all

rooms: gateway detection over each whole floor plan of the Bormann et al.
room-segmentation benchmark; ground truth is the doorway / room-boundary
lines drawn into ``*_gt_segmentation.png``.  A detection matches a line when
its midpoint is within 0.3 m and its direction within 20 degrees (one-to-one,
closest first).  Prints recall and precision per plan and over all plans.

logs: segments each SLAM-corrected CARMEN log into visits (perception.segment)
and compares the visits' place centres with the hand-picked junctions of
tests/data/log_junctions.csv: how many truth points have a visit within 1.5 m,
and how many detected places (visit centres clustered greedily: within 1.5 m
of a cluster's first visit) have no visit within 1.5 m of any truth point.
"""
from __future__ import annotations

import argparse
import csv
import math
import sys
from pathlib import Path
from typing import NamedTuple

import cv2
import numpy as np
from scipy import ndimage

from perception.carmen import read_laser
from perception.detector import DetectorConfig
from perception.draw import draw_lpm
from perception.gateways import GatewayConfig, plan_gateways
from perception.grid_rays import GridFrame
from perception.lpm import FREE, OCCUPIED, UNKNOWN, build_lpm
from perception.runmap import build_run_map, draw_run_map
from perception.segconfig import SegmentConfig
from perception.segment import segment_run
from perception.skeleton import build_skeleton_graph

PLAN_RES = 0.05
ROOT = Path(__file__).resolve().parent.parent
#: The shared data folder: ``../shared`` relative to the project root.
SHARED = ROOT.parent / "shared"
DEFAULT_ROOMS = SHARED / "data" / "rooms"
DEFAULT_LOGS = SHARED / "data" / "logs"
DEFAULT_TRUTH = ROOT / "tests" / "data" / "log_junctions.csv"
LOG_FILES = {"intel": "intel-corrected.log.gz", "freiburg": "freiburg-079-corrected.log.gz",
             "csail": "csail-corrected.log.gz"}


class EvaluationError(ValueError):
    """Missing or malformed evaluation input."""


def _gray(path: Path) -> np.ndarray:
    img = cv2.imread(str(path), cv2.IMREAD_UNCHANGED)
    if img is None:
        raise EvaluationError(f"cannot read image {path}")
    if img.ndim == 3:
        img = cv2.cvtColor(img[:, :, :3], cv2.COLOR_BGR2GRAY)
    return img


def plan_occupancy(path: Path) -> np.ndarray:
    """Tri-state grid of a floor plan image: white free, dark occupied, grey unknown."""
    g = _gray(path)
    occ = np.full(g.shape, UNKNOWN, dtype=np.uint8)
    occ[g >= 250] = FREE
    occ[g < 128] = OCCUPIED
    return occ


class Line(NamedTuple):
    mid: tuple[float, float]
    angle: float  # radians, undirected (mod pi)


def _best_shift(plan: np.ndarray, gt: np.ndarray, reach: int = 6) -> tuple[int, int]:
    """The (rows, cols) shift that best aligns the plan's walls with the ground truth's walls
    (some ground-truth images are drawn a few pixels off their plan)."""
    pw = plan < 128
    gw = gt < 128
    best = (-1, (0, 0))
    for dr in range(-reach, reach + 1):
        for dc in range(-reach, reach + 1):
            score = int((np.roll(pw, (dr, dc), axis=(0, 1)) & gw).sum())
            if score > best[0]:
                best = (score, (dr, dc))
    return best[1]


def ground_truth_lines(plan_path: Path, gt_path: Path, resolution: float = PLAN_RES) -> list[Line]:
    """The lines drawn across free space in the ground-truth image (free in the plan, not white in
    the ground truth), in the plan's frame."""
    plan = _gray(plan_path)
    gt = _gray(gt_path)
    if plan.shape != gt.shape:
        raise EvaluationError(f"{plan_path.name} and {gt_path.name} differ in size")
    dr, dc = _best_shift(plan, gt)
    free = ndimage.binary_erosion(np.roll(plan >= 250, (dr, dc), axis=(0, 1)), iterations=1)
    mask = free & (gt < 250)
    labels, n = ndimage.label(mask, structure=np.ones((3, 3)))
    out = []
    for i in range(1, n + 1):
        rr, cc = np.nonzero(labels == i)
        if len(rr) < 6:
            continue
        pts = np.stack([cc - dc, rr - dr], axis=1).astype(float)
        mean = pts.mean(axis=0)
        cov = np.cov((pts - mean).T)
        w, v = np.linalg.eigh(cov)
        axis = v[:, int(np.argmax(w))]
        out.append(Line(((mean[0] + 0.5) * resolution, (mean[1] + 0.5) * resolution),
                        math.atan2(axis[1], axis[0]) % math.pi))
    return out


def detected_lines(occupancy: np.ndarray, resolution: float = PLAN_RES,
                   config: GatewayConfig = GatewayConfig()) -> list[Line]:
    """Gateways of a whole plan as lines, in the same (column, row) * resolution frame as the truth."""
    graph = build_skeleton_graph(occupancy, resolution)
    # frame with origin 0 and y = row: matches ground_truth_lines
    frame = GridFrame((0.0, 0.0), resolution)
    out = []
    for g in plan_gateways(graph, frame, config):
        (ax, ay), (bx, by) = g.ends
        out.append(Line(((ax + bx) / 2, (ay + by) / 2), math.atan2(by - ay, bx - ax) % math.pi))
    return out


def match_lines(detected: list[Line], truth: list[Line], max_dist_m: float = 0.3,
                max_angle_deg: float = 20.0) -> int:
    """Number of one-to-one matches, closest pairs first."""
    pairs = []
    for i, d in enumerate(detected):
        for j, t in enumerate(truth):
            dist = math.dist(d.mid, t.mid)
            dang = abs((d.angle - t.angle + math.pi / 2) % math.pi - math.pi / 2)
            if dist <= max_dist_m and dang <= math.radians(max_angle_deg):
                pairs.append((dist, i, j))
    used_d, used_t = set(), set()
    for _, i, j in sorted(pairs):
        if i not in used_d and j not in used_t:
            used_d.add(i)
            used_t.add(j)
    return len(used_d)


def evaluate_rooms(rooms_dir: Path = DEFAULT_ROOMS, out_dir: Path | None = None) -> list[dict]:
    rows = []
    for gt_path in sorted(rooms_dir.glob("*_gt_segmentation.png")):
        plan_path = gt_path.with_name(gt_path.name.replace("_gt_segmentation", ""))
        truth = ground_truth_lines(plan_path, gt_path)
        det = detected_lines(plan_occupancy(plan_path))
        m = match_lines(det, truth)
        rows.append({"plan": plan_path.stem, "truth": len(truth), "detected": len(det), "matched": m})
        if out_dir is not None:
            _draw_plan(plan_path, truth, det, out_dir / f"plan_{plan_path.stem}.png")
    return rows


def _draw_plan(plan_path: Path, truth, det, path: Path) -> None:
    img = cv2.cvtColor(_gray(plan_path), cv2.COLOR_GRAY2BGR)
    for lines, colour in ((truth, (0, 160, 0)), (det, (0, 0, 230))):
        for ln in lines:
            c = np.array(ln.mid) / PLAN_RES - 0.5
            d = np.array([math.cos(ln.angle), math.sin(ln.angle)]) * 8
            cv2.line(img, tuple(int(v) for v in c - d), tuple(int(v) for v in c + d), colour, 2)
    path.parent.mkdir(parents=True, exist_ok=True)
    cv2.imwrite(str(path), img)


def load_truth(path: Path = DEFAULT_TRUTH) -> dict[str, list[tuple[float, float, str]]]:
    out: dict[str, list] = {}
    with open(path) as fh:
        for row in csv.reader(line for line in fh if not line.startswith("#")):
            if not row:
                continue
            if len(row) != 4:
                raise EvaluationError(f"{path}: expected log,x,y,kind, got {row}")
            out.setdefault(row[0], []).append((float(row[1]), float(row[2]), row[3]))
    return out


def cluster_points(points, radius: float) -> list[list[tuple[float, float]]]:
    """Greedy clustering in order: a point within radius of a cluster's first point joins it."""
    clusters: list[list] = []
    for p in points:
        for c in clusters:
            if math.dist(c[0], p) <= radius:
                c.append(tuple(p))
                break
        else:
            clusters.append([tuple(p)])
    return clusters


def evaluate_log(name: str, logs_dir: Path = DEFAULT_LOGS, truth_path: Path = DEFAULT_TRUTH,
                 out_dir: Path | None = None, radius: float = 1.5) -> dict:
    records = read_laser(logs_dir / LOG_FILES[name])
    seg = segment_run(records)
    clusters = cluster_points([v.core_xy for v in seg.visits], radius)
    places = [c[0] for c in clusters]
    truth = load_truth(truth_path).get(name, [])
    found = [t for t in truth if any(math.dist(t[:2], v.core_xy) <= radius for v in seg.visits)]
    unmatched = [c for c in clusters if not any(math.dist(t[:2], p) <= radius for t in truth for p in c)]
    by_kind: dict[str, list[int]] = {}
    for t in truth:
        k = by_kind.setdefault(t[2], [0, 0])
        k[0] += 1
        k[1] += t in found
    if out_dir is not None:
        _draw_log(name, records, seg, places, truth, out_dir)
    return {"log": name, "truth": len(truth), "found": len(found), "places": len(places),
            "unmatched_places": len(unmatched), "visits": len(seg.visits), "travels": len(seg.travels),
            "by_kind": {k: f"{v[1]}/{v[0]}" for k, v in sorted(by_kind.items())}}


def _draw_log(name, records, seg, places, truth, out_dir: Path) -> None:
    out_dir.mkdir(parents=True, exist_ok=True)
    grid = build_run_map(records)
    draw_run_map(grid, records, out_dir / f"run_{name}.png", places=places,
                 truth=[t[:2] for t in truth], title=f"{name}: truth x (green), detected places o (red)")
    cfg = DetectorConfig()
    gather = SegmentConfig().gather_m
    xy = np.array([r.pose[:2] for r in records])
    for k, v in enumerate(seg.visits[:12]):
        lo, hi = v.first, v.last
        while lo > 0 and math.dist(xy[lo - 1], v.core_xy) <= gather:
            lo -= 1
        while hi + 1 < len(records) and math.dist(xy[hi + 1], v.core_xy) <= gather:
            hi += 1
        near = range(lo, hi + 1)
        lpm = build_lpm([(records[i].scan, records[i].pose) for i in near], v.core_xy, cfg.lpm)
        graph = build_skeleton_graph(lpm.occupancy(), lpm.resolution, cfg.skeleton)
        draw_lpm(lpm, graph, v.star, out_dir / f"lpm_{name}_{k:02d}.png",
                 title=f"{name} visit {k}: {' '.join(v.star.laws)}")


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m perception.evaluate", description=__doc__.splitlines()[0])
    ap.add_argument("what", choices=["rooms", "logs", "all"])
    ap.add_argument("--rooms", type=Path, default=DEFAULT_ROOMS)
    ap.add_argument("--logs", type=Path, default=DEFAULT_LOGS)
    ap.add_argument("--truth", type=Path, default=DEFAULT_TRUTH)
    ap.add_argument("--out", type=Path, default=None, help="write pictures here")
    ap.add_argument("--only", choices=sorted(LOG_FILES), action="append", help="logs to run (default all)")
    args = ap.parse_args(argv)
    if args.what in ("rooms", "all"):
        rows = evaluate_rooms(args.rooms, args.out)
        print(f"{'plan':24s} {'truth':>5s} {'det':>5s} {'match':>5s} {'recall':>7s} {'precision':>9s}")
        for r in rows:
            print(f"{r['plan']:24s} {r['truth']:5d} {r['detected']:5d} {r['matched']:5d} "
                  f"{r['matched'] / max(1, r['truth']):7.2f} {r['matched'] / max(1, r['detected']):9.2f}")
        t = sum(r["truth"] for r in rows)
        d = sum(r["detected"] for r in rows)
        m = sum(r["matched"] for r in rows)
        print(f"{'all':24s} {t:5d} {d:5d} {m:5d} {m / max(1, t):7.2f} {m / max(1, d):9.2f}")
    if args.what in ("logs", "all"):
        for name in args.only or sorted(LOG_FILES):
            r = evaluate_log(name, args.logs, args.truth, args.out)
            print(f"{r['log']}: truth {r['truth']}, found within 1.5 m {r['found']} ({r['by_kind']}); "
                  f"detected places {r['places']} ({r['visits']} visits, {r['travels']} travels), "
                  f"matching no truth point {r['unmatched_places']}")
            sys.stdout.flush()
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
