"""Simulator speed: how much faster than real time the robot runs.

Prints the real-time factor (simulated seconds per wall-clock second) of

1. the range finder alone: 360-beam scans at 10 Hz, numpy casting
   (``sim.geometry.cast_fan``) against pymunk's own segment queries;
2. the robot stepping (physics + odometry + a 360-beam scan every 0.1 s);
3. a whole tour of ``aces`` under the control laws on the robot's own
   sensing (control law, stop test and all), with the places reached;
4. with ``--walks``: random walks (15 travels, three seeds) in many worlds,
   counting travels that did not end at the neighbouring true place.

Factors are simulated time over CPU time of this process (``time.process_time``),
so that other work on a shared machine does not count; the wall-clock factor
is printed beside it.

Run: ``.venv/bin/python benchmarks/bench_sim.py [--quick] [--walks]``.
"""
from __future__ import annotations

import math
import os
import random
import sys
import time
from contextlib import contextmanager

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))

import numpy as np  # noqa: E402
import pymunk  # noqa: E402

from sim.control import travel, turn_to  # noqa: E402
from sim.geometry import Pose  # noqa: E402
from sim.laws import TRAVEL_LAWS  # noqa: E402
from sim.lidar import Lidar  # noqa: E402
from sim.robot import Robot  # noqa: E402
from sim.scanview import scan_law  # noqa: E402
from sim.worlds import load  # noqa: E402
from tests.sim.tours import ACES_TOUR, ACES_TOUR_PLACES  # noqa: E402


class Clock:
    """CPU and wall time of a block."""

    def __init__(self):
        self.cpu = self.wall = 0.0

    @contextmanager
    def run(self):
        c, w = time.process_time(), time.perf_counter()
        yield self
        self.cpu += time.process_time() - c
        self.wall += time.perf_counter() - w

    def factor(self, simulated: float) -> str:
        return f"{simulated / max(self.cpu, 1e-9):6.0f}x real time (wall clock {simulated / max(self.wall, 1e-9):.0f}x)"


def bench_scans(world, seconds: float) -> tuple[float, float]:
    lidar = Lidar()
    rng = np.random.default_rng(0)
    poses = []
    truth = world.truth
    for _ in range(64):
        p = truth.places[int(rng.integers(len(truth.places)))]
        poses.append((p.x + rng.uniform(-0.5, 0.5), p.y + rng.uniform(-0.5, 0.5), rng.uniform(-math.pi, math.pi)))
    n = int(seconds * 10)
    numpy_clock = Clock()
    with numpy_clock.run():
        for i in range(n):
            lidar.scan(world, Pose(*poses[i % len(poses)]))
    # pymunk's segment queries, one per beam
    space = world.make_space()
    flt = pymunk.ShapeFilter()
    m = max(n // 10, 5)
    pymunk_clock = Clock()
    with pymunk_clock.run():
        for i in range(m):
            x, y, th = poses[i % len(poses)]
            for a in lidar.angles:
                space.segment_query_first((x, y), (x + 10 * math.cos(th + a), y + 10 * math.sin(th + a)), 0.0, flt)
    return numpy_clock.factor(seconds), pymunk_clock.factor(m / 10)


def bench_steps(world, seconds: float) -> str:
    robot = Robot(world, seed=0)
    n = int(seconds / robot.dt)
    clock = Clock()
    with clock.run():
        for i in range(n):
            robot.step(0.5, 0.3 * math.sin(i / 20))
    return clock.factor(seconds)


def bench_tour(world, tour=ACES_TOUR) -> tuple[str, list[int], float]:
    robot = Robot(world, seed=0)
    axis = robot.odom.theta
    places = [_nearest(world, robot.pose)[1]]
    worst = 0.0
    clock = Clock()
    for k in tour:
        with clock.run():
            target = axis + k * math.pi / 2
            turn_to(robot, target)
            res = travel(robot, "midline", axis=target)
            axis = res.axis
        d, pid = _nearest(world, robot.pose)
        worst = max(worst, d)
        places.append(pid)
    return clock.factor(robot.time), places, worst


WALK_WORLDS = ("random-office:3:1", "random-office:4:2", "random-office:4:3", "random-office:5:4",
               "random-office:5:5", "random-office:4:6", "random-office:4:7", "aliased-office",
               "around-the-block", "aces")


def bench_walks(names=WALK_WORLDS, seeds=3, travels=15) -> tuple[int, list[str]]:
    """Random walks: at each stop a random travelable direction (by the scan);
    a travel fails unless it stops within 1 m of a true place joined to the
    last one by a true segment. A walk ends at its first failure."""
    count, failures = 0, []
    for name in names:
        world = load(name)
        adjacent = {(a, b) for a, _, b, _ in world.truth.segments}
        adjacent |= {(b, a) for a, b in adjacent}
        for seed in range(seeds):
            rng = random.Random(seed)
            robot = Robot(world, seed=seed)
            axis = robot.odom.theta
            prev = _nearest(world, robot.pose)[1]
            for i in range(travels):
                options = [(k, scan_law(robot.scan, axis + k * math.pi / 2 - robot.odom.theta))
                           for k in (0, -1, 1, 2)]
                options = [o for o in options if o[1] in TRAVEL_LAWS]
                k, law = rng.choice(options)
                turn_to(robot, axis + k * math.pi / 2)
                res = travel(robot, law, axis=axis + k * math.pi / 2)
                axis = res.axis
                d, pid = _nearest(world, robot.pose)
                count += 1
                if not (res.reason == "stop" and d < 1.0 and (prev, pid) in adjacent):
                    failures.append(f"{name} seed {seed} travel {i}: {prev} -> {pid} ({res.reason}, {d:.2f} m)")
                    break
                prev = pid
    return count, failures


def _nearest(world, pose):
    return min((math.hypot(p.x - pose.x, p.y - pose.y), p.id) for p in world.truth.places)


def main(argv: list[str] | None = None) -> int:
    args = sys.argv[1:] if argv is None else argv
    quick = "--quick" in args
    world = load("aces")
    numpy_f, pymunk_f = bench_scans(world, 20.0 if quick else 100.0)
    print(f"scans only (360 beams, 10 Hz, aces), numpy:  {numpy_f}")
    print(f"  the same with pymunk segment queries:       {pymunk_f}")
    print(f"robot steps (physics + odometry + scan):     {bench_steps(world, 30.0 if quick else 300.0)}")
    factor, places, worst = bench_tour(world, ACES_TOUR[:4] if quick else ACES_TOUR)
    expected = ACES_TOUR_PLACES[:len(places)]
    print(f"aces tour under control laws ({len(places) - 1} travels): {factor};\n  "
          f"places {'-'.join(map(str, places))} ({'as planned' if tuple(places) == expected else 'NOT as planned'}), "
          f"farthest stop {worst:.2f} m from its true place")
    if "--walks" in args:
        count, failures = bench_walks()
        print(f"random walks: {count} travels in {len(WALK_WORLDS)} worlds, {len(failures)} failed")
        for f in failures:
            print("  " + f)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
