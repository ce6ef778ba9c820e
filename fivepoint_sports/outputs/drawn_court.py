"""The court as a camera sees it: its lines and reference objects as polylines in court
metres, projected through the camera (its lens included) and cut at the frame's border; drawn
into a picture for the debug sheets and the overlay video, logged as strips by the recording.
"""

from __future__ import annotations

import math

import cv2
import numpy as np

from ..camera import Camera
from ..courts.model import Court


def densified(polyline: np.ndarray, step_m: float) -> np.ndarray:
    """``polyline`` (K, 3) with points every ``step_m`` or less along each segment (a straight
    segment bends through a lens: its ends alone would draw it straight)."""
    pieces = [polyline[:1]]
    for a, b in zip(polyline[:-1], polyline[1:]):
        n = max(1, int(math.ceil(float(np.linalg.norm(b - a)) / step_m)))
        pieces.append(a + (b - a) * (np.arange(1, n + 1) / n)[:, None])
    return np.vstack(pieces)


def object_polylines(court: Court, step_m: float = 0.25) -> list[np.ndarray]:
    """The court's reference objects as (K, 3) polylines, a point every ``step_m`` or less: post
    axes (cylinders base to top), quad outlines (nets, backboards; closed) and rings (rims)."""
    out: list[np.ndarray] = []
    for obj in court.objects:
        for base, top, _radius in obj.cylinders:
            out.append(np.array([base, top], dtype=float))
        for quad in obj.quads:
            q = np.asarray(quad, dtype=float).reshape(-1, 3)
            out.append(np.vstack([q, q[:1]]))
        for centre, radius in obj.rings:
            a = np.linspace(0.0, 2 * math.pi, 49)
            c = np.asarray(centre, dtype=float)
            out.append(np.column_stack([c[0] + radius * np.cos(a), c[1] + radius * np.sin(a),
                                        np.full_like(a, c[2])]))
    return [densified(p, step_m) for p in out]


def clipped_to_image(uv: np.ndarray, image_size: tuple[int, int]) -> list[np.ndarray]:
    """The pieces of polyline ``uv`` (K, 2) px inside the image, each segment cut at its border
    (Liang-Barsky, all segments at once); points that are not finite (behind the camera,
    beyond the lens' fold) break it."""
    w, h = image_size
    p, d = uv[:-1], uv[1:] - uv[:-1]
    finite = np.isfinite(uv[:-1]).all(axis=1) & np.isfinite(uv[1:]).all(axis=1)
    P = np.stack([-d[:, 0], d[:, 0], -d[:, 1], d[:, 1]], axis=1)
    Q = np.stack([p[:, 0], w - p[:, 0], p[:, 1], h - p[:, 1]], axis=1)
    with np.errstate(divide="ignore", invalid="ignore"):
        t = Q / P
    t0 = np.max(np.where(P < 0, t, 0.0), axis=1, initial=0.0)
    t1 = np.min(np.where(P > 0, t, 1.0), axis=1, initial=1.0)
    visible = finite & ~((P == 0) & (Q < 0)).any(axis=1) & (t0 <= t1)
    # a segment goes on with the piece before when both are in view and meet uncut
    goes_on = np.zeros(len(p), bool)
    goes_on[1:] = visible[1:] & visible[:-1] & (t0[1:] == 0) & (t1[:-1] == 1)
    pieces = []
    run = np.cumsum(visible & ~goes_on)
    for seg in np.split(np.flatnonzero(visible), np.flatnonzero(np.diff(run[visible])) + 1):
        if len(seg):
            ends = p[seg] + t1[seg, None] * d[seg]
            pieces.append(np.vstack([p[seg[0]] + t0[seg[0]] * d[seg[0]], ends]))
    return [q for q in pieces if np.ptp(q, axis=0).max() > 0]


def project_polylines(camera: Camera, polylines: list[np.ndarray],
                      image_size: tuple[int, int]) -> list[np.ndarray]:
    """Polylines (K, 3) projected to pixels and clipped to the image
    (:func:`clipped_to_image`): what the frame shows of them."""
    out: list[np.ndarray] = []
    for poly in polylines:
        out.extend(clipped_to_image(camera.project(poly), image_size))
    return out


def court_polylines(court: Court, step: float = 0.25) -> list[np.ndarray]:
    """The court's lines and reference objects as (K, 3) polylines, a point every ``step`` m or
    less (what :func:`draw_court` draws; compute once, draw every frame)."""
    return court.polylines(step) + object_polylines(court, step)


def draw_court(image: np.ndarray, camera: Camera, court: Court, colour: tuple = (0, 255, 0),
               thickness: int = 1, step: float = 0.25,
               polylines: list[np.ndarray] | None = None) -> np.ndarray:
    """The court's lines and reference objects drawn back with ``camera`` into ``image`` (in
    place; returned), anti-aliased at sub-pixel positions; ``polylines`` those of
    :func:`court_polylines`, where the caller keeps them."""
    h, w = image.shape[:2]
    polylines = court_polylines(court, step) if polylines is None else polylines
    pieces = [np.round(p * 16).astype(np.int32) for p in
              project_polylines(camera, polylines, (w, h))]
    if pieces:
        cv2.polylines(image, pieces, False, colour, thickness, cv2.LINE_AA, shift=4)
    return image
