"""Pictures: a world, its ground-truth places and stars, a trajectory and a scan.

``python -m sim.render WORLD OUT.png [--travel N]`` draws a world (a built-in
name, a JSON world file or a ROS map YAML); with ``--travel N`` the robot
first makes N travels from the start pose (turning to the first travelable
fragment clockwise from straight ahead at each stop) and the picture shows its
trajectory and last scan.
"""
from __future__ import annotations

import math
import sys
from typing import Sequence

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.collections import LineCollection  # noqa: E402

from .control import travel, turn_to  # noqa: E402
from .geometry import Pose  # noqa: E402
from .laws import TRAVEL_LAWS  # noqa: E402
from .lidar import Scan  # noqa: E402
from .robot import Robot  # noqa: E402
from .scanview import scan_law  # noqa: E402
from .world import World  # noqa: E402
from .worldfile import output_png_problem  # noqa: E402
from .worlds import load_or_report  # noqa: E402

LAW_COLOURS = {"midline": "tab:green", "leftwall": "tab:blue", "rightwall": "tab:purple",
               "deadend": "tab:red", "none": "tab:gray"}


def render(world: World, path: str, trajectory: Sequence[Pose] = (), scan: Scan | None = None,
           scan_pose: Pose | None = None, odometry: Sequence[Pose] = (), truth: bool = True,
           title: str | None = None, size: float = 8.0, dpi: int = 100) -> str:
    """Draw ``world`` (walls, and its ground truth unless ``truth`` is False),
    the true ``trajectory``, the ``odometry`` trajectory, and ``scan`` taken at
    ``scan_pose``, to a PNG file at ``path``. Returns ``path``."""
    xmin, ymin, xmax, ymax = world.bounds
    w, h = max(xmax - xmin, 1.0), max(ymax - ymin, 1.0)
    fig, ax = plt.subplots(figsize=(size, size * h / w + 0.5) if w >= h else (size * w / h + 0.5, size))
    ax.add_collection(LineCollection(world.walls.reshape(-1, 2, 2), colors="k", linewidths=1.0))
    if len(world.glass):   # glass: solid, invisible to the laser
        ax.add_collection(LineCollection(world.glass.reshape(-1, 2, 2), colors="tab:cyan", linewidths=2.0))
    if truth and world.truth is not None:
        for p in world.truth.places:
            ax.plot(p.x, p.y, "o", color="tab:orange", ms=6, zorder=3)
            ax.annotate(f"T{p.id}", (p.x, p.y), textcoords="offset points", xytext=(5, 5), fontsize=8)
            for d in p.star:
                L = 1.6
                ax.annotate("", xy=(p.x + L * math.cos(d.heading), p.y + L * math.sin(d.heading)),
                            xytext=(p.x, p.y),
                            arrowprops=dict(arrowstyle="->", color=LAW_COLOURS.get(d.law, "k"), lw=1.2))
        for a, da, b, db in world.truth.segments:
            pa, pb = world.truth.places[a], world.truth.places[b]
            ax.plot([pa.x, pb.x], [pa.y, pb.y], ":", color="tab:orange", lw=0.8, zorder=1)
    if len(trajectory):
        t = np.array([p[:2] for p in trajectory])
        ax.plot(t[:, 0], t[:, 1], "-", color="tab:blue", lw=1.2, label="true path")
    if len(odometry):
        o = np.array([p[:2] for p in odometry])
        ax.plot(o[:, 0], o[:, 1], "--", color="tab:cyan", lw=0.8, label="odometry")
    if scan is not None and scan_pose is not None:
        pts = scan.points()
        c, s = math.cos(scan_pose.theta), math.sin(scan_pose.theta)
        wx = scan_pose.x + c * pts[:, 0] - s * pts[:, 1]
        wy = scan_pose.y + s * pts[:, 0] + c * pts[:, 1]
        ax.plot(wx, wy, ".", color="tab:red", ms=2, label="scan")
        ax.plot(scan_pose.x, scan_pose.y, "s", color="tab:red", ms=6)
    if truth and world.truth is not None:
        _truth_legend_entries(ax)
    if len(trajectory) or scan is not None or (truth and world.truth is not None):
        ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=7, framealpha=0.85)
    pad = 1.0
    ax.set_xlim(xmin - pad, xmax + pad)
    ax.set_ylim(ymin - pad, ymax + pad)
    ax.set_aspect("equal")
    ax.set_title(title or world.name)
    fig.tight_layout()
    fig.savefig(path, dpi=dpi, bbox_inches="tight")     # the legend sits outside the axes
    plt.close(fig)
    return path


def _truth_legend_entries(ax) -> None:
    """Legend entries for the ground truth: true places (labelled T<id>, the
    world's own numbering, not the map's P<first visit>) and the arrow colour
    of each control law."""
    ax.plot([], [], "o", color="tab:orange", ms=6, label="true place T<id> (ground truth)")
    for law, colour in LAW_COLOURS.items():
        ax.plot([], [], "-", color=colour, lw=1.2, label=f"dstate: {law}")


def main(argv: list[str] | None = None) -> int:
    args = sys.argv[1:] if argv is None else argv
    usage = "usage: python -m sim.render WORLD OUT.png [--travel N]"
    if len(args) < 2:
        print(usage, file=sys.stderr)
        return 2
    try:
        travels = int(args[args.index("--travel") + 1]) if "--travel" in args else 0
    except (IndexError, ValueError):
        travels = -1
    if travels < 0:
        print(f"error: --travel takes a number of travels >= 0; {usage}", file=sys.stderr)
        return 2
    problem = output_png_problem(args[1])
    if problem:
        print(f"error: {problem}", file=sys.stderr)
        return 2
    world = load_or_report(args[0])
    if world is None:
        return 2
    if not travels:
        render(world, args[1])
        print(f"wrote {args[1]}")
        return 0
    robot = Robot(world, seed=0)
    axis = robot.odom.theta
    for _ in range(travels):
        # first travelable fragment clockwise from straight ahead along the axis
        for k in (0, -1, 1, 2):
            rel = float(axis + k * math.pi / 2 - robot.odom.theta)
            law = scan_law(robot.scan, rel)
            if law in TRAVEL_LAWS:
                break
        else:
            break
        turn_to(robot, axis + k * math.pi / 2)
        res = travel(robot, law, axis=axis + k * math.pi / 2)
        axis = res.axis
    render(world, args[1], robot.trajectory, robot.scan, robot.pose, robot.odom_trajectory)
    print(f"wrote {args[1]} after {travels} travels, {robot.time:.0f} s simulated")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
