"""Why perception misses passes through true places (issue 11, develop logs only).

    PYTHONPATH=. .venv/bin/python benchmarks/bench_passes.py [LOG ...] [--picture DIR] [--detail]

LOG: file names in ../shared/data/logs/ (default: the two develop logs; the
held-out logs are refused: they are scored once by bench_replay.py, never
diagnosed). For every pass of the route through a truth place
(perception.logtruth.route_passes: the stretch of poses within the place's
radius) it says whether perception (perception.segment, replay's default
configuration) made a visit there, and if not the first stage of the
segmentation that lost it:

- ``seen``: a visit at that true place overlaps the pass;
- ``visit elsewhere``: a visit overlaps the pass, but its pose (where it stood
  nearest its centre) is at another true place or at none (joined with a
  neighbour, or its centre off the place);
- ``untied``: a visit was read there but dropped (no dstate where it arrived or left);
- ``joined``: its star was a place, but it was joined with the visit before
  (centres within ``same_place_m``);
- ``star not a place``: the detector was in a place there, but the star read
  from every scan gathered around the stay is a plain corridor;
- ``outside region``: at some analysis of the pass a place star was found
  near, but the robot stood outside the region its gateways bound;
- ``gateways: no fragment``: place cores were near, but their stars are no
  place: the gateway rule opened too few fragments (the column "doors" counts
  passes where a gateway that opens no fragment lies at the core);
- ``no core``: no junction, dead end or sharp turn of the LPM's skeleton within reach.

The picture (``--picture DIR``: passes_<log>.png) draws each pass's stretch of
trajectory on the log's map, coloured by its reason, with the truth places.
"""
from __future__ import annotations

import argparse
import math
import os
import sys
from collections import Counter
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from benchmarks.bench_replay import star_agreement  # noqa: E402
from perception.carmen import read_laser  # noqa: E402
from perception.crossed import CrossedConfig  # noqa: E402
from perception.detector import PlaceDetector, _cores_near, _graph_of, inside_place_region, is_place  # noqa: E402
from perception.doorfront import door_refiner  # noqa: E402
from perception.logtruth import load_truth, place_of_visit, route_passes  # noqa: E402
from perception.runmap import build_run_map  # noqa: E402
from perception.segconfig import SegmentConfig  # noqa: E402
from perception.segment import _read_visits, segment_found  # noqa: E402
from perception.star import star_at  # noqa: E402
from perception.stays import merge_turn_backs, runs_in_place  # noqa: E402

LOGS_DIR = ROOT.parent / "shared" / "data" / "logs"
TRUTH_DIR = ROOT / "tests" / "data" / "truth"
DEVELOP = ("intel-corrected.log.gz", "freiburg-079-corrected.log.gz")
REASONS = ("seen", "visit elsewhere", "untied", "joined", "star not a place", "outside region",
           "gateways: no fragment", "no core")
COLOURS = dict(zip(REASONS, ("tab:green", "tab:purple", "tab:brown", "tab:pink", "tab:orange",
                             "tab:cyan", "tab:red", "black")))

#: stages of one analysis of the detector, lowest first (the best one of a pass is its reason)
NO_CORE, NO_FRAGMENT, OUTSIDE, INSIDE = range(4)


class TracingDetector(PlaceDetector):
    """The replay's PlaceDetector, recording at each analysis how far the place test got:
    (record index, stage, whether a gateway opening no fragment lies at a near core)."""

    def __init__(self, config, refine=None):
        super().__init__(config, refine)
        self.trace: list[tuple[int, int, bool]] = []
        self.index = -1

    def update(self, scan, pose):
        self.index += 1
        return super().update(scan, pose)

    def _analyse(self, robot_xy, prev):
        cfg = self.config
        graph, frame = _graph_of(self.lpm, cfg)
        anchor = prev.core_xy if prev.in_place else robot_xy
        reach = cfg.keep_core_m if prev.in_place else cfg.core_reach_m
        stage, door = NO_CORE, False
        for core in _cores_near(graph, frame, anchor, reach, cfg):
            star = star_at(graph, frame, core.node, None, cfg.gateway, cfg.star)
            if self.refine is not None:
                star = self.refine(star)
            door = door or any(not g.opens_fragment for g in star.gateways)
            if not is_place(star, cfg):
                stage = max(stage, NO_FRAGMENT)
                continue
            stage = max(stage, OUTSIDE)
            if inside_place_region(graph, frame, star, robot_xy):
                stage = INSIDE
                break
        self.trace.append((self.index, stage, door))
        return super()._analyse(robot_xy, prev)


def overlaps(span, first: int, last: int) -> bool:
    return span[0] <= last and span[1] >= first


def traced_raw_visits(records, config: SegmentConfig):
    """stays.raw_visits with the tracing detector: (first, last, core) of each run of
    records in a place neighbourhood, and the detector's trace."""
    det = TracingDetector(config.detect, door_refiner(records, config))
    return runs_in_place(records, det), det.trace


def diagnose(records, truth, config: SegmentConfig = SegmentConfig()):
    """Each pass (place, first, last, reason, door at a near core) and the segmentation
    replay makes (the same as segment_run's: its steps after the detector, on the
    traced detector's visits)."""
    xy = np.array([r.pose[:2] for r in records], dtype=float)
    found, trace = traced_raw_visits(records, config)
    seg = segment_found(records, found, config)
    spans = merge_turn_backs(found, config.same_place_m)
    read = _read_visits(records, xy, spans, config, [])
    alone = [bool(_read_visits(records, xy, [s], config, [])) for s in spans]
    truth_of = place_of_visit(truth, [records[v.nearest_record(records)].pose for v in seg.visits])
    out = []
    for place, first, last in route_passes(truth, xy):
        at = [t for v, t in zip(seg.visits, truth_of) if overlaps((v.first, v.last), first, last)]
        door = any(d for i, _, d in trace if first <= i <= last)
        over = [k for k, s in enumerate(spans) if overlaps(s[:2], first, last)]
        if place in at:
            reason = "seen"
        elif at:
            reason = "visit elsewhere"
        elif any(overlaps(r[:2], first, last) for r in read):
            reason = "untied"
        elif over:
            reason = "joined" if any(alone[k] for k in over) else "star not a place"
        else:
            best = max((s for i, s, _ in trace if first <= i <= last), default=NO_CORE)
            reason = {NO_CORE: "no core", NO_FRAGMENT: "gateways: no fragment", OUTSIDE: "outside region",
                      INSIDE: "star not a place"}[best]
        out.append((place, first, last, reason, door))
    return out, seg, truth_of


def picture(records, truth, passes, path: str, title: str) -> None:
    grid = build_run_map(records)
    occ = grid.occupancy()
    img = np.full(occ.shape, 0.85)
    img[occ == 1] = 1.0
    img[occ == 2] = 0.3
    res = grid.resolution
    ext = (grid.origin[0], grid.origin[0] + grid.n * res, grid.origin[1], grid.origin[1] + grid.n * res)
    xy = np.array([r.pose[:2] for r in records])
    lo, hi = xy.min(axis=0) - 3, xy.max(axis=0) + 3
    fig, ax = plt.subplots(figsize=(11, 11 * (hi[1] - lo[1]) / (hi[0] - lo[0]) + 0.6), dpi=100)
    ax.imshow(img, origin="lower", extent=ext, cmap="gray", vmin=0, vmax=1, interpolation="nearest")
    ax.plot(xy[:, 0], xy[:, 1], "-", color="tab:blue", lw=0.4, alpha=0.3)
    for p in truth.places:
        ax.add_patch(plt.Circle((p.x, p.y), p.radius_m, fill=False, color="tab:green", lw=0.6, alpha=0.6))
        ax.annotate(f"T{p.id}", (p.x, p.y), color="darkgreen", fontsize=7)
    for place, first, last, reason, _ in passes:
        ax.plot(xy[first:last + 1, 0], xy[first:last + 1, 1], "-", color=COLOURS[reason],
                lw=1.2 if reason == "seen" else 2.5, alpha=0.9)
    for reason in REASONS:
        ax.plot([], [], "-", color=COLOURS[reason], lw=3, label=reason)
    ax.legend(loc="upper right", fontsize=8)
    ax.set_xlim(lo[0], hi[0])
    ax.set_ylim(lo[1], hi[1])
    ax.set_aspect("equal")
    ax.set_title(title, fontsize=10)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)


def print_stars(seg, truth_of) -> None:
    """Each true place's visits with their stars (heading in degrees, law), to see why they disagree."""
    for place in sorted({t for t in truth_of if t is not None}):
        print(f"  T{place}:", file=sys.stderr)
        for v, (visit, t) in enumerate(zip(seg.visits, truth_of)):
            if t == place:
                star = " ".join(f"{d.law[:3]}{round(math.degrees(d.heading_rad)) % 360}" for d in visit.star.dstates)
                print(f"    visit {v} scans {visit.first}-{visit.last}: {star}", file=sys.stderr)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("logs", nargs="*", default=list(DEVELOP))
    ap.add_argument("--picture", metavar="DIR")
    ap.add_argument("--detail", action="store_true", help="one line per missed pass (stderr)")
    ap.add_argument("--crossed", choices=["on", "off"], default="off",
                    help="doors the route crosses open a fragment on every pass (perception.crossed)")
    ap.add_argument("--crossed-reach", type=float, default=CrossedConfig().reach_m, metavar="M",
                    help="perception.crossed's reach_m: doors this close to a place's centre are its own")
    args = ap.parse_args(argv)
    print("| log | visits | passes | " + " | ".join(REASONS)
          + " | pass recall | star agreement | missed with a door at a near core |")
    print("|" + "---|" * (len(REASONS) + 6))
    for log in args.logs:
        log = os.path.basename(log)
        if log not in DEVELOP:
            print(f"bench_passes: {log}: not a develop log (held-out logs are never diagnosed)", file=sys.stderr)
            return 2
        records = read_laser(LOGS_DIR / log)
        truth = load_truth(TRUTH_DIR / (log.split(".")[0] + ".truth.json"))
        config = SegmentConfig(crossed=CrossedConfig(reach_m=args.crossed_reach) if args.crossed == "on" else None)
        passes, seg, truth_of = diagnose(records, truth, config)
        count = Counter(r for *_, r, _ in passes)
        doors = sum(d for *_, r, d in passes if r != "seen")
        agree = star_agreement(seg, truth_of)
        print(f"| {log.split('.')[0]} | {len(seg.visits)} | {len(passes)} | "
              + " | ".join(str(count[r]) for r in REASONS)
              + f" | {count['seen'] / len(passes):.2f} | {'-' if agree is None else f'{agree:.2f}'} | {doors} |",
              flush=True)
        if args.detail:
            for place, first, last, reason, door in passes:
                if reason != "seen":
                    kind = truth.places[place].kind
                    print(f"  T{place} ({kind}) scans {first}-{last}: {reason}{' (door)' if door else ''}",
                          file=sys.stderr)
        if args.detail:
            print_stars(seg, truth_of)
        if args.picture:
            os.makedirs(args.picture, exist_ok=True)
            picture(records, truth, passes, os.path.join(args.picture, f"passes_{log.split('.')[0]}.png"),
                    f"{log}: {len(passes)} passes, {count['seen']} seen; missed ones coloured by reason")
    return 0


if __name__ == "__main__":
    sys.exit(main())
