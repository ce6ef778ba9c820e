"""``fivepoint solve``: a camera from hand-picked points, with error bars."""

from __future__ import annotations

import json
import math
import reprlib
from pathlib import Path
from typing import TYPE_CHECKING, Annotated, Any

import numpy as np
import typer
import yaml
from rich.table import Table

from ..courts.loader import list_courts, load_court, read_yaml
from ..courts.model import Court
from ..errors import CourtFileError
from .common import COURT_METAVAR, COURT_NAMES, console, fail

if TYPE_CHECKING:  # the solver (SciPy) is imported when a solve runs: the CLI starts fast
    from ..solve.from_points import CalibrationResult

#: the largest image coordinate (px) and court coordinate (m) a points file may give: beyond
#: them no camera is meant (a typo, or a value that would overflow the solve)
MAX_PIXEL = 1e6
MAX_METRES = 1000.0


def _numbers(value: Any, n: int, field: str, source: str, bound: float = MAX_PIXEL,
             positive: bool = False) -> np.ndarray:
    """``value`` as n finite numbers within +-``bound`` (and above 0 if ``positive``), or a
    ValueError naming the file and field (``true`` is not a number here, though YAML's and
    Python's booleans pass for 1)."""
    what = "two" if n == 2 else "three"
    items = value if isinstance(value, (list, tuple)) else None
    try:  # (YAML 1.1 reads 1e6 as a string: a number written so is still one)
        if items is None or len(items) != n or any(isinstance(v, bool) for v in items):
            raise ValueError
        arr = np.array([float(v) for v in items])
    except (TypeError, ValueError):
        raise ValueError(f"{source}: `{field}` must be {what} numbers, got {_shown(value)}"
                         ) from None
    if not np.isfinite(arr).all() or (np.abs(arr) > bound).any():
        raise ValueError(f"{source}: `{field}` must be {what} finite numbers within "
                         f"+-{bound:g}, got {_shown(value)}")
    if positive and (arr <= 0).any():
        raise ValueError(f"{source}: `{field}` must be positive, got {_shown(value)}")
    return arr


def _shown(value: Any, limit: int = 80) -> str:
    """The repr of a value from a file, shortened (a value may be huge)."""
    return reprlib.repr(value)[:limit]


def _court_arg(name_or_path: str, params: Any = None, source: str = "") -> Court:
    """A court by name or YAML path; CourtFileError (a ValueError) says what is wrong."""
    if params is not None and not isinstance(params, dict):
        raise ValueError(f"{source}: `court_parameters` must be a mapping, got {_shown(params)}")
    try:
        return load_court(name_or_path, **(params or {}))
    except CourtFileError as exc:
        if not params:
            raise
        # the values are the user's, in their file: say so first
        raise ValueError(f"{source}: `court_parameters` do not fit {name_or_path!r}: "
                         f"{exc}") from None


def _named_points(points: dict, court: Court, path: Path) -> tuple[list, list, list[str]]:
    """{keypoint_name: [u, v]} -> image and world points, failing on unknown names with the
    close matches."""
    x, X, names = [], [], []
    for name, uv in points.items():
        if name not in court.keypoints:
            close = court.close_matches(str(name))
            hint = f"; did you mean {', '.join(close)}?" if close else ""
            raise ValueError(f"{path}: `points.{name}`: court {court.name!r} has no keypoint "
                             f"{name!r}{hint} (`fivepoint courts {court.name}` lists them)")
        x.append(_numbers(uv, 2, f"points.{name}", str(path)))
        X.append(np.asarray(court.keypoints[name], dtype=float))
        names.append(str(name))
    return x, X, names


def load_points_file(path: Path, court_override: str | None = None,
                     ) -> tuple[np.ndarray, np.ndarray, np.ndarray, list[str] | None]:
    """Read a points YAML: ``image_size: [w, h]`` or ``principal_point: [cx, cy]``, and either
    ``points: [{image: [u, v], world: [x, y, z]}, ...]`` or, with ``court: NAME_OR_PATH``
    (and optionally ``court_parameters: {...}``), ``points: {keypoint_name: [u, v]}``.

    Returns image points (M, 2), world points (M, 3), the principal point and point names.
    Raises ValueError with the file and field on malformed input.
    """
    try:
        doc = read_yaml(path.read_text())
    except yaml.YAMLError as exc:
        raise ValueError(f"{path}: not valid YAML: {exc}") from None
    except UnicodeDecodeError:
        raise ValueError(f"{path}: not a text file (not UTF-8)") from None
    if not isinstance(doc, dict):
        raise ValueError(f"{path}: expected a mapping with `points` and `image_size` or "
                         "`principal_point`")
    if "principal_point" in doc:
        pp = _numbers(doc["principal_point"], 2, "principal_point", str(path), positive=True)
    elif "image_size" in doc:
        pp = _numbers(doc["image_size"], 2, "image_size", str(path), positive=True) / 2.0
    else:
        raise ValueError(f"{path}: give `image_size: [width, height]` or "
                         "`principal_point: [cx, cy]`")
    points = doc.get("points")
    court_name = court_override or doc.get("court")
    if isinstance(points, dict) and points:
        if court_name is None:
            raise ValueError(f"{path}: named `points` need `court: NAME` (or --court): one of "
                             f"{', '.join(list_courts())}, or a court YAML path")
        court = _court_arg(str(court_name), doc.get("court_parameters"), str(path))
        x, X, names = _named_points(points, court, path)
        return np.array(x), np.array(X), pp, names
    if not isinstance(points, list) or not points:
        raise ValueError(f"{path}: `points` must be a list of {{image: [u, v], world: [x, y, z]}} "
                         "or, with `court:`, a mapping {keypoint_name: [u, v]}")
    x, X, names = [], [], []
    for i, p in enumerate(points):
        if not isinstance(p, dict) or "image" not in p or "world" not in p:
            raise ValueError(f"{path}: `points[{i}]` needs `image: [u, v]` and `world: [x, y, z]`")
        x.append(_numbers(p["image"], 2, f"points[{i}].image", str(path)))
        X.append(_numbers(p["world"], 3, f"points[{i}].world", str(path), MAX_METRES))
        names.append(str(p.get("name", f"#{i}")))
    return np.array(x), np.array(X), pp, names


def _result_dict(result: CalibrationResult) -> dict[str, Any]:
    cam = result.camera
    d = cam.to_dict()
    d.update(method=result.method, n_points=result.n_points, reproj_rms_px=result.rms_px,
             residuals_px=result.residuals_px.tolist(), std=result.std,
             homography=(cam.homography / cam.homography[2, 2]).tolist())
    return d


def _print_result(result: CalibrationResult, names: list[str] | None) -> None:
    cam = result.camera
    pan, tilt, roll = cam.angles_deg
    std = result.std

    def pm(key: str, fmt: str) -> str:
        return f" ± {std[key]:{fmt}}" if key in std and math.isfinite(std[key]) else ""

    table = Table(title=f"camera ({result.method}, {result.n_points} points)", show_header=False)
    table.add_row("focal", f"{cam.focal_px:.2f}{pm('focal_px', '.2f')} px")
    for i, axis in enumerate("xyz"):
        table.add_row(f"cam_{axis}", f"{cam.centre[i]:.3f}{pm('cam_' + axis, '.3f')} m")
    table.add_row("pan", f"{pan:.3f}{pm('pan_deg', '.3f')} deg")
    table.add_row("tilt", f"{tilt:.3f}{pm('tilt_deg', '.3f')} deg")
    table.add_row("roll", f"{roll:.3f}{pm('roll_deg', '.3f')} deg")
    cx, cy = cam.principal_point
    table.add_row("principal point", f"({cx:.1f}, {cy:.1f}) px")
    table.add_row("reprojection RMS", f"{result.rms_px:.3f} px")
    console.print(table)
    if names:
        per_point = Table(title="residuals")
        per_point.add_column("point")
        per_point.add_column("error (px)", justify="right")
        for name, r in zip(names, result.residuals_px):
            per_point.add_row(name, f"{r:.3f}")
        console.print(per_point)


def solve(
    points_file: Annotated[Path, typer.Argument(
        help="YAML of image_size (or principal_point) and points.", exists=True,
        dir_okay=False, metavar="POINTS.yaml", show_default=False)],
    as_json: Annotated[bool, typer.Option("--json", help="Print JSON for machines.")] = False,
    court: Annotated[str | None, typer.Option(
        help=f"Court of named points, instead of the file's: {COURT_NAMES} or a court YAML "
             "path.", metavar=COURT_METAVAR)] = None,
) -> None:
    """A camera from hand-picked points, with error bars.

    The points are pixels with court coordinates, or with a court's keypoint names.
    Prints the focal length, the camera's centre, pan, tilt and roll with their standard
    deviations, and each point's error.

    \b
    Example:
      fivepoint solve samples/tennis_points.yaml --json
    """
    try:
        x, X, pp, names = load_points_file(points_file, court)
        from ..solve.from_points import calibrate_points

        result = calibrate_points(x, X, pp)
    except (ValueError, OSError) as exc:  # DegenerateConfigurationError is a ValueError
        raise fail(str(exc)) from None
    if as_json:
        typer.echo(json.dumps(_result_dict(result), indent=2))
    else:
        _print_result(result, names)
