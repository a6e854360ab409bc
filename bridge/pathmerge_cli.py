"""``python -m bridge pathmerge FACTS.lp``: merge the traces of a fact file by
path merging from view sequences (paper 003, :mod:`bridge.pathmerge`) and
compare the merge with the ASP abducer's preferred map on the same facts.

A fact file of SPEC section 1 holds one or more traces (a trace starts where
no travel arrives); several robots, or one robot kidnapped, give several.
Path merging sees each trace as a sequence of binary views (the features of
:func:`bridge.pathmerge_features.view_sequences`: star laws and headings),
fits a Bernoulli mixture, aligns every pair of sequences with the HMM and
Viterbi, and joins the views of overlaps into places. The abducer merges the
traces natively. The command prints, for each method, the visits it puts at
one place, and over the pairs of visits of *different* traces (the pairs a
merge decides): how many pairs each puts at one place, how many both do, and
the fraction of pairs on which they agree.

Exit codes: 0 done, 1 the abducer finds no map, 2 input error (the fact file
fails validation, or has a single trace: nothing to merge).
"""
from __future__ import annotations

import argparse
import sys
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


def run(args: argparse.Namespace) -> int:
    """The ``pathmerge`` command (see the module docstring)."""
    from bridge.abducer import solve
    from bridge.cli import _consts, load_checked
    from bridge.pathmerge import MergeParams, merge_paths
    from bridge.pathmerge_features import view_sequences
    from bridge.report import describe_map
    from bridge.schema import FactFileError
    try:
        obs = load_checked(args.facts)
        consts = _consts(args.const)
        if obs.mode == "views":
            raise ValueError(f"{args.facts}: view facts (SPEC section 3); path merging here "
                             "reads the LPM facts of SPEC section 1")
        seqs = view_sequences(obs)
        if len(seqs) < 2:
            raise ValueError(f"{args.facts}: one trace only: nothing to merge (a trace starts "
                             "where no travel arrives)")
    except (FactFileError, ValueError) as exc:
        print(f"input error: {exc}", file=sys.stderr)
        return 2
    trace_of = {v: k for k, s in enumerate(seqs) for v in s.visits}
    print(f"{args.facts}: {len(trace_of)} visits in {len(seqs)} traces ("
          + "; ".join(f"from visit {s.visits[0]}, {len(s.visits)} visits" for s in seqs) + ")")
    merged = merge_paths([s.views for s in seqs], MergeParams(both_directions=args.both_directions))
    pm = {seqs[v.sequence].visits[v.index]: seqs[p.sequence].visits[p.index]
          for v, p in merged.place_of.items()}
    overlaps = sum(len(m.overlaps) for m in merged.pairs.values())
    print(f"path merging: {len(set(pm.values()))} places, {overlaps} overlaps between sequences")
    for group in place_classes(pm):
        if len(group) > 1:
            print(f"  one place: visits {group}")
    result = solve(obs, consts=consts)
    if result.map is None:
        print("ASP abducer: no map explains the observations", file=sys.stderr)
        return 1
    asp = {v: result.map.place_of[v] for v in trace_of}
    print("ASP abducer: " + describe_map(result.map).splitlines()[0]
          + ("" if result.unique else " (not unique)"))
    pairs, n_asp, n_pm, both = cross_trace_agreement(trace_of, asp, pm)
    agree = pairs - (n_asp + n_pm - 2 * both)
    union = n_asp + n_pm - both
    print(f"pairs of visits of different traces: {pairs}; at one place: ASP {n_asp}, "
          f"path merging {n_pm}, both {both} ({both / union if union else 1.0:.2f} of either's); "
          f"the methods agree on {agree / pairs if pairs else 1.0:.2f} of the pairs")
    return 0


def register(sub) -> None:
    p = sub.add_parser("pathmerge", help="merge a fact file's traces by path merging and "
                                         "compare with the ASP abducer")
    p.add_argument("facts", help="fact file (SPEC section 1) with two or more traces")
    p.add_argument("--both-directions", action="store_true",
                   help="also align each sequence against the reversed reference (an extension)")
    p.add_argument("-c", "--const", action="append", default=[], metavar="NAME=V",
                   help="an encoding constant for the abducer, e.g. -c appearance=2")
    p.set_defaults(run=run)
