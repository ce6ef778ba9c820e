"""Camera hypotheses from line correspondences: two image lines of each direction family paired
with two court lines of each model direction (their four crossings give a homography), or a
circle's ellipse with a diameter and another line; those no broadcast camera can be are pruned
before any image lookup (a mirrored view, a focal length the orthogonality of r1 and r2 cannot
explain or out of range, a camera below the ground, too far, low over the court, a tilted
horizon).
"""

from __future__ import annotations

import functools
import itertools
import math

import numpy as np

from ..courts.model import Court
from ..detect.ellipses import ImageEllipse
from ..detect.lines import ImageLine
from ..geometry import homographies_from_four
from .model import ModelLines, circle_chords, large_circles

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


def _conic_quads(C: np.ndarray, lines: np.ndarray, own: tuple[bool, bool]) -> np.ndarray:
    """(..., 4, 2) the four points of :func:`arc_line_hypotheses` for pairs of lines
    (..., 2, 3) and the conic C (3, 3): where each line meets the conic (``own``) or where the
    line from the pair's crossing p to that line's pole does. NaN where a line misses."""
    p = np.cross(lines[..., 0, :], lines[..., 1, :])
    poles = lines @ np.linalg.inv(C).T  # the pole of a line l is C^-1 l
    through = np.cross(p[..., None, :], poles)  # (..., 2, 3)
    chosen = np.where(np.array(own)[:, None], lines, through)
    with np.errstate(all="ignore"):
        return _lines_conic(chosen, C).reshape(lines.shape[:-2] + (4, 2))


def _circle_conic(xc: float, yc: float, r: float) -> np.ndarray:
    """The conic matrix of the court circle of centre (xc, yc) and radius r."""
    return np.array([[1.0, 0.0, -xc], [0.0, 1.0, -yc], [-xc, -yc, xc * xc + yc * yc - r * r]])


#: the four orders of two points on each of two lines
_ALONG_EACH_LINE = ([0, 1, 2, 3], [1, 0, 2, 3], [0, 1, 3, 2], [1, 0, 3, 2])


def arc_line_hypotheses(ellipse: ImageEllipse, fam_a: list[ImageLine], fam_b: list[ImageLine],
                        court: Court, model: ModelLines) -> np.ndarray:
    """Homographies from a court circle or arc seen as an ellipse and any two court lines,
    painted where they need not meet it: what a half-court view shows (the three-point arc, the
    far sideline and the halfway line or the end line), where :func:`circle_hypotheses` needs a
    chord.

    A homography keeps poles and polars: the two lines' crossing p (a vanishing point when they
    are parallel) and each line's pole w.r.t. the ellipse map to their court counterparts, so
    the line through p and each pole meets the ellipse in the images of two known points of the
    circle, as does a line that crosses it: four points, in either order along each line. Two
    lines of one image family go to two levels of one court direction, lines of the two
    families to one of each; every assignment and circle of :func:`.large_circles` is
    returned, for :func:`plausible` to prune (mirrored views among them) and the search to
    score."""
    C = ellipse.conic / np.abs(ellipse.conic).max()
    circles = tuple(large_circles(court))
    a, b = _order_family(fam_a), _order_family(fam_b)
    if not circles or np.linalg.matrix_rank(C) < 3:
        return np.zeros((0, 3, 3))
    levels = {"y": tuple((0.0, 1.0, -float(v)) for v in model.y_levels),
              "x": tuple((1.0, 0.0, -float(v)) for v in model.x_levels)}
    cross = [(l1, l2) for l1 in a for l2 in b]
    same = [*itertools.combinations(a, 2), *itertools.combinations(b, 2)]
    Hs = []
    for pairs, kinds in ((cross, ("yx", "xy")), (same, ("yy", "xx"))):
        if not pairs:
            continue
        rows = np.array([[l1.homogeneous, l2.homogeneous] for l1, l2 in pairs])
        for own in itertools.product((False, True), repeat=2):
            img = _conic_quads(C, rows, own)
            img = img[np.isfinite(img).all(axis=(1, 2))]
            for k1, k2 in kinds:
                worlds = _court_quads(circles, levels[k1], levels[k2], own)
                if not len(img) or not len(worlds):
                    continue
                gw, gi = np.meshgrid(np.arange(len(worlds)), np.arange(len(img)), indexing="ij")
                Hs.append(homographies_from_four(worlds, img, (gw.ravel(), gi.ravel())))
    if not Hs:
        return np.zeros((0, 3, 3))
    Hs = np.concatenate(Hs)
    return Hs[np.isfinite(Hs).all(axis=(1, 2))]


@functools.lru_cache(maxsize=64)
def _court_quads(circles: tuple[tuple[float, float, float], ...],
                 first: tuple[tuple[float, float, float], ...],
                 second: tuple[tuple[float, float, float], ...],
                 own: tuple[bool, bool]) -> np.ndarray:
    """The court side of :func:`arc_line_hypotheses`, (Q, 4, 2), the same for every frame: the
    four points of each circle with each court line of ``first`` and a different one of
    ``second`` (homogeneous), in each order along each line."""
    pairs = np.array([(L1, L2) for L1, L2 in itertools.product(first, second) if L1 != L2]
                     ).reshape(-1, 2, 3)
    quads = np.concatenate([_conic_quads(_circle_conic(*c), pairs, own) for c in circles])
    quads = quads[np.isfinite(quads).all(axis=(1, 2))]
    quads = np.concatenate([quads[:, o] for o in _ALONG_EACH_LINE])
    quads.setflags(write=False)
    return quads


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


def _det3(M: np.ndarray) -> np.ndarray:
    """Determinants of (K, 3, 3) matrices, written out (``np.linalg.det`` factorises each)."""
    return (M[:, 0, 0] * (M[:, 1, 1] * M[:, 2, 2] - M[:, 1, 2] * M[:, 2, 1])
            - M[:, 0, 1] * (M[:, 1, 0] * M[:, 2, 2] - M[:, 1, 2] * M[:, 2, 0])
            + M[:, 0, 2] * (M[:, 1, 0] * M[:, 2, 1] - M[:, 1, 1] * M[:, 2, 0]))


def plausible(Hs: np.ndarray, principal_point: np.ndarray, image_size: tuple[int, int],
              court: Court, consistency: float = 0.5) -> np.ndarray:
    """Mask of homographies a broadcast camera can produce (see the module docstring).

    Vectorised version of the algebraic focal equations of
    :func:`fivepoint_sports.solve.from_points.camera_from_homography`: both (r1 . r2 = 0 and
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
