"""Whole-run occupancy map of a recorded log, for orientation pictures.

Builds one large log-odds grid (the LPM machinery with a grid that covers the
whole trajectory) from every scan of a run; used to draw the building, the
trajectory and detected places together.
"""
from __future__ import annotations

from typing import NamedTuple

import matplotlib
import numpy as np

matplotlib.use("Agg")   # headless: pictures are written to files
import matplotlib.pyplot as plt  # noqa: E402

from perception.lpm import LocalPerceptualModel, LpmConfig  # noqa: E402

#: Largest side (cells) of the run map: a log whose poses span more than
#: MAX_SIDE_CELLS * resolution gets coarser cells, so that no pose far away
#: (a corrupt line, a log in a global frame) makes the picture allocate more
#: than MAX_SIDE_CELLS**2 cells (2000**2 float32: 16 MB).
MAX_SIDE_CELLS = 2000


def build_run_map(records, resolution_m: float = 0.1, margin_m: float = 8.0,
                  max_free_m: float = 10.0) -> LocalPerceptualModel:
    """One square occupancy grid that covers every laser pose of `records` plus a
    margin, with cells of `resolution_m` or coarser (at most MAX_SIDE_CELLS a side)."""
    poses = np.array([r.pose[:2] for r in records])
    lo = poses.min(axis=0) - margin_m
    hi = poses.max(axis=0) + margin_m
    size = float(max(hi - lo))
    resolution_m = max(resolution_m, size / MAX_SIDE_CELLS)
    cfg = LpmConfig(size_m=size, resolution_m=resolution_m, no_return_free_m=max_free_m)
    grid = LocalPerceptualModel(tuple((lo + hi) / 2), cfg)
    for r in records:
        ranges = np.minimum(r.scan.ranges, np.where(r.scan.ranges > max_free_m, np.inf, r.scan.ranges))
        grid.update(r.scan._replace(ranges=ranges), r.pose)
    return grid


#: Most grid ticks along one axis of the picture.
MAX_TICKS = 60


def tick_spacing(span_m: float, tick_m: float) -> float:
    """``tick_m``, times 5 as often as needed for at most MAX_TICKS ticks over ``span_m``."""
    while span_m / tick_m > MAX_TICKS:
        tick_m *= 5.0
    return tick_m


def _grey_image(grid: LocalPerceptualModel, unknown: float, occupied: float):
    """The grid as grey levels (free cells white) and its extent in metres, for imshow."""
    occ = grid.occupancy()
    img = np.full(occ.shape, unknown)
    img[occ == 1] = 1.0
    img[occ == 2] = occupied
    res = grid.resolution
    return img, (grid.origin[0], grid.origin[0] + grid.n * res, grid.origin[1], grid.origin[1] + grid.n * res)


def draw_run_map(grid: LocalPerceptualModel, records, path, places=(), truth=(), title: str = "",
                 tick_m: float = 2.0, view=None) -> None:
    """PNG of the run map with trajectory, optional detected places (dots) and truth points (x)."""
    img, ext = _grey_image(grid, unknown=0.75, occupied=0.0)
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
    tick_m = tick_spacing(max(ext[1] - ext[0], ext[3] - ext[2]), tick_m)
    ax.set_xticks(np.arange(np.ceil(ext[0] / tick_m) * tick_m, ext[1], tick_m))
    ax.set_yticks(np.arange(np.ceil(ext[2] / tick_m) * tick_m, ext[3], tick_m))
    ax.tick_params(labelsize=6)
    ax.grid(True, lw=0.3, alpha=0.5)
    ax.set_title(title)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)


class TruthOverlay(NamedTuple):
    """Truth places (x, y, radius) and segments (pairs of place indices) to draw over a run."""

    places: tuple[tuple[float, float, float], ...]
    segments: tuple[tuple[int, int], ...]


def draw_replay_map(grid: LocalPerceptualModel, records, path, visit_xy, place_of_visit,
                    segments=(), misperceived=(), truth: TruthOverlay | None = None,
                    title: str = "") -> None:
    """PNG of a replayed map on the log's own map: each visit a dot coloured (and
    numbered) by its place in the preferred map, the map's segments as lines between
    place centres (the mean of their visits), misperceived visits ringed in red, and
    the truth places (crosses, radius circles) and segments (dashed) when given.

    visit_xy: each visit's (x, y); place_of_visit: each visit's map place (None: no place);
    segments: pairs of map places; misperceived: visit numbers the map judged misread."""
    img, ext = _grey_image(grid, unknown=0.85, occupied=0.3)
    poses = np.array([r.pose[:2] for r in records])
    lo, hi = poses.min(axis=0) - 3.0, poses.max(axis=0) + 3.0
    fig, ax = plt.subplots(figsize=(11, 11 * (hi[1] - lo[1]) / (hi[0] - lo[0]) + 0.6), dpi=100)
    ax.imshow(img, origin="lower", extent=ext, cmap="gray", vmin=0, vmax=1, interpolation="nearest")
    ax.plot(poses[:, 0], poses[:, 1], "-", color="tab:blue", lw=0.5, alpha=0.35)
    if truth is not None:
        _draw_truth(ax, truth)
    centres = place_centres(visit_xy, place_of_visit)
    for p, q in segments:
        if p in centres and q in centres:
            ax.plot([centres[p][0], centres[q][0]], [centres[p][1], centres[q][1]], "-", color="tab:orange", lw=2)
    cmap = plt.get_cmap("tab20")
    for v, ((x, y), p) in enumerate(zip(visit_xy, place_of_visit)):
        colour = "black" if p is None else cmap(p % 20)
        ax.plot(x, y, "o", color=colour, ms=7, mec="black", mew=0.5)
        if v in misperceived:
            ax.plot(x, y, "o", mfc="none", mec="red", ms=14, mew=2)
    for p, (x, y) in centres.items():
        ax.annotate(f"P{p}", (x, y), fontsize=8, xytext=(5, 5), textcoords="offset points")
    ax.set_xlim(lo[0], hi[0])
    ax.set_ylim(lo[1], hi[1])
    ax.set_aspect("equal")
    ax.tick_params(labelsize=7)
    ax.set_title(title, fontsize=10)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)


def place_centres(visit_xy, place_of_visit) -> dict[int, tuple[float, float]]:
    """Each map place's centre: the mean position of its visits."""
    groups: dict[int, list] = {}
    for xy, p in zip(visit_xy, place_of_visit):
        if p is not None:
            groups.setdefault(p, []).append(xy)
    return {p: tuple(np.mean(np.array(xys, dtype=float), axis=0)) for p, xys in sorted(groups.items())}


def _draw_truth(ax, truth: TruthOverlay) -> None:
    for a, b in truth.segments:
        (xa, ya, _), (xb, yb, _) = truth.places[a], truth.places[b]
        ax.plot([xa, xb], [ya, yb], "--", color="tab:green", lw=1, alpha=0.8)
    for i, (x, y, r) in enumerate(truth.places):
        ax.add_patch(plt.Circle((x, y), r, fill=False, color="tab:green", lw=0.8, alpha=0.8))
        ax.plot(x, y, "x", color="tab:green", ms=8, mew=1.5)
        ax.annotate(f"T{i}", (x, y), color="tab:green", fontsize=7, xytext=(-12, -10), textcoords="offset points")
