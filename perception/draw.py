"""Pictures of LPMs: occupancy, medial-axis skeleton, gateways and the star's dstates (PNG)."""
from __future__ import annotations

import math

import matplotlib
import numpy as np

matplotlib.use("Agg")   # headless: pictures are written to files
import matplotlib.pyplot as plt  # noqa: E402

from perception.gateways import GridFrame  # noqa: E402
from perception.lpm import FREE, OCCUPIED, LocalPerceptualModel  # noqa: E402
from perception.skeleton import SkeletonGraph  # noqa: E402
from perception.star import Star  # noqa: E402


def draw_lpm(lpm: LocalPerceptualModel, graph: SkeletonGraph | None, star: Star | None, path,
             title: str = "", robot_xy=None) -> None:
    """Save a PNG of the LPM with its skeleton (blue), gateways (green: opens a path fragment,
    orange: does not) and each dstate of the star as an arrow labelled 'index:law'."""
    occ = lpm.occupancy()
    img = np.full(occ.shape, 0.7)
    img[occ == FREE] = 1.0
    img[occ == OCCUPIED] = 0.0
    res = lpm.resolution
    ext = (lpm.origin[0], lpm.origin[0] + lpm.n * res, lpm.origin[1], lpm.origin[1] + lpm.n * res)
    fig, ax = plt.subplots(figsize=(6, 6), dpi=100)
    ax.imshow(img, origin="lower", extent=ext, cmap="gray", vmin=0, vmax=1, interpolation="nearest")
    frame = GridFrame(lpm.origin, res)
    if graph is not None:
        for e in graph.edges.values():
            pts = np.array([frame.to_world(p) for p in e.path])
            ax.plot(pts[:, 0], pts[:, 1], "-", color="tab:blue", lw=1)
        for node in graph.nodes.values():
            x, y = frame.to_world(node)
            ax.plot(x, y, ".", color="tab:blue", ms=4)
    if star is not None:
        for g in star.gateways:
            (ax0, ay0), (bx0, by0) = g.ends
            ax.plot([ax0, bx0], [ay0, by0], "-", color="tab:green" if g.opens_fragment else "tab:orange", lw=2)
            ax.plot(*g.point, "o", color="tab:green" if g.opens_fragment else "tab:orange", ms=4, mfc="none")
        cx, cy = star.center
        ax.plot(cx, cy, "*", color="tab:red", ms=10)
        for i, d in enumerate(star.dstates):
            base = d.gateway.point if d.outward else star.center
            length = 0.9
            dx, dy = length * math.cos(d.heading_rad), length * math.sin(d.heading_rad)
            colour = "tab:red" if d.outward else "tab:purple"
            ax.annotate("", xy=(base[0] + dx, base[1] + dy), xytext=base,
                        arrowprops=dict(arrowstyle="->", color=colour, lw=1.5))
            ax.text(base[0] + 1.25 * dx, base[1] + 1.25 * dy, f"{i}:{d.law}", color=colour, fontsize=7,
                    ha="center", va="center")
    if robot_xy is not None:
        ax.plot(*robot_xy, "s", color="tab:cyan", ms=5)
    ax.set_xlim(ext[0], ext[1])
    ax.set_ylim(ext[2], ext[3])
    ax.set_title(title, fontsize=8)
    ax.tick_params(labelsize=6)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)
