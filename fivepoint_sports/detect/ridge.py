"""Court-line pixels: a painted line is a thin bright ridge between darker surface on both
sides, so its Hessian has one strongly negative eigenvalue (across the line) and one near zero
(along it). The ridge measure is computed at the scales the court model's line widths take in
broadcast images, restricted to the playing surface (:mod:`.surface`) and thinned by non-maximum
suppression across the ridge: :class:`LineEvidence`.

Dark lines on a light floor (some indoor courts) are the bright ridges of the frame turned over
(``polarity``, :func:`line_polarities`: the court model's line colour against its surfaces'
says which to look for first; the other, and either, come next).

Reference: Steger, "An unbiased detector of curvilinear structures", PAMI 1998.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import cv2
import numpy as np

from ..courts.model import Court
from .pixels import (
    BRIGHT_LINES,
    DARK_LINES,
    EITHER_LINES,
    mask_nonzero,
    oriented_gray,
    smooth_luminance,
)
from .surface import is_grey, surface_mask

#: Gaussian scales (px) of the ridge detector: lines from ~2 to ~10 px wide
RIDGE_SCALES = (1.2, 2.4)
#: a line pixel's ridge strength must exceed this many robust deviations of the field's
RIDGE_K = 6.0
#: and this absolute floor (grey levels, scale-normalised)
RIDGE_MIN = 3.0
#: weight of the slope across a ridge against its curvature. 0.5 halves a step edge's response
#: against a dimmer line's, but on WorldCup 2014 and VNL frames it loses more real lines (thin far
#: ones, lines along mowing stripes or court boundaries) than false ones: off by default
SLOPE_WEIGHT = 0.0
#: Farin's two-sided test (a line pixel brighter than the surface on both sides by this many
#: grey levels) removes what edges leave, but real court lines often border a darker zone on one
#: side only: measured on WorldCup 2014 (35 frames) and VNL (60), completeness fell from 32/35
#: and 60/60 to 28/35 and 54/60, so it is off by default (None)
SIDE_CONTRAST: float | None = None
#: looking for lines of either polarity, a ridge pixel within this many pixels of an opposite
#: ridge this many times stronger is a flank of a line of the other polarity (a dark line's
#: light flanks, two light lines 2-4 px either side of it), not a line. Not for one polarity:
#: a white line beside a dark painted key has a stronger dark ridge at the key's edge (on the
#: Israeli basketball frames the rule lost 7 right fits there at 1.5, 3 at 3.0)
FLANK_PX = 4
FLANK_RATIO = 1.5
#: ridges this close to the image border are the border's, not the court's
BORDER_PX = 6


@dataclass
class LineEvidence:
    """What the image says about painted lines.

    ``ridge``: (H, W) float32 ridge strength; ``pixels``: (H, W) bool thinned line pixels;
    ``field``: (H, W) bool playing-surface mask; ``distance``: (H, W) float32 distance (px) to the
    nearest line pixel; ``normal``: (H, W, 2) float32 unit normal across the ridge at the
    candidate line pixels, zero elsewhere (:func:`ridge_strength` gives it everywhere);
    ``gray``: (H, W) float32 smoothed grey levels of a colour frame, for the two-sided test of
    the matching (``register.matching.match_samples``), None for a grey frame and for lines of
    either polarity; both turned over for dark lines (``polarity``, :data:`.DARK_LINES`).
    """

    ridge: np.ndarray
    pixels: np.ndarray
    field: np.ndarray
    distance: np.ndarray
    normal: np.ndarray
    gray: np.ndarray | None = None
    polarity: int = BRIGHT_LINES

    @property
    def shape(self) -> tuple[int, int]:
        return self.ridge.shape  # type: ignore[return-value]


@dataclass
class Ridge:
    """A frame's ridges at :data:`RIDGE_SCALES` (of its grey levels oriented to a polarity,
    :func:`.oriented_gray`): the strength of its bright and of its dark ridges (H, W) float32,
    the index of the scale that gave each (uint8), and the Hessian (gxx, gyy, gxy) at every
    scale, for normals where they are needed."""

    bright: np.ndarray
    dark: np.ndarray
    which: np.ndarray
    which_dark: np.ndarray
    hessians: list[tuple[np.ndarray, ...]]


def ridge_strength(gray: np.ndarray, scales: tuple[float, ...] = RIDGE_SCALES,
                   with_scale: bool = False, slope_weight: float | None = None,
                   ) -> tuple[np.ndarray, ...]:
    """Scale-normalised bright-ridge strength and the unit normal across the ridge (and, with
    ``with_scale``, the scale that gave it).

    At each scale s the Hessian's eigenvalues l1 <= l2 give ``s^2 (-l1 - |l2|)``: strong for a
    bright line of width ~2s, small for blobs and flat texture. Beside a step edge the image
    is curved too, but it also slopes across: ``slope_weight s |g . n|`` (default
    :data:`SLOPE_WEIGHT`) is subtracted, which favours the symmetric profile of a line, flat at
    its centre (Steger 1998).
    """
    ridge = _ridge(gray, scales, slope_weight)
    best, which, hessians = ridge.bright, ridge.which, ridge.hessians
    picked = [np.choose(which, [h[i] for h in hessians]) for i in range(3)]
    normal = np.stack(_minor_axis(*picked), axis=-1)
    if not with_scale:
        return best, normal
    return best, normal, np.asarray(scales, np.float32)[which]


def _ridge(gray: np.ndarray, scales: tuple[float, ...], slope_weight: float | None) -> Ridge:
    """The bright-ridge strength (see :func:`ridge_strength`) and the dark one (the same
    measure of ``-gray``, from the same Hessians, without the slope term), each with the index
    of the scale that gave it, and the Hessians."""
    slope_weight = SLOPE_WEIGHT if slope_weight is None else slope_weight
    best = np.zeros(gray.shape, np.float32)
    opposite = np.zeros(gray.shape, np.float32)
    which = np.zeros(gray.shape, np.uint8)
    which_dark = np.zeros(gray.shape, np.uint8)
    hessians = []
    for i, s in enumerate(scales):
        g = cv2.GaussianBlur(gray, (0, 0), s)
        gxx = cv2.Sobel(g, cv2.CV_32F, 2, 0, ksize=3, scale=0.25)
        gyy = cv2.Sobel(g, cv2.CV_32F, 0, 2, ksize=3, scale=0.25)
        gxy = cv2.Sobel(g, cv2.CV_32F, 1, 1, ksize=3, scale=0.25)
        hessians.append((gxx, gyy, gxy))
        # l1,2 = t/2 -+ root: -l1 - |l2| is -t where l2 >= 0 and 2 root where l2 < 0
        # (in place: each full-frame temporary costs as much as the arithmetic)
        half_diff = np.subtract(gxx, gyy)
        half_diff *= 0.5
        root = cv2.magnitude(half_diff, gxy)
        root *= 2.0
        trace = np.add(gxx, gyy)
        dark = np.minimum(trace, root)  # the same measure of the turned image
        dark *= np.float32(s * s)
        which_dark[dark > opposite] = i
        np.maximum(opposite, dark, out=opposite)
        strength = np.negative(trace)
        np.minimum(strength, root, out=strength)
        np.maximum(strength, 0.0, out=strength)
        strength *= np.float32(s * s)
        if slope_weight:
            ex, ey = _minor_axis(gxx, gyy, gxy)
            gx = cv2.Sobel(g, cv2.CV_32F, 1, 0, ksize=3, scale=0.125)
            gy = cv2.Sobel(g, cv2.CV_32F, 0, 1, ksize=3, scale=0.125)
            strength = np.maximum(0.0, strength - slope_weight * s * np.abs(gx * ex + gy * ey))
        if i == 0:
            best = strength
            continue
        which[strength > best] = i
        np.maximum(best, strength, out=best)
    return Ridge(best, opposite, which, which_dark, hessians)


def frame_ridge(image: np.ndarray, polarity: int = BRIGHT_LINES) -> Ridge:
    """The ridges of a frame at :data:`RIDGE_SCALES` as :func:`line_evidence` uses them, for
    lines of that ``polarity``: the same whatever surface the line pixels are taken on."""
    return _ridge(oriented_gray(image, polarity), RIDGE_SCALES, None)


def _luminance(rgb: tuple[float, float, float]) -> float:
    """Rec. 601 luminance of an RGB colour (what ``cv2.COLOR_BGR2GRAY`` gives)."""
    return 0.299 * rgb[0] + 0.587 * rgb[1] + 0.114 * rgb[2]


def line_polarities(court: Court | None) -> tuple[int, int, int]:
    """The line polarities to look for, in order: first the one the court model says (its
    ``line_colour`` lighter or darker than its surfaces' playing colours, on average), then the
    other (a floor painted otherwise than the model's: the thin dark lines of some EuroLeague
    floors, where the rules' white lines show as two bright flanks a line's width apart), then
    either (light and dark woods with lines of the other's tone)."""
    if court is None or not court.surfaces:
        return BRIGHT_LINES, DARK_LINES, EITHER_LINES
    surface = np.mean([_luminance(s.playing) for s in court.surfaces.values()])
    if _luminance(court.line_colour) >= surface:
        return BRIGHT_LINES, DARK_LINES, EITHER_LINES
    return DARK_LINES, BRIGHT_LINES, EITHER_LINES


def _normals_at(which: np.ndarray, hessians: list[tuple[np.ndarray, ...]], ys: np.ndarray,
                xs: np.ndarray, shape: tuple[int, int], dark: np.ndarray | None = None
                ) -> np.ndarray:
    """(H, W, 2) ridge normals at the pixels (ys, xs), zero elsewhere; across a dark ridge
    (the minor axis of the turned Hessian) where the mask ``dark`` says."""
    k = which[ys, xs]
    picked = [np.choose(k, [h[i][ys, xs] for h in hessians]) for i in range(3)]
    if dark is not None:
        sign = np.where(dark[ys, xs], -1.0, 1.0).astype(np.float32)
        picked = [p * sign for p in picked]
    normal = np.zeros(shape + (2,), np.float32)
    normal[ys, xs] = np.stack(_minor_axis(*picked), axis=-1)
    return normal


def _minor_axis(gxx: np.ndarray, gyy: np.ndarray, gxy: np.ndarray
                ) -> tuple[np.ndarray, np.ndarray]:
    """Unit eigenvector of the Hessian's smaller eigenvalue (across a bright ridge); zero where
    the Hessian is."""
    diff = 0.5 * (gxx - gyy)
    root = cv2.magnitude(diff, gxy)
    ex, ey = gxy, -diff - root  # (gxy, l1 - gxx)
    alt = np.abs(ex) + np.abs(ey) < 1e-6
    ex = np.where(alt, diff - root, ex)  # (l1 - gyy, gxy)
    ey = np.where(alt, gxy, ey)
    norm = cv2.magnitude(ex, ey) + np.float32(1e-12)
    return ex / norm, ey / norm


def darker_on_both_sides(gray: np.ndarray, ys: np.ndarray, xs: np.ndarray, normal: np.ndarray,
                         scale: np.ndarray, contrast: float) -> np.ndarray:
    """The line-pixel test of Farin et al. (2004): the pixel is brighter than the surface a
    line's half width plus a margin away on *both* sides, by ``contrast`` grey levels (a step
    edge is darker on one side only)."""
    h, w = gray.shape
    n = normal[ys, xs]
    reach = (2.5 * scale[ys, xs] + 1.5)[:, None]
    centre = gray[ys, xs]
    ok = np.ones(len(ys), bool)
    for sign in (1.0, -1.0):
        p = np.column_stack([xs, ys]) + sign * reach * n
        u = np.clip(np.rint(p[:, 0]), 0, w - 1).astype(np.int32)
        v = np.clip(np.rint(p[:, 1]), 0, h - 1).astype(np.int32)
        ok &= centre - gray[v, u] >= contrast
    return ok


def _non_max_suppression(strength: np.ndarray, normal: np.ndarray, ys: np.ndarray,
                         xs: np.ndarray) -> np.ndarray:
    """The candidate pixels (ys, xs) whose strength is a maximum across the ridge (the normal
    quantised to 4 ways), as a mask."""
    h, w = strength.shape
    n = normal[ys, xs]
    angle = np.mod(np.arctan2(n[:, 1], n[:, 0]), np.pi)
    sector = np.round(angle / (np.pi / 4)).astype(np.int64) % 4
    steps = np.array([(0, 1), (1, 1), (1, 0), (1, -1)])  # (dy, dx) across the ridge
    dy, dx = steps[sector, 0], steps[sector, 1]
    s = strength[ys, xs]
    ahead = strength[np.clip(ys + dy, 0, h - 1), np.clip(xs + dx, 0, w - 1)]
    behind = strength[np.clip(ys - dy, 0, h - 1), np.clip(xs - dx, 0, w - 1)]
    keep = np.zeros((h, w), bool)
    keep[ys, xs] = (s >= ahead) & (s >= behind)
    return keep


def robust_threshold(strength: np.ndarray, field_mask: np.ndarray, k: float, floor: float
                     ) -> float:
    """The strength a line pixel must exceed: ``k`` robust deviations (the MAD's) above the
    median over the playing surface ``field_mask``, and at least ``floor``; infinite on an
    empty surface. The surface's own texture sets it."""
    inside = strength[field_mask][::7]  # a robust spread needs no more than a sample
    if not inside.size:
        return math.inf
    med = float(np.median(inside))
    mad = float(np.median(np.abs(inside - med))) + 1e-6
    return max(floor, med + k * 1.4826 * mad)


def clear_border(pixels: np.ndarray) -> None:
    """No line pixel within :data:`BORDER_PX` of the frame's edge (in place): the frame's own
    border (and black bars) ring the blur."""
    b = BORDER_PX
    pixels[:b] = pixels[-b:] = False
    pixels[:, :b] = pixels[:, -b:] = False


def line_evidence(image: np.ndarray, court: Court | None = None,
                  side_contrast: float | None = None, surface_rank: int = 0,
                  ridge: Ridge | None = None, polarity: int = BRIGHT_LINES) -> LineEvidence:
    """Line pixels of a frame: ridge strength, thinned line pixels within the playing surface
    (:func:`.surface_mask` of ``surface_rank``), their distance transform and normals (at
    candidate pixels only), for lines of that ``polarity`` (:data:`.BRIGHT_LINES`,
    :data:`.DARK_LINES` or :data:`.EITHER_LINES`: each pixel's stronger ridge, no two-sided
    tests, and pixels beside a stronger ridge of the other polarity are its flanks,
    :data:`FLANK_RATIO`, not lines). ``side_contrast`` (default :data:`SIDE_CONTRAST`) turns on
    the two-sided test of :func:`darker_on_both_sides`; ``ridge``: the frame's :func:`frame_ridge`
    of that polarity when already computed (for another surface)."""
    side_contrast = SIDE_CONTRAST if side_contrast is None else side_contrast
    gray = oriented_gray(image, polarity)
    field_mask = surface_mask(image, court, surface_rank)
    ridge = ridge or frame_ridge(image, polarity)
    strength, which, dark = ridge.bright, ridge.which, None
    if polarity == EITHER_LINES:  # each pixel's line is of the polarity whose ridge is stronger
        dark = ridge.dark > ridge.bright
        strength = np.maximum(ridge.bright, ridge.dark)
        which = np.where(dark, ridge.which_dark, ridge.which)
    threshold = robust_threshold(strength, field_mask, RIDGE_K, RIDGE_MIN)
    candidates = (strength > threshold) & field_mask
    if dark is not None:
        # with both polarities, a dark line's two light flanks are bright ridges beside its
        # own, stronger dark one (and a light line's dark flanks dark ridges): not lines
        near = cv2.getStructuringElement(cv2.MORPH_RECT, (2 * FLANK_PX + 1,) * 2)
        beside = np.where(dark, cv2.dilate(ridge.bright, near), cv2.dilate(ridge.dark, near))
        candidates &= strength * FLANK_RATIO >= beside
    # normals only where a line pixel may be: computing them everywhere costs more than the ridge
    ys, xs = mask_nonzero(candidates)
    normal = _normals_at(which, ridge.hessians, ys, xs, gray.shape, dark)
    pixels = _non_max_suppression(strength, normal, ys, xs)
    # a grey frame's lines can be as faint as its shade's edges (VNL): no two-sided test there,
    # nor where lines may be of either polarity
    colour = not (image.ndim == 2 or is_grey(image)) and polarity != EITHER_LINES
    smooth = smooth_luminance(image, gray) if colour or side_contrast is not None else None
    if side_contrast is not None:
        ys, xs = mask_nonzero(pixels)
        scale = np.asarray(RIDGE_SCALES, np.float32)[which]
        pixels[ys, xs] = darker_on_both_sides(smooth, ys, xs, normal, scale, side_contrast)
    clear_border(pixels)
    distance = cv2.distanceTransform((~pixels).astype(np.uint8), cv2.DIST_L2, 3)
    return LineEvidence(strength, pixels, field_mask, distance, normal,
                        smooth if colour else None, polarity)
