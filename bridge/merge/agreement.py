"""Comparing two groupings of visits into places (path merging against the
abducer): the groups, and agreement over pairs of visits of different traces."""
from __future__ import annotations

from itertools import combinations


def place_classes(place_of: dict[int, int]) -> list[list[int]]:
    """Visit -> place as the list of visit groups (each sorted, by first visit).

    >>> place_classes({0: 0, 1: 1, 2: 0, 3: 1, 4: 4})
    [[0, 2], [1, 3], [4]]
    """
    groups: dict[int, list[int]] = {}
    for v in sorted(place_of):
        groups.setdefault(place_of[v], []).append(v)
    return sorted(groups.values())


def cross_trace_agreement(trace_of: dict[int, int], first: dict[int, int],
                          second: dict[int, int]) -> tuple[int, int, int, int]:
    """Over pairs of visits of different traces: (pairs, pairs ``first`` puts at
    one place, pairs ``second`` does, pairs both do).

    >>> cross_trace_agreement({0: 0, 1: 0, 2: 1, 3: 1}, {0: 0, 1: 1, 2: 0, 3: 1},
    ...                       {0: 0, 1: 1, 2: 0, 3: 3})
    (4, 2, 1, 1)
    """
    pairs = [(u, v) for u, v in combinations(sorted(trace_of), 2) if trace_of[u] != trace_of[v]]
    a = {p for p in pairs if first[p[0]] == first[p[1]]}
    b = {p for p in pairs if second[p[0]] == second[p[1]]}
    return len(pairs), len(a), len(b), len(a & b)
