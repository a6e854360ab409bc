"""Why a replayed map keeps apart two visits of one true place (issue 11 diagnosis).

    PYTHONPATH=. .venv/bin/python benchmarks/bench_revisits.py [LOG ...] [--position on|off] [--force]

For every pair of visits at one truth place (tests/data/truth) that the
preferred map puts at two places: how their perceived stars differ, read in
the log's frame (each dstate of the later visit matched to the earlier one's
pointing within 35 degrees): "same star" (every dstate matched, same laws),
"laws in class" (midline/leftwall/rightwall, deadend/none: kind M1),
"laws across classes" (a corridor read as a dead end or the reverse: M1b, or
P3 with positions), "one fragment" (one more or fewer, else the same: M2/M3),
"other"; and the distance between the two visits' positions (m) and the path
driven between them (m). Counts per category, then the pairs. With
``--force``, each visit with its first kept-apart earlier visit is forced
into one place on the online Control after the last visit (travels closed
to M7 as online): "no map", or what that costs more. Only on the develop
logs while designing (benchmarks/bench_replay.py HELD_OUT).
"""
from __future__ import annotations

import argparse
import math
import os
import sys
from collections import defaultdict
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from benchmarks.bench_replay import LOGS, LOGS_DIR, TRUTH_DIR, truth_name  # noqa: E402
from bridge.abduce.abducer import IncrementalAbducer  # noqa: E402
from bridge.abduce.online import add_visit_online  # noqa: E402
from bridge.replay.replay import segmentation_facts  # noqa: E402
from bridge.replay.truth import score_replay, visit_record  # noqa: E402
from perception.angles import angle_diff  # noqa: E402
from perception.carmen import read_laser  # noqa: E402
from perception.logtruth import load_truth  # noqa: E402
from perception.segment import segment_run  # noqa: E402
from perception.star import TRAVELABLE  # noqa: E402

MATCH_DEG = 35.0


def compare(a, b) -> str:
    """How star b differs from star a, dstates matched by heading in the log's frame."""
    used: set[int] = set()
    in_class = across = unmatched = 0
    for d in a.dstates:
        j = min(range(len(b.dstates)), key=lambda k: angle_diff(d.heading_rad, b.dstates[k].heading_rad))
        if angle_diff(d.heading_rad, b.dstates[j].heading_rad) > math.radians(MATCH_DEG) or j in used:
            unmatched += 1
            continue
        used.add(j)
        law = b.dstates[j].law
        if law != d.law:
            same_class = (law in TRAVELABLE) == (d.law in TRAVELABLE)
            in_class += same_class
            across += not same_class
    unmatched += len(b.dstates) - len(used)
    if unmatched == 0:
        return "same star" if in_class + across == 0 else "laws across classes" if across else "laws in class"
    if unmatched == 2 and in_class + across == 0 and abs(len(a.dstates) - len(b.dstates)) == 2:
        return "one fragment"
    return "other"


def online(records, position: bool):
    """Replay's segmentation and its online abducer after the last visit."""
    seg = segment_run(records)
    obs, _ = segmentation_facts(seg, records)
    abducer = IncrementalAbducer({"misperception": 1, "position": int(position), "pos_coincide": int(position)})
    for v in obs.visits():
        add_visit_online(abducer, obs.for_visit(v), count=False, cap=10, out=None)
    return seg, abducer


def forced(abducer, t: int, u: int) -> str:
    """What putting visits t and u at one place costs on the online Control."""
    rules = f"same_{t}_{u} :- at_place({t},P,_), at_place({u},P,_).\n:- not same_{t}_{u}."
    result = abducer.preferred_if(f"force_{t}_{u}", rules)
    if result.map is None:
        return "no map"
    return "+" + "/".join(str(a - b) for a, b in zip(result.cost, abducer.last.cost))


def diagnose(log: str, position: bool, force: bool) -> None:
    path = LOGS_DIR / log
    records = read_laser(path)
    truth = load_truth(TRUTH_DIR / truth_name(log))
    seg, abducer = online(records, position)
    topo = abducer.last.map
    truth_of = score_replay(truth, seg, records, str(path), topo).place_of_visit
    at = [records[visit_record(seg, records, v)] for v in range(len(seg.visits))]
    walked = [0.0]
    for r0, r1 in zip(records, records[1:]):
        walked.append(walked[-1] + math.hypot(r1.pose.x - r0.pose.x, r1.pose.y - r0.pose.y))
    index = {id(r): i for i, r in enumerate(records)}
    apart: dict[str, list[str]] = defaultdict(list)
    outcomes: dict[str, int] = defaultdict(int)
    pairs = 0
    for t in range(len(seg.visits)):
        first = True
        for u in range(t):
            if truth_of[t] is None or truth_of[t] != truth_of[u]:
                continue
            pairs += 1
            if topo.place_of.get(t) == topo.place_of.get(u):
                continue
            d = math.hypot(at[t].pose.x - at[u].pose.x, at[t].pose.y - at[u].pose.y)
            s = walked[index[id(at[t])]] - walked[index[id(at[u])]]
            note = ""
            if force and first:
                note = ", forced: " + forced(abducer, t, u)
                outcomes["no map" if note.endswith("no map") else "a map"] += 1
            first = False
            apart[compare(seg.visits[u].star, seg.visits[t].star)].append(f"{u}-{t} ({d:.1f} m, {s:.0f} m{note})")
    kept = sum(len(v) for v in apart.values())
    print(f"{log.split('.')[0]}: {pairs} pairs of visits at one true place, {kept} kept apart "
          f"(position {'on' if position else 'off'})"
          + (f"; forced: {dict(outcomes)} (cost increase per priority, highest first)" if force else ""))
    for kind, items in sorted(apart.items(), key=lambda kv: -len(kv[1])):
        print(f"  {len(items):3d} {kind}: " + ", ".join(items))


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("logs", nargs="*", default=list(LOGS[:2]))
    ap.add_argument("--position", choices=["on", "off"], default="on")
    ap.add_argument("--force", action="store_true", help="force each visit's first kept-apart pair into one place")
    args = ap.parse_args(argv)
    for log in args.logs:
        diagnose(os.path.basename(log), args.position == "on", args.force)
    return 0


if __name__ == "__main__":
    sys.exit(main())
