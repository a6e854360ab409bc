"""The exports next to map.json, written from one place (:func:`write_exports`,
called by the output writer): map.tmap2.yaml, map.graphml and the viewer page
index.html, which embeds the pictures the run drew (``lpm_<place>.png``, the
world or log picture) and the candidate counts."""
from __future__ import annotations

import os
from dataclasses import dataclass
from typing import Any, Mapping, Sequence

from bridge.export import Underlay, ViewerInputs, write_graphml, write_tmap2, write_viewer

EXPORT_FILES = ("map.tmap2.yaml", "map.graphml", "index.html")


@dataclass
class PageExtras:
    """What a run adds to the viewer page besides the map: what to draw under
    it, and a picture of the truth (a file in the output folder)."""

    underlay: Underlay | None = None
    truth_picture: str | None = None
    truth_label: str = ""


def _read(path: str) -> bytes | None:
    if not os.path.exists(path):
        return None
    with open(path, "rb") as handle:
        return handle.read()


def write_exports(folder: str, data: Mapping[str, Any], positions: Mapping[int, tuple[float, float]], *,
                  counts: Sequence[int | None], capped: Sequence[bool], title: str, summary: str,
                  extras: PageExtras | None = None) -> None:
    """map.tmap2.yaml, map.graphml and index.html in ``folder``."""
    write_tmap2(os.path.join(folder, "map.tmap2.yaml"), data, positions, name="ssh_map")
    write_graphml(os.path.join(folder, "map.graphml"), data, positions)
    extras = extras or PageExtras()
    lpms = {p["id"]: png for p in data["places"]
            if (png := _read(os.path.join(folder, f"lpm_{p['id']}.png"))) is not None}
    truth_png = _read(os.path.join(folder, extras.truth_picture)) if extras.truth_picture else None
    inputs = ViewerInputs(title=title, summary=summary, lpm_images=lpms, counts=list(counts),
                          capped=list(capped), underlay=extras.underlay, truth_image=truth_png,
                          truth_label=extras.truth_label)
    write_viewer(os.path.join(folder, "index.html"), data, positions, inputs)
