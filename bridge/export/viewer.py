"""``index.html``: one self-contained page to look at a map (no server, no
network, no CDN: the script, the style, the data as JSON and every picture as
a data URI are inside the file, so it opens from disk in any browser).

What it shows: the preferred map on its relaxed layout, with the log or the
world drawn under it (an occupancy picture with its extent in metres, the
robot's path, walls); a click on a place opens its panel (its local perceptual
model picture, its star with the dstates in order, its visits); the legend
of path colours and place labels; the candidate-count plot after each
travel; the observations the preferred map judged misperceived (map.json
``misperceived``); and for simulated worlds the truth beside the map (the
world picture and the true counts).

Every coordinate handed in (place positions, underlay) is in one frame,
metres; the page only draws (``viewer.js``), it computes nothing about maps.
"""
from __future__ import annotations

import base64
import json
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Mapping, Sequence

from bridge.export.common import place_name, place_positions, segment_path

ASSETS = Path(__file__).resolve().parent


@dataclass
class Underlay:
    """What is drawn under the map, in the map's frame (metres).

    ``image``: PNG bytes covering ``extent`` = (x_min, x_max, y_min, y_max);
    ``path``: the robot's path as (x, y) points; ``walls``: (x0, y0, x1, y1)."""

    image: bytes | None = None
    extent: tuple[float, float, float, float] | None = None
    path: Sequence[tuple[float, float]] = ()
    walls: Sequence[tuple[float, float, float, float]] = ()
    label: str = ""


@dataclass
class ViewerInputs:
    """Everything the page shows besides map.json and the positions."""

    title: str = ""
    summary: str = ""
    lpm_images: Mapping[int, bytes] = field(default_factory=dict)      # place -> PNG
    counts: Sequence[int | None] = ()          # candidate maps after each travel (travel 1 first)
    capped: Sequence[bool] = ()
    underlay: Underlay | None = None
    truth_image: bytes | None = None           # the world with the true places (simulated worlds)
    truth_label: str = ""


def data_uri(png: bytes | None) -> str | None:
    return None if png is None else "data:image/png;base64," + base64.b64encode(png).decode("ascii")


def _round(values, digits: int = 3) -> list:
    return [round(float(v), digits) for v in values]


def page_data(data: Mapping[str, Any], positions: Mapping[int, tuple[float, float]],
              inputs: ViewerInputs) -> dict[str, Any]:
    """The JSON the page's script draws from."""
    where = place_positions(data, positions)
    places = [{"id": p["id"], "name": place_name(p["id"]), "x": round(where[p["id"]][0], 3),
               "y": round(where[p["id"]][1], 3), "star": list(p["star"]), "visits": list(p["visits"]),
               "lpm": data_uri(inputs.lpm_images.get(p["id"]))} for p in data["places"]]
    paths = [{"id": list(path["id"]), "places": list(path["places"])} for path in data["paths"]]
    index = {tuple(path["id"]): k for k, path in enumerate(paths)}
    segments = []
    for p, d, q, e in data["segments"]:
        on = segment_path(data, p, q)
        segments.append({"from": p, "dstate": d, "to": q, "to_dstate": e,
                         "path": None if on is None else index[tuple(on)]})
    under = inputs.underlay
    return {
        "title": inputs.title, "summary": inputs.summary, "places": places, "paths": paths,
        "segments": segments,
        "sizes": {k: data[k] for k in ("num_places", "num_paths", "num_segments")}, "unique": bool(data["unique"]), "candidates": data.get("candidates"),
        "counts": list(inputs.counts), "capped": [bool(c) for c in inputs.capped],
        "misperceived": list(data.get("misperceived") or []), "truth": data.get("truth"),
        "underlay": None if under is None else {
            "image": data_uri(under.image), "extent": None if under.extent is None else _round(under.extent),
            "path": [_round(xy) for xy in under.path], "walls": [_round(w) for w in under.walls],
            "label": under.label},
        "truth_image": data_uri(inputs.truth_image), "truth_label": inputs.truth_label,
    }


def _inline_json(value: Any) -> str:
    """JSON safe inside a <script> element (no '</' can close it)."""
    return json.dumps(value, separators=(",", ":")).replace("</", "<\\/")


def render_page(data: Mapping[str, Any], positions: Mapping[int, tuple[float, float]],
                inputs: ViewerInputs) -> str:
    """The whole page as one string."""
    style = (ASSETS / "viewer.css").read_text(encoding="utf-8")
    script = (ASSETS / "viewer.js").read_text(encoding="utf-8")
    title = inputs.title or "topological map"
    escaped = title.replace("&", "&amp;").replace("<", "&lt;").replace(">", "&gt;")
    return (f"<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
            f"<title>{escaped}</title>\n<style>\n{style}</style>\n</head>\n<body>\n"
            f"<script type=\"application/json\" id=\"map-data\">{_inline_json(page_data(data, positions, inputs))}"
            f"</script>\n<div id=\"app\"></div>\n<script>\n{script}</script>\n</body>\n</html>\n")


def write_viewer(path: str, data: Mapping[str, Any], positions: Mapping[int, tuple[float, float]],
                 inputs: ViewerInputs | None = None) -> None:
    """Write the page to ``path`` (usually DIR/index.html)."""
    with open(path, "w", encoding="utf-8") as handle:
        handle.write(render_page(data, positions, inputs or ViewerInputs()))
