"""The sweep's one results table (CSV) and its summaries.

One row per exploration, in task order, with the columns of :data:`COLUMNS`.
Everything in it is a function of the task (world, seed, noise, robots,
mode): simulated time, not wall-clock time, so the same sweep writes the same
table byte for byte; wall-clock seconds go to ``timings.csv`` beside it.

``correct`` is SPEC section 6's ``truth.correct`` (the visits grouped as the
true places, and the true counts); ``unique_wrong`` a unique preferred map
that is not the true one; ``silent_wrong`` such a map from a run that ended
saying it was done (it did not say it stopped early, could not reach a
dstate, or failed).
"""
from __future__ import annotations

import csv
import io
from collections import defaultdict
from typing import Iterable

COLUMNS = ("task", "world", "seed", "robots", "mode", "knob", "level",
           "places", "paths", "segments", "true_places", "true_paths", "true_segments",
           "correct", "sizes_true", "unique", "unique_wrong", "silent_wrong", "splits",
           "unreachable", "done", "visits", "travels", "sim_time_s", "status")
#: ``most_conflicts``: the most conflicts one solve of the run took (one robot;
#: bridge.agents.solvelimit bounds it): deterministic, but not a score.
TIMING_COLUMNS = ("task", "world", "seed", "robots", "mode", "knob", "level", "wall_s", "most_conflicts")


def _cell(value) -> str:
    if isinstance(value, bool):
        return "1" if value else "0"
    if isinstance(value, float):
        return f"{value:.6g}"
    return "" if value is None else str(value)


def to_csv(rows: Iterable[dict], columns: tuple[str, ...] = COLUMNS) -> str:
    """The rows as CSV text (fixed columns, fixed number format)."""
    buf = io.StringIO()
    writer = csv.writer(buf, lineterminator="\n")
    writer.writerow(columns)
    for row in rows:
        writer.writerow([_cell(row.get(c)) for c in columns])
    return buf.getvalue()


def read_csv(path: str) -> list[dict]:
    """A results table back as rows of strings (ValueError names a bad file)."""
    with open(path, newline="", encoding="utf-8") as handle:
        rows = list(csv.DictReader(handle))
    if rows and set(COLUMNS) - set(rows[0]):
        raise ValueError(f"{path}: not a sweep table (missing {sorted(set(COLUMNS) - set(rows[0]))})")
    return rows


def _flag(row: dict, key: str) -> bool:
    """A 0/1 column; missing (a failed exploration's row) counts as 0."""
    return str(row.get(key, "")) in ("1", "True", "true")


def rates(rows: Iterable[dict], by: tuple[str, ...]) -> list[dict]:
    """Per group of ``by`` columns: runs, fraction correct, unique-but-wrong,
    silent-wrong, with trace splits, unreachable stops, and mean simulated time."""
    groups: dict[tuple, list[dict]] = defaultdict(list)
    for row in rows:
        groups[tuple(str(row[k]) for k in by)].append(row)
    out = []
    for key in sorted(groups, key=lambda k: tuple(_sortable(v) for v in k)):
        g = groups[key]
        n = len(g)
        times = [float(r["sim_time_s"]) for r in g if str(r.get("sim_time_s", "")) not in ("", "None")]
        out.append({**dict(zip(by, key)), "runs": n,
                    "correct": sum(_flag(r, "correct") for r in g) / n,
                    "unique_wrong": sum(_flag(r, "unique_wrong") for r in g) / n,
                    "silent_wrong": sum(_flag(r, "silent_wrong") for r in g) / n,
                    "split": sum(int(r.get("splits") or 0) > 0 for r in g) / n,
                    "unreachable": sum(_flag(r, "unreachable") for r in g) / n,
                    "sim_time_s": sum(times) / len(times) if times else float("nan")})
    return out


def _sortable(value: str):
    try:
        return (0, float(value), "")
    except ValueError:
        return (1, 0.0, value)


def breaking_levels(rows: list[dict], threshold: float = 0.9) -> dict[str, dict]:
    """Per noise knob: the lowest level whose true-map rate is below
    ``threshold`` (None: none is), and the unique-but-wrong rate below it."""
    base = [r for r in rows if r["knob"] == "default"]
    out: dict[str, dict] = {}
    for knob in sorted({r["knob"] for r in rows} - {"default"}):
        levels = sorted({float(r["level"]) for r in rows if r["knob"] == knob})
        below: list[dict] = list(base)
        broken = None
        for level in levels:
            at = [r for r in rows if r["knob"] == knob and float(r["level"]) == level]
            if sum(_flag(r, "correct") for r in at) / len(at) < threshold:
                broken = level
                break
            below += at
        wrong = sum(_flag(r, "silent_wrong") for r in below)
        out[knob] = {"breaks_at": broken, "runs_below": len(below), "silent_wrong_below": wrong}
    return out


def markdown(summary: list[dict], columns: tuple[str, ...]) -> str:
    """A markdown table of :func:`rates` rows (fractions as percent)."""
    percent = {"correct", "unique_wrong", "silent_wrong", "split", "unreachable"}
    lines = ["| " + " | ".join(columns) + " |", "|" + "---|" * len(columns)]
    for row in summary:
        cells = []
        for c in columns:
            v = row[c]
            cells.append(f"{100 * v:.0f} %" if c in percent else
                         f"{v:.0f}" if c == "sim_time_s" else str(v))
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines)
