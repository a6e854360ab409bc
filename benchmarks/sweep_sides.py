"""Noise sweeps side by side: in-sample and held-out robot seeds (issue 13).

    PYTHONPATH=. .venv/bin/python benchmarks/sweep_sides.py --out docs/results/sides.png \\
        "in-sample (0-4)=out/s7b/results.csv:0-4" "held-out (5-9)=out/s7c/results.csv:5-9"

Each argument is ``LABEL=CSV[:SEEDS]`` (a ``python -m bridge sweep`` table,
optionally only the robot seeds listed). Prints, per group, a markdown table
of true map / unique but wrong / ... said done / flagged (a run that said it
may have missed a revisit, and how many of those had the true map) per noise
setting, and the level at which the true-map rate first falls below 90 % per
knob with the silent-wrong count below it; ``--out`` draws the true-map and
silent-wrong rates of every group against each knob's level.
"""
from __future__ import annotations

import argparse
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from bridge.agents.revisit import STOP_MISSED_REVISIT  # noqa: E402
from bridge.sweep.table import breaking_levels, rates, read_csv  # noqa: E402
from bridge.sweep.tasks import parse_ints  # noqa: E402


def load_group(spec: str) -> tuple[str, list[dict]]:
    """``LABEL=CSV[:SEEDS]`` -> (label, rows of those seeds)."""
    label, _, rest = spec.partition("=")
    path, _, seeds = rest.partition(":")
    rows = read_csv(path)
    if seeds:
        keep = {str(s) for s in parse_ints(seeds, "seeds")}
        rows = [r for r in rows if r["seed"] in keep]
    if not rows:
        raise ValueError(f"{spec}: no rows")
    return label, rows


def flagged(rows: list[dict]) -> tuple[int, int]:
    """Runs that said they may have missed a revisit, and how many of them had the true map."""
    hit = [r for r in rows if r["status"].startswith(STOP_MISSED_REVISIT)]
    return len(hit), sum(r["correct"] == "1" for r in hit)


def group_table(label: str, rows: list[dict]) -> str:
    """The per-setting markdown table of one group."""
    out = [f"**{label}** ({len(rows)} runs, seeds {', '.join(sorted({r['seed'] for r in rows}, key=int))})", "",
           "| knob | level | runs | true map | unique but wrong | ... said done | said: missed revisit (true map) |",
           "|---|---|---|---|---|---|---|"]
    for g in rates(rows, ("knob", "level")):
        at = [r for r in rows if r["knob"] == g["knob"] and r["level"] == g["level"]]
        n, ok = flagged(at)
        out.append(f"| {g['knob']} | {g['level']} | {g['runs']} | {100 * g['correct']:.0f} % | "
                   f"{100 * g['unique_wrong']:.0f} % | {100 * g['silent_wrong']:.0f} % | {n} ({ok}) |")
    return "\n".join(out)


def levels_table(groups: list[tuple[str, list[dict]]]) -> str:
    """Per knob and group: where the true-map rate first falls below 90 %, and the silent-wrong runs below it."""
    knobs = sorted({r["knob"] for _, rows in groups for r in rows} - {"default"})
    out = ["| knob | " + " | ".join(label for label, _ in groups) + " |", "|---|" + "---|" * len(groups)]
    per = [breaking_levels(rows) for _, rows in groups]
    for knob in knobs:
        cells = []
        for b in per:
            k = b.get(knob)
            if k is None:
                cells.append("-")
                continue
            at = "never" if k["breaks_at"] is None else f"{k['breaks_at']:g}"
            cells.append(f"below 90 % at {at}; silent wrong below: {k['silent_wrong_below']} of {k['runs_below']}")
        out.append(f"| {knob} | " + " | ".join(cells) + " |")
    return "\n".join(out)


def plot(groups: list[tuple[str, list[dict]]], path: str) -> None:
    """True-map and silent-wrong rates against each knob's level, one line per group."""
    knobs = sorted({r["knob"] for _, rows in groups for r in rows} - {"default"})
    fig, axes = plt.subplots(2, len(knobs), figsize=(3.6 * len(knobs), 6.4), squeeze=False)
    for j, knob in enumerate(knobs):
        for label, rows in groups:
            base = rates([r for r in rows if r["knob"] == "default"], ("knob",))
            at = rates([r for r in rows if r["knob"] == knob], ("level",))
            xs = [0.0] + [float(g["level"]) for g in at]
            for i, key in enumerate(("correct", "silent_wrong")):
                ys = [100 * (base[0][key] if base else float("nan"))] + [100 * g[key] for g in at]
                axes[i][j].plot(xs, ys, marker="o", label=label)
        axes[0][j].axhline(90, color="grey", lw=0.8, ls="--")
        axes[0][j].set_title(knob)
        axes[1][j].set_xlabel("level (0: the default noise)")
        for i in range(2):
            axes[i][j].set_ylim(-5, 105)
    axes[0][0].set_ylabel("true map (%)")
    axes[1][0].set_ylabel("unique, wrong, said done (%)")
    axes[0][0].legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=90)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("groups", nargs="+", help="LABEL=CSV[:SEEDS]")
    ap.add_argument("--out", help="write the plot here (PNG)")
    args = ap.parse_args(argv)
    try:
        groups = [load_group(s) for s in args.groups]
    except (OSError, ValueError) as exc:
        print(f"input error: {exc}", file=sys.stderr)
        return 2
    for label, rows in groups:
        print(group_table(label, rows), end="\n\n")
    print(levels_table(groups))
    if args.out:
        plot(groups, args.out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
