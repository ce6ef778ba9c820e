"""Court-line pixels and straight lines in a broadcast frame.

A painted line is a thin bright ridge between darker surface on both sides: its Hessian has one
strongly negative eigenvalue (across the line) and one near zero (along it). The ridge measure is
computed at the scales the court model's line widths take in broadcast images, restricted to the
playing surface (found from its colour), thinned by non-maximum suppression across the ridge,
and cut into straight lines by a Hough transform whose segments are merged and refitted to the
pixels. Lines are then grouped by vanishing point into the court's two directions.

References: Steger, "An unbiased detector of curvilinear structures", PAMI 1998 (Hessian ridges);
Farin et al., "Robust camera calibration for sport videos using court models", SPIE 2004 (line
pixels between darker surface, grouping by direction).
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Sequence
from dataclasses import dataclass, field, replace

import cv2
import numpy as np

from .courts import Court

#: how far (Lab a-b units) a pixel's chroma may lie from the surface's to belong to it (16
#: takes in a rendered court's shadowed half but costs 3 of 35 WorldCup frames)
SURFACE_CHROMA = 12.0
#: the surface mask is grown by this fraction of the frame's diagonal (boundary lines inside)
SURFACE_MARGIN = 0.015
#: the surface's colour is taken from pixels whose 5 x 5 grey-level standard deviation (at a
#: quarter of the frame's size) is below this: a floor or a pitch is smooth there, a crowd is
#: not (VNL completeness 94 -> 99 %, point error p90 266 -> 4 px; WC14 58 -> 59 of 70)
SMOOTH_STD = 6.0
#: smooth pixels of the surface's hue (within this angle of it, turned as
#: :data:`SHADE_HUE_SHIFT_DEG` says) with 0.4-2.5 times its chroma along that hue belong to it
#: too: the surface in shade or in sun (when the rule came, at 8 deg and without the turn: a
#: rendered tennis court half in shade, seeds 2-5, 5 -> 40 of 40 main-camera frames right; WC14
#: 64 -> 66 of 70 calibrated; 0.6-1.7 kept WC14 but only 12 of the 40 tennis frames); only for
#: a surface of at least this chroma (a grey one has no hue)
SHADE_HUE_DEG = 12.0
SHADE_MIN_RATIO = 0.4
SHADE_MIN_CHROMA = 15.0
#: shade is lit by the blue sky, sun by the yellow sun: a surface's hue turns towards blue by
#: this many degrees per unit of -ln(chroma ratio) (WC14 pitch pixels: 13.6, fitted; of the
#: smooth pixels inside the GT pitch, hue 8: 95.9 %, 12: 97.6 %, 12 about the shifted hue:
#: 99.4 % belong; of those 6 m or more outside it 9.1, 10.1, 8.5 %; frame 155's penalty area
#: in shade joins the surface)
SHADE_HUE_SHIFT_DEG = 15.0
#: a further peak of the surface-colour histogram (``surface_mask(rank=...)``) must reach this
#: share of the highest
SURFACE_PEAK_SHARE = 0.1
#: a grey frame's surface luminance is taken above this fraction of the frame's height: from a
#: high camera the crowd below the court is as large as the court and as smooth (it is dark)
GREY_BAND_END = 0.85
#: a court circle seen from a broadcast camera: minor axis at least this fraction of the major
#: (a camera 6 deg above it; the WC14 centre circles are 0.15-0.24)
ELLIPSE_MIN_RATIO = 0.1
#: and its pixels spread over at least this fraction of its circumference (sectors)
ELLIPSE_MIN_COVERAGE = 0.25
#: straight lines at least this long (fraction of the width) are taken out before the arcs are
#: found; a circle's flat top passes for a shorter one
ELLIPSE_ERASE_LENGTH = 0.2
#: a pixel on the ellipse runs along it: ridge normal within this of the conic's normal
ELLIPSE_MAX_NORMAL_DEG = 15.0
#: refits of a candidate, tolerances as multiples of ``tol_px`` (an arc's first fit is rough)
ELLIPSE_REFIT_TOLS = (4.0, 2.0, 1.0, 1.0)
#: candidates refitted, the best by a first count at the widest tolerance
ELLIPSE_REFIT_KEEP = 8
#: random 5-pixel samples per arc for its ellipse by consensus
ELLIPSE_TRIALS = 200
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
    the matching (``registration.match_samples``), None for a grey frame.
    """

    ridge: np.ndarray
    pixels: np.ndarray
    field: np.ndarray
    distance: np.ndarray
    normal: np.ndarray
    gray: np.ndarray | None = None

    @property
    def shape(self) -> tuple[int, int]:
        return self.ridge.shape  # type: ignore[return-value]


@dataclass
class ImageLine:
    """A straight image line ``n . x = c`` (unit normal n) fitted to line pixels, with the extent
    of its support: endpoints (2, 2) and the number of pixels; ``bend``: the image diagonal
    over the radius of curvature of its pixels (see :func:`bending`), about 0 if straight;
    ``sagitta``: how far (px) that curve leaves the chord between the ends, at its middle;
    ``paint``: how like paint it is, its contrast over the difference between the surface on
    its two sides, at most 1 (:func:`painted_lines`; 1 until tested)."""

    normal: np.ndarray
    offset: float
    endpoints: np.ndarray
    support: int
    family: int = -1
    pixels: np.ndarray = field(default_factory=lambda: np.zeros((0, 2)), repr=False)
    bend: float = 0.0
    sagitta: float = math.inf
    paint: float = 1.0

    @property
    def painted_support(self) -> float:
        """The support weighed by ``paint``: what the line votes for a vanishing point with."""
        return self.support * self.paint

    @property
    def homogeneous(self) -> np.ndarray:
        """(a, b, c) with a u + b v + c = 0."""
        return np.array([self.normal[0], self.normal[1], -self.offset])

    @property
    def direction(self) -> np.ndarray:
        return np.array([-self.normal[1], self.normal[0]])

    @property
    def straight(self) -> bool:
        """Not a piece of a circle (:data:`MIN_LINE_RADIUS`, :data:`MIN_SAGITTA_PX`)."""
        return self.bend * MIN_LINE_RADIUS < 1.0 or self.sagitta < MIN_SAGITTA_PX

    @property
    def length(self) -> float:
        return float(np.linalg.norm(self.endpoints[1] - self.endpoints[0]))

    @property
    def midpoint(self) -> np.ndarray:
        return self.endpoints.mean(axis=0)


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


def smooth_luminance(image: np.ndarray, gray: np.ndarray | None = None) -> np.ndarray:
    """The frame's float32 luminance (``gray``, when already computed) smoothed at sigma 1 px:
    what :func:`painted_lines` and the matching's two-sided test compare a line with."""
    return cv2.GaussianBlur(to_gray(image) if gray is None else gray, (0, 0), 1.0)


def surface_mask(image: np.ndarray, court: Court | None = None, rank: int = 0) -> np.ndarray:
    """The playing surface: pixels of the frame's dominant surface colour, closed over lines and
    players, as the convex hull of the large components (a court seen in perspective is
    convex), grown by a margin so that boundary lines stay inside.

    The dominant colour is the peak of the (a, b) chroma histogram of the smooth pixels of the
    lower two thirds of the frame, or of their luminance for a grey frame (without the bottom
    band, see :data:`GREY_BAND_END`); pixels of its hue in shade or sun count too
    (:data:`SHADE_HUE_DEG`, turned towards blue in shade by :data:`SHADE_HUE_SHIFT_DEG`); the
    court's surface colours are not needed. ``rank`` 1, 2,
    ... takes the histogram's next peaks instead (the next most common surfaces, e.g. the court
    when a hall floor in front of the camera outnumbers it). The mask is empty when there is no
    such peak (:data:`SURFACE_PEAK_SHARE`) or no large region of its colour.
    """
    h, w = image.shape[:2]
    full_h, full_w = h, w
    image = cv2.resize(image, (w // 4, h // 4), interpolation=cv2.INTER_AREA)
    h, w = image.shape[:2]
    gray = to_gray(image)
    smooth = _smooth(gray)
    if image.ndim == 2 or _is_grey(image):
        band = slice(h // 3, int(GREY_BAND_END * h))
        lower = _smooth_part(gray[band].ravel(), smooth[band].ravel())
        hist = np.bincount(np.clip(lower, 0, 255).astype(np.int64) // 8, minlength=32)
        peak = _histogram_peak(hist.astype(np.float32)[None, :], rank, 3)
        if peak is None:
            return np.zeros((full_h, full_w), bool)
        close = np.abs(gray - (peak[1] + 0.5) * 8) < 24
    else:
        lab = cv2.cvtColor(image, cv2.COLOR_BGR2LAB)
        ab = lab[..., 1:].astype(np.int64) // 4
        lower = _smooth_part(ab[h // 3:].reshape(-1, 2), smooth[h // 3:].ravel())
        hist = np.bincount(lower[:, 0] * 64 + lower[:, 1], minlength=64 * 64).reshape(64, 64)
        hist = cv2.GaussianBlur(hist.astype(np.float32), (5, 5), 1.0)
        peak = _histogram_peak(hist, rank, 5)
        if peak is None:
            return np.zeros((full_h, full_w), bool)
        ia, ib = peak
        da = lab[..., 1].astype(np.float32) - (ia * 4 + 2)
        db = lab[..., 2].astype(np.float32) - (ib * 4 + 2)
        close = da * da + db * db < SURFACE_CHROMA**2
        # in shade (or sun) a surface's chroma goes with its light, its hue turns a little
        pa, pb = ia * 4 + 2 - 128.0, ib * 4 + 2 - 128.0
        peak_chroma = math.hypot(pa, pb)
        if peak_chroma >= SHADE_MIN_CHROMA:
            a = lab[..., 1].astype(np.float32) - 128.0
            b = lab[..., 2].astype(np.float32) - 128.0
            along = (a * pa + b * pb) / peak_chroma  # chroma along the surface's hue
            # across it, towards the side of blue (-b) from the surface's hue
            to_blue = (b * pa - a * pb) / peak_chroma * (1.0 if pa <= 0 else -1.0)
            ratio = np.maximum(along, 1e-3) / peak_chroma
            turn = np.degrees(np.arctan2(to_blue, along)) + SHADE_HUE_SHIFT_DEG * np.log(ratio)
            close |= ((ratio >= SHADE_MIN_RATIO) & (ratio <= 1.0 / SHADE_MIN_RATIO)
                      & (np.abs(turn) <= SHADE_HUE_DEG) & smooth)
    small = close.astype(np.uint8)
    small = cv2.morphologyEx(small, cv2.MORPH_CLOSE,
                             cv2.getStructuringElement(cv2.MORPH_ELLIPSE, (7, 7)))
    small = cv2.morphologyEx(small, cv2.MORPH_OPEN,
                             cv2.getStructuringElement(cv2.MORPH_ELLIPSE, (5, 5)))
    n, labels, stats, _ = cv2.connectedComponentsWithStats(small)
    # the surface is the largest region of its colour; others count only if comparable in size
    # and in the lower half (stands or boards of the same colour sit above the field)
    areas = stats[1:, cv2.CC_STAT_AREA] if n > 1 else np.zeros(0, int)
    biggest = int(areas.max()) if len(areas) else 0
    lower = stats[1:, cv2.CC_STAT_TOP] + stats[1:, cv2.CC_STAT_HEIGHT] / 2 >= small.shape[0] / 2
    keep = [i + 1 for i, a in enumerate(areas)
            if a >= 0.03 * small.size and (a == biggest or (a >= 0.3 * biggest and lower[i]))]
    h, w = full_h, full_w
    mask = np.zeros((h, w), np.uint8)
    if not keep:
        return mask.astype(bool)
    filled, first, last = _row_ends(np.isin(labels, keep))
    rows = np.flatnonzero(filled)  # the region's hull is that of each row's two ends
    pts = np.column_stack([np.concatenate([first[rows], last[rows]]),
                           np.concatenate([rows, rows])]) * 4 + 2
    hull = cv2.convexHull(pts.astype(np.int32))
    cv2.fillConvexPoly(mask, hull, 1)
    return grown_convex(mask, surface_margin((h, w)))


def surface_margin(shape: tuple[int, ...]) -> int:
    """The margin (px) :func:`surface_mask` grows the surface by in a frame of this shape."""
    return max(3, int(SURFACE_MARGIN * math.hypot(shape[0], shape[1])))


def grown_convex(mask: np.ndarray, margin: int) -> np.ndarray:
    """``cv2.dilate`` of a filled convex polygon inside the frame (uint8 mask, one run of pixels
    per row; ``cv2.fillConvexPoly`` can leave two in a row of a polygon it clips at the frame's
    edge) by the elliptic structuring element of radius ``margin``, as a bool mask, for a fifth
    of the cost (2 ms, not 11, for a 1280 x 720 surface): each row of the result runs from the
    farthest left to the farthest right of the mask's rows around it, each widened by the
    element's half width at that row offset."""
    h, w = mask.shape
    filled, first, last = _row_ends(mask)
    first = np.where(filled, first, w + 2 * margin)
    last = np.where(filled, last, -1 - 2 * margin)
    disc = cv2.getStructuringElement(cv2.MORPH_ELLIPSE, (2 * margin + 1,) * 2)
    half = np.where(disc.any(axis=1), margin - disc.argmax(axis=1), -2 * w)  # per row offset
    offsets = np.arange(-margin, margin + 1)
    rows = np.arange(h)[:, None] + offsets  # the mask rows that reach each result row
    inside = (rows >= 0) & (rows < h)
    rows = np.clip(rows, 0, h - 1)
    lo = np.where(inside, first[rows] - half, w).min(axis=1)
    hi = np.where(inside, last[rows] + half, -1).max(axis=1)
    x = np.arange(w)
    return (x >= lo[:, None]) & (x <= hi[:, None])


def _row_ends(mask: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Per row of a mask (H, W): whether it has a pixel, and the columns of its first and last
    (int64; meaningless in empty rows)."""
    filled = mask.any(axis=1)
    first = mask.argmax(axis=1).astype(np.int64)
    last = mask.shape[1] - 1 - mask[:, ::-1].argmax(axis=1).astype(np.int64)
    return filled, first, last


def _smooth(gray: np.ndarray) -> np.ndarray:
    """Pixels of little local texture (grey-level standard deviation in a 5 x 5 window below
    :data:`SMOOTH_STD`): a playing surface is smooth at this scale, a crowd is not."""
    mean = cv2.blur(gray, (5, 5))
    var = cv2.blur(gray * gray, (5, 5)) - mean * mean
    return var < SMOOTH_STD**2


def _histogram_peak(hist: np.ndarray, rank: int, size: int) -> tuple[int, int] | None:
    """The bin (row, column) of the ``rank``-th highest local maximum of a 2-D histogram (over
    ``size`` x ``size`` bins), or None when it has no such peak of at least
    :data:`SURFACE_PEAK_SHARE` of the highest."""
    if rank == 0:  # the highest bin
        row, col = np.unravel_index(int(np.argmax(hist)), hist.shape)
        return int(row), int(col)
    kernel = np.ones((1 if hist.shape[0] == 1 else size, size), np.uint8)
    peaks = np.argwhere((hist >= cv2.dilate(hist, kernel)) & (hist > 0))
    heights = hist[peaks[:, 0], peaks[:, 1]]
    order = np.argsort(-heights, kind="stable")
    peaks, heights = peaks[order], heights[order]
    if rank >= len(peaks) or heights[rank] < SURFACE_PEAK_SHARE * heights[0]:
        return None
    return int(peaks[rank, 0]), int(peaks[rank, 1])


def _smooth_part(values: np.ndarray, smooth: np.ndarray) -> np.ndarray:
    """The values at smooth pixels, or all of them when hardly any pixel is smooth."""
    return values[smooth] if smooth.mean() > 0.1 else values


def _is_grey(image: np.ndarray) -> bool:
    sample = image[::16, ::16].astype(np.int16)
    return bool(np.abs(sample[..., 0] - sample[..., 1]).max() < 6
                and np.abs(sample[..., 1] - sample[..., 2]).max() < 6)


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
    best, which, hessians = _ridge(gray, scales, slope_weight)
    picked = [np.choose(which, [h[i] for h in hessians]) for i in range(3)]
    normal = np.stack(_minor_axis(*picked), axis=-1)
    if not with_scale:
        return best, normal
    return best, normal, np.asarray(scales, np.float32)[which]


def _ridge(gray: np.ndarray, scales: tuple[float, ...], slope_weight: float | None
           ) -> tuple[np.ndarray, np.ndarray, list[tuple[np.ndarray, ...]]]:
    """The ridge strength (see :func:`ridge_strength`), the index of the scale that gave it
    (uint8) and the Hessian (gxx, gyy, gxy) at every scale, for normals where they are needed."""
    slope_weight = SLOPE_WEIGHT if slope_weight is None else slope_weight
    best = np.zeros(gray.shape, np.float32)
    which = np.zeros(gray.shape, np.uint8)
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
        strength = np.add(gxx, gyy)
        np.negative(strength, out=strength)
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
    return best, which, hessians


def frame_ridge(image: np.ndarray) -> tuple:
    """The ridge of a frame at :data:`RIDGE_SCALES` as :func:`line_evidence` uses it (strength,
    scale index, Hessians): the same whatever surface the line pixels are taken on."""
    return _ridge(to_gray(image), RIDGE_SCALES, None)


def _normals_at(which: np.ndarray, hessians: list[tuple[np.ndarray, ...]], ys: np.ndarray,
                xs: np.ndarray, shape: tuple[int, int]) -> np.ndarray:
    """(H, W, 2) ridge normals at the pixels (ys, xs), zero elsewhere."""
    k = which[ys, xs]
    picked = [np.choose(k, [h[i][ys, xs] for h in hessians]) for i in range(3)]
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


def line_evidence(image: np.ndarray, court: Court | None = None,
                  side_contrast: float | None = None, surface_rank: int = 0,
                  ridge: tuple | None = None) -> LineEvidence:
    """Line pixels of a frame: ridge strength, thinned line pixels within the playing surface
    (:func:`surface_mask` of ``surface_rank``), their distance transform and normals (at
    candidate pixels only). ``side_contrast`` (default :data:`SIDE_CONTRAST`) turns on the
    two-sided test of :func:`darker_on_both_sides`; ``ridge``: the frame's :func:`frame_ridge`
    when already computed (for another surface)."""
    side_contrast = SIDE_CONTRAST if side_contrast is None else side_contrast
    gray = to_gray(image)
    field_mask = surface_mask(image, court, surface_rank)
    strength, which, hessians = ridge or frame_ridge(image)
    inside = strength[field_mask][::7]  # a robust spread needs no more than a sample
    if inside.size:
        med = float(np.median(inside))
        mad = float(np.median(np.abs(inside - med))) + 1e-6
        threshold = max(RIDGE_MIN, med + RIDGE_K * 1.4826 * mad)
    else:
        threshold = math.inf
    candidates = (strength > threshold) & field_mask
    # normals only where a line pixel may be: computing them everywhere costs more than the ridge
    ys, xs = mask_nonzero(candidates)
    normal = _normals_at(which, hessians, ys, xs, gray.shape)
    pixels = _non_max_suppression(strength, normal, ys, xs)
    # a grey frame's lines can be as faint as its shade's edges (VNL): no two-sided test there
    colour = not (image.ndim == 2 or _is_grey(image))
    smooth = smooth_luminance(image, gray) if colour or side_contrast is not None else None
    if side_contrast is not None:
        ys, xs = mask_nonzero(pixels)
        scale = np.asarray(RIDGE_SCALES, np.float32)[which]
        pixels[ys, xs] = darker_on_both_sides(smooth, ys, xs, normal, scale, side_contrast)
    # the frame's own border (and black bars) ring the blur: no court line there
    b = BORDER_PX
    pixels[:b] = pixels[-b:] = False
    pixels[:, :b] = pixels[:, -b:] = False
    distance = cv2.distanceTransform((~pixels).astype(np.uint8), cv2.DIST_L2, 3)
    return LineEvidence(strength, pixels, field_mask, distance, normal,
                        smooth if colour else None)


#: Hough segments shorter than this fraction of the image diagonal are ignored
MIN_SEGMENT_FRAC = 0.03
#: segments whose lines differ by less than this angle (deg) and offset (px) are merged
MERGE_ANGLE_DEG = 2.0
MERGE_OFFSET_PX = 6.0
#: pixels within this distance (px) of a line are its support
SUPPORT_PX = 2.0
#: lines whose pixels bend on a radius below this many image diagonals are pieces of a court
#: circle or arc, not straight court lines: on WC14, 201 of 218 such pieces and 7 of 327 straight
#: lines (lens distortion) bend more
MIN_LINE_RADIUS = 2.2
#: ... unless the curve leaves its chord by less than this (px), within the pixels' noise: on
#: WC14 a short goal line at the frame's edge (frame 155) bends on 1.8 diagonals by 0.4 px; of
#: the circle pieces that bend more than MIN_LINE_RADIUS (202 of 224, labelled again with the
#: GT) none leaves its chord by less than 1 px, of the 23 straight lines that do, 4
MIN_SAGITTA_PX = 1.0
#: a family's vanishing point lies at least this many image diagonals beyond its lines' ends
VP_MIN_GAP = 0.05
#: the second family is not one whose every line points within this angle (deg) of the first
#: family's vanishing point, unless no other line is left: WC14's court lines point 14.8 deg or
#: more from the other direction's point (a touchline that missed its own family's point by
#: 2 deg, beside a shadow's edge that took its place, made the second family instead of the
#: halfway line: frame 186)
FAMILY_SEPARATION_DEG = 5.0
#: a line whose pixels lie (median) farther than this (px) outside the playing surface, in the
#: margin its mask is grown by, is a court line only with the surface's colour on both sides:
#: of the lines in WC14's families (this detector, labelled by the GT within 6 px), 29 of the
#: 152 that are no court line's and 1 of the 362 court lines lie farther out (a goal line,
#: frame 155)
MAX_OUTSIDE_PX = 8.0
#: ... each side's colour within this (a, b) distance of the surface's: that goal line is, 28 of
#: the 29 other lines are not
SIDE_CHROMA = 25.0
#: a painted line is this many grey levels brighter than the surface on each side (median)
LINE_SIDE_CONTRAST = 4.0


def _fit_line(pts: np.ndarray) -> tuple[np.ndarray, float]:
    """Total-least-squares line through (N, 2) points: unit normal n and offset c (n . x = c)."""
    centre = pts.mean(axis=0)
    _, _, vt = np.linalg.svd(pts - centre, full_matrices=False)
    n = vt[1]
    return n, float(n @ centre)


def bending(pts: np.ndarray, normal: np.ndarray, offset: float) -> float:
    """Curvature (1/px) of the parabola fitted to the points' offsets from the line ``normal .
    x = offset`` along it: about 0 for a straight line, 1/radius for a piece of a circle."""
    along = pts @ np.array([-normal[1], normal[0]])
    half = max(float(np.ptp(along)) / 2.0, 1e-9)
    t = (along - along.mean()) / half
    quad = np.polyfit(t, pts @ normal - offset, 2)[0]
    return float(abs(2.0 * quad) / half**2)


def _contiguous_run(t: np.ndarray, seed_lo: float, seed_hi: float, max_gap: float,
                    ) -> np.ndarray:
    """Mask of the sorted-by-``t`` pixels forming the run (gaps <= max_gap) that overlaps the
    seed span."""
    order = np.argsort(t)
    ts = t[order]
    breaks = np.flatnonzero(np.diff(ts) > max_gap)
    starts = np.concatenate([[0], breaks + 1])
    ends = np.concatenate([breaks, [len(ts) - 1]])
    keep = np.zeros(len(t), bool)
    for s0, e0 in zip(starts, ends):
        if ts[e0] >= seed_lo and ts[s0] <= seed_hi:
            keep[order[s0:e0 + 1]] = True
    return keep


#: the orders :func:`detect_lines` can scan the pixel grid in (``look``): as given and its
#: images under the grid's half-turn and its two diagonal mirrors (a group: none repeats another)
LOOKS = ("as given", "half-turned", "transposed", "transposed and half-turned")


def hough_segments(pixels: np.ndarray, min_len: float, look: int = 0) -> np.ndarray:
    """(N, 4) segments x0, y0, x1, y1 of ``cv2.HoughLinesP`` on a pixel mask, with the grid
    scanned in the order :data:`LOOKS` ``[look]`` names and the segments mapped back.

    The probabilistic transform draws pixels in an order fixed by its own seed and takes, from
    each, the line its votes peak in: among clutter that can be another line's, and a change
    of a few pixels that no viewer sees can lose a court line. The same pixels scanned in
    another order are another draw."""
    if look not in range(len(LOOKS)):
        raise ValueError(f"`look` must be 0..{len(LOOKS) - 1} ({', '.join(LOOKS)}), got {look}")
    h, w = pixels.shape
    half_turn, transpose = look in (1, 3), look in (2, 3)
    binary = pixels.astype(np.uint8) * 255
    if half_turn:
        binary = binary[::-1, ::-1]
    if transpose:
        binary = binary.T
    segs = cv2.HoughLinesP(np.ascontiguousarray(binary), 1, np.pi / 360,
                           threshold=int(0.6 * min_len), minLineLength=int(min_len), maxLineGap=5)
    if segs is None:
        return np.zeros((0, 4))
    segs = segs.reshape(-1, 4).astype(np.float64)
    if transpose:
        segs = segs[:, [1, 0, 3, 2]]
    if half_turn:
        segs = np.array([w - 1, h - 1, w - 1, h - 1]) - segs
    return segs


def detect_lines(evidence: LineEvidence, max_lines: int = 24,
                 min_density: float = 0.35, look: int = 0) -> list[ImageLine]:
    """Straight lines of the line pixels, strongest first.

    Hough segments (:func:`hough_segments`, scanned as :data:`LOOKS` ``[look]`` says) are merged
    when their lines nearly coincide; each merged line is refitted by
    total least squares to the line pixels within :data:`SUPPORT_PX` of it whose ridge normal
    agrees with its own and that run on contiguously (gaps up to 2 % of the diagonal) from the
    segments, and kept if those pixels cover at least ``min_density`` of its length.
    """
    h, w = evidence.shape
    diag = math.hypot(h, w)
    min_len = MIN_SEGMENT_FRAC * diag
    segs = hough_segments(evidence.pixels, min_len, look)
    if not len(segs):
        return []
    p, q = segs[:, :2], segs[:, 2:]
    d = q - p
    length = np.linalg.norm(d, axis=1)
    normal = np.column_stack([-d[:, 1], d[:, 0]]) / length[:, None]
    mids = 0.5 * (p + q)
    order = np.argsort(-length)
    ys, xs = mask_nonzero(evidence.pixels)
    all_pts = np.column_stack([xs, ys]).astype(np.float64)
    all_normals = evidence.normal[ys, xs].astype(np.float64)
    used = np.zeros(len(segs), bool)
    cos_tol = math.cos(math.radians(MERGE_ANGLE_DEG))
    cos_normal = math.cos(math.radians(25.0))
    max_gap = 0.02 * diag
    lines: list[ImageLine] = []
    for i in order:
        if used[i]:
            continue
        n, c = normal[i], float(normal[i] @ p[i])
        group = np.flatnonzero((np.abs(normal @ n) >= cos_tol) & ~used
                               & (np.abs(mids @ n - c) <= MERGE_OFFSET_PX))
        used[group] = True
        along = np.array([-n[1], n[0]])
        span = np.concatenate([p[group] @ along, q[group] @ along])
        seed_lo, seed_hi = float(span.min()), float(span.max())
        pts = None
        for _ in range(2):
            near = (np.abs(all_pts @ n - c) <= SUPPORT_PX) & \
                (np.abs(all_normals @ n) >= cos_normal)
            cand = all_pts[near]
            if len(cand) < 10:
                pts = None
                break
            run = _contiguous_run(cand @ along, seed_lo, seed_hi, max_gap)
            pts = cand[run]
            if len(pts) < 10:
                pts = None
                break
            n_new, c = _fit_line(pts)
            if n_new @ n < 0:
                n_new, c = -n_new, -c
            n = n_new
            along = np.array([-n[1], n[0]])
        if pts is None:
            continue
        t = pts @ along
        lo, hi = float(t.min()), float(t.max())
        if hi - lo < min_len or len(pts) < min_density * (hi - lo):
            continue
        ends = np.array([n * c + along * lo, n * c + along * hi])
        curvature = bending(pts, n, c)
        lines.append(ImageLine(n, c, ends, int(len(pts)), pixels=pts, bend=curvature * diag,
                               sagitta=curvature * (hi - lo) ** 2 / 8.0))
    lines.sort(key=lambda ln: -ln.support)
    unique: list[ImageLine] = []
    for ln in lines:
        duplicate = any(abs(ln.normal @ u.normal) >= cos_tol
                        and abs(ln.midpoint @ u.normal - u.offset) <= MERGE_OFFSET_PX
                        for u in unique)
        if not duplicate:
            unique.append(ln)
    return unique[:max_lines]


def painted_lines(lines: list[ImageLine], image: np.ndarray, contrast: float | None = None,
                  smoothed: np.ndarray | None = None) -> list[ImageLine]:
    """The lines brighter than the surface on both sides (on each side, the median over the
    line's pixels of the grey level above the pixels 3, 6 or 9 px away, whichever is highest,
    at least ``contrast``, default :data:`LINE_SIDE_CONTRAST`): a painted line is, the bright
    side of a shadow's or a board's edge is not. On WC14, all 320 court lines pass and 176 of
    396 other lines (shadow edges among them) fail. 3 px keeps a far touchline just in front of
    the boards, 9 px a 12 px wide line of a close view. A grey frame keeps all its lines: a white
    line on a light court is 1-4 grey levels above it (VNL), as little as the shade's edge.
    Each kept line's ``paint`` is set: that contrast over the difference between the surface on
    its two sides (9 px away), at most 1. A shadow's edge that a sharpened broadcast gives a
    bright rim passes the test, but its sides differ by several times the rim's contrast (3.4
    for a stadium roof's shadow across WC14's frame 182; the median court line's sides differ
    by 0.1 of its contrast). ``smoothed``: the frame's :func:`smooth_luminance` when already
    computed (``LineEvidence.gray``)."""
    if image.ndim == 2 or _is_grey(image):
        return list(lines)
    contrast = LINE_SIDE_CONTRAST if contrast is None else contrast
    gray = smooth_luminance(image) if smoothed is None else smoothed
    h, w = gray.shape
    kept = []
    for ln in lines:
        p = ln.pixels
        if not len(p):
            continue
        centre = gray[p[:, 1].astype(int), p[:, 0].astype(int)]
        sides, surface = [], []
        for sign in (1.0, -1.0):
            above = []
            for reach in (3.0, 6.0, 9.0):
                q = np.clip(np.rint(p + sign * reach * ln.normal).astype(int), 0, [w - 1, h - 1])
                beside = gray[q[:, 1], q[:, 0]]
                above.append(float(np.median(centre - beside)))
            sides.append(max(above))
            surface.append(float(np.median(beside)))  # 9 px away
        if min(sides) >= contrast:
            step = abs(surface[0] - surface[1])
            ln.paint = min(1.0, min(sides) / step) if step > 0 else 1.0
            kept.append(ln)
    return kept


def lines_on_surface(lines: list[ImageLine], evidence: LineEvidence,
                     image: np.ndarray) -> list[ImageLine]:
    """The lines but those off the playing surface: in the margin its mask is grown by, farther
    than :data:`MAX_OUTSIDE_PX` outside it (the median of their pixels), with another colour
    than the surface's on a side (:data:`SIDE_CHROMA`). These are the edges and the lettering
    of the boards behind a far touchline; a court line there (a goal line in the thin strip of
    grass before the boards, which the mask's hull leaves out) has the surface on both sides.
    A grey frame keeps all its lines (no colour to tell)."""
    if image.ndim == 2 or _is_grey(image) or not lines or not evidence.field.any():
        return list(lines)
    h, w = evidence.shape
    margin = surface_margin(evidence.shape)
    # (a mask without an edge has no finite distance to it)
    inside = np.minimum(cv2.distanceTransform(evidence.field.astype(np.uint8), cv2.DIST_L2, 3),
                        margin)

    def chroma(p: np.ndarray) -> np.ndarray:  # (N, 2) a, b of the pixels at (N, 2) p
        q = np.clip(np.rint(p).astype(int), 0, [w - 1, h - 1])
        lab = cv2.cvtColor(image[q[:, 1], q[:, 0]][:, None], cv2.COLOR_BGR2LAB)
        return lab[:, 0, 1:].astype(np.float64)

    surface = None
    kept = []
    for ln in lines:
        p = np.rint(ln.pixels).astype(int)
        p = p[(p[:, 0] >= 0) & (p[:, 0] < w) & (p[:, 1] >= 0) & (p[:, 1] < h)]
        if not len(p):
            continue
        if margin - float(np.median(inside[p[:, 1], p[:, 0]])) <= MAX_OUTSIDE_PX:
            kept.append(ln)
            continue
        if surface is None:  # the surface's colour: the median over a sample of its mask
            ys, xs = np.nonzero(evidence.field)
            surface = np.median(chroma(np.column_stack([xs, ys])[::50]), axis=0)
        # each side: the closest to the surface's colour of the medians 4, 7 and 10 px away
        sides = [min(float(np.median(np.linalg.norm(
            chroma(ln.pixels + sign * reach * ln.normal) - surface, axis=1)))
            for reach in (4.0, 7.0, 10.0)) for sign in (1.0, -1.0)]
        if max(sides) <= SIDE_CHROMA:
            kept.append(ln)
    return kept


def court_families(lines: list[ImageLine], evidence: LineEvidence, image: np.ndarray
                   ) -> tuple[list[ImageLine], list[ImageLine]]:
    """The two families of a frame's court-line candidates: its lines on the playing surface
    (:func:`lines_on_surface`) that are painted (:func:`painted_lines`), grouped by vanishing
    direction (:func:`group_by_direction`) at the frame's diagonal."""
    h, w = image.shape[:2]
    painted = painted_lines(lines_on_surface(lines, evidence, image), image,
                            smoothed=evidence.gray)
    return group_by_direction(painted, image_diagonal=math.hypot(h, w))


def vanishing_point(lines: list[ImageLine]) -> np.ndarray:
    """Least-squares common point (homogeneous, unit norm) of lines, weighted by support."""
    A = np.array([ln.homogeneous for ln in lines]) * np.sqrt([ln.support for ln in lines])[:, None]
    return np.linalg.svd(A)[2][-1]


def _angle_to_vp(lines: list[ImageLine], vp: np.ndarray) -> np.ndarray:
    """Angle (rad) between each line and the direction from its midpoint to the point vp."""
    mids = np.array([ln.midpoint for ln in lines])
    dirs = np.array([ln.direction for ln in lines])
    to_vp = vp[:2][None, :] - vp[2] * mids
    to_vp /= np.linalg.norm(to_vp, axis=1, keepdims=True) + 1e-300
    return np.arccos(np.clip(np.abs(np.sum(dirs * to_vp, axis=1)), 0.0, 1.0))


def _beyond(lines: list[ImageLine], vps: np.ndarray, gap: float) -> np.ndarray:
    """(P, n) whether each of P homogeneous points lies ``gap`` px or more beyond the ends of
    each line: a court line's vanishing point lies beyond its far end by the height of the
    horizon above it (at least 0.19 image diagonals on WC14), never on the painted segment, as
    the crossing of two lines of different directions does."""
    mids = np.array([ln.midpoint for ln in lines])
    dirs = np.array([ln.direction for ln in lines])
    half = np.array([ln.length for ln in lines]) / 2.0
    w = vps[:, 2:]
    finite = np.abs(w) > 1e-12
    along = np.abs(np.einsum("pnk,nk->pn", vps[:, None, :2] - w[:, None] * mids[None], dirs))
    return ~finite | (along >= (half + gap) * np.abs(w))


def _best_vanishing_family(lines: list[ImageLine], tol: float, gap: float = 0.0
                           ) -> np.ndarray | None:
    """Mask of the lines through the vanishing point of the pair of lines whose point gathers
    the most support, each line's weighed by its ``paint`` (lines within ``tol`` rad of pointing
    at it and ending ``gap`` px or more before it); None without a pair. A long shadow's edge
    can otherwise outweigh a faint touchline and draw the family to its own point."""
    if len(lines) < 2:
        return None
    L = np.array([ln.homogeneous for ln in lines])
    mids = np.array([ln.midpoint for ln in lines])
    dirs = np.array([ln.direction for ln in lines])
    support = np.array([ln.painted_support for ln in lines], float)
    i, j = np.triu_indices(len(lines), 1)
    vps = np.cross(L[i], L[j])
    norm = np.linalg.norm(vps, axis=1)
    i, j, vps = i[norm > 0], j[norm > 0], vps[norm > 0] / norm[norm > 0, None]
    if not len(vps):
        return None
    to_vp = vps[:, None, :2] - vps[:, None, 2:] * mids[None]  # (P, n, 2)
    to_vp /= np.linalg.norm(to_vp, axis=2, keepdims=True) + 1e-300
    ok = np.abs(np.sum(dirs[None] * to_vp, axis=2)) >= math.cos(tol)
    if gap > 0:
        ok &= _beyond(lines, vps, gap)
        pair = np.arange(len(vps))
        ok &= (ok[pair, i] & ok[pair, j])[:, None]  # the pair's own lines end before it
    scores = ok @ support
    k = int(np.argmax(scores))  # the first of equals, as pairs come in order
    return ok[k] if scores[k] > 0 else None


def _vanishing_family(lines: list[ImageLine], tol: float, gap: float,
                      lone: bool = False) -> list[ImageLine]:
    """The lines through the best-supported vanishing point of pairs of them (see
    :func:`_best_vanishing_family`), refined by the point of them all; without a pair that
    meets, the most supported line alone (the halfway line of a centre view), and so too,
    with ``lone``, when that line outweighs the pair's family (support weighed by ``paint``
    throughout)."""
    best = _best_vanishing_family(lines, tol, gap)
    strongest = max(lines, key=lambda ln: ln.painted_support)
    if best is None:
        return [strongest]
    family = [ln for ln, k in zip(lines, best) if k]
    if lone and strongest.painted_support > sum(ln.painted_support for ln in family):
        return [strongest]
    vp = vanishing_point(family)
    ok = _angle_to_vp(lines, vp) <= tol
    if gap > 0:
        ok &= _beyond(lines, vp[None], gap)[0]
    return [ln for ln, k in zip(lines, ok) if k] or family


def group_by_direction(lines: list[ImageLine], max_angle_deg: float = 1.5,
                       image_diagonal: float | None = None,
                       ) -> tuple[list[ImageLine], list[ImageLine]]:
    """Split lines into the two families of the court's directions, each through one vanishing
    point (possibly at infinity): RANSAC over pairs of lines, support-weighted, for the first
    point, then again over the lines left for the second, unless all of that family's lines
    point near the first point (:data:`FAMILY_SEPARATION_DEG`: then over the lines pointing
    away from it); a line that outweighs the second family is that family alone (a halfway
    line crossed by short strays that meet each other). Returns the two families (largest
    support first); lines in neither are dropped, and so are pieces of circles
    (:data:`MIN_LINE_RADIUS`, :data:`MIN_SAGITTA_PX`).
    With ``image_diagonal``, a family's point lies :data:`VP_MIN_GAP` diagonals or more beyond
    its lines' ends."""
    tol = math.radians(max_angle_deg)
    gap = VP_MIN_GAP * image_diagonal if image_diagonal else 0.0
    remaining = [ln for ln in lines if ln.straight]
    families: list[list[ImageLine]] = []
    for _ in range(2):
        if not remaining:
            break
        family = _vanishing_family(remaining, tol, gap, lone=bool(families))
        if families and len(families[0]) >= 2:
            # the other direction's lines do not all point at the first family's point
            near = _angle_to_vp(remaining, vanishing_point(families[0])) <= \
                math.radians(FAMILY_SEPARATION_DEG)
            if all(k for ln, k in zip(remaining, near) if any(ln is f for f in family)):
                away = [ln for ln, k in zip(remaining, near) if not k]
                family = _vanishing_family(away, tol, gap, lone=True) if away else family
        families.append(family)
        remaining = [ln for ln in remaining if all(ln is not f for f in family)]
    while len(families) < 2:
        families.append([])
    for k, fam in enumerate(families):
        for ln in fam:
            ln.family = k
    return families[0], families[1]


@dataclass
class ImageEllipse:
    """An ellipse fitted to curved line pixels: the conic ``x^T C x = 0`` (3, 3) and support."""

    conic: np.ndarray
    support: int
    params: tuple = ()


def _conic_from_params(params: tuple) -> np.ndarray:
    (cx, cy), (a2, b2), angle = params
    a, b = a2 / 2.0, b2 / 2.0
    t = math.radians(angle)
    c, s = math.cos(t), math.sin(t)
    # x' = R^T (x - c): x'^2/a^2 + y'^2/b^2 = 1
    A = c * c / (a * a) + s * s / (b * b)
    B = c * s * (1 / (a * a) - 1 / (b * b))
    Cc = s * s / (a * a) + c * c / (b * b)
    M = np.array([[A, B], [B, Cc]])
    centre = np.array([cx, cy])
    conic = np.zeros((3, 3))
    conic[:2, :2] = M
    conic[:2, 2] = conic[2, :2] = -M @ centre
    conic[2, 2] = centre @ M @ centre - 1.0
    return conic


def _in_box(params: tuple, pts: np.ndarray, margin: float) -> np.ndarray:
    """Indices of the points (N, 2), sorted by row as ``np.nonzero`` gives them, within
    ``margin`` px of the ellipse's bounding box: none farther lies near the ellipse, and the
    test on the few inside is what a refit costs."""
    (cx, cy), (a2, b2), angle = params
    t = math.radians(angle)
    c, s = math.cos(t), math.sin(t)
    half_x = 0.5 * math.hypot(a2 * c, b2 * s) + margin
    half_y = 0.5 * math.hypot(a2 * s, b2 * c) + margin
    lo, hi = np.searchsorted(pts[:, 1], [cy - half_y, cy + half_y], side="left")
    rows = np.arange(lo, hi)
    return rows[np.abs(pts[rows, 0] - cx) <= half_x]


def _arc_coverage(params: tuple, pts: np.ndarray, bins: int = 16) -> float:
    """Fraction of the ellipse's parametric angle (in ``bins`` sectors) that ``pts`` cover:
    a court circle's pixels run round it, pixels along straight edges that a thin ellipse
    happens to graze gather in a few sectors."""
    (cx, cy), (a2, b2), angle = params
    t = math.radians(angle)
    d = pts - np.array([cx, cy])
    x = (d[:, 0] * math.cos(t) + d[:, 1] * math.sin(t)) / max(a2 / 2, 1e-9)
    y = (-d[:, 0] * math.sin(t) + d[:, 1] * math.cos(t)) / max(b2 / 2, 1e-9)
    sector = ((np.arctan2(y, x) + math.pi) / (2 * math.pi) * bins).astype(int) % bins
    counts = np.bincount(sector, minlength=bins)
    return float(np.mean(counts >= max(3, 0.2 * len(pts) / bins)))


def _on_conic(conic: np.ndarray, pts: np.ndarray, normals: np.ndarray, tol_px: float
              ) -> np.ndarray:
    """Line pixels (N,) that lie on the conic (3, 3), or (K, N) on each of K conics: within
    ``tol_px`` of it (first-order distance) and running along it (the ridge normal within
    :data:`ELLIPSE_MAX_NORMAL_DEG` of the conic's), so that lines crossing it and texture near
    it do not count."""
    x, y = pts[:, 0], pts[:, 1]
    c = conic[..., None]  # (3, 3, 1), or (K, 3, 3, 1): one row of points per conic
    gx = c[..., 0, 0, :] * x + c[..., 0, 1, :] * y + c[..., 0, 2, :]  # (C x)_0, (C x)_1
    gy = c[..., 1, 0, :] * x + c[..., 1, 1, :] * y + c[..., 1, 2, :]
    alg = np.abs(gx * x + gy * y + (c[..., 2, 0, :] * x + c[..., 2, 1, :] * y
                                    + c[..., 2, 2, :]))
    grad = np.maximum(np.hypot(gx, gy), 1e-12)  # half the gradient
    along = np.abs(gx * normals[:, 0] + gy * normals[:, 1])
    return (alg <= 2.0 * tol_px * grad) & \
        (along >= math.cos(math.radians(ELLIPSE_MAX_NORMAL_DEG)) * grad)


def _null_vectors(rows: np.ndarray) -> np.ndarray:
    """The null vector (T, 6) of each of T (5, 6) matrices, by cofactors: the conic through 5
    points, with no SVD per sample. A sample whose points fix no single conic (a repeated pixel,
    four on a line) gives rounding noise: its row is set to zero, which no test takes for an
    ellipse (the SVD gave an arbitrary conic through them)."""
    keep = [np.delete(np.arange(6), j) for j in range(6)]
    dets = np.stack([np.linalg.det(rows[:, :, k]) for k in keep], axis=-1)
    dets *= np.array([1.0, -1.0, 1.0, -1.0, 1.0, -1.0])
    # the points are normalised to the arc's extent: cofactors this small come from points that
    # fix no conic, or from five bunched within a few percent of the arc (whose conic is noise)
    dets[np.max(np.abs(dets), axis=1) < 1e-12] = 0.0
    return dets


def _consensus_ellipse(pts: np.ndarray, normals: np.ndarray, tol_px: float,
                       rng: np.random.Generator, trials: int | None = None
                       ) -> np.ndarray | None:
    """The points (M, 2) on the ellipse through 5 of them that most of them lie on and run
    along (:func:`_on_conic`), RANSAC over ``trials`` samples (default :data:`ELLIPSE_TRIALS`);
    None without any ellipse."""
    if len(pts) < 10:
        return None
    trials = ELLIPSE_TRIALS if trials is None else trials
    centre = pts.mean(axis=0)
    scale = float(np.abs(pts - centre).max()) or 1.0
    q = (pts - centre) / scale
    pick = rng.integers(0, len(q), (trials, 5))  # a repeated pixel only wastes its sample
    x, y = q[pick, 0], q[pick, 1]  # (T, 5)
    rows = np.stack([x * x, x * y, y * y, x, y, np.ones_like(x)], axis=-1)
    a, b, c, d, e, f = _null_vectors(rows).T
    ellipse = b * b - 4 * a * c < 0
    if not ellipse.any():
        return None
    conic = np.stack([a, b / 2, d / 2, b / 2, c, e / 2, d / 2, e / 2, f], -1).reshape(-1, 3, 3)
    conic = conic[ellipse]
    T = np.array([[1 / scale, 0, -centre[0] / scale], [0, 1 / scale, -centre[1] / scale],
                  [0, 0, 1]])
    conic = T.T @ conic @ T  # to pixel coordinates
    every = max(1, len(pts) // 256)  # the count on a sample of the arc, the inliers on all of it
    count = _on_conic(conic, pts[::every], normals[::every], tol_px).sum(axis=1)
    best = _on_conic(conic[int(np.argmax(count))], pts, normals, tol_px)
    return pts[best] if best.sum() >= 10 else None


def ellipse_pixels(ellipse: ImageEllipse, evidence: LineEvidence, tol_px: float = 2.0
                   ) -> np.ndarray:
    """(N, 2) line pixels on the ellipse (:func:`_on_conic`)."""
    ys, xs = mask_nonzero(evidence.pixels)
    pts = np.column_stack([xs, ys]).astype(np.float64)
    on = _on_conic(ellipse.conic, pts, evidence.normal[ys, xs].astype(np.float64), tol_px)
    return pts[on]


def detect_ellipses(evidence: LineEvidence, lines: list[ImageLine], count: int,
                    tol_px: float = 2.0, found: Sequence[ImageEllipse] = ()
                    ) -> list[ImageEllipse]:
    """Up to ``count`` ellipses (:func:`detect_ellipse`), after those ``found`` already: each
    the best-supported among the line pixels the ones before do not hold (the centre circle,
    then a penalty arc)."""
    found = list(found)
    free = evidence.pixels.copy()

    def erase(ellipse: ImageEllipse) -> None:
        on = np.round(ellipse_pixels(ellipse, evidence, 2.0 * tol_px)).astype(int)
        free[on[:, 1], on[:, 0]] = False

    for ellipse in found:
        erase(ellipse)
    while len(found) < count:
        ellipse = detect_ellipse(replace(evidence, pixels=free) if found else evidence, lines,
                                 tol_px)
        if ellipse is None:
            break
        found.append(ellipse)
        erase(ellipse)
    return found


def detect_ellipse(evidence: LineEvidence, lines: list[ImageLine], tol_px: float = 2.0,
                   max_candidates: int = 8) -> ImageEllipse | None:
    """The best-supported ellipse among the line pixels that no long straight line explains (a
    court circle, e.g. the centre circle, seen in perspective).

    Curved line pixels form long connected arcs (broken by players and by the straight lines
    they cross): an ellipse is fitted to each of the ``max_candidates`` longest arcs, to each
    pair of them, and to the pixels of each arc on its best ellipse through 5 of them
    (:func:`_consensus_ellipse`: the outlines of players standing on the circle join its
    arc); the best of
    those by a first count are refitted to the pixels on them (:func:`_on_conic`: near it and
    along it), from a wide tolerance down to ``tol_px``, and the one with most such pixels
    wins, if it is the ellipse of a circle a broadcast camera sees (:data:`ELLIPSE_MIN_RATIO`)
    and its pixels run round it (:data:`ELLIPSE_MIN_COVERAGE`)."""
    h, w = evidence.shape
    free_mask = evidence.pixels.copy()
    for ln in lines:  # long straight lines (not the circle's own pieces)
        long = np.linalg.norm(np.diff(ln.endpoints, axis=0)) >= ELLIPSE_ERASE_LENGTH * w
        if long and ln.straight:
            e = ln.endpoints.astype(int)
            cv2.line(free_mask.view(np.uint8), tuple(e[0]), tuple(e[1]), 0, 7)
    grown = cv2.dilate(free_mask.astype(np.uint8), np.ones((3, 3), np.uint8))
    n, labels, stats, _ = cv2.connectedComponentsWithStats(grown, connectivity=8)
    ys, xs = mask_nonzero(free_mask)
    pts = np.column_stack([xs, ys]).astype(np.float64)
    normals = evidence.normal[ys, xs].astype(np.float64)
    if len(pts) < 50:
        return None
    lab = labels[ys, xs]
    # long, curved arcs: big bounding box, not a straight run
    order = np.argsort(lab, kind="stable")
    counts = np.bincount(lab, minlength=n)
    starts = np.concatenate([[0], np.cumsum(counts)])
    arcs = []
    for i in np.flatnonzero(counts >= 40):  # label 0, the background, holds no free pixel
        members = order[starts[i]:starts[i + 1]]
        if np.ptp(pts[members], axis=0).max() < 0.04 * w:
            continue
        arcs.append((int(counts[i]), members))
    arcs.sort(key=lambda a: -a[0])
    arcs = arcs[:max_candidates]
    rng = np.random.default_rng(0)
    candidates = [pts[m] for _, m in arcs] + [np.vstack([pts[a[1]], pts[b[1]]])
                                              for a, b in itertools.combinations(arcs, 2)]
    # an arc's component also holds the outlines of players on it: its ellipse by consensus
    for _, members in arcs:
        inliers = _consensus_ellipse(pts[members], normals[members], tol_px, rng)
        if inliers is not None:
            candidates.append(inliers)

    def plausible_ellipse(params: tuple) -> bool:
        (cx, cy), (a2, b2), _ = params
        return bool(np.isfinite([cx, cy, a2, b2]).all() and min(a2, b2) > 30
                    and max(a2, b2) < 1.5 * w and -0.5 * w <= cx < 1.5 * w and -h <= cy < 2 * h
                    and min(a2, b2) >= ELLIPSE_MIN_RATIO * max(a2, b2))

    # a first count for every candidate at the widest tolerance; only the best are refitted
    fits = [cv2.fitEllipse(c.astype(np.float32)) for c in candidates if len(c) >= 5]
    fits = [f for f in fits if plausible_ellipse(f)]
    if not fits:
        return None
    conics = np.array([_conic_from_params(f) for f in fits])
    wide = _on_conic(conics, pts[::4], normals[::4], ELLIPSE_REFIT_TOLS[0] * tol_px).sum(axis=1)
    best, best_count = None, 0
    for k in np.argsort(-wide)[:ELLIPSE_REFIT_KEEP]:
        params = fits[k]
        near = np.zeros(0, int)
        # refit to the pixels on it, gathering from farther first (an arc's fit is rough)
        schedule = ELLIPSE_REFIT_TOLS + (1.0,)
        for i, scale in enumerate(schedule):
            if not plausible_ellipse(params):
                break
            box = _in_box(params, pts, 3.0 * scale * tol_px + 2.0)
            near = box[_on_conic(_conic_from_params(params), pts[box], normals[box],
                                 scale * tol_px)]
            if len(near) < 5 or i == len(schedule) - 1:
                break
            params = cv2.fitEllipse(pts[near].astype(np.float32))
        if not plausible_ellipse(params):
            continue
        count = len(near)
        if count > best_count and count >= 80 and \
                _arc_coverage(params, pts[near]) >= ELLIPSE_MIN_COVERAGE:
            best, best_count = params, count
    if best is None:
        return None
    return ImageEllipse(_conic_from_params(best), best_count, best)
