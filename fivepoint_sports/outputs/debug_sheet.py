"""Debug sheets: pictures of what the calibration saw (line pixels, lines, the fitted court,
the points), to see why a frame failed.
"""

from __future__ import annotations

from pathlib import Path

import cv2
import numpy as np

from ..camera import resized_points
from ..courts.model import Court
from ..detect.pixels import BRIGHT_LINES, DARK_LINES, EDGE_LINES
from ..frames.result import FrameRecord, FrameResult
from ..frames.working_size import to_working_size
from ..media import is_video
from .drawn_court import draw_court

FAMILY_COLOURS = ((0, 0, 255), (255, 128, 0), (0, 220, 255))  # BGR: red, blue, yellow


def draw_points(image: np.ndarray, points: dict[str, tuple[float, float]], colour: tuple,
                labels: bool = True, marker: int = cv2.MARKER_CROSS) -> np.ndarray:
    """Named pixel points with small labels (in place; returned)."""
    for name, (u, v) in points.items():
        p = (int(round(u)), int(round(v)))
        cv2.drawMarker(image, p, colour, marker, 12, 2)
        if labels:
            cv2.putText(image, name, (p[0] + 6, p[1] - 6), cv2.FONT_HERSHEY_SIMPLEX, 0.35,
                        colour, 1, cv2.LINE_AA)
    return image


def draw_debug(image: np.ndarray, result, court: Court) -> np.ndarray:
    """A 2 x 2 sheet for a person to see why a frame did or did not calibrate: the line pixels
    and the playing-surface mask; the lines by direction family (and the ellipses); the court
    drawn back with the camera and the matched samples; the keypoints and reference points.
    Drawn at the size the frame was calibrated at (``result.debug["working_scale"]``)."""
    scale = result.debug.get("working_scale", 1.0)
    camera, keypoints, references = result.camera, result.keypoints, result.reference_points
    if scale != 1.0:
        image = to_working_size(image, scale)
        camera = None if camera is None else camera.resized(scale)
        keypoints, references = (resized_points(p, scale) for p in (keypoints, references))
    base = image if image.ndim == 3 else cv2.cvtColor(image, cv2.COLOR_GRAY2BGR)
    ev = result.debug.get("evidence")
    a = (base * 0.5).astype(np.uint8)
    if ev is not None:
        a[ev.field] = (base[ev.field] * 0.8).astype(np.uint8)
        a[ev.pixels] = (255, 255, 255)
    b = (base * 0.5).astype(np.uint8)
    for line in result.debug.get("lines", []):
        e = line.endpoints.astype(int)
        colour = FAMILY_COLOURS[line.family] if line.family >= 0 else FAMILY_COLOURS[2]
        cv2.line(b, tuple(e[0]), tuple(e[1]), colour, 2, cv2.LINE_AA)
    for ellipse in result.debug.get("ellipses", []):
        if ellipse.params:
            cv2.ellipse(b, ellipse.params, (255, 0, 255), 2)
    c = base.copy()
    d = base.copy()
    if camera is not None:
        draw_court(c, camera, court, (0, 255, 0))
        matches = result.debug.get("matches")
        if matches is not None:
            for p in matches.image.astype(int):
                cv2.circle(c, tuple(p), 1, (0, 0, 255), -1)
        draw_court(d, camera, court, (0, 160, 0))
        draw_points(d, keypoints, (0, 255, 255))
        draw_points(d, references, (255, 0, 255), marker=cv2.MARKER_TILTED_CROSS)
    for img, label in ((a, "line pixels / surface"), (b, "lines by direction"),
                       (c, "fitted court + matched samples"), (d, sheet_title(result))):
        cv2.putText(img, label, (10, 24), cv2.FONT_HERSHEY_SIMPLEX, 0.7, (0, 0, 0), 4,
                    cv2.LINE_AA)
        cv2.putText(img, label, (10, 24), cv2.FONT_HERSHEY_SIMPLEX, 0.7, (255, 255, 255), 1,
                    cv2.LINE_AA)
    return np.vstack([np.hstack([a, b]), np.hstack([c, d])])


def sheet_title(result: FrameResult) -> str:
    """The debug sheet's summary of a frame: status, method, points, the camera, its
    confidence, the court of another sport that fits the frame better (if one does), and the
    lines' polarity where they were not the bright lines looked for first."""
    title = f"{result.status} {result.method} points={result.n_points}"
    if result.camera is not None:
        cam = result.camera
        title += (f" f={cam.focal_px:.0f}px C=({cam.centre[0]:.1f},{cam.centre[1]:.1f},"
                  f"{cam.centre[2]:.1f}) rms={result.reproj_rms_px or 0:.2f}px")
    if result.confidence is not None:
        title += f" confidence={result.confidence:.2f}"
    if result.better_court:
        title += f" ({result.better_court} fits better)"
    if result.has_camera and result.line_polarity != BRIGHT_LINES:
        title += {DARK_LINES: " dark lines", EDGE_LINES: " lines seen as colour edges"}.get(
            result.line_polarity, " lines of either tone")
    return title


def debug_sheet_jpeg(image: np.ndarray, result: FrameResult, court: Court) -> bytes:
    """The debug sheet of a frame calibrated with ``keep_debug``, as JPEG bytes (what a worker
    puts in the frame's record)."""
    ok, jpeg = cv2.imencode(".jpg", draw_debug(image, result, court))
    if not ok:
        raise ValueError("cannot encode the debug sheet as JPEG")
    return jpeg.tobytes()


class DebugSheets:
    """The debug sheets of a run, as a sink of its records: each record's ``debug_sheet``
    written to ``folder/<stem>[_<frame>].jpg``; an OSError where one cannot be written."""

    #: a sheet per file: a parallel run's are written as they come, in any order
    streams = True

    def __init__(self, folder: str | Path) -> None:
        self.folder = Path(folder)

    def put_in_plan_order(self, keys: list[tuple[str, int]]) -> None:
        """Nothing to do: the sheets are files of their own."""

    def path(self, source: str, frame: int) -> Path:
        """Where the sheet of ``frame`` of ``source`` goes (a video's frames carry their index,
        an image is its own)."""
        stem = Path(source).stem + (f"_{frame:06d}" if frame and is_video(source) else "")
        return self.folder / f"{stem}.jpg"

    def write(self, record: FrameRecord, image: np.ndarray | None = None) -> None:
        if record.debug_sheet is None:
            return
        path = self.path(record.source, record.frame)
        try:
            path.write_bytes(record.debug_sheet)
        except OSError as exc:
            raise OSError(f"cannot write the debug sheet {str(path)!r} "
                          f"({exc.strerror or exc})") from None
