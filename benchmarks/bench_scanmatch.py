"""Pose error of the scan matcher (perception.scanmatch) on the shared logs (issue 11).

    PYTHONPATH=. .venv/bin/python benchmarks/bench_scanmatch.py [LOG ...] [--drift SEED ...]
        [--drift-kind default|strong] [--match NAME=V ...] [--pictures DIR] [--held-out]

Develop logs (the corrected Intel and Freiburg 079 logs): their SLAM-corrected
poses are the truth; ``--drift SEED`` adds seeded odometry drift first
(perception.drift, as bench_replay's ``--drift``; "none" is the corrected log
itself). Per row, before and after matching: the relative pose error over 5 m
of path (translation m and rotation degrees, median and 95th percentile: what
smears one place's scans) and the absolute position error (mean and max; the
first pose is shared, nothing is aligned), plus how many scans were matched and
the matcher's time. The "after" columns are the matched poses even where replay
keeps the log's (its "replay uses" column: perception.scanmatch step 5, the log's
poses kept when they agree with the matched ones within trust_m / trust_deg).

Held-out logs (raw Intel, CSAIL) are refused unless ``--held-out`` is given
(score them once, after freezing the matcher). A drifting log has no truth
trajectory: only the scans it shares with its corrected log have a true pose
(perception.logtruth.scan_anchors), so its row is the relative pose error
between consecutive shared scans 5 m or more of path apart ("anchors"), and no
absolute error (the two frames are unrelated).

``--pictures DIR``: scanmatch_<log>.png, the log's occupancy grid built from
its poses beside the one built from the matched poses, with the trajectory.
"""
from __future__ import annotations

import argparse
import math
import os
import sys
from pathlib import Path

import matplotlib
import numpy as np

matplotlib.use("Agg")   # headless: pictures are written to files
import matplotlib.pyplot as plt  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from benchmarks.bench_replay import DRIFT_KINDS, HELD_OUT, LOGS_DIR, TRUTH_DIR, match_settings, truth_name  # noqa: E402
from perception.angles import wrap_angle  # noqa: E402
from perception.carmen import read_laser  # noqa: E402
from perception.drift import drifted  # noqa: E402
from perception.logtruth import load_truth, scan_anchors  # noqa: E402
from perception.poses import relative  # noqa: E402
from perception.runmap import build_run_map  # noqa: E402
from perception.scanmatch import MatchConfig, scan_matched  # noqa: E402

DEVELOP = ("intel-corrected.log.gz", "freiburg-079-corrected.log.gz")
WINDOW_M = 5.0


def pairs_apart(xy: np.ndarray, window_m: float = WINDOW_M) -> list[tuple[int, int]]:
    """(i, j): for each pose i, the first pose j at least window_m of path further."""
    path = np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(xy, axis=0).T))])
    ahead = np.searchsorted(path, path + window_m)
    return [(i, int(j)) for i, j in enumerate(ahead) if j < len(xy)]


def relative_error(truth: np.ndarray, poses: np.ndarray, pairs) -> tuple[np.ndarray, np.ndarray]:
    """Translation (m) and rotation (degrees) errors of the relative poses of ``pairs``."""
    trans, rot = [], []
    for i, j in pairs:
        a, b = relative(truth[i], truth[j]), relative(poses[i], poses[j])
        trans.append(math.hypot(a[0] - b[0], a[1] - b[1]))
        rot.append(abs(math.degrees(float(wrap_angle(a[2] - b[2])))))
    return np.array(trans), np.array(rot)


def cells(truth: np.ndarray, poses: np.ndarray, pairs, absolute: bool) -> list[str]:
    """RPE translation med/p95, rotation med/p95, and (absolute) position error mean/max."""
    trans, rot = relative_error(truth, poses, pairs)
    out = [f"{np.median(trans):.2f}/{np.percentile(trans, 95):.2f}",
           f"{np.median(rot):.1f}/{np.percentile(rot, 95):.1f}"]
    if absolute:
        err = np.hypot(*(truth[:, :2] - poses[:, :2]).T)
        out.append(f"{err.mean():.2f}/{err.max():.2f}")
    else:
        out.append("-")
    return out


def truth_poses(log: str, records):
    """The true poses and the record indices they belong to: every record of a corrected
    log (its own poses); a drifting log's scans shared with its corrected log."""
    truth = load_truth(TRUTH_DIR / truth_name(log))
    if truth.reference_log is None:
        return np.array([r.pose for r in records]), list(range(len(records)))
    reference = read_laser(LOGS_DIR / truth.reference_log)
    anchors = scan_anchors(records, reference)
    return np.array([reference[j].pose for _, j in anchors]), [i for i, _ in anchors]


def draw(folder: str, name: str, before, after, title: str) -> None:
    """scanmatch_<name>.png: the occupancy grid from the log's poses beside the matched one."""
    os.makedirs(folder, exist_ok=True)
    fig, axes = plt.subplots(1, 2, figsize=(14, 7), dpi=100)
    for ax, records, label in ((axes[0], before, "the log's poses"), (axes[1], after, "scan-matched poses")):
        grid = build_run_map(records, resolution_m=0.1)
        occ = grid.occupancy()
        img = np.where(occ == 1, 1.0, np.where(occ == 2, 0.0, 0.75))
        side = grid.n * grid.resolution
        ext = (grid.origin[0], grid.origin[0] + side, grid.origin[1], grid.origin[1] + side)
        xy = np.array([r.pose[:2] for r in records])
        ax.imshow(img, origin="lower", extent=ext, cmap="gray", vmin=0, vmax=1, interpolation="nearest")
        ax.plot(xy[:, 0], xy[:, 1], "-", color="tab:blue", lw=0.5, alpha=0.7)
        ax.set_title(label, fontsize=10)
        ax.tick_params(labelsize=6)
    fig.suptitle(title, fontsize=11)
    fig.tight_layout()
    fig.savefig(os.path.join(folder, f"scanmatch_{name}.png"))
    plt.close(fig)


def bench(log: str, seed: int | None, kind: str, pictures: str | None,
          base: MatchConfig = MatchConfig()) -> list[str]:
    """One row: the log (drifted with ``seed``), before and after matching."""
    records = read_laser(LOGS_DIR / log)
    true_xy, index = truth_poses(log, records)
    if seed is not None:
        records = drifted(records, DRIFT_KINDS[kind]._replace(seed=seed))
    matched, report = scan_matched(records, base._replace(trust_m=-1.0, trust_deg=-1.0))
    config = MatchConfig()
    verdict = ("matched" if report.agree_m > config.trust_m or report.agree_deg > config.trust_deg
               else "log kept")
    before = np.array([records[i].pose for i in index])
    after = np.array([matched[i].pose for i in index])
    absolute = len(index) == len(records)
    pairs = pairs_apart(true_xy[:, :2])
    name = log.split(".")[0] + ("" if seed is None else f"-{kind}-drift{seed}")
    if pictures:
        draw(pictures, name, records, matched,
             f"{name}: {report.matched} of {report.scans} scans matched in {report.seconds:.1f} s")
    return [name, "held-out" if log in HELD_OUT else "develop", str(len(records)), str(len(pairs)),
            *cells(true_xy, before, pairs, absolute), *cells(true_xy, after, pairs, absolute),
            f"{report.matched}", f"{report.moved_mean_m:.2f}/{report.moved_max_m:.2f}",
            f"{report.agree_m:.2f}/{report.agree_deg:.1f}", verdict, f"{report.seconds:.1f}"]


HEAD = ["log", "role", "scans", "pairs", "RPE m before (med/p95)", "RPE deg before", "abs m before (mean/max)",
        "RPE m after", "RPE deg after", "abs m after", "matched", "moved m (mean/max)",
        "log vs matched (m/deg per 5 m)", "replay uses", "matcher s"]


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("logs", nargs="*", default=list(DEVELOP))
    ap.add_argument("--drift", nargs="*", default=["none"], metavar="SEED",
                    help="drift seeds for the develop logs ('none': the log as it is)")
    ap.add_argument("--drift-kind", choices=sorted(DRIFT_KINDS), default="default")
    ap.add_argument("--pictures", metavar="DIR", help="write scanmatch_<log>.png there")
    ap.add_argument("--match", action="append", default=[], metavar="NAME=V",
                    help="a scan matcher setting (MatchConfig field), e.g. loop_close=on")
    ap.add_argument("--held-out", action="store_true", help="allow the held-out logs (score once, frozen)")
    args = ap.parse_args(argv)
    print("| " + " | ".join(HEAD) + " |")
    print("|" + "---|" * len(HEAD))
    for log in (os.path.basename(x) for x in args.logs):
        if log in HELD_OUT and not args.held_out:
            print(f"bench_scanmatch: {log} is held out: scored once with --held-out, after freezing", file=sys.stderr)
            return 2
        drifting = load_truth(TRUTH_DIR / truth_name(log)).reference_log is not None
        for seed in (["none"] if log in HELD_OUT or drifting else args.drift):
            row = bench(log, None if seed == "none" else int(seed), args.drift_kind, args.pictures,
                        match_settings(args.match))
            print("| " + " | ".join(row) + " |", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
