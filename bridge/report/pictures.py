"""Pictures of maps: the topological map on its relaxed layout, and the count of
candidate maps after each travel. PNG through matplotlib's Agg backend, with
fixed sizes and no timestamps, so the same run gives the same bytes."""
from __future__ import annotations

from typing import Sequence

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.ticker import MaxNLocator  # noqa: E402

from bridge.abduce.topomap import TopoMap  # noqa: E402
from bridge.report.layout import Layout  # noqa: E402

_META = {"Software": None}  # keep PNGs byte-identical across runs


def _path_index(topo: TopoMap, a: int, b: int) -> int | None:
    """The travelled path on which places a and b are neighbours."""
    for i, p in enumerate(topo.paths):
        seq = list(p.places)
        if p.travelled and any({seq[j], seq[j + 1]} == {a, b} for j in range(len(seq) - 1)):
            return i
    return None


def draw_map(topo: TopoMap, layout: Layout, path: str, title: str = "") -> None:
    """Places as dots labelled P<first visit> (and their number of visits),
    segments as lines coloured by path, with a legend that says so; labels
    shrink when there are many places."""
    fig, ax = plt.subplots(figsize=(9, 7), dpi=100)
    colours = plt.get_cmap("tab10")
    used: dict[int, int] = {}
    for s in topo.undirected_segments():
        (x0, y0), (x1, y1) = layout.positions[s.place], layout.positions[s.to_place]
        k = _path_index(topo, s.place, s.to_place)
        label = None
        if k is not None and k not in used:
            used[k] = len(used)
            label = f"path (P{topo.paths[k].id[0]}, dstate {topo.paths[k].id[1]})"
        ax.plot([x0, x1], [y0, y1], "-", color=colours((k or 0) % 10) if k is not None else "gray",
                linewidth=3, alpha=0.8, label=label)
    font = 9 if len(layout.positions) <= 15 else 7 if len(layout.positions) <= 30 else 6
    for p, (x, y) in layout.positions.items():
        ax.plot(x, y, "o", color="black", markersize=8 if font == 9 else 6)
        visits = topo.visits_of(p)
        ax.annotate(f"P{p}" + (f" ({len(visits)})" if len(visits) > 1 else ""), (x, y),
                    textcoords="offset points", xytext=(4, 4), fontsize=font)
    ax.plot([], [], "o", color="black", label="place P<n>: first visited at visit n; (k): k visits")
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=7, framealpha=0.85)
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("x (m, relaxed layout)")
    ax.set_ylabel("y (m, relaxed layout)")
    ax.set_title(title or f"{topo.num_places} places, {topo.num_paths} paths, "
                          f"{topo.num_segments} segments")
    ax.grid(True, alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, metadata=_META)
    plt.close(fig)


def draw_counts(series: dict[str, Sequence[int | None]], path: str,
                capped: dict[str, Sequence[bool]] | None = None, title: str = "") -> None:
    """Candidate maps after each travel (``values[0]`` after travel 1), one
    line per mode, log scale from 1 (a map that exists is one candidate)."""
    fig, ax = plt.subplots(figsize=(7, 4.5), dpi=100)
    longest = 1
    for name, values in series.items():
        idx = [i for i, v in enumerate(values) if v is not None]
        longest = max(longest, len(values))
        ax.plot([i + 1 for i in idx], [values[i] for i in idx], "o-", label=name)
        if capped and name in capped:
            cx = [i for i in idx if i < len(capped[name]) and capped[name][i]]
            ax.plot([i + 1 for i in cx], [values[i] for i in cx], "v", color="red",
                    label=f"{name}: cap reached" if cx else None)
    ax.set_yscale("log")
    ax.set_ylim(bottom=1)
    ax.set_xlim(0.5, longest + 0.5)
    ax.xaxis.set_major_locator(MaxNLocator(integer=True))
    ax.set_xlabel("travel")
    ax.set_ylabel("consistent candidate maps")
    ax.set_title(title or "candidate maps after each travel")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(path, metadata=_META)
    plt.close(fig)
