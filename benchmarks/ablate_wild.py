"""Wild-office settings one at a time (issue 13, session 9): which help wide
corridors, which cost the comfort-band offices.

``PYTHONPATH=. .venv/bin/python benchmarks/ablate_wild.py --wide band,junctions [--follower]
--worlds SPEC --out DIR``: explore every world of ``SPEC`` (as ``python -m
bridge sweep --worlds``; one robot, LPM mode, robot seed 0, the landed noise,
150 travels) with the named settings of :data:`bridge.agents.seeing.WIDE_SETTINGS`
switched on (``--wide none``: none) and, with ``--follower``, the law
follower's wide fallback (``sim.control.WIDE_LAWS``); ``--where-none off``
switches off the corner rule asked where the robot must find a place and
the usual rules see none (``seeing.TURNS_WHERE_NONE``, on by default since
session 11: ``off`` is the exploration before it); the runs go one after
the other in this process (the settings are module switches, so no Dask
workers), the table to ``DIR/ablate.csv`` (a row as each run ends; column
``where_none_asked``: how often the run asked the rules for where no place
is seen, 0 when it is the same run with ``--where-none off``).

``--explore WORLD``: one exploration with the same settings through
``python -m bridge explore`` (map, world and LPM pictures into ``DIR``), to
look at why a run went wrong.

Use development worlds only: never the lists of ``benchmarks/bench_heldout.py``.
"""
from __future__ import annotations

import argparse
import os
import sys

import sim.control as control
from bridge.agents import seeing
from bridge.cli.main import main as bridge_main
from bridge.sweep.engine import INLINE, run_tasks
from bridge.sweep.run import run_task
from bridge.sweep.table import COLUMNS, to_csv
from bridge.sweep.tasks import expand, expand_worlds

#: How many times the current run asked the rules for where no place is seen
#: (``seeing.turn_star_config``): 0 means the run is the run without them.
ASKED = [0]
_WHERE_NONE = seeing.turn_star_config


def _counted_where_none():
    """``seeing.turn_star_config``, counted in :data:`ASKED`."""
    ASKED[0] += 1
    return _WHERE_NONE()


def switch(names: str, follower: bool) -> frozenset[str]:
    """Switch the named settings on (``none``: none); the set switched on."""
    wanted = frozenset(n.strip() for n in names.split(",") if n.strip() and n.strip() != "none")
    unknown = wanted - set(seeing.WIDE_SETTINGS)
    if unknown:
        raise ValueError(f"--wide: unknown {sorted(unknown)} (known: {', '.join(seeing.WIDE_SETTINGS)})")
    seeing.WIDE = wanted
    control.WIDE_LAWS = follower
    return wanted


def add_wide_arguments(ap: argparse.ArgumentParser) -> None:
    """``--wide NAMES`` and ``--follower``: the wild settings a wild-office script switches on."""
    ap.add_argument("--wide", default="none", help="comma list of " + ", ".join(seeing.WIDE_SETTINGS))
    ap.add_argument("--follower", action="store_true", help="the law follower's wide fallback")


def switched(args: argparse.Namespace) -> bool:
    """Switch ``args``' wide settings on; False (the error said in one line) if one is unknown."""
    try:
        switch(args.wide, args.follower)
    except ValueError as exc:
        print(f"input error: {exc}", file=sys.stderr)
        return False
    return True


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    add_wide_arguments(ap)
    ap.add_argument("--where-none", choices=("on", "off"), default="on",
                    help="the corner rule where no place is seen at the start or a wall (seeing.TURNS_WHERE_NONE)")
    ap.add_argument("--worlds", default=None)
    ap.add_argument("--explore", default=None, help="one world, with pictures")
    ap.add_argument("--max-travels", type=int, default=150)
    ap.add_argument("--out", required=True)
    args = ap.parse_args(argv)
    try:
        on = switch(args.wide, args.follower)
        seeing.TURNS_WHERE_NONE = args.where_none == "on"
        worlds = expand_worlds(args.worlds) if args.worlds else []
    except ValueError as exc:
        print(f"input error: {exc}", file=sys.stderr)
        return 2
    if args.explore:
        return bridge_main(["explore", "--world", args.explore, "--out", args.out,
                            "--max-travels", str(args.max_travels)])
    if not worlds:
        print("input error: --worlds or --explore is needed", file=sys.stderr)
        return 2
    seeing.turn_star_config = _counted_where_none
    label = (",".join(sorted(on)) + ("+follower" if args.follower else "") or "none") \
        + ("" if seeing.TURNS_WHERE_NONE else " (where-none off)")
    os.makedirs(args.out, exist_ok=True)
    path = os.path.join(args.out, "ablate.csv")
    columns = ("wide",) + COLUMNS + ("wall_s", "where_none_asked")
    with open(path, "w", encoding="utf-8") as handle:
        handle.write(to_csv([], columns))

    def keep(row: dict) -> None:
        asked, ASKED[0] = ASKED[0], 0
        with open(path, "a", encoding="utf-8") as handle:
            handle.write(to_csv([{**row, "wide": label, "where_none_asked": asked}], columns).split("\n", 1)[1])
        print(f"{label:30s} {row['world']:26s} {row.get('places', '-')}/{row.get('true_places', '-')} "
              f"correct {row.get('correct', '-')} splits {row.get('splits', '-')} asked {asked} {row['wall_s']:.0f}s: "
              f"{str(row.get('status', ''))[:90]}", flush=True)

    tasks = expand(worlds, [0], [("default", 0.0)], [1], ["lpm"])
    run_tasks(tasks, run_task, scheduler=INLINE, progress=False, max_travels=args.max_travels, on_row=keep)
    print(f"wrote {path}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
