"""The simulator's noise knobs in one place: what a sweep varies.

:class:`SimNoise` holds four knobs, each defaulting to the simulator's
standing behaviour (so ``Robot(world, **SimNoise().robot_kwargs())`` is the
same robot as ``Robot(world)``, draw for draw):

- ``odometry_drift``: heading drift while driving, rad per sqrt(m)
  (:class:`sim.odometry.OdometryConfig` ``drift``; default 0.01);
- ``range_noise``: Gaussian sigma of each laser range, m
  (:class:`sim.lidar.LidarConfig` ``noise``; default 0.01);
- ``drop_scans``: probability that a scan is lost and the previous one kept
  (``LidarConfig.drop``; default 0);
- ``stop_error``: sigma (m) of how far a robot told to stop coasts on
  (``Robot(stop_error=...)``, :meth:`sim.robot.Robot.halt`; default 0).

``SimNoise.parse("range_noise=0.05,drop_scans=0.1")`` reads the
``KEY=VALUE`` form the command lines and the sweep use.
"""
from __future__ import annotations

import dataclasses
from dataclasses import dataclass

from .lidar import LidarConfig
from .odometry import OdometryConfig


@dataclass(frozen=True)
class SimNoise:
    """Noise levels of a simulated robot (units in the module text)."""

    odometry_drift: float = OdometryConfig.drift
    range_noise: float = LidarConfig.noise
    drop_scans: float = LidarConfig.drop
    stop_error: float = 0.0

    def __post_init__(self) -> None:
        for f in dataclasses.fields(self):
            value = getattr(self, f.name)
            if not value >= 0.0:
                raise ValueError(f"noise {f.name}: must be >= 0, got {value!r}")
        if self.drop_scans >= 1.0:
            raise ValueError(f"noise drop_scans: a probability below 1, got {self.drop_scans!r}")

    def robot_kwargs(self) -> dict:
        """Keyword arguments for :class:`sim.robot.Robot` with these levels."""
        return {"lidar": LidarConfig(noise=self.range_noise, drop=self.drop_scans),
                "odometry": OdometryConfig(drift=self.odometry_drift),
                "stop_error": self.stop_error}

    def changed(self) -> dict[str, float]:
        """The knobs that differ from the defaults (name -> value)."""
        base = SimNoise()
        return {f.name: getattr(self, f.name) for f in dataclasses.fields(self)
                if getattr(self, f.name) != getattr(base, f.name)}

    def label(self) -> str:
        """``default`` or ``key=value,...`` of the changed knobs (parse() reads it back)."""
        changed = self.changed()
        return ",".join(f"{k}={v:g}" for k, v in changed.items()) or "default"

    @classmethod
    def parse(cls, text: str) -> "SimNoise":
        """``default`` or ``key=value[,key=value...]`` (keys: the field names,
        dashes allowed); ValueError names what is wrong."""
        text = text.strip()
        if text in ("", "default"):
            return cls()
        names = {f.name for f in dataclasses.fields(cls)}
        values: dict[str, float] = {}
        for item in text.split(","):
            key, sep, value = item.partition("=")
            key = key.strip().replace("-", "_")
            if not sep or key not in names:
                raise ValueError(f"noise {item!r}: want KEY=VALUE with KEY one of {', '.join(sorted(names))}")
            try:
                values[key] = float(value)
            except ValueError:
                raise ValueError(f"noise {item!r}: {value!r} is not a number") from None
        return cls(**values)
