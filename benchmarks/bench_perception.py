"""Speed of the perception front end (issue 4 targets: each under 50 ms).

    .venv/bin/python benchmarks/bench_perception.py

Prints the median time of (1) an LPM update from one 360-beam scan and (2) star extraction
(skeleton, gateways, fragments, star) from a 240 x 240 grid (12 m at 5 cm), on a synthetic
T junction rasterised from rectangles."""
from __future__ import annotations

import math
import statistics
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from perception.lpm import LocalPerceptualModel, Pose  # noqa: E402
from perception.star import extract_star  # noqa: E402
from tests.perception.synthetic import corridor_plus, corridor_t  # noqa: E402


def _median_ms(fn, repeat: int) -> float:
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        times.append((time.perf_counter() - t0) * 1000)
    return statistics.median(times)


def main() -> int:
    world = corridor_t()
    rng = np.random.default_rng(0)
    poses = [Pose(float(x), float(y), float(th)) for x, y, th in
             zip(rng.uniform(-0.5, 0.5, 20), rng.uniform(-0.5, 0.5, 20), rng.uniform(-math.pi, math.pi, 20))]
    scans = [world.scan(p, n_beams=360, max_range=10.0) for p in poses]
    lpm = LocalPerceptualModel((0.0, 0.0))
    k = iter(range(10 ** 9))

    def one_update():
        i = next(k) % len(scans)
        lpm.update(scans[i], poses[i])

    update_ms = _median_ms(one_update, 50)
    print(f"LPM update, one 360-beam scan, {lpm.n}x{lpm.n} grid: {update_ms:.1f} ms (median of 50)")
    for name, w in (("T junction", corridor_t()), ("+ crossing", corridor_plus())):
        grid = LocalPerceptualModel((0.0, 0.0))
        for p in poses:
            grid.update(w.scan(p), p)
        star_ms = _median_ms(lambda: extract_star(grid, arrival_heading=0.0), 20)
        star = extract_star(grid, arrival_heading=0.0)
        print(f"star extraction, {grid.n}x{grid.n} grid, {name}: {star_ms:.1f} ms (median of 20) -> "
              f"{' '.join(star.laws)}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
