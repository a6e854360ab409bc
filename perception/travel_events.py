"""Events of a translation in a sequence of panoramas (paper 002, section 4.3).

:func:`edge_events`: radial edges (:mod:`perception.panorama`) are tracked
from image to image (:func:`track_edges`); an edge that starts a track "exits
from occlusion" (a disocclusion), one whose track ends "disappears, because
occluded"; two tracked edges passing through 180 degrees apart (a door's posts
when the robot passes through it, the corners of a corridor's mouth) are a
place cue, two such pairs at once a stronger one.

Bearings are radians, robot frame, counter-clockwise, the direction of travel
at bearing 0.
"""
from __future__ import annotations

import math
from typing import NamedTuple, Sequence

import numpy as np

from perception.angles import wrap_angle
from perception.panorama import RadialEdge


class EdgeEvent(NamedTuple):
    """An event along a travel (paper 002, section 4.3).

    ``frame``: index of the image where it is seen; ``kind``: ``"appear"``
    (an edge exits from occlusion), ``"vanish"`` (an edge becomes occluded),
    ``"opposite"`` (two edges pass through 180 degrees apart) or
    ``"double-opposite"`` (two such pairs in the same frame); ``bearings``: the
    edges' bearings in that frame (radians); ``tracks``: their track ids.
    """

    frame: int
    kind: str
    bearings: tuple[float, ...]
    tracks: tuple[int, ...]


def frame_bearings(frame) -> tuple[np.ndarray, np.ndarray]:
    """Bearings and lengths of one frame: a sequence of :class:`RadialEdge` or of
    bearings (lengths then 1)."""
    items = list(frame)
    if items and isinstance(items[0], RadialEdge):
        return (np.array([e.bearing for e in items], dtype=float),
                np.array([e.length for e in items], dtype=float))
    b = np.asarray(items, dtype=float).ravel()
    return b, np.ones(len(b))


def track_edges(frames: Sequence, tolerance: float = math.radians(4.0)) -> list[np.ndarray]:
    """Track radial edges through a sequence of images.

    ``frames``: per image, its :class:`RadialEdge` values or bearings (radians).
    Edges of consecutive frames pair off one to one, nearest first, within
    ``tolerance`` radians. Returns per frame an int array: the track id of
    each of its edges (ids count up from 0 in order of appearance).
    """
    ids: list[np.ndarray] = []
    next_id = 0
    prev = np.zeros(0)
    for k, frame in enumerate(frames):
        cur, _ = frame_bearings(frame)
        labels = -np.ones(len(cur), dtype=np.int64)
        if k > 0 and len(cur) and len(prev):
            dist = np.abs(wrap_angle(cur[:, None] - prev[None, :]))
            rows, cols = np.nonzero(dist <= tolerance)
            taken_prev = set()
            for i in np.argsort(dist[rows, cols], kind="stable"):
                r, c = int(rows[i]), int(cols[i])
                if labels[r] < 0 and c not in taken_prev:
                    labels[r] = ids[-1][c]
                    taken_prev.add(c)
        for r in np.flatnonzero(labels < 0):
            labels[r] = next_id
            next_id += 1
        ids.append(labels)
        prev = cur
    return ids


class _Tracks(NamedTuple):
    """Where each track is: its ``first`` and ``last`` frame, per frame its bearing by track
    id (``where``) and the ids of its long edges abeam of the robot (``strong``)."""

    first: dict[int, int]
    last: dict[int, int]
    where: list[dict[int, float]]
    strong: list[set[int]]


def _track_table(frames: list, ids: list[np.ndarray], abeam: float, opposite_length: float) -> _Tracks:
    """The tracks of :func:`track_edges` frame by frame: lifetimes, bearings, and the edges
    that may form an opposite pair (within ``abeam`` of the side, ``opposite_length`` long)."""
    tracks = _Tracks({}, {}, [], [])
    for k, (labels, frame) in enumerate(zip(ids, frames)):
        b, lengths = frame_bearings(frame)
        tracks.where.append({int(t): float(x) for t, x in zip(labels, b)})
        side = np.abs(np.abs(wrap_angle(b)) - math.pi / 2) <= abeam
        tracks.strong.append({int(t) for t, ok in zip(labels, side & (lengths >= opposite_length)) if ok})
        for t in labels:
            tracks.first.setdefault(int(t), k)
            tracks.last[int(t)] = k
    return tracks


def _occlusion_events(tracks: _Tracks, n: int, min_frames: int) -> list[EdgeEvent]:
    """``appear`` and ``vanish`` events of the tracks at least ``min_frames`` long, in ``n`` frames."""
    events: list[EdgeEvent] = []
    first, last, where = tracks.first, tracks.last, tracks.where
    for t in first:
        if last[t] - first[t] + 1 < min_frames:
            continue
        if first[t] > 0:
            events.append(EdgeEvent(first[t], "appear", (where[first[t]][t],), (t,)))
        if last[t] < n - 1:
            events.append(EdgeEvent(last[t] + 1, "vanish", (where[last[t]][t],), (t,)))
    return events


def _opposite_events(tracks: _Tracks, k: int, opposite_tolerance: float) -> list[EdgeEvent]:
    """``opposite`` (and ``double-opposite``) events between frames ``k - 1`` and ``k``: pairs
    of strong edges whose bearing difference passes through 180 degrees."""
    where = tracks.where
    crossing = []
    common = sorted(tracks.strong[k - 1] & tracks.strong[k])
    for i, ti in enumerate(common):
        for tj in common[i + 1:]:
            d0 = float(wrap_angle(where[k - 1][tj] - where[k - 1][ti] - math.pi))
            d1 = float(wrap_angle(where[k][tj] - where[k][ti] - math.pi))
            if abs(d0) <= opposite_tolerance and abs(d1) <= opposite_tolerance and \
                    (d0 < 0.0 <= d1 or d0 > 0.0 >= d1):
                crossing.append((ti, tj))
    events = [EdgeEvent(k, "opposite", (where[k][ti], where[k][tj]), (ti, tj)) for ti, tj in crossing]
    if len(crossing) >= 2:
        pairs = tuple(t for pair in crossing for t in pair)
        events.append(EdgeEvent(k, "double-opposite", tuple(where[k][t] for t in pairs), pairs))
    return events


def edge_events(frames: Sequence, tolerance: float = math.radians(4.0), min_frames: int = 3,
                opposite_tolerance: float = math.radians(15.0), abeam: float = math.radians(25.0),
                opposite_length: float = 0.5) -> list[EdgeEvent]:
    """Events of a translation (paper 002, section 4.3).

    ``frames``: per image along a straight travel, its :class:`RadialEdge`
    values (or bearings), in the robot frame with the direction of travel at
    bearing 0. Edges are tracked (:func:`track_edges`). Events:

    * ``appear`` at the first frame of a track (an edge exits from
      occlusion), ``vanish`` at the frame after its last (it became
      occluded); tracks shorter than ``min_frames`` are detection flicker and
      give neither; nothing appears in frame 0 or vanishes after the last.
    * ``opposite``: two tracks whose bearing difference passes through 180
      degrees between one frame and the next (changes sign about it, within
      ``opposite_tolerance`` on both frames), both edges within ``abeam`` of
      the robot's side (90 degrees) and at least ``opposite_length`` long:
      the posts of a door or the corners of a corridor's mouth as the robot
      passes between them. Edges far ahead and far behind along a corridor
      are always nearly opposite and carry no event; the side condition
      leaves them out.
    * ``double-opposite``: two such pairs in the same frame.
    """
    if min_frames < 1:
        raise ValueError(f"min_frames must be >= 1, got {min_frames}")
    frames = list(frames)
    tracks = _track_table(frames, track_edges(frames, tolerance), abeam, opposite_length)
    events = _occlusion_events(tracks, len(frames), min_frames)
    for k in range(1, len(frames)):
        events += _opposite_events(tracks, k, opposite_tolerance)
    return sorted(events, key=lambda e: (e.frame, e.kind, e.tracks))
