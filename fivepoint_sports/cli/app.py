"""The ``fivepoint`` command: a thin layer over the library, one module per command."""

from __future__ import annotations

import os
import warnings
from typing import Annotated, Any

import typer
from rich.markup import escape

from .. import __version__
from .calibrate import calibrate
from .common import HelpCommand, err_console
from .courts import courts
from .export import export
from .project import project
from .render import render
from .simulate import simulate
from .solve import solve

# rich_markup_mode=None: click's plain help, two columns that read well at 80 (rich's boxed
# table squeezes the help into a narrow column); usage errors are click's plain ones too
app = typer.Typer(
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
    rich_markup_mode=None,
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
    """Sports-broadcast camera calibration from court points (Chen 2016).

    Run `fivepoint COMMAND --help` for a command's options; README.md has the details.

    \b
    Example:
      fivepoint courts
      fivepoint calibrate match.mp4 --court soccer --csv cameras.csv
    """
    quiet_libraries()


def quiet_libraries() -> None:
    """Keep the tool's output its own: FFmpeg's messages on a damaged video ("moov atom not
    found"), OpenCV's and rerun's log lines and other libraries' Python warnings are left out
    (each input's row and message say what went wrong); the library's own warnings (a viewer
    that cannot start) are printed as one line, without the source line Python shows. Set
    before the first video is opened, here and in the worker processes, which inherit the
    environment; a value the user set is kept."""
    os.environ.setdefault("OPENCV_FFMPEG_LOGLEVEL", "-8")  # AV_LOG_QUIET
    os.environ.setdefault("RUST_LOG", "error")  # rerun's SDK
    # the resource tracker of --workers, which outlives a parent killed outright, counts the
    # queues' semaphores it frees: its words, not ours
    os.environ.setdefault("PYTHONWARNINGS", "ignore:resource_tracker:UserWarning")
    warnings.showwarning = _show_warning
    if "OPENCV_LOG_LEVEL" not in os.environ:
        import cv2.utils.logging as cv_logging

        cv_logging.setLogLevel(cv_logging.LOG_LEVEL_ERROR)


def _show_warning(message: Warning | str, category: type[Warning], filename: str, lineno: int,
                  file: Any = None, line: str | None = None) -> None:
    """Print a warning of this package as ``warning: <message>``; drop other libraries'."""
    if f"{os.sep}fivepoint_sports{os.sep}" in filename:
        err_console.print(f"[yellow]warning: {escape(str(message))}[/]", highlight=False)


for command in (solve, calibrate, courts, render, simulate, project, export):
    app.command(cls=HelpCommand)(command)


def main() -> None:  # pragma: no cover
    app()
