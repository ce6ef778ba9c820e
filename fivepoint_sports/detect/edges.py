"""Court lines seen as the edges of painted areas: where a court's lines are too thin or too
faint to show as ridges (a 5 cm line in a 640 x 360 frame, a white line on light wood), the
painted areas they bound still differ in colour (a key or a three-point area painted another
tone, the coloured band out of bounds), and the line runs along that colour edge.

:func:`edge_evidence` gives a frame's colour step edges on its playing surface as
:class:`.LineEvidence` of polarity :data:`.EDGE_LINES`, for the same line detector, matching
and search as the ridges: the edge strength in place of the ridge strength, the normal across
the edge. It is the last look of a cold fit (:mod:`fivepoint_sports.frames.cold`): edges are
also where shadows, logos and players end, which the ridges' tests keep out.

Reference: Di Zenzo, "A note on the gradient of a multi-image", CVGIP 1986 (the colour
gradient's strength and direction from the structure tensor of the channels).
"""

from __future__ import annotations

import cv2
import numpy as np

from ..courts.model import Court
from .pixels import EDGE_LINES, mask_nonzero
from .ridge import LineEvidence, clear_border, robust_threshold
from .surface import surface_mask

#: Gaussian scale (px) of the colour gradient: a compressed, upscaled broadcast frame's edges
#: are 2-3 px wide
EDGE_SCALE = 1.5
#: an edge pixel's strength must exceed this many robust deviations of the playing surface's
EDGE_K = 6.0
#: and this absolute floor (Lab units, 0-255 scale, per pixel)
EDGE_MIN = 2.0


def colour_gradient(image: np.ndarray, scale: float = EDGE_SCALE
                    ) -> tuple[np.ndarray, np.ndarray]:
    """Di Zenzo's colour gradient of a BGR (or grey) frame in Lab at ``scale``: its strength
    (H, W) float32, the square root of the structure tensor's larger eigenvalue, and the unit
    normal across the edge (H, W, 2), its eigenvector (sign arbitrary)."""
    planes = image.astype(np.float32) if image.ndim == 2 else \
        cv2.cvtColor(image, cv2.COLOR_BGR2LAB).astype(np.float32)
    blurred = cv2.GaussianBlur(planes, (0, 0), scale)
    channels = [blurred] if image.ndim == 2 else cv2.split(blurred)
    gxx = np.zeros(image.shape[:2], np.float32)
    gyy = np.zeros_like(gxx)
    gxy = np.zeros_like(gxx)
    for c in channels:
        gx = cv2.Sobel(c, cv2.CV_32F, 1, 0, ksize=3, scale=0.125)
        gy = cv2.Sobel(c, cv2.CV_32F, 0, 1, ksize=3, scale=0.125)
        gxx += gx * gx
        gyy += gy * gy
        gxy += gx * gy
    half_diff = 0.5 * (gxx - gyy)
    root = cv2.magnitude(half_diff, gxy)
    strength = np.sqrt(np.maximum(0.5 * (gxx + gyy) + root, 0.0))
    # the larger eigenvalue's eigenvector: the direction of the steepest change
    angle = 0.5 * np.arctan2(2.0 * gxy, gxx - gyy)
    normal = np.stack([np.cos(angle), np.sin(angle)], axis=-1).astype(np.float32)
    return strength.astype(np.float32), normal


def edge_evidence(image: np.ndarray, court: Court | None = None, surface_rank: int = 0
                  ) -> LineEvidence:
    """A frame's colour step edges on its playing surface (:func:`.surface_mask` of
    ``surface_rank``) as line evidence: the edge strength (:func:`colour_gradient`), the edge
    pixels thinned across the edge, their distance transform and normals, polarity
    :data:`.EDGE_LINES`. The threshold is robust, as the ridges' is: the surface's own texture
    (wood grain, compression) sets it."""
    strength, normal = colour_gradient(image)
    field_mask = surface_mask(image, court, surface_rank)
    threshold = robust_threshold(strength, field_mask, EDGE_K, EDGE_MIN)
    ys, xs = mask_nonzero((strength > threshold) & field_mask)
    pixels = _thinned(strength, normal, ys, xs)
    clear_border(pixels)
    kept = np.zeros_like(normal)
    kept[pixels] = normal[pixels]
    distance = cv2.distanceTransform((~pixels).astype(np.uint8), cv2.DIST_L2, 3)
    return LineEvidence(strength, pixels, field_mask, distance, kept, None, EDGE_LINES)


def _thinned(strength: np.ndarray, normal: np.ndarray, ys: np.ndarray, xs: np.ndarray
             ) -> np.ndarray:
    """The pixels (ys, xs) whose strength is a maximum across the edge (sub-pixel steps along
    the normal, bilinear), as a mask."""
    h, w = strength.shape
    n = normal[ys, xs]
    s = strength[ys, xs]
    keep = np.ones(len(ys), bool)
    for sign in (1.0, -1.0):
        keep &= s >= _bilinear(strength, xs + sign * n[:, 0], ys + sign * n[:, 1])
    mask = np.zeros((h, w), bool)
    mask[ys[keep], xs[keep]] = True
    return mask


def _bilinear(image: np.ndarray, u: np.ndarray, v: np.ndarray) -> np.ndarray:
    """``image`` sampled at the points (u, v), bilinearly, clamped to the frame."""
    h, w = image.shape
    u = np.clip(u, 0.0, w - 1.001)
    v = np.clip(v, 0.0, h - 1.001)
    u0, v0 = u.astype(np.intp), v.astype(np.intp)
    fu, fv = u - u0, v - v0
    top = image[v0, u0] * (1 - fu) + image[v0, u0 + 1] * fu
    bottom = image[v0 + 1, u0] * (1 - fu) + image[v0 + 1, u0 + 1] * fu
    return top * (1 - fv) + bottom * fv
