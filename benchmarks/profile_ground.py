"""Grounding against solving, on both paths, and the largest parts of each
ground program (issue 12, session 9).

For one facts file it runs ``python -m clingo`` on

- ``cli``: ``asp/ssh.lp`` (the command line of SPEC section 5), and
- ``library``: the same files without ``display.lp`` and ``views.lp``,
  with the library's ``#show`` (what :func:`bridge.abduce.abducer.solve`
  grounds), written to a temporary entry file,

and prints clasp's CPU time for grounding alone (``--solve-limit=0``) and,
unless ``--ground-only``, for the whole solve (``--time-limit``), with the
choices, rules and the optimisation bounds; with ``--heads`` also the
ground rules counted by head predicate (``--text``, before clasp
simplifies; ``#show`` counts show statements). A benchmark, not a test::

    python benchmarks/bench_abducer.py --write-facts out/bf --cases office10 office14
    python benchmarks/profile_ground.py out/bf/office10.lp
    python benchmarks/profile_ground.py out/bf/office14.lp --ground-only --heads
"""
from __future__ import annotations

import argparse
import collections
import re
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
ASP = ROOT / "asp"
sys.path.insert(0, str(ROOT))

from bridge.abduce.program import SHOW  # noqa: E402

STATS = ("CPU Time", "Choices", "Rules", "Bounds", "Optimization")


def library_entry() -> str:
    """ssh.lp without the command line's display (and the view mode), with
    absolute includes and the library's #show."""
    lines = []
    for line in (ASP / "ssh.lp").read_text().splitlines():
        if '"display.lp"' in line or '"views.lp"' in line:
            continue
        lines.append(re.sub(r'#include "([^"]+)"', lambda m: f'#include "{ASP / m.group(1)}"', line))
    return "\n".join(lines) + "\n" + SHOW + "\n"


def clingo(entry: str, facts: str, *args: str) -> str:
    cmd = [sys.executable, "-m", "clingo", entry, facts, "--warn=none", *args]
    return subprocess.run(cmd, capture_output=True, text=True, cwd=ROOT).stdout


def stats(out: str) -> str:
    keep = [line for line in out.splitlines() if line.split(":")[0].strip() in STATS]
    return "; ".join(" ".join(line.split()) for line in keep)


def heads(out: str, top: int) -> list[tuple[str, int]]:
    """Ground statements by head predicate (the ``--text`` output)."""
    count: collections.Counter[str] = collections.Counter()
    for line in out.splitlines():
        line = line.strip()
        if line.startswith("#show"):
            count["#show"] += 1
        elif line.startswith(":-"):
            count[":-"] += 1
        elif line:
            count[re.split(r"[(:. ]", line, maxsplit=1)[0] or "choice"] += 1
    return count.most_common(top)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("facts")
    parser.add_argument("--paths", nargs="+", default=["cli", "library"], choices=["cli", "library"])
    parser.add_argument("--ground-only", action="store_true")
    parser.add_argument("--heads", action="store_true", help="rules by head predicate")
    parser.add_argument("--time-limit", type=int, default=150, help="wall seconds per solve")
    args = parser.parse_args(argv)
    with tempfile.NamedTemporaryFile("w", suffix=".lp") as lib:
        lib.write(library_entry())
        lib.flush()
        for path in args.paths:
            entry = str(ASP / "ssh.lp") if path == "cli" else lib.name
            print(f"{path} ground: {stats(clingo(entry, args.facts, '-q', '--stats', '--solve-limit=0'))}",
                  flush=True)
            if not args.ground_only:
                out = clingo(entry, args.facts, "-q", "--stats", f"--time-limit={args.time_limit}")
                print(f"{path} solve: {stats(out)}", flush=True)
            if args.heads:
                for name, n in heads(clingo(entry, args.facts, "--text"), 12):
                    print(f"  {n:>9,} {name}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
