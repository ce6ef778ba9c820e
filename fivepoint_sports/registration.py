"""Which image lines are which court lines: a guided search over correspondences, then the camera
refined to sub-pixel accuracy against the line pixels.

Hypotheses pair two image lines of each direction family with two court lines of each model
direction (lines of constant y, lines of constant x): their four crossings give a homography.
Geometrically impossible ones are pruned before any image lookup: a mirrored view, a focal
length the orthogonality of r1 and r2 (principal point known, square pixels) cannot explain or
that is out of range, a camera below the ground, too far, or low over the court (nothing
stands on it; a cable camera flies high). The rest are scored by how well the
projected model explains the line pixels (samples on every court line, straight or curved, near a
line pixel count for; samples on the playing surface far from any line pixel count against).
The best few are refined: model samples are projected, the ridge's maximum is found along each
projected line's normal, and the camera (f, R, C) is adjusted by Levenberg-Marquardt on those
point-to-line distances, with a shrinking search range and robust weights.

References: Farin et al., SPIE 2004 (line-correspondence search); Homayounfar et al., CVPR 2017
(the evaluation on WorldCup 2014).
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Sequence
from dataclasses import dataclass

import cv2
import numpy as np

from .calibration import camera_from_homography
from .camera import Camera
from .courts import Court, CourtLine
from .detection import ImageEllipse, ImageLine, LineEvidence, ellipse_pixels
from .errors import DegenerateConfigurationError
from .geometry import homographies_from_four
from .refinement import refine_point_to_line

#: image lines per family that enter the search (the most supported), at least and at most
LINES_PER_FAMILY = 5
MAX_LINES_PER_FAMILY = 8
#: hypotheses the search may make before pruning
HYPOTHESIS_BUDGET = 80_000
#: plausible focal lengths, in image widths
FOCAL_RANGE = (0.25, 20.0)
#: plausible camera heights (m) and distances from the court centre (in court lengths)
HEIGHT_RANGE = (0.5, 120.0)
MAX_DISTANCE = 4.0
#: nothing stands on the court: a camera above it (within this margin, m, of its outline) flies,
#: higher than OVER_COURT_MIN_HEIGHT court lengths (a cable camera). WC14's 70 cameras stand
#: 14-67 m outside a touchline; two wrong fits stood on the pitch (172 under gamma 0.9 at
#: 1.6 m, 182 under a 1 px blur 15 m above it)
OVER_COURT_MARGIN_M = 1.0
OVER_COURT_MIN_HEIGHT = 0.25
#: plausible roll (deg): broadcast cameras keep the horizon nearly level
MAX_ROLL_DEG = 20.0
#: a sample counts as explained within this many pixels of a line pixel, as missed beyond twice
MATCH_PX = 3.0
#: what a projected line length with no line pixel near it costs, against one that has one
MISS_PENALTY = 1.0
#: a sample of a court line earns for at most this much image length (px), per full sample it
#: stands for
MAX_SAMPLE_PX = 8.0
#: what a detected line pixel the court leaves unexplained costs, against a matched pixel of
#: projected line
UNEXPLAINED_PENALTY = 0.5
#: how strongly a low surface agreement discounts a hypothesis
AGREEMENT_POWER = 2.0
#: the surroundings counted as court in :func:`surface_agreement`, in court sizes
AGREEMENT_MARGIN = 0.6
#: hypotheses kept from the coarse line score for the surface agreement
AGREEMENT_KEEP = 2000
#: hypotheses kept from the coarse scoring for the full one
COARSE_KEEP = 64
#: hypotheses beyond this many are first scored on every 24th model sample, and the best kept
SPARSE_KEEP = 4000
#: circles and arcs smaller than this (m) give no hypotheses (corner arcs, spots)
CIRCLE_MIN_RADIUS = 3.0
#: hypotheses from a circle refined besides the best ``top_k`` of all (WC14: ~60 -> 62-64 of
#: 70 calibrated; the soccer camera behind a goal needs its 7th best; ~8 ms a refinement)
CIRCLE_REFINE = 8
#: hypotheses mapping the court's corners this close (px) are refined once
DISTINCT_PX = 4.0
#: search half-widths (px) of the successive line refinements
REFINE_SCHEDULE = (24.0, 12.0, 6.0, 3.0)
#: Levenberg-Marquardt iterations at each search but the last
REFINE_COARSE_ITERATIONS = 4
#: the best hypotheses by score that take the refinement's first level before the best
#: ``top_k`` of them are chosen to go on (on WC14 and seven re-encoded, noisier, lighter,
#: darker or blurred versions of it, 560 frames: IoU_part mean 91.96 -> 92.49 % at 8, 92.31 at
#: 6, 92.12 at 12; VNL: 10 of the 12 wrong fits put right, one made; 5-10 ms a frame)
PRESCREEN_K = 8
#: the matching's two-sided test, in its searches wider than TWO_SIDED_ABOVE_PX (all but the
#: last, converging one, and the final matches): a ridge that is not this many grey levels
#: brighter than the surface on both sides (a step edge: the foot of the boards behind a far
#: touchline) counts ONE_SIDED_WEIGHT of itself. On WC14 and its 7 perturbed versions (IoU_part
#: / IoU_whole mean %): no test 95.81 / 85.72; this 96.05 / 87.03 (wider than 6 px only: 96.03
#: / 86.86). In every search, weight 0 gave 95.92 / 86.98 and 0.3 96.06 / 87.07, but the last
#: search's test cost the renders of indoor courts (5 seeds, focal median: volleyball 0.30 ->
#: 0.45 %, basketball 0.17 -> 0.21 %; without it there, 0.32 % and 0.16 %). Not in grey frames:
#: VNL's points within 8 px went 203 -> 193 of 206 with it
PEAK_SIDE_CONTRAST = 2.0
#: ... what such a ridge counts of itself (it must still reach the match's ridge floor so)
ONE_SIDED_WEIGHT = 0.3
#: ... in searches wider than this (px): the refinement's last level and the final matches keep
#: the plain ridge
TWO_SIDED_ABOVE_PX = 3.0
#: the chosen hypotheses are also refined from where they stand with these searches only (WC14
#: and its 7 perturbed versions, IoU_part / IoU_whole mean %: 96.05 / 87.03 -> 96.16 / 87.65,
#: focal median 3.89 -> 3.69 %; 20-30 ms a frame). Without OVER_COURT_MIN_HEIGHT, a
#: narrow start of 182 under noise kept a camera on the touchline with the families swapped
NARROW_SCHEDULE: tuple[float, ...] = (6.0, 3.0)


@dataclass(frozen=True)
class ModelLines:
    """The court's straight lines by direction, and samples along every line for scoring.

    ``y_levels``: y of the lines along X; ``x_levels``: x of the lines along Y; ``samples``:
    (S, 3) points on the lines (every ``step`` m); ``tangents``: (S, 3) unit directions there;
    ``line_index``: (S,) which court line each sample lies on; ``thinning``: every how many
    of the full samples these are (see :func:`_coarse`).
    """

    y_levels: np.ndarray
    x_levels: np.ndarray
    samples: np.ndarray
    tangents: np.ndarray
    line_index: np.ndarray
    thinning: int = 1


def model_lines(court: Court, step: float = 0.5) -> ModelLines:
    """Levels of the court's straight lines and samples on all its lines."""
    ys, xs = set(), set()
    pts, tans, idx = [], [], []
    for k, line in enumerate(court.lines):
        poly = line.sample(step)
        if len(poly) < 2:
            continue
        if line.kind == "segment":
            d = line.end - line.start
            if abs(d[1]) < 1e-9 * max(abs(d[0]), 1.0):
                ys.add(round(float(line.start[1]), 4))
            elif abs(d[0]) < 1e-9 * max(abs(d[1]), 1.0):
                xs.add(round(float(line.start[0]), 4))
        t = np.gradient(poly, axis=0)
        t /= np.linalg.norm(t, axis=1, keepdims=True) + 1e-12
        pts.append(poly)
        tans.append(t)
        idx.append(np.full(len(poly), k))
    return ModelLines(np.array(sorted(ys)), np.array(sorted(xs)), np.vstack(pts),
                      np.vstack(tans), np.concatenate(idx))


def lines_per_family(model: ModelLines) -> int:
    """How many of each family's lines enter the search: as many as keep the hypotheses within
    :data:`HYPOTHESIS_BUDGET` (courts with few lines can afford more distractors)."""
    ny, nx = max(len(model.y_levels), 2), max(len(model.x_levels), 2)
    per_quad = ny * (ny - 1) * nx * (nx - 1) / 2  # two assignments, a quarter kept
    for n in range(MAX_LINES_PER_FAMILY, LINES_PER_FAMILY, -1):
        if (n * (n - 1) / 2) ** 2 * per_quad <= HYPOTHESIS_BUDGET:
            return n
    return LINES_PER_FAMILY


def _order_family(lines: list[ImageLine], n: int = 0) -> list[ImageLine]:
    """The most supported lines of a family, sorted across the family's direction."""
    top = sorted(lines, key=lambda ln: -ln.support)[:n or LINES_PER_FAMILY]
    if not top:
        return []
    ref = top[0].normal
    return sorted(top, key=lambda ln: float(ln.midpoint @ ref))


def _crossings(a: list[ImageLine], b: list[ImageLine]) -> np.ndarray:
    """(len(a), len(b), 2) image crossings of every line of a with every line of b."""
    out = np.full((len(a), len(b), 2), np.nan)
    for i, la in enumerate(a):
        for j, lb in enumerate(b):
            p = np.cross(la.homogeneous, lb.homogeneous)
            if abs(p[2]) > 1e-12:
                out[i, j] = p[:2] / p[2]
    return out


def _signed_area(quad: np.ndarray) -> np.ndarray:
    """Twice the signed area of (K, 4, 2) quadrilaterals."""
    x, y = quad[..., 0], quad[..., 1]
    return np.sum(x * np.roll(y, -1, axis=-1) - np.roll(x, -1, axis=-1) * y, axis=-1)


def enumerate_hypotheses(fam_a: list[ImageLine], fam_b: list[ImageLine],
                         model: ModelLines) -> np.ndarray:
    """Homographies (K, 3, 3) of every assignment of two lines of each image family to two
    court lines of each direction, in either order, either family to either direction; mirrored
    views and one of each pair of half-turn twins are left out before any homography is made."""
    n = lines_per_family(model)
    a, b = _order_family(fam_a, n), _order_family(fam_b, n)
    lev_y, lev_x = model.y_levels, model.x_levels
    if len(a) < 2 or len(b) < 2 or len(lev_y) < 2 or len(lev_x) < 2:
        return np.zeros((0, 3, 3))
    # court quadrilaterals: level pair (y0, y1) of the lines of constant y, (x0, x1) of constant
    # x; crossing (i, j) of image lines is the court point (x of line j, y of line i)
    ly = np.array(list(itertools.permutations(range(len(lev_y)), 2)))
    lx = np.array(list(itertools.permutations(range(len(lev_x)), 2)))
    y0, y1 = lev_y[ly[:, 0]][:, None], lev_y[ly[:, 1]][:, None]
    x0, x1 = lev_x[lx[:, 0]][None, :], lev_x[lx[:, 1]][None, :]
    shape = (len(ly), len(lx))
    world = np.stack([np.stack(np.broadcast_arrays(x0, y0), -1),
                      np.stack(np.broadcast_arrays(x1, y0), -1),
                      np.stack(np.broadcast_arrays(x1, y1), -1),
                      np.stack(np.broadcast_arrays(x0, y1), -1)], axis=2).reshape(-1, 4, 2)
    world_area = _signed_area(world)
    # the court is symmetric under a half turn (x, y -> -x, -y): keep one of each twin pair
    ky = np.broadcast_to(y0 + y1, shape).ravel()
    kx = np.broadcast_to(x0 + x1, shape).ravel()
    canonical = (ky < -1e-9) | ((np.abs(ky) <= 1e-9) & (kx <= 1e-9))
    Hs = []
    for first, second in ((a, b), (b, a)):
        cross = _crossings(first, second)
        pi = np.array(list(itertools.combinations(range(len(first)), 2)))
        pj = np.array(list(itertools.combinations(range(len(second)), 2)))
        i0, i1 = pi[:, 0][:, None], pi[:, 1][:, None]
        j0, j1 = pj[:, 0][None, :], pj[:, 1][None, :]
        img = np.stack([cross[i0, j0], cross[i0, j1], cross[i1, j1], cross[i1, j0]],
                       axis=2).reshape(-1, 4, 2)
        valid = np.isfinite(img).all(axis=(1, 2))
        img, img_area = img[valid], _signed_area(img[valid])
        # a camera above the court sees it mirrored: the quadrilaterals turn opposite ways
        gi, gw = np.nonzero((img_area[:, None] * world_area[None, :] < 0) & canonical[None, :])
        if len(gi):
            Hs.append(homographies_from_four(world, img, (gw, gi)))
    return np.concatenate(Hs) if Hs else np.zeros((0, 3, 3))


def _line_conic(P: np.ndarray, D: np.ndarray, C: np.ndarray) -> list[np.ndarray]:
    """Points P + t D on a conic C (0, 1 or 2 of them)."""
    Ph, Dh = np.append(P, 1.0), np.append(D, 0.0)
    a, b, c = Dh @ C @ Dh, 2 * Ph @ C @ Dh, Ph @ C @ Ph
    disc = b * b - 4 * a * c
    if abs(a) < 1e-18 or disc < 0:
        return []
    r = math.sqrt(disc)
    return [P + D * (-b - r) / (2 * a), P + D * (-b + r) / (2 * a)]


def _lines_conic(lines: np.ndarray, C: np.ndarray) -> np.ndarray:
    """(..., 2, 2) the two points where each homogeneous line (..., 3) meets the conic C;
    NaN where it misses."""
    n2 = lines[..., 0] ** 2 + lines[..., 1] ** 2
    D = np.stack([-lines[..., 1], lines[..., 0]], -1) / np.sqrt(n2)[..., None]
    P = -lines[..., 2:3] * lines[..., :2] / n2[..., None]
    Ph = np.concatenate([P, np.ones(P.shape[:-1] + (1,))], -1)
    Dh = np.concatenate([D, np.zeros(D.shape[:-1] + (1,))], -1)
    a = np.einsum("...i,ij,...j->...", Dh, C, Dh)
    b = 2 * np.einsum("...i,ij,...j->...", Ph, C, Dh)
    c = np.einsum("...i,ij,...j->...", Ph, C, Ph)
    root = np.sqrt(np.where(b * b - 4 * a * c >= 0, b * b - 4 * a * c, np.nan))
    t = np.stack([(-b - root) / (2 * a), (-b + root) / (2 * a)], -1)  # (..., 2)
    return P[..., None, :] + t[..., None] * D[..., None, :]


def _point_direction(l: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """A point on the homogeneous line l and its unit direction."""
    n2 = l[0] ** 2 + l[1] ** 2
    D = np.array([-l[1], l[0]]) / math.sqrt(n2)
    return -l[2] * np.array([l[0], l[1]]) / n2, D


def circle_hypotheses(ellipse: ImageEllipse, fam_a: list[ImageLine], fam_b: list[ImageLine],
                      court: Court, model: ModelLines) -> np.ndarray:
    """Homographies from a court circle (or arc) seen as an ellipse, a court line of constant x
    that crosses it at painted points (a chord: a diameter such as the halfway line, or the
    penalty area's front that the penalty arc ends on) and one more line.

    The chord x = x0 meets the ellipse in the images of (x0, yc +- h), h^2 = r^2 - (x0 - xc)^2.
    A line of the other direction (e.g. a touchline) crosses it at a third known point, which
    fixes the projective map along it (a cross-ratio) and so the vanishing point of its
    direction; a line parallel to it (another line of constant x) meets it at that vanishing
    point directly. The point's polar line is the diameter y = yc, which meets the ellipse in
    the images of (xc +- r, yc): four points, no three collinear. Every assignment is returned,
    to be pruned and scored like the line hypotheses.
    """
    C = ellipse.conic / np.abs(ellipse.conic).max()
    chords = circle_chords(court, model)
    if not chords:
        return np.zeros((0, 3, 3))
    crossing_rows, parallel_rows = [], []  # the image side, per chord line
    for chord_family, other_family in ((fam_a, fam_b), (fam_b, fam_a)):
        lines, others = _order_family(chord_family), _order_family(other_family)
        for ld in lines:
            P, D = _point_direction(ld.homogeneous)
            ends = _line_conic(P, D, C)
            if len(ends) != 2:
                continue
            head = [*P, *D, *ends[0], *ends[1]]
            s_ends = [float((ends[0] - P) @ D), float((ends[1] - P) @ D)]
            for lt in others:
                p3 = np.cross(ld.homogeneous, lt.homogeneous)
                if abs(p3[2]) > 1e-12:
                    crossing_rows.append(head + s_ends + [float((p3[:2] / p3[2] - P) @ D)])
            parallel_rows += [head + list(np.cross(ld.homogeneous, lp.homogeneous))
                              for lp in lines if lp is not ld]
    imgs, worlds = [], []
    if crossing_rows:
        # court side: (chord, other line y3, order of the chord's ends)
        cr = np.array([(*ch, y3, sign) for ch in chords for y3 in model.y_levels
                       if abs(y3 - ch[1]) > ch[4] + 1e-6 for sign in (1.0, -1.0)])[None]
        ir = np.array(crossing_rows)[:, None, :]
        P, D = ir[..., 0:2], ir[..., 2:4]
        s1, s2, s3 = ir[..., 8], ir[..., 9], ir[..., 10]
        yc, d, y3, sign = cr[..., 1], cr[..., 4], cr[..., 5], cr[..., 6]
        y1, y2 = yc + sign * d, yc - sign * d
        with np.errstate(all="ignore"):
            # the vanishing point from the cross-ratio (y1, y2; y3, inf) = (s1, s2; s3, s_inf)
            k = (y3 - y1) / (y3 - y2) * (s3 - s2) / (s3 - s1)
            vp = np.concatenate([(1 - k)[..., None] * P + (s2 - k * s1)[..., None] * D,
                                 (1 - k)[..., None]], axis=-1)
        _circle_quads(C, vp, ir[..., 4:6], ir[..., 6:8], cr[..., :5], sign, imgs, worlds)
    if parallel_rows:
        cr = np.array([(*ch, sign) for ch in chords for sign in (1.0, -1.0)])[None]
        ir = np.array(parallel_rows)[:, None, :]
        vp = np.broadcast_to(ir[..., 8:11], (ir.shape[0], cr.shape[1], 3))
        _circle_quads(C, vp, ir[..., 4:6], ir[..., 6:8], cr[..., :5], cr[..., 5], imgs, worlds)
    if not imgs:
        return np.zeros((0, 3, 3))
    return homographies_from_four(np.concatenate(worlds), np.concatenate(imgs))


def _circle_quads(C: np.ndarray, vp: np.ndarray, e0: np.ndarray, e1: np.ndarray,
                  chord: np.ndarray, sign: np.ndarray, imgs: list, worlds: list) -> None:
    """The four-point sets of :func:`circle_hypotheses`: for vanishing points ``vp`` (M, Q, 3)
    of chord lines whose ellipse crossings are e0, e1 (M, 1, 2), the court chords (1, Q, 5:
    xc, yc, r, x0, h) with the order of their ends ``sign`` (1, Q); appended to imgs, worlds."""
    xc, yc, r, x0, h = (chord[..., i] for i in range(5))
    with np.errstate(all="ignore"):
        sides = _lines_conic(vp @ C.T, C)  # the polar, the diameter y = yc: (M, Q, 2, 2)
    shape = sides.shape[:2] + (2,)
    img = np.stack([np.broadcast_to(e0, shape), sides[..., 0, :], np.broadcast_to(e1, shape),
                    sides[..., 1, :]], axis=2).reshape(-1, 4, 2)
    finite = np.isfinite(img).all(axis=(1, 2))
    with np.errstate(invalid="ignore"):
        img_area = _signed_area(img)
    for flip in (1.0, -1.0):
        world = np.stack([np.stack([x0, yc + sign * h], -1), np.stack([xc + flip * r, yc], -1),
                          np.stack([x0, yc - sign * h], -1), np.stack([xc - flip * r, yc], -1)],
                         axis=2)
        world = np.broadcast_to(world, shape[:2] + (4, 2)).reshape(-1, 4, 2)
        with np.errstate(invalid="ignore"):
            keep = finite & (img_area * _signed_area(world) < 0)
        imgs.append(img[keep])
        worlds.append(world[keep])


def circle_chords(court: Court, model: ModelLines) -> list[tuple[float, ...]]:
    """The (xc, yc, r, x0, h) of every court circle or arc (of radius at least
    :data:`CIRCLE_MIN_RADIUS`) and court line x = x0 that meets it at painted points (half-chord
    h): what :func:`circle_hypotheses` can use; empty when the court has none, and then its
    ellipse need not be looked for."""
    return [(float(c.centre[0]), float(c.centre[1]), float(c.radius), x0,
             math.sqrt(max(float(c.radius) ** 2 - (x0 - float(c.centre[0])) ** 2, 0.0)))
            for c in court.lines if c.kind in ("circle", "arc")
            and c.radius >= CIRCLE_MIN_RADIUS for x0 in _chords(c, model.x_levels)]


def _chords(circle: CourtLine, x_levels: np.ndarray) -> list[float]:
    """The court lines of constant x (their x) that meet a circle at painted points: a circle's
    diameter, and the line an arc's two ends lie on (a penalty arc's penalty-area front)."""
    xc, r = float(circle.centre[0]), float(circle.radius)
    if circle.kind == "circle":
        wanted = xc
    else:
        ends = xc + r * np.cos(np.radians([circle.start_deg, circle.end_deg]))
        if abs(ends[0] - ends[1]) > 1e-6:
            return []
        wanted = float(ends.mean())
    return [float(x) for x in x_levels if abs(x - wanted) < 1e-6]


def _det3(M: np.ndarray) -> np.ndarray:
    """Determinants of (K, 3, 3) matrices, written out (``np.linalg.det`` factorises each)."""
    return (M[:, 0, 0] * (M[:, 1, 1] * M[:, 2, 2] - M[:, 1, 2] * M[:, 2, 1])
            - M[:, 0, 1] * (M[:, 1, 0] * M[:, 2, 2] - M[:, 1, 2] * M[:, 2, 0])
            + M[:, 0, 2] * (M[:, 1, 0] * M[:, 2, 1] - M[:, 1, 1] * M[:, 2, 0]))


def plausible(Hs: np.ndarray, principal_point: np.ndarray, image_size: tuple[int, int],
              court: Court, consistency: float = 0.5) -> np.ndarray:
    """Mask of homographies a broadcast camera can produce (see the module docstring).

    Vectorised version of the algebraic focal equations of
    :func:`fivepoint_sports.calibration.camera_from_homography`: both (r1 . r2 = 0 and
    |r1| = |r2|) must agree on 1/f^2 within ``consistency`` (relative), the focal be in
    :data:`FOCAL_RANGE` and the camera above the ground within the height and distance ranges,
    and off the court unless it flies high over it (:data:`OVER_COURT_MIN_HEIGHT`).
    """
    w, h = image_size
    scale = float(max(principal_point.max(), 1.0))
    ok = np.zeros(len(Hs), bool)
    # B = T Hs with T the image normalisation (translate by the principal point, scale), as
    # nine contiguous (K,) arrays B[i][j]; the camera centre only for those with a focal length
    H = np.ascontiguousarray(np.moveaxis(Hs, 0, -1))  # (3, 3, K)
    B = np.empty_like(H)
    B[0] = (H[0] - principal_point[0] * H[2]) / scale
    B[1] = (H[1] - principal_point[1] * H[2]) / scale
    B[2] = H[2]
    B /= np.sqrt(np.sum(B * B, axis=(0, 1)))
    (b10, b20, b30), (b11, b21, b31), (b12, b22, b32) = B
    a1 = b10 * b20 + b11 * b21
    c1 = b12 * b22
    a2 = b10 ** 2 + b11 ** 2 - b20 ** 2 - b21 ** 2
    c2 = b12 ** 2 - b22 ** 2
    with np.errstate(all="ignore"):
        inv_f2 = -(a1 * c1 + a2 * c2) / (a1 * a1 + a2 * a2)
        resid = np.hypot(a1 * inv_f2 + c1, a2 * inv_f2 + c2)
        size = np.hypot(np.hypot(a1 * inv_f2, c1), np.hypot(a2 * inv_f2, c2))
        f = 1.0 / np.sqrt(inv_f2)  # normalised units
        focal_px = f * scale
        good = (inv_f2 > 0) & (resid <= consistency * size) & np.isfinite(f)
        good &= (focal_px >= FOCAL_RANGE[0] * w) & (focal_px <= FOCAL_RANGE[1] * w)
        good &= _det3(Hs) < 0  # a camera above the court sees it mirrored (y down)
        k = np.flatnonzero(good)
        b1 = B[:, 0, k]
        b2 = B[:, 1, k]
        b3 = B[:, 2, k]
        f = f[k]
        # camera centre: t = K^-1 b3 / |K^-1 b1|, C = -R^T t; its height is -r3 . t
        r1 = np.stack([b1[0] / f, b1[1] / f, b1[2]], -1)
        r2 = np.stack([b2[0] / f, b2[1] / f, b2[2]], -1)
        lam = 0.5 * (np.linalg.norm(r1, axis=1) + np.linalg.norm(r2, axis=1))
        r1, r2 = r1 / lam[:, None], r2 / lam[:, None]
        t = np.stack([b3[0] / f, b3[1] / f, b3[2]], -1) / lam[:, None]
        r3 = np.cross(r1, r2)
        height = -np.sum(r3 * t, axis=1)
        ground = -(r1 * t).sum(axis=1), -(r2 * t).sum(axis=1)
        dist = np.hypot(*ground)
        seen = (t[:, 2] > 0) & (height >= HEIGHT_RANGE[0]) & (height <= HEIGHT_RANGE[1])
        seen &= dist <= MAX_DISTANCE * max(court.length, court.width)
        over = ((np.abs(ground[0]) < court.half_length + OVER_COURT_MARGIN_M) &
                (np.abs(ground[1]) < court.half_width + OVER_COURT_MARGIN_M))
        seen &= ~over | (height >= OVER_COURT_MIN_HEIGHT * court.length)
        # a broadcast camera looks down at the court with a nearly level horizon:
        # world up in camera axes is r3 = (sin p sin r, -sin p cos r, -cos p)
        roll = np.degrees(np.arctan2(r3[:, 0], -r3[:, 1]))
        seen &= (np.abs(roll) <= MAX_ROLL_DEG) & (r3[:, 2] < 0)
    ok[k[seen]] = True
    return ok


def surface_agreement(Hs: np.ndarray, evidence: LineEvidence, court: Court,
                      grid: int = 9) -> np.ndarray:
    """Fraction of the playing-surface mask (on a coarse grid of image points) that each
    homography maps onto the court or its surroundings (a quarter of the court's size around
    it): a hypothesis that squeezes the court into a corner of the surface scores low."""
    h, w = evidence.shape
    gu, gv = np.meshgrid(np.linspace(0, w - 1, grid * w // max(h, 1)), np.linspace(0, h - 1, grid))
    pts = np.column_stack([gu.ravel(), gv.ravel()])
    on_field = evidence.field[pts[:, 1].astype(int), pts[:, 0].astype(int)]
    pts = pts[on_field]
    if not len(pts):
        return np.ones(len(Hs))
    margin = AGREEMENT_MARGIN * max(court.length, court.width)
    half = np.array([court.length / 2 + margin, court.width / 2 + margin])
    ph = np.column_stack([pts, np.ones(len(pts))])
    with np.errstate(all="ignore"):
        # the rows of every inverse times the grid: one matrix product, (K, 3, S)
        G = (np.linalg.inv(Hs).reshape(-1, 3) @ ph.T).reshape(len(Hs), 3, len(pts))
        # behind the camera: the ground point's w under H has the opposite sign
        w = Hs[:, 2, 0, None] * G[:, 0] + Hs[:, 2, 1, None] * G[:, 1] + Hs[:, 2, 2, None] * G[:, 2]
        ahead = w * G[:, 2] > 0
        inside = ahead & (np.abs(G[:, 0] / G[:, 2]) <= half[0]) & \
            (np.abs(G[:, 1] / G[:, 2]) <= half[1])
    return inside.mean(axis=1)


def agreement_factor(agreement: np.ndarray) -> np.ndarray:
    """How the surface agreement scales a line score: ``agreement ** AGREEMENT_POWER``."""
    return agreement ** AGREEMENT_POWER


def agreed(scores: np.ndarray, agreement: np.ndarray) -> np.ndarray:
    """Line scores weighed by the surface agreement (:func:`agreement_factor`): a positive score
    shrinks with a poor agreement and a negative one grows more negative (a product alone would
    lift it towards 0)."""
    f = agreement_factor(agreement)
    return np.where(scores >= 0, scores * f, scores * (2.0 - f))


def line_gain(evidence: LineEvidence) -> np.ndarray:
    """What a unit of projected court line earns at each pixel (flattened, float32): up to 1
    near a line pixel, less :data:`MISS_PENALTY` on the surface farther than twice
    :data:`MATCH_PX` from every one; one look-up per sample in :func:`score_hypotheses`."""
    d = evidence.distance.ravel()
    gain = np.clip(1.0 - d / np.float32(MATCH_PX), 0.0, 1.0)
    gain[(d > 2 * MATCH_PX) & evidence.field.ravel()] -= np.float32(MISS_PENALTY)
    return gain.astype(np.float32, copy=False)


def score_hypotheses(Hs: np.ndarray, evidence: LineEvidence, model: ModelLines,
                     chunk: int = 512, gain: np.ndarray | None = None) -> np.ndarray:
    """How well each homography's projected court explains the line pixels (higher is better):
    the image length (px) of projected court lines within :data:`MATCH_PX` of a line pixel
    (closer counts more), less :data:`MISS_PENALTY` times the length on the playing surface
    farther than twice that.
    Each sample stands for the image length of its stretch of line (at most
    :data:`MAX_SAMPLE_PX` per full sample it stands for), so that a hypothesis that crowds the
    court into a small patch of line pixels earns nothing for it.
    ``gain``: :func:`line_gain` of the evidence, when already at hand."""
    h, w = evidence.shape
    step = np.linalg.norm(np.diff(model.samples[:2, :2], axis=0)) if len(model.samples) > 1 \
        else 0.5
    Xh = np.column_stack([model.samples[:, :2], np.ones(len(model.samples))])
    Xt = np.column_stack([model.samples[:, :2] + step * model.tangents[:, :2],
                          np.ones(len(model.samples))])
    scores = np.empty(len(Hs))
    # a thinned sample stands for as many full ones: its cap too, or a coarse score would
    # favour courts crowded into a small patch (whose samples stay under the cap) over the
    # court at its size
    cap = MAX_SAMPLE_PX * model.thinning
    gain = line_gain(evidence) if gain is None else gain
    Xh, Xt = Xh.T.astype(np.float32), Xt.T.astype(np.float32)
    for s in range(0, len(Hs), chunk):
        # the rows of all K homographies times the samples: one matrix product, (K, 3, S)
        Hk = Hs[s:s + chunk].astype(np.float32).reshape(-1, 3)
        P = (Hk @ Xh).reshape(-1, 3, Xh.shape[1])
        Q = (Hk @ Xt).reshape(P.shape)
        with np.errstate(all="ignore"):
            u = P[:, 0] / P[:, 2]
            v = P[:, 1] / P[:, 2]
            length = np.hypot(Q[:, 0] / Q[:, 2] - u, Q[:, 1] / Q[:, 2] - v)
            inside = (P[:, 2] > 0) & (Q[:, 2] > 0) & (u >= 0) & (u <= w - 1) & \
                (v >= 0) & (v <= h - 1)
            length = np.where(inside, np.minimum(length, cap), 0.0)
            index = np.where(inside, v.astype(np.int32) * w + u.astype(np.int32), 0)
        scores[s:s + chunk] = np.sum(gain[index] * length, axis=1)
    return scores


@dataclass
class LineMatches:
    """Model samples matched to the image by the last refinement: world points (M, 3), image
    points (M, 2), image normals (M, 2), the court line of each (M,), and the count of samples
    that were in view."""

    world: np.ndarray
    image: np.ndarray
    normals: np.ndarray
    line_index: np.ndarray
    in_view: int


def project_samples(camera: Camera, model: ModelLines, shape: tuple[int, int], reach: int,
                    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The model samples in view (``reach`` px inside the image), thinned to one per 3 px of
    image: their indices, image points (K, 2) and unit normals (K, 2) of the projected lines."""
    h, w = shape
    uv = camera.project(model.samples)
    tangent = camera.project(model.samples + 0.05 * model.tangents) - uv
    tangent /= np.linalg.norm(tangent, axis=1, keepdims=True) + 1e-12
    normal = np.column_stack([-tangent[:, 1], tangent[:, 0]])
    inside = np.isfinite(uv).all(axis=1) & np.isfinite(normal).all(axis=1)
    inside &= (uv[:, 0] >= reach + 1) & (uv[:, 0] <= w - reach - 2) & \
        (uv[:, 1] >= reach + 1) & (uv[:, 1] <= h - reach - 2)
    idx = np.flatnonzero(inside)
    if len(idx):  # far lines are oversampled in the image
        keyed = np.round(uv[idx] / 3.0).astype(np.int64)
        _, first = np.unique(keyed[:, 0] * 100003 + keyed[:, 1], return_index=True)
        idx = idx[np.sort(first)]
    return idx, uv[idx], normal[idx]


def across(image: np.ndarray, uv: np.ndarray, normal: np.ndarray, reach: int) -> np.ndarray:
    """(K, 2 reach + 1) profiles of ``image`` along the normals, offsets -reach..reach px."""
    if not len(uv):
        return np.zeros((0, 2 * reach + 1), np.float32)
    offsets = np.arange(-reach, reach + 1, dtype=np.float32)
    pu = (uv[:, 0, None] + offsets[None, :] * normal[:, 0, None]).astype(np.float32)
    pv = (uv[:, 1, None] + offsets[None, :] * normal[:, 1, None]).astype(np.float32)
    return cv2.remap(image.astype(np.float32, copy=False), pu, pv, cv2.INTER_LINEAR,
                     borderMode=cv2.BORDER_REPLICATE)


def profile_peaks(profile: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Offset (px from the centre, sub-pixel by a parabola through the best three), height and
    whether the peak is interior, for each row of (K, 2 m + 1) profiles."""
    rows = np.arange(len(profile))
    last = profile.shape[1] - 1
    if not len(profile):
        empty = np.zeros(0)
        return empty, empty, np.zeros(0, bool)
    k = np.argmax(profile, axis=1)
    peak = profile[rows, k]
    kk = np.clip(k, 1, last - 1)
    y0, y1, y2 = profile[rows, kk - 1], profile[rows, kk], profile[rows, kk + 1]
    denom = y0 - 2 * y1 + y2
    with np.errstate(all="ignore"):
        sub = np.where(denom < 0, 0.5 * (y0 - y2) / denom, 0.0)
    interior = (k > 0) & (k < last)
    offset = np.where(interior, kk + np.clip(sub, -0.5, 0.5), k) - last / 2.0
    return offset, peak, interior


def brighter_on_both_sides(gray: np.ndarray, uv: np.ndarray, normal: np.ndarray, reach: int,
                           contrast: float = PEAK_SIDE_CONTRAST) -> np.ndarray:
    """(K, 2 reach + 1) whether each offset along the normals is ``contrast`` grey levels
    brighter than the surface on both sides: on each side than the darkest of ``gray`` 3, 6 and
    9 px away (a wide line's own pixels are not its side). A painted line is, a step edge (the
    boards' foot, a shadow's edge) is not; :func:`~fivepoint_sports.detection.painted_lines`
    tests whole lines so."""
    far = 9
    g = across(gray, uv, normal, reach + far)
    centre = g[:, far:g.shape[1] - far]
    sides = [np.max([centre - g[:, far + s * r:g.shape[1] - far + s * r] for r in (3, 6, 9)],
                    axis=0) for s in (1, -1)]
    return np.minimum(*sides) >= contrast


def match_samples(camera: Camera, evidence: LineEvidence, model: ModelLines,
                  search_px: float, min_ridge: float) -> LineMatches:
    """Project the model's samples and find, along each projected line's normal within
    ``search_px``, the ridge's maximum. In a colour frame's wide searches (above
    :data:`TWO_SIDED_ABOVE_PX`) the ridge where it is not brighter than the surface on both
    sides counts :data:`ONE_SIDED_WEIGHT` of itself: a step edge beside a faint line must not
    draw the line to it; the last, narrow search, which starts on the line, keeps the plain
    ridge."""
    m = int(math.ceil(search_px))
    idx, uv, normal = project_samples(camera, model, evidence.shape, m)
    profile = across(evidence.ridge, uv, normal, m)
    if evidence.gray is not None and search_px > TWO_SIDED_ABOVE_PX:
        profile = np.where(brighter_on_both_sides(evidence.gray, uv, normal, m), profile,
                           ONE_SIDED_WEIGHT * profile)
    offset, peak, interior = profile_peaks(profile)
    ok = interior & (peak >= min_ridge)
    found = uv + offset[:, None] * normal
    return LineMatches(model.samples[idx[ok]], found[ok], normal[ok], model.line_index[idx[ok]],
                       int(len(idx)))


def refine_camera_to_lines(camera: Camera, evidence: LineEvidence, model: ModelLines,
                           min_ridge: float, schedule: tuple[float, ...] = REFINE_SCHEDULE,
                           ) -> tuple[Camera, LineMatches]:
    """Sub-pixel camera from the line pixels: match, adjust, shrink the search, repeat."""
    camera, _ = _refine_levels(camera, evidence, model, min_ridge, schedule)
    matches = match_samples(camera, evidence, model, schedule[-1], min_ridge)
    return camera, matches


def _refine_levels(camera: Camera, evidence: LineEvidence, model: ModelLines, min_ridge: float,
                   schedule: tuple[float, ...], converge: bool = True) -> tuple[Camera, bool]:
    """The levels of :func:`refine_camera_to_lines` (the last one converging, if ``converge``)
    and whether every level ran (none ran out of matches or failed)."""
    for level, search in enumerate(schedule):
        matches = match_samples(camera, evidence, model, search, min_ridge)
        if len(matches.world) < 8:
            return camera, False
        # the wide searches only bring the camera near; the last one converges
        iterations = 10 if converge and level == len(schedule) - 1 else \
            REFINE_COARSE_ITERATIONS
        try:
            camera = refine_point_to_line(camera, matches.world, matches.image, matches.normals,
                                          huber_px=1.5, max_iterations=iterations)
        except (DegenerateConfigurationError, ValueError, np.linalg.LinAlgError):
            return camera, False
    return camera, True


@dataclass
class Registration:
    """The court found in a frame: the camera (in the frame CONVENTIONS.md reports), its score
    and the matched line samples (in that frame too), and how many hypotheses the search made
    and found plausible."""

    camera: Camera
    score: float
    matches: LineMatches
    hypotheses: int
    plausible: int


def register_court(evidence: LineEvidence, families: tuple[list[ImageLine], list[ImageLine]],
                   court: Court, principal_point: np.ndarray, model: ModelLines | None = None,
                   top_k: int = 4, ellipses: Sequence[ImageEllipse] = ()) -> list[Registration]:
    """Cameras that explain the line pixels, best first (empty when no hypothesis survives):
    the ``top_k`` best hypotheses (after the first level of the refinement for the
    :data:`PRESCREEN_K` best) and the :data:`CIRCLE_REFINE` best hypotheses of each ellipse,
    each refined, the ``top_k`` also with the :data:`NARROW_SCHEDULE` only (kept where they
    beat every camera before them), implausible refined cameras dropped and near-duplicates
    merged."""
    model = model or model_lines(court)
    h, w = evidence.shape
    Hs = [enumerate_hypotheses(families[0], families[1], model)]
    Hs += [circle_hypotheses(e, families[0], families[1], court, model) for e in ellipses]
    source = np.concatenate([np.full(len(H), i) for i, H in enumerate(Hs)])  # 0: lines
    Hs = np.concatenate(Hs)
    n_all = len(Hs)
    if not n_all:
        return []
    ok = plausible(Hs, principal_point, (w, h), court)
    Hs, source = Hs[ok], source[ok]
    n_plausible = len(Hs)
    if not n_plausible:
        return []
    gain = line_gain(evidence)

    def judged(Hk: np.ndarray) -> np.ndarray:
        """The full line scores of the homographies (K, 3, 3), weighed by their agreement."""
        return agreed(score_hypotheses(Hk, evidence, model, gain=gain),
                      surface_agreement(Hk, evidence, court))

    # a circle's hypotheses are only as good as its ellipse's fit (a short arc's puts the far
    # side of the view some 20 px off) and can score below look-alikes until refined: the best
    # of them are refined whatever the others score
    Hc = [Hs[source == i] for i in range(1, len(ellipses) + 1)]
    Hc = np.concatenate([H[np.argsort(-judged(H))[:CIRCLE_REFINE]] for H in Hc if len(H)] or
                        [np.zeros((0, 3, 3))])
    # coarse samples for all (sparser ones first when there are many), the full ones for the best
    if len(Hs) > SPARSE_KEEP:
        sparse = score_hypotheses(Hs, evidence, _coarse(model, 24), gain=gain)
        Hs = Hs[np.argsort(-sparse)[:SPARSE_KEEP]]
    coarse = _coarse(model)
    scores = score_hypotheses(Hs, evidence, coarse, gain=gain)
    if len(Hs) > AGREEMENT_KEEP:  # the agreement only for the best of the coarse scores
        top = np.argsort(-scores)[:AGREEMENT_KEEP]
        Hs, scores = Hs[top], scores[top]
    scores = agreed(scores, surface_agreement(Hs, evidence, court))
    Hs = Hs[np.argsort(-scores)[:COARSE_KEEP]]
    scores = judged(Hs)
    found: list[Registration] = []
    min_ridge = ridge_floor(evidence)
    polylines = court.polylines(0.5)
    support = _support_pixels(families, [ellipse_pixels(e, evidence) for e in ellipses],
                              evidence.shape)
    # an unrefined hypothesis is some pixels off where its lines leave the image lines: the
    # best PRESCREEN_K take the first, widest level of the refinement and are ranked again;
    # the best top_k of them, and the circle's best, go on through the other levels

    def refined(H0: np.ndarray, schedule: tuple[float, ...], converge: bool = True
                ) -> tuple[Camera, bool] | None:
        try:
            cam = camera_from_homography(H0, principal_point, (w, h))
        except DegenerateConfigurationError:
            return None
        return _refine_levels(cam, evidence, model, min_ridge, schedule, converge)

    def first_level(H0: np.ndarray) -> tuple[Camera, bool] | None:
        return refined(H0, REFINE_SCHEDULE[:1], converge=False)

    ranked = Hs[np.argsort(-scores)[:max(PRESCREEN_K, top_k)]]
    first = {k: st for k in _distinct(ranked, court) if (st := first_level(ranked[k]))}
    chosen = list(first)
    if len(chosen) > top_k:
        Hq = np.array([first[k][0].homography for k in chosen])
        quick = judged(Hq)
        chosen = [chosen[i] for i in np.argsort(-quick, kind="stable")[:top_k]]
    starts: list[tuple[Camera, bool]] = []
    pool = np.concatenate([ranked[chosen], Hc]) if chosen else Hc
    for k in _distinct(pool, court):  # a circle's hypothesis unless a chosen one is it
        st = first[chosen[k]] if k < len(chosen) else first_level(pool[k])
        if st is not None:
            starts.append(st)
    # the widest search can drag a hypothesis that stands on a faint line to a stronger ridge
    # beside it that no image line shows (the boards' lettering behind a far touchline): the
    # chosen also start from where they stand, with the narrow searches only, and count if
    # they beat every camera found before them (a near twin of one would only compete with it
    # in the pipeline's test of the objects)
    n_wide = len(starts)
    for k in chosen if NARROW_SCHEDULE else ():
        if (st := refined(ranked[k], NARROW_SCHEDULE)) is not None and st[1]:
            starts.append((st[0], False))
    for i, (cam, going) in enumerate(starts):
        if going:
            cam, _ = _refine_levels(cam, evidence, model, min_ridge, REFINE_SCHEDULE[1:])
        cam = canonical_camera(cam, court)  # the matches in the reported frame too
        if not plausible(cam.homography[None], principal_point, (w, h), court)[0]:
            # the refinement can slide into a camera the hypotheses were pruned of: one on the
            # ground projects every court line onto the horizon, where one image line explains
            # them all
            continue
        if any(np.linalg.norm(cam.centre - r.camera.centre) < 0.5 and
               abs(cam.focal_px / r.camera.focal_px - 1) < 0.02 for r in found):
            continue
        final = float(judged(cam.homography[None])[0])
        final -= UNEXPLAINED_PENALTY * unexplained_support(cam, polylines, support,
                                                           evidence.shape)
        if i >= n_wide and found and final <= max(r.score for r in found):
            continue
        matches = match_samples(cam, evidence, model, REFINE_SCHEDULE[-1], min_ridge)
        found.append(Registration(cam, final, matches, n_all, n_plausible))
    return sorted(found, key=lambda r: -r.score)


def _distinct(Hs: np.ndarray, court: Court, px: float = DISTINCT_PX) -> list[int]:
    """Indices of the homographies, in order, without those that map the court's corners
    within ``px`` of an earlier one's (or of its half-turn's): they would refine to the same
    camera."""
    if len(Hs) < 2:
        return list(range(len(Hs)))
    corners = np.array([[sx * court.length / 2, sy * court.width / 2, 1.0]
                        for sx, sy in ((-1, -1), (1, -1), (1, 1), (-1, 1))])
    with np.errstate(all="ignore"):
        q = np.einsum("kij,nj->kni", Hs, corners)
        uv = q[..., :2] / q[..., 2:]
    kept: list[int] = []
    for k in range(len(Hs)):
        if not any(np.nanmax(np.abs(uv[k] - uv[j])) < px or
                   np.nanmax(np.abs(uv[k] - uv[j][[2, 3, 0, 1]])) < px for j in kept):
            kept.append(k)
    return kept


def _support_pixels(families: tuple[list[ImageLine], list[ImageLine]],
                    circle_px: list[np.ndarray], shape: tuple[int, int]) -> np.ndarray:
    """(P, 2) integer pixels in the image of the families' lines and of the circles' pixels
    ``circle_px`` (each (N, 2)), each set's own (a pixel two lines share counts for both)."""
    h, w = shape
    sets = [line.pixels for line in families[0] + families[1]] + list(circle_px)
    if not sets:
        return np.zeros((0, 2), int)
    px = np.round(np.concatenate(sets)).astype(int)
    inside = (px[:, 0] >= 0) & (px[:, 0] < w) & (px[:, 1] >= 0) & (px[:, 1] < h)
    return px[inside]


def unexplained_support(camera: Camera, polylines: list[np.ndarray], pixels: np.ndarray,
                        shape: tuple[int, int]) -> float:
    """How many of the ``pixels`` (:func:`_support_pixels`: of the detected court-direction
    lines and of the detected ellipse) the camera's court (its ``polylines``) does not explain,
    farther than 4 px from every projected court line: a camera that fits a look-alike edge (a
    free zone's border, a board's foot) leaves the real line unexplained, one that shows a
    corner of the court only leaves the circle."""
    h, w = shape
    drawn = np.zeros((h, w), np.uint8)
    polylines = [p for p in polylines if len(p)]
    if not polylines:
        return float(len(pixels))
    uv = camera.project(np.concatenate(polylines))
    finite = np.isfinite(uv).all(axis=1)
    ok = finite & (np.abs(uv) < 4 * max(h, w)).all(axis=1)
    # a run of each polyline starts at its first point and at each point not ok (far or
    # behind the camera; the far ones are drawn, as the start of the next run)
    starts = ~ok
    starts[np.cumsum([0] + [len(p) for p in polylines[:-1]])] = True
    run = np.cumsum(starts)[finite]
    uv = np.round(np.clip(uv[finite], -2.0**30, 2.0**30)).astype(np.int32)  # int32-safe
    runs = [r for r in np.split(uv, np.flatnonzero(np.diff(run)) + 1) if len(r) >= 2]
    if runs:
        cv2.polylines(drawn, runs, False, 1, 9)
    return float(np.sum(drawn[pixels[:, 1], pixels[:, 0]] == 0))


def _coarse(model: ModelLines, every: int = 6) -> ModelLines:
    """Every ``every``-th sample, for a first cheap scoring."""
    return ModelLines(model.y_levels, model.x_levels, model.samples[::every],
                      model.tangents[::every], model.line_index[::every],
                      model.thinning * every)


def ridge_floor(evidence: LineEvidence) -> float:
    """The weakest ridge strength of the line pixels: a matched maximum must reach it."""
    vals = evidence.ridge[evidence.pixels]
    return float(np.percentile(vals, 5)) if vals.size else math.inf


def canonical_camera(camera: Camera, court: Court) -> Camera:
    """The half-turn equivalent that CONVENTIONS.md reports: cam_y < 0, or cam_x < 0 when the
    camera stands end-on (|cam_y| within the court's half width)."""
    x, y = camera.centre[:2]
    if abs(y) <= court.half_width:
        return camera if x < 0 else camera.half_turned()
    return camera if y < 0 else camera.half_turned()
