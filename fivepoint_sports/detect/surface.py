"""The playing surface of a frame: the pixels of its dominant surface colour (or the next
ones), closed over lines and players, as a convex region grown so that the boundary lines stay
inside.
"""

from __future__ import annotations

import math

import cv2
import numpy as np

from ..courts.model import Court
from .pixels import to_gray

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
#: the surface grows into the large regions of smooth pixels within this (a, b) distance of
#: its colour (hysteresis, from :data:`SURFACE_CHROMA`) and this of its lightness (L, 0-255)
#: in the frame's lower half
GROW_CHROMA = 24.0
GROW_LIGHT = 20.0
#: pixels nearly the surface's colour on the gloss's line from it (lighter and paler, or darker
#: and more saturated) join it when their grey-level standard deviation is below this, twice
#: :data:`SMOOTH_STD`: a spotlight's gloss adds its white to a floor, and there the grain and
#: the lights mirrored in it are texture at that scale (the lit centre of the EuroLeague's
#: Olympiacos floor was left out, and with it the centre circle, or the wood beside it when the
#: lit part was the seed); a crowd's faces and clothes are more. Other pixels are held to
#: SMOOTH_STD: with them, or with small touching parts, the Bundesliga's surfaces reached the
#: boards and 3 more frames given another sport's court were trusted
GROW_GLOSS_STD = 12.0
#: those pixels join only in parts that touch the surface and cover this share of the frame
GROW_MIN_PART = 0.01
#: a grey surface (chroma under this: a grey floor, 6 on the EuroLeague's Partizan frames; the
#: palest grass seen, WC14's frame 172, has 12, and the rule moved its frame 161 onto a wrong
#: camera) has its textured pixels within this (L, 0-255) of its lightness, as a grey frame's
#: (:data:`GREY_BAND_END`) are within 24 grey levels of its luminance
GREY_CHROMA = 8.0
GREY_LIGHT = 24.0
#: a grey frame's surface luminance is taken above this fraction of the frame's height: from a
#: high camera the crowd below the court is as large as the court and as smooth (it is dark)
GREY_BAND_END = 0.85


def surface_mask(image: np.ndarray, court: Court | None = None, rank: int = 0) -> np.ndarray:
    """The playing surface: pixels of the frame's dominant surface colour, closed over lines and
    players, as the convex hull of the large components (a court seen in perspective is
    convex), grown by a margin so that boundary lines stay inside.

    The dominant colour is the peak of the (a, b) chroma histogram of the smooth pixels of the
    lower two thirds of the frame, or of their luminance for a grey frame (without the bottom
    band, see :data:`GREY_BAND_END`); pixels of its hue in shade or sun count too
    (:data:`SHADE_HUE_DEG`, turned towards blue in shade by :data:`SHADE_HUE_SHIFT_DEG`).
    ``rank`` 1, 2, ... takes the histogram's next peaks instead (the next most common surfaces,
    e.g. the court when a hall floor in front of the camera outnumbers it). The mask is empty
    when there is no such peak (:data:`SURFACE_PEAK_SHARE`) or no large region of its colour.

    A floor of two tones of one colour (two woods, a lighter painted area) is one surface: the
    region grows by hysteresis into the smooth pixels of nearly its colour (:func:`_grown`);
    painted keys and circles of other colours lie inside the hull.
    """
    h, w = image.shape[:2]
    full_h, full_w = h, w
    image = cv2.resize(image, (w // 4, h // 4), interpolation=cv2.INTER_AREA)
    gray = to_gray(image)
    variance = _local_variance(gray)
    smooth = variance < SMOOTH_STD**2
    if image.ndim == 2 or is_grey(image):
        region = _grey_region(gray, smooth, rank)
    else:
        lab = cv2.cvtColor(image, cv2.COLOR_BGR2LAB)
        hist = _chroma_histogram(lab, smooth)
        peak = _histogram_peak(hist, rank, 5)
        region = None if peak is None else _large_parts(_chroma_region(lab, smooth, peak))
        if region is not None and region.any():
            region = _grown(region, lab, variance, peak)
    mask = np.zeros((full_h, full_w), np.uint8)
    if region is None or not region.any():
        return mask.astype(bool)
    filled, first, last = _row_ends(region)
    rows = np.flatnonzero(filled)  # the region's hull is that of each row's two ends
    pts = np.column_stack([np.concatenate([first[rows], last[rows]]),
                           np.concatenate([rows, rows])]) * 4 + 2
    hull = cv2.convexHull(pts.astype(np.int32))
    cv2.fillConvexPoly(mask, hull, 1)
    return grown_convex(mask, surface_margin((full_h, full_w)))


def _grey_region(gray: np.ndarray, smooth: np.ndarray, rank: int) -> np.ndarray | None:
    """The large parts of a grey (quarter-size) frame's ``rank``-th luminance peak."""
    h = gray.shape[0]
    band = slice(h // 3, int(GREY_BAND_END * h))
    lower = _smooth_part(gray[band].ravel(), smooth[band].ravel())
    hist = np.bincount(np.clip(lower, 0, 255).astype(np.int64) // 8, minlength=32)
    peak = _histogram_peak(hist.astype(np.float32)[None, :], rank, 3)
    if peak is None:
        return None
    return _large_parts(np.abs(gray - (peak[1] + 0.5) * 8) < 24)


def _chroma_histogram(lab: np.ndarray, smooth: np.ndarray) -> np.ndarray:
    """(64, 64) smoothed histogram of the (a, b) chroma, 4 units a bin, of the smooth pixels of
    the lower two thirds of a (quarter-size) frame."""
    h = lab.shape[0]
    ab = lab[..., 1:].astype(np.int64) // 4
    lower = _smooth_part(ab[h // 3:].reshape(-1, 2), smooth[h // 3:].ravel())
    hist = np.bincount(lower[:, 0] * 64 + lower[:, 1], minlength=64 * 64).reshape(64, 64)
    return cv2.GaussianBlur(hist.astype(np.float32), (5, 5), 1.0)


def _chroma_region(lab: np.ndarray, smooth: np.ndarray, peak: tuple[int, int]) -> np.ndarray:
    """The pixels of a histogram peak's colour (within :data:`SURFACE_CHROMA`), and the smooth
    ones of its hue in shade or sun."""
    close = _chroma_distance2(lab, peak) < SURFACE_CHROMA**2
    # in shade (or sun) a surface's chroma goes with its light, its hue turns a little
    pa, pb = _peak_ab(peak)
    peak_chroma = math.hypot(pa, pb)
    if peak_chroma < GREY_CHROMA:
        # a grey floor: a crowd's dark and white clothes are as grey; they are not smooth, and
        # their light tells them from the floor (a smooth pixel of its colour is floor in any
        # light: shade, mowing stripes)
        light = lab[..., 0].astype(np.float32)
        core = close & smooth
        if core.any():
            close &= smooth | (np.abs(light - float(np.median(light[core]))) < GREY_LIGHT)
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
    return close


def _chroma_distance2(lab: np.ndarray, peak: tuple[int, int]) -> np.ndarray:
    """Squared (a, b) distance of every pixel of a Lab image from a chroma-histogram peak's
    colour (the centre of its 4-unit bin)."""
    pa, pb = _peak_ab(peak)
    da = lab[..., 1].astype(np.float32) - (pa + 128.0)
    db = lab[..., 2].astype(np.float32) - (pb + 128.0)
    return da * da + db * db


def _peak_ab(peak: tuple[int, int]) -> tuple[float, float]:
    """The (a, b) chroma (0 at grey) of a chroma-histogram peak: its 4-unit bin's centre."""
    return peak[0] * 4 + 2 - 128.0, peak[1] * 4 + 2 - 128.0


def _large_parts(close: np.ndarray, lower_only: bool = False) -> np.ndarray:
    """A colour's pixels, closed over lines and players, opened, and kept in its large regions:
    the largest, and others comparable in size in the lower half (stands or boards of the same
    colour sit above the field); with ``lower_only``, those of them in the lower half only."""
    small = close.astype(np.uint8)
    small = cv2.morphologyEx(small, cv2.MORPH_CLOSE,
                             cv2.getStructuringElement(cv2.MORPH_ELLIPSE, (7, 7)))
    small = cv2.morphologyEx(small, cv2.MORPH_OPEN,
                             cv2.getStructuringElement(cv2.MORPH_ELLIPSE, (5, 5)))
    n, labels, stats, _ = cv2.connectedComponentsWithStats(small)
    areas = stats[1:, cv2.CC_STAT_AREA] if n > 1 else np.zeros(0, int)
    biggest = int(areas.max()) if len(areas) else 0
    lower = stats[1:, cv2.CC_STAT_TOP] + stats[1:, cv2.CC_STAT_HEIGHT] / 2 >= small.shape[0] / 2
    keep = [i + 1 for i, a in enumerate(areas)
            if a >= 0.03 * small.size and (a == biggest or (a >= 0.3 * biggest and lower[i]))
            and (lower[i] or not lower_only)]
    return np.isin(labels, keep) if keep else np.zeros(small.shape, bool)


def _grown(region: np.ndarray, lab: np.ndarray, variance: np.ndarray, peak: tuple[int, int]
           ) -> np.ndarray:
    """The dominant colour's ``region`` (quarter-size bool, its grey levels' local
    ``variance``, :func:`_local_variance`) grown by hysteresis into the pixels
    within :data:`GROW_CHROMA` of its colour and :data:`GROW_LIGHT` of its lightness: those on
    the gloss's line that are fairly smooth (:data:`GROW_GLOSS_STD`) in parts that touch it
    (:func:`_touching`), and the large regions (:func:`_large_parts`) of the others and of
    smooth ones, each centred in the frame's lower half (players and painted lines between
    them part them from the region). So the other tone of a floor of two woods joins it, and a
    spotlit, pale, glossy area of the same wood and the wood beside it, whichever is the seed.
    Shade, darker and paler, is the shade rule's (:data:`SHADE_HUE_DEG`)."""
    light = lab[..., 0].astype(np.float32)
    dl = light - float(np.median(light[region]))
    near = (_chroma_distance2(lab, peak) < GROW_CHROMA**2) & (np.abs(dl) <= GROW_LIGHT) \
        & ~region
    chroma = np.hypot(lab[..., 1].astype(np.float32) - 128.0,
                      lab[..., 2].astype(np.float32) - 128.0)
    peak_chroma = math.hypot(*_peak_ab(peak))
    # a spotlight's gloss adds its white: lighter and paler, or the floor beside it
    on_line = ((dl >= 0) & (chroma <= peak_chroma)) | ((dl <= 0) & (chroma >= peak_chroma))
    gloss = near & on_line & (variance < GROW_GLOSS_STD**2)
    touching = _touching(gloss, region)
    smooth = variance < SMOOTH_STD**2
    return region | touching | _large_parts((near & smooth | gloss) & ~touching, lower_only=True)


def _touching(candidates: np.ndarray, region: np.ndarray) -> np.ndarray:
    """The ``candidates`` (bool) in parts that touch ``region`` (bool), closed over lines and
    players, and that are not small (:data:`GROW_MIN_PART` of the frame: a few pixels of a
    grey track at the frame's edge would carry the surface's hull to it)."""
    disc = cv2.getStructuringElement(cv2.MORPH_ELLIPSE, (5, 5))
    parts = cv2.morphologyEx(candidates.astype(np.uint8), cv2.MORPH_CLOSE, disc)
    _, labels, stats, _ = cv2.connectedComponentsWithStats(parts)
    touch = np.unique(labels[cv2.dilate(region.astype(np.uint8), disc) > 0])
    keep = touch[(touch > 0) & (stats[touch, cv2.CC_STAT_AREA] >= GROW_MIN_PART * parts.size)]
    return np.isin(labels, keep) & candidates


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


def _local_variance(gray: np.ndarray) -> np.ndarray:
    """The grey levels' variance in a 5 x 5 window about each pixel: a playing surface is
    smooth at this scale (under :data:`SMOOTH_STD` squared), a crowd is not."""
    mean = cv2.blur(gray, (5, 5))
    return cv2.blur(gray * gray, (5, 5)) - mean * mean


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


def is_grey(image: np.ndarray) -> bool:
    sample = image[::16, ::16].astype(np.int16)
    return bool(np.abs(sample[..., 0] - sample[..., 1]).max() < 6
                and np.abs(sample[..., 1] - sample[..., 2]).max() < 6)
