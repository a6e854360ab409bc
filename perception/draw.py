"""Pictures of LPMs: occupancy, medial-axis skeleton, gateways and the star's dstates (PNG)."""
from __future__ import annotations

import math

import matplotlib
import numpy as np

matplotlib.use("Agg")   # headless: pictures are written to files
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402

from perception.grid_rays import GridFrame  # noqa: E402
from perception.lpm import FREE, OCCUPIED, LocalPerceptualModel  # noqa: E402
from perception.skeleton import SkeletonGraph  # noqa: E402
from perception.star import Star  # noqa: E402


def draw_lpm(lpm: LocalPerceptualModel, graph: SkeletonGraph | None, star: Star | None, path,
             title: str = "", robot_xy=None) -> None:
    """Save a PNG of the LPM with its skeleton (blue), gateways (green: opens a path fragment,
    orange: does not) and each dstate of the star as an arrow labelled 'index:law'."""
    fig, ax = plt.subplots(figsize=(6, 6), dpi=100)
    ext = draw_occupancy(ax, lpm)
    frame = GridFrame(lpm.origin, lpm.resolution)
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
            _dstate_arrow(ax, base, d.heading_rad, f"{i}:{d.law}", "tab:red" if d.outward else "tab:purple")
    _legend(ax, star is not None, graph is not None)
    if robot_xy is not None:
        ax.plot(*robot_xy, "s", color="tab:cyan", ms=5)
    ax.set_xlim(ext[0], ext[1])
    ax.set_ylim(ext[2], ext[3])
    ax.set_title(title, fontsize=8)
    ax.tick_params(labelsize=6)
    fig.tight_layout()
    fig.savefig(path, metadata={"Software": None})
    plt.close(fig)


def draw_occupancy(ax, lpm: LocalPerceptualModel) -> tuple[float, float, float, float]:
    """Draw the LPM's occupancy grid on ``ax`` (free white, occupied black,
    unknown grey) in world metres; returns its extent (x0, x1, y0, y1)."""
    occ = lpm.occupancy()
    img = np.full(occ.shape, 0.7)
    img[occ == FREE] = 1.0
    img[occ == OCCUPIED] = 0.0
    res = lpm.resolution
    ext = (lpm.origin[0], lpm.origin[0] + lpm.n * res, lpm.origin[1], lpm.origin[1] + lpm.n * res)
    ax.imshow(img, origin="lower", extent=ext, cmap="gray", vmin=0, vmax=1, interpolation="nearest")
    return ext


def _dstate_arrow(ax, base, heading: float, label: str, colour: str, length: float = 0.9) -> None:
    """An arrow from ``base`` along ``heading`` with its label just beyond the
    tip, anchored on the side facing the arrow, so text and arrow never overlap."""
    c, s = math.cos(heading), math.sin(heading)
    tip = (base[0] + length * c, base[1] + length * s)
    ax.annotate("", xy=tip, xytext=base, arrowprops=dict(arrowstyle="->", color=colour, lw=1.5))
    ha = "left" if c > 0.3 else "right" if c < -0.3 else "center"
    va = "bottom" if s > 0.3 else "top" if s < -0.3 else "center"
    ax.text(tip[0] + 0.15 * c, tip[1] + 0.15 * s, label, color=colour, fontsize=7, ha=ha, va=va,
            bbox=dict(boxstyle="round,pad=0.15", fc="white", ec="none", alpha=0.8))


def _legend(ax, with_star: bool, with_skeleton: bool) -> None:
    """What the colours mean."""
    items = []
    if with_skeleton:
        items.append(Line2D([], [], color="tab:blue", lw=1, label="skeleton (medial axis)"))
    if with_star:
        items += [Line2D([], [], color="tab:green", lw=2, label="gateway opening a path fragment"),
                  Line2D([], [], color="tab:orange", lw=2, label="gateway opening none"),
                  Line2D([], [], color="tab:red", marker=">", lw=1.5, label="outward dstate i:law"),
                  Line2D([], [], color="tab:purple", marker=">", lw=1.5,
                         label="inward dstate i:law (fragment ends here)"),
                  Line2D([], [], color="tab:red", marker="*", lw=0, ms=9, label="place centre")]
    if items:
        ax.legend(handles=items, loc="lower right", fontsize=6, framealpha=0.85)
