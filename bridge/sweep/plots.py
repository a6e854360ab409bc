"""Pictures of a sweep: for each noise knob, against its level, the fraction
of explorations giving the true map, unique-but-wrong maps, runs with a trace
split, and the mean simulated exploration time; one line per (mode, robots)."""
from __future__ import annotations

from dataclasses import fields

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402  (the backend first)

from bridge.sweep.table import rates  # noqa: E402
from sim.noise import SimNoise  # noqa: E402

PANELS = (("correct", "true map (fraction)"), ("unique_wrong", "unique but wrong (fraction)"),
          ("split", "runs with a trace split (fraction)"), ("sim_time_s", "simulated time (s)"))


def knob_series(rows: list[dict], knob: str) -> dict[tuple[str, str], list[dict]]:
    """(mode, robots) -> the rates at each level of ``knob``, the default level
    (the knob's default value) included, in increasing level."""
    base = [r for r in rows if r["knob"] == "default"]
    mine = [r for r in rows if r["knob"] == knob]
    default_value = _default_of(knob)
    merged = [{**r, "level": str(default_value)} for r in base] + mine
    out: dict[tuple[str, str], list[dict]] = {}
    for s in rates(merged, ("mode", "robots", "level")):
        out.setdefault((s["mode"], s["robots"]), []).append(s)
    for series in out.values():
        series.sort(key=lambda s: float(s["level"]))
    return out


def _default_of(knob: str) -> float:
    return float(next(f.default for f in fields(SimNoise) if f.name == knob))


def draw_noise(rows: list[dict], path: str, title: str = "") -> str | None:
    """One PNG: a row of four panels per noise knob; None when the sweep varied no knob."""
    knobs = sorted({r["knob"] for r in rows} - {"default"})
    if not knobs:
        return None
    fig, axes = plt.subplots(len(knobs), len(PANELS), figsize=(4 * len(PANELS), 3.2 * len(knobs)),
                             squeeze=False, dpi=90)
    for i, knob in enumerate(knobs):
        for (mode, robots), series in sorted(knob_series(rows, knob).items()):
            xs = [float(s["level"]) for s in series]
            for j, (key, label) in enumerate(PANELS):
                ax = axes[i][j]
                line, = ax.plot(xs, [s[key] for s in series], "o-", label=f"{mode}, {robots} robot(s)")
                if key == "unique_wrong":   # the part of them that ended claiming to be done
                    ax.plot(xs, [s["silent_wrong"] for s in series], "x--", color=line.get_color(),
                            label="... and said it was done")
                ax.set_xlabel(knob)
                ax.set_ylabel(label)
                if key != "sim_time_s":
                    ax.set_ylim(-0.05, 1.05)
                if key == "correct":
                    ax.axhline(0.9, color="grey", lw=0.8, ls="--")
    axes[0][0].legend(fontsize=7)
    axes[0][1].legend(fontsize=7)
    n = len(rows)
    fig.suptitle(title or f"sweep: {n} explorations")
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)
    return path
