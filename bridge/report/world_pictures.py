"""Pictures of an exploration: the world with the true and odometric paths and
the visits; each place's LPM with skeleton, gateways and star; the patchwork
map (each place's LPM drawn at its relaxed pose, Beeson et al. figure 4c)."""
from __future__ import annotations

import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.transforms import Affine2D  # noqa: E402

from bridge.abduce.topomap import TopoMap  # noqa: E402
from bridge.report.layout import Layout  # noqa: E402
from perception.detector import DetectorConfig  # noqa: E402
from perception.draw import draw_lpm  # noqa: E402
from perception.lpm import FREE, OCCUPIED, build_lpm  # noqa: E402
from perception.skeleton import build_skeleton_graph  # noqa: E402
from sim.render import render  # noqa: E402

_META = {"Software": None}


def draw_world(world, run, path: str) -> None:
    """The world (walls, ground truth), the robot's true path, and its visits."""
    robot = run.robot
    render(world, path, trajectory=robot.trajectory, title=f"{world.name}: exploration, "
           f"{len(run.visits)} visits")


def _lpm_of(record, config: DetectorConfig):
    return build_lpm(record.scans, record.center, config.lpm)


def draw_lpms(run, topo: TopoMap, folder: str, config: DetectorConfig) -> None:
    """lpm_<place>.png: the LPM of each place's first visit (built with
    ``config``, the detector configuration the stars were read with), with its star."""
    for rec in run.visits:
        if topo.place_of.get(rec.visit) != rec.visit or not rec.scans:
            continue
        lpm = _lpm_of(rec, config)
        graph = build_skeleton_graph(lpm.occupancy(), lpm.resolution, DetectorConfig().skeleton)
        draw_lpm(lpm, graph, rec.star, os.path.join(folder, f"lpm_{rec.visit}.png"),
                 title=f"place {rec.visit}: " + " ".join(d.law for d in rec.star.dstates))


def draw_patchwork(run, topo: TopoMap, layout: Layout, path: str, config: DetectorConfig) -> None:
    """Each place's LPM (first visit, built with ``config``) turned by its
    trace's frame and placed at its relaxed position."""
    fig, ax = plt.subplots(figsize=(8, 8), dpi=100)
    for rec in run.visits:
        if topo.place_of.get(rec.visit) != rec.visit or not rec.scans:
            continue
        lpm = _lpm_of(rec, config)
        occ = lpm.occupancy()
        img = np.full(occ.shape + (4,), 0.0)
        img[occ == FREE] = (0.85, 0.9, 1.0, 0.8)
        img[occ == OCCUPIED] = (0.0, 0.0, 0.0, 1.0)
        res = lpm.resolution
        x0, y0 = lpm.origin
        h, w = occ.shape
        cx, cy = rec.center
        px, py = layout.positions[rec.visit]
        turn = layout.visit_heading_offset.get(rec.visit, 0.0)
        tr = (Affine2D().translate(-cx, -cy).rotate(turn).translate(px, py) + ax.transData)
        ax.imshow(img, origin="lower", extent=(x0, x0 + w * res, y0, y0 + h * res),
                  transform=tr, interpolation="nearest")
    for s in topo.undirected_segments():
        (a, b), (c, d) = layout.positions[s.place], layout.positions[s.to_place]
        ax.plot([a, c], [b, d], "-", color="tab:red", lw=1, alpha=0.6)
    xs = [p[0] for p in layout.positions.values()]
    ys = [p[1] for p in layout.positions.values()]
    if xs:
        ax.set_xlim(min(xs) - 8, max(xs) + 8)
        ax.set_ylim(min(ys) - 8, max(ys) + 8)
    ax.set_aspect("equal")
    ax.set_title("patchwork map: place LPMs at their relaxed poses")
    fig.tight_layout()
    fig.savefig(path, metadata=_META)
    plt.close(fig)
