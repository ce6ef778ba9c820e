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

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from ..camera import Camera
from ..courts.model import Court
from ..detect.ellipses import ImageEllipse, ellipse_pixels
from ..detect.lines import ImageLine
from ..detect.ridge import LineEvidence
from ..errors import DegenerateConfigurationError
from ..solve.from_points import camera_from_homography
from .hypotheses import circle_hypotheses, enumerate_hypotheses, plausible
from .matching import REFINE_SCHEDULE, LineMatches, match_samples, refine_levels, ridge_floor
from .model import ModelLines, coarse_model, model_lines
from .scoring import (
    UNEXPLAINED_PENALTY,
    agreed,
    line_gain,
    score_hypotheses,
    surface_agreement,
    unexplained_support,
)

#: hypotheses kept from the coarse line score for the surface agreement
AGREEMENT_KEEP = 2000
#: hypotheses kept from the coarse scoring for the full one
COARSE_KEEP = 64
#: hypotheses beyond this many are first scored on every 24th model sample, and the best kept
SPARSE_KEEP = 4000

#: hypotheses from a circle refined besides the best ``top_k`` of all (WC14: ~60 -> 62-64 of
#: 70 calibrated; the soccer camera behind a goal needs its 7th best; ~8 ms a refinement)
CIRCLE_REFINE = 8
#: hypotheses mapping the court's corners this close (px) are refined once
DISTINCT_PX = 4.0

#: the best hypotheses by score that take the refinement's first level before the best
#: ``top_k`` of them are chosen to go on (on WC14 and seven re-encoded, noisier, lighter,
#: darker or blurred versions of it, 560 frames: IoU_part mean 91.96 -> 92.49 % at 8, 92.31 at
#: 6, 92.12 at 12; VNL: 10 of the 12 wrong fits put right, one made; 5-10 ms a frame)
PRESCREEN_K = 8

#: the chosen hypotheses are also refined from where they stand with these searches only (WC14
#: and its 7 perturbed versions, IoU_part / IoU_whole mean %: 96.05 / 87.03 -> 96.16 / 87.65,
#: focal median 3.89 -> 3.69 %; 20-30 ms a frame). Without OVER_COURT_MIN_HEIGHT, a
#: narrow start of 182 under noise kept a camera on the touchline with the families swapped
NARROW_SCHEDULE: tuple[float, ...] = (6.0, 3.0)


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
        sparse = score_hypotheses(Hs, evidence, coarse_model(model, 24), gain=gain)
        Hs = Hs[np.argsort(-sparse)[:SPARSE_KEEP]]
    coarse = coarse_model(model)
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
        return refine_levels(cam, evidence, model, min_ridge, schedule, converge)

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
            cam, _ = refine_levels(cam, evidence, model, min_ridge, REFINE_SCHEDULE[1:])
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


def canonical_camera(camera: Camera, court: Court) -> Camera:
    """The half-turn equivalent that CONVENTIONS.md reports: cam_y < 0, or cam_x < 0 when the
    camera stands end-on (|cam_y| within the court's half width)."""
    x, y = camera.centre[:2]
    if abs(y) <= court.half_width:
        return camera if x < 0 else camera.half_turned()
    return camera if y < 0 else camera.half_turned()
