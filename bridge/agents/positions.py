"""Where the visits stood, as evidence against merging far-apart visits
(extension P, ``asp/position.lp``, its rule P1 only).

The abducer's preferred map is the one with the fewest places. On a large
office many junctions have the same star (four ways, or three the same way
round), and A6 (lengths within 1 m or 25 %) and A7 (headings within 30
degrees plus 10 per square root of the travels between) let a travel arrive
at an old place that stands tens of metres from where the robot is: on
develop ``random-office:5:3003`` the visit at a T junction 14 m south of
another was put at a T 27 m (odometry) to the north-east, the map closed
with 16 places for 22, unique, and said done.

The robot's odometry says more: two visits whose centres lie further apart
than a place neighbourhood, plus what odometry may have drifted over the
path driven between them, were not at one place. The explorer gives each
visit its star centre as a ``position`` fact (odometry frame, cm) and sets
the constants below, so that P1 keeps such visits apart. P2 (a revisit
where the robot stood before must be recognised) is made inert
(``pos_near`` 0): the explorer's revisits come from the map, never forced by
position.

The drift allowance is per mille of the path driven, in proportion to the
simulated odometry's heading drift (rad per square root of a metre; the
robot knows its own odometry's specification, never the world's truth).
"""
from __future__ import annotations

from sim.noise import SimNoise

#: The explorer gives the abducer its visits' positions and P1 (switch; see
#: the module docstring; off: every map is the SPEC's without positions).
#: OFF (session 10, develop offices): the odometry drift of a true revisit
#: (up to 57 per mille of the path beyond 4 m, on the six develop runs of
#: sizes 5-6) and of ``5:3003``'s false merge (100 per mille) are too close
#: for one linear allowance to be safe; tried at 80 per mille on ``5:3003``
#: it kept the false merge apart, took another route and met a star read two
#: ways (a trace split at visit 39; 36 places for 22 when stopped by hand).
#: :mod:`bridge.agents.cycles` checks merges by local measurements instead.
POSITIONS = False
#: cm: visits further apart than this (plus the drift allowance) are two
#: places (position.lp's default: no place neighbourhood is that wide).
POS_FAR_CM = 400
#: Per mille of the path driven between two visits, per 0.01 rad/sqrt(m) of
#: heading drift: the drift allowance of P1 (see :func:`position_consts`).
POS_DRIFT_PER_CENTIRAD = 80
#: The largest drift allowance position.lp takes (per mille).
POS_DRIFT_MAX = 1000


def position_consts(noise: SimNoise | None) -> dict[str, int]:
    """The abducer constants for P1 with the robot's odometry: position on,
    P2 inert, the drift allowance POS_DRIFT_PER_CENTIRAD per mille for each
    0.01 rad/sqrt(m) of ``noise.odometry_drift`` (default: the landed noise)."""
    drift = (noise or SimNoise()).odometry_drift
    per_mille = min(POS_DRIFT_MAX, round(POS_DRIFT_PER_CENTIRAD * drift / 0.01))
    return {"position": 1, "pos_far": POS_FAR_CM, "pos_near": 0, "pos_drift": per_mille}

