"""Points through the calibrated cameras of a camera CSV: image pixels to court metres on the
ground (a player tracker's foot points onto the pitch), with error bars from the camera's std
columns, and court metres back to pixels (``fivepoint project``).

Each point row names its ``frame`` (and ``source`` where the points carry one) and is matched to
the camera CSV's row of that frame; its other columns are kept as they are, and the results
follow them: ``x_m, y_m, std_x_m, std_y_m, status`` (or ``u, v, status``), ``status`` being
``ok``, ``no_camera`` (no ``ok`` camera for the frame) or ``behind`` (the ray misses the ground in
front of the camera, or the point is behind it).
"""

from __future__ import annotations

import csv
import math
import re
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from ..camera import Camera, rotation_from_angles
from ..solve.covariance import STD_NAMES
from .camera_csv import camera_from_row, read_camera_csv

#: the camera parameters whose standard deviations :func:`ground_points_with_std` propagates:
#: the camera CSV's ``std_<name>`` columns (focal px, centre m, pan/tilt/roll deg, k1)
GROUND_STD_NAMES = (*STD_NAMES, "k1")
#: central-difference steps of those parameters (focal: a fraction of it); small against any
#: error bar, large against rounding
_STEPS = {"focal_px": 1e-6, "cam_x": 1e-5, "cam_y": 1e-5, "cam_z": 1e-5, "pan_deg": 1e-5,
          "tilt_deg": 1e-5, "roll_deg": 1e-5, "k1": 1e-6}

Cameras = str | Path | Sequence[Mapping[str, Any]]
Points = str | Path | Sequence[Mapping[str, Any]]


def camera_std(row: Mapping[str, Any]) -> dict[str, float]:
    """The standard deviations a camera CSV row carries (``std_focal_px`` ... ``std_k1``), by
    :data:`GROUND_STD_NAMES`; empty, absent or non-finite ones (unknown) are left out."""
    std: dict[str, float] = {}
    for name in GROUND_STD_NAMES:
        text = row.get(f"std_{name}")
        if text is None or str(text).strip() == "":
            continue
        try:
            value = float(text)
        except ValueError:
            raise ValueError(f"std_{name} {text!r} is not a number") from None
        if math.isfinite(value):
            std[name] = value
    return std


def _perturbed(camera: Camera, name: str, step: float) -> Camera:
    """``camera`` with one of :data:`GROUND_STD_NAMES` moved by ``step`` (its rotation rebuilt
    only for an angle)."""
    R, f, centre, k1 = camera.R, camera.focal_px, camera.centre.copy(), camera.k1
    if name.endswith("_deg"):
        angles = dict(zip(("pan_deg", "tilt_deg", "roll_deg"), camera.angles_deg))
        angles[name] += step
        R = rotation_from_angles(angles["pan_deg"], angles["tilt_deg"], angles["roll_deg"])
    elif name.startswith("cam_"):
        centre["xyz".index(name[-1])] += step
    elif name == "focal_px":
        f += step
    else:
        k1 += step
    return Camera(f, R, centre, camera.principal_point, k1=k1, k2=camera.k2)


def ground_points_with_std(camera: Camera, std: Mapping[str, float], uv: Any
                           ) -> tuple[np.ndarray, np.ndarray]:
    """Pixels ``uv`` (N, 2) -> their ground points ``XY`` (N, 2, court metres, Z = 0) and the
    standard deviations of X and Y (N, 2).

    ``std`` holds standard deviations of some of :data:`GROUND_STD_NAMES` (as
    :func:`camera_std` reads them); each is taken as an independent error and propagated
    through :meth:`Camera.backproject_to_ground` by a central-difference Jacobian (all the
    points at once). The camera CSV carries only the diagonal of the camera's covariance, so
    correlations between parameters are ignored: a fit trades focal against distance, pan
    against position, so that their errors largely cancel on the court it was fitted to, and
    there the bars tend to be too large (conservative); they are approximate, first-order
    ones everywhere. The pixel itself is taken as exact. NaN where
    the ray misses the ground (above the horizon, beyond the lens' fold) and, for the std,
    where a moved camera's does; zeros for an empty ``std``.
    """
    unknown = sorted(set(std) - set(GROUND_STD_NAMES))
    if unknown:
        raise ValueError(f"no such camera parameter: {', '.join(unknown)} (have "
                         f"{', '.join(GROUND_STD_NAMES)})")
    bad = [k for k, s in std.items() if not (math.isfinite(s) and s >= 0)]
    if bad:
        raise ValueError(f"std of {', '.join(bad)} must be a finite number >= 0")
    uv = np.asarray(uv, dtype=float).reshape(-1, 2)
    XY = camera.backproject_to_ground(uv)
    variance = np.zeros_like(XY)
    for name, sigma in std.items():
        if sigma == 0.0:
            continue
        h = _STEPS[name] * (camera.focal_px if name == "focal_px" else 1.0)
        dXY = (_perturbed(camera, name, h).backproject_to_ground(uv)
               - _perturbed(camera, name, -h).backproject_to_ground(uv)) / (2.0 * h)
        variance += (dXY * sigma) ** 2
    return XY, np.where(np.isnan(XY), np.nan, np.sqrt(variance))


def image_to_court(cameras: Cameras, points: Points) -> list[dict[str, Any]]:
    """Pixel points -> court metres on the ground, each with its error bars.

    ``cameras``: a camera CSV's path or its rows (:func:`.read_camera_csv`); ``points``: a
    CSV's path or dicts with ``frame``, ``u``, ``v`` (pixels, as the image shows them, through
    the lens) and, optionally, ``source``. Returns one dict per point: its fields as given,
    then ``x_m, y_m`` (floats, NaN where none), ``std_x_m, std_y_m`` (from the camera's std
    columns, :func:`ground_points_with_std`; NaN where the camera has none) and ``status``
    (``ok``, ``no_camera``, ``behind``). A field of the same name as one of these is
    replaced in place. A ValueError names the point of bad input.
    """
    rows, where = _point_rows(points, ("frame", "u", "v"))
    uv = np.array([[_number(r, "u", w), _number(r, "v", w)] for r, w in zip(rows, where)],
                  dtype=float).reshape(-1, 2)
    XY = np.full((len(rows), 2), np.nan)
    std = np.full((len(rows), 2), np.nan)
    status = ["no_camera"] * len(rows)
    for camera_row, index in _group_by_camera(cameras, rows, where):
        camera, sigma = _camera(camera_row)
        if camera is None:
            continue
        XY[index], s = ground_points_with_std(camera, sigma, uv[index])
        if sigma:
            std[index] = s
        for i, hit in zip(index, np.isfinite(XY[index, 0])):
            status[i] = "ok" if hit else "behind"
    return [{**r, "x_m": float(p[0]), "y_m": float(p[1]), "std_x_m": float(s[0]),
             "std_y_m": float(s[1]), "status": st}
            for r, p, s, st in zip(rows, XY, std, status)]


def court_to_image(cameras: Cameras, points: Points) -> list[dict[str, Any]]:
    """Court points -> pixels (through the lens), the inverse of :func:`image_to_court`.

    ``points``: a CSV's path or dicts with ``frame``, ``x_m``, ``y_m`` and, optionally,
    ``z_m`` (metres, default 0: on the ground) and ``source``. Returns one dict per point: its
    fields as given, then ``u, v`` (floats, NaN where none) and ``status`` (``ok``,
    ``no_camera``, ``behind``: behind the camera, or beyond the lens' fold).
    """
    rows, where = _point_rows(points, ("frame", "x_m", "y_m"))
    X = np.array([[_number(r, "x_m", w), _number(r, "y_m", w), _number(r, "z_m", w, 0.0)]
                  for r, w in zip(rows, where)], dtype=float).reshape(-1, 3)
    uv = np.full((len(rows), 2), np.nan)
    status = ["no_camera"] * len(rows)
    for camera_row, index in _group_by_camera(cameras, rows, where):
        camera = _camera(camera_row)[0]
        if camera is None:
            continue
        uv[index] = camera.project(X[index])
        for i, hit in zip(index, np.isfinite(uv[index, 0])):
            status[i] = "ok" if hit else "behind"
    return [{**r, "u": float(p[0]), "v": float(p[1]), "status": st}
            for r, p, st in zip(rows, uv, status)]


def points_header(path: str | Path) -> list[str]:
    """The column names of a points CSV (its first line; [] for an empty file)."""
    with open(path, newline="", encoding="utf-8-sig") as fh:
        return next(csv.reader(fh), [])


def read_points_csv(path: str | Path) -> tuple[list[dict[str, str]], list[str]]:
    """A points CSV's rows (dicts of strings, in the file's column order) and, for each, where
    it is (``<path>: line <n>``) for messages; a ValueError naming the file for what is no
    CSV of rows under a header."""
    try:
        with open(path, newline="", encoding="utf-8-sig") as fh:
            reader = csv.DictReader(fh)
            rows, where = [], []
            for row in reader:
                if None in row:
                    raise ValueError(f"line {reader.line_num}: more fields than the header has")
                rows.append(row)
                where.append(f"{path}: line {reader.line_num}")
            if reader.fieldnames is None:
                raise ValueError("empty file: no header")
    except (ValueError, csv.Error) as exc:  # UnicodeDecodeError is a ValueError
        raise ValueError(f"{path}: {exc}") from None
    return rows, where


#: the columns :func:`image_to_court` and :func:`court_to_image` add to a point's
COURT_COLUMNS = ("x_m", "y_m", "std_x_m", "std_y_m", "status")
IMAGE_COLUMNS = ("u", "v", "status")


def write_points_csv(path: str | Path, rows: Sequence[Mapping[str, Any]],
                     columns: Sequence[str] = ()) -> None:
    """Rows (as :func:`image_to_court` or :func:`court_to_image` give them) as a CSV:
    ``columns`` first (the header of a file without rows), then every other field in the order
    first met; floats in full (``repr``), NaN as an empty field."""
    columns = dict.fromkeys(columns)
    for row in rows:
        columns.update(dict.fromkeys(row))
    with open(path, "w", newline="", encoding="utf-8") as fh:
        writer = csv.DictWriter(fh, fieldnames=list(columns), restval="")
        writer.writeheader()
        writer.writerows({k: _cell(v) for k, v in row.items()} for row in rows)


def _cell(value: Any) -> str:
    if value is None:
        return ""
    if isinstance(value, (float, np.floating)):
        return repr(float(value)) if math.isfinite(value) else ""
    return str(value)


def _point_rows(points: Points, required: tuple[str, ...]
                ) -> tuple[list[dict[str, Any]], list[str]]:
    """The point rows (copies) and where each is, checked for the ``required`` columns."""
    if isinstance(points, (str, Path)):
        rows, where = read_points_csv(points)
        header = points_header(points)
        missing = [c for c in required if c not in header]
        if missing:
            raise ValueError(f"{points}: no column {', '.join(missing)} (the header has "
                             f"{', '.join(header) or 'nothing'}); need {', '.join(required)}")
        return [dict(r) for r in rows], where
    rows = [dict(r) for r in points]
    where = [f"points[{i}]" for i in range(len(rows))]
    for row, w in zip(rows, where):
        missing = [c for c in required if c not in row]
        if missing:
            raise ValueError(f"{w}: no {', '.join(missing)}; need {', '.join(required)}")
    return rows, where


def _number(row: Mapping[str, Any], column: str, where: str, default: float | None = None
            ) -> float:
    """A finite number of a point's field (``default`` for an empty or absent one)."""
    value = row.get(column)
    if default is not None and (value is None or str(value).strip() == ""):
        return default
    try:
        number = float(value)  # type: ignore[arg-type]
    except (TypeError, ValueError):
        raise ValueError(f"{where}: {column} {value!r} is not a number") from None
    if not math.isfinite(number):
        raise ValueError(f"{where}: {column} {value!r} is not a finite number")
    return number


def _frame(value: Any, where: str) -> int:
    """A frame index: a whole number >= 0."""
    if isinstance(value, (int, np.integer)) and not isinstance(value, bool) and value >= 0:
        return int(value)
    text = "" if value is None else str(value).strip()
    if re.fullmatch(r"[0-9]+", text):
        return int(text)
    raise ValueError(f"{where}: frame {value!r} is not a frame index (a whole number >= 0)")


def _camera(row: Mapping[str, Any]) -> tuple[Camera | None, dict[str, float]]:
    """The camera of a camera CSV row (None where not ``ok``) and its std (:func:`camera_std`);
    a ValueError naming the row's source and frame for fields that are not numbers."""
    try:
        return camera_from_row(row), camera_std(row)
    except (ValueError, TypeError) as exc:
        raise ValueError(f"camera CSV, {row.get('source')!r} frame {row.get('frame')}: "
                         f"{exc}") from None


def _group_by_camera(cameras: Cameras, rows: Sequence[Mapping[str, Any]], where: Sequence[str]
                     ) -> list[tuple[Mapping[str, Any], np.ndarray]]:
    """The camera row of each point's frame, with the indices of the points it sees (points
    without one are left out). Matched on ``frame``, and on ``source`` where the points have
    one; a frame that several sources of the camera CSV have is a ValueError for a point
    without a source. Of rows with the same source and frame, the last counts (a resumed run's
    retry follows the row it replaces)."""
    camera_rows = read_camera_csv(cameras) if isinstance(cameras, (str, Path)) else cameras
    by_key: dict[tuple[str, int], Mapping[str, Any]] = {}
    sources: dict[int, set[str]] = {}
    for row in camera_rows:
        frame = str(row.get("frame") or "")
        if re.fullmatch(r"[0-9]+", frame) and None not in row.values():  # not a cut-off row
            by_key[(str(row.get("source") or ""), int(frame))] = row
            sources.setdefault(int(frame), set()).add(str(row.get("source") or ""))
    groups: dict[tuple[str, int], list[int]] = {}
    for i, (row, w) in enumerate(zip(rows, where)):
        frame = _frame(row.get("frame"), w)
        if "source" in row:
            key = (str(row["source"] or ""), frame)
        elif len(sources.get(frame, ())) > 1:
            raise ValueError(
                f"{w}: frame {frame} is in the camera CSV for several sources "
                f"({', '.join(sorted(sources[frame]))}); give the points a source column")
        else:
            key = (next(iter(sources.get(frame, {""}))), frame)
        groups.setdefault(key, []).append(i)
    return [(by_key[key], np.array(index)) for key, index in groups.items() if key in by_key]
