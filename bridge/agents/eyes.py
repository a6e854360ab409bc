"""The optional panoramic camera of the explorers: ``looks_same`` /
``looks_different`` facts (extension A9) for each visit against earlier ones."""
from __future__ import annotations

from bridge.facts.appearance import EXPLORE_CONFIG, AppearanceTracker
from bridge.facts.schema import Observations
from perception.radial import image_signature
from sim.camera import Camera

#: ``--appearance`` choices and the value of the encoding's ``appearance`` constant.
APPEARANCE_MODES = {"off": 0, "hard": 1, "soft": 2}


def appearance_consts(appearance: str) -> dict[str, int] | None:
    """The abducer constants for an ``--appearance`` mode (None: the encoding's
    default, which with no appearance facts changes nothing); ValueError names
    a bad mode."""
    if appearance not in APPEARANCE_MODES:
        raise ValueError(f"appearance must be one of {', '.join(APPEARANCE_MODES)}, not {appearance!r}")
    return None if appearance == "off" else {"appearance": APPEARANCE_MODES[appearance]}


def panorama_signature(camera, pose: tuple[float, float, float]):
    """The radial-edge signature (:mod:`perception.radial`) of the panorama
    ``camera`` (a :class:`sim.camera.Camera`) renders at the true ``pose``
    (x, y m, theta rad)."""
    return image_signature(camera.render(tuple(pose)).image)


class Eyes:
    """The optional panoramic camera: looks_same / looks_different facts
    (extension A9, docs/SPEC-extensions.md) for each visit against earlier ones.
    One camera and one tracker serve a whole team: the world's appearance is
    drawn from ``seed`` once, and visits arrive in one numbering."""

    def __init__(self, world, seed: int) -> None:
        self.camera = Camera(world, seed=seed)     # the world's appearance drawn from seed
        self.tracker = AppearanceTracker(EXPLORE_CONFIG)

    def look(self, visit: int, star_size: int, pose: tuple[float, float, float],
             facts: Observations) -> None:
        """Render at the true ``pose`` (x, y m, theta rad) and add the visit's
        appearance facts with earlier visits to ``facts``."""
        found = self.tracker.add(visit, star_size, panorama_signature(self.camera, pose))
        facts.looks_same.extend(found.same)
        facts.looks_different.extend(found.different)
