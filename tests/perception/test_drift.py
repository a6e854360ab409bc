"""perception.drift: seeded odometry drift added to a log (a develop proxy for raw odometry)."""
import math

from perception.drift import Drift, drifted
from tests.perception import synthetic as syn


def _square():
    world = syn.two_tees()
    return syn.drive(world, [(-4.0, -8.0), (-4.0, 0.0), (4.0, 0.0), (4.0, -8.0)], step=0.5, n_beams=8)


def test_no_drift_keeps_the_poses():
    records = _square()
    same = drifted(records, Drift(heading_deg_per_m=0.0, length_scale=1.0, noise_deg_per_m=0.0))
    for a, b in zip(records, same):
        assert math.dist(a.pose[:2], b.pose[:2]) < 1e-9 and abs(a.pose.theta - b.pose.theta) < 1e-9
        assert a.scan is b.scan


def test_drift_grows_with_the_path_and_is_the_same_for_one_seed():
    records = _square()
    a = drifted(records, Drift(seed=3))
    assert [r.pose for r in a] == [r.pose for r in drifted(records, Drift(seed=3))]
    assert [r.pose for r in a] != [r.pose for r in drifted(records, Drift(seed=4))]
    bias = drifted(records, Drift(heading_deg_per_m=1.0, length_scale=1.1, noise_deg_per_m=0.0))
    errors = [math.dist(r.pose[:2], b.pose[:2]) for r, b in zip(records, bias)]
    assert errors[0] == 0.0 and errors[-1] > errors[len(errors) // 2] > 0.1
    # a pure length scale stretches the first straight leg by its factor
    scaled = drifted(records, Drift(heading_deg_per_m=0.0, length_scale=1.1, noise_deg_per_m=0.0))
    assert abs(scaled[16].pose.y - (-8.0 + 1.1 * 8.0)) < 1e-6
