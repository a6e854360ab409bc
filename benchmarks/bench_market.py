"""Team coverage by market-based exploration (issue 6, "A team of robots"; paper 001, Fig. 7).

    PYTHONPATH=. .venv/bin/python benchmarks/bench_market.py [--seeds 5] [--office 5]

For 1 to 4 robots, from one start (place 0) and from dispersed starts (place 0,
then repeatedly the place farthest by corridor length from those chosen),
robots explore a graph world with :func:`bridge.agents.auction.explore_graph` until
every corridor has been travelled. Printed as a markdown table per world:
time (seconds at 1 m/s until the last corridor is covered), travels (corridor
traversals of all robots), and the repeat coverage rates, the paper's over
places, ``100 (N_visit - N_total) / N_total``, and the same over corridors.
Offices are ``bridge.synthetic.gridoffice.office(n, seed)``, averaged over the seeds.
"""
from __future__ import annotations

import argparse
import statistics
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from bridge.agents.auction import TeamRun, dispersed_starts, explore_graph  # noqa: E402
from bridge.synthetic.acesgrid import aces_grid  # noqa: E402
from bridge.synthetic.gridoffice import office  # noqa: E402

ROBOTS = (1, 2, 3, 4)
SPREADS = ("same", "dispersed")


def run_team(world, robots: int, spread: str) -> TeamRun:
    """One team run: all robots at place 0, or dispersed."""
    starts = [0] * robots if spread == "same" else dispersed_starts(world, robots)
    return explore_graph(world, starts)


def table(title: str, worlds: list) -> str:
    """Markdown rows averaged over ``worlds`` for every team size and start spread."""
    lines = [f"### {title}", "",
             "| robots | start | time (s) | travels | node repeat % (paper) | corridor repeat % |",
             "|---:|---|---:|---:|---:|---:|"]
    for robots in ROBOTS:
        for spread in SPREADS:
            runs = [run_team(w, robots, spread) for w in worlds]
            lines.append(f"| {robots} | {spread} | {statistics.mean(r.time for r in runs):.1f} "
                         f"| {statistics.mean(r.travels for r in runs):.1f} "
                         f"| {statistics.mean(r.node_repeat_rate for r in runs):.1f} "
                         f"| {statistics.mean(r.segment_repeat_rate for r in runs):.1f} |")
    return "\n".join(lines)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=5, help="office seeds 0..N-1 (default 5)")
    parser.add_argument("--office", type=int, default=5, help="office grid side n (default 5)")
    args = parser.parse_args()
    t0 = time.perf_counter()
    aces = aces_grid()
    print(table(f"aces (9 places, 12 corridors, {aces.corridors[0].length:.0f} m each)", [aces]))
    print()
    offices = [office(args.office, seed)[0] for seed in range(args.seeds)]
    places = statistics.mean(len(w.places) for w in offices)
    corridors = statistics.mean(len(w.corridors) for w in offices)
    print(table(f"office({args.office}, seed) for seeds 0..{args.seeds - 1} "
                f"(mean {places:.1f} places, {corridors:.1f} corridors)", offices))
    print(f"\n({time.perf_counter() - t0:.2f} s)")


if __name__ == "__main__":
    main()
