"""lpm_<place>.png for a replay: each place's LPM (its first visit), with the
skeleton, gateways and the star the segmentation read, as explore draws them,
so that the map viewer of a replay shows a picture for every place."""
from __future__ import annotations

import os

from bridge.abduce.topomap import TopoMap
from perception.draw import draw_lpm
from perception.lpm import build_lpm
from perception.passes import make_run
from perception.passes import visit_scans as pass_scans
from perception.segconfig import SegmentConfig
from perception.skeleton import build_skeleton_graph
from perception.stays import stay_indices


def visit_scans(records, xy, visit, gather_m: float):
    """(scan, pose) of the visit's stay and of its approach and departure
    while within ``gather_m`` of its place centre (the segmentation's gather
    rule, perception.stays.stay_indices; ``xy``: each record's position)."""
    return [(records[i].scan, records[i].pose)
            for i in stay_indices(xy, visit.first, visit.last, visit.core_xy, gather_m)]


def draw_replay_lpms(records, seg, topo: TopoMap, folder: str,
                     config: SegmentConfig = SegmentConfig()) -> None:
    """lpm_<place>.png for every place of ``topo`` (named by its first visit), from the
    scans its star was read from (the pass, perception.passes; else the gather rule)."""
    run = make_run(records, config.passes) if config.passes is not None else None
    xy = [r.pose[:2] for r in records]
    for v, visit in enumerate(seg.visits):
        if topo.place_of.get(v) != v:
            continue
        scans = (visit_scans(records, xy, visit, config.gather_m) if run is None
                 else pass_scans(run, visit.first, visit.last, visit.core_xy, config.passes)[2])
        lpm = build_lpm(scans, visit.core_xy, config.detector.lpm)
        graph = build_skeleton_graph(lpm.occupancy(), lpm.resolution, config.detector.skeleton)
        draw_lpm(lpm, graph, visit.star, os.path.join(folder, f"lpm_{v}.png"),
                 title=f"place {v}: " + " ".join(d.law for d in visit.star.dstates))
