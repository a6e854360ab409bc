"""Drifting wheel odometry.

The robot's true motion over each step is split into a forward distance ``ds``
(signed) and a turn ``dtheta``; odometry integrates noisy copies:

- ``ds'     = ds     + N(0, trans_noise^2 * |ds|)``            (m per sqrt(m))
- ``dtheta' = dtheta + N(0, rot_noise^2 * |dtheta| + drift^2 * |ds|)``
  (rad per sqrt(rad), and rad per sqrt(m) of heading drift while driving)

so the error variance grows linearly with distance driven and angle turned
(a random walk, the usual odometry model). The integrated pose is the frame the
facts' ``heading`` is measured in (SPEC section 1): it starts at the robot's
true start pose (or any pose given) and is never reset. Kidnapping the robot
moves it without telling the odometry.

``python -m sim.odometry`` prints drift statistics of a straight 10 m run.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from perception.angles import wrap_angle

from .geometry import Pose


@dataclass(frozen=True)
class OdometryConfig:
    trans_noise: float = 0.02   # m per sqrt(m)
    rot_noise: float = 0.02     # rad per sqrt(rad)
    drift: float = 0.01         # rad per sqrt(m)


class Odometry:
    def __init__(self, start: Pose = Pose(0.0, 0.0, 0.0), config: OdometryConfig = OdometryConfig(),
                 rng: np.random.Generator | None = None):
        self.config = config
        self.rng = rng if rng is not None else np.random.default_rng(0)
        self.pose = Pose(*map(float, start))
        self.distance = 0.0     # odometric path length, m
        self.turned = 0.0       # odometric total rotation, rad

    def update(self, ds: float, dtheta: float) -> Pose:
        """Integrate one step of true motion (forward ``ds`` m, turn ``dtheta`` rad)."""
        c = self.config
        if ds:
            ds += self.rng.normal(0.0, c.trans_noise * math.sqrt(abs(ds)))
        var = c.rot_noise ** 2 * abs(dtheta) + c.drift ** 2 * abs(ds)
        if var > 0:
            dtheta += self.rng.normal(0.0, math.sqrt(var))
        x, y, th = self.pose
        mid = th + dtheta / 2                     # midpoint integration of an arc
        self.pose = Pose(x + ds * math.cos(mid), y + ds * math.sin(mid), float(wrap_angle(th + dtheta)))
        self.distance += abs(ds)
        self.turned += abs(dtheta)
        return self.pose


def main(argv: list[str] | None = None) -> int:
    errs = []
    for seed in range(200):
        odo = Odometry(rng=np.random.default_rng(seed))
        for _ in range(100):
            odo.update(0.1, 0.0)
        errs.append((odo.pose.x - 10.0, odo.pose.y, math.degrees(odo.pose.theta)))
    e = np.array(errs)
    print("10 m straight, 200 runs: std x %.3f m, y %.3f m, heading %.2f deg" % tuple(e.std(axis=0)))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
