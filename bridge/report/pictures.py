"""Pictures of maps: the topological map on its relaxed layout, and the count of
candidate maps after each travel. PNG through matplotlib's Agg backend, with
fixed sizes and no timestamps, so the same run gives the same bytes."""
from __future__ import annotations

from typing import Sequence

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from bridge.abduce.topomap import TopoMap  # noqa: E402
from bridge.report.layout import Layout  # noqa: E402

_META = {"Software": None}  # keep PNGs byte-identical across runs


def draw_map(topo: TopoMap, layout: Layout, path: str, title: str = "") -> None:
    """Places as dots named by their first visit, segments as lines coloured by path."""
    fig, ax = plt.subplots(figsize=(7, 7), dpi=100)
    colours = plt.get_cmap("tab10")
    path_of: dict[tuple[int, int], int] = {}
    for k, p in enumerate(topo.paths):
        for place in p.places:
            path_of.setdefault((place, k), k)
    for s in topo.undirected_segments():
        (x0, y0), (x1, y1) = layout.positions[s.place], layout.positions[s.to_place]
        k = next((i for i, p in enumerate(topo.paths)
                  if s.place in p.places and s.to_place in p.places and p.travelled), 0)
        ax.plot([x0, x1], [y0, y1], "-", color=colours(k % 10), linewidth=3, alpha=0.8)
    for p, (x, y) in layout.positions.items():
        ax.plot(x, y, "o", color="black", markersize=9)
        visits = topo.visits_of(p)
        ax.annotate(f"{p}" + (f" ({len(visits)})" if len(visits) > 1 else ""), (x, y),
                    textcoords="offset points", xytext=(6, 6), fontsize=9)
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("x (m, relaxed)")
    ax.set_ylabel("y (m, relaxed)")
    ax.set_title(title or f"{topo.num_places} places, {topo.num_paths} paths, "
                          f"{topo.num_segments} segments")
    ax.grid(True, alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, metadata=_META)
    plt.close(fig)


def draw_counts(series: dict[str, Sequence[int | None]], path: str,
                capped: dict[str, Sequence[bool]] | None = None, title: str = "") -> None:
    """Candidate maps after each travel, one line per mode, log scale."""
    fig, ax = plt.subplots(figsize=(7, 4.5), dpi=100)
    for name, values in series.items():
        xs = [i for i, v in enumerate(values) if v is not None]
        ys = [values[i] for i in xs]
        ax.plot(xs, ys, "o-", label=name)
        if capped and name in capped:
            cx = [i for i in xs if capped[name][i]]
            ax.plot(cx, [values[i] for i in cx], "v", color="red",
                    label=f"{name}: cap reached" if cx else None)
    ax.set_yscale("log")
    ax.set_xlabel("travels")
    ax.set_ylabel("consistent candidate maps")
    ax.set_title(title or "candidate maps after each travel")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(path, metadata=_META)
    plt.close(fig)
