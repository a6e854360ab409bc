"""What a sweep runs: tasks (world x seed x noise level x robots x mode) and
how the command line's lists expand into them.

A noise level varies one knob of :class:`sim.noise.SimNoise` at a time, the
others at their defaults (one factor at a time: each plot shows one knob);
the default level is always run once per (world, seed, robots, mode).
World lists take ranges in their numeric fields:
``random-office:3-4:1001-1002`` is four worlds.
"""
from __future__ import annotations

import dataclasses
import re
from typing import NamedTuple

from sim.noise import SimNoise

#: Modes a task explores in: local topology (LPM) or the classic views.
MODES = ("lpm", "views")


class Task(NamedTuple):
    """One exploration of a sweep; ``index`` orders the results table."""

    index: int
    world: str
    seed: int
    robots: int
    mode: str
    knob: str          # "default" or the SimNoise field varied
    level: float       # that field's value (the default knob: 0.0)

    @property
    def noise(self) -> SimNoise:
        return SimNoise() if self.knob == "default" else SimNoise(**{self.knob: self.level})


def parse_levels(specs: list[str]) -> list[tuple[str, float]]:
    """``["range_noise=0.02,0.05", "drop_scans=0.1"]`` -> the (knob, level)
    pairs, the default first; ValueError names a bad spec."""
    names = {f.name for f in dataclasses.fields(SimNoise)}
    levels: list[tuple[str, float]] = [("default", 0.0)]
    for spec in specs:
        key, sep, values = spec.partition("=")
        key = key.strip().replace("-", "_")
        if not sep or key not in names:
            raise ValueError(f"--noise {spec!r}: want KNOB=V1,V2,... with KNOB one of {', '.join(sorted(names))}")
        for text in values.split(","):
            try:
                value = float(text)
            except ValueError:
                raise ValueError(f"--noise {spec!r}: {text!r} is not a number") from None
            SimNoise(**{key: value})            # range check: ValueError names the knob
            if (key, value) not in levels:
                levels.append((key, value))
    return levels


def _range(text: str) -> list[str]:
    """``3-6`` -> ['3', '4', '5', '6']; anything else as it is."""
    m = re.fullmatch(r"(\d+)-(\d+)", text)
    if not m:
        return [text]
    lo, hi = int(m.group(1)), int(m.group(2))
    if hi < lo:
        raise ValueError(f"range {text!r} runs backwards")
    return [str(k) for k in range(lo, hi + 1)]


def expand_worlds(spec: str) -> list[str]:
    """Comma-separated world names, numeric fields ``a-b`` ranges."""
    out: list[str] = []
    for name in (s.strip() for s in spec.split(",")):
        if not name:
            continue
        fields = name.split(":")
        combos = [[fields[0]]]
        for f in fields[1:]:
            combos = [c + [v] for c in combos for v in _range(f)]
        out += [":".join(c) for c in combos]
    return out


def parse_ints(spec: str, what: str) -> list[int]:
    """``0,2,5-7`` -> [0, 2, 5, 6, 7]; ValueError names ``what``."""
    try:
        return [int(v) for part in spec.split(",") if part.strip() for v in _range(part.strip())]
    except ValueError:
        raise ValueError(f"{what} {spec!r}: want integers such as 0,1,4-6") from None


def expand(worlds: list[str], seeds: list[int], levels: list[tuple[str, float]],
           robots: list[int], modes: list[str]) -> list[Task]:
    """Every combination, in a fixed order (the table's row order). The
    classic views mode runs one robot only: its combinations with more are
    left out."""
    for mode in modes:
        if mode not in MODES:
            raise ValueError(f"--modes: {mode!r} is not one of {', '.join(MODES)}")
    tasks: list[Task] = []
    for world in worlds:
        for seed in seeds:
            for knob, level in levels:
                for n in robots:
                    for mode in modes:
                        if mode == "views" and n != 1:
                            continue
                        tasks.append(Task(len(tasks), world, seed, n, mode, knob, level))
    return tasks
