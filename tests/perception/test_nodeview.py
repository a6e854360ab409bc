"""SIFT views of free-beam nodes (perception/nodeview.py) on synthetic textures: smooth random
blob patterns drawn with numpy. Shifted, rotated and brightened copies of one pattern must
match; unrelated patterns must not; nodes match up to the heading of arrival."""
from __future__ import annotations

import math

import cv2
import numpy as np
import pytest

from perception.nodeview import (
    NodeDescription,
    describe_node,
    describe_view,
    match_nodes,
    match_views,
    to_grey,
    view_along,
    view_similarity,
)


def texture(seed: int, height: int = 120, width: int = 200) -> np.ndarray:
    """A uint8 blob texture: uniform noise on a grid 5x coarser, upsampled and smoothed."""
    rng = np.random.default_rng(seed)
    coarse = rng.random((height // 5, width // 5)).astype(np.float32)
    image = cv2.GaussianBlur(cv2.resize(coarse, (width, height), interpolation=cv2.INTER_CUBIC), (0, 0), 1.0)
    image = (image - image.min()) / (image.max() - image.min())
    return (image * 255.0).astype(np.uint8)


def rotated(image: np.ndarray, degrees: float) -> np.ndarray:
    h, w = image.shape[:2]
    m = cv2.getRotationMatrix2D((w / 2.0, h / 2.0), degrees, 1.0)
    return cv2.warpAffine(image, m, (w, h), borderMode=cv2.BORDER_REFLECT)


@pytest.fixture(scope="module")
def reference():
    return describe_view(texture(1)[:, :160])


@pytest.mark.parametrize("change", ["shift", "rotate", "brighten"])
def test_changed_copies_of_a_view_match(reference, change):
    base = texture(1)
    image = {"shift": base[:, 20:180],
             "rotate": rotated(base[:, :160], 15.0),
             "brighten": np.clip(base[:, :160] * 0.7 + 30.0, 0, 255).astype(np.uint8)}[change]
    copy = describe_view(image)
    assert match_views(reference, copy) >= 50
    assert view_similarity(reference, copy) > 0.5


def test_unrelated_views_do_not_match(reference):
    for seed in (2, 3, 4):
        other = describe_view(texture(seed)[:, :160])
        assert len(other.descriptors) > 100  # textured, yet
        assert match_views(reference, other) < 8
        assert view_similarity(reference, other) < 0.05


def test_blank_views_have_no_features_and_no_similarity():
    blank = describe_view(np.full((60, 80), 128, np.uint8))
    assert blank.descriptors.shape == (0, 128) and blank.keypoints.shape == (0, 4)
    assert view_similarity(blank, blank) == 0.0


def panorama(seed: int, width: int = 720, height: int = 120) -> np.ndarray:
    """A 360-degree panorama whose texture repeats nowhere."""
    return np.hstack([texture(seed * 10 + k, height, width // 4) for k in range(4)])


def node_at(pano: np.ndarray, heading: float, openings_world: list[float]) -> NodeDescription:
    """Views along openings given in the world frame, seen by a robot at ``heading`` (robot
    frame directions; the panorama's column 0 looks along the robot's heading)."""
    rolled = np.roll(pano, int(round(heading / (2 * math.pi) * pano.shape[1])), axis=1)
    directions = [o - heading for o in openings_world]
    return describe_node([view_along(rolled, d) for d in directions], directions)


def test_node_matches_itself_from_any_arrival_heading():
    """Three openings (a T); the second visit arrives turned by 90 degrees, which moves the
    teeth by one: the gear alignment finds it."""
    pano = panorama(1)
    openings = [0.0, math.pi / 2, math.pi]
    first = node_at(pano, 0.0, openings)
    again = node_at(pano, math.pi / 2, openings)
    match = match_nodes(first, again)
    assert match.same and match.engaged == 3 and match.score > 0.5
    assert match.shift == 2  # first's view at 0 rad is again's view at -90 rad, its third tooth from 0
    elsewhere = node_at(panorama(2), 0.0, openings)
    other = match_nodes(first, elsewhere)
    assert not other.same and other.engaged == 0 and other.score < 0.05


def test_nodes_with_different_numbers_of_views_are_not_the_same():
    pano = panorama(1)
    t_node = node_at(pano, 0.0, [0.0, math.pi / 2, math.pi])
    corner = node_at(pano, 0.0, [0.0, math.pi / 2])
    match = match_nodes(t_node, corner)
    assert not match.same and match.engaged == 2


def test_view_along_wraps_the_seam_and_follows_the_column_convention():
    pano = np.tile(np.arange(360, dtype=np.int32), (4, 1))  # column c looks along -c degrees
    cut = view_along(pano, math.radians(-10.0), fov=math.radians(40.0))
    assert cut.shape == (4, 40) and cut[0, 0] == 350 and cut[0, -1] == 29
    ccw = view_along(pano, math.radians(90.0), fov=math.radians(10.0), clockwise=False)
    assert list(ccw[0]) == list(range(85, 95))


def test_bad_images_and_inputs_are_rejected():
    with pytest.raises(ValueError, match="H x W"):
        to_grey(np.zeros((4, 4, 4, 4)))
    with pytest.raises(ValueError, match="dtype"):
        to_grey(np.zeros((20, 20), np.int64))
    with pytest.raises(ValueError, match="one image per"):
        describe_node([texture(1)], [0.0, 1.0])
    with pytest.raises(ValueError, match="fov"):
        view_along(texture(1), 0.0, fov=0.0)
