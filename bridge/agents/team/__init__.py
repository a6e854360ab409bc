"""Team exploration in the simulator: N robots, one shared abducer, targets by auction.

``python -m bridge explore --world W --robots N`` (issue 6, "A team of
robots"; paper 001, sec. 4). What happens:

- **Robots.** Each robot is a :class:`sim.robot.Robot` with its own seed, in
  its own pymunk space (robots do not bump into each other: a robot parked
  at a place centre would otherwise block the corridor for the others; the
  simulator can share a space, this driver does not use it). Start poses are
  true place centres of the world's ground truth (read for the start only,
  never for control): ``dispersed`` = N different places, spread by
  farthest-first over the true segments, or ``same`` = all at one place.
  Start headings are random.
- **Unrelated frames.** Every robot's odometry is started in a random frame
  of its own (random rotation and shift against the world), so the headings
  in its facts relate to no other robot's: the abducer must merge the traces
  without known relative poses (SPEC section 1: a trace starts where no
  travel arrives; A7 compares headings only within a trace).
- **Simulated time.** The robots move concurrently in simulated time by a
  discrete-event scheme: when a robot departs, its travel is simulated at
  once (the spaces are independent) and its arrival is queued at its own
  clock; arrivals are then taken in time order, so visits are numbered in
  the order they happen and the travels are ``travel/4`` facts
  (``Travel(src, dstate, to_visit, arrival)``; ``travel/3`` when the two
  visits happen to be consecutive). A robot that wins no target waits
  (its clock advances to the next event).
- **Shared map and market.** One :class:`bridge.abduce.abducer.IncrementalAbducer`
  takes every visit (through :func:`bridge.abduce.online.add_visit_online`, which
  splits a trace when no map explains a visit: a kidnapping). After each
  visit, the targets are the unexplored travelable place dstates of the
  current preferred map (:func:`bridge.agents.navigation.unexplored`) not already
  claimed by a robot on its way; every idle robot bids its travel cost
  through the map (shortest path, each segment weighted by the mean
  odometric length of the travels the map puts on it) and
  :func:`bridge.agents.auction.sequential_auction` gives each robot at most one
  target, lowest bid first. A winner takes the first step of its way and
  bids again on arrival (the map may have changed meanwhile). A target is
  claimed as (visit, dstate of that visit), which the next map translates
  through ``place_of``/``rotation``, because place names change when maps
  are revised. The run stops when the preferred map has no unexplored
  dstate.
- **Appearance** (optional, ``--appearance soft|hard``): one panoramic camera
  renders at every arrival's true pose and the abducer gets ``looks_same`` /
  ``looks_different`` facts (extension A9) between visits of any robots.
  Without them, traces in unrelated frames on a symmetric floor merge in as
  many ways as the floor has symmetries (the map has the true sizes, the
  visits are grouped wrongly); soft mode picks among equally simple maps,
  hard mode also rules out folds with fewer places.
- **Kidnapping** (optional, once): a chosen robot, on the first arrival
  after a given number of its travels along a segment the map already
  knows, is moved without notice to another true place; the driver's trace
  split must catch it and the later map must merge the new trace back.
- **Metrics**: simulated time (and travels) until every true segment has
  been travelled, and the paper's repeat coverage rate
  (:func:`bridge.agents.auction.repeat_coverage_rate`) over places (visits against
  true places) and over segments (travels against true segments); whether
  the final map is the true one (sizes and the visit partition against the
  true places) and unique.

Ground truth is read for the start poses, the kidnap destination, and
scoring only; the facts come from perception alone.


The package, in the order of the loop: :mod:`.members` (robots in frames of
their own, arrivals, the run record, true start places), :mod:`.loop` (the
event loop: arrivals become visits, the market sends idle robots),
:mod:`.verification` (segments to travel again by another trace),
:mod:`.scoring` (the truth side: true segments, kidnap destinations, the
score) and :mod:`.pictures` (trajectories.png).
"""
