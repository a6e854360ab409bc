"""Each visit's scans kept, to read its star again offline (issue 13, session 13):
why a wide junction's star is not the same on every visit.

``PYTHONPATH=. .venv/bin/python benchmarks/wild_visits.py capture --wide wider --follower
--world WORLD --out DIR``: explore ``WORLD`` as :mod:`benchmarks.trace_wild` does and
pickle, per visit, the scans the star was read from (the robot's buffer), its centre,
arrival heading, the star used, the robot's true pose and its odometry pose, and the
true place (``DIR/visits.pkl``); it also prints each leave's travel legs (reason, length, true
end point), how many travel steps the law follower's wide fallback would have changed after
each visit (``sim.control.WIDE_LAWS``, when it is off), and with ``--shadow SETTINGS`` every
travel step where a second stop detector, with those wide settings, would see another place
state than the run's (session 14: how a comfort-band office's run under a wide setting first
departs from its run with the defaults, without a second exploration).

``... wild_visits.py reread --visits DIR/visits.pkl [--wide ...] [--picture DIR] [--only 3,11]``:
read every visit's star again from its own scans with the settings named (the capture's
are not remembered), compare it with the true place's star (:func:`matches_truth`: size,
laws in clockwise order, reverses) and print one line per visit; ``--picture`` draws
each chosen visit's LPM (skeleton, gateways, dstates).

Use development worlds only: never the lists of ``benchmarks/bench_heldout.py``.
"""
from __future__ import annotations

import argparse
import math
import os
import pickle
import sys

from benchmarks.ablate_wild import add_wide_arguments, switched
from bridge.agents import robot as robot_module
from bridge.agents import seeing
from bridge.agents.explore import explore_world
from bridge.report.truth import truth_counts, truth_score, visit_true_places
from perception.detector import PlaceDetector, star_from_scans
from perception.draw import draw_lpm
from perception.lpm import build_lpm
from perception.skeleton import build_skeleton_graph
from sim.control import LawFollower
from sim.worlds import load


def matches_truth(star, true_star) -> bool:
    """The star read has the true star's size, and under one rotation of its clockwise
    order the same laws and the same reverse pairs (headings not compared: the odometry
    frame drifts)."""
    if star is None:
        return False
    k = len(star.dstates)
    if k != len(true_star):
        return False
    for r in range(k):
        ok = all(star.dstates[i].law == true_star[(i + r) % k].law
                 and (star.dstates[i].reverse_index + r) % k == true_star[(i + r) % k].reverse
                 for i in range(k))
        if ok:
            return True
    return False


def short(star) -> str:
    """'heading:law/reverse' of each dstate."""
    return " ".join(f"{math.degrees(d.heading_rad):.0f}:{d.law[:2]}/{d.reverse_index}"
                    for d in star.dstates) if star else "-"


def _dump(out: str, data: dict) -> None:
    """Write a capture to ``out/visits.pkl``."""
    os.makedirs(out, exist_ok=True)
    with open(os.path.join(out, "visits.pkl"), "wb") as fh:
        pickle.dump(data, fh)


def shadowed(shadow: frozenset[str], visits: list, steps: list | None = None) -> tuple:
    """A stop test that also feeds every scan to a detector with the wide settings ``shadow``
    and prints each step whose (in place, entered, core) differs from the one the run uses:
    where those settings would have stopped a travel elsewhere; each such step's LPM (the
    run's detector's, an occupancy grid with its origin) is appended to ``steps`` when given,
    to read it again offline with either setting. Returns (new, old) _stop."""
    original = robot_module.SimRobotAgent._stop
    twins: dict[int, PlaceDetector] = {}

    def stop(self, scan, odom):
        said = original(self, scan, odom)
        if id(self._detector) not in twins:
            twins.clear()
            used = seeing.WIDE
            seeing.WIDE = shadow
            twins[id(self._detector)] = PlaceDetector(seeing.detector_config())
            seeing.WIDE = used
        twin, pscan = twins[id(self._detector)], self.buffer[-1][0]
        used_state = self._detector._state
        state = twin.update(pscan, self.buffer[-1][1])
        a = (used_state.in_place, used_state.entered, used_state.core_xy)
        b = (state.in_place, state.entered, state.core_xy)
        if a[:2] != b[:2] or (a[2] is None) != (b[2] is None) or (a[2] and math.dist(a[2], b[2]) > 0.05):
            p = self.robot.pose
            print(f"shadow: after visit {len(visits) - 1} at true ({p.x:.2f}, {p.y:.2f}) used {a} shadow {b}"
                  f" [{short(state.star)}]")
            if steps is not None:
                lpm = self._detector.lpm
                steps.append({"after": len(visits) - 1, "true_xy": (p.x, p.y), "odom": self.buffer[-1][1],
                              "used": a, "shadow": b, "occupancy": lpm.occupancy(), "origin": lpm.origin,
                              "resolution": lpm.resolution})
        return said

    return stop, original


def capture(world_name: str, seed: int, out: str, max_travels: int = 150,
            shadow: frozenset[str] | None = None) -> list[dict]:
    """Explore ``world_name`` and keep every visit (see the module text)."""
    world = load(world_name)
    visits: list[dict] = []
    steps: list[dict] = []
    if shadow is not None:
        robot_module.SimRobotAgent._stop, stop_before = shadowed(shadow, visits, steps)
    original = robot_module.SimRobotAgent.perceive

    def perceive(self, arrival_heading):
        star = original(self, arrival_heading)
        centre = self.core if self.core is not None else (self.robot.odom.x, self.robot.odom.y)
        pose, odom = self.robot.pose, self.robot.odom
        place = world.truth.place_at(pose.x, pose.y, radius=2.0)
        visits.append({"buffer": list(self.buffer), "centre": tuple(centre), "star_centre": star.center,
                       "arrival": arrival_heading, "star": star, "true_xy": (pose.x, pose.y, pose.theta),
                       "odom": (odom.x, odom.y, odom.theta), "place": place})
        if len(visits) % 10 == 0:   # a long run can be read before it ends
            _dump(out, {"world": world_name, "visits": visits, "cuts": [], "stopped": "(running)"})
        return star

    fires: dict[int, int] = {}
    narrow_walls = LawFollower._walls

    def walls(self, scan):
        # the wide follower's walls beside the ones used: where would it fire (a travel
        # leaves visit len(visits) - 1)?
        got = narrow_walls(self, scan)
        if not self.wide:
            self.wide = True
            wide = narrow_walls(self, scan)
            self.wide = False
            if wide[2] != got[2]:
                fires[len(visits) - 1] = fires.get(len(visits) - 1, 0) + 1
        return got

    original_leave, original_travel = robot_module.SimRobotAgent.leave, robot_module.travel

    def leave(self, heading, law, *args, **kwargs):
        # each leave (after visit len(visits) - 1): heading, law, and every travel leg's ending
        legs.append({"after": len(visits) - 1, "heading": heading, "law": law, "legs": []})
        return original_leave(self, heading, law, *args, **kwargs)

    def leg(robot, law, stop=None, **kwargs):
        result = original_travel(robot, law, stop, **kwargs)
        p = robot.pose
        legs[-1]["legs"].append((result.reason, round(result.distance, 2), round(p.x, 2), round(p.y, 2)))
        return result

    legs: list[dict] = []
    robot_module.SimRobotAgent.perceive = perceive
    robot_module.SimRobotAgent.leave, robot_module.travel = leave, leg
    LawFollower._walls = walls
    try:
        run = explore_world(world, seed=seed, max_travels=max_travels, count=False, cap=1000, out=sys.stdout)
    finally:
        robot_module.SimRobotAgent.perceive = original
        LawFollower._walls = narrow_walls
        robot_module.SimRobotAgent.leave, robot_module.travel = original_leave, original_travel
        if shadow is not None:
            robot_module.SimRobotAgent._stop = stop_before
    for item in legs:
        print(f"leave after visit {item['after']}: heading {math.degrees(item['heading']):.0f} deg by "
              f"{item['law']}, legs (reason, m, true x, y) {item['legs']}")
    print(f"wide follower would fire (steps) on the travel after visits: {dict(sorted(fires.items()))}")
    result = run.results[-1]
    score = truth_score(result.map, truth_counts(world), visit_true_places(world, [v.true_xy for v in run.visits]))
    _dump(out, {"world": world_name, "visits": visits, "cuts": run.cuts, "stopped": run.stopped, "leaves": legs,
                "shadow_steps": steps})
    print(f"{world_name}: {result.map.num_places} places of {score['num_places']}, true map {score['correct']}, "
          f"unique {result.unique}, trace splits at visits {run.cuts}; {run.stopped}")
    return visits


def reread(path: str, only: set[int] | None, picture: str | None) -> int:
    """Read every visit's star again (the current settings) and compare it with the truth."""
    with open(path, "rb") as fh:
        data = pickle.load(fh)
    world = load(data["world"])
    cfg = seeing.star_config()
    right = 0
    for v, rec in enumerate(data["visits"]):
        if only and v not in only:
            continue
        star = star_from_scans(rec["buffer"], rec["star_centre"], rec["arrival"], cfg)
        place = rec["place"]
        true_star = world.truth.places[place].star if place is not None else ()
        used_ok, again_ok = matches_truth(rec["star"], true_star), matches_truth(star, true_star)
        right += again_ok
        truth_s = " ".join(f"{math.degrees(d.heading):.0f}:{d.law[:2]}/{d.reverse}" for d in true_star)
        print(f"visit {v:3d} true {place} [{truth_s}] used {'ok ' if used_ok else 'BAD'} [{short(rec['star'])}]"
              f" again {'ok ' if again_ok else 'BAD'} [{short(star)}]", flush=True)
        if picture:
            os.makedirs(picture, exist_ok=True)
            lpm = build_lpm(rec["buffer"], rec["star_centre"], cfg.lpm)
            graph = build_skeleton_graph(lpm.occupancy(), lpm.resolution, cfg.skeleton)
            draw_lpm(lpm, graph, star, os.path.join(picture, f"visit{v:03d}.png"),
                     f"{data['world']} visit {v} true place {place}: {short(star)}", rec["odom"][:2])
    n = len(data["visits"]) if not only else len(only)
    print(f"{data['world']}: {right} of {n} stars read again match the truth; capture cuts {data['cuts']}; "
          f"{data['stopped']}")
    return 0


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("mode", choices=("capture", "reread"))
    add_wide_arguments(ap)
    ap.add_argument("--world")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--out", default="out/visits")
    ap.add_argument("--max-travels", type=int, default=150)
    ap.add_argument("--visits", help="a capture's visits.pkl")
    ap.add_argument("--only", default="", help="comma list of visit numbers")
    ap.add_argument("--picture", default=None)
    ap.add_argument("--shadow", default=None, help="capture: wide settings of a second stop detector")
    args = ap.parse_args(argv)
    if not switched(args):
        return 2
    if args.mode == "capture":
        if not args.world:
            print("input error: capture needs --world", file=sys.stderr)
            return 2
        shadow = None if args.shadow is None else frozenset(n for n in args.shadow.split(",") if n and n != "none")
        capture(args.world, args.seed, args.out, args.max_travels, shadow)
        return 0
    only = {int(x) for x in args.only.split(",") if x.strip()} or None
    return reread(args.visits, only, args.picture)


if __name__ == "__main__":
    raise SystemExit(main())
