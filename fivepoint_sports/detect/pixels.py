"""Pixel-level helpers every detector shares: grey levels, their smoothing, the set pixels of
a mask.
"""

from __future__ import annotations

import cv2
import numpy as np


def mask_nonzero(mask: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``np.nonzero`` of a 2-D bool or uint8 mask, (rows, cols) in the same row-major order, by
    ``cv2.findNonZero``: on a frame's sparse line pixels (1.5 %) 0.3 ms against 2.5 ms, several
    times a frame. On a dense mask (the surface, 68 %) it is the slower: use np.nonzero."""
    if mask.ndim != 2 or mask.dtype not in (np.bool_, np.uint8):
        return np.nonzero(mask)  # type: ignore[return-value]
    points = cv2.findNonZero(np.ascontiguousarray(mask).view(np.uint8))
    if points is None:
        empty = np.zeros(0, np.intp)
        return empty, empty.copy()
    cols, rows = points.reshape(-1, 2).astype(np.intp).T.copy()
    return rows, cols


def to_gray(image: np.ndarray) -> np.ndarray:
    """float32 luminance of a BGR or grey image."""
    if image.ndim == 2:
        return image.astype(np.float32)
    return cv2.cvtColor(image, cv2.COLOR_BGR2GRAY).astype(np.float32)


#: ``polarity`` of painted lines: brighter than the surface (white on wood, grass or clay),
#: darker (dark lines on a light floor), or either (a floor of light and dark woods, each with
#: lines of the other's tone); or lines seen as the colour edges of the painted areas they
#: bound (:mod:`.edges`)
BRIGHT_LINES, DARK_LINES, EITHER_LINES, EDGE_LINES = 1, -1, 0, 2


def oriented_gray(image: np.ndarray, polarity: int = BRIGHT_LINES) -> np.ndarray:
    """:func:`to_gray`, turned over for :data:`DARK_LINES` (:func:`oriented`)."""
    return oriented(to_gray(image), polarity)


def oriented(gray: np.ndarray, polarity: int) -> np.ndarray:
    """float32 grey levels as they are for :data:`BRIGHT_LINES` (and :data:`EITHER_LINES`,
    :data:`EDGE_LINES`),
    turned over (``255 - gray``, a new array) for :data:`DARK_LINES`: the line detectors look
    for bright ridges, so dark lines are found as the bright ridges of the turned frame."""
    if polarity == DARK_LINES:
        return np.float32(255.0) - gray
    if polarity not in (BRIGHT_LINES, EITHER_LINES, EDGE_LINES):
        raise ValueError(f"`polarity` must be {BRIGHT_LINES}, {DARK_LINES}, {EITHER_LINES} or "
                         f"{EDGE_LINES}, got {polarity!r}")
    return gray


def smooth_luminance(image: np.ndarray, gray: np.ndarray | None = None) -> np.ndarray:
    """The frame's float32 luminance (``gray``, when already computed) smoothed at sigma 1 px:
    what :func:`.painted_lines` and the matching's two-sided test compare a line with."""
    return cv2.GaussianBlur(to_gray(image) if gray is None else gray, (0, 0), 1.0)
