"""Ellipses of the court's circles in the image (a centre circle, a penalty arc, a free-throw
circle): a consensus fit to the line pixels that no straight line explains.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Sequence
from dataclasses import dataclass, replace

import cv2
import numpy as np

from .lines import ImageLine
from .pixels import mask_nonzero
from .ridge import LineEvidence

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
    free_mask = _without_long_lines(evidence.pixels, lines, w)
    ys, xs = mask_nonzero(free_mask)
    pts = np.column_stack([xs, ys]).astype(np.float64)
    normals = evidence.normal[ys, xs].astype(np.float64)
    if len(pts) < 50:
        return None
    arcs = _longest_arcs(free_mask, ys, xs, pts, max_candidates)
    candidates = _candidate_sets(pts, normals, arcs, tol_px)
    # a first count for every candidate at the widest tolerance; only the best are refitted
    fits = [cv2.fitEllipse(c.astype(np.float32)) for c in candidates if len(c) >= 5]
    fits = [f for f in fits if _plausible_ellipse(f, (w, h))]
    if not fits:
        return None
    best, best_count = _best_refit(fits, pts, normals, tol_px, (w, h))
    if best is None:
        return None
    return ImageEllipse(_conic_from_params(best), best_count, best)


def _without_long_lines(pixels: np.ndarray, lines: list[ImageLine], w: int) -> np.ndarray:
    """The line pixels (H, W) bool less the long straight lines' (at least
    :data:`ELLIPSE_ERASE_LENGTH` of the width ``w``), drawn out 7 px wide: what is left holds
    the circles' arcs, and the short straight pieces a circle's flat top passes for."""
    free_mask = pixels.copy()
    for ln in lines:  # long straight lines (not the circle's own pieces)
        long = np.linalg.norm(np.diff(ln.endpoints, axis=0)) >= ELLIPSE_ERASE_LENGTH * w
        if long and ln.straight:
            e = ln.endpoints.astype(int)
            cv2.line(free_mask.view(np.uint8), tuple(e[0]), tuple(e[1]), 0, 7)
    return free_mask


def _longest_arcs(free_mask: np.ndarray, ys: np.ndarray, xs: np.ndarray, pts: np.ndarray,
                  max_candidates: int) -> list[np.ndarray]:
    """Indices into ``pts`` (N, 2) (the pixels ``ys``, ``xs`` (N,) of ``free_mask`` (H, W))
    of the ``max_candidates`` largest long, curved arcs, largest first: connected components
    (after a 3 x 3 dilation, which bridges one-pixel gaps) of at least 40 pixels whose
    bounding box is not small (4 % of the width); each (M,)."""
    w = free_mask.shape[1]
    grown = cv2.dilate(free_mask.astype(np.uint8), np.ones((3, 3), np.uint8))
    n, labels, _, _ = cv2.connectedComponentsWithStats(grown, connectivity=8)
    lab = labels[ys, xs]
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
    return [members for _, members in arcs[:max_candidates]]


def _candidate_sets(pts: np.ndarray, normals: np.ndarray, arcs: list[np.ndarray],
                    tol_px: float) -> list[np.ndarray]:
    """The point sets (M, 2) an ellipse is fitted to: each arc's pixels (indices into ``pts``
    (N, 2)), each pair's, then each arc's inliers of its ellipse by consensus
    (:func:`_consensus_ellipse`, seeded: an arc's component also holds the outlines of
    players standing on it)."""
    rng = np.random.default_rng(0)
    candidates = [pts[m] for m in arcs] + [np.vstack([pts[a], pts[b]])
                                           for a, b in itertools.combinations(arcs, 2)]
    for members in arcs:
        inliers = _consensus_ellipse(pts[members], normals[members], tol_px, rng)
        if inliers is not None:
            candidates.append(inliers)
    return candidates


def _plausible_ellipse(params: tuple, size: tuple[int, int]) -> bool:
    """Whether the ellipse ``params`` (``cv2.fitEllipse``'s) is one of a court circle a
    broadcast camera sees in an image of ``size`` (width, height): finite, not tiny, not far
    wider than the image, its centre not far outside it, not flatter than
    :data:`ELLIPSE_MIN_RATIO`."""
    w, h = size
    (cx, cy), (a2, b2), _ = params
    return bool(np.isfinite([cx, cy, a2, b2]).all() and min(a2, b2) > 30
                and max(a2, b2) < 1.5 * w and -0.5 * w <= cx < 1.5 * w and -h <= cy < 2 * h
                and min(a2, b2) >= ELLIPSE_MIN_RATIO * max(a2, b2))


def _best_refit(fits: list[tuple], pts: np.ndarray, normals: np.ndarray, tol_px: float,
                size: tuple[int, int]) -> tuple[tuple | None, int]:
    """The refitted ellipse (:func:`_refit`) of the :data:`ELLIPSE_REFIT_KEEP` best ``fits``
    by a first count (every 4th of the line pixels ``pts`` (N, 2), ``normals`` (N, 2), at the
    widest tolerance) that most pixels lie on, at least 80 running round it
    (:data:`ELLIPSE_MIN_COVERAGE`), and that count; (None, 0) without one."""
    conics = np.array([_conic_from_params(f) for f in fits])
    wide = _on_conic(conics, pts[::4], normals[::4], ELLIPSE_REFIT_TOLS[0] * tol_px).sum(axis=1)
    best, best_count = None, 0
    for k in np.argsort(-wide)[:ELLIPSE_REFIT_KEEP]:
        params, near = _refit(fits[k], pts, normals, tol_px, size)
        if not _plausible_ellipse(params, size):
            continue
        count = len(near)
        if count > best_count and count >= 80 and \
                _arc_coverage(params, pts[near]) >= ELLIPSE_MIN_COVERAGE:
            best, best_count = params, count
    return best, best_count


def _refit(params: tuple, pts: np.ndarray, normals: np.ndarray, tol_px: float,
           size: tuple[int, int]) -> tuple[tuple, np.ndarray]:
    """The ellipse ``params`` refitted to the pixels on it (:func:`_on_conic`, among ``pts``
    (N, 2) with their ``normals`` (N, 2)) at the tolerances :data:`ELLIPSE_REFIT_TOLS` then
    ``tol_px``, gathering from farther first (an arc's fit is rough), and the indices (M,) of
    the pixels on it; it stops early at fewer than 5 pixels, or at an implausible fit (which
    the caller drops)."""
    near = np.zeros(0, int)
    schedule = ELLIPSE_REFIT_TOLS + (1.0,)
    for i, scale in enumerate(schedule):
        if not _plausible_ellipse(params, size):
            break
        box = _in_box(params, pts, 3.0 * scale * tol_px + 2.0)
        near = box[_on_conic(_conic_from_params(params), pts[box], normals[box],
                             scale * tol_px)]
        if len(near) < 5 or i == len(schedule) - 1:
            break
        params = cv2.fitEllipse(pts[near].astype(np.float32))
    return params, near
