"""Progress on long runs: a tqdm bar on a terminal, one line per visit when the
output is not a terminal (logs, pipes, tests keep today's lines)."""
import io

from bridge.abduce.progress import Progress, console, finish, step_line


class FakeTerminal(io.StringIO):
    def isatty(self) -> bool:
        return True


def test_not_a_terminal_keeps_one_line_per_visit():
    stream = io.StringIO()
    out = console(3, "visits", stream)
    assert out is stream
    for v in range(3):
        step_line(out, f"step {v}: 1 places")
    print("note: something", file=out)
    finish(out)
    assert stream.getvalue() == "step 0: 1 places\nstep 1: 1 places\nstep 2: 1 places\nnote: something\n"


def test_a_terminal_gets_a_bar_and_notes_above_it():
    stream = FakeTerminal()
    out = console(3, "visits", stream)
    assert isinstance(out, Progress)
    for v in range(3):
        step_line(out, f"step {v}: {v + 1} places")
    print("note: split here", file=out)
    finish(out)
    text = stream.getvalue()
    assert "3/3" in text and "3 places" in text        # the bar, its count and the latest map
    assert "note: split here\n" in text
    assert "step 0: 1 places\n" not in text                     # no line per visit on a terminal


def test_no_output_wanted():
    step_line(None, "ignored")
    finish(None)
