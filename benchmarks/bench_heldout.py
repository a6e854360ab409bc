"""Held-out scoring: in-sample worlds beside worlds and seeds nobody tuned on.

``PYTHONPATH=. .venv/bin/python benchmarks/bench_heldout.py [--quick]
[--scheduler ADDRESS] [--workers N] [--out DIR]``

The lists below are fixed (issue 13): a change that raises the in-sample
score and lowers the held-out one does not land.

- ``IN_SAMPLE``: random offices the project has been tuned or tested on
  (``3:11`` tuned seed by seed; the six of the issue's new-user trial;
  ``3:0``, ``3:1``, ``4:1`` in the tests and benchmarks).
- ``HELD_OUT``: random offices of sizes 3 to 6 with seeds 2001-2003, drawn
  when this file was written, before any of them was explored; no threshold
  was set while looking at them.
- ``HELD_OUT_WILD``: wild offices (``sim.wildoffice``) of sizes 3 and 4,
  seeds 2001-2002, both with the issue's widths (up to 4 m) and capped at
  3 m (``:3``), beyond the comfort band.
- ``DEV``: the development set of the session that fixed halls, dead ends
  and wall gaps (random offices 3:3001-3012 and 4:3001-3004, wild offices
  3:3001-3003): its failures were looked at and fixed, so it is in-sample now.
- ``FRESH``: random offices of sizes 3 to 6 with seeds 4001-4002, added with
  the development set and explored first when the defaults were frozen (no
  one had run them before): a second held-out list.
- ``FRESH6``: random offices of sizes 3 to 6 with seeds 7001-7002 and wild
  offices of sizes 3 and 4 with seed 7001 (widths up to 4 m and capped at
  3 m), drawn by the lead in session 6 after that session's explorer changes
  were frozen and scored, before any of them was explored: a third
  held-out list, for the changes the other two lists had already seen.
- ``FRESH7``: random offices of sizes 3 to 6 with seeds 9001-9002 and wild
  offices of sizes 3 and 4 with seed 9001 (both widths), drawn by the lead
  at the start of session 7, run once on that session's starting state
  (before) and once on its merged main (after), nothing looked at between.
- ``FRESH8``: random offices of sizes 3 to 6 with seeds 10001-10002 and wild
  offices of sizes 3 and 4 with seed 10001 (both widths), drawn by the lead
  at the start of session 8 the same way, before any of them was explored.
- ``FRESH9``: random offices of sizes 3 to 6 with seeds 11001-11002 and wild
  offices of sizes 3 and 4 with seed 11001 (both widths), drawn by the lead
  at the start of session 9 the same way, before any of them was explored.
- ``FRESH10``: random offices of sizes 3 to 6 with seeds 12001-12002 and wild
  offices of sizes 3 and 4 with seed 12001 (both widths), drawn by the lead
  at the start of session 10 the same way, before any of them was explored.
- ``FRESH11``: random offices of sizes 3 to 6 with seeds 13001-13002 and wild
  offices of sizes 3 and 4 with seed 13001 (both widths), drawn by the lead
  at the start of session 11 the same way, before any of them was explored.
- ``FRESH12``: random offices of sizes 3 to 6 with seeds 14001-14002 and wild
  offices of sizes 3 and 4 with seed 14001 (both widths), drawn by the lead
  at the start of session 12 the same way, before any of them was explored.
- ``FRESH13``: random offices of sizes 3 to 6 with seeds 15001-15002 and wild
  offices of sizes 3 and 4 with seed 15001 (both widths), drawn by the lead
  at the start of session 13 the same way, before any of them was explored.
- ``FRESH14``: random offices of sizes 3 to 6 with seeds 16001-16002 and wild
  offices of sizes 3 and 4 with seed 16001 (both widths), drawn by the lead
  at the start of session 14 the same way, before any of them was explored.
- ``FRESH15``: random offices of sizes 3 to 6 with seeds 17001-17002 and wild
  offices of sizes 3 and 4 with seed 17001 (both widths), drawn by the lead
  at the start of session 15 the same way, before any of them was explored.
- ``FRESH16``: random offices of sizes 3 to 6 with seeds 18001-18002 and wild
  offices of sizes 3 and 4 with seed 18001 (both widths), drawn by the lead
  at the start of session 16 the same way, before any of them was explored.

Every exploration is one robot, LPM mode, robot seed 0, the landed noise
(``SimNoise()`` defaults), the travel budget of ``bridge.agents.navigation``
(3 travels per segment and unexplored dstate of the preferred map, at most
``--max-travels``, 150; it was a fixed 60 before session 5), run as a Dask
task (``bridge.sweep``); the table
goes to ``DIR/heldout.csv`` and a side-by-side summary is printed (markdown).
``--quick``: the first world of each list only. ``--table CSV``: explore
nothing; print the README's two tables (per set, per world) from a stored
table such as ``docs/heldout.csv``.
"""
from __future__ import annotations

import argparse
import os
import sys

from bridge.sweep.engine import run_tasks
from bridge.sweep.run import run_task
from bridge.sweep.table import COLUMNS, markdown, rates, read_csv, to_csv
from bridge.sweep.tasks import expand

IN_SAMPLE = ("random-office:3:11", "random-office:3:23", "random-office:3:58", "random-office:4:7",
             "random-office:4:31", "random-office:4:90", "random-office:5:2", "random-office:3:0",
             "random-office:3:1", "random-office:4:1")
HELD_OUT = tuple(f"random-office:{size}:{seed}" for size in (3, 4, 5, 6) for seed in (2001, 2002, 2003))
HELD_OUT_WILD = tuple(f"wild-office:{size}:{seed}{cap}" for cap in ("", ":3") for size in (3, 4)
                      for seed in (2001, 2002))
DEV = (tuple(f"random-office:3:{seed}" for seed in range(3001, 3013))
       + tuple(f"random-office:4:{seed}" for seed in range(3001, 3005))
       + tuple(f"wild-office:3:{seed}" for seed in range(3001, 3004)))
FRESH = tuple(f"random-office:{size}:{seed}" for size in (3, 4, 5, 6) for seed in (4001, 4002))


def drawn_list(seed: int) -> tuple[str, ...]:
    """A list drawn at a session's start: random offices 3-6 with seeds
    ``seed`` and ``seed + 1``, wild offices 3-4 with ``seed`` at both widths."""
    return (tuple(f"random-office:{size}:{s}" for size in (3, 4, 5, 6) for s in (seed, seed + 1))
            + tuple(f"wild-office:{size}:{seed}{cap}" for cap in ("", ":3") for size in (3, 4)))


FRESH6, FRESH7, FRESH8, FRESH9 = (drawn_list(seed) for seed in (7001, 9001, 10001, 11001))
FRESH10, FRESH11, FRESH12, FRESH13 = (drawn_list(seed) for seed in (12001, 13001, 14001, 15001))
FRESH14, FRESH15 = drawn_list(16001), drawn_list(17001)
FRESH16 = drawn_list(18001)
SETS = {"held-out": HELD_OUT, "in-sample": IN_SAMPLE, "held-out wild": HELD_OUT_WILD,
        "dev": DEV, "fresh held-out": FRESH, "fresh held-out 6": FRESH6, "fresh held-out 7": FRESH7,
        "fresh held-out 8": FRESH8, "fresh held-out 9": FRESH9,
        "fresh held-out 10": FRESH10, "fresh held-out 11": FRESH11,
        "fresh held-out 12": FRESH12, "fresh held-out 13": FRESH13,
        "fresh held-out 14": FRESH14, "fresh held-out 15": FRESH15,
        "fresh held-out 16": FRESH16}


#: How a run ended, in a few words, from the start of its status line.
ENDINGS = (("the preferred map has no travelable", "done"),
           ("the abducer did not finish the solve", "stopped: the solve limit (conflicts)"),
           ("may have missed a revisit", "stopped: the map may have missed a revisit"),
           ("may have merged two places", "stopped: a short cycle of the map does not close"),
           ("a dead end's own scans saw open space", "stopped: a dead end saw open space"),
           ("may be unfinished", "stopped: a star without its way in"),
           ("judged misread (M1o)", "stopped: a re-read law not confirmed"),
           ("the preferred map is not unique", "stopped: not unique, no travel tells the maps apart"),
           ("the preferred map has unexplored dstates", "stopped: unexplored dstates out of reach"),
           ("stopped after", "stopped: travel budget"),
           ("the travel ran into a wall", "stopped: travel into a wall, no place seen"),
           ("ended blocked", "stopped: travel blocked"), ("ended timeout", "stopped: travel timed out"),
           ("no dstate the robot can have arrived on", "stopped: no dstate to have arrived on"),
           ("fragments no control law follows", "stopped: fragments no law follows left"),
           ("came back to the place it left", "stopped: a travel came back to the place it left"),
           ("error", "error"))
SUMMARY = ("set", "runs", "correct", "unique_wrong", "silent_wrong", "split", "unreachable", "sim_time_s")


def ending(status: str) -> str:
    """The few words of :data:`ENDINGS` for a run's status line (else the line itself)."""
    return next((words for key, words in ENDINGS if key in status), status)


def world_table(rows: list[dict]) -> str:
    """One markdown line per run: counts beside the true ones, verdicts, how it ended."""
    yes = {"1": "yes", "0": "no", "True": "yes", "False": "no", "": "no"}
    lines = [("| world | set | places (true) | paths (true) | segments (true) | true map | unique "
              "| trace splits | how it ended |"), "|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        lines.append(f"| `{r['world']}` | {r['set']} | {r['places']} ({r['true_places']}) | {r['paths']} "
                     f"({r['true_paths']}) | {r['segments']} ({r['true_segments']}) | "
                     f"{yes.get(str(r['correct']), r['correct'])} | {yes.get(str(r['unique']), r['unique'])} | "
                     f"{r['splits'] or 0} | {ending(str(r['status']))} |")
    return "\n".join(lines)


def print_tables(path: str) -> int:
    """Print the per-set and per-world tables of a stored held-out table."""
    try:
        rows = read_csv(path)
    except (OSError, ValueError) as exc:
        print(f"input error: --table: {exc}", file=sys.stderr)
        return 2
    if rows and "set" not in rows[0]:
        print(f"input error: --table: {path}: no 'set' column (not a bench_heldout table)", file=sys.stderr)
        return 2
    print(markdown(rates(rows, ("set",)), SUMMARY))
    print()
    print(world_table(rows))
    return 0


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--quick", action="store_true", help="the first world of each list only")
    ap.add_argument("--sets", default=",".join(SETS), help="comma list of: " + ", ".join(SETS))
    ap.add_argument("--scheduler", default=None, help="Dask scheduler address (default: a local cluster)")
    ap.add_argument("--workers", type=int, default=None, help="local cluster workers (default: every core)")
    ap.add_argument("--max-travels", type=int, default=150)
    ap.add_argument("--out", default="out/heldout")
    ap.add_argument("--table", default=None, help="print the tables of a stored heldout.csv; explore nothing")
    args = ap.parse_args(argv)
    if args.table:
        return print_tables(args.table)
    names = [s.strip() for s in args.sets.split(",") if s.strip()]
    if set(names) - set(SETS):
        print(f"input error: --sets: unknown {sorted(set(names) - set(SETS))}", file=sys.stderr)
        return 2
    worlds = [w for n in names for w in (SETS[n][:1] if args.quick else SETS[n])]
    tasks = expand(worlds, [0], [("default", 0.0)], [1], ["lpm"])
    set_of = {w: n for n in names for w in SETS[n]}
    os.makedirs(args.out, exist_ok=True)
    partial = os.path.join(args.out, "heldout.partial.csv")
    with open(partial, "w", encoding="utf-8") as handle:
        handle.write(to_csv([], ("set",) + COLUMNS))

    def keep(row: dict) -> None:
        """Append each finished row (finishing order) so a stopped run keeps them."""
        with open(partial, "a", encoding="utf-8") as out:
            out.write(to_csv([{**row, "set": set_of[row["world"]]}], ("set",) + COLUMNS).split("\n", 1)[1])

    rows = run_tasks(tasks, run_task, scheduler=args.scheduler, workers=args.workers,
                     max_travels=args.max_travels, on_row=keep)
    for row in rows:
        row["set"] = set_of[row["world"]]
    with open(os.path.join(args.out, "heldout.csv"), "w", encoding="utf-8") as handle:
        handle.write(to_csv(rows, ("set",) + COLUMNS))
    print(markdown(rates(rows, ("set",)), SUMMARY))
    print()
    for row in rows:
        print(f"{row['set']:14s} {row['world']:24s} {row.get('places', '-')}/{row.get('true_places', '-')} "
              f"places, correct {row.get('correct', '-')}, unique {row.get('unique', '-')}, "
              f"splits {row.get('splits', '-')}: {row['status']}")
    print(f"wrote {os.path.join(args.out, 'heldout.csv')}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
