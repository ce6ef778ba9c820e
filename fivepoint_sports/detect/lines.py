"""Straight image lines from line pixels: a Hough transform whose segments are merged and
refitted to the pixels, each line's bend (a piece of a circle is no straight line) and how like
paint it is, and the lines that lie on the playing surface.

Reference: Farin et al., "Robust camera calibration for sport videos using court models", SPIE
2004 (line pixels between darker surface).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import cv2
import numpy as np

from .pixels import BRIGHT_LINES, EDGE_LINES, EITHER_LINES, mask_nonzero, smooth_luminance
from .ridge import LineEvidence
from .surface import is_grey, surface_margin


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


#: Hough segments shorter than this fraction of the image diagonal are ignored
MIN_SEGMENT_FRAC = 0.03
#: the gaps (px) a Hough segment may bridge
HOUGH_GAP_PX = 5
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


def fit_line(pts: np.ndarray) -> tuple[np.ndarray, float]:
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
                           threshold=int(0.6 * min_len), minLineLength=int(min_len),
                           maxLineGap=HOUGH_GAP_PX)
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
            n_new, c = fit_line(pts)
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
                  smoothed: np.ndarray | None = None, polarity: int = BRIGHT_LINES
                  ) -> list[ImageLine]:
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
    by 0.1 of its contrast). ``smoothed``: the frame's :func:`.smooth_luminance` when already
    computed, oriented to the lines' ``polarity`` (``LineEvidence.gray``); for
    :data:`.EITHER_LINES` a line may be brighter or darker on both sides."""
    if image.ndim == 2 or is_grey(image) or polarity == EDGE_LINES:
        return list(lines)  # (an edge is no paint: its lines are all kept)
    contrast = LINE_SIDE_CONTRAST if contrast is None else contrast
    gray = smooth_luminance(image) if smoothed is None else smoothed
    if polarity != EITHER_LINES:
        return [ln for ln in lines if _painted(ln, gray, contrast)]
    turned = np.float32(255.0) - gray  # dark lines are the bright ones of the turned frame
    lab = cv2.GaussianBlur(cv2.cvtColor(image, cv2.COLOR_BGR2LAB).astype(np.float32), (0, 0), 1.0)
    return [ln for ln in lines if _painted(ln, gray, contrast) or _painted(ln, turned, contrast)
            or _off_the_edge(ln, lab, contrast)]


def _off_the_edge(ln: ImageLine, lab: np.ndarray, contrast: float) -> bool:
    """Whether a line's colour lies ``contrast`` (Lab units, 0-255 scale) or more off the
    segment between the colours on its two sides (the farthest of those 3, 6 and 9 px away,
    each a median over the line): across a step edge the colour passes from one side's to the
    other's, a painted line has its own. A dark line beside a darker band (a boundary line
    with a coloured out-of-bounds band) is neither brighter nor darker than both its sides,
    but off the edge between them. Sets the line's ``paint`` (1) when it is."""
    h, w = lab.shape[:2]
    p = ln.pixels
    if not len(p):
        return False

    def colour(q: np.ndarray) -> np.ndarray:
        q = np.clip(np.rint(q).astype(int), 0, [w - 1, h - 1])
        return np.median(lab[q[:, 1], q[:, 0]], axis=0)

    centre = colour(p)
    sides = [max((colour(p + sign * reach * ln.normal) for reach in (3.0, 6.0, 9.0)),
                 key=lambda c: float(np.linalg.norm(c - centre))) for sign in (1.0, -1.0)]
    a, b = sides
    ab = b - a
    t = float(np.clip((centre - a) @ ab / max(float(ab @ ab), 1e-9), 0.0, 1.0))
    if float(np.linalg.norm(centre - (a + t * ab))) < contrast:
        return False
    ln.paint = 1.0
    return True


def _painted(ln: ImageLine, gray: np.ndarray, contrast: float) -> bool:
    """:func:`painted_lines`' test of one line on (oriented) smoothed grey levels; sets the
    line's ``paint`` when it passes."""
    h, w = gray.shape
    p = ln.pixels
    if not len(p):
        return False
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
    if min(sides) < contrast:
        return False
    step = abs(surface[0] - surface[1])
    ln.paint = min(1.0, min(sides) / step) if step > 0 else 1.0
    return True


def lines_on_surface(lines: list[ImageLine], evidence: LineEvidence,
                     image: np.ndarray) -> list[ImageLine]:
    """The lines but those off the playing surface: in the margin its mask is grown by, farther
    than :data:`MAX_OUTSIDE_PX` outside it (the median of their pixels), with another colour
    than the surface's on a side (:data:`SIDE_CHROMA`). These are the edges and the lettering
    of the boards behind a far touchline; a court line there (a goal line in the thin strip of
    grass before the boards, which the mask's hull leaves out) has the surface on both sides.
    A grey frame keeps all its lines (no colour to tell)."""
    if image.ndim == 2 or is_grey(image) or not lines or not evidence.field.any():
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
