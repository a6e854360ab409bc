"""A tour of the ``aces`` world under the control laws, shared by tests/sim/test_control.py and
benchmarks/bench_sim.py: 15 midline travels over all 12 segments from the north-west corner
(place 0) facing east, round the ring, then down the middle and across it."""

#: Relative turn before each travel: 0 ahead, -1 right, +1 left, 2 back (quarter turns from the axis).
ACES_TOUR = (0, 0, -1, 0, -1, 0, -1, 0, -1, -1, 0, 2, 1, 2, 0)
#: The true places the robot is at, from the start through every stop.
ACES_TOUR_PLACES = (0, 1, 2, 5, 8, 7, 6, 3, 0, 1, 4, 7, 4, 3, 4, 5)
