"""Radial edges, rotation-invariant signatures, travel events and view codes (paper 002),
on synthetic panoramas (numpy arrays only; no simulator)."""
import math

import numpy as np
import pytest

from perception.angles import angle_diff
from perception.panorama import (
    TABLE1_KERNEL,
    RadialConfig,
    column_to_bearing,
    edge_image,
    radial_bearings,
    radial_edges,
)
from perception.radial import image_signature, match, signature, similarity, view_code
from perception.travel_events import edge_events, track_edges

W, H = 720, 120
STEP = 2 * math.pi / W


def corner_panorama(corners=(100, 250, 400, 610), heights=None, seed=0) -> np.ndarray:
    """A synthetic unwrapped panorama: ceiling, floor and wall panels whose brightness
    changes at the ``corners`` columns (vertical wall corners), with mild noise."""
    rng = np.random.default_rng(seed)
    img = np.zeros((H, W, 3), dtype=float)
    levels = [150, 200, 120, 180, 90, 210]
    bounds = list(corners) + [W + corners[0]]
    for i, (a, b) in enumerate(zip(bounds[:-1], bounds[1:])):
        cols = np.arange(a, b) % W
        img[20:100, cols] = levels[i % len(levels)]
    if len(corners) % 2 == 1:    # keep the panel before the first corner distinct from the one after the last
        img[20:100, np.arange(bounds[-2], bounds[-1]) % W] = 60
    img[:20] = 230     # ceiling
    img[100:] = 70     # floor
    img += rng.normal(0, 2.0, img.shape)
    return np.clip(img, 0, 255).astype(np.uint8)


def test_table1_kernel_is_the_papers():
    assert TABLE1_KERNEL.shape == (5, 5)
    assert TABLE1_KERNEL[2, 2] == 0 and TABLE1_KERNEL.sum() == 40
    assert np.array_equal(TABLE1_KERNEL, TABLE1_KERNEL.T) and np.array_equal(TABLE1_KERNEL, TABLE1_KERNEL[::-1])


def test_column_bearings():
    assert column_to_bearing(360, W) == 0.0
    assert column_to_bearing(180, W) == pytest.approx(math.pi / 2)


def test_radial_edges_found_at_known_wall_corners():
    corners = (100, 250, 400, 610)
    edges = radial_edges(corner_panorama(corners))
    assert len(edges) == len(corners)
    # a brightness step between columns c-1 and c lies at column c - 0.5
    expected = column_to_bearing(np.array(corners) - 0.5, W)
    for e in edges:
        assert np.min(angle_diff(e.bearing, expected)) <= math.radians(0.75)
        assert e.length >= 0.5 and e.top >= 15 and e.bottom <= 104


def test_edge_on_the_seam_behind_is_found_once():
    edges = radial_bearings(corner_panorama((0, 200, 500)))
    assert len(edges) == 3
    assert np.min(angle_diff(edges, math.pi)) <= math.radians(0.75)


def test_short_vertical_edges_and_horizontal_edges_are_not_radial():
    img = np.full((H, W), 140, dtype=np.uint8)
    img[:20] = 230
    img[100:] = 60                    # long horizontal edges (wall top and bottom)
    img[50:70, 300:360] = 40          # a 20-row patch: vertical sides shorter than the 30-row minimum
    img[10:110, 500:520] = 220        # a 100-row bar: two radial edges
    found = radial_bearings(img)
    assert len(found) == 2
    assert np.all(angle_diff(found[:, None], column_to_bearing(np.array([500, 520]) - 0.5, W)).min(axis=1)
                  <= math.radians(0.75))
    # the minimal length scales with the image height (paper: 60 px of its image)
    assert RadialConfig().min_pixels(120) == 30.0 and RadialConfig().min_pixels(240) == 60.0


def test_vertical_edge_image_ignores_horizontal_structure():
    img = np.full((H, W), 120, dtype=np.uint8)
    img[60:] = 200
    assert edge_image(img).sum() == 0


def test_brightness_gain_does_not_change_edges():
    img = corner_panorama()
    dim = (img.astype(float) * 0.5).astype(np.uint8)
    assert np.allclose(radial_bearings(img), radial_bearings(dim), atol=math.radians(0.5))


def test_signature_invariant_to_cyclic_shifts():
    img = corner_panorama((40, 130, 250, 400, 455, 610))
    sig = image_signature(img)
    for shift in (1, 37, 180, 359, 500):
        other = image_signature(np.roll(img, shift, axis=1))
        assert other.count == sig.count
        # the same circular sequence of gaps, from some starting edge
        assert any(np.allclose(np.roll(other.gaps, k), sig.gaps, atol=math.radians(0.3))
                   for k in range(sig.count))
        assert np.allclose(other.spectrum, sig.spectrum, atol=0.02)
        m = match(sig, other)
        assert m.score == pytest.approx(1.0, abs=0.02)
        # rolling right by `shift` columns turns bearings clockwise: other = sig - shift * STEP
        assert angle_diff(m.rotation, shift * STEP) <= math.radians(0.5)
        assert view_code(other) == view_code(sig)


def test_similarity_of_rotated_jittered_sets_is_high_of_unrelated_sets_low():
    rng = np.random.default_rng(3)
    base = rng.uniform(-math.pi, math.pi, 12)
    lengths = rng.uniform(0.3, 1.0, 12)
    turned = base + 1.234 + rng.normal(0, math.radians(1.0), 12)
    assert similarity(signature(base, lengths=lengths), signature(turned, lengths=lengths)) >= 0.9
    unrelated = rng.uniform(-math.pi, math.pi, 12)
    assert similarity(signature(base, lengths=lengths), signature(unrelated, lengths=lengths)) < 0.6
    # one extra edge and one missing edge cost a little, not everything
    edited = np.concatenate([turned[1:], [turned[0] + 0.4]])
    assert similarity(signature(base, lengths=lengths),
                      signature(edited, lengths=np.concatenate([lengths[1:], [lengths[0]]]))) >= 0.75


def test_empty_signatures():
    empty = signature(np.zeros(0))
    some = signature(np.array([0.1, 1.0]))
    assert similarity(empty, empty) == 1.0
    assert similarity(empty, some) == 0.0
    assert view_code(empty) == "r0"
    with pytest.raises(ValueError):
        signature(np.array([0.0, 1.0]), lengths=[1.0])


def test_bad_images_raise():
    with pytest.raises(ValueError, match="image"):
        radial_edges(np.zeros((10,)))
    with pytest.raises(ValueError, match="too small"):
        radial_edges(np.zeros((3, 100), dtype=np.uint8))


def test_tracks_follow_moving_edges():
    frames = [[0.0, 1.0], [0.02, 1.03], [0.04, 1.06, 2.5]]
    ids = track_edges(frames)
    assert ids[0].tolist() == [0, 1] and ids[1].tolist() == [0, 1] and ids[2].tolist() == [0, 1, 2]


def test_events_appear_vanish_and_opposite():
    n = 12
    frames = []
    for k in range(n):
        left = math.radians(80 + 2 * k)          # abeam, sweeping back as the robot moves on
        right = math.radians(-80 - 2 * k)        # the other side: exactly 180 deg from `left` at k = 5
        b = [left, right, math.radians(10)]
        if k >= 5:
            b.append(math.radians(-30))          # an edge exits from occlusion at frame 5
        if k < 8:
            b.append(math.radians(150))          # one gets occluded at frame 8
        frames.append(b)
    events = edge_events(frames)
    kinds = [(e.frame, e.kind) for e in events]
    assert (5, "appear") in kinds
    assert (8, "vanish") in kinds
    opp = [e for e in events if e.kind == "opposite"]
    assert len(opp) == 1 and opp[0].frame == 5
    # the corridor's far-ahead edge is never an event, nor is the 1-frame flicker below
    flicker = [f + ([math.radians(-60)] if k == 3 else []) for k, f in enumerate(frames)]
    def occlusions(evs):
        return [(e.frame, e.kind, e.bearings) for e in evs if e.kind in ("appear", "vanish")]
    assert occlusions(edge_events(flicker)) == occlusions(events) == [
        (5, "appear", (math.radians(-30),)), (8, "vanish", (math.radians(150),))]


def test_two_pairs_at_once_are_a_double_opposite():
    # pair A (80+3k, -86-3k) and pair B (95+3k, -70-3k) are 166+6k and 165+6k degrees
    # apart: both pass through 180 between frames 2 and 3
    frames = [[math.radians(v) for v in (80 + 3 * k, -86 - 3 * k, 95 + 3 * k, -70 - 3 * k)] for k in range(6)]
    events = edge_events(frames)
    double = [e for e in events if e.kind == "double-opposite"]
    assert [e.frame for e in double] == [3]
    assert {e.tracks for e in events if e.kind == "opposite" and e.frame == 3} == {(0, 1), (2, 3)}
