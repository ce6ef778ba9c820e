"""A labelled bird's-eye diagram of a court model (``fivepoint courts NAME --image``)."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import cv2
import numpy as np

from ..courts.model import Court, Surface, bgr, paint_outlines

#: fractional bits of OpenCV's sub-pixel drawing
SHIFT = 4
#: a label: its text, where it starts (px) and its colour (BGR)
Label = tuple[str, tuple[int, int], tuple[int, int, int]]


@dataclass(frozen=True)
class _Canvas:
    """Court metres to diagram pixels: +X right, +Y up, ``px`` pixels a metre, the court's
    centre at (``half_x``, ``half_y``) metres from the top-left corner."""

    half_x: float
    half_y: float
    px: float

    def to_px(self, xy: np.ndarray, fixed: bool = True) -> np.ndarray:
        """(N, 2) pixels of (N, 2+) court points: fixed point (:data:`SHIFT` bits, int32) for
        drawing, or float."""
        xy = np.atleast_2d(np.asarray(xy, dtype=float))[:, :2]
        uv = np.stack([(xy[:, 0] + self.half_x) * self.px, (self.half_y - xy[:, 1]) * self.px],
                      axis=1)
        return np.round(uv * (1 << SHIFT)).astype(np.int32) if fixed else uv


def draw_birdseye(
    court: Court,
    path: str | Path | None = None,
    px_per_m: float | None = None,
    margin_m: float = 3.0,
    surface: str | None = None,
    labels: bool = True,
) -> np.ndarray:
    """Draw a labelled bird's-eye diagram of the court and write it as PNG to ``path`` (if given).

    +X points right and +Y up (the near side, y < 0, at the bottom).  The image covers the
    playing area plus ``margin_m`` on every side: ``round((length + 2 margin) px_per_m)`` pixels
    wide and ``round((width + 2 margin) px_per_m)`` high; ``px_per_m`` defaults to a 1600 px wide
    image.  Lines are drawn at their true width, ground keypoints as dots, reference points as
    crosses (labelled with their height).  Returns the image (BGR, as written).
    """
    px = px_per_m if px_per_m is not None else 1600.0 / (court.length + 2 * margin_m)
    if px <= 0 or margin_m < 0:
        raise ValueError("px_per_m must be positive and margin_m non-negative")
    canvas = _Canvas(court.half_length + margin_m, court.half_width + margin_m, px)
    w, h = round(2 * canvas.half_x * px), round(2 * canvas.half_y * px)
    img = np.empty((h, w, 3), np.uint8)
    _paint_court(img, court, court.surfaces[surface] if surface is not None else court.surface,
                 canvas)
    _draw_objects(img, court, canvas)
    marked = _mark_points(img, court, canvas)
    title = f"{court.name}: {court.length:.4g} x {court.width:.4g} m"
    img = _draw_labels(img, [(title, (8, 20), (20, 20, 20))] + (marked if labels else []))
    if path is not None and not cv2.imwrite(str(path), img):
        raise OSError(f"could not write {path}")
    return img


def _paint_court(img: np.ndarray, court: Court, surf: Surface, canvas: _Canvas) -> None:
    """The surround, the playing area and every line at its painted width (in place)."""
    img[:] = bgr(surf.surround)
    area = np.array([[-1, -1], [1, -1], [1, 1], [-1, 1]]) * [court.half_length, court.half_width]
    cv2.fillPoly(img, [canvas.to_px(area)], bgr(surf.playing), cv2.LINE_AA, SHIFT)
    for line in court.lines:
        colour = bgr(line.colour or court.line_colour)
        cv2.fillPoly(img, [canvas.to_px(p) for p in paint_outlines(line)], colour, cv2.LINE_AA,
                     SHIFT)
        cv2.polylines(img, [canvas.to_px(line.sample(0.1))], False, colour, 1, cv2.LINE_AA,
                      SHIFT)


def _draw_objects(img: np.ndarray, court: Court, canvas: _Canvas) -> None:
    """The reference objects seen from above: quads' outlines, cylinders' axes at their true
    thickness, rings (in place)."""
    for obj in court.objects:
        colour = bgr(obj.colour)
        for quad in obj.quads:
            cv2.polylines(img, [canvas.to_px(quad)], True, colour, 1, cv2.LINE_AA, SHIFT)
        for base, top, radius in obj.cylinders:
            (u0, v0), (u1, v1) = canvas.to_px(np.stack([base, top]))
            thickness = max(1, round(2 * radius * canvas.px))
            cv2.line(img, (u0, v0), (u1, v1), colour, thickness, cv2.LINE_AA, SHIFT)
        for centre, radius in obj.rings:
            c = canvas.to_px(centre)[0]
            cv2.circle(img, (int(c[0]), int(c[1])), round(radius * canvas.px * (1 << SHIFT)),
                       colour, 2, cv2.LINE_AA, SHIFT)


def _mark_points(img: np.ndarray, court: Court, canvas: _Canvas) -> list[Label]:
    """Ground keypoints as dots, reference points as crosses (those above one another share
    one, labelled with each height), in place; returns their labels."""
    labels: list[Label] = []
    ground_colour, reference_colour = (30, 30, 200), (170, 50, 10)
    for name, p in court.ground_keypoints.items():
        uv = canvas.to_px(np.array(p), False)[0]
        cv2.circle(img, (int(uv[0]), int(uv[1])), 3, ground_colour, -1, cv2.LINE_AA)
        labels.append((name, (int(uv[0]) + 5, int(uv[1]) - 5), ground_colour))
    stacked: dict[tuple[float, float], list[str]] = {}
    for name, (x, y, z) in court.reference_points.items():
        stacked.setdefault((round(x, 3), round(y, 3)), []).append(f"{name} z={z:.2f}")
    for (x, y), names in stacked.items():
        uv = canvas.to_px(np.array([x, y]), False)[0]
        at = (int(uv[0]), int(uv[1]))
        cv2.drawMarker(img, at, reference_colour, cv2.MARKER_TILTED_CROSS, 9, 2, cv2.LINE_AA)
        for k, label in enumerate(names):
            labels.append((label, (at[0] + 6, at[1] + 4 + 12 * k), reference_colour))
    return labels


def _draw_labels(img: np.ndarray, labels: list[Label]) -> np.ndarray:
    """The labels on a translucent backing, the first (the title) larger (cv2 5's text width
    depends on the thickness, so no outlined text)."""
    font, scale = cv2.FONT_HERSHEY_SIMPLEX, 0.35
    backing = img.copy()
    for k, (label, (u, v), _) in enumerate(labels):
        (tw, th), base = cv2.getTextSize(label, font, 0.6 if k == 0 else scale, 1)
        cv2.rectangle(backing, (u - 2, v - th - 2), (u + tw + 2, v + base), (245, 245, 245), -1)
    img = cv2.addWeighted(backing, 0.6, img, 0.4, 0.0)
    for k, (label, org, colour) in enumerate(labels):
        cv2.putText(img, label, org, font, 0.6 if k == 0 else scale, colour, 1, cv2.LINE_AA)
    return img
