"""Panoramic camera and wall appearance: geometry, determinism, brightness, speed,
and radial-edge place recognition on rendered worlds (paper 002)."""
import math

import numpy as np
import pytest

from perception.angles import angle_diff
from perception.panorama import column_to_bearing, radial_bearings, radial_edges
from perception.radial import image_signature, similarity
from perception.travel_events import edge_events
from sim.appearance import Appearance, surfaces_of
from sim.camera import Camera, CameraConfig, cast_panorama, column_bearings, main
from sim.geometry import Pose, cast_fan, polygon_edges, rectangle, regular_polygon, union_boundary
from sim.world import World
from sim.worlds import load

QUIET = CameraConfig(noise=0.0)


def wall_ahead_world(distance: float = 4.0) -> World:
    """A long wall across the +x axis at ``distance`` m, closed behind by a box."""
    return World("wall", union_boundary([rectangle(-6.0, -30.0, distance, 30.0)]), Pose(0.0, 0.0, 0.0))


def intensity_jumps(column: np.ndarray) -> np.ndarray:
    """Rows (between r and r+1: returns r + 0.5) of the two largest vertical jumps in a grey column."""
    grey = column.astype(float).mean(axis=1)
    jumps = np.abs(np.diff(grey))
    return np.sort(np.argsort(-jumps)[:2]) + 0.5


def test_column_bearings_centre_ahead_left_positive():
    b = column_bearings(720)
    assert b[360] == 0.0
    assert b[180] == pytest.approx(math.pi / 2)
    assert b[540] == pytest.approx(-math.pi / 2)
    assert b[0] == pytest.approx(math.pi)
    # perception uses the same rule
    assert np.allclose(column_to_bearing(np.arange(1, 720), 720), b[1:])


def wall_rows(config: CameraConfig, distance: float) -> tuple[float, float]:
    """Image rows (fractional, top edge of the image = 0) of the top and the bottom of a wall
    at horizontal ``distance`` metres, by the pinhole model: the expected geometry."""
    f, h = config.focal, config.height / 2.0
    return (h - f * (config.wall_height - config.camera_height) / distance,
            h + f * config.camera_height / distance)


def test_wall_straight_ahead_at_centre_column_with_right_apparent_height():
    d = 4.0
    cam = Camera(wall_ahead_world(d), config=QUIET)
    pano = cam.render((0.0, 0.0, 0.0))
    assert pano.ranges[360] == pytest.approx(d)
    assert pano.ranges[270] == pytest.approx(d / math.cos(math.radians(45.0)))   # 45 deg left
    assert int(np.argmin(pano.ranges[180:541])) + 180 == 360                   # nearest point dead ahead
    top, bottom = wall_rows(QUIET, d)
    assert bottom - top == pytest.approx(QUIET.focal * QUIET.wall_height / d)
    found = intensity_jumps(pano.image[:, 360])
    assert found[0] == pytest.approx(top, abs=1.0)
    assert found[1] == pytest.approx(bottom, abs=1.0)


def test_turning_the_camera_shifts_the_image_by_columns():
    world = load("tmaze")
    cam = Camera(world, config=QUIET)
    a = cam.render((0.0, 5.0, 0.0)).image
    b = cam.render((0.0, 5.0, math.radians(45.0))).image      # turned 45 deg left = 90 columns
    assert np.mean(np.abs(np.roll(b, -90, axis=1).astype(int) - a.astype(int)) > 2) < 0.01


def test_cast_panorama_agrees_with_geometry_cast_fan():
    world = load("aces")
    for x, y, th in [(-20.0, 20.0, 0.0), (0.3, -0.2, 1.0), (15.0, 0.1, -2.0)]:
        start = th + column_bearings(720)[-1]
        r, seg, u = cast_panorama((x, y), start, 2 * math.pi / 720, 720, world.walls, 60.0)
        ref = cast_fan((x, y), start, 2 * math.pi / 720, 720, world.walls, 60.0)
        assert np.allclose(r, ref)
        assert np.all(seg >= 0) and np.all((u >= 0) & (u <= 1))
        w = world.walls[seg]
        hit = w[:, :2] + u[:, None] * (w[:, 2:] - w[:, :2])
        ang = start + np.arange(720) * 2 * math.pi / 720
        assert np.allclose(hit, np.stack([x + r * np.cos(ang), y + r * np.sin(ang)], axis=1), atol=1e-6)


def test_cast_panorama_rejects_a_partial_fan():
    with pytest.raises(ValueError, match="full circle"):
        cast_panorama((0, 0), 0.0, 0.01, 100, np.zeros((1, 4)), 10.0)


def test_same_seed_same_images_other_seed_other_appearance():
    world = load("aces")
    pose = (-20.0, 20.0, 0.4)
    a = Camera(world, seed=7).render(pose).image
    b = Camera(world, seed=7).render(pose).image
    c = Camera(world, seed=8).render(pose).image
    assert np.array_equal(a, b)
    assert not np.array_equal(a, c)
    one, two = Appearance.for_world(world, 3), Appearance.for_world(world, 3)
    assert one.decorations == two.decorations and np.array_equal(one.colours, two.colours)


def test_brightness_changes_intensities_not_edges():
    world = load("aces")
    cam = Camera(world, seed=2)
    pose = (0.0, 20.0, 0.9)
    base = cam.render(pose)
    dark = cam.render(pose, brightness=0.6)
    bright = cam.render(pose, brightness=1.4)
    assert dark.image.mean() < 0.7 * base.image.mean()
    assert bright.image.mean() > 1.2 * base.image.mean()
    edges = radial_bearings(base.image)
    for other in (dark, bright):
        found = radial_bearings(other.image)
        near = np.min(angle_diff(edges[:, None], found[None, :]), axis=1)
        assert np.mean(near <= math.radians(1.0)) >= 0.9
        assert abs(len(found) - len(edges)) <= max(2, len(edges) // 10)


def test_noise_is_gaussian_with_the_configured_sigma():
    world = wall_ahead_world()
    clean = Camera(world, config=QUIET).render((0, 0, 0)).image.astype(float)
    noisy = Camera(world, config=CameraConfig(noise=3.0), seed=0).render((0, 0, 0)).image.astype(float)
    assert np.std(noisy - clean) == pytest.approx(3.0, rel=0.1)


def test_bad_camera_settings_raise():
    world = wall_ahead_world()
    with pytest.raises(ValueError, match="camera height"):
        Camera(world, config=CameraConfig(camera_height=3.0))
    with pytest.raises(ValueError, match="brightness"):
        Camera(world).render((0, 0, 0), brightness=-1.0)


def test_surfaces_join_collinear_pieces_and_round_walls():
    pieces = np.array([[0, 0, 2, 0], [1.5, 0, 4, 0], [4, 0, 6, 0], [6, 0, 6, 3]], dtype=float)
    surface, s_start, s_step, lengths = surfaces_of(pieces, math.radians(20))
    assert surface[0] == surface[1] == surface[2] != surface[3]
    assert s_start[1] == pytest.approx(1.5) and s_start[2] == pytest.approx(4.0)
    assert lengths[surface[0]] == pytest.approx(6.0)
    ring = polygon_edges(regular_polygon(0, 0, 4.0, 48))
    surface, _, s_step, lengths = surfaces_of(ring, math.radians(20))
    assert len(set(surface.tolist())) == 1
    assert lengths[0] == pytest.approx(np.abs(s_step).sum())


def test_decorations_lie_on_their_surfaces():
    world = load("random-office:3:2")
    app = Appearance.for_world(world, seed=4)
    lengths = surfaces_of(world.walls, math.radians(20))[3]
    assert len(app.decorations) > 10
    for d in app.decorations:
        assert 0 <= d.s0 < d.s1 <= lengths[d.surface] + 1e-9
        assert 0 <= d.z0 < d.z1 <= 2.5
    with pytest.raises(ValueError):
        Appearance.for_world(world, door_every=0.0)


def test_main_writes_a_png(tmp_path):
    out = tmp_path / "aces.png"
    assert main(["aces", str(out), "--place", "4"]) == 0
    data = out.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n"


def place_visits(world, renders: int, seed: int, noise_xy: float = 0.1):
    cam = Camera(world, seed=seed)
    rng = np.random.default_rng(seed)
    out = []
    for p in world.truth.places:
        for _ in range(renders):
            pose = (p.x + rng.normal(0, noise_xy), p.y + rng.normal(0, noise_xy), rng.uniform(-math.pi, math.pi))
            out.append((p.id, image_signature(cam.render(pose).image)))
    return out


def test_same_place_matches_different_places_do_not_on_a_tiny_world():
    visits = place_visits(load("tmaze"), renders=3, seed=1)
    threshold = 0.6   # chosen on aces by benchmarks/bench_camera.py
    same, diff = [], []
    for i, (pa, sa) in enumerate(visits):
        for pb, sb in visits[i + 1:]:
            (same if pa == pb else diff).append(similarity(sa, sb))
    assert np.mean(np.array(same) >= threshold) >= 0.9
    assert np.mean(np.array(diff) < threshold) >= 0.9
    # and the most similar other visit is of the same place
    for i, (pa, sa) in enumerate(visits):
        scores = [similarity(sa, sb) if j != i else -1 for j, (_, sb) in enumerate(visits)]
        assert visits[int(np.argmax(scores))][0] == pa


def doorway_world() -> World:
    """Two 4 m rooms joined by a 1 m doorway in a 0.2 m thick wall at x = 0."""
    return World("doorway", union_boundary([rectangle(-4.1, -2.0, -0.1, 2.0), rectangle(0.1, -2.0, 4.1, 2.0),
                                            rectangle(-0.2, -0.5, 0.2, 0.5)]), Pose(-3.0, 0.0, 0.0))


def test_passing_a_doorway_gives_an_opposite_event_at_the_door():
    cam = Camera(doorway_world(), seed=0)
    xs = np.arange(-1.0, 1.001, 0.02)
    frames = [radial_edges(cam.render((x, 0.0, 0.0)).image) for x in xs]
    events = edge_events(frames)
    opposite = [xs[e.frame] for e in events if e.kind == "opposite"]
    assert opposite, "no 180-degree event passing the doorway"
    assert all(abs(x) <= 0.4 for x in opposite)          # only around the door (wall faces at x = -0.1, 0.1)
    assert min(abs(abs(x) - 0.1) for x in opposite) <= 0.05
    kinds = {e.kind for e in events}
    assert {"appear", "vanish"} <= kinds                  # posts and far corners occlude and reappear
