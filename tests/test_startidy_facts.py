"""Property: whatever star perception reads off a real log, once tidied (and repaired for
the robot's travels) its facts never break SPEC section 1 (issue 11)."""
import math

from hypothesis import given, settings
from hypothesis import strategies as st

from bridge.facts.schema import Travel
from bridge.facts.validate import validate
from bridge.facts.visit import star_facts
from perception.angles import angle_diff
from perception.star import Star
from perception.startidy import renumbered, dstate_near, tidy_star, with_travel_dstate

LAWS = ("midline", "leftwall", "rightwall", "none", "deadend")
fragment = st.tuples(st.floats(0, 2 * math.pi), st.booleans(), st.floats(-0.3, 0.3),
                     st.sampled_from(LAWS), st.sampled_from(LAWS))


def raw_star(frags) -> Star:
    """A star as perception.star may give it: fragments through the place (two outward
    dstates, roughly opposite) or ending here (outward and inward), any laws, any headings
    (two may point the same way)."""
    items = []
    for f, (h, through, bend, law_a, law_b) in enumerate(frags):
        n = len(items)
        items.append((h, law_a, True, f, n + 1))
        items.append((h + math.pi + (bend if through else 0.0), law_b, through, f, n))
    return renumbered(Star((), (0.0, 0.0), ()), items)


@settings(max_examples=150, deadline=None)
@given(st.lists(fragment, min_size=1, max_size=5), st.floats(0, 2 * math.pi), st.floats(0, 2 * math.pi))
def test_tidied_and_repaired_stars_are_valid_spec_observations(frags, arrive, leave):
    star, _ = tidy_star(raw_star(frags), math.radians(15))
    for heading, arriving in ((arrive, True), (leave, False)):
        star, _ = with_travel_dstate(star, heading, math.radians(60), arriving)
    obs = star_facts(0, star)
    obs.extend(star_facts(1, star))
    j = dstate_near(star.dstates, arrive, math.radians(60), True)
    i = dstate_near(star.dstates, leave, math.radians(60), False)
    if i is not None and j is not None:
        obs.travels.append(Travel(0, i, 1, j))
    assert validate(obs) == []
    headings = [d.heading_rad for d in star.dstates]
    assert all(angle_diff(a, b) >= math.radians(15) - 1e-9
               for k, a in enumerate(headings) for b in headings[k + 1:])
