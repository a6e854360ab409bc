"""The end sweep over revisits whose stars agree as read (issue 11, session 12).

Online, each new travel is closed to kind M7 (a travel that passed a place
unseen) and opened only when no map explains the visits or a revisit by
position (P2) is left unrecognised. A revisit whose star agrees with an
earlier visit's as read, but which the map keeps apart, may need a travel
next to it or next to its partner passed (its neighbours kept apart too;
asp/misperception.lp, M11): the travel was closed before any later visit
showed it. :func:`sweep_agreeing`, after the last visit, gives every such
pair (:func:`agreeing_pairs`) the closed travels into and out of both visits
opened, and keeps the map when it is cheaper and has the pair at one place
(docs/results/real-logs.md, "Issue 11, session 11", the closed-travels class).
"""
from __future__ import annotations

import math
from typing import TextIO

from bridge.abduce.abducer import IncrementalAbducer
from bridge.abduce.constants import DEFAULT_CONSTS
from bridge.abduce.reopen import _closed_travels, _reopen
from bridge.abduce.topomap import Result
from bridge.facts.rotations import a1_rotations
from bridge.facts.schema import Observations

#: How the sweep's message names the revisits it finds.
BY_STAR = "a revisit by its star"


def _stars(obs: Observations) -> dict[int, list[tuple[str, int | None, int | None]]]:
    """Each visit's dstates in index order: (law, reverse index, heading in degrees)."""
    laws: dict[int, dict[int, str]] = {}
    for d in obs.dstates:
        laws.setdefault(d.visit, {})[d.index] = d.law
    rev = {(r.visit, r.first): r.second for r in obs.reverses}
    hd = {(h.visit, h.index): h.degrees for h in obs.headings}
    return {v: [(ls[i], rev.get((v, i)), hd.get((v, i))) for i in sorted(ls)] for v, ls in laws.items()}


def _turn(a: int, b: int) -> int:
    """The circular difference of two headings, degrees 0..180."""
    return 180 - abs(abs(a - b) % 360 - 180)


def star_rotations(t: list, p: list, travels: int, tol: int, drift: int) -> list[int]:
    """Rotations R under which star ``t`` is star ``p`` as read (asp/local.lp's A1
    with no misperceived item: t's dstate I is p's (I+R) mod K with the same law,
    reverse pairs onto reverse pairs, every radial angle within ``tol`` degrees)
    and whose headings A7 allows ``travels`` travels apart in one trace
    (within tol + drift * sqrt(travels))."""
    out = []
    for r in a1_rotations(t, p, turn=lambda a, b: _turn(a % 360, b % 360), tol=tol):
        q = [p[(i + r) % len(t)] for i in range(len(t))]
        if any(x[2] is None or y[2] is None for x, y in zip(t, q)) or \
                all(_turn(x[2], y[2]) <= tol + drift * math.sqrt(travels) for x, y in zip(t, q)):
            out.append(r)
    return out


def _along(obs: Observations) -> dict[int, tuple[int, int, int]]:
    """Each visit's (trace start, travels since it, cm of path since it)."""
    into = {t.to_visit: t.visit for t in obs.travels}
    cm = {ln.visit: ln.cm for ln in obs.lengths}
    out: dict[int, tuple[int, int, int]] = {}
    for v in obs.visits():
        u = into.get(v)
        if u is None or u not in out:
            out[v] = (v, 0, 0)
        else:
            s, n, c = out[u]
            out[v] = (s, n + 1, c + cm.get(u, 0))
    return out


def agreeing_pairs(obs: Observations, consts: dict[str, int] | None = None) -> list[tuple[int, int]]:
    """Pairs of visits (u, t), u < t, of one trace whose stars agree as read
    (:func:`star_rotations`) and whose positions P1 does not keep apart
    (within pos_far plus pos_drift per mille of the path driven between them);
    earliest t first. Without positions, none (the sweep is position-bound)."""
    c = {**DEFAULT_CONSTS, **(consts or {})}
    where = {p.visit: (p.x_cm, p.y_cm) for p in obs.positions}
    stars, along = _stars(obs), _along(obs)
    pairs = []
    for t in sorted(stars):
        for u in sorted(stars):
            if u >= t or u not in where or t not in where or along[u][0] != along[t][0]:
                continue
            n, path = along[t][1] - along[u][1], along[t][2] - along[u][2]
            if math.dist(where[u], where[t]) > c["pos_far"] + c["pos_drift"] * path / 1000:
                continue
            if star_rotations(stars[t], stars[u], n, c["head_tol"], c["head_drift"]):
                pairs.append((u, t))
    return pairs


def sweep_agreeing(abducer: IncrementalAbducer, result: Result, obs: Observations,
                   out: TextIO | None = None) -> Result:
    """After the last visit: every pair of :func:`agreeing_pairs` the map keeps
    apart gets the closed travels into and out of both visits opened to M7 at
    once (:func:`bridge.abduce.reopen._reopen`: kept when cheaper and the
    pair is then at one place; else closed again). Earliest revisit first; a
    pair a kept map has joined is skipped."""
    for u, t in agreeing_pairs(obs, abducer.consts):
        if result.map is None:
            break
        if result.map.place_of.get(u) == result.map.place_of.get(t):
            continue
        closed = set(_closed_travels(abducer))
        near = sorted({u, u + 1, t, t + 1} & closed)
        if near:
            result = _reopen(abducer, t, result, [near],
                             lambda tried, u=u, t=t: tried.map.place_of.get(u) == tried.map.place_of.get(t),
                             out, BY_STAR)
    return result
