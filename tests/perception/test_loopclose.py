"""Loop closure after scan matching (perception.scanmatch step 6, perception.posegraph)."""
import math

import numpy as np

from perception.drift import Drift, drifted
from perception.posegraph import Edges, relax
from perception.scanmatch import MatchConfig, match_poses
from tests.perception import synthetic as syn

RING = syn.World([(-6, -6, 6, -3), (-6, 3, 6, 6), (-6, -6, -3, 6), (3, -6, 6, 6)], extent=(-8, -8, 8, 8))
AROUND = [(-4.5, -4.5), (4.5, -4.5), (4.5, 4.5), (-4.5, 4.5), (-4.5, -4.5), (1.5, -4.5)]   # once round, and on
OFF = MatchConfig(trust_m=-1.0, trust_deg=-1.0)
ON = OFF._replace(loop_close=True)


def _run(waypoints, config):
    truth = syn.drive(RING, waypoints, step=0.3, n_beams=180, max_range=10.0, fov=math.pi)
    noisy = drifted(truth, Drift(heading_deg_per_m=1.5, length_scale=1.05, noise_deg_per_m=1.0, seed=3))
    poses, _ = match_poses([r.pose for r in noisy], [r.scan for r in noisy], config)
    true = np.array([r.pose for r in truth])
    return poses, true, np.array([r.pose for r in noisy])


def test_a_drifting_loop_is_closed():
    off, true, noisy = _run(AROUND, OFF)
    on, _, _ = _run(AROUND, ON)
    err = {name: np.hypot(*(p[:, :2] - true[:, :2]).T) for name, p in (("odometry", noisy), ("off", off), ("on", on))}
    print({k: (round(float(v.mean()), 3), round(float(v[-1]), 3)) for k, v in err.items()})
    assert err["odometry"][-1] > 1.0                       # the drift is large
    assert err["on"][-1] < 0.5 * err["off"][-1]            # closing the loop shrinks the end error
    assert err["on"].mean() < err["off"].mean()
    again, _, _ = _run(AROUND, ON)
    assert np.array_equal(again, on)                       # deterministic


def test_without_a_loop_nothing_changes():
    three_sides = AROUND[:4]                               # never back near an earlier place
    off, _, _ = _run(three_sides, OFF)
    on, _, _ = _run(three_sides, ON)
    assert np.array_equal(on, off)


def test_relaxing_spreads_a_loop_error_along_the_chain():
    # four unit steps round a square, odometry says each turn is 80 degrees; a loop edge says 4 == 0
    z = np.array([[1.0, 0.0, math.radians(80)]] * 4)
    poses = [np.zeros(3)]
    for step in z:
        c, s = math.cos(poses[-1][2]), math.sin(poses[-1][2])
        poses.append(poses[-1] + [c * step[0] - s * step[1], s * step[0] + c * step[1], step[2]])
    poses = np.array(poses)
    chain_info = np.array([[100.0, 100.0, 10.0]] * 4)     # turns are the uncertain part
    edges = Edges(np.array([0, 1, 2, 3, 0]), np.array([1, 2, 3, 4, 4]),
                  np.vstack([z, np.zeros(3)]), np.vstack([chain_info, [1e4, 1e4, 1e4]]))
    out = relax(poses, edges)
    assert math.hypot(*poses[4, :2]) > 0.3                 # the odometry does not close
    assert math.hypot(*out[4, :2]) < 0.01 and abs(out[4, 2]) < 0.01   # relaxed: it does
    assert np.array_equal(out[0], poses[0])                # the first pose is held
    turns = np.degrees(np.diff(out[:, 2]) % (2 * math.pi))
    assert np.allclose(turns, 90.0, atol=1.0)              # each turn takes its share
