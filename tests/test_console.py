"""The console script: pyproject's [project.scripts] names ``ssh-abducer``,
which resolves to the same main as ``python -m bridge``; ``--version``; and
every subcommand's ``--help`` says what it reads and writes, with an example."""
import importlib
import sys
import tomllib
from pathlib import Path

import pytest

from bridge.cli import main as cli_main

ROOT = Path(__file__).resolve().parent.parent
PROJECT = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
COMMANDS = ("solve", "explore", "replay", "demo", "pathmerge")


def test_the_console_script_is_named_after_the_project_and_resolves():
    target = PROJECT["scripts"][PROJECT["name"]]
    module, _, function = target.partition(":")
    assert getattr(importlib.import_module(module), function) is cli_main.main


def test_version(capsys, monkeypatch):
    monkeypatch.setattr(sys, "argv", ["/usr/local/bin/ssh-abducer"])
    with pytest.raises(SystemExit) as done:
        cli_main.main(["--version"])
    assert done.value.code == 0
    assert capsys.readouterr().out.strip() == f"ssh-abducer {PROJECT['version']}"


@pytest.mark.parametrize("command", COMMANDS)
def test_every_subcommand_says_what_it_reads_and_writes(capsys, command):
    with pytest.raises(SystemExit):
        cli_main.main([command, "--help"])
    text = capsys.readouterr().out
    assert "Reads:" in text and "Writes" in text and "example:" in text
    assert f"ssh-abducer {command}" in text.split("example:")[1]
