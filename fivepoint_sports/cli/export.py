"""``fivepoint export``: a camera CSV's cameras for OpenCV, COLMAP or SoccerNet."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer
from rich.markup import escape

from ..outputs.export import FORMATS, export_cameras
from .common import console, fail


def export(
    cameras: Annotated[Path, typer.Argument(
        help="The camera CSV `fivepoint calibrate --csv` wrote.", metavar="CAMERAS.csv",
        show_default=False)],
    fmt: Annotated[str, typer.Option(
        "--format", help="opencv: a YAML per frame; colmap: a text model; soccernet: a "
                         "JSON per frame.",
        metavar="opencv|colmap|soccernet", show_default=False)],
    out: Annotated[Path, typer.Option(
        help="The folder to write into (created if needed).", metavar="DIR",
        show_default=False)],
) -> None:
    """Export each ok frame's camera for another tool.

    Rows without an ok camera are skipped. A frame's file is <stem>_<frame:06d>.yml
    (.json), <stem> its source's, and replaces one of that name; COLMAP names a still
    by its file.

    \b
    Example:
      fivepoint export cameras.csv --format colmap --out sparse/0
    """
    if fmt not in FORMATS:
        raise fail(f"--format: unknown format {fmt!r}; use one of {', '.join(FORMATS)}")
    if not cameras.exists():
        raise fail(f"CAMERAS.csv: {str(cameras)!r} does not exist")
    if not cameras.is_file():
        raise fail(f"CAMERAS.csv: {str(cameras)!r} is not a file")
    if out.exists() and not out.is_dir():
        raise fail(f"--out: {str(out)!r} is a file, not a folder")
    try:
        result = export_cameras(cameras, fmt, out)
    except ValueError as exc:
        raise fail(str(exc)) from None
    except OSError as exc:
        what = (f"cannot write {str(exc.filename)!r} ({exc.strerror or exc})" if exc.filename
                else str(exc))
        raise fail(f"--out: {what}") from None
    line = f"{_count(result.exported, 'camera')} ({fmt}) -> {escape(str(out))}"
    if result.skipped:
        reasons = ", ".join(f"{n} {status}" for status, n in result.skipped.most_common())
        line += (f"; {_count(sum(result.skipped.values()), 'row')} without an ok camera "
                 f"skipped ({escape(reasons)})")
    console.print(line, highlight=False)


def _count(n: int, noun: str) -> str:
    """``1 camera``, ``2 cameras``."""
    return f"{n} {noun}{'s' if n != 1 else ''}"
