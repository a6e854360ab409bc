"""What every command line shares: exit codes, ``-c NAME=V`` constants, fact
files loaded and validated, worlds loaded with a one-line error, the flags
that say how to read a log or bag."""
from __future__ import annotations

import sys
from typing import Sequence

from bridge.abduce.constants import check_consts
from bridge.facts.errors import describe_errors
from bridge.facts.schema import Observations, parse_file
from bridge.facts.validate import validate
from bridge.replay.inputs import ReplayInput, parse_mount, read_input
from bridge.report.outputs import out_folder_problem
from sim.noise import SimNoise
from sim.worlds import load

#: Exit codes of SPEC section 5: a map, no map explains the observations, input error.
EXIT_MAP, EXIT_NO_MAP, EXIT_INPUT = 0, 1, 2


def parse_consts(pairs: Sequence[str]) -> dict[str, int]:
    """``-c name=value`` pairs as a dictionary; ValueError names a pair that is
    not NAME=INTEGER, an unknown constant, or a value outside its range (the
    ranges of ``asp/``'s #const lines, :mod:`bridge.abduce.constants`)."""
    out: dict[str, int] = {}
    for pair in pairs:
        name, sep, value = pair.partition("=")
        if not sep or not name.isidentifier():
            raise ValueError(f"-c {pair!r}: expected NAME=INTEGER")
        try:
            out[name] = int(value)
        except ValueError:
            raise ValueError(f"-c {pair!r}: {value!r} is not an integer") from None
    check_consts(out)
    return out


#: Seeds the simulator's random generators take (numpy: 0..2^32-1).
MAX_SEED = 2**32 - 1
#: Most travels one exploration may be asked for.
MAX_TRAVELS = 100_000
#: Most robots of a team.
MAX_ROBOTS = 64


def run_args_problem(args) -> str | None:
    """What is wrong with a run's numeric flags and output folder, or None:
    checked before any run starts, so that no run is lost to a bad flag."""
    seed = getattr(args, "seed", 0)
    if not 0 <= seed <= MAX_SEED:
        return f"--seed {seed}: a seed is 0..{MAX_SEED}"
    travels = getattr(args, "max_travels", 0)
    if not 0 <= travels <= MAX_TRAVELS:
        return f"--max-travels {travels}: 0..{MAX_TRAVELS} travels (0: only the start visit)"
    robots = getattr(args, "robots", 1)
    if not 1 <= robots <= MAX_ROBOTS:
        return f"--robots {robots}: a team has 1..{MAX_ROBOTS} robots"
    if getattr(args, "count_cap", 1) < 1:
        return "--count-cap must be at least 1"
    out = getattr(args, "out", None)
    return out_folder_problem(out) if out is not None else None


def load_checked(path: str) -> Observations:
    """Parse and validate a fact file; raise ValueError with every problem."""
    obs = parse_file(path)
    errors = validate(obs)
    if errors:
        raise ValueError(f"{path}: " + describe_errors(errors))
    if not obs.dstates and not obs.views:
        raise ValueError(f"{path}: no dstate/3 or view/2 facts: nothing to map")
    return obs


#: The explore flags of the simulator's noise knobs: flag -> SimNoise field.
NOISE_FLAGS = {"--odometry-drift": "odometry_drift", "--range-noise": "range_noise",
               "--drop-scans": "drop_scans", "--stop-error": "stop_error"}


def add_noise_arguments(parser) -> None:
    """The four noise flags (default: the landed levels, SimNoise())."""
    helps = {"odometry_drift": "heading drift, rad per sqrt(m) (default 0.01)",
             "range_noise": "laser range noise sigma, m (default 0.01)",
             "drop_scans": "probability that a scan is lost (default 0)",
             "stop_error": "sigma of how far the robot coasts past a stop, m (default 0)"}
    for flag, name in NOISE_FLAGS.items():
        parser.add_argument(flag, type=float, default=None, metavar="X", help=helps[name])


def noise_from_args(args) -> SimNoise:
    """The SimNoise of the noise flags; ValueError names the flag of a bad level."""
    given: dict[str, float] = {}
    for flag, name in NOISE_FLAGS.items():
        value = getattr(args, name, None)
        if value is None:
            continue
        try:
            SimNoise(**{name: value})
        except ValueError as exc:
            raise ValueError(f"{flag} {value:g}: {str(exc).split(': ', 1)[-1]}") from None
        given[name] = value
    return SimNoise(**given)


def load_world(name: str):
    """A built-in world name, a JSON world file or a ROS map .yaml (sim.worlds.load)."""
    try:
        return load(name)
    except (FileNotFoundError, KeyError, ValueError) as exc:
        text = str(exc)        # a file's error names the file already
        raise ValueError(text if text.startswith(name) else f"--world {name!r}: {text}") from None


def load_world_or_report(name: str):
    """:func:`load_world`, or None after printing the input error."""
    try:
        return load_world(name)
    except ValueError as exc:
        print(f"input error: {exc}", file=sys.stderr)
        return None


def world_and_noise_or_report(args) -> tuple[object, SimNoise] | None:
    """The run's world (``--world``) and simulator noise (the noise flags), or
    None after printing the input error."""
    try:
        noise = noise_from_args(args)
    except ValueError as exc:
        print(f"input error: {exc}", file=sys.stderr)
        return None
    world = load_world_or_report(args.world)
    return None if world is None else (world, noise)


def add_log_arguments(p) -> None:
    """The positional log or bag and the flags that say how to read a bag."""
    p.add_argument("log", metavar="LOG_OR_BAG", help="CARMEN log or ROS bag")
    p.add_argument("--scan-topic", default=None,
                   help="bags: the LaserScan topic (default: the bag's only one, or /scan)")
    p.add_argument("--odom-topic", default=None,
                   help="bags: the Odometry topic, or 'tf' for tf odom -> base_link "
                        "(default: the only Odometry topic, or /odom; tf when there is none)")
    p.add_argument("--laser-mount", default=None, metavar="X,Y,YAW[,flip]",
                   help="bags: where the laser sits on the robot (m, m, degrees; flip = upside down) "
                        "when the bag's tf does not say")


def read_log_or_report(args) -> tuple[list, str] | None:
    """The laser records of ``args.log`` (read as :func:`add_log_arguments`'
    flags say) and one line on what was read, or None after printing the
    input error (it names the file)."""
    try:
        mount = parse_mount(args.laser_mount) if args.laser_mount else None
    except ValueError as exc:
        print(f"input error: {exc}", file=sys.stderr)
        return None
    return read_input_or_report(ReplayInput(args.log, args.scan_topic, args.odom_topic, mount,
                                            getattr(args, "scan_match", "off") == "on",
                                            getattr(args, "loop_close", "off") == "on"))


def read_input_or_report(spec: ReplayInput) -> tuple[list, str] | None:
    """:func:`bridge.replay.inputs.read_input`, or None after printing its
    one-line input error."""
    try:
        return read_input(spec)
    except ValueError as exc:
        print(f"input error: {exc}", file=sys.stderr)
        return None
