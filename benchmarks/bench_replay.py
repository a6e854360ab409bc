"""Replay every shared laser log against its hand-drawn truth (issue 11).

    PYTHONPATH=. .venv/bin/python benchmarks/bench_replay.py [LOG ...] [--count-cap N]

Per log: scans, visits, travels, trace splits (traces - 1: travels perception
could not tie to dstates plus the abducer's cuts), places / paths / segments
of the preferred map, place recall, same-place precision and recall over
visit pairs, segment precision and recall, exact partition, star agreement
(of the visit pairs at one true place, the share whose perceived stars agree:
same laws and reverses under a rotation, one heading offset within 30
degrees; perception alone, before the abducer), the online
step's median and maximum time, and the whole replay's time. Truths:
tests/data/truth/<log>.truth.json (docs/log-truth.md). Same defaults for every log.
"""
from __future__ import annotations

import argparse
import math
import os
import statistics
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from bridge.online import abduce_online  # noqa: E402
from bridge.replay import segmentation_facts  # noqa: E402
from bridge.validate import describe_errors, validate  # noqa: E402
from perception.carmen import read_laser  # noqa: E402
from perception.logtruth import carry_to_reference, load_truth, place_of_visit, score_map  # noqa: E402
from perception.runmap import TruthOverlay, build_run_map, draw_replay_map  # noqa: E402
from perception.segment import segment_run  # noqa: E402

LOGS_DIR = ROOT.parent / "shared" / "data" / "logs"
TRUTH_DIR = ROOT / "tests" / "data" / "truth"
LOGS = ("intel-corrected.log.gz", "freiburg-079-corrected.log.gz", "csail-corrected.log.gz",
        "intel-raw-odometry.clf.gz")


def truth_name(log: str) -> str:
    return log.split(".")[0] + ".truth.json"


def visit_record(seg, records, v: int) -> int:
    """The record of visit v where the robot stood nearest the visit's place centre."""
    visit = seg.visits[v]
    cx, cy = visit.core_xy
    return min(range(visit.first, visit.last + 1),
               key=lambda i: (records[i].pose.x - cx) ** 2 + (records[i].pose.y - cy) ** 2)


def same_star(a, b, tol_deg: float = 30.0) -> bool:
    """Two stars agree: same size, and under some rotation the same laws, the same
    reverse pairs and one common heading offset (within tol_deg for every dstate)."""
    k = len(a.dstates)
    if k != len(b.dstates):
        return False
    for r in range(k):
        pairs = [(a.dstates[i], b.dstates[(i + r) % k]) for i in range(k)]
        if any(x.law != y.law or (x.reverse_index + r) % k != y.reverse_index for x, y in pairs):
            continue
        offs = [math.remainder(y.heading_rad - x.heading_rad, 2 * math.pi) for x, y in pairs]
        mean = math.atan2(sum(math.sin(o) for o in offs), sum(math.cos(o) for o in offs))
        if all(abs(math.remainder(o - mean, 2 * math.pi)) <= math.radians(tol_deg) for o in offs):
            return True
    return False


def star_agreement(seg, truth_of) -> float | None:
    """Of the pairs of visits at one true place, the share whose stars agree (perception alone)."""
    pairs = agree = 0
    for i in range(len(truth_of)):
        for j in range(i + 1, len(truth_of)):
            if truth_of[i] is not None and truth_of[i] == truth_of[j]:
                pairs += 1
                agree += same_star(seg.visits[i].star, seg.visits[j].star)
    return agree / pairs if pairs else None


def fmt(x) -> str:
    return "-" if x is None else f"{x:.2f}"


def draw(folder: str, log: str, records, truth, seg, poses, map_of, segs, frame_is_log: bool) -> None:
    """run_<log>.png: the replayed map on the log's own map (with the truth when in its frame)."""
    os.makedirs(folder, exist_ok=True)
    overlay = TruthOverlay(tuple((p.x, p.y, p.radius_m) for p in truth.places), tuple(sorted(truth.segments)))
    xy = [records[visit_record(seg, records, v)].pose[:2] for v in range(len(seg.visits))]
    draw_replay_map(build_run_map(records), records, os.path.join(folder, f"run_{log.split('.')[0]}.png"),
                    xy, map_of, segs, truth=overlay if frame_is_log else None,
                    title=f"{log}: {len(seg.visits)} visits, {len(set(map_of))} places (colour, P), "
                          + ("truth places T (green)" if frame_is_log else "truth not drawn: drifting frame"))


def bench(log: str, cap: int, details: bool = False, pictures: str | None = None) -> list[str]:
    start = time.perf_counter()
    records = read_laser(LOGS_DIR / log)
    truth = load_truth(TRUTH_DIR / truth_name(log))
    seg = segment_run(records)
    obs, _ = segmentation_facts(seg)
    errors = validate(obs)
    if errors:
        return [log, str(len(records)), str(len(seg.visits)), "exit 2: " + describe_errors(errors).splitlines()[0]]
    steps: list[float] = []
    last = [time.perf_counter()]

    def on_step(_v, _r) -> None:
        now = time.perf_counter()
        steps.append(now - last[0])
        last[0] = now
    last[0] = time.perf_counter()
    run = abduce_online([obs.for_visit(v) for v in obs.visits()], cap=cap, out=None, on_step=on_step)
    elapsed = time.perf_counter() - start
    idx = [visit_record(seg, records, v) for v in range(len(seg.visits))]
    if truth.reference_log:
        ref = read_laser(LOGS_DIR / truth.reference_log)
        poses = carry_to_reference(records, ref, idx)
        trajectory = [p[:2] for p in carry_to_reference(records, ref, range(len(records)))]
    else:
        poses = [records[i].pose for i in idx]
        trajectory = [r.pose[:2] for r in records]
    truth_of = place_of_visit(truth, poses)
    topo = run.result.map
    map_of = [topo.place_of.get(v) for v in range(len(seg.visits))]
    segs = [(s.place, s.to_place) for s in topo.undirected_segments()]
    s = score_map(truth, truth_of, map_of, segs, trajectory)
    if pictures:
        draw(pictures, log, records, truth, seg, poses, map_of, segs, truth.reference_log is None)
    if details:
        for v, visit in enumerate(seg.visits):
            laws = " ".join(f"{d.law[:3]}{round(math.degrees(d.heading_rad)) % 360}" for d in visit.star.dstates)
            print(f"  visit {v} scans {visit.first}-{visit.last} at ({poses[v][0]:.1f}, {poses[v][1]:.1f}) "
                  f"truth {truth_of[v]} map {map_of[v]} | {laws}", file=sys.stderr)
        print("  cuts at visits", run.cuts, file=sys.stderr)
    splits = len(seg.visits) - 1 - len(run.obs.travels)
    return [log.split(".")[0], str(len(records)), str(len(seg.visits)), str(len(run.obs.travels)), str(splits),
            f"{topo.num_places}/{topo.num_paths}/{topo.num_segments}", f"{s.places_visited}",
            f"{s.visits_at_no_place}", fmt(s.place_recall), fmt(s.same_precision), fmt(s.same_recall),
            fmt(s.segment_precision), fmt(s.segment_recall), "yes" if s.exact else "no",
            fmt(star_agreement(seg, truth_of)),
            f"{statistics.median(steps):.2f}/{max(steps):.2f}", f"{elapsed:.0f}"]


HEAD = ["log", "scans", "visits", "travels", "splits", "places/paths/segs", "truth places met",
        "visits at no place", "place recall", "same P", "same R", "seg P", "seg R", "exact", "star agreement",
        "step median/max s", "time s"]


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("logs", nargs="*", default=list(LOGS))
    ap.add_argument("--count-cap", type=int, default=1000)
    ap.add_argument("--pictures", metavar="DIR", help="write run_<log>.png there")
    ap.add_argument("--details", action="store_true", help="each visit's truth, map place and star (stderr)")
    args = ap.parse_args(argv)
    print("| " + " | ".join(HEAD) + " |")
    print("|" + "---|" * len(HEAD))
    for log in args.logs:
        print("| " + " | ".join(bench(os.path.basename(log), args.count_cap, args.details, args.pictures)) + " |", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
