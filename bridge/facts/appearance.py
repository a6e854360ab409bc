"""Appearance facts for the LPM mode (extension A9): "looks the same" from panoramas.

The abducer's local topology cannot tell two places with equal stars apart,
and on a symmetric floor such as ACES a second robot's trace, whose odometry
frame is unrelated to the first's, can be merged in as many ways as the floor
has symmetries. A panoramic camera sees what the star does not: wall colours,
doors and posters. This module turns panoramas rendered at visits into the
optional facts of ``docs/SPEC-extensions.md``:

* ``looks_same(U, V)``: the rotation-invariant radial-edge signatures
  (:mod:`perception.radial`) of visits U < V match, score >= ``same_at``;
* ``looks_different(U, V)``: they do not, score < ``different_below``.

Both thresholds default to :data:`MATCH_THRESHOLD` (0.60, the threshold that
``benchmarks/bench_camera.py`` chose on ``aces``: every same-place pair
matched, about 97 % of different-place pairs did not), so every pair gets
exactly one of the two facts; a lower ``different_below`` leaves a margin of
unknown pairs with no fact. Only pairs with the same star size are compared:
A1 already keeps the others apart, and a fact about them would only add
ground atoms.

What the abducer does with the facts is the switch ``appearance`` (0 off,
1 hard: two visits that look different are never one place, 2 soft: a
preference at priority 0; see ``asp/appearance.lp``).

Where the panoramas come from:

* :class:`AppearanceTracker` is the online form: give it each visit's star
  size and signature as the visit arrives; it returns the facts whose later
  visit that is (they travel with it, as ``Observations.for_visit`` does).
* :func:`bridge.synthetic.appearance_runs.run_appearance` renders, for a
  :class:`~bridge.synthetic.graphrun.Run` on a synthetic
  :class:`~bridge.synthetic.graphworld.GraphWorld`, one panorama per visit
  with :class:`sim.camera.Camera` in a simulator world drawn the same way
  (the true place of the visit, with position noise, facing the way the
  robot arrived), and adds the facts to the run's observations.
  :func:`aces_place_map` maps the graph ACES (places ``3*row+col``, row 0 in
  the south, place 0 at (0, 0)) onto the simulator's ACES (places row by row
  from the north-west corner at (-20, 20)).

Deterministic: the camera noise and the position noise are drawn from
generators seeded by the caller's ``seed``, in visit order.
"""
from __future__ import annotations

from typing import NamedTuple, Sequence

from bridge.facts.errors import InputError
from bridge.facts.schema import LooksDifferent, LooksSame, Observations
from perception.radial import SAME_PLACE_SCORE, Signature, match

#: The signature match threshold chosen on ``aces`` by ``benchmarks/bench_camera.py``
#: (one definition: perception's same-place score).
MATCH_THRESHOLD = SAME_PLACE_SCORE


class AppearanceConfig(NamedTuple):
    """When two signatures look the same or different (scores of :func:`perception.radial.match`).

    ``same_at``: a score at least this is ``looks_same``; ``different_below``:
    a score below this is ``looks_different``; between them (when
    ``different_below < same_at``) the pair gets no fact.
    """

    same_at: float = MATCH_THRESHOLD
    different_below: float = MATCH_THRESHOLD

    def check(self) -> "AppearanceConfig":
        """The config itself, or a ValueError when the thresholds overlap or leave 0..1."""
        if not 0.0 <= self.different_below <= self.same_at <= 1.0:
            raise ValueError(f"need 0 <= different_below <= same_at <= 1, got "
                             f"different_below={self.different_below}, same_at={self.same_at}")
        return self


#: Thresholds for robots that stop where perception puts the place centre
#: (0.2-0.5 m off the true centre, so one place's signatures vary): a margin
#: of unknown pairs between 0.42 and 0.65. Chosen on simulated ACES team runs
#: (seed 0 with 2 robots, seed 1 with 3): no visit pair of one place scored
#: below 0.45 and no pair of two places scored 0.65 or more; with the single
#: 0.60 threshold 4 % of the pairs of one place looked different, which hard
#: mode turns into a wrong map. ``benchmarks/bench_team.py --appearance``
#: reports the facts' accuracy on other seeds and worlds.
EXPLORE_CONFIG = AppearanceConfig(same_at=0.65, different_below=0.42)


class AppearanceFacts(NamedTuple):
    """The facts of some visit pairs, each list sorted by (earlier, later)."""

    same: list[LooksSame]
    different: list[LooksDifferent]


def judge(score: float, config: AppearanceConfig = AppearanceConfig()) -> str | None:
    """``"same"``, ``"different"`` or None (the margin) for one match score."""
    if score >= config.same_at:
        return "same"
    if score < config.different_below:
        return "different"
    return None


class AppearanceTracker:
    """Online appearance facts: one visit at a time, facts for its pairs with earlier visits.

    >>> from perception.radial import signature
    >>> t = AppearanceTracker()
    >>> t.add(0, 4, signature([0.0, 1.0, 2.5]))
    AppearanceFacts(same=[], different=[])
    >>> t.add(1, 4, signature([0.4, 1.4, 2.9]))     # the same edges, turned
    AppearanceFacts(same=[LooksSame(earlier=0, later=1)], different=[])
    """

    def __init__(self, config: AppearanceConfig = AppearanceConfig()) -> None:
        self.config = config.check()
        self.signatures: dict[int, Signature] = {}
        self.star_sizes: dict[int, int] = {}
        self.scores: dict[tuple[int, int], float] = {}

    def add(self, visit: int, star_size: int, sig: Signature | None) -> AppearanceFacts:
        """Record visit ``visit`` (``sig`` None: no panorama) and return its facts
        with every earlier visit of the same star size that has a signature."""
        if visit in self.star_sizes:
            raise ValueError(f"visit {visit} was already added")
        if self.star_sizes and visit < max(self.star_sizes):
            raise ValueError(f"visit {visit} added after visit {max(self.star_sizes)}: visits come in order")
        if star_size < 1:
            raise ValueError(f"visit {visit}: star size must be positive, got {star_size}")
        self.star_sizes[visit] = star_size
        same: list[LooksSame] = []
        different: list[LooksDifferent] = []
        if sig is None:
            return AppearanceFacts(same, different)
        for u in sorted(self.signatures):
            if self.star_sizes[u] != star_size:
                continue
            score = match(self.signatures[u], sig).score
            self.scores[(u, visit)] = score
            verdict = judge(score, self.config)
            if verdict == "same":
                same.append(LooksSame(u, visit))
            elif verdict == "different":
                different.append(LooksDifferent(u, visit))
        self.signatures[visit] = sig
        return AppearanceFacts(same, different)


def with_appearance(obs: Observations, facts: AppearanceFacts, *, same: bool = True,
                    different: bool = True) -> Observations:
    """A copy of ``obs`` with the appearance facts added (either kind can be left out)."""
    return Observations(dstates=list(obs.dstates), reverses=list(obs.reverses),
                        travels=list(obs.travels), lengths=list(obs.lengths),
                        headings=list(obs.headings),
                        looks_same=sorted(set(obs.looks_same) | set(facts.same if same else [])),
                        looks_different=sorted(set(obs.looks_different)
                                               | set(facts.different if different else [])),
                        views=list(obs.views), acts=list(obs.acts), malformed=list(obs.malformed))


def star_sizes(obs: Observations) -> dict[int, int]:
    """Number of dstates of every visit."""
    sizes: dict[int, int] = {}
    for d in obs.dstates:
        sizes[d.visit] = sizes.get(d.visit, 0) + 1
    return sizes


def appearance_errors(obs: Observations) -> list[InputError]:
    """Input errors of the appearance facts (docs/SPEC-extensions.md, A9): a pair
    of one visit with itself, a visit that has no dstates, and a pair given as
    both ``looks_same`` and ``looks_different``."""
    visits = set(star_sizes(obs))
    errors: list[InputError] = []
    seen: dict[tuple[int, int], str] = {}
    for fact in [*obs.looks_same, *obs.looks_different]:
        text = fact.to_fact()[:-1]  # type: ignore[attr-defined]
        u, v = fact
        if u == v:
            errors.append(InputError(text, f"{text}: compares visit {u} with itself"))
            continue
        missing = [x for x in (u, v) if x not in visits]
        if missing:
            errors.append(InputError(text, f"{text}: visit {missing[0]} does not exist (it has no dstates)"))
            continue
        key = (min(u, v), max(u, v))
        kind = "same" if isinstance(fact, LooksSame) else "different"
        if seen.get(key, kind) != kind:
            other = "look the same" if kind == "different" else "look different"
            errors.append(InputError(text, f"{text}: visits {key[0]} and {key[1]} are also said to {other}"))
        seen.setdefault(key, kind)
    return errors


def fact_accuracy(obs: Observations, true_place: Sequence[int]) -> dict[str, int]:
    """How many appearance facts agree with the truth: ``same_right`` (looks_same of
    one true place), ``same_wrong``, ``different_right``, ``different_wrong`` (a
    looks_different of one true place: it would make the true map impossible
    in hard mode)."""
    out = {"same_right": 0, "same_wrong": 0, "different_right": 0, "different_wrong": 0}
    for u, v in obs.looks_same:
        out["same_right" if true_place[u] == true_place[v] else "same_wrong"] += 1
    for u, v in obs.looks_different:
        out["different_wrong" if true_place[u] == true_place[v] else "different_right"] += 1
    return out
