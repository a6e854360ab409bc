"""trajectories.png: every robot's true path through the world (a picture of
the run, drawn from the simulator's truth)."""
from __future__ import annotations

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.collections import LineCollection  # noqa: E402

from bridge.agents.team.members import TeamRun  # noqa: E402


def draw_trajectories(world, run: TeamRun, path: str, title: str = "") -> str:
    """PNG of the world's walls and every robot's true trajectory (one colour
    each), start places as circles, kidnaps as dashed jumps with a cross."""
    xmin, ymin, xmax, ymax = world.bounds
    w, h = max(xmax - xmin, 1.0), max(ymax - ymin, 1.0)
    fig, ax = plt.subplots(figsize=(8, 8 * h / w + 0.5) if w >= h else (8 * w / h + 0.5, 8), dpi=100)
    ax.add_collection(LineCollection(world.walls.reshape(-1, 2, 2), colors="k", linewidths=0.8))
    colours = plt.get_cmap("tab10")
    for m in run.members:
        c = colours(m.index % 10)
        traj = m.agent.robot.trajectory
        cuts = sorted(set(m.agent.robot.kidnaps))
        pieces, last = [], 0
        for k in cuts:
            pieces.append(traj[last:k])
            ax.plot([traj[k - 1].x, traj[k].x], [traj[k - 1].y, traj[k].y], "--", color=c, lw=0.8)
            ax.plot(traj[k].x, traj[k].y, "x", color=c, ms=10, mew=2)
            last = k
        pieces.append(traj[last:])
        for i, piece in enumerate(pieces):
            if len(piece):
                xy = np.array([(p.x, p.y) for p in piece])
                ax.plot(xy[:, 0], xy[:, 1], "-", color=c, lw=1.3, alpha=0.8,
                        label=f"robot {m.index} ({m.travels} travels)" if i == 0 else None)
        ax.plot(traj[0].x, traj[0].y, "o", color=c, ms=9, mec="k")
    if world.truth is not None:
        for p in world.truth.places:
            ax.annotate(str(p.id), (p.x, p.y), textcoords="offset points", xytext=(4, 4), fontsize=7,
                        color="tab:gray")
    ax.legend(loc="upper right", fontsize=8)
    ax.set_xlim(xmin - 1, xmax + 1)
    ax.set_ylim(ymin - 1, ymax + 1)
    ax.set_aspect("equal")
    ax.set_title(title or f"{world.name}: true trajectories of {len(run.members)} robots")
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)
    return path
