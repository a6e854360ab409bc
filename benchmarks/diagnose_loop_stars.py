"""Why star agreement moves with loop closure: pose damage or segmentation (issue 11, session 10).

A develop log is drifted (perception.drift) and scan-matched with loop closure off
and on; perception segments each. For every visit the stars are read twice from
the *same* scans (the gather rule around the visit, as perception.segment does):
once at the run's poses (what replay sees) and once at the corrected log's poses
carried to the visit's own pose (what a perfect trajectory would give). If loop
closure bent the trajectory inside a visit (a pose jump, scans placed apart) the
two stars differ; if it did not, a change of star agreement comes from which
visits perception finds, not from the poses.

Per run: visits; each visit's internal pose error (the run's poses against the
corrected ones, relative to the visit's own pose, over its gathered scans: the
median over visits of the largest per visit, and the largest of all; m / deg);
star fidelity (share of visits whose star from the run's poses agrees with the
one from the corrected poses: same_star of bench_replay); star agreement (pairs at
one true place, bench_replay's) of perception's stars (tidied, tied to the travels),
and of the raw stars (star_from_scans, before tidying) from the run's poses and from
the reference poses, for the same visits. ``--reference matched``: the same, against the drifted log
matched without loop closure instead of the corrected log (what loop closure changed
inside each visit). ``--compare``: loop closure off against on, the star agreement
split into the pairs of visits both runs have (overlapping scans, one true place) and
the pairs with a visit only one run has (is a fall new visits, or changed stars?).
Develop logs only. A benchmark: it asserts nothing.

    PYTHONPATH=. .venv/bin/python benchmarks/diagnose_loop_stars.py intel-corrected.log.gz --drift 0 1 2 [--match NAME=V ...]
"""
from __future__ import annotations

import argparse
import math
import statistics
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

import numpy as np  # noqa: E402

from benchmarks.bench_replay import (  # noqa: E402
    LOGS_DIR,
    match_settings,
    read_log,
    read_matched,
    refuse_held_out,
    same_star,
    star_agreement,
)
from bridge.replay.truth import score_perception  # noqa: E402
from perception.angles import wrap_angle  # noqa: E402
from perception.detector import star_from_scans  # noqa: E402
from perception.lpm import Pose  # noqa: E402
from perception.poses import compose, relative  # noqa: E402
from perception.segconfig import SegmentConfig  # noqa: E402
from perception.segment import segment_run  # noqa: E402
from perception.stays import motion_heading, stay_indices  # noqa: E402


def carried(ref, run, anchor: int, i: int) -> Pose:
    """Scan i's corrected pose, carried so that the visit's anchor scan sits at its run pose."""
    return Pose(*compose(run[anchor].pose, relative(ref[anchor].pose, ref[i].pose)))


def visit_rows(ref, run, seg, config: SegmentConfig):
    """Per visit: (largest internal error m, deg, star from run poses, star from corrected poses)."""
    xy = np.array([r.pose[:2] for r in run], dtype=float)
    rows = []
    for k, v in enumerate(seg.visits):
        near = stay_indices(xy, v.first, v.last, v.core_xy, config.gather_m)
        a = v.nearest_record(run)
        err_m = err_deg = 0.0
        for i in near:
            p, q = run[i].pose, carried(ref, run, a, i)
            err_m = max(err_m, math.hypot(p.x - q.x, p.y - q.y))
            err_deg = max(err_deg, abs(math.degrees(float(wrap_angle(p.theta - q.theta)))))
        arrival = motion_heading(xy, v.first, False, config.motion_window_m) if k > 0 else None
        own = star_from_scans([(run[i].scan, run[i].pose) for i in near], v.core_xy, arrival, config.detector)
        fixed = star_from_scans([(run[i].scan, carried(ref, run, a, i)) for i in near], v.core_xy, arrival,
                                config.detector)
        rows.append((err_m, err_deg, own, fixed))
    return rows


def agreement(seg, truth_of, stars) -> float | None:
    """star_agreement with the visits' stars replaced (None stars never agree)."""
    visits = tuple(v._replace(star=s) if s is not None else v for v, s in zip(seg.visits, stars))
    bad = {k for k, s in enumerate(stars) if s is None}
    return star_agreement(seg._replace(visits=visits), [None if k in bad else t for k, t in enumerate(truth_of)])


def run_row(log: str, seed: int, kind: str, match: list[str], reference: str = "corrected") -> str:
    ref = (read_log(log)[0] if reference == "corrected"
           else read_matched(log, seed, kind, match_settings([*match, "loop_close=off"]))[0])
    run, truth, _ = read_matched(log, seed, kind, match_settings(match))
    config = SegmentConfig()
    seg = segment_run(run, config)
    truth_of = score_perception(truth, seg, run, str(LOGS_DIR / log)).place_of_visit
    rows = visit_rows(ref, run, seg, config)
    fidelity = [o is not None and f is not None and same_star(o, f) for _, _, o, f in rows]
    fmt = lambda x: "-" if x is None else f"{x:.2f}"  # noqa: E731
    return (f"| {log.split('.')[0]} {kind} drift {seed} | {' '.join(match) or '-'} | {reference} | {len(seg.visits)} | "
            f"{statistics.median(r[0] for r in rows):.2f} / {statistics.median(r[1] for r in rows):.1f} | "
            f"{max(r[0] for r in rows):.2f} / {max(r[1] for r in rows):.1f} | "
            f"{sum(fidelity) / len(fidelity):.2f} | {fmt(star_agreement(seg, truth_of))} | "
            f"{fmt(agreement(seg, truth_of, [o for *_, o, _ in rows]))} | "
            f"{fmt(agreement(seg, truth_of, [f for *_, f in rows]))} |")


def perceived(log: str, seed: int, kind: str, match: list[str]):
    """The drifted, matched run's segmentation and its visits' true places."""
    run, truth, _ = read_matched(log, seed, kind, match_settings(match))
    seg = segment_run(run, SegmentConfig())
    return seg, score_perception(truth, seg, run, str(LOGS_DIR / log)).place_of_visit


def pair_agreement(seg, truth_of, keep) -> tuple[int, float | None]:
    """Pairs of visits at one true place for which ``keep(i, j)`` holds, and the share
    whose stars agree."""
    pairs = [(i, j) for i in range(len(truth_of)) for j in range(i + 1, len(truth_of))
             if truth_of[i] is not None and truth_of[i] == truth_of[j] and keep(i, j)]
    agree = sum(same_star(seg.visits[i].star, seg.visits[j].star) for i, j in pairs)
    return len(pairs), (agree / len(pairs) if pairs else None)


def compare_row(log: str, seed: int, kind: str, match: list[str]) -> str:
    """Loop closure off against on: the visits of both runs that overlap in scans at one
    true place (common), and the star agreement among the common visits' pairs in
    each run, and of the pairs that involve a visit only the loop-closed run has."""
    off_seg, off_truth = perceived(log, seed, kind, [*match, "loop_close=off"])
    on_seg, on_truth = perceived(log, seed, kind, [*match, "loop_close=on"])

    def partner(v, seg, truth_of, other_seg, other_truth):
        return next((u for u, w in enumerate(other_seg.visits) if other_truth[u] == truth_of[v]
                     and w.first <= seg.visits[v].last and seg.visits[v].first <= w.last), None)
    on_common = {v for v in range(len(on_seg.visits)) if partner(v, on_seg, on_truth, off_seg, off_truth) is not None}
    off_common = {v for v in range(len(off_seg.visits)) if partner(v, off_seg, off_truth, on_seg, on_truth) is not None}
    fmt = lambda n_x: f"{n_x[0]}: {'-' if n_x[1] is None else f'{n_x[1]:.2f}'}"  # noqa: E731
    return (f"| {log.split('.')[0]} {kind} drift {seed} | {len(off_seg.visits)} / {len(on_seg.visits)} | "
            f"{len(off_common)} / {len(on_common)} | "
            f"{fmt(pair_agreement(off_seg, off_truth, lambda i, j: True))} / "
            f"{fmt(pair_agreement(on_seg, on_truth, lambda i, j: True))} | "
            f"{fmt(pair_agreement(off_seg, off_truth, lambda i, j: i in off_common and j in off_common))} / "
            f"{fmt(pair_agreement(on_seg, on_truth, lambda i, j: i in on_common and j in on_common))} | "
            f"{fmt(pair_agreement(off_seg, off_truth, lambda i, j: i not in off_common or j not in off_common))} / "
            f"{fmt(pair_agreement(on_seg, on_truth, lambda i, j: i not in on_common or j not in on_common))} |")


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("log")
    ap.add_argument("--drift", type=int, nargs="+", default=[0])
    ap.add_argument("--drift-kind", default="strong")
    ap.add_argument("--match", action="append", default=[], metavar="NAME=V")
    ap.add_argument("--reference", choices=["corrected", "matched"], default="corrected",
                    help="the poses the run's are compared with: the corrected log's, or the same "
                         "drifted log's matched without loop closure (what loop closure changed)")
    ap.add_argument("--compare", action="store_true",
                    help="loop closure off against on: star agreement of the visits both runs have "
                         "and of the pairs with a visit only one run has")
    args = ap.parse_args(argv)
    if refuse_held_out("diagnose_loop_stars", [args.log]):
        return 2
    if args.compare:
        print("| run | visits off / on | common visits off / on | all pairs (n: agreement) off / on "
              "| pairs of common visits off / on | pairs with a visit of one run only off / on |")
        print("|---|---|---|---|---|---|")
        for seed in args.drift:
            print(compare_row(args.log, seed, args.drift_kind, args.match), flush=True)
        return 0
    print("| run | matcher settings | reference | visits | internal error median m / deg | max m / deg | star fidelity "
          "| star agreement (perception's stars) | raw stars, run poses | raw stars, reference poses |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for seed in args.drift:
        print(run_row(args.log, seed, args.drift_kind, args.match, args.reference), flush=True)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
