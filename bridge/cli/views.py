"""``python -m bridge explore --mode views``: the classic view-based
exploration, its facts, map.json and pictures."""
from __future__ import annotations

import argparse
import os
import sys
import time

from bridge.abduce.views import consistent, preferred_view_map
from bridge.agents.views import explore_views_world
from bridge.cli.common import world_and_noise_or_report
from bridge.cli.interrupt import EXIT_INTERRUPTED, StopRequest
from bridge.report.mapjson import write_map_json
from bridge.report.outputs import OutputFolder
from bridge.report.pictures import draw_counts
from bridge.report.truth import truth_counts, truth_verdict
from bridge.report.viewmap import views_map_json
from bridge.report.world_pictures import draw_world


def run_views(args: argparse.Namespace) -> int:
    """The ``explore --mode views`` command: explore, write facts.lp,
    map.json, counts.png (both modes) and world.png; exit 0, 1 when no map
    explains the views, 2 on an input error."""
    if args.count_cap < 1:
        print(f"input error: --count-cap {args.count_cap}: must be at least 1", file=sys.stderr)
        return 2
    loaded = world_and_noise_or_report(args)
    if loaded is None:
        return 2
    world, noise = loaded
    start = time.perf_counter()
    views = getattr(args, "views", None) or "laser"
    print(f"exploring {args.world} the classic way ({views} views, seed {args.seed}); "
          f"one line per travel, counted after the turns at the place reached:")
    with StopRequest() as stop:
        run = explore_views_world(world, seed=args.seed, max_travels=args.max_travels,
                                  cap=args.count_cap, views=views, stop=stop.reason, noise=noise)
    print(f"stopped: {run.stopped} ({time.perf_counter() - start:.1f} s)")
    vm = preferred_view_map(run.obs)
    with StopRequest("finishing the output folder first"):
        data = _write(args, world, run, vm, views)
    if vm is None:
        print("no map explains the views: wrote facts.lp only", file=sys.stderr)
        return EXIT_INTERRUPTED if run.interrupted else 1
    verdict = truth_verdict(data["truth"], (data["num_places"], data["num_paths"], data["num_segments"]))
    if data["trace_splits"]:
        print(f"steering trace split at visit(s) {data['trace_splits']}")
    more = "+ (cap reached: a lower bound)" if data["candidates_capped"] else ""
    stopped = f"INTERRUPTED ({run.interrupted}): " if run.interrupted else ""
    print(f"{stopped}preferred view map: {data['num_places']} places, {len(set(vm.dstate_of.values()))} "
          f"dstates, {data['num_paths']} paths, {data['num_segments']} segments{verdict}; "
          + ("unique" if data["unique"] else "NOT unique: other maps are as simple")
          + f"; {data['candidates']}{more} candidate maps")
    ident = run.true_identification()
    if ident is not None:
        print("the true map (as the robot truly faced) is "
              + ("a candidate map" if consistent(run.obs, ident) else
                 "NOT a candidate map: the views contradict it")
              + f"; true map: {len(set(ident.values()))} dstates")
    steer = run.steering.results[-1].map if run.steering.results else None
    if steer is not None:
        print(f"steering (local topology) map: {steer.num_places} places, {steer.num_paths} paths, "
              f"{steer.num_segments} segments; {run.lpm_counts[-1]} candidate maps")
    print(f"wrote {args.out}/: facts.lp map.json counts.png world.png")
    return EXIT_INTERRUPTED if run.interrupted else 0


def _write(args: argparse.Namespace, world, run, vm, views: str) -> dict | None:
    """facts.lp and, when a view map exists, map.json, counts.png and world.png:
    staged, then renamed into ``args.out``; returns map.json (None without a map)."""
    with OutputFolder(args.out) as folder:
        with open(os.path.join(folder.staging, "facts.lp"), "w", encoding="utf-8") as handle:
            handle.write(f"% classic view facts: python -m bridge explore --world {args.world} "
                         f"--mode views --views {views} --seed {args.seed}\n")
            if run.interrupted:
                handle.write(f"% interrupted: {run.interrupted}\n")
            handle.write(run.obs.to_text())
        data = None
        if vm is not None:
            data = views_map_json(run, vm, truth_counts(world))
            data["interrupted"] = run.interrupted or None
            write_map_json(os.path.join(folder.staging, "map.json"), data)
            draw_counts({"views (classic)": run.counts, "local topology (LPM)": run.lpm_counts},
                        os.path.join(folder.staging, "counts.png"),
                        capped={"views (classic)": run.capped, "local topology (LPM)": run.lpm_capped},
                        title=f"{args.world}: candidate maps after each travel")
            draw_world(world, run.steering, os.path.join(folder.staging, "world.png"))
    return data
