"""Replay every shared laser log against its hand-drawn truth (issue 11).

    PYTHONPATH=. .venv/bin/python benchmarks/bench_replay.py [LOG ...] [--count-cap N] [--misperception on|off]
        [--position on|off] [-c NAME=V ...] [--scan-match on|off] [--drift SEED [--drift-kind default|strong]]
        [--sweep-agreeing on|off] [--segment NAME=V ...] [--truth-dir DIR]
    PYTHONPATH=. .venv/bin/python benchmarks/bench_replay.py [LOG ...] --perception-only [--detector lpm|passes]
        [--scan-match on|off] [--match NAME=V ...] [--drift SEED [--drift-kind default|strong]]

LOG: file names in ../shared/data/logs/ (default: all four). Each row says whether
the log is one perception was developed on or held out (scored only at the end).

Per log: scans, visits, travels, trace splits (traces - 1: travels perception
could not tie to dstates plus the abducer's cuts), places / paths / segments
of the preferred map, pass recall (passes of the route through truth places
that perception made a visit of), place recall, same-place precision and recall over
visit pairs, segment precision and recall, exact partition, star agreement
(of the visit pairs at one true place, the share whose perceived stars agree:
same laws and reverses under a rotation, one heading offset within 30
degrees; perception alone, before the abducer), the online
step's median and maximum time, perception's time, the scan matcher's time
(perception.scanmatch, ``--scan-match on``; "-" when off) and the whole replay's
time (reading the log, scan matching, perception, abduction; not the pictures). Truths:
tests/data/truth/<log>.truth.json (docs/log-truth.md). Same defaults for every log.
"""
from __future__ import annotations

import argparse
import math
import os
import statistics
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from bridge.abduce import online  # noqa: E402
from bridge.abduce.settle import Settle  # noqa: E402
from bridge.cli.replay import SCAN_MATCH_DEFAULT  # noqa: E402
from bridge.facts.rotations import a1_rotations, star_triples  # noqa: E402
from bridge.replay import replay as replay_module  # noqa: E402
from bridge.replay.replay import PerceptionError, replay_records  # noqa: E402
from bridge.replay.truth import score_perception, score_replay, truth_for_matched, visit_record  # noqa: E402
from perception.angles import angle_diff, wrap_angle  # noqa: E402
from perception.carmen import read_laser  # noqa: E402
from perception.crossed import CrossedConfig  # noqa: E402
from perception.drift import STRONG, Drift, drifted  # noqa: E402
from perception.logtruth import load_truth  # noqa: E402
from perception.runmap import TruthOverlay, build_run_map, draw_replay_map  # noqa: E402
from perception.scanmatch import MatchConfig, scan_matched  # noqa: E402
from perception.segconfig import DETECTORS, SegmentConfig, StarRead  # noqa: E402
from perception.segment import segment_run  # noqa: E402

LOGS_DIR = ROOT.parent / "shared" / "data" / "logs"
TRUTH_DIR = ROOT / "tests" / "data" / "truth"
LOGS = ("intel-corrected.log.gz", "freiburg-079-corrected.log.gz", "csail-corrected.log.gz",
        "intel-raw-odometry.clf.gz")


def truth_name(log: str) -> str:
    return log.split(".")[0] + ".truth.json"


def same_star(a, b, tol_deg: float = 30.0) -> bool:
    """Two stars agree: same size, and under some rotation the same laws, the same
    reverse pairs and one common heading offset (within tol_deg for every dstate)."""
    k = len(a.dstates)
    for r in a1_rotations(star_triples(a), star_triples(b)):
        offs = [wrap_angle(b.dstates[(i + r) % k].heading_rad - a.dstates[i].heading_rad) for i in range(k)]
        mean = math.atan2(sum(math.sin(o) for o in offs), sum(math.cos(o) for o in offs))
        if all(angle_diff(o, mean) <= math.radians(tol_deg) for o in offs):
            return True
    return False


def star_agreement(seg, truth_of) -> float | None:
    """Of the pairs of visits at one true place, the share whose stars agree (perception alone)."""
    pairs = agree = 0
    for i in range(len(truth_of)):
        for j in range(i + 1, len(truth_of)):
            if truth_of[i] is not None and truth_of[i] == truth_of[j]:
                pairs += 1
                agree += same_star(seg.visits[i].star, seg.visits[j].star)
    return agree / pairs if pairs else None


def fmt(x) -> str:
    return "-" if x is None else f"{x:.2f}"


def draw(folder: str, log: str, records, truth, seg, map_of, segs, frame_is_log: bool) -> None:
    """run_<log>.png: the replayed map on the log's own map (with the truth when in its frame)."""
    os.makedirs(folder, exist_ok=True)
    overlay = TruthOverlay(tuple((p.x, p.y, p.radius_m) for p in truth.places), tuple(sorted(truth.segments)))
    xy = [records[visit_record(seg, records, v)].pose[:2] for v in range(len(seg.visits))]
    draw_replay_map(build_run_map(records), records, os.path.join(folder, f"run_{log.split('.')[0]}.png"),
                    xy, map_of, segs, truth=overlay if frame_is_log else None,
                    title=f"{log}: {len(seg.visits)} visits, {len(set(map_of))} places (colour, P), "
                          + ("truth places T (green)" if frame_is_log else "truth not drawn: drifting frame"))


def bench(log: str, cap: int, details: bool = False, pictures: str | None = None,
          misperception: bool = True, detector: str = "lpm", position: bool = True,
          consts: dict[str, int] | None = None, crossed: str = "default", drift: int | None = None,
          scan_match: bool = False, drift_kind: str = "default",
          match_config: MatchConfig = MatchConfig(), settle: Settle | None | bool = None) -> list[list[str]]:
    start = time.perf_counter()
    records, truth, match_s = read_matched(log, drift, drift_kind, match_config if scan_match else None)
    if isinstance(settle, Settle):      # a fresh one per log: it records the run
        settle = Settle(settle.window, settle.stable, settle.opt_strategy, settle.sweep_window, settle.sweep_held)
    try:
        rep = replay_records(records, cap=cap, misperception=misperception, position=position,
                             progress=lambda line: print(f"  {log}: {line}", file=sys.stderr, flush=True),
                             config=with_crossed(DETECTORS[detector], crossed), consts=consts, settle=settle)
    except PerceptionError as exc:
        return [[log.split(".")[0], role(log), str(len(records)), "exit 2: " + str(exc).splitlines()[0]]]
    elapsed = time.perf_counter() - start
    rows = [replay_row(log, records, truth, rep, elapsed, match_s, details, pictures)]
    for folder in EXTRA_TRUTHS:     # the same replay against another version of the truth
        other = truth_for_matched(load_truth(Path(folder) / truth_name(log)), log) if scan_match \
            else load_truth(Path(folder) / truth_name(log))
        if drift is not None:
            other = other._replace(reference_log=log)
        rows.append(replay_row(log, records, other, rep, elapsed, match_s, False, None))
        rows[-1][0] += f" (truth {folder})"
    return rows


#: Truth folders (--truth-dir) whose version of each log's truth scores the same replay too.
EXTRA_TRUTHS: list[str] = []


def replay_row(log: str, records, truth, rep, elapsed: float, match_s: str, details: bool,
               pictures: str | None) -> list[str]:
    """bench's row of one replay scored against ``truth``."""
    path = LOGS_DIR / log
    topo = rep.run.result.map
    scored = score_replay(truth, rep.seg, records, str(path), topo)
    s, seg = scored.score, rep.seg
    map_of = [topo.place_of.get(v) for v in range(len(seg.visits))]
    if pictures:
        draw(pictures, log, records, truth, seg, map_of, [(x.place, x.to_place) for x in topo.undirected_segments()],
             scored.in_log_frame)
    if details:
        for v, visit in enumerate(seg.visits):
            laws = " ".join(f"{d.law[:3]}{round(math.degrees(d.heading_rad)) % 360}" for d in visit.star.dstates)
            print(f"  visit {v} scans {visit.first}-{visit.last} truth {scored.place_of_visit[v]} "
                  f"map {map_of[v]} | {laws}", file=sys.stderr)
        print("  cuts at visits", rep.run.cuts, file=sys.stderr)
    splits = len(seg.visits) - 1 - len(rep.run.obs.travels)
    steps = rep.step_s or [0.0]
    return [log.split(".")[0], role(log), str(len(records)), str(len(seg.visits)), str(len(rep.run.obs.travels)), str(splits),
            f"{topo.num_places}/{topo.num_paths}/{topo.num_segments}", f"{s.places_visited}",
            f"{s.visits_at_no_place}", fmt(scored.pass_recall), fmt(s.place_recall), fmt(s.same_precision), fmt(s.same_recall),
            fmt(s.segment_precision), fmt(s.segment_recall), "yes" if scored.exact else "no",
            fmt(star_agreement(seg, scored.place_of_visit)),
            f"{statistics.median(steps):.2f}/{max(steps):.2f}", f"{rep.segment_s:.0f}", match_s, f"{elapsed:.0f}"]


HELD_OUT = ("csail-corrected.log.gz", "intel-raw-odometry.clf.gz")  # never looked at while designing


def refuse_held_out(tool: str, logs) -> bool:
    """Whether any of ``logs`` (names or paths) is held out, said on stderr:
    a diagnostic never looks at a held-out log, only this benchmark scores it."""
    for log in logs:
        if os.path.basename(log) in HELD_OUT:
            print(f"{tool}: {log}: a held-out log is scored by bench_replay.py, never diagnosed", file=sys.stderr)
            return True
    return False


def role(log: str) -> str:
    """develop (perception was designed on it) or held-out (scored only, frozen defaults)."""
    return "held-out" if log in HELD_OUT else "develop"


DRIFT_KINDS = {"default": Drift(), "strong": STRONG}


def read_log(log: str, drift: int | None = None, kind: str = "default"):
    """The log's records and truth; with ``drift`` (a seed), the records with odometry
    drift added (perception.drift, a develop proxy for raw odometry; ``kind``: the
    default drift or drift.STRONG), scored against the log's truth through the scans
    they share with the log (as raw Intel is)."""
    records = read_laser(LOGS_DIR / log)
    truth = load_truth(TRUTH_DIR / truth_name(log))
    if drift is None:
        return records, truth
    if truth.reference_log is not None or log in HELD_OUT:
        print(f"bench_replay: {log}: --drift is for corrected develop logs only", file=sys.stderr)
        raise SystemExit(2)
    return drifted(records, DRIFT_KINDS[kind]._replace(seed=drift)), truth._replace(reference_log=log)


def read_matched(log: str, drift: int | None = None, kind: str = "default",
                 match_config: MatchConfig | None = None):
    """read_log's records and truth, then (with ``match_config``) scan-matched, the truth
    carried through the log's own scans when matching moved the poses out of its frame
    (bridge.replay.truth.truth_for_matched, as replay does); and the matcher's seconds
    ("-" without matching)."""
    records, truth = read_log(log, drift, kind)
    if match_config is None:
        return records, truth, "-"
    records, report = scan_matched(records, match_config)
    print(f"  {log}: {report.line()}", file=sys.stderr, flush=True)
    return records, truth_for_matched(truth, log), f"{report.seconds:.0f}"


#: StarRead settings given with --star (perception.segconfig.StarRead NAME=V), for every log.
STAR_SETTINGS: dict[str, object] = {}

#: SegmentConfig settings given with --segment (perception.segconfig.SegmentConfig NAME=V,
#: plain fields: booleans and numbers), for every log.
SEGMENT_SETTINGS: dict[str, object] = {}


def settings_of(settings: list[str], defaults) -> dict[str, object]:
    """NAME=V settings of the NamedTuple ``defaults`` (booleans: 1, true or on)."""
    out: dict[str, object] = {}
    for item in settings:
        name, value = item.split("=", 1)
        cur = getattr(defaults, name)
        out[name] = value in ("1", "true", "on") if isinstance(cur, bool) else type(cur)(value)
    return out


def star_read_of(settings: list[str]) -> dict[str, object]:
    """StarRead NAME=V settings (booleans: 1, true or on)."""
    return settings_of(settings, StarRead())


def with_crossed(config, crossed: str):
    """The segmentation ``config`` with perception.crossed's door rule on or off
    (``default``: as the configuration has it), the --star and the --segment settings."""
    if STAR_SETTINGS:
        config = config._replace(star_read=config.star_read._replace(**STAR_SETTINGS))
    if SEGMENT_SETTINGS:
        config = config._replace(**SEGMENT_SETTINGS)
    if crossed == "default":
        return config
    return config._replace(crossed=CrossedConfig() if crossed == "on" else None)


def bench_perception(log: str, details: bool = False, detector: str = "lpm", crossed: str = "default",
                     drift: int | None = None, drift_kind: str = "default",
                     match_config: MatchConfig | None = None) -> list[str]:
    """Perception alone (no abducer): visits, visits at no true place, pass recall, passes
    read as several visits, star agreement, perception's time. ``detector``: ``lpm``
    (replay's default) or ``passes`` (perception.passes, pass by pass), for comparison;
    ``drift``, ``drift_kind``, ``match_config``: the log drifted and scan-matched, as bench's."""
    path = LOGS_DIR / log
    records, truth, _ = read_matched(log, drift, drift_kind, match_config)
    start = time.perf_counter()
    config = with_crossed(DETECTORS[detector], crossed)
    seg = segment_run(records, config)
    elapsed = time.perf_counter() - start
    ps = score_perception(truth, seg, records, str(path))
    if details:
        for v, visit in enumerate(seg.visits):
            laws = " ".join(f"{d.law[:3]}{round(math.degrees(d.heading_rad)) % 360}" for d in visit.star.dstates)
            print(f"  visit {v} scans {visit.first}-{visit.last} truth {ps.place_of_visit[v]} | {laws}",
                  file=sys.stderr)
    return [log.split(".")[0], role(log), detector, str(len(records)), str(len(seg.visits)),
            str(sum(t is None for t in ps.place_of_visit)), str(ps.passes), fmt(ps.pass_recall),
            str(ps.split_passes), fmt(star_agreement(seg, ps.place_of_visit)), f"{elapsed:.0f}"]


PERCEPTION_HEAD = ["log", "role", "detector", "scans", "visits", "visits at no place", "passes", "pass recall",
                   "passes split", "star agreement", "perception s"]

HEAD = ["log", "role", "scans", "visits", "travels", "splits", "places/paths/segs", "truth places met",
        "visits at no place", "pass recall", "place recall", "same P", "same R", "seg P", "seg R", "exact", "star agreement",
        "step median/max s", "perception s", "match s", "time s"]


def match_settings(settings: list[str]) -> MatchConfig:
    """The matcher's config with NAME=V settings (booleans: 1, true or on)."""
    return MatchConfig()._replace(**{k: v in ("1", "true", "on") if isinstance(getattr(MatchConfig(), k), bool)
                                     else type(getattr(MatchConfig(), k))(v)
                                     for k, v in (m.split("=", 1) for m in settings)})


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("logs", nargs="*", default=list(LOGS))
    ap.add_argument("--count-cap", type=int, default=1000)
    ap.add_argument("--pictures", metavar="DIR", help="write run_<log>.png there")
    ap.add_argument("--details", action="store_true", help="each visit's truth, map place and star (stderr)")
    ap.add_argument("--misperception", choices=["on", "off"], default="on",
                    help="the abducer's misperception (asp/misperception.lp), as replay's flag")
    ap.add_argument("--position", choices=["on", "off"], default="on",
                    help="the abducer's use of the visits' positions (asp/position.lp), as replay's flag")
    ap.add_argument("-c", "--const", action="append", default=[], metavar="NAME=V",
                    help="an encoding constant for the abducer (as clingo's -c), e.g. pos_near=150")
    ap.add_argument("--revisit-back", type=int, default=online.REVISIT_BACK, metavar="N",
                    help="the latest N visits the online abducer asks open_for_revisit about (1: session 6)")
    ap.add_argument("--revisit-open-most", type=int, default=online.REVISIT_OPEN_MOST, metavar="N",
                    help="at most N travels open_for_revisit opens (8: session 6)")
    ap.add_argument("--sweep", choices=["pairs", "flagged", "off"], default="pairs",
                    help="after the last visit, reopen the travels next to unrecognised revisits "
                         "(flagged: P2's items only; pairs: and coincident pairs kept apart; off: session 6)")
    ap.add_argument("--sweep-agreeing", choices=["on", "off"], default="on" if replay_module.SWEEP_AGREEING else "off",
                    help="after that sweep, reopen the travels around every kept-apart pair whose stars agree "
                         "as read (bridge.abduce.agreeing; default: as replay)")
    ap.add_argument("--joint-stars", choices=["on", "off"], default="on" if replay_module.JOINT_STARS else "off",
                    help="one star for the visits whose scans coincide (perception.jointstar; default: as replay)")
    ap.add_argument("--perception-only", action="store_true",
                    help="perception alone against the truth (no abducer): pass recall, star agreement")
    ap.add_argument("--detector", choices=sorted(DETECTORS), default="lpm",
                    help="perception's place detector: lpm (replay's default) or passes (perception.passes)")
    ap.add_argument("--crossed", choices=["on", "off", "default"], default="default",
                    help="doors the route crosses open a fragment on every pass (perception.crossed)")
    ap.add_argument("--drift", type=int, metavar="SEED",
                    help="add seeded odometry drift to a develop log (perception.drift): a raw-odometry proxy")
    ap.add_argument("--settle", metavar="W,K[,STRATEGY[,SWEEP[,HELD]]]|off|default", default="default",
                    help="the online abducer settles visits older than W visits, stable K steps, "
                         "solving with clasp's opt-strategy STRATEGY (bb), the end sweep freeing SWEEP visits around a revisit "
                         "and holding HELD of the others (prefix: the settled prefix; all) "
                         "(bridge.abduce.settle); default: as replay")
    ap.add_argument("--drift-kind", choices=sorted(DRIFT_KINDS), default="default",
                    help="with --drift: the default drift or perception.drift.STRONG")
    ap.add_argument("--scan-match", choices=["on", "off"], default=SCAN_MATCH_DEFAULT,
                    help="correct the poses by scan matching first (perception.scanmatch), as replay's flag")
    ap.add_argument("--match", action="append", default=[], metavar="NAME=V",
                    help="a scan matcher setting (perception.scanmatch.MatchConfig field), e.g. trust_deg=-1 (never keep the log's poses)")
    ap.add_argument("--star", action="append", default=[], metavar="NAME=V",
                    help="how each visit's star is read (a perception.segconfig.StarRead field), e.g. crossed_doors=on")
    ap.add_argument("--truth-dir", action="append", default=[], metavar="DIR",
                    help="also score each replay against DIR/<log>.truth.json (an earlier version of a fixture): "
                         "one more row per DIR")
    ap.add_argument("--segment", action="append", default=[], metavar="NAME=V",
                    help="a perception.segconfig.SegmentConfig field (booleans, numbers), e.g. door_places=on")
    args = ap.parse_args(argv)
    STAR_SETTINGS.update(star_read_of(args.star))
    SEGMENT_SETTINGS.update(settings_of(args.segment, SegmentConfig()))
    EXTRA_TRUTHS.extend(args.truth_dir)
    match_config = match_settings(args.match)
    settle = (None if args.settle == "default" else False if args.settle == "off"
              else Settle(*[int(x) if x.isdigit() else x for x in args.settle.split(",")]))
    online.REVISIT_OPEN_MOST = args.revisit_open_most
    online.REVISIT_BACK, online.SWEEP, online.SWEEP_PAIRS = (args.revisit_back, args.sweep != "off",
                                                            args.sweep == "pairs")
    replay_module.SWEEP_AGREEING = args.sweep_agreeing == "on"
    replay_module.JOINT_STARS = args.joint_stars == "on"
    head = PERCEPTION_HEAD if args.perception_only else HEAD
    print("| " + " | ".join(head) + " |")
    print("|" + "---|" * len(head))
    for log in args.logs:
        if args.perception_only:
            rows = [bench_perception(os.path.basename(log), args.details, args.detector, args.crossed,
                                   args.drift, args.drift_kind, match_config if args.scan_match == "on" else None)]
        else:
            rows = bench(os.path.basename(log), args.count_cap, args.details, args.pictures,
                        args.misperception == "on", args.detector, args.position == "on",
                        {k: int(v) for k, v in (c.split("=", 1) for c in args.const)}, args.crossed,
                        args.drift, args.scan_match == "on", args.drift_kind, match_config, settle)
        for row in rows:
            if args.drift is not None:
                row[0] += f" + {'strong ' if args.drift_kind == 'strong' else ''}drift seed {args.drift}"
            print("| " + " | ".join(row) + " |", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
