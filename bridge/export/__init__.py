"""Exports of a preferred map for other tools, from its map.json dictionary
(SPEC section 6) and the places' positions on the relaxed layout (metres):

- :mod:`bridge.export.tmap2`: ``map.tmap2.yaml``, the topological map format of
  ROS topological navigation (LCAS ``topological_navigation``, tmap2);
- :mod:`bridge.export.graphml`: ``map.graphml`` through networkx;
- :mod:`bridge.export.viewer`: ``index.html``, one self-contained page to look at
  the map (no server, no network).

Imports nothing else from ``bridge``: the output writer (``bridge/report``)
calls :func:`bridge.export.write_all` with what it has, so the package sits
below ``report`` in the layout order.
"""
from __future__ import annotations

from bridge.export.common import place_positions
from bridge.export.graphml import map_graph, write_graphml
from bridge.export.tmap2 import tmap2, write_tmap2
from bridge.export.viewer import Underlay, ViewerInputs, write_viewer

__all__ = ["place_positions", "map_graph", "write_graphml", "tmap2", "write_tmap2",
           "Underlay", "ViewerInputs", "write_viewer"]
