"""Panoramas at the visits of a synthetic run: appearance facts (A9) for a
:class:`~bridge.synthetic.graphrun.Run` on a graph world, rendered by
:class:`sim.camera.Camera` in a simulator world drawn the same way (the true
place of the visit, with position noise, facing the way the robot arrived).

:func:`aces_place_map` maps the graph ACES (places ``3*row+col``, row 0 in
the south, place 0 at (0, 0)) onto the simulator's ACES (places row by row
from the north-west corner at (-20, 20)). Deterministic: the position noise
is drawn from a generator seeded by the caller's ``seed``, in visit order.
"""
from __future__ import annotations

from typing import Iterable, Mapping, Sequence

import numpy as np

from bridge.facts.appearance import (
    AppearanceConfig,
    AppearanceFacts,
    AppearanceTracker,
    star_sizes,
    with_appearance,
)
from bridge.facts.schema import LooksDifferent, LooksSame, Observations
from bridge.synthetic.acesgrid import aces_grid
from bridge.synthetic.graphrun import Run
from bridge.synthetic.graphworld import GraphWorld
from perception.angles import wrap_angle
from perception.radial import Signature, image_signature
from sim.camera import Camera


def place_map(graph: GraphWorld, sim_world, offset: tuple[float, float] = (0.0, 0.0),
              radius: float = 1.5) -> dict[int, int]:
    """Graph place -> simulator true place: the one within ``radius`` m of the graph
    place shifted by ``offset`` (metres). ValueError when some place has none."""
    truth = sim_world.truth
    out: dict[int, int] = {}
    for g, p in enumerate(graph.places):
        sim = truth.place_at(p.x + offset[0], p.y + offset[1], radius)
        if sim is None:
            raise ValueError(f"graph place {g} at ({p.x}, {p.y}) + offset {offset} has no simulator "
                             f"place within {radius} m")
        out[g] = sim
    if len(set(out.values())) != len(out):
        raise ValueError(f"two graph places map onto one simulator place: {out}")
    return out


def aces_place_map(sim_world) -> dict[int, int]:
    """Graph ACES place ``3*row+col`` (row 0 south, place 0 at (0, 0), 20 m apart)
    -> simulator ACES place (row by row from the north-west corner at (-20, 20)):
    ``3*(2-row)+col``, checked against the simulator's true place positions."""
    mapping = place_map(aces_grid(), sim_world, offset=(-20.0, -20.0))
    for g, s in mapping.items():
        row, col = divmod(g, 3)
        if s != 3 * (2 - row) + col:
            raise ValueError(f"simulator ACES numbers its places unexpectedly: graph {g} -> {s}")
    return mapping


def visit_poses(run: Run, graph: GraphWorld, sim_world, mapping: Mapping[int, int], *,
                noise_xy: float = 0.1, seed: int = 0) -> list[tuple[float, float, float]]:
    """Camera pose (x, y metres; theta radians, world frame) of every visit of ``run``:
    its true simulator place with Gaussian position noise of ``noise_xy`` m per
    axis, facing along its dstate 0 (the way it arrived, or the first travel's
    direction at a trace's first visit): the heading does not change the
    signature, it only makes the render honest."""
    if noise_xy < 0:
        raise ValueError(f"noise_xy must be non-negative, got {noise_xy}")
    rng = np.random.default_rng(seed)
    places = {p.id: p for p in sim_world.truth.places}
    poses = []
    for v, g in enumerate(run.place_of):
        p = places[mapping[g]]
        theta = graph.stars[g][run.offset_of[v]].heading
        dx, dy = (rng.normal(0.0, noise_xy, 2) if noise_xy > 0 else (0.0, 0.0))
        poses.append((p.x + float(dx), p.y + float(dy), wrap_angle(theta)))
    return poses


def render_signatures(camera, poses: Iterable[Sequence[float]]) -> list[Signature]:
    """Signature of the panorama ``camera`` renders at each pose, in order."""
    return [image_signature(camera.render(pose).image) for pose in poses]


def run_appearance(run: Run, graph: GraphWorld, sim_world, mapping: Mapping[int, int], *,
                   camera=None, noise_xy: float = 0.1, seed: int = 0,
                   config: AppearanceConfig = AppearanceConfig()) -> tuple[Observations, AppearanceTracker]:
    """The run's observations with the appearance facts of panoramas rendered at its
    visits (see :func:`visit_poses`), and the tracker holding signatures and scores.
    ``camera`` defaults to ``sim.camera.Camera(sim_world, seed=seed)``."""
    if camera is None:
        camera = Camera(sim_world, seed=seed)
    poses = visit_poses(run, graph, sim_world, mapping, noise_xy=noise_xy, seed=seed)
    sigs = render_signatures(camera, poses)
    sizes = star_sizes(run.obs)
    tracker = AppearanceTracker(config)
    same: list[LooksSame] = []
    different: list[LooksDifferent] = []
    for v in sorted(sizes):
        got = tracker.add(v, sizes[v], sigs[v])
        same += got.same
        different += got.different
    return with_appearance(run.obs, AppearanceFacts(same, different)), tracker
