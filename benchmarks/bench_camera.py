"""Panoramic camera and radial-edge place recognition (paper 002): speed and matching rates.

1. **Speed**: rendering one 720 x 120 panorama (``sim.camera``), finding its
   radial edges and signature, and comparing two signatures (ms, CPU time).
2. **Threshold on aces**: at every true place (``world.truth.places``),
   ``--renders`` panoramas with a random heading and Gaussian position noise
   (``--noise-xy`` metres per axis); every pair of renders is compared
   (``perception.radial.similarity``). The printed table sweeps the match
   threshold; the chosen one maximises the balanced accuracy (mean of the
   same-place match rate and the different-place non-match rate).
3. **Random office** (``--office``, default ``random-office:4:1``): the same
   renders and pairs, scored with the aces threshold: how often two visits of
   one place match, how often two different places do not, and how often a
   render's most similar other render is of its own place (nearest neighbour).
4. **Brightness**: a render at brightness 0.6 and 1.5 against one at 1.0 of
   the same pose: radial edges kept, and the similarity.
5. **View codes** (``perception.radial.view_code``, the classic mode's
   ``view(T, W)``): how often two visits of a place get the same code, and two
   different places different codes.
6. **Events**: a straight travel along the north hallway of aces from place 0
   to place 1 (a frame every 0.1 m), the occlusion / disocclusion events and
   where the 180-degree ("opposite") events happened.

Run: ``PYTHONPATH=. .venv/bin/python benchmarks/bench_camera.py [--quick]``.
"""
from __future__ import annotations

import argparse
import itertools
import math
import os
import sys
import time
from typing import NamedTuple

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))

import numpy as np  # noqa: E402

from perception.angles import angle_diff  # noqa: E402
from perception.panorama import radial_bearings, radial_edges  # noqa: E402
from perception.radial import image_signature, similarity, view_code  # noqa: E402
from perception.travel_events import edge_events  # noqa: E402
from sim.camera import Camera  # noqa: E402
from sim.worlds import load  # noqa: E402


class Visit(NamedTuple):
    place: int
    pose: tuple[float, float, float]
    signature: object
    code: str


def cpu_ms(fn, repeats: int) -> float:
    start = time.process_time()
    for _ in range(repeats):
        fn()
    return 1000.0 * (time.process_time() - start) / repeats


def visits(world, renders: int, noise_xy: float, seed: int) -> list[Visit]:
    """``renders`` panoramas per true place, random heading, Gaussian position noise."""
    cam = Camera(world, seed=seed)
    rng = np.random.default_rng(seed + 1)
    out = []
    for p in world.truth.places:
        for _ in range(renders):
            pose = (p.x + rng.normal(0, noise_xy), p.y + rng.normal(0, noise_xy), rng.uniform(-math.pi, math.pi))
            sig = image_signature(cam.render(pose).image)
            out.append(Visit(p.id, pose, sig, view_code(sig)))
    return out


def pair_scores(vs: list[Visit]) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Similarity of every pair: (scores, same-place flags) and the full matrix."""
    n = len(vs)
    matrix = np.full((n, n), -1.0)
    scores, same = [], []
    for i, j in itertools.combinations(range(n), 2):
        s = similarity(vs[i].signature, vs[j].signature)
        matrix[i, j] = matrix[j, i] = s
        scores.append(s)
        same.append(vs[i].place == vs[j].place)
    return np.array(scores), np.array(same), matrix


def rates(scores: np.ndarray, same: np.ndarray, threshold: float) -> tuple[float, float]:
    """(same-place pairs matching, different-place pairs not matching) at ``threshold``."""
    return float(np.mean(scores[same] >= threshold)), float(np.mean(scores[~same] < threshold))


def nearest_neighbour_rate(vs: list[Visit], matrix: np.ndarray) -> float:
    hits = [vs[int(np.argmax(matrix[i]))].place == vs[i].place for i in range(len(vs))]
    return float(np.mean(hits))


def speed(world) -> None:
    cam = Camera(world, seed=0)
    p = world.truth.places[len(world.truth.places) // 2]
    pose = (p.x, p.y, 0.3)
    image = cam.render(pose).image
    sig = image_signature(image)
    other = image_signature(cam.render((p.x + 0.1, p.y, 1.3)).image)
    print(f"speed on {world.name} ({len(world.walls)} walls, {cam.appearance.num_surfaces} surfaces, "
          f"{len(cam.appearance.decorations)} decorations), CPU ms per call:")
    print(f"  render 720x120        {cpu_ms(lambda: cam.render(pose), 40):6.2f}")
    print(f"  radial edges          {cpu_ms(lambda: radial_edges(image), 40):6.2f}   ({sig.count} edges)")
    print(f"  similarity            {cpu_ms(lambda: similarity(sig, other), 200):6.2f}")


def threshold_table(scores: np.ndarray, same: np.ndarray) -> float:
    print("  threshold  same-place match  different-place non-match  balanced")
    best = (-1.0, 0.0)
    for t in np.round(np.arange(0.30, 0.91, 0.05), 2):
        m, d = rates(scores, same, t)
        print(f"  {t:9.2f}  {m:16.3f}  {d:25.3f}  {(m + d) / 2:8.3f}")
    for t in np.arange(0.0, 1.0001, 0.0125):
        m, d = rates(scores, same, t)
        if (m + d) / 2 > best[0] + 1e-12:
            best = ((m + d) / 2, float(t))
    return best[1]


def code_rates(vs: list[Visit]) -> tuple[float, float]:
    same, diff = [], []
    for a, b in itertools.combinations(vs, 2):
        (same if a.place == b.place else diff).append(a.code == b.code)
    return float(np.mean(same)), float(1.0 - np.mean(diff))


def brightness_check(world) -> None:
    cam = Camera(world, seed=3)
    print("brightness (aces, every place, heading 0.7): edges found at 1.0 / kept within 1 degree / similarity")
    for gain in (0.6, 1.5):
        kept, total, sims = 0, 0, []
        for p in world.truth.places:
            pose = (p.x, p.y, 0.7)
            base = radial_bearings(cam.render(pose).image)
            changed_img = cam.render(pose, brightness=gain).image
            changed = radial_bearings(changed_img)
            total += len(base)
            if len(changed):
                kept += int(np.sum(np.min(angle_diff(base[:, None], changed[None, :]), axis=1) <= math.radians(1.0)))
            sims.append(similarity(image_signature(cam.render(pose).image), image_signature(changed_img)))
        print(f"  brightness {gain:.1f}: {total} edges, {kept / max(total, 1):.3f} kept, "
              f"similarity mean {np.mean(sims):.3f} min {np.min(sims):.3f}")


def travel_events(world) -> None:
    cam = Camera(world, seed=5)
    a, b = world.truth.places[0], world.truth.places[1]
    steps = int(math.hypot(b.x - a.x, b.y - a.y) / 0.1)
    heading = math.atan2(b.y - a.y, b.x - a.x)
    xs = [(a.x + (b.x - a.x) * k / steps, a.y + (b.y - a.y) * k / steps) for k in range(steps + 1)]
    frames = [radial_edges(cam.render((x, y, heading)).image) for x, y in xs]
    events = edge_events(frames)
    kinds = {k: sum(e.kind == k for e in events) for k in ("appear", "vanish", "opposite", "double-opposite")}
    print(f"events on a straight travel place {a.id} -> {b.id} of {world.name} ({steps} frames, 0.1 m apart): "
          + ", ".join(f"{k} {v}" for k, v in kinds.items()))
    for e in events:
        if e.kind in ("opposite", "double-opposite"):
            x, y = xs[e.frame]
            print(f"  {e.kind:15s} at {math.hypot(x - a.x, y - a.y):5.1f} m from place {a.id} "
                  f"(bearings {', '.join(f'{math.degrees(v):.0f}' for v in e.bearings)} deg)")


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--renders", type=int, default=4, help="renders per place")
    ap.add_argument("--noise-xy", type=float, default=0.1, help="position noise sigma per axis, metres")
    ap.add_argument("--office", default="random-office:4:1")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--quick", action="store_true", help="3 renders per place, no events")
    args = ap.parse_args(argv)
    renders = 3 if args.quick else args.renders
    aces = load("aces")
    speed(aces)
    print()
    print(f"threshold on aces: {len(aces.truth.places)} places x {renders} renders, random heading, "
          f"position noise {args.noise_xy} m per axis")
    vs = visits(aces, renders, args.noise_xy, args.seed)
    scores, same, matrix = pair_scores(vs)
    threshold = threshold_table(scores, same)
    m, d = rates(scores, same, threshold)
    print(f"  chosen threshold {threshold:.3f}: same-place {m:.3f} ({int(same.sum())} pairs), "
          f"different-place {d:.3f} ({int((~same).sum())} pairs), nearest neighbour "
          f"{nearest_neighbour_rate(vs, matrix):.3f}")
    cs, cd = code_rates(vs)
    print(f"  view codes: same place same code {cs:.3f}, different places different code {cd:.3f}")
    print()
    office = load(args.office)
    ovs = visits(office, renders, args.noise_xy, args.seed + 100)
    oscores, osame, omatrix = pair_scores(ovs)
    om, od = rates(oscores, osame, threshold)
    print(f"{office.name}: {len(office.truth.places)} places x {renders} renders at the aces threshold "
          f"{threshold:.3f}:")
    print(f"  two visits of one place match      {om:.3f}  ({int(osame.sum())} pairs)")
    print(f"  two different places do not match  {od:.3f}  ({int((~osame).sum())} pairs)")
    print(f"  nearest neighbour is the same place {nearest_neighbour_rate(ovs, omatrix):.3f}")
    cs, cd = code_rates(ovs)
    print(f"  view codes: same place same code {cs:.3f}, different places different code {cd:.3f}")
    print()
    brightness_check(aces)
    if not args.quick:
        print()
        travel_events(aces)
    return 0


if __name__ == "__main__":
    sys.exit(main())
