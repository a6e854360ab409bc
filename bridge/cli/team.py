"""``python -m bridge explore --world W --robots N``: team exploration, its
outputs (the one online writer, plus trajectories.png) and its score."""
from __future__ import annotations

import argparse
import os
import sys
import time as wallclock

from bridge.abduce.online import OnlineRun
from bridge.abduce.progress import console, finish
from bridge.agents.eyes import appearance_consts
from bridge.agents.team.loop import explore_team
from bridge.agents.team.members import TeamError, random_kidnap_time
from bridge.agents.team.pictures import draw_trajectories
from bridge.agents.team.scoring import appearance_report, score
from bridge.cli.common import load_world, noise_from_args
from bridge.cli.interrupt import EXIT_INTERRUPTED, StopRequest
from bridge.report.outputs import OutputFolder, write_outputs
from bridge.report.summary import summary_line
from bridge.report.truth import truth_counts, truth_verdict


def parse_kidnap(text: str | None, seed: int = 0) -> tuple[int, int] | None:
    """``ROBOT:TRAVELS`` (e.g. ``1:2``; TRAVELS ``random``: 1 to 4, drawn
    from ``seed``, so the same seed kidnaps at the same time) or None."""
    if text in (None, ""):
        return None
    try:
        a, b = str(text).split(":")
        if b == "random":
            return int(a), random_kidnap_time(seed)
        return int(a), int(b)
    except ValueError:
        raise TeamError(f"--kidnap wants ROBOT:TRAVELS (e.g. 1:2 or 1:random), got {text!r}") from None


def _explore_with_progress(world, args: argparse.Namespace, start: str, kidnap, appearance: str, stop):
    """explore_team, with a progress bar on a terminal (one line per visit otherwise)."""
    out = console(None, "team visits")
    try:
        return explore_team(world, args.robots, seed=args.seed, start=start, max_travels=args.max_travels,
                            kidnap=kidnap, cap=args.count_cap, appearance=appearance, stop=stop, out=out,
                            noise=noise_from_args(args),
                            kidnap_same_size=getattr(args, "kidnap_to", "different") == "same")
    finally:
        finish(out)


def run_team(args: argparse.Namespace) -> int:
    """``python -m bridge explore --robots N`` (N > 1, or any N routed here):
    explore with a team, write facts.lp, map.json, map.png and trajectories.png
    to ``args.out``. Reads ``args.world, .out, .robots, .seed, .max_travels,
    .count_cap, .mode`` and, when present, ``args.start`` (dispersed|same) and
    ``args.kidnap`` (ROBOT:TRAVELS) and ``args.appearance`` (off|hard|soft). Exit 0 with a map, 1 without, 2 on an
    input error."""
    if getattr(args, "mode", "lpm") != "lpm":
        print("input error: team exploration runs in --mode lpm only", file=sys.stderr)
        return 2
    try:
        world = load_world(args.world)
        start = getattr(args, "start", None) or "dispersed"
        kidnap = parse_kidnap(getattr(args, "kidnap", None), args.seed)
        noise_from_args(args)                      # a bad level is an input error before the run
        if world.truth is None:
            raise TeamError(f"world {args.world!r} has no ground truth: team starts are true places")
        begun = wallclock.perf_counter()
        print(f"exploring {args.world} with {args.robots} robots ({start} start, seed {args.seed}); "
              "one line per visit:")
        appearance = getattr(args, "appearance", None) or "off"
        with StopRequest() as stop:
            run = _explore_with_progress(world, args, start, kidnap, appearance, stop.reason)
    except (TeamError, ValueError) as exc:
        print(f"input error: {exc}", file=sys.stderr)
        return 2
    print(f"stopped: {run.stopped} ({wallclock.perf_counter() - begun:.1f} s)")
    result = run.result
    if result is None or result.map is None:
        print("no map: nothing to write", file=sys.stderr)
        return EXIT_INTERRUPTED if run.interrupted else 1
    result.candidates, result.capped = run.abducer.count(args.count_cap)
    online = OnlineRun(obs=run.obs, result=result, counts=[r.candidates for r in run.results],
                       capped=[r.capped for r in run.results], cuts=list(run.cuts))
    with StopRequest("finishing the output folder first"):
        data = _write(args, world, run, online, appearance_consts(appearance))
    s = score(world, run, start)
    for m in run.members:
        print(f"robot {m.index}: start at true place {m.start_place}, {m.travels} travels, "
              f"visits {m.visits[:12]}{'...' if len(m.visits) > 12 else ''}"
              + (f"; dropped out {m.lost}" if m.lost else ""))
    if run.cuts:
        print(f"trace split at visit(s) {run.cuts}" + (f" (kidnap arrival: visit {run.kidnap_visit})"
                                                        if run.kidnap_visit is not None else ""))
    cover = "never" if s.cover_time is None else f"{s.cover_time:.1f} s ({s.cover_travels} travels)"
    print(f"every true segment travelled: {cover}; end {s.end_time:.1f} s; "
          f"repeat coverage rate {s.node_repeat:.0f} % (places), {s.segment_repeat:.0f} % (segments)")
    print(summary_line(data, truth_verdict(data["truth"], (s.places, s.paths, s.segments))))
    if run.obs.looks_same or run.obs.looks_different:
        print("appearance facts against the truth: " + appearance_report(run))
    print(f"wrote {args.out}/: facts.lp map.json map.png counts.png trajectories.png map.tmap2.yaml "
          f"map.graphml index.html")
    return EXIT_INTERRUPTED if run.interrupted else 0


def _write(args: argparse.Namespace, world, run, online: OnlineRun, consts) -> dict:
    """Every output of the team run, staged and then renamed into ``args.out``."""
    with OutputFolder(args.out) as folder:
        data = write_outputs(online, folder.staging, truth=truth_counts(world),
                             title=f"{args.world}, {args.robots} robots: preferred map, relaxed layout",
                             constants=consts, interrupted=run.interrupted, place_of_visit=run.true_place_of)
        draw_trajectories(world, run, os.path.join(folder.staging, "trajectories.png"))
    return data
