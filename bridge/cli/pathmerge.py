"""``python -m bridge pathmerge FACTS.lp``: merge the traces of a fact file by
path merging from view sequences (paper 003, :mod:`bridge.merge.pathmerge`) and
compare the merge with the ASP abducer's preferred map on the same facts.

A fact file of SPEC section 1 holds one or more traces (a trace starts where
no travel arrives); several robots, or one robot kidnapped, give several.
Path merging sees each trace as a sequence of binary views (the features of
:func:`bridge.merge.features.view_sequences`: star laws and headings),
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

from bridge.abduce.abducer import solve
from bridge.cli.common import load_checked, parse_consts
from bridge.facts.schema import FactFileError
from bridge.merge.agreement import cross_trace_agreement, place_classes
from bridge.merge.features import view_sequences
from bridge.merge.pathmerge import MergeParams, merge_paths
from bridge.report.summary import describe_map


def run(args: argparse.Namespace) -> int:
    """The ``pathmerge`` command (see the module docstring)."""
    try:
        obs = load_checked(args.facts)
        consts = parse_consts(args.const)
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
                                         "compare with the ASP abducer",
                       formatter_class=argparse.RawDescriptionHelpFormatter,
                       description="Path merging (HMM over view sequences, the seed's Algorithm 4.1) on the\n"
                                   "traces of a fact file, against the abducer's map.\n\n"
                                   "Reads: a fact file with two or more traces. Writes: nothing; prints the places\n"
                                   "of each method and how far they agree on the cross-trace visit pairs.",
                       epilog="example:\n  ssh-abducer pathmerge asp/examples/two_robots.lp")
    p.add_argument("facts", help="fact file (SPEC section 1) with two or more traces")
    p.add_argument("--both-directions", action="store_true",
                   help="also align each sequence against the reversed reference (an extension)")
    p.add_argument("-c", "--const", action="append", default=[], metavar="NAME=V",
                   help="an encoding constant for the abducer, e.g. -c appearance=2")
    p.set_defaults(run=run)
