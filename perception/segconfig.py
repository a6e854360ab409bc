"""The values of segmenting a recorded run (perception.segment): how it is done
(SegmentConfig, and StarRead for how each visit's star is read) and what it gives
(Visit, Travel, Segmentation). Units: metres, degrees where a name says ``_deg``."""

from __future__ import annotations

from typing import NamedTuple

from perception.crossed import CrossedConfig
from perception.detector import DetectorConfig
from perception.lpm import LpmConfig
from perception.passes import PassConfig
from perception.star import Star


class StarRead(NamedTuple):
    """How each visit's star is read, apart from finding the visit (issue 11: the same
    star on every pass through a place; benchmarks/star_disagreement.py measured why
    one place's stars differ).
    crossed_doors: the doors the log's route crosses open a fragment in the visit's star
        (perception.crossed, CrossedConfig's defaults) once it is a place, but neither in
        the detector's place test nor in whether the star is a place: the visits stay those
        of the gateway rule alone (with SegmentConfig.crossed set, that rule applies instead).
    door_reach_m: with crossed_doors, a door gateway this far from the star's centre at most
        (CrossedConfig.reach_m).
    route_passes_m: every pass of the log's route within this of the star's centre (a run
        of poses that close) repairs the star as the visit's own arrival and departure do
        (perception.startidy.with_travel_dstate: a fragment the robot drove along on some
        pass is there on every pass; an ending fragment it drove on through goes through);
        0: only the visit's own motion (the old rule). A new fragment goes through a gateway
        of the star that opens none (a door, within route_gateway_deg of the motion), along
        the gateway; with route_free_heading also, where no gateway is, along the motion
        (every pass along its own motion was measured worse: one door read at headings 40
        degrees apart on Freiburg's passes; docs/results/real-logs.md, "Issue 11,
        session 10: the same star")."""

    crossed_doors: bool = False
    door_reach_m: float = CrossedConfig().reach_m
    route_passes_m: float = 0.0
    route_gateway_deg: float = 45.0
    route_free_heading: bool = False


class SegmentConfig(NamedTuple):
    """detector: reads each visit's star (5 cm LPM); detect: finds the place neighbourhoods
    along the run (a 10 cm LPM analysed every half metre: the scan-by-scan search is what
    costs, and a place neighbourhood is metres wide).
    same_place_m: consecutive visits whose centres are this close are one visit (2.5 m
        with the pass-by-pass detector, PASS_DETECTOR).
    gather_m: the scans within this of a visit's centre, around its stay, make its LPM.
    motion_window_m: the stretch of trajectory that gives the direction of leaving / arriving.
    tie_tolerance_deg: a travel leaves along (arrives on) a dstate at most this far from
        the direction of motion, or the visit is dropped as a misread place.
    min_separation_deg: two fragments of a star pointing closer than this: one is dropped.
    crossed: a door (a gateway that opens no fragment) opens one, ending at the place, on
        every pass when the log's route crosses it somewhere (perception.crossed), both in
        the place test and in the visit's star; None: the gateway rule alone.
    door_join_m, door_join_path_m: with ``crossed``, consecutive visits whose centres are
        closer than door_join_m, the route between them at most door_join_path_m, are one
        visit too: a door's junction and the junction or turn beside it, or two doors on
        either side of a corridor, are one place (docs/log-truth.md: doors within about
        1.5 m of each other share one junction; perception's cores of two such doors sit
        1.7-2.0 m apart on the develop logs, issue 11, session 14). The route bound keeps a
        loop that comes back near its start two visits. With the door rule a joined visit
        keeps the centre and star of its longer stay.
    door_places: the door rule in reading only: the places the detector finds (with the
        gateway rule alone, so the same stays as without it) are read with the doors the
        log's route crosses (perception.crossed, CrossedConfig's defaults): a stay in front
        of a door the robot goes through, somewhere in the log, is a place (docs/log-truth.md:
        the corridor point in front of the door of a room the robot drives into is a
        junction) and stands in front of that door (door_front). ``crossed`` (the door rule
        in the detector too) implies it. Off by default (issue 11, session 15).
    approach: every visit stands where its pass came closest to its place (Visit.approach;
        the door rule implies it). Off by default.
    excursion_m: a stay from which the route goes at least this far (m) and comes back to
        within EXCURSION_BACK of it (a room the robot drives into from the place and turns
        back in) is three visits: the place, the room at the route's farthest point, the
        place again (split_excursions; docs/log-truth.md: a room the robot turns back in is a
        place); a room whose star reads no place is the dead end the robot drove into and
        out of. 0: off (the default).
        With approach and excursion_m 2.0 (issue 11, session 15) both develop logs' same-place
        and segment precision and recall went up, raw Intel's too, CSAIL's (held out) down: so
        both stay off (docs/results/real-logs.md, "Issue 11, session 15").
    door_sites: one reading of a door junction on every pass (perception.doorsites): the
        door_places reading (implied), and then every pass that drives by a door junction
        the door_places reading made a place of is a visit there too, and every visit of
        that junction has one star read from all their scans. Off by default: perception's
        pass recall and star agreement rose on both develop logs, the replayed maps' same-place
        and segment precision fell, and the abduction did not finish unsettled
        (docs/results/real-logs.md, "Issue 11, session 16")."""

    detector: DetectorConfig = DetectorConfig()
    detect: DetectorConfig = DetectorConfig(lpm=LpmConfig(resolution_m=0.1), analyse_every_m=0.5)
    same_place_m: float = 1.5
    gather_m: float = 4.0
    motion_window_m: float = 0.8
    tie_tolerance_deg: float = 60.0
    min_separation_deg: float = 15.0
    passes: PassConfig | None = None
    crossed: CrossedConfig | None = None
    star_read: StarRead = StarRead()
    door_join_m: float = 2.0
    door_join_path_m: float = 3.0
    door_places: bool = False
    approach: bool = False
    excursion_m: float = 0.0
    door_sites: bool = False


# The pass-by-pass place detector (perception.passes) as a whole configuration: it
# finds more passes and makes one place's stars agree more often, but on the shared
# logs the abducer's maps from it are not better and the replay is 2-3 times slower
# (README "Real laser logs"), so the LPM detector above stays the default.
PASS_DETECTOR = SegmentConfig(same_place_m=2.5, passes=PassConfig())
DETECTORS = {"lpm": SegmentConfig(), "passes": PASS_DETECTOR}


class Visit(NamedTuple):
    """A stay in one place neighbourhood: records first..last (indices into the run)."""

    first: int
    last: int
    core_xy: tuple[float, float]
    star: Star
    arrive_dstate: int | None  # the dstate arrived on (None for the run's first visit)
    leave_dstate: int | None  # the dstate left along (None for the last visit)

    approach: bool = False  # nearest_record looks along the approach and departure too (SegmentConfig.approach)

    def nearest_record(self, records) -> int:
        """The record of this visit where the robot stood nearest its place centre (the
        visit's pose: its position, its truth place). With ``approach`` (SegmentConfig.approach,
        or the door rule) also of the approach before the visit's records and
        the departure after them while the route still comes closer to the centre: a
        visit the detector saw from a few metres off, a single record, stands where the
        pass came closest to the place, not where it first saw it (issue 11, session 14)."""
        cx, cy = self.core_xy

        def d2(i: int) -> float:
            return (records[i].pose.x - cx) ** 2 + (records[i].pose.y - cy) ** 2
        best = min(range(self.first, self.last + 1), key=d2)
        if not self.approach:
            return best
        lo, hi = self.first, self.last
        while lo > 0 and d2(lo - 1) < d2(lo):
            lo -= 1
        while hi + 1 < len(records) and d2(hi + 1) < d2(hi):
            hi += 1
        return min((lo, best, hi), key=lambda i: (d2(i), i))


class Travel(NamedTuple):
    from_visit: int
    leave_dstate: int
    to_visit: int
    arrive_dstate: int
    length_m: float


class Segmentation(NamedTuple):
    visits: tuple[Visit, ...]
    travels: tuple[Travel, ...]
    notes: tuple[str, ...] = ()  # what perception repaired or dropped, one line each
