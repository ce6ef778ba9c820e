"""The court's two line directions in the image: lines grouped by vanishing point (the lines off
the playing surface, on the boards behind it, left out).

Reference: Farin et al., SPIE 2004 (grouping by direction).
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from .lines import ImageLine, lines_on_surface, painted_lines
from .ridge import LineEvidence

#: a family's vanishing point lies at least this many image diagonals beyond its lines' ends
VP_MIN_GAP = 0.05
#: the second family is not one whose every line points within this angle (deg) of the first
#: family's vanishing point, unless no other line is left: WC14's court lines point 14.8 deg or
#: more from the other direction's point (a touchline that missed its own family's point by
#: 2 deg, beside a shadow's edge that took its place, made the second family instead of the
#: halfway line: frame 186)
FAMILY_SEPARATION_DEG = 5.0


def court_families(lines: list[ImageLine], evidence: LineEvidence, image: np.ndarray,
                   rank: int = 0) -> tuple[list[ImageLine], list[ImageLine]]:
    """The two families of a frame's court-line candidates: its lines on the playing surface
    (:func:`.lines_on_surface`) that are painted (:func:`.painted_lines`), grouped by vanishing
    direction (:func:`group_by_direction`, its ``rank``-th grouping) at the frame's diagonal."""
    h, w = image.shape[:2]
    painted = painted_lines(lines_on_surface(lines, evidence, image), image,
                            smoothed=evidence.gray, polarity=evidence.polarity)
    return group_by_direction(painted, image_diagonal=math.hypot(h, w), rank=rank)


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


def _best_vanishing_family(lines: list[ImageLine], tol: float, gap: float = 0.0,
                           rank: int = 0) -> np.ndarray | None:
    """Mask of the lines through the vanishing point of the pair of lines whose point gathers
    the most support, each line's weighed by its ``paint`` (lines within ``tol`` rad of pointing
    at it and ending ``gap`` px or more before it); None without a pair. A long shadow's edge
    can otherwise outweigh a faint touchline and draw the family to its own point. ``rank``
    k > 0: the k-th next best point's lines, skipping points that gather the same lines."""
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
    for _ in range(rank):
        scores = np.where((ok == ok[k]).all(axis=1), -1.0, scores)  # (-1: never chosen again)
        k = int(np.argmax(scores))
    return ok[k] if scores[k] > 0 else None


def _vanishing_family(lines: list[ImageLine], tol: float, gap: float,
                      lone: bool = False, rank: int = 0) -> list[ImageLine]:
    """The lines through the best-supported vanishing point of pairs of them (see
    :func:`_best_vanishing_family`), refined by the point of them all; without a pair that
    meets, the most supported line alone (the halfway line of a centre view), and so too,
    with ``lone``, when that line outweighs the pair's family (support weighed by ``paint``
    throughout); ``rank``: that of :func:`_best_vanishing_family`."""
    best = _best_vanishing_family(lines, tol, gap, rank)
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
                       image_diagonal: float | None = None, rank: int = 0,
                       ) -> tuple[list[ImageLine], list[ImageLine]]:
    """Split lines into the two families of the court's directions, each through one vanishing
    point (possibly at infinity): RANSAC over pairs of lines, support-weighted, for the first
    point, then again over the lines left for the second, unless all of that family's lines
    point near the first point (:data:`FAMILY_SEPARATION_DEG`: then over the lines pointing
    away from it); a line that outweighs the second family is that family alone (a halfway
    line crossed by short strays that meet each other). Returns the two families (largest
    support first); lines in neither are dropped, and so are pieces of circles
    (:data:`.MIN_LINE_RADIUS`, :data:`.MIN_SAGITTA_PX`).
    With ``image_diagonal``, a family's point lies :data:`VP_MIN_GAP` diagonals or more beyond
    its lines' ends. ``rank`` k > 0 gives another grouping: the first family through the k-th
    next best point (stray lines, a score bug's edge or an arc's chords, can meet one court line
    at a point that gathers more support than its own family's, and split the court's parallel
    lines between the two families); the second family as ever, from the lines left."""
    tol = math.radians(max_angle_deg)
    gap = VP_MIN_GAP * image_diagonal if image_diagonal else 0.0
    remaining = [ln for ln in lines if ln.straight]
    families: list[list[ImageLine]] = []
    for _ in range(2):
        if not remaining:
            break
        family = _vanishing_family(remaining, tol, gap, lone=bool(families),
                                   rank=0 if families else rank)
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
    label_families((families[0], families[1]), lines)
    return families[0], families[1]


def label_families(families: tuple[list[ImageLine], list[ImageLine]],
                   lines: Sequence[ImageLine] = ()) -> None:
    """Each line's ``family``: 0 or 1 for the lines of ``families``, -1 for the other
    ``lines`` (what the debug sheet colours them by)."""
    for ln in lines:
        ln.family = -1
    for k, fam in enumerate(families):
        for ln in fam:
            ln.family = k
