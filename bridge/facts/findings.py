"""What the fact-file checks share: a finding (an input error with its sort
key), the fact as written, and each visit's star as the facts give it."""
from __future__ import annotations

from collections import defaultdict
from typing import Iterable, NamedTuple

from bridge.facts.errors import InputError
from bridge.facts.schema import Fact, Observations

# --------------------------------------------------------------------------
# Building errors
# --------------------------------------------------------------------------

#: Rank of each kind of check in the error order (module doc).
KIND_RANK = {kind: rank for rank, kind in enumerate(
    ("visits", "dstate", "reverse", "travel", "travel_length", "heading", "view", "act"))}
MALFORMED_GROUP, MIXED_GROUP, FACT_GROUP = 0, 1, 2


class Found(NamedTuple):
    """An error with its sort key."""

    key: tuple
    error: InputError


def written(fact: Fact) -> str:
    """A fact as written in a fact file, without the final period."""
    return fact.to_fact()[:-1]  # type: ignore[attr-defined]


def argument_key(fact: Fact) -> tuple:
    """Sort key of a fact's arguments (integers before names)."""
    return tuple((0, a) if isinstance(a, int) else (1, str(a)) for a in fact)


def finding(kind: str, fact: Fact, problem: str) -> Found:
    """An error of check ``kind`` about ``fact``; the message starts with the fact."""
    text = written(fact)
    key = (FACT_GROUP, fact[0], KIND_RANK[kind], argument_key(fact), problem)
    return Found(key, InputError(text, f"{text}: {problem}"))


def unique(facts: Iterable[Fact]) -> list[Fact]:
    """Facts without repeats (``travel(3,0,1)`` and ``travel(3,0,4,1)`` are one), sorted."""
    return sorted(set(facts), key=argument_key)


def counted(count: int, noun: str) -> str:
    """``1 dstate``, ``3 dstates``."""
    return f"{count} {noun}{'' if count == 1 else 's'}"


def listed(numbers: Iterable[int]) -> str:
    """Numbers as ``0, 1 and 3``."""
    items = [str(n) for n in numbers]
    return items[0] if len(items) == 1 else ", ".join(items[:-1]) + " and " + items[-1]


class Stars:
    """The dstates of every visit, indexed for the checks."""

    def __init__(self, laws: dict[tuple[int, int], object],
                 partners: dict[tuple[int, int], list[int]]) -> None:
        self.laws = laws
        self.partners = partners
        self.indices: dict[int, list[int]] = defaultdict(list)
        for visit, index in sorted(laws):
            self.indices[visit].append(index)

    @classmethod
    def of(cls, obs: Observations) -> "Stars":
        """The first-given law of each dstate and the reverse partners among them."""
        laws: dict[tuple[int, int], object] = {}
        for d in obs.dstates:
            laws.setdefault((d.visit, d.index), d.law)
        partners: dict[tuple[int, int], set[int]] = defaultdict(set)
        for r in obs.reverses:
            if r.first != r.second and (r.visit, r.first) in laws and (r.visit, r.second) in laws:
                partners[(r.visit, r.first)].add(r.second)
                partners[(r.visit, r.second)].add(r.first)
        return cls(laws, {k: sorted(v) for k, v in partners.items()})

    def has_visit(self, visit: int) -> bool:
        """Whether ``visit`` has dstates."""
        return visit in self.indices

    def has(self, visit: int, index: int) -> bool:
        """Whether dstate ``index`` of ``visit`` exists."""
        return (visit, index) in self.laws

    def is_numbered(self, visit: int) -> bool:
        """Whether the indices of ``visit`` are exactly 0..K-1."""
        return self.indices[visit] == list(range(len(self.indices[visit])))

    def last_visit(self) -> int | None:
        """The highest visit number, None when there are no dstates."""
        return max(self.indices) if self.indices else None

    def only_reverse(self, visit: int, index: int) -> int | None:
        """The reverse of a dstate when it has exactly one, else None."""
        partners = self.partners.get((visit, index), [])
        return partners[0] if len(partners) == 1 else None

    def no_such_dstate(self, visit: int, index: int) -> str:
        """Why dstate ``index`` of ``visit`` does not exist, in plain words."""
        if not self.has_visit(visit):
            return f"visit {visit} does not exist (no dstate facts for it)"
        return (f"visit {visit} has no dstate {index} "
                f"(its dstates are {listed(self.indices[visit])})")


# dstate


def grouped_by(facts: Iterable[Fact], *fields: int) -> dict[tuple, list[Fact]]:
    """Facts grouped by the arguments at ``fields``, each group in order."""
    groups: dict[tuple, list[Fact]] = defaultdict(list)
    for fact in facts:
        groups[tuple(fact[i] for i in fields)].append(fact)
    return groups
