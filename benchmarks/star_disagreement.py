"""Why two visits at one true place read different stars (issue 11, develop logs only).

    PYTHONPATH=. .venv/bin/python benchmarks/star_disagreement.py [LOG ...] [--drift SEED]
        [--star NAME=V ...] [--picture DIR] [--pairs N] [--detail]

LOG: file names in ../shared/data/logs/ (default: the two develop logs; the
held-out logs are refused: they are scored once by bench_replay.py, never
diagnosed). Perception runs as replay runs it (perception.segment, replay's
default configuration, with ``--star`` settings of perception.segconfig.SegmentConfig's
``star_read`` changed); each visit gets its true place (bench_replay's rule,
through the shared scans on a drifted log). For every pair of visits at one
true place whose stars disagree (bench_replay.same_star: same dstates, laws
and reverses under one rotation within 30 degrees), the outward dstates of the
two stars are matched under the rotation that matches most of them (within 45
degrees of none; 30 degrees per dstate), and the pair gets the first class
that applies:

- ``elsewhere``: the two stars' centres are more than 1.5 m apart (carried into
  the truth's frame): the place was read at another spot on one pass;
- ``motion``: an unmatched fragment was added by the robot's own motion on
  one pass (startidy.with_travel_dstate: the route went through there; a door
  the robot entered), the other pass has none there;
- ``closed``: an unmatched fragment of one star lies where the other star has a
  gateway that opens no fragment (the gateway rule judged the same opening
  differently: a door, a niche, clutter, a corridor seen too short);
- ``unseen``: the other star has no gateway there and its LPM barely saw the
  place of the fragment's gateway (a partial scan coverage);
- ``missed``: the other star has no gateway there though its LPM saw it (the
  skeleton walk found no constriction: a corridor mouth missed);
- ``pairing``: every outward dstate matches, but one star pairs two of them
  into a fragment through the place and the other ends them here (L against T);
- ``angle``: the same dstates, headings more than 30 degrees off under any one rotation.

Printed per log: the counts of each class (pairs), and per unmatched fragment
its cause (``motion`` / ``closed:narrow`` (the other gateway narrower than
GatewayConfig.min_gateway_halfwidth_m) / ``closed:short`` (wide enough, its
corridor beyond judged too short or too wide) / ``unseen`` / ``missed``) and
the width of the opening the fragment leaves through. ``--picture DIR`` writes
star_pairs_<log>.png: up to ``--pairs`` disagreeing pairs, each visit's LPM
(rebuilt from the scans of its stay, centred at its star's centre) with its
gateways (green: opens a fragment, orange: none) and dstates, side by side.
"""
from __future__ import annotations

import argparse
import math
import os
import sys
from collections import Counter
from pathlib import Path
from typing import NamedTuple

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from benchmarks.bench_replay import (  # noqa: E402
    LOGS_DIR,
    read_log,
    refuse_held_out,
    same_star,
    star_agreement,
    star_read_of,
)
from bridge.replay.replay import replay_records  # noqa: E402
from bridge.replay.truth import truth_frame, visit_record  # noqa: E402
from perception.angles import angle_diff, wrap_angle  # noqa: E402
from perception.draw import draw_occupancy  # noqa: E402
from perception.gateways import GatewayConfig  # noqa: E402
from perception.logtruth import place_of_visit  # noqa: E402
from perception.lpm import UNKNOWN, build_lpm  # noqa: E402
from perception.poses import compose  # noqa: E402
from perception.segconfig import DETECTORS, SegmentConfig  # noqa: E402
from perception.segment import segment_run  # noqa: E402
from perception.stays import stay_indices  # noqa: E402

DEVELOP = ("intel-corrected.log.gz", "freiburg-079-corrected.log.gz")
CLASSES = ("elsewhere", "motion", "closed", "unseen", "missed", "pairing", "angle")
MATCH_DEG = 30.0
MAX_ROT_DEG = 45.0
ELSEWHERE_M = 1.5
SEEN_SHARE = 0.5


class Placed(NamedTuple):
    """A visit's star with its centre and rotation in the truth's frame."""

    star: object
    centre: tuple[float, float]
    turn: float  # truth-frame heading minus log-frame heading (0 on a corrected log)


def _moved(origin, turn: float, d) -> tuple[float, float]:
    """``origin`` (x, y) plus the offset ``d`` turned by ``turn`` (perception.poses.compose)."""
    x, y, _ = compose((origin[0], origin[1], turn), (d[0], d[1], 0.0))
    return float(x), float(y)


def placed_visits(seg, records, truth, log: str) -> tuple[list[Placed], list[int | None]]:
    """Each visit's star placed in the truth's frame, and its true place."""
    idx = [visit_record(seg, records, v) for v in range(len(seg.visits))]
    poses, _ = truth_frame(truth, records, str(LOGS_DIR / log), idx)
    out = []
    for v, (i, p) in enumerate(zip(idx, poses)):
        pose, c = records[i].pose, seg.visits[v].star.center
        turn = float(wrap_angle(p[2] - pose.theta))
        dx, dy = c[0] - pose.x, c[1] - pose.y
        out.append(Placed(seg.visits[v].star, _moved(p, turn, (dx, dy)), turn))
    return out, place_of_visit(truth, poses)


def outward(p: Placed) -> list[tuple[float, object]]:
    """(truth-frame heading, dstate) of the star's outward dstates."""
    return [(float(wrap_angle(d.heading_rad + p.turn)), d) for d in p.star.dstates if d.outward]


def best_rotation(a: list, b: list) -> tuple[float, list[tuple[int, int]]]:
    """The rotation (of b onto a, within MAX_ROT_DEG) matching most outward dstates, and the matches."""
    best: tuple[int, float, float, list] = (-1, 0.0, 0.0, [])
    candidates = {0.0} | {float(wrap_angle(ha - hb)) for ha, _ in a for hb, _ in b}
    for rot in sorted(candidates):
        if abs(rot) > math.radians(MAX_ROT_DEG):
            continue
        used: set[int] = set()
        pairs = []
        for i, (ha, _) in enumerate(a):
            near = [(angle_diff(ha, hb + rot), j) for j, (hb, _) in enumerate(b) if j not in used]
            near = [x for x in near if x[0] <= math.radians(MATCH_DEG)]
            if near:
                j = min(near)[1]
                used.add(j)
                pairs.append((i, j))
        err = sum(angle_diff(a[i][0], b[j][0] + rot) for i, j in pairs)
        if len(pairs) > best[0] or (len(pairs) == best[0] and (abs(rot), err) < (abs(best[1]), best[2])):
            best = (len(pairs), rot, err, pairs)
    return best[1], best[3]


def coverage(records, visit, centre_log, xy) -> object:
    """The LPM a visit's star was read from (rebuilt: the scans of its stay around its centre)."""
    near = stay_indices(xy, visit.first, visit.last, centre_log, SegmentConfig().gather_m)
    return build_lpm([(records[i].scan, records[i].pose) for i in near], centre_log)


def seen_share(lpm, xy_log, radius_m: float = 0.5) -> float:
    """Share of the LPM's cells within radius_m of a log-frame point that are known."""
    rc = lpm.world_to_cell(xy_log)
    occ = lpm.occupancy()
    n = int(radius_m / lpm.resolution)
    r0, c0 = int(rc[0]), int(rc[1])
    win = occ[max(0, r0 - n):r0 + n + 1, max(0, c0 - n):c0 + n + 1]
    return float((win != UNKNOWN).mean()) if win.size else 0.0


def fragment_cause(heading: float, d, other: Placed, rot: float, other_lpm, to_other_log) -> str:
    """Why the other star has no fragment along ``heading`` (truth frame; other's dstates turned by rot)."""
    if d.gateway.edge == -1 or angle_diff(d.gateway.outward_rad, d.heading_rad) > math.pi / 2:
        return "motion"   # added by the robot's motion, or an ending fragment it drove on through
    closed = [g for g in other.star.gateways if not g.opens_fragment
              and angle_diff(heading, g.outward_rad + other.turn + rot) <= math.radians(MATCH_DEG)]
    if closed:
        g = min(closed, key=lambda g: angle_diff(heading, g.outward_rad + other.turn + rot))
        return "closed:narrow" if g.clearance_m < GatewayConfig().min_gateway_halfwidth_m else "closed:short"
    if seen_share(other_lpm, to_other_log(d.gateway.point)) < SEEN_SHARE:
        return "unseen"
    return "missed"


def classify(a: Placed, b: Placed, lpm_a, lpm_b, a_to_b, b_to_a) -> tuple[str, list[tuple[str, float]]]:
    """The pair's class and each unmatched fragment's (cause, opening width m); ``a_to_b``
    maps a point of a's log frame into b's (and ``b_to_a`` back)."""
    if math.dist(a.centre, b.centre) > ELSEWHERE_M:
        return "elsewhere", []
    oa, ob = outward(a), outward(b)
    rot, pairs = best_rotation(oa, ob)
    causes = []
    for (h, d) in [oa[i] for i in set(range(len(oa))) - {i for i, _ in pairs}]:
        causes.append((fragment_cause(h, d, b, rot, lpm_b, a_to_b), 2 * d.gateway.clearance_m))
    for (h, d) in [ob[j] for j in set(range(len(ob))) - {j for _, j in pairs}]:
        causes.append((fragment_cause(float(wrap_angle(h + rot)), d, a, -rot, lpm_a, b_to_a),
                       2 * d.gateway.clearance_m))
    if causes:
        order = ["motion", "closed", "unseen", "missed"]
        return min((c.split(":")[0] for c, _ in causes), key=order.index), causes
    ends_a = sorted(round(math.degrees(h)) for h, d in oa if not _through(a.star, d))
    ends_b = sorted(round(math.degrees(h)) for h, d in ob if not _through(b.star, d))
    return ("pairing" if len(ends_a) != len(ends_b) else "angle"), []


def star_text(p: Placed) -> str:
    """A star as text: each dstate's truth-frame heading (deg), o(utward) / i(nward) and
    reverse, the gateway's width (m; ``m``: added by motion); the closed gateways after '|'."""
    ds = " ".join(f"{round(math.degrees(wrap_angle(d.heading_rad + p.turn))) % 360}{'o' if d.outward else 'i'}"
                  f">{d.reverse_index}" + ("m" if d.gateway.edge == -1 else f"/{2 * d.gateway.clearance_m:.1f}")
                  for d in p.star.dstates)
    closed = " ".join(f"{round(math.degrees(wrap_angle(g.outward_rad + p.turn))) % 360}/{2 * g.clearance_m:.1f}"
                      for g in p.star.gateways if not g.opens_fragment)
    return f"({p.centre[0]:.1f},{p.centre[1]:.1f}) {ds} | {closed}"


def _through(star, d) -> bool:
    return star.dstates[d.reverse_index].outward


def diagnose(log: str, drift: int | None, config: SegmentConfig, picture: str | None, pairs_n: int,
             detail: bool, only: tuple[str, ...] = ()) -> tuple[Counter, Counter, list[float], float | None, int, int]:
    records, truth = read_log(log, drift)
    seg = segment_run(records, config)
    placed, truth_of = placed_visits(seg, records, truth, log)
    xy = np.array([r.pose[:2] for r in records], dtype=float)
    lpms: dict[int, object] = {}

    def lpm_of(v: int):
        if v not in lpms:
            lpms[v] = coverage(records, seg.visits[v], seg.visits[v].star.center, xy)
        return lpms[v]

    def point_map(u: int, w: int):
        """u's log-frame point into w's log frame (truth frame in between)."""
        pu, pw = placed[u], placed[w]
        cu, cw = seg.visits[u].star.center, seg.visits[w].star.center

        def f(xy_pt):
            ux, uy = _moved(pu.centre, pu.turn, (xy_pt[0] - cu[0], xy_pt[1] - cu[1]))
            return _moved(cw, -pw.turn, (ux - pw.centre[0], uy - pw.centre[1]))
        return f

    classes: Counter = Counter()
    causes: Counter = Counter()
    widths: list[float] = []
    shown = []
    total = 0
    for u in range(len(placed)):
        for w in range(u + 1, len(placed)):
            if truth_of[u] is None or truth_of[u] != truth_of[w]:
                continue
            total += 1
            if same_star(seg.visits[u].star, seg.visits[w].star):
                continue
            cls, why = classify(placed[u], placed[w], lpm_of(u), lpm_of(w), point_map(u, w), point_map(w, u))
            classes[cls] += 1
            for c, width in why:
                causes[c] += 1
                widths.append(width)
            if detail:
                print(f"  {log}: T{truth_of[u]} visits {u},{w}: {cls} {[(c, round(x, 2)) for c, x in why]}\n"
                      f"    {u}: {star_text(placed[u])}\n    {w}: {star_text(placed[w])}", file=sys.stderr)
            if len(shown) < pairs_n and (not only or cls in only):
                shown.append((u, w, cls, truth_of[u]))
    if picture:
        draw_pairs(picture, log if drift is None else f"{log.split('.')[0]}-drift{drift}", seg, shown, lpm_of)
    return classes, causes, widths, star_agreement(seg, truth_of), total, len(seg.visits)


def agree_and_merged(log: str, drift: int | None, config: SegmentConfig, settle: bool) -> Counter:
    """Replay the log (replay's defaults, perception ``config``, the settled past when
    ``settle``) and count the visit pairs at one true place by (stars agree, the map puts
    them at one place), and the pairs the map merges at two true places or none (``false``)."""
    records, truth = read_log(log, drift)
    rep = replay_records(records, cap=1000, config=config, settle=settle)
    seg, topo = rep.seg, rep.run.result.map
    _, truth_of = placed_visits(seg, records, truth, log)
    map_of = [topo.place_of.get(v) for v in range(len(seg.visits))]
    out: Counter = Counter()
    for u in range(len(seg.visits)):
        for w in range(u + 1, len(seg.visits)):
            agree = "agree" if same_star(seg.visits[u].star, seg.visits[w].star) else "differ"
            if truth_of[u] is not None and truth_of[u] == truth_of[w]:
                out[f"{agree}, {'merged' if map_of[u] == map_of[w] else 'apart'}"] += 1
            elif map_of[u] == map_of[w]:
                out[f"{agree}, false merge"] += 1
    return out


def draw_pairs(folder: str, name: str, seg, shown, lpm_of) -> None:
    """star_pairs_<name>.png: each disagreeing pair's two LPMs side by side."""
    if not shown:
        return
    os.makedirs(folder, exist_ok=True)
    fig, axes = plt.subplots(len(shown), 2, figsize=(8, 4 * len(shown)), dpi=80, squeeze=False)
    for row, (u, w, cls, place) in enumerate(shown):
        for col, v in enumerate((u, w)):
            _panel(axes[row][col], lpm_of(v), seg.visits[v], f"T{place} visit {v} ({cls})")
    fig.tight_layout()
    fig.savefig(os.path.join(folder, f"star_pairs_{name.split('.')[0]}.png"), metadata={"Software": None})
    plt.close(fig)


def _panel(ax, lpm, visit, title: str) -> None:
    draw_occupancy(ax, lpm)
    star = visit.star
    for g in star.gateways:
        (x0, y0), (x1, y1) = g.ends
        ax.plot([x0, x1], [y0, y1], "-", color="tab:green" if g.opens_fragment else "tab:orange", lw=2)
    ax.plot(*star.center, "*", color="tab:red", ms=10)
    for i, d in enumerate(star.dstates):
        base = d.gateway.point if d.outward and d.gateway.edge != -1 else star.center
        c, s = math.cos(d.heading_rad), math.sin(d.heading_rad)
        colour = "tab:red" if d.outward else "tab:purple"
        if d.gateway.edge == -1:
            colour = "tab:cyan"
        ax.annotate("", xy=(base[0] + c, base[1] + s), xytext=base,
                    arrowprops=dict(arrowstyle="->", color=colour, lw=1.5))
        ax.text(base[0] + 1.2 * c, base[1] + 1.2 * s, str(i), color=colour, fontsize=8)
    cx, cy = star.center
    ax.set_xlim(cx - 5, cx + 5)
    ax.set_ylim(cy - 5, cy + 5)
    ax.set_title(title + f": {len(star.dstates)} dstates, {star.num_fragments} fragments", fontsize=8)
    ax.tick_params(labelsize=6)


def star_settings(settings: list[str]) -> SegmentConfig:
    """Replay's segmentation with StarRead NAME=V settings (bench_replay's --star)."""
    base = DETECTORS["lpm"]
    return base._replace(star_read=base.star_read._replace(**star_read_of(settings)))


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("logs", nargs="*", default=list(DEVELOP))
    ap.add_argument("--drift", type=int, metavar="SEED", help="the log with seeded odometry drift (perception.drift)")
    ap.add_argument("--star", action="append", default=[], metavar="NAME=V",
                    help="a perception.segconfig.StarRead setting, e.g. fused=on")
    ap.add_argument("--picture", metavar="DIR")
    ap.add_argument("--pairs", type=int, default=6, help="disagreeing pairs drawn per log")
    ap.add_argument("--only", action="append", default=[], choices=CLASSES, help="draw pairs of these classes only")
    ap.add_argument("--detail", action="store_true", help="each disagreeing pair (stderr)")
    ap.add_argument("--map", choices=["off", "on", "settled"], default="off",
                    help="also replay the log (settled: the settled past) and count the same-place pairs "
                         "by stars agree x the map merges them")
    args = ap.parse_args(argv)
    if refuse_held_out("star_disagreement", args.logs):
        return 2
    config = star_settings(args.star)
    head = ["log", "visits", "same-place pairs", "disagree"] + list(CLASSES) + ["star agreement"]
    print("| " + " | ".join(head) + " |")
    print("|" + "---|" * len(head))
    for log in args.logs:
        log = os.path.basename(log)
        classes, causes, widths, agree, total, visits = diagnose(log, args.drift, config, args.picture, args.pairs,
                                                                 args.detail, tuple(args.only))
        name = log.split(".")[0] + ("" if args.drift is None else f" + drift seed {args.drift}")
        row = [name, str(visits), str(total), str(sum(classes.values()))] + [str(classes[c]) for c in CLASSES]
        row.append("-" if agree is None else f"{agree:.2f}")
        print("| " + " | ".join(row) + " |", flush=True)
        med = f"{float(np.median(widths)):.2f}" if widths else "-"
        print(f"  unmatched fragments: {dict(sorted(causes.items()))}; opening width median {med} m",
              flush=True)
        if args.map != "off":
            print(f"  map pairs: {dict(sorted(agree_and_merged(log, args.drift, config, args.map == 'settled').items()))}",
                  flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
