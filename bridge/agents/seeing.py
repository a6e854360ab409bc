"""perception's configuration as the simulated robot uses it: what it sees as
a place, a gateway, a fragment and its law (``detector_config``,
``star_config``). The shared perception modules keep their old defaults (log
replay is unchanged); every field the robot sets differently is named here,
with why."""
from __future__ import annotations

from perception import lawband
from perception.detector import DetectorConfig
from perception.gateways import JUNCTION_LINK_MIN_M
from perception.lawband import WIDE_LAW_OPEN_M, WIDE_LAW_WALL_M
from perception.places import PlaceCoreConfig
from perception.star import StarConfig

#: Side of the LPM a place's star is read from (metres): large enough that the
#: corridors leaving a wide place (an 8 m atrium) are seen beyond their gateways.
STAR_LPM_M = 16.0
#: Metres: a frontier piece shorter than this is a gap in a wall seen at a
#: grazing angle, not unexplored space a path leaves through (no fragment
#: opens through less than a 1.1 m gateway, 2 x min_gateway_halfwidth_m).
MIN_FRONTIER_M = 1.0
#: Metres: a frontier piece wholly this close to seen walls is a wall seen in
#: bits at a grazing angle (below the narrowest gateway's 0.55 m half-width).
FRONTIER_WALL_M = 0.4
#: A corridor running straight through a core this many times as far from the
#: walls as its gateways crosses a hall: a place (gateways bound it).
HALL_RATIO = 1.5
#: Metres: and only when that core is this far from the walls. A hall is 6-8 m across
#: (sim.wildoffice.HALLS; random offices' 7 m), its core 3 m or more from them; a 1.3 m corridor
#: widened to 2.7 m by an alcove (a recess) is not a hall, though its core is twice as far
#: from the walls as its gateways (session 16, develop wild-office:3:17001: a place in the middle
#: of a corridor, visited twice, a map of 7 places for 6 called unique and done). 0: any.
HALL_MIN_CLEARANCE_M = 2.0
#: Square metres: an obstacle standing alone in free space, with the shadow the
#: scans leave behind it, up to this size is clutter (a box, a bin: at most
#: 0.8 m a side), filled in before the skeleton, so it makes no loop of
#: medial axis around it and no gateway beside it (perception's 0.02 m2 is
#: noise-sized, kept for log replay).
CLUTTER_FILL_M2 = 1.5
#: Metres: and only a box-shaped one (``SkeletonConfig.obstacle_min_side_m``,
#: ``obstacle_max_side_m``): its seen cells spread at least this across ...
#: A wall seen from both sides (a room's front seen through its door, free on
#: both sides of it) is a line, 0.14-0.19 m across after the skeleton's
#: dilation; the wild offices' boxes seen from several sides spread 0.40-0.45 m
#: (session 9, on develop random offices 3:3006 and wild office 3:3001). Filling
#: such lines by area alone erased room fronts up to 5 m long and made develop
#: random offices 3:3002, 3:3006, 3:3011, 4:3002 go wrong (session 9 ablation).
CLUTTER_MIN_SIDE_M = 0.25
#: ... and at most this along (a 0.8 m box, dilated, seen all round: 1.3 m).
CLUTTER_MAX_SIDE_M = 1.5
#: Degrees: two gateways share a path fragment (the path continues through the
#: place) when their outward headings are within this of opposite. A path
#: continues through a place when it bends by at most 15 degrees there (the
#: ground truth's rule, ``sim.wildoffice.PAIR_DEG``) and two paths meet at 40
#: degrees or more from straight (``APART_DEG``): the robot's threshold lies
#: midway, 12.5 degrees from each for the error of a gateway's heading.
#: (Perception's 45 degrees, kept for log replay, pairs a junction 40-45
#: degrees from straight as one path through it.)
PAIR_ANGLE_DEG = 27.5
#: Metres: a gateway this wide (half-width) opens a fragment when the corridor
#: beyond it is seen walled for 3 m (``GatewayConfig.min_walled_gateway_halfwidth_m``;
#: perception's 0.55 m minimum stays for openings into unexplored space). The
#: wild offices' narrowest corridor, 1.2 m, measures 0.51 m at a dead end (develop
#: ``wild-office:3:5001``: no place at the start); a comfort-band alcove (1.0 m,
#: about 0.45 measured) is 0.6 m deep and a door opens into a room that widens, so
#: neither is walled for 3 m.
WALLED_GATEWAY_HALFWIDTH_M = 0.45
#: Degrees: a bend of the medial axis, measured over a corridor's width either side
#: (``PlaceCoreConfig.turn_window_per_width`` 1.0), is a corner place when it turns by more
#: than this. The ground truth calls a bend of more than 15 degrees a corner
#: (``sim.wildoffice.PAIR_DEG``) and the wild offices' corners turn by 40 degrees or more
#: (``APART_DEG``): midway, as :data:`PAIR_ANGLE_DEG`. Measured over one width, hand-drawn
#: bends read 0.8-0.9 of their turn (a 45-degree corner 37, a 20-degree bend 15, in
#: corridors 1.2-4 m wide; perception's 50 degrees over 1.2 m misses a 63-degree corner in a
#: corridor 2.4 m or wider, develop ``wild-office:4:12001:3``: no place at the start).
TURN_DEG = 27.5
#: Corridor widths either side of a bend over which its turn is measured (see TURN_DEG).
TURN_WINDOW_PER_WIDTH = 1.0
#: A dead end's core moves out of the corner of a skewed end wall to where the clearance
#: reaches this share of its largest over the next metre (``PlaceCoreConfig.deadend_plateau_ratio``):
#: a clearance profile within 10 % of flat, the corridor's own half-width.
DEADEND_PLATEAU_RATIO = 0.9
#: Read a place with the wide-corridor rules of :func:`turn_star_config` (corners by
#: :data:`TURN_DEG`, dead ends by :data:`DEADEND_PLATEAU_RATIO`, 1.2 m corridors by
#: :data:`WALLED_GATEWAY_HALFWIDTH_M`) where the robot must find one and the usual rules see
#: none: at the start, and where a travel ended at a wall (else the run ends there). Everywhere
#: else the usual rules stand, so a run that never needs them is the run without them.
TURNS_WHERE_NONE = True


#: The wild-office settings, each by name: ``band`` (the star's laws named by
#: the wide law band, corridors up to 5 m travelled), ``wider`` (the wide band
#: asked only where the narrow one names a fragment ``none``: every law the
#: narrow band names is kept; session 10, because ``band`` changed comfort-band
#: routes and lost develop ``random-office:6:3002``; since session 12 an inward
#: projection the narrow band calls ``none`` is judged by the wide band too, so a
#: 3-5 m corridor's dead end reads ``deadend``), ``junctions`` (gateways
#: read through a wide junction's second branch point), ``pairing``
#: (:data:`PAIR_ANGLE_DEG`), ``clutter`` (:data:`CLUTTER_FILL_M2`), ``narrow``
#: (:data:`WALLED_GATEWAY_HALFWIDTH_M`: 1.2 m corridors), ``turns`` (the corner rule of
#: :data:`TURN_DEG` everywhere, not only where :data:`TURNS_WHERE_NONE` asks it), ``walls``
#: (with ``wider``: a wall-following law of the narrow band is ``midline`` where the wide band
#: sees the other wall too: a 3-5 m corridor read off its axis, session 13). The law
#: follower's wide fallback is ``sim.control.WIDE_LAWS``.
WIDE_SETTINGS = ("band", "wider", "junctions", "pairing", "clutter", "narrow", "turns", "walls", "gated",
                 "mouths")
#: Metres (half-width): with ``mouths`` (and ``wider``), the wide band is asked only beyond a gateway
#: this wide, a wide corridor's mouth (``perception.gateways.JUNCTION_LINK_MIN_M``: wider than any
#: comfort-band corridor, 2.4 m). With ``gated`` (and ``wider``) the travel's stop test
#: (:func:`detector_config`) reads laws by the narrow band alone and only a visit's star
#: (:func:`star_config`) asks the wide one: in the stop test a law decides only whether a lone
#: fragment whose inward projection crosses open space is a place, and the wide band read a
#: half-seen hall's inward projection ``deadend`` a metre before the hall, so the robot stopped
#: elsewhere (session 14, develop random-office:5:3004, which then ended in a trace split); a
#: wide corridor's dead end is still found where its end wall stops the travel.
WIDE_GATEWAY_HALFWIDTH_M = JUNCTION_LINK_MIN_M
#: The wild-office settings switched on: NONE by default. Session 8 scored them
#: all on once (held-out random offices 12/12 -> 8/12, wild 1/8 -> 0/8).
#: Session 9's ablation on development worlds
#: (docs/results/heldout-and-noise.md, wild offices, session 9): no setting alone broke a develop
#: random office; the four broken with all on came back with clutter filled
#: only when box-shaped (:data:`CLUTTER_MIN_SIDE_M`). Frozen then as band,
#: pairing, clutter and the follower's wide fallback (develop wild offices
#: 0 -> 3 of 11, develop random offices 14 of 14 kept), scored once on the
#: held-out lists: random offices 10 -> 8 of the 10 scored
#: (``random-office:4:2002``, ``6:2001`` lost), so by the held-out rule they
#: do not land and stay off. Session 15: ON as ``wider,clutter,junctions,walls,gated`` (F, session
#: 14's candidate) with the law follower's wide fallback, after ``junctions`` no longer reads a
#: half-seen hall through as a wide junction (``perception.gateways._disc_seen``): develop
#: random-office:6:3001 true again, every comfort-band develop map true, develop wild-office:3:3001
#: true; held-out random offices 12 of 12 (docs/results/heldout-and-noise.md, "Issue 13 (wild
#: offices), session 15").
#: Turned OFF again at the session's end: on the merged main (with the hall look's matched poses)
#: the lead's FRESH15 gave a wrong map called unique and done (wild-office:3:17001, 7 places for 6)
#: and the fixed held-out list lost random-office:5:2001 (44 places for 22 at the cap); with these
#: settings, WIDE_LAWS, lookmatch.MATCH_LOOK and robot.EXCURSION_ASIDE off both runs are as before
#: (5:2001 true, unique, done; 3:17001 not said done). Session 16 ran them apart
#: (docs/results/heldout-and-noise.md, "Issue 13, session 16"): it is these settings
#: (with WIDE_LAWS) TOGETHER with lookmatch.MATCH_LOOK. Each alone keeps 5:2001 true and says
#: 3:17001 is not done; the pair gives exactly the all-on runs (3:17001 7 for 6 said done, 5:2001
#: 38 for 22, not unique), and EXCURSION_ASIDE changes neither. 3:17001's extra place was a corridor widened by an alcove read
#: as a hall (HALL_MIN_CLEARANCE_M mends it: all three on, the true map), 5:2001 (held out, its
#: visits not inspected) stays lost with that mend, so the pair stays off.
WIDE: frozenset[str] = frozenset()


def detector_config() -> DetectorConfig:
    """perception's detector configuration as the robot uses it: a dead end is
    where the robot's scans saw the end wall ahead of the medial axis' end
    (``PlaceCoreConfig.deadend_ahead``), whatever unexplored space lies beside
    it; a few unseen cells in a wall, or a wall seen in bits, are no frontier
    (``min_frontier_m``, ``frontier_wall_m``); and
    a hall the path runs straight through is a place (``hall_ratio``, ``hall_min_clearance_m``); and
    with the settings named in :data:`WIDE` (none by default), fragments are named by the wide law
    band its control laws reach (:mod:`perception.lawband`: corridors up to
    5 m wide are travelled); a
    wide junction's medial axis, which branches more than once and runs
    round clutter, is read through (``through_junctions``,
    ``obstacle_fill_m2``)."""
    base = DetectorConfig()
    robot = base._replace(hall_ratio=HALL_RATIO, hall_min_clearance_m=HALL_MIN_CLEARANCE_M,
                          cores=base.cores._replace(deadend_ahead=True),
                          skeleton=base.skeleton._replace(min_frontier_m=MIN_FRONTIER_M,
                                                          frontier_wall_m=FRONTIER_WALL_M))
    on = WIDE
    star, skeleton, gateway = robot.star, robot.skeleton, robot.gateway
    if lawband.ROBOT_LAW_OPEN_M is not None:   # the truth's open side (perception.lawband)
        star = star._replace(law_open_m=lawband.ROBOT_LAW_OPEN_M)
    if "band" in on:
        star = star._replace(law_wall_m=WIDE_LAW_WALL_M, law_open_m=WIDE_LAW_OPEN_M)
    elif "wider" in on and "gated" not in on:
        star = wider_star(star, on)
    if "pairing" in on:
        star = star._replace(pair_angle_deg=PAIR_ANGLE_DEG)
    if "junctions" in on:
        gateway = gateway._replace(through_junctions=True)
    if "narrow" in on:
        gateway = gateway._replace(min_walled_gateway_halfwidth_m=WALLED_GATEWAY_HALFWIDTH_M)
    if "turns" in on:
        robot = robot._replace(cores=turn_cores(robot.cores))
    if "clutter" in on:
        skeleton = skeleton._replace(obstacle_fill_m2=CLUTTER_FILL_M2, obstacle_min_side_m=CLUTTER_MIN_SIDE_M,
                                     obstacle_max_side_m=CLUTTER_MAX_SIDE_M)
    return robot._replace(gateway=gateway, star=star, skeleton=skeleton)


def turn_cores(cores: PlaceCoreConfig) -> PlaceCoreConfig:
    """``cores`` with the wide-corridor rules: the corner rule of :data:`TURN_DEG` (a bend
    measured over a corridor's width) and a dead end's core where the clearance stops rising
    (:data:`DEADEND_PLATEAU_RATIO`)."""
    return cores._replace(turn_deg=TURN_DEG, turn_window_per_width=TURN_WINDOW_PER_WIDTH,
                          deadend_plateau_ratio=DEADEND_PLATEAU_RATIO)


def turn_star_config() -> DetectorConfig:
    """:func:`star_config` with the rules for corridors outside the comfort band, asked where
    the robot must find a place and the usual rules see none (:data:`TURNS_WHERE_NONE`): a
    corner measured over the corridor's width (:data:`TURN_DEG`), a dead end's core where the
    clearance stops rising (:data:`DEADEND_PLATEAU_RATIO`), and a 1.2 m corridor's gateway
    opening a fragment when the corridor is seen walled (:data:`WALLED_GATEWAY_HALFWIDTH_M`;
    a door's false fragment, its known cost, cannot arise where no place is seen at all)."""
    base = star_config()
    return base._replace(cores=turn_cores(base.cores),
                         gateway=base.gateway._replace(min_walled_gateway_halfwidth_m=WALLED_GATEWAY_HALFWIDTH_M))


def star_config() -> DetectorConfig:
    """:func:`detector_config` with the LPM size for reading stars."""
    base = detector_config()
    star = wider_star(base.star, WIDE) if "wider" in WIDE and "band" not in WIDE else base.star
    return base._replace(lpm=base.lpm._replace(size_m=STAR_LPM_M), star=star)


def wider_star(star: StarConfig, on: frozenset[str]) -> StarConfig:
    """``star`` with the wide band asked where the narrow one names no wall (``wider``), its
    ``walls`` rule, and with ``mouths`` only beyond a wide corridor's mouth."""
    return star._replace(wide_band_m=(WIDE_LAW_WALL_M, WIDE_LAW_OPEN_M), wide_walls_midline="walls" in on,
                         wide_min_halfwidth_m=WIDE_GATEWAY_HALFWIDTH_M if "mouths" in on else 0.0)
