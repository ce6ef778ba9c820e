"""A labelled bird's-eye diagram of a court model (``fivepoint courts NAME --image``)."""

from __future__ import annotations

from pathlib import Path

import cv2
import numpy as np

from ..courts.model import RGB, Court, paint_outlines


def bgr(rgb: RGB) -> tuple[int, int, int]:
    return (int(rgb[2]), int(rgb[1]), int(rgb[0]))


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
    half_x, half_y = court.half_length + margin_m, court.half_width + margin_m
    w, h = round(2 * half_x * px), round(2 * half_y * px)
    shift = 4  # fractional bits for sub-pixel drawing

    def to_px(xy: np.ndarray, fixed: bool = True) -> np.ndarray:
        xy = np.atleast_2d(np.asarray(xy, dtype=float))[:, :2]
        uv = np.stack([(xy[:, 0] + half_x) * px, (half_y - xy[:, 1]) * px], axis=1)
        return np.round(uv * (1 << shift)).astype(np.int32) if fixed else uv

    surf = court.surfaces[surface] if surface is not None else court.surface
    img = np.empty((h, w, 3), np.uint8)
    img[:] = bgr(surf.surround)
    area = np.array([[-1, -1], [1, -1], [1, 1], [-1, 1]]) * [court.half_length, court.half_width]
    cv2.fillPoly(img, [to_px(area)], bgr(surf.playing), cv2.LINE_AA, shift)
    for line in court.lines:
        colour = bgr(line.colour or court.line_colour)
        cv2.fillPoly(img, [to_px(p) for p in paint_outlines(line)], colour, cv2.LINE_AA, shift)
        cv2.polylines(img, [to_px(line.sample(0.1))], False, colour, 1, cv2.LINE_AA, shift)
    for obj in court.objects:
        colour = bgr(obj.colour)
        for quad in obj.quads:
            cv2.polylines(img, [to_px(quad)], True, colour, 1, cv2.LINE_AA, shift)
        for base, top, radius in obj.cylinders:  # seen from above: the axis, at true thickness
            (u0, v0), (u1, v1) = to_px(np.stack([base, top]))
            thickness = max(1, round(2 * radius * px))
            cv2.line(img, (u0, v0), (u1, v1), colour, thickness, cv2.LINE_AA, shift)
        for centre, radius in obj.rings:
            c = to_px(centre)[0]
            cv2.circle(
                img,
                (int(c[0]), int(c[1])),
                round(radius * px * (1 << shift)),
                colour,
                2,
                cv2.LINE_AA,
                shift,
            )
    # markers, then labels on a translucent backing (cv2 5's text width depends on thickness,
    # so no outlined text)
    labels_at: list[tuple[str, tuple[int, int], tuple[int, int, int]]] = []
    ground_colour, reference_colour = (30, 30, 200), (170, 50, 10)
    for name, p in court.ground_keypoints.items():
        uv = to_px(np.array(p), False)[0]
        cv2.circle(img, (int(uv[0]), int(uv[1])), 3, ground_colour, -1, cv2.LINE_AA)
        labels_at.append((name, (int(uv[0]) + 5, int(uv[1]) - 5), ground_colour))
    stacked: dict[tuple[float, float], list[str]] = {}
    for name, (x, y, z) in court.reference_points.items():
        stacked.setdefault((round(x, 3), round(y, 3)), []).append(f"{name} z={z:.2f}")
    for (x, y), names in stacked.items():
        uv = to_px(np.array([x, y]), False)[0]
        at = (int(uv[0]), int(uv[1]))
        cv2.drawMarker(img, at, reference_colour, cv2.MARKER_TILTED_CROSS, 9, 2, cv2.LINE_AA)
        for k, label in enumerate(names):
            labels_at.append((label, (at[0] + 6, at[1] + 4 + 12 * k), reference_colour))
    title = f"{court.name}: {court.length:.4g} x {court.width:.4g} m"
    labels_at = [(title, (8, 20), (20, 20, 20))] + (labels_at if labels else [])
    font, scale = cv2.FONT_HERSHEY_SIMPLEX, 0.35
    backing = img.copy()
    for k, (label, (u, v), _) in enumerate(labels_at):
        (tw, th), base = cv2.getTextSize(label, font, 0.6 if k == 0 else scale, 1)
        cv2.rectangle(backing, (u - 2, v - th - 2), (u + tw + 2, v + base), (245, 245, 245), -1)
    img = cv2.addWeighted(backing, 0.6, img, 0.4, 0.0)
    for k, (label, org, colour) in enumerate(labels_at):
        cv2.putText(img, label, org, font, 0.6 if k == 0 else scale, colour, 1, cv2.LINE_AA)
    if path is not None and not cv2.imwrite(str(path), img):
        raise OSError(f"could not write {path}")
    return img
