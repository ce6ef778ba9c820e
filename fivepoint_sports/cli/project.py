"""``fivepoint project``: points through the cameras of a camera CSV, pixels to court metres on
the ground (with error bars) or, with ``--to-image``, court metres to pixels."""

from __future__ import annotations

from collections import Counter
from pathlib import Path
from typing import Annotated

import typer

from ..outputs.points import (
    COURT_COLUMNS,
    IMAGE_COLUMNS,
    court_to_image,
    image_to_court,
    points_header,
    write_points_csv,
)
from .common import check_not_an_input, check_output, console, fail


def project(
    cameras: Annotated[Path, typer.Argument(
        help="The camera CSV `fivepoint calibrate --csv` wrote.", metavar="CAMERAS.csv",
        show_default=False)],
    points: Annotated[Path, typer.Argument(
        help="Points: frame, u, v (frame, x_m, y_m[, z_m] with --to-image).",
        metavar="POINTS.csv", show_default=False)],
    out: Annotated[Path, typer.Option(
        help="The CSV to write (replaced if it exists).", dir_okay=False,
        metavar="OUT.csv", show_default=False)],
    to_image: Annotated[bool, typer.Option(
        "--to-image", help="Court metres to pixels (through the lens) instead.")] = False,
) -> None:
    """Map points through each frame's camera: pixels to court metres.

    Each row of POINTS.csv (its other columns kept) gains x_m, y_m on the ground,
    error bars std_x_m, std_y_m and a status: ok, no_camera (no ok camera for the
    frame) or behind (the ray misses the ground). --to-image adds u, v instead.

    \b
    Example:
      fivepoint project cameras.csv feet.csv --out feet_on_pitch.csv
    """
    for path, name in ((cameras, "CAMERAS.csv"), (points, "POINTS.csv")):
        if not path.exists():
            raise fail(f"{name}: {str(path)!r} does not exist")
        if not path.is_file():
            raise fail(f"{name}: {str(path)!r} is not a file")
    check_output(out, "--out")
    check_not_an_input([("--out", out)], [str(cameras), str(points)])
    try:
        rows = (court_to_image if to_image else image_to_court)(cameras, points)
        added = IMAGE_COLUMNS if to_image else COURT_COLUMNS
        header = [] if rows else [*points_header(points), *added]  # a file of no points
        write_points_csv(out, rows, [c for c in dict.fromkeys(header)])
    except (ValueError, OSError) as exc:
        raise fail(str(exc)) from None
    counts = Counter(row["status"] for row in rows)
    summary = ", ".join(f"{counts[s]} {s}" for s in ("ok", "no_camera", "behind") if counts[s])
    console.print(f"{len(rows)} points -> {out}" + (f" ({summary})" if summary else ""),
                  highlight=False)
