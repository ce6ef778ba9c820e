"""The ``fivepoint`` command: a thin layer over the library, one module per command."""

from __future__ import annotations

import typer

from .calibrate import calibrate
from .courts import courts
from .render import render
from .simulate import simulate
from .solve import solve

app = typer.Typer(
    help="Sports-broadcast camera calibration from court points (Chen 2016).",
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
)

for command in (solve, calibrate, courts, render, simulate):
    app.command()(command)


def main() -> None:  # pragma: no cover
    app()
