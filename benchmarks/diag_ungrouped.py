"""Which error class costs a replayed map the most (issue 11, session 13; develop logs only).

    PYTHONPATH=. .venv/bin/python benchmarks/diag_ungrouped.py [LOG ...] [--cache DIR] [--star NAME=V ...]

The log is replayed as ``bench_replay.py`` replays it (replay's defaults; the
facts, the map's places and segments are cached in ``--cache`` so that a
second look costs no replay). Then three tables:

1. **Visits not grouped** (same-place recall): for each true place with
   visits, its *anchor* is the map place holding most of them; every other
   visit of it gets the first class that applies against the anchor's
   visits: ``no map place``; ``arms differ`` (no visit of the anchor has as
   many dstates); ``laws differ`` (as many, but no rotation maps laws and
   reverse pairs); ``angles differ`` (laws agree under a rotation, A1's radial
   angles or A7's headings do not: bridge.abduce.agreeing.star_rotations);
   ``positions`` (the stars agree, P1 keeps them apart); ``abducer preferred
   apart`` (the stars agree and the positions allow it). Each missing pair of
   visits (one true place, two map places) is counted in its class, which is
   what it costs same-place recall.
2. **Visits grouped wrongly** (same-place precision): pairs at one map place
   of two true places (or one at none).
3. **Segments**: each map segment with the true places its ends stand for
   (bridge's majority rule, perception.logtruth.map_place_truth) and why it
   is wrong: ``an end at no true place``, ``both ends one true place`` (a
   duplicate place), ``missed place between`` (the travel behind it passed a
   true place no visit was made at, so two true places are joined by a
   segment the truth does not have), ``not adjacent``; and each true segment
   driven and not in the map: ``an end not visited`` (perception missed the
   place on every pass), ``missed on the travels`` (every travel the route
   drove along it passed a true place unseen... or left no visit at one end),
   ``ends at other map places``.

Held-out logs are refused (bench_replay.HELD_OUT).
"""
from __future__ import annotations

import argparse
import math
import os
import pickle
import sys
from collections import Counter, defaultdict
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from benchmarks import bench_replay  # noqa: E402
from benchmarks.bench_replay import LOGS_DIR, read_log, refuse_held_out  # noqa: E402
from bridge.abduce.agreeing import _along, _stars, star_rotations  # noqa: E402
from bridge.abduce.constants import DEFAULT_CONSTS  # noqa: E402
from bridge.replay import replay as replay_module  # noqa: E402
from bridge.replay.replay import replay_consts, replay_records  # noqa: E402
from bridge.replay.truth import score_replay  # noqa: E402
from perception.logtruth import map_place_truth, route_passes, route_segments  # noqa: E402
from perception.segconfig import SegmentConfig  # noqa: E402

DEVELOP = ("intel-corrected.log.gz", "freiburg-079-corrected.log.gz")


class _Topo:
    """The part of a TopoMap score_replay reads, rebuilt from the cache."""

    def __init__(self, place_of, segments):
        self.place_of = place_of
        self._segments = segments

    def undirected_segments(self):
        return [type("S", (), {"place": p, "to_place": q})() for p, q in self._segments]


def replayed(log: str, cache: str | None, config: SegmentConfig, settle: bool = False):
    """(seg, obs, place_of, segments, misperceived) of the log's replay, cached."""
    name = os.path.join(cache, log.split(".")[0] + ".pickle") if cache else None
    if name and os.path.exists(name):
        with open(name, "rb") as f:
            return pickle.load(f)
    records, _ = read_log(log)
    rep = replay_records(records, cap=1000, config=config, settle=settle,
                         progress=lambda line: print(f"  {log}: {line}", file=sys.stderr, flush=True))
    topo = rep.run.result.map
    out = (rep.seg, rep.obs, dict(topo.place_of), [(s.place, s.to_place) for s in topo.undirected_segments()],
           [m.atom() for m in (rep.run.result.misperceived or ())])
    if name:
        os.makedirs(cache, exist_ok=True)
        with open(name, "wb") as f:
            pickle.dump(out, f)
    return out


def star_class(stars, along, consts, u: int, t: int) -> str:
    """Why the stars of u and t are (not) one place as read, or ``agree``."""
    a, b = stars.get(u, []), stars.get(t, [])
    if len(a) != len(b):
        return "arms differ"
    n = abs(along[t][1] - along[u][1])
    k = len(a)
    laws = [r for r in range(k) if all(x[0] == b[(i + r) % k][0] for i, x in enumerate(a))]
    if not laws:
        return "laws differ"
    if star_rotations(b, a, n, consts["head_tol"], consts["head_drift"]) or \
            star_rotations(a, b, n, consts["head_tol"], consts["head_drift"]):
        return "agree"
    return "angles differ"


def pair_class(stars, along, where, consts, u: int, t: int, coincide=frozenset()) -> str:
    """The class of a pair of visits of one true place the map keeps apart: P1 apart
    (``positions``); stood close (P2 within pos_near less the drift allowance, or P4's
    coincident scans, ``coincide`` pairs (u, t), u < t), where P3 may realign any two
    stars, so the map chose to keep them apart (``close: kept apart``); else the
    stars' class, ``abducer preferred apart`` when they agree as read."""
    u, t = min(u, t), max(u, t)
    path = along[t][2] - along[u][2]
    dist = math.dist(where[u], where[t])
    drift = consts["pos_drift"] * path / 1000
    if dist > consts["pos_far"] + drift:
        return "positions"
    if dist + drift <= consts["pos_near"] or ((u, t) in coincide and dist <= consts["pos_near"]):
        return "close: kept apart"
    c = star_class(stars, along, consts, u, t)
    return "abducer preferred apart" if c == "agree" else c


ORDER = ("no map place", "positions", "arms differ", "laws differ", "angles differ", "abducer preferred apart",
         "close: kept apart")


def star_text(stars, v: int) -> str:
    return " ".join(f"{law[:3]}{h if h is not None else '?'}" for law, _, h in stars.get(v, []))


def recall_table(truth_of, place_of, obs, consts) -> Counter:
    """Table 1; returns the missing pairs per class."""
    stars, along = _stars(obs), _along(obs)
    where = {p.visit: (p.x_cm, p.y_cm) for p in obs.positions}
    coincide = {(c.earlier, c.later) for c in obs.coincides}
    by_truth: dict[int, list[int]] = defaultdict(list)
    for v, t in enumerate(truth_of):
        if t is not None:
            by_truth[t].append(v)
    pairs: Counter = Counter()
    print("| true place | visit | map place | anchor | class | star | anchor's stars |")
    print("|---|---|---|---|---|---|---|")
    for t, vs in sorted(by_truth.items()):
        if len(vs) < 2:
            continue
        counts = Counter(place_of.get(v) for v in vs if place_of.get(v) is not None)
        anchor = min(counts, key=lambda p: (-counts[p], min(v for v in vs if place_of.get(v) == p))) if counts else None
        at_anchor = [v for v in vs if place_of.get(v) == anchor]
        for v in vs:
            if place_of.get(v) == anchor and anchor is not None:
                continue
            if place_of.get(v) is None:
                cls = "no map place"
            else:
                got = [pair_class(stars, along, where, consts, u, v, coincide) for u in at_anchor]
                cls = min(got, key=lambda c: -ORDER.index(c)) if got else "no anchor"
            print(f"| {t} | {v} | {place_of.get(v)} | {anchor} | {cls} | {star_text(stars, v)} | "
                  + "; ".join(f"{u}: {star_text(stars, u)}" for u in at_anchor) + " |")
        for i, u in enumerate(vs):
            for v in vs[i + 1:]:
                if place_of.get(u) is None or place_of.get(v) is None:
                    pairs["no map place"] += 1
                elif place_of.get(u) != place_of.get(v):
                    pairs[pair_class(stars, along, where, consts, u, v, coincide)] += 1
    return pairs


def precision_table(truth_of, place_of, obs, consts) -> Counter:
    """Table 2; returns the wrong pairs per class (the stars' class of each)."""
    stars, along = _stars(obs), _along(obs)
    wrong: Counter = Counter()
    print("\n| map place | visits (true place) |\n|---|---|")
    members: dict[int, list[int]] = defaultdict(list)
    for v, p in place_of.items():
        members[p].append(v)
    for p, vs in sorted(members.items()):
        truths = {truth_of[v] for v in vs}
        if len(truths) > 1:
            print(f"| {p} | " + ", ".join(f"{v} ({truth_of[v]}: {star_text(stars, v)})" for v in sorted(vs)) + " |")
            for i, u in enumerate(vs):
                for v in vs[i + 1:]:
                    if truth_of[u] != truth_of[v] or truth_of[u] is None:
                        wrong["at no true place" if None in (truth_of[u], truth_of[v])
                              else "stars " + star_class(stars, along, consts, u, v)] += 1
    return wrong


def missed_between(passes, seg, u: int, v: int, truth_of) -> list[int]:
    """True places the route passed between visits u and v (exclusive) with no visit there."""
    lo, hi = seg.visits[u].last, seg.visits[v].first
    return [p for p, first, last in passes if first > lo and last < hi and p not in (truth_of[u], truth_of[v])]


def segment_table(truth, truth_of, place_of, segments, seg, trajectory, driven) -> tuple[Counter, Counter]:
    """Table 3; returns (wrong map segments per class, missed true segments per class)."""
    stands = map_place_truth(truth_of, [place_of.get(v) for v in range(len(truth_of))])
    passes = route_passes(truth, trajectory)
    wrong: Counter = Counter()
    print("\n| map segment | true ends | class | travels behind it |\n|---|---|---|---|")
    for p, q in segments:
        a, b = stands.get(p), stands.get(q)
        behind = [(u, u + 1) for u in range(len(seg.visits) - 1)
                  if {place_of.get(u), place_of.get(u + 1)} == {p, q}]
        if a is None or b is None:
            cls = "an end at no true place"
        elif a == b:
            cls = "both ends one true place"
        elif (min(a, b), max(a, b)) in truth.segments:
            continue
        else:
            between = [missed_between(passes, seg, u, w, truth_of) for u, w in behind]
            cls = "missed place between" if between and all(between) else "not adjacent"
            behind = [f"{u}-{w} passed {m}" for (u, w), m in zip(behind, between)]
        wrong[cls] += 1
        print(f"| {p}-{q} | {a}-{b} | {cls} | {behind} |")
    hit = {(min(stands.get(p), stands.get(q)), max(stands.get(p), stands.get(q))) for p, q in segments
           if stands.get(p) is not None and stands.get(q) is not None}
    visited = {t for t in truth_of if t is not None}
    lost: Counter = Counter()
    print("\n| true segment driven, not in the map | class | detail |\n|---|---|---|")
    for a, b in sorted(driven):
        if (a, b) in hit:
            continue
        if a not in visited or b not in visited:
            cls, detail = "an end never visited", [x for x in (a, b) if x not in visited]
        else:
            trav = [(u, u + 1) for u in range(len(truth_of) - 1) if {truth_of[u], truth_of[u + 1]} == {a, b}]
            if not trav:
                cls, detail = "no travel between their visits", []
            else:
                cls = "ends at other map places"
                detail = [f"{u}-{w}: map {place_of.get(u)}-{place_of.get(w)} stand for "
                          f"{stands.get(place_of.get(u))}-{stands.get(place_of.get(w))}" for u, w in trav]
        lost[cls] += 1
        print(f"| {a}-{b} | {cls} | {detail} |")
    return wrong, lost


def diagnose(log: str, cache: str | None, config: SegmentConfig, settle: bool = False) -> None:
    seg, obs, place_of, segments, mis = replayed(log, cache, config, settle)
    records, truth = read_log(log)
    scored = score_replay(truth, seg, records, str(LOGS_DIR / log), _Topo(place_of, segments))
    truth_of = scored.place_of_visit
    consts = {**DEFAULT_CONSTS, **replay_consts(True, True)}
    trajectory = [r.pose[:2] for r in records]
    driven = route_segments(truth, trajectory)
    s = scored.score
    print(f"\n## {log}: {len(seg.visits)} visits, same P/R {s.same_precision:.2f}/{s.same_recall:.2f}, "
          f"seg P/R {s.segment_precision:.2f}/{s.segment_recall:.2f}; misperceived {mis}\n")
    pairs = recall_table(truth_of, place_of, obs, consts)
    wrong = precision_table(truth_of, place_of, obs, consts)
    seg_wrong, seg_lost = segment_table(truth, truth_of, place_of, segments, seg, trajectory, driven)
    passes = route_passes(truth, trajectory)
    spans = [(v.first, v.last) for v in seg.visits]
    missed = Counter(p for p, f, last in passes
                     if not any(t == p and a <= last and b >= f for (a, b), t in zip(spans, truth_of)))
    print(f"\nmissing same-place pairs by class: {dict(pairs)} (of {sum(pairs.values())})")
    print(f"wrong same-place pairs by class: {dict(wrong)}")
    print(f"wrong map segments by class: {dict(seg_wrong)} of {len(segments)}")
    print(f"true segments driven, lost, by class: {dict(seg_lost)} of {len(driven)}")
    print(f"passes through true places with no visit: {sum(missed.values())} of {len(passes)}, by place {dict(missed)}")


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("logs", nargs="*", default=list(DEVELOP))
    ap.add_argument("--cache", metavar="DIR", help="keep each replay's facts and map there")
    ap.add_argument("--star", action="append", default=[], metavar="NAME=V")
    ap.add_argument("--crossed", choices=["on", "off", "default"], default="default")
    ap.add_argument("--settle", choices=["on", "off"], default="off")
    ap.add_argument("--joint-stars", choices=["on", "off"], default="on" if replay_module.JOINT_STARS else "off")
    args = ap.parse_args(argv)
    replay_module.JOINT_STARS = args.joint_stars == "on"
    if refuse_held_out("diag_ungrouped", args.logs):
        return 2
    bench_replay.STAR_SETTINGS.update(bench_replay.star_read_of(args.star))
    config = bench_replay.with_crossed(SegmentConfig(), args.crossed)
    for log in args.logs:
        diagnose(log, args.cache, config, args.settle == "on")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
