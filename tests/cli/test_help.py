"""Every command's ``--help`` reads well at 80 columns: click's plain two columns, no line over
80 characters, an example, meaningful metavars (not typer's ``<str>``) and the bundled court
names wherever a court is expected; usage errors stay click's plain ones."""

from __future__ import annotations

import re

import pytest
from typer.testing import CliRunner

from fivepoint_sports.cli import app
from fivepoint_sports.courts.loader import list_courts

COMMANDS = ("solve", "calibrate", "courts", "render", "simulate", "project", "export")
#: the commands whose argument or option is a court name (or a court YAML path)
COURT_COMMANDS = ("solve", "calibrate", "courts", "render")
#: typer's type placeholders, which a metavar replaces
PLACEHOLDER = re.compile(r"<(str|int|float|bool|path|file|dir|int range|float range|list\[.*?\])>")


def help_of(*args: str) -> str:
    result = CliRunner().invoke(app, [*args, "--help"], terminal_width=80)
    assert result.exit_code == 0, result.output
    return result.output


@pytest.mark.parametrize("command", COMMANDS)
def test_help_fits_80_columns_with_an_example(command: str) -> None:
    text = help_of(command)
    long = [line for line in text.splitlines() if len(line) > 80]
    assert not long, "\n".join(long)
    assert "Example:" in text
    assert not PLACEHOLDER.search(text), PLACEHOLDER.findall(text)
    assert "╭" not in text  # rich's boxed panels are gone


@pytest.mark.parametrize("command", COURT_COMMANDS)
def test_help_lists_the_bundled_courts(command: str) -> None:
    text = " ".join(help_of(command).split())  # the names may wrap onto the next line
    for name in list_courts():
        assert re.search(rf"\b{name}\b", text), (name, text)
    assert "NAME|YAML" in text and "YAML path" in text


def test_calibrate_help_has_plain_flags_and_the_true_default_pairs() -> None:
    text = help_of("calibrate")
    for flag in ("--resume", "--repair", "--overwrite", "--spawn", "--serve", "--quiet"):
        assert re.search(rf"^  {flag}\s", text, re.M), flag
        assert f"--no-{flag[2:]}" not in text
    for pair in ("--track / --no-track", "--lens / --no-lens",
                 "--fixed-position / --no-fixed-position"):
        assert pair in text


def test_top_level_help_shows_every_summary_whole() -> None:
    text = help_of()
    assert not [line for line in text.splitlines() if len(line) > 80]
    for command in COMMANDS:
        line = next(line for line in text.splitlines() if line.startswith(f"  {command} "))
        assert not line.endswith("..."), line  # click cuts a summary that is too long


def test_usage_error_is_plain() -> None:
    result = CliRunner().invoke(app, ["calibrate"], terminal_width=80)
    assert result.exit_code == 2
    assert "Missing argument 'INPUT'" in result.output and "Usage:" in result.output
    assert "╭" not in result.output
