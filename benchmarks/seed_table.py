"""The seed paper's comparison (Beeson et al., section 4.4) on ACES: candidate
maps after each travel with local topology (LPM mode) and with views only
(classic mode), on the same 14-travel route, and whether each mode's
preferred map is the true one.

    PYTHONPATH=. python benchmarks/seed_table.py [--cap N] [--out DIR]

Writes DIR/seed_table.md and DIR/seed_counts.png and prints the table. The
route and floor are the perfectly symmetric ones of ``bridge.synthetic.examples`` (LPM
facts with exact headings and lengths) and ``bridge.synthetic.viewgen`` (views: which of
left / ahead / right are open corridors). LPM mode is counted with A1-A7 and,
for comparison with the seed (which had no headings), with A1-A6.
"""
from __future__ import annotations

import argparse
import os
import sys
import time

from bridge.abduce.abducer import IncrementalAbducer
from bridge.abduce.views import solve_views
from bridge.facts.schema import parse_text
from bridge.report.pictures import draw_counts
from bridge.synthetic.examples import ACES_ROUTE, examples
from bridge.synthetic.viewgen import ACES_NAMES, aces_world
from bridge.synthetic.viewworld import classic_exploration

#: Place index 3*row+col of bridge.synthetic.acesgrid -> the compass names of viewgen.
NAME_OF = {3 * y + x: name for (x, y), name in ACES_NAMES.items()}


def lpm_counts(consts: dict[str, int] | None, cap: int) -> tuple[list[int], list[bool], bool]:
    """Candidate maps after each travel (visit 1..14), and whether the final
    preferred map is the true one and unique."""
    ex = {e.name: e for e in examples()}["aces_route"]
    obs = ex.run.obs
    online = IncrementalAbducer(consts)
    counts, capped, true_unique = [], [], False
    for v in obs.visits():
        result = online.add_visit(obs.for_visit(v))
        n, hit_cap = online.count(cap)
        counts.append(n)
        capped.append(hit_cap)
        true_unique = result.unique and result.map.place_of == ex.run.true_place_names()
    return counts[1:], capped[1:], true_unique


def view_counts(cap: int) -> tuple[list[int], list[bool], list[bool]]:
    """Classic mode: candidate maps after each travel (and the turns at the
    place reached), capped; and whether the preferred map is the true one."""
    route = [NAME_OF[p] for p in ACES_ROUTE]
    trace = classic_exploration(aces_world(), route, "n")
    truth = trace.true_identification()
    counts, capped, true_pref = [], [], []
    for k in range(1, len(route)):
        prefix = trace.prefix(k)
        result = solve_views(prefix_obs(prefix), count=True, cap=cap,
                             consts={"v_display": 0})
        counts.append(result.candidates)
        capped.append(result.capped)
        steps = set(result.dstate_of or {})
        true_pref.append(result.unique and result.dstate_of == {t: truth[t] for t in steps})
    return counts, capped, true_pref


def prefix_obs(trace):
    return parse_text(trace.to_text())


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cap", type=int, default=100_000)
    parser.add_argument("--out", default="out/seed_table")
    args = parser.parse_args(argv)
    t0 = time.perf_counter()
    lpm, lpm_capped, lpm_true = lpm_counts(None, args.cap)
    no_a7, no_a7_capped, no_a7_true = lpm_counts({"a7": 0}, args.cap)
    views, vcapped, vtrue = view_counts(args.cap)
    lines = ["| travel | LPM, A1-A7 | LPM, A1-A6 (no headings) | views only (classic) |",
             "|---:|---:|---:|---:|"]
    for k in range(len(lpm)):
        cells = [f"{n}" + ("+ (cap)" if hit else "") for n, hit in
                 ((lpm[k], lpm_capped[k]), (no_a7[k], no_a7_capped[k]), (views[k], vcapped[k]))]
        lines.append(f"| {k + 1} | " + " | ".join(cells) + " |")
    lines.append("")
    lines.append(f"Preferred map after the last travel is the true one (9 places, 6 paths, "
                 f"12 segments) and unique: LPM A1-A7 **{lpm_true}**, LPM A1-A6 "
                 f"**{no_a7_true}**, views **{vtrue[-1]}** (views: true after travels "
                 f"{[k + 1 for k, ok in enumerate(vtrue) if ok] or 'none'}).")
    table = "\n".join(lines)
    print(table)
    print(f"({time.perf_counter() - t0:.1f} s, cap {args.cap})")
    os.makedirs(args.out, exist_ok=True)
    with open(os.path.join(args.out, "seed_table.md"), "w", encoding="utf-8") as handle:
        handle.write(table + "\n")
    draw_counts({"local topology, A1-A7": lpm, "local topology, A1-A6": no_a7,
                 "views only": views}, os.path.join(args.out, "seed_counts.png"),
                capped={"local topology, A1-A7": lpm_capped, "local topology, A1-A6": no_a7_capped,
                        "views only": vcapped},
                title="ACES, 14-travel route: candidate maps after each travel")
    return 0


if __name__ == "__main__":
    sys.exit(main())
