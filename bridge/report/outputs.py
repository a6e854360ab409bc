"""The outputs of an online run, as SPEC section 5 promises them in the output
folder: facts.lp, map.json, the map pictures, and the exports next to
map.json (map.tmap2.yaml, map.graphml, the viewer index.html; written from
one place, :mod:`bridge.report.exports`). One writer for explore, replay and
team runs.

A folder is written all or nothing (:class:`OutputFolder`): every file of a
run goes into a hidden staging folder inside the output folder and is
renamed into place when the whole set is written (map.json last), and files
an older run left there under the project's output names (``lpm_*.png`` of
another world, say) are removed then, so that a folder never mixes two runs
nor holds a complete-looking facts.lp and map.json without the rest.

The run's encoding constants are recorded in both: facts.lp starts with a
comment naming them all and ``#const NAME=V. [override]`` lines for those the
run set (so ``python -m clingo asp/ssh.lp facts.lp`` and ``python -m bridge
solve facts.lp`` solve with them), map.json has ``"constants"``; an
interrupted run says so in ``"interrupted"``.
"""
from __future__ import annotations

import fnmatch
import os
import shutil
import tempfile
from typing import Callable

from bridge.abduce.online import OnlineRun
from bridge.abduce.program import DEFAULT_CONSTS
from bridge.report.exports import EXPORT_FILES, PageExtras, write_exports
from bridge.report.layout import Layout, relax
from bridge.report.mapjson import map_json, write_map_json
from bridge.report.pictures import draw_counts, draw_map
from bridge.report.summary import summary_line
from bridge.report.truth import TruthCounts

#: File names the project's commands write into an output folder.
OUTPUT_PATTERNS = ("facts.lp", "map.json", "map.png", "counts.png", "world.png", "patchwork.png",
                   "run.png", "trajectories.png", "lpm_*.png") + EXPORT_FILES
#: The staging folder's name inside the output folder.
STAGING = ".partial"


def out_folder_problem(folder: str) -> str | None:
    """Why ``folder`` cannot take a run's outputs, or None: checked before the run
    starts (by making the folder and a file in it), so that a run is never lost
    to a bad ``--out``."""
    if os.path.exists(folder) and not os.path.isdir(folder):
        return f"--out {folder}: exists and is not a folder"
    try:
        os.makedirs(folder, exist_ok=True)
        with tempfile.TemporaryFile(dir=folder):
            pass
    except OSError as exc:
        return f"--out {folder}: cannot write there ({exc.strerror or exc})"
    return None


class OutputFolder:
    """A run's output folder: write into :attr:`staging`, then :meth:`commit`.
    As a context manager it commits when the block ends and discards the
    staged files when the block raises."""

    def __init__(self, folder: str) -> None:
        self.folder = folder
        self.staging = os.path.join(folder, STAGING)
        shutil.rmtree(self.staging, ignore_errors=True)
        os.makedirs(self.staging)

    def stale(self) -> list[str]:
        """Output files in the folder that this run did not write (an older run's)."""
        mine = set(os.listdir(self.staging))
        return sorted(name for name in os.listdir(self.folder)
                      if name not in mine and os.path.isfile(os.path.join(self.folder, name))
                      and any(fnmatch.fnmatch(name, p) for p in OUTPUT_PATTERNS))

    def commit(self) -> list[str]:
        """Remove stale outputs, rename every staged file into place (map.json
        last), remove the staging folder; returns the names written."""
        for name in self.stale():
            os.remove(os.path.join(self.folder, name))
        names = sorted(os.listdir(self.staging), key=lambda n: (n == "map.json", n))
        for name in names:
            os.replace(os.path.join(self.staging, name), os.path.join(self.folder, name))
        os.rmdir(self.staging)
        return names

    def __enter__(self) -> "OutputFolder":
        return self

    def __exit__(self, kind, value, traceback) -> None:
        if kind is None:
            self.commit()
        else:
            self.discard()

    def discard(self) -> None:
        """Remove the staging folder (a run that failed while writing)."""
        shutil.rmtree(self.staging, ignore_errors=True)


def constants_header(constants: dict[str, int] | None, interrupted: str = "") -> str:
    """The lines facts.lp starts with: every constant the run solved with (a
    comment), ``#const`` lines for those it set, and whether it was interrupted."""
    used = {**DEFAULT_CONSTS, **(constants or {})}
    lines = ["% constants: " + " ".join(f"{k}={v}" for k, v in used.items())]
    lines += [f"#const {k}={v}. [override]" for k, v in (constants or {}).items()
              if DEFAULT_CONSTS.get(k) != v]
    if interrupted:
        lines.append(f"% interrupted: {interrupted}")
    return "".join(line + "\n" for line in lines)


def write_outputs(run: OnlineRun, folder: str, *, truth: TruthCounts | None = None,
                  title: str = "", constants: dict[str, int] | None = None,
                  interrupted: str = "", visit_poses: list[tuple[float, float, float]] | None = None,
                  place_of_visit: list[int | None] | None = None,
                  centres: dict[int, tuple[float, float]] | None = None,
                  pictures: Callable[[Layout, str], PageExtras | None] | None = None) -> dict:
    """facts.lp, map.json, map.png, counts.png and the exports in ``folder``;
    returns map.json. ``constants``: those the run set (the encoding's
    defaults otherwise); ``interrupted``: why the run stopped early (a
    signal), or empty; ``visit_poses`` and ``place_of_visit``: see
    :func:`map_json`; ``centres``: each visit's measured place centre (its
    trace's frame), to put the layout in that frame; ``pictures(layout,
    folder)``: the run's own pictures, drawn into ``folder`` before the viewer
    page that embeds them."""
    os.makedirs(folder, exist_ok=True)
    result = run.result
    if result is None or result.map is None:
        raise ValueError("no map to write: no visit was explained")
    with open(os.path.join(folder, "facts.lp"), "w", encoding="utf-8") as handle:
        handle.write(constants_header(constants, interrupted) + run.obs.to_text()
                     + "".join(f"mp_open({v}).\n" for v in run.laws_open))   # M1o: the visits re-read
    data = map_json(result, visits=len(run.obs.visits()), travels=len(run.obs.travels),
                    truth=truth, visit_poses=visit_poses, place_of_visit=place_of_visit,
                    trace_splits=run.cuts)
    data["constants"] = {**DEFAULT_CONSTS, **(constants or {})}
    data["interrupted"] = interrupted or None
    write_map_json(os.path.join(folder, "map.json"), data)
    layout = relax(result.map, run.obs, centres)
    draw_map(result.map, layout, os.path.join(folder, "map.png"), title=title)
    counts, capped = run.counts[1:] or run.counts, run.capped[1:] or run.capped
    draw_counts({"local topology (LPM)": counts}, os.path.join(folder, "counts.png"),
                capped={"local topology (LPM)": capped})
    extras = pictures(layout, folder) if pictures else None
    write_exports(folder, data, layout.positions, counts=counts, capped=capped, title=title,
                  summary=summary_line(data), extras=extras)
    return data
