"""Whole-run occupancy map of a recorded log, for orientation pictures.

Builds one large log-odds grid (the LPM machinery with a grid that covers the
whole trajectory) from every scan of a run; used to draw the building, the
trajectory and detected places together.
"""
from __future__ import annotations

import matplotlib
import numpy as np

matplotlib.use("Agg")   # headless: pictures are written to files
import matplotlib.pyplot as plt  # noqa: E402

from perception.lpm import LocalPerceptualModel, LpmConfig  # noqa: E402


def build_run_map(records, resolution_m: float = 0.1, margin_m: float = 8.0,
                  max_free_m: float = 10.0) -> LocalPerceptualModel:
    """One square occupancy grid that covers every laser pose of `records` plus a margin."""
    poses = np.array([r.pose[:2] for r in records])
    lo = poses.min(axis=0) - margin_m
    hi = poses.max(axis=0) + margin_m
    size = float(max(hi - lo))
    cfg = LpmConfig(size_m=size, resolution_m=resolution_m, no_return_free_m=max_free_m)
    grid = LocalPerceptualModel(tuple((lo + hi) / 2), cfg)
    for r in records:
        ranges = np.minimum(r.scan.ranges, np.where(r.scan.ranges > max_free_m, np.inf, r.scan.ranges))
        grid.update(r.scan._replace(ranges=ranges), r.pose)
    return grid


def draw_run_map(grid: LocalPerceptualModel, records, path, places=(), truth=(), title: str = "",
                 tick_m: float = 2.0, view=None) -> None:
    """PNG of the run map with trajectory, optional detected places (dots) and truth points (x)."""
    occ = grid.occupancy()
    img = np.full(occ.shape, 0.75)
    img[occ == 1] = 1.0
    img[occ == 2] = 0.0
    res = grid.resolution
    ext = (grid.origin[0], grid.origin[0] + grid.n * res, grid.origin[1], grid.origin[1] + grid.n * res)
    poses = np.array([r.pose[:2] for r in records])
    fig, ax = plt.subplots(figsize=(12, 12 * (ext[3] - ext[2]) / (ext[1] - ext[0]) + 0.5), dpi=110)
    ax.imshow(img, origin="lower", extent=ext, cmap="gray", vmin=0, vmax=1, interpolation="nearest")
    ax.plot(poses[:, 0], poses[:, 1], "-", color="tab:blue", lw=0.6, alpha=0.6)
    for i, (x, y) in enumerate(truth):
        ax.plot(x, y, "x", color="tab:green", ms=10, mew=2)
        ax.annotate(str(i), (x, y), color="tab:green", fontsize=8, xytext=(4, 4), textcoords="offset points")
    for x, y in places:
        ax.plot(x, y, "o", color="tab:red", ms=6, mfc="none", mew=1.5)
    if view is not None:
        ext = view
        ax.set_xlim(view[0], view[1])
        ax.set_ylim(view[2], view[3])
    ax.set_xticks(np.arange(np.ceil(ext[0] / tick_m) * tick_m, ext[1], tick_m))
    ax.set_yticks(np.arange(np.ceil(ext[2] / tick_m) * tick_m, ext[3], tick_m))
    ax.tick_params(labelsize=6)
    ax.grid(True, lw=0.3, alpha=0.5)
    ax.set_title(title)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)
