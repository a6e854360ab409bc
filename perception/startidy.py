"""Make a star read off a real laser's LPM a valid SPEC section 1 observation.

Repairs, each said in a note (the caller prints them):

- Laws are coarsened: every outward dstate (leaving through a gateway that
  opens a path fragment) is ``midline`` and every inward one ``deadend``. On
  a real laser log the finer laws are not a property of the place but of the
  pass: whether a wall was seen within 1.5 m of the axis (midline, wall
  following or ``none``), whether the far wall of an ending fragment was
  seen (``deadend`` or ``none``) depend on where the robot drove, the glass
  and the people; the abducer needs the same star on every pass. A fragment
  that leaves through a gateway is a path the robot can take (on a recorded
  log it often just did).
- Two dstates that point the same way (within ``min_separation_rad``) cannot
  both be fragments of one place: SPEC section 1's clockwise order needs
  distinct headings, and a real place has no two paths leaving in one
  direction. The fragment that ends here (the one with an inward dstate) is
  dropped, both its dstates; of two through fragments, the later one.
"""
from __future__ import annotations

import math

from perception.angles import angle_diff, wrap_angle
from perception.gateways import Gateway
from perception.star import DEADEND, MIDLINE, TRAVELABLE, Star, StarDstate


def _close(a: float, b: float, tol: float) -> bool:
    return angle_diff(a, b) < tol


def _drop_fragments(star: Star, drop: set[int]) -> Star:
    """The star without the dstates of fragments ``drop``, renumbered in the same order."""
    keep = [i for i, d in enumerate(star.dstates) if d.fragment not in drop]
    new_index = {old: new for new, old in enumerate(keep)}
    frag_ids = {f: k for k, f in enumerate(sorted({star.dstates[i].fragment for i in keep}))}
    dstates = tuple(star.dstates[i]._replace(reverse_index=new_index[star.dstates[i].reverse_index],
                                             fragment=frag_ids[star.dstates[i].fragment]) for i in keep)
    return star._replace(dstates=dstates)


def _clashing_fragment(star: Star, tol: float) -> int | None:
    """A fragment to drop because one of its dstates points where another fragment's does."""
    ds = star.dstates
    for i in range(len(ds)):
        for j in range(i + 1, len(ds)):
            a, b = ds[i], ds[j]
            if a.fragment == b.fragment or not _close(a.heading_rad, b.heading_rad, tol):
                continue
            ends_here = [d.fragment for d in (a, b)
                         if not all(e.outward for e in ds if e.fragment == d.fragment)]
            return ends_here[0] if ends_here else max(a.fragment, b.fragment)
    return None


def tidy_star(star: Star, min_separation_rad: float) -> tuple[Star, list[str]]:
    """The star with coarse laws (outward midline, inward deadend) and clashing fragments
    dropped, and a note per fragment dropped."""
    notes: list[str] = []
    star = star._replace(dstates=tuple(d._replace(law=MIDLINE if d.outward else DEADEND) for d in star.dstates))
    while (frag := _clashing_fragment(star, min_separation_rad)) is not None:
        heading = next(d.heading_rad for d in star.dstates if d.fragment == frag)
        notes.append(f"dropped a path fragment at {math.degrees(heading) % 360:.0f} deg: another "
                     "fragment points the same way")
        star = _drop_fragments(star, {frag})
    return star, notes


def dstate_near(dstates: tuple[StarDstate, ...], heading: float | None, tol: float, arriving: bool) -> int | None:
    """The dstate nearest ``heading`` within ``tol`` that a travel can use: leaving, a
    travelable one; arriving, one whose reverse is travelable (the robot came in through it)."""
    if heading is None:
        return None
    best = None
    for i, d in enumerate(dstates):
        law = dstates[d.reverse_index].law if arriving else d.law
        diff = angle_diff(d.heading_rad, heading)
        if law in TRAVELABLE and diff <= tol and (best is None or diff < best[0]):
            best = (diff, i)
    return None if best is None else best[1]


def renumbered(star: Star, items: list[tuple[float, str, bool, int, int]],
                new_gateways: dict[int, Gateway] | None = None) -> Star:
    """A star from (heading, law, outward, fragment, reverse position in items), numbered
    clockwise from the dstate nearest the old dstate 0's heading; a new fragment's
    gateway from ``new_gateways`` (else a point gateway at the centre)."""
    start = star.dstates[0].heading_rad if star.dstates else items[0][0]
    order = sorted(range(len(items)), key=lambda k: ((start - items[k][0]) % (2 * math.pi), k))
    pos = {old: new for new, old in enumerate(order)}
    gw = {d.fragment: d.gateway for d in star.dstates} | (new_gateways or {})
    dstates = []
    for k in order:
        heading, law, outward, frag, rev = items[k]
        gateway = gw.get(frag) or Gateway(star.center, (star.center, star.center), heading, 0.0, True, -1, -1)
        dstates.append(StarDstate(float(wrap_angle(heading)), law, pos[rev], gateway, outward, frag))
    return star._replace(dstates=tuple(dstates))


def with_travel_dstate(star: Star, heading: float, tol: float, arriving: bool,
                       gateway: Gateway | None = None) -> tuple[Star, str | None]:
    """The star repaired so that a travel along ``heading`` (leaving) or arriving facing
    ``heading`` has a usable dstate within ``tol``: the robot's own motion shows a path
    fragment there. A fragment said to end here (inward dstate on the robot's line) is a
    through fragment instead; a fragment seen nowhere on that line is added as one that
    ends here. Returns the star unchanged and None when it needs no repair or when a
    repair would put two dstates in one direction. ``gateway``: the added fragment's
    (default: a point gateway at the centre)."""
    out_heading = heading + math.pi if arriving else heading  # the way the fragment leaves
    if dstate_near(star.dstates, heading, tol, arriving) is not None:
        return star, None
    items = [(d.heading_rad, d.law, d.outward, d.fragment, d.reverse_index) for d in star.dstates]
    for k, d in enumerate(star.dstates):
        if not d.outward and _close(d.heading_rad, out_heading, tol):
            items[k] = (d.heading_rad, MIDLINE, True, d.fragment, d.reverse_index)
            return renumbered(star, items), (f"the fragment at {math.degrees(d.heading_rad) % 360:.0f} deg "
                                              "goes through: the robot drove along it")
    added = with_ending_fragment(star, out_heading, tol, gateway)
    if added is None:
        return star, None
    return added, (f"added a path fragment at {math.degrees(out_heading) % 360:.0f} deg: "
                   "the robot drove along it")


def with_ending_fragment(star: Star, out_heading: float, tol: float, gateway: Gateway | None = None) -> Star | None:
    """The star with one more fragment that leaves along ``out_heading`` (midline) and ends
    here (its inward dstate, deadend, points the opposite way); None when a dstate of the
    star already points within ``tol`` of either direction (two dstates in one direction
    would break SPEC section 1)."""
    if any(_close(d.heading_rad, out_heading, tol) or _close(d.heading_rad, out_heading + math.pi, tol)
           for d in star.dstates):
        return None
    items = [(d.heading_rad, d.law, d.outward, d.fragment, d.reverse_index) for d in star.dstates]
    frag = 1 + max((d.fragment for d in star.dstates), default=-1)
    n = len(items)
    items += [(out_heading, MIDLINE, True, frag, n + 1), (out_heading + math.pi, DEADEND, False, frag, n)]
    return renumbered(star, items, {frag: gateway} if gateway is not None else {})
