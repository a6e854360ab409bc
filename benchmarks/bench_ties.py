"""Are a replay's false same-place pairs ties? (issue 11, session 8; P7)

    PYTHONPATH=. .venv/bin/python benchmarks/bench_ties.py LOG [--drift SEED] [-c NAME=V ...]

Replays one develop log (optionally with seeded odometry drift, as
bench_replay's --drift) with replay's defaults and prints: whether the final
preferred map is unique (judged above P7's tie-break when it is on), its
costs by priority, the false same-place pairs (two visits the map puts at one
place whose true places differ) with their true places, and the visits where
the second optimal map (when there is one) puts them differently. A false
pair also found in the other optimum is not a tie P7 can break. Held-out logs
are refused (exit 2): they are scored, not diagnosed.
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from benchmarks.bench_replay import LOGS_DIR, read_log, refuse_held_out  # noqa: E402
from bridge.replay.replay import replay_records  # noqa: E402
from bridge.replay.truth import score_replay  # noqa: E402


def false_pairs(place_of: dict[int, int], truth_of: list[int | None]) -> list[tuple[int, int]]:
    """Visit pairs u < v at one map place whose (known) true places differ."""
    vs = sorted(place_of)
    return [(u, v) for i, u in enumerate(vs) for v in vs[i + 1:]
            if place_of[u] == place_of[v] and None not in (truth_of[u], truth_of[v]) and truth_of[u] != truth_of[v]]


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("log")
    ap.add_argument("--drift", type=int, metavar="SEED")
    ap.add_argument("-c", "--const", action="append", default=[], metavar="NAME=V")
    args = ap.parse_args(argv)
    if refuse_held_out("bench_ties", [args.log]):
        return 2
    records, truth = read_log(args.log, args.drift)
    consts = {k: int(v) for k, v in (c.split("=", 1) for c in args.const)}
    rep = replay_records(records, cap=100_000, consts=consts)
    result, topo = rep.run.result, rep.run.result.map
    truth_of = score_replay(truth, rep.seg, records, str(LOGS_DIR / args.log), topo).place_of_visit
    wrong = false_pairs(topo.place_of, truth_of)
    print(f"{args.log}{'' if args.drift is None else f' + drift seed {args.drift}'}: "
          f"unique {'yes' if result.unique else 'no'}, costs {dict(zip(result.priority, result.cost))}")
    print("false pairs: " + (", ".join(f"{u}-{v} (T{truth_of[u]}/T{truth_of[v]})" for u, v in wrong) or "none"))
    if len(result.optimal) > 1:
        other = result.optimal[1]
        moved = {v: (topo.place_of[v], other.place_of.get(v)) for v in sorted(topo.place_of)
                 if other.place_of.get(v) != topo.place_of[v]}
        print(f"second optimum: visits placed differently (visit: place here, there) {moved}; "
              f"false pairs there: {false_pairs(other.place_of, truth_of) or 'none'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
