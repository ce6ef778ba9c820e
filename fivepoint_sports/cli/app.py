"""The ``fivepoint`` command: a thin layer over the library, one module per command."""

from __future__ import annotations

from typing import Annotated

import typer

from .. import __version__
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


def _print_version(value: bool) -> None:
    if value:
        typer.echo(f"fivepoint {__version__}")
        raise typer.Exit()


@app.callback()
def options(
    version: Annotated[bool, typer.Option("--version", callback=_print_version, is_eager=True,
                                          help="Print the version and exit.")] = False,
) -> None:
    """Sports-broadcast camera calibration from court points (Chen 2016)."""


for command in (solve, calibrate, courts, render, simulate):
    app.command()(command)


def main() -> None:  # pragma: no cover
    app()
