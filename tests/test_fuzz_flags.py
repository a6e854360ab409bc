"""Fuzzing the command-line flags of ``python -m bridge solve|explore|replay``:
every command line ends in argparse's usage error (exit 2), an input error
of one line (exit 2), or a run that starts only with checked arguments (a
seed the simulator takes, an output folder it can write, a world or log that
loaded). The runs themselves are replaced by a marker here, so that the
test shows what is checked BEFORE a run, in milliseconds per example;
``solve`` runs for real."""
from pathlib import Path

import pytest
from fuzzing import fuzz_settings, limits
from hypothesis import event, given
from hypothesis import strategies as st

import bridge.cli.explore as explore_cli
import bridge.cli.replay as replay_cli
import bridge.cli.team as team_cli
import bridge.cli.views as views_cli
from bridge.cli.common import MAX_SEED
from bridge.cli.main import main

EXAMPLES = 80
ROOT = Path(__file__).resolve().parent.parent
INTS = st.one_of(st.sampled_from(["0", "1", "2", "60"]), st.sampled_from(["0", "1", "3"]),
                 st.sampled_from(["-1", "4294967296", "99999999999", "x", "1.5", ""]))


class RunReached(Exception):
    """The command got past its checks to the run."""

    def __init__(self, args) -> None:
        super().__init__("run reached")
        self.args_seen = args


def _reached(*args, **kwargs):
    raise RunReached((args, kwargs))


@pytest.fixture
def no_runs(monkeypatch):
    """Replace the explorations and the log replay (segmentation and abduction) by :func:`_reached`."""
    monkeypatch.setattr(explore_cli, "explore_world", _reached)
    monkeypatch.setattr(team_cli, "explore_team", _reached)
    monkeypatch.setattr(views_cli, "explore_views_world", _reached)
    monkeypatch.setattr(replay_cli, "replay_records", _reached)


def places(tmp: Path) -> dict[str, str]:
    """Paths a flag may name: good ones and bad ones."""
    (tmp / "afile").write_text("x")
    (tmp / "adir").mkdir(exist_ok=True)
    (tmp / "bad.json").write_text('{"walls": 5}')
    return {"tmaze": "tmaze", "nosuch": "nosuch", "bad.json": str(tmp / "bad.json"),
            "adir": str(tmp / "adir"), "afile": str(tmp / "afile"), "proc": "/proc/x/y",
            "out": str(tmp / "out"), "facts": str(ROOT / "asp" / "examples" / "tmaze.lp"),
            "log": str(ROOT / "tests" / "data" / "intel-head.log.gz"), "missing": str(tmp / "no.log")}


@st.composite
def command_line(draw, where: dict[str, str]) -> list[str]:
    command = draw(st.sampled_from(["solve", "explore", "explore", "replay"]))
    argv = [command]
    path = st.sampled_from(["out", "out", "afile", "adir", "proc"]).map(where.get)
    if command == "solve":
        argv.append(draw(st.sampled_from(["facts", "facts", "facts", "missing", "adir"]).map(where.get)))
        flags = {"--count": None, "--count-cap": INTS,
                 "-c": st.sampled_from(["head_tol=20", "appearance=2", "x", "len_abs=q", "=3"])}
    elif command == "explore":
        argv += ["--world", draw(st.sampled_from(["tmaze", "tmaze", "nosuch", "bad.json", "adir"])
                                 .map(where.get))]
        flags = {"--out": path, "--seed": INTS, "--max-travels": INTS, "--robots": INTS,
                 "--count-cap": INTS, "--mode": st.sampled_from(["lpm", "views", "x"]),
                 "--appearance": st.sampled_from(["off", "soft", "hard", "7"]),
                 "--kidnap": st.sampled_from(["1:2", "x"]), "--start": st.sampled_from(["same", "x"])}
    else:
        argv.append(draw(st.sampled_from(["log", "log", "missing", "adir", "afile"]).map(where.get)))
        flags = {"--out": path, "--count-cap": INTS}
    if command != "solve" and draw(st.integers(0, 5)):
        argv += ["--out", where["out"]]
    for flag in draw(st.lists(st.sampled_from(sorted(flags)), max_size=4)):
        argv.append(flag)
        if flags[flag] is not None:
            argv.append(draw(flags[flag]))
    if draw(st.integers(0, 9)) == 0:
        argv.insert(draw(st.integers(0, len(argv))), draw(st.sampled_from(["--nope", "-x", "--"])))
    return argv


@fuzz_settings(EXAMPLES)
@given(st.data())
def test_every_command_line_is_an_input_error_or_a_checked_run(tmp_path, capsys, no_runs, data):
    where = places(tmp_path)
    argv = data.draw(command_line(where))
    with limits(seconds=20.0):
        try:
            code = main(argv)
        except SystemExit as exc:          # argparse: usage and one error line, exit 2
            code = exc.code
            err = capsys.readouterr().err
            assert code == 2 and err.strip().splitlines()[-1].startswith("python -m bridge")
            event("argparse error")
            return
        except RunReached:
            check_run_args(argv, where)
            event(f"{argv[0]}: run reached")
            return
    out, err = capsys.readouterr()
    assert "Traceback" not in out + err
    assert code in (0, 1, 2), (argv, code)
    if code == 2:
        lines = err.strip().splitlines()
        assert lines[0].startswith("input error: ")
        assert len(lines) == 1 or "input errors in the facts" in lines[0]
    event(f"{argv[0]}: exit {code}")


def flag(argv: list[str], name: str, default: str) -> str:
    """The last value given to ``name`` (argparse keeps the last)."""
    values = [argv[i + 1] for i, a in enumerate(argv[:-1]) if a == name]
    return values[-1] if values else default


def check_run_args(argv: list[str], where: dict[str, str]) -> None:
    """A run started only with arguments it can use."""
    out = Path(flag(argv, "--out", ""))
    assert out.is_dir(), "a run started without a writable output folder"
    if argv[0] == "explore":
        assert 0 <= int(flag(argv, "--seed", "0")) <= MAX_SEED
        assert int(flag(argv, "--max-travels", "60")) >= 0
        assert 1 <= int(flag(argv, "--robots", "1"))
        assert flag(argv, "--world", "") in (where["tmaze"],)
