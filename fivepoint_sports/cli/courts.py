"""``fivepoint courts``: the court models and their named points."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer
from rich.table import Table

from ..courts.loader import list_courts, load_court
from ..courts.model import Court
from ..errors import CourtFileError
from ..media import IMAGE_SUFFIXES
from .common import COURT_METAVAR, COURT_NAMES, check_output, console, fail


def court_table(court: Court) -> Table:
    """A rich table of every named point: ground keypoints, then reference points, with x, y, z."""
    owner = {p: obj for obj in court.objects for p in obj.points}
    table = Table(
        title=f"{court.name}: {court.description} ({court.length:.4g} x {court.width:.4g} m)"
    )
    table.add_column("point")
    table.add_column("kind")
    for axis in "xyz":
        table.add_column(f"{axis} (m)", justify="right")
    section = None
    for name, (x, y, z) in court.keypoints.items():
        kind = court.point_kinds[name]
        if section is not None and (kind == "reference") != section:
            table.add_section()
        section = kind == "reference"
        label = f"{owner[name].kind} ({owner[name].name})" if name in owner else kind
        table.add_row(name, label, f"{x:.3f}", f"{y:.3f}", f"{z:.3f}")
    return table


def courts(
    name: Annotated[str | None, typer.Argument(
        help=f"Court: {COURT_NAMES} or a court YAML path; omit to list.",
        metavar=COURT_METAVAR,
        show_default=False)] = None,
    image: Annotated[Path | None, typer.Option(
        help="Draw a labelled bird's-eye diagram to this image.", dir_okay=False,
        metavar="FILE.png")] = None,
) -> None:
    """List the court models, or show one court's named points.

    With a court, prints its ground keypoints and its reference points above the ground
    (post tops, net corners, ...) with their x, y, z in metres.

    \b
    Example:
      fivepoint courts
      fivepoint courts tennis --image tennis.png
    """
    if image is not None and name is None:
        raise fail("--image needs a court NAME")
    check_output(image, "--image", tuple(sorted(IMAGE_SUFFIXES)))
    try:
        if name is None:
            table = Table(title="courts (fivepoint courts NAME for the points)")
            for col in ("name", "description", "ground keypoints", "off-plane points"):
                table.add_column(col)
            for court_name in list_courts():
                c = load_court(court_name)
                table.add_row(c.name, c.description, str(len(c.ground_keypoints)),
                              str(len(c.off_plane_points)))
            console.print(table)
            return
        court = load_court(name)
        console.print(court_table(court))
        if image is not None:
            from ..outputs.court_diagram import draw_birdseye  # OpenCV, when drawn

            draw_birdseye(court, image)
            console.print(f"diagram written to {image}")
    except (CourtFileError, ValueError, OSError) as exc:
        raise fail(str(exc)) from None
