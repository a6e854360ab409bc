"""Why each true segment the route drove is not in the replayed map (issue 11, session 15; develop logs only).

    PYTHONPATH=. .venv/bin/python benchmarks/diag_segments.py [LOG ...] [--cache DIR] [--truth FILE]
        [--crossed on|off|default] [--joint-stars on|off] [--segment NAME=V ...]

The log is replayed as ``bench_replay.py`` replays it (cached in ``--cache``
as ``diag_ungrouped.py`` caches it: the same DIR serves both, for one setting: a
cache holds the replay of the settings it was made with). ``--truth``: score
against that truth file instead of ``tests/data/truth/<log>.truth.json`` (for
instance an earlier version of the fixture). Segment recall
(perception.logtruth.score_map) counts only the truth segments the route drove
along (consecutive truth places it entered, joined by a truth segment), so a
segment the robot never travelled cannot count against the map; the first
line says how many there are. Every *drive* of the route along a true segment
(a, b) (a pass through a, then one through b, no truth place between) gets the
first class that applies, and the segment the class of its best drive (the one
that came closest to giving the map the segment, the order below, last best):

1. ``an end never a visit``: no visit of the log is at a (or b) at all;
2. ``an end unseen on the drive``: a and b both have visits, but on this drive
   no visit overlaps the pass through one of them (perception missed it then);
3. ``split by a false place``: visits at both passes, with a visit between them
   (at no true place, or at another true place the route did not enter);
4. ``tied to no dstate``: consecutive visits at a and b, but perception could
   not tie the travel between them to a dstate at both ends (no travel fact);
5. ``abducer merges / drops``: a travel fact joins visits at a and b, but the
   map's places of those visits stand for other true places (merged into
   another place), or stand for a and b with the segment still missing.
"""
from __future__ import annotations

import argparse
import sys
from collections import Counter
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from benchmarks import bench_replay  # noqa: E402
from benchmarks.bench_replay import LOGS_DIR, read_log, refuse_held_out  # noqa: E402
from benchmarks.diag_ungrouped import DEVELOP, _Topo, replayed  # noqa: E402
from bridge.replay import replay as replay_module  # noqa: E402
from bridge.replay.truth import score_replay  # noqa: E402
from perception.logtruth import load_truth, map_place_truth, route_passes, route_segments  # noqa: E402
from perception.segconfig import SegmentConfig  # noqa: E402

CLASSES = ("an end never a visit", "an end unseen on the drive", "split by a false place",
           "tied to no dstate", "abducer merges / drops")


def drives(passes) -> list[tuple[tuple[int, int, int], tuple[int, int, int]]]:
    """Consecutive passes of the route through two different truth places."""
    return [(p, q) for p, q in zip(passes, passes[1:]) if p[0] != q[0]]


def at_pass(spans, truth_of, place_pass) -> list[int]:
    """Visits at the pass's true place whose records overlap the pass."""
    place, first, last = place_pass
    return [v for v, ((f, l), t) in enumerate(zip(spans, truth_of)) if t == place and f <= last and l >= first]


def drive_class(spans, truth_of, tied, map_of, stands, ab, p, q) -> tuple[int, str]:
    """(class index, detail) of one drive along the true segment ``ab`` (passes p, q)."""
    visited = {t for t in truth_of if t is not None}
    if ab[0] not in visited or ab[1] not in visited:
        return 0, f"T{[x for x in ab if x not in visited]} never a visit"
    at_p, at_q = at_pass(spans, truth_of, p), at_pass(spans, truth_of, q)
    if not at_p or not at_q:
        return 1, f"scans {p[1]}-{q[2]}: no visit at T{p[0] if not at_p else q[0]}"
    u, w = max(at_p), min(at_q)
    if u > w:
        u, w = max(at_q), min(at_p)
    if w - u > 1:
        return 2, f"visits {u}-{w}: between them " + ", ".join(f"{x} (T{truth_of[x]})" for x in range(u + 1, w))
    if (u, w) not in tied:
        return 3, f"visits {u}-{w}: no travel fact"
    got = (stands.get(map_of[u]), stands.get(map_of[w]))
    return 4, f"visits {u}-{w}: map places {map_of[u]}-{map_of[w]} stand for T{got[0]}-T{got[1]}"


def lost_segments(truth, truth_of, map_of, segments, seg, obs, trajectory) -> Counter:
    """The table (printed) and the lost true segments per class."""
    stands = map_place_truth(truth_of, map_of)
    hit = set()
    for p, q in segments:
        a, b = stands.get(p), stands.get(q)
        if a is not None and b is not None and a != b:
            hit.add((min(a, b), max(a, b)))
    driven = route_segments(truth, trajectory) | (hit & truth.segments)
    passes = route_passes(truth, trajectory)
    spans = [(v.first, v.last) for v in seg.visits]
    tied = {(t.visit, t.to_visit) for t in obs.travels}
    lost: Counter = Counter()
    print(f"true segments {len(truth.segments)}, driven {len(driven)} "
          f"(the {len(truth.segments - driven)} never driven do not count), in the map {len(hit & driven)}\n")
    print("| true segment | class | drives | best drive |\n|---|---|---|---|")
    for ab in sorted(driven - hit):
        got = [drive_class(spans, truth_of, tied, map_of, stands, ab, p, q) for p, q in drives(passes)
               if (min(p[0], q[0]), max(p[0], q[0])) == ab]
        best = max(got) if got else (0, "no drive")
        lost[CLASSES[best[0]]] += 1
        print(f"| {ab[0]}-{ab[1]} | {CLASSES[best[0]]} | {len(got)} | {best[1]} |")
    return lost


def diagnose(log: str, cache: str | None, config: SegmentConfig, truth_file: str | None) -> None:
    seg, obs, place_of, segments, _ = replayed(log, cache, config)
    records, truth = read_log(log)
    if truth_file:
        truth = load_truth(truth_file)
    scored = score_replay(truth, seg, records, str(LOGS_DIR / log), _Topo(place_of, segments))
    s = scored.score
    print(f"\n## {log} ({truth_file or 'tests/data/truth'}): {len(seg.visits)} visits, "
          f"same P/R {s.same_precision:.2f}/{s.same_recall:.2f}, seg P/R {s.segment_precision:.2f}/"
          f"{s.segment_recall:.2f}\n")
    lost = lost_segments(truth, scored.place_of_visit, [place_of.get(v) for v in range(len(seg.visits))],
                         segments, seg, obs, [r.pose[:2] for r in records])
    print("\nlost true segments by class: " + ", ".join(f"{c} {lost[c]}" for c in CLASSES if lost[c])
          + f" (of {sum(lost.values())})")


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("logs", nargs="*", default=list(DEVELOP))
    ap.add_argument("--cache", metavar="DIR", help="keep each replay's facts and map there (diag_ungrouped's)")
    ap.add_argument("--truth", metavar="FILE", help="score against this truth file (one log only)")
    ap.add_argument("--crossed", choices=["on", "off", "default"], default="default")
    ap.add_argument("--joint-stars", choices=["on", "off"], default="on" if replay_module.JOINT_STARS else "off")
    ap.add_argument("--segment", action="append", default=[], metavar="NAME=V",
                    help="a perception.segconfig.SegmentConfig field, as bench_replay's (e.g. excursion_m=0)")
    args = ap.parse_args(argv)
    bench_replay.SEGMENT_SETTINGS.update(bench_replay.settings_of(args.segment, SegmentConfig()))
    replay_module.JOINT_STARS = args.joint_stars == "on"
    if refuse_held_out("diag_segments", args.logs):
        return 2
    if args.truth and len(args.logs) != 1:
        print("diag_segments: --truth FILE goes with one log", file=sys.stderr)
        return 2
    config = bench_replay.with_crossed(SegmentConfig(), args.crossed)
    for log in args.logs:
        diagnose(log, args.cache, config, args.truth)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
