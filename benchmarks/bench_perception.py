"""Speed of the perception front end (issue 4 targets: each under 50 ms).

    .venv/bin/python benchmarks/bench_perception.py

    .venv/bin/python benchmarks/bench_perception.py --pictures out/perception/synthetic
    .venv/bin/python benchmarks/bench_perception.py --sim    # stars vs the simulator's ground truth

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

from perception.angles import angle_diff  # noqa: E402
from perception.detector import star_from_scans  # noqa: E402
from perception.draw import draw_lpm  # noqa: E402
from perception.grid_rays import GridFrame  # noqa: E402
from perception.lpm import LocalPerceptualModel, Pose, make_scan  # noqa: E402
from perception.places import find_place_cores  # noqa: E402
from perception.skeleton import build_skeleton_graph  # noqa: E402
from perception.star import extract_star, star_at  # noqa: E402
from sim import worlds  # noqa: E402
from sim.lidar import Lidar  # noqa: E402
from sim.robot import Pose as SimPose  # noqa: E402
from tests.perception import synthetic as syn  # noqa: E402
from tests.perception.synthetic import corridor_plus, corridor_t  # noqa: E402


def _median_ms(fn, repeat: int) -> float:
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        times.append((time.perf_counter() - t0) * 1000)
    return statistics.median(times)


def draw_synthetic(out_dir: Path) -> None:
    """One PNG per synthetic world: LPM, skeleton, gateways and star labels."""
    out_dir.mkdir(parents=True, exist_ok=True)
    for name in ("corridor_t", "corridor_plus", "corridor_l", "corridor_dead_end", "corridor_with_door",
                 "corridor_with_alcove", "corridor_straight"):
        world = getattr(syn, name)()
        lpm = syn.lpm_at(world, [(0.0, 0.0, 0.0), (0.5, 0.0, 0.0), (-0.3, 0.2, 1.0)])
        graph = build_skeleton_graph(lpm.occupancy(), lpm.resolution)
        frame = GridFrame(lpm.origin, lpm.resolution)
        cores = find_place_cores(graph, frame)
        star = None
        if cores:
            core = min(cores, key=lambda c: math.dist(c.xy, (0.0, 0.0)))
            star = star_at(graph, frame, core.node, 0.0)
        laws = " ".join(star.laws) if star is not None and star.is_place() else "no place"
        draw_lpm(lpm, graph, star, out_dir / f"{name}.png", title=f"{name}: {laws}", robot_xy=(0.0, 0.0))
    print(f"pictures in {out_dir}")


def check_sim_worlds() -> tuple[int, int]:
    """Star at every true place of every built-in simulator world (four 360-degree scans near the
    place's centre) against the world's ground truth: same laws in the same clockwise order from
    the first true dstate, headings within 20 degrees. Imports sim/ (perception itself never does)."""
    lidar = Lidar()
    good = total = 0
    for name in worlds.names():
        if ":" in name:
            continue  # parametrised generators, not built-in worlds
        world = worlds.load(name)
        if world.truth is None:
            continue
        for place in world.truth.places:
            pairs = []
            for dx, dy, th in ((0.0, 0.0, 0.0), (0.3, 0.0, 1.5), (-0.3, 0.2, 3.0), (0.0, -0.3, 4.5)):
                s = lidar.scan(world, SimPose(place.x + dx, place.y + dy, th))
                pairs.append((make_scan(s.ranges, s.angles, s.max_range), Pose(place.x + dx, place.y + dy, th)))
            star = star_from_scans(pairs, (place.x, place.y), place.star[0].heading)
            truth_laws = tuple(d.law for d in place.star)
            ok = (star is not None and star.laws == truth_laws
                  and all(angle_diff(a.heading_rad, b.heading) < math.radians(20)
                          for a, b in zip(star.dstates, place.star)))
            total += 1
            good += ok
            if not ok:
                got = star.laws if star is not None else None
                print(f"  {name} place {place.id} at ({place.x:.1f}, {place.y:.1f}): truth {truth_laws}, got {got}")
    print(f"sim worlds: {good} of {total} true places get the true star")
    return good, total


def main() -> int:
    if "--sim" in sys.argv:
        check_sim_worlds()
    if "--pictures" in sys.argv:
        draw_synthetic(Path(sys.argv[sys.argv.index("--pictures") + 1]))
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
