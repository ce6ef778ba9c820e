"""The guided search that registers the court model to a frame's lines: which image lines are
which court lines, and the camera they give.

:func:`register_court` puts the other rooms of :mod:`fivepoint_sports.register` together: the
hypotheses of line (and circle) correspondences pruned by what a broadcast camera can be
(:mod:`.hypotheses`), scored coarsely, then fully, against the line pixels (:mod:`.scoring`),
the best few refined level by level against them (:mod:`.matching`), each from where the
widest search puts it and, for the chosen, from where it stands with the narrow searches only;
the distinct, plausible cameras come back best first with their matches.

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
from .hypotheses import arc_line_hypotheses, circle_hypotheses, enumerate_hypotheses, plausible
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
    Hs, source = _all_hypotheses(families, court, model, ellipses)
    n_all = len(Hs)
    if not n_all:
        return []
    ok = plausible(Hs, principal_point, (w, h), court)
    Hs, source = Hs[ok], source[ok]
    n_plausible = len(Hs)
    if not n_plausible:
        return []
    search = _Search(evidence, court, model, principal_point, line_gain(evidence),
                     ridge_floor(evidence))
    Hc = _best_of_circles(search, Hs, source, len(ellipses))
    Hs = _coarse_best(search, Hs)
    ranked = Hs[np.argsort(-search.judged(Hs))[:max(PRESCREEN_K, top_k)]]
    first, chosen = _prescreen(search, ranked, top_k)
    starts = _wide_starts(search, ranked, first, chosen, Hc)
    n_wide = len(starts)
    starts += _narrow_starts(search, ranked, chosen)
    support = _support_pixels(families, [ellipse_pixels(e, evidence) for e in ellipses],
                              evidence.shape)
    found = _finished(search, starts, n_wide, support, n_all, n_plausible)
    return sorted(found, key=lambda r: -r.score)


@dataclass(frozen=True)
class _Search:
    """What every stage of the search scores and refines against: the frame's line evidence,
    the court and its model lines, the principal point (2,), and, computed once a frame, the
    scores' :func:`.line_gain` (H * W,) and the matching's :func:`.ridge_floor`."""

    evidence: LineEvidence
    court: Court
    model: ModelLines
    principal_point: np.ndarray
    gain: np.ndarray
    min_ridge: float

    @property
    def image_size(self) -> tuple[int, int]:
        """(width, height) of the frame."""
        h, w = self.evidence.shape
        return w, h

    def judged(self, Hk: np.ndarray) -> np.ndarray:
        """The full line scores (K,) of the homographies (K, 3, 3), weighed by their
        agreement with the playing surface."""
        return agreed(score_hypotheses(Hk, self.evidence, self.model, gain=self.gain),
                      surface_agreement(Hk, self.evidence, self.court))

    def refined(self, H0: np.ndarray, schedule: tuple[float, ...], converge: bool = True
                ) -> tuple[Camera, bool] | None:
        """The camera of the homography H0 (3, 3) refined through the ``schedule``'s levels
        (:func:`.refine_levels`) and whether every level ran; None when H0 gives no camera."""
        try:
            cam = camera_from_homography(H0, self.principal_point, self.image_size)
        except DegenerateConfigurationError:
            return None
        return refine_levels(cam, self.evidence, self.model, self.min_ridge, schedule, converge)

    def first_level(self, H0: np.ndarray) -> tuple[Camera, bool] | None:
        """:meth:`refined` through the first, widest level only, not to convergence: the
        prescreen's cheap look at where a hypothesis goes."""
        return self.refined(H0, REFINE_SCHEDULE[:1], converge=False)


def _all_hypotheses(families: tuple[list[ImageLine], list[ImageLine]], court: Court,
                    model: ModelLines, ellipses: Sequence[ImageEllipse]
                    ) -> tuple[np.ndarray, np.ndarray]:
    """The homographies (K, 3, 3) of every line hypothesis, then of every ellipse's, and where
    each came from (K,): 0 for the lines, i for the i-th ellipse (counting from 1)."""
    Hs = [enumerate_hypotheses(families[0], families[1], model)]
    Hs += [np.concatenate([circle_hypotheses(e, *families, court, model),
                           arc_line_hypotheses(e, *families, court, model)]) for e in ellipses]
    source = np.concatenate([np.full(len(H), i) for i, H in enumerate(Hs)])  # 0: lines
    return np.concatenate(Hs), source


def _best_of_circles(search: _Search, Hs: np.ndarray, source: np.ndarray, n_circles: int
                     ) -> np.ndarray:
    """The :data:`CIRCLE_REFINE` best by :meth:`_Search.judged` of each ellipse's plausible
    hypotheses (Hs (K, 3, 3) from ``source`` (K,)), (C, 3, 3), ellipse by ellipse.

    A circle's hypotheses are only as good as its ellipse's fit (a short arc's puts the far
    side of the view some 20 px off) and can score below look-alikes until refined: the best
    of them are refined whatever the others score."""
    Hc = [Hs[source == i] for i in range(1, n_circles + 1)]
    return np.concatenate([H[np.argsort(-search.judged(H))[:CIRCLE_REFINE]] for H in Hc
                           if len(H)] or [np.zeros((0, 3, 3))])


def _coarse_best(search: _Search, Hs: np.ndarray) -> np.ndarray:
    """The :data:`COARSE_KEEP` best of the hypotheses (K, 3, 3), best first, by cheap scores:
    coarse model samples for all (every 24th first when there are more than
    :data:`SPARSE_KEEP`), weighed by the surface agreement for the :data:`AGREEMENT_KEEP`
    best of them; the full scores are for the few kept."""
    evidence, model = search.evidence, search.model
    if len(Hs) > SPARSE_KEEP:
        sparse = score_hypotheses(Hs, evidence, coarse_model(model, 24), gain=search.gain)
        Hs = Hs[np.argsort(-sparse)[:SPARSE_KEEP]]
    scores = score_hypotheses(Hs, evidence, coarse_model(model), gain=search.gain)
    if len(Hs) > AGREEMENT_KEEP:  # the agreement only for the best of the coarse scores
        top = np.argsort(-scores)[:AGREEMENT_KEEP]
        Hs, scores = Hs[top], scores[top]
    scores = agreed(scores, surface_agreement(Hs, evidence, search.court))
    return Hs[np.argsort(-scores)[:COARSE_KEEP]]


def _prescreen(search: _Search, ranked: np.ndarray, top_k: int
               ) -> tuple[dict[int, tuple[Camera, bool]], list[int]]:
    """The first refinement level of the distinct ranked hypotheses (R, 3, 3), by index, and
    the indices of the ``top_k`` best of them after it (all when no more).

    An unrefined hypothesis is some pixels off where its lines leave the image lines: the best
    :data:`PRESCREEN_K` take the first, widest level of the refinement and are ranked again;
    the best ``top_k`` of them go on through the other levels."""
    first = {k: st for k in _distinct(ranked, search.court)
             if (st := search.first_level(ranked[k]))}
    chosen = list(first)
    if len(chosen) > top_k:
        Hq = np.array([first[k][0].homography for k in chosen])
        quick = search.judged(Hq)
        chosen = [chosen[i] for i in np.argsort(-quick, kind="stable")[:top_k]]
    return first, chosen


def _wide_starts(search: _Search, ranked: np.ndarray, first: dict[int, tuple[Camera, bool]],
                 chosen: list[int], Hc: np.ndarray) -> list[tuple[Camera, bool]]:
    """The cameras after the first level, and whether they go on, of the chosen hypotheses
    (indices into ``ranked`` (R, 3, 3), their levels in ``first``) and of the circles' best
    ``Hc`` (C, 3, 3) unless a chosen one is the same."""
    starts: list[tuple[Camera, bool]] = []
    pool = np.concatenate([ranked[chosen], Hc]) if chosen else Hc
    for k in _distinct(pool, search.court):  # a circle's hypothesis unless a chosen one is it
        st = first[chosen[k]] if k < len(chosen) else search.first_level(pool[k])
        if st is not None:
            starts.append(st)
    return starts


def _narrow_starts(search: _Search, ranked: np.ndarray, chosen: list[int]
                   ) -> list[tuple[Camera, bool]]:
    """The chosen hypotheses (indices into ``ranked`` (R, 3, 3)) refined from where they stand
    with the :data:`NARROW_SCHEDULE` only, those whose every level ran, to go no further.

    The widest search can drag a hypothesis that stands on a faint line to a stronger ridge
    beside it that no image line shows (the boards' lettering behind a far touchline); these
    count only if they beat every camera found before them (a near twin of one would only
    compete with it in the pipeline's test of the objects)."""
    starts: list[tuple[Camera, bool]] = []
    for k in chosen if NARROW_SCHEDULE else ():
        if (st := search.refined(ranked[k], NARROW_SCHEDULE)) is not None and st[1]:
            starts.append((st[0], False))
    return starts


def _finished(search: _Search, starts: list[tuple[Camera, bool]], n_wide: int,
              support: np.ndarray, n_all: int, n_plausible: int) -> list[Registration]:
    """The registrations of the starts (camera, whether it goes on through the other levels),
    in order: refined, in the reported frame, implausible cameras and near-duplicates of an
    earlier one dropped, scored (less :data:`.UNEXPLAINED_PENALTY` for the ``support`` pixels
    (P, 2) they leave unexplained); the starts from ``n_wide`` on (the narrow ones) only where
    they beat every camera before them."""
    evidence, court = search.evidence, search.court
    polylines = court.polylines(0.5)
    found: list[Registration] = []
    for i, (cam, going) in enumerate(starts):
        if going:
            cam, _ = refine_levels(cam, evidence, search.model, search.min_ridge,
                                   REFINE_SCHEDULE[1:])
        cam = canonical_camera(cam, court)  # the matches in the reported frame too
        if not plausible(cam.homography[None], search.principal_point, search.image_size,
                         court)[0]:
            # the refinement can slide into a camera the hypotheses were pruned of: one on the
            # ground projects every court line onto the horizon, where one image line explains
            # them all
            continue
        if any(np.linalg.norm(cam.centre - r.camera.centre) < 0.5 and
               abs(cam.focal_px / r.camera.focal_px - 1) < 0.02 for r in found):
            continue
        final = float(search.judged(cam.homography[None])[0])
        final -= UNEXPLAINED_PENALTY * unexplained_support(cam, polylines, support,
                                                           evidence.shape)
        if i >= n_wide and found and final <= max(r.score for r in found):
            continue
        matches = match_samples(cam, evidence, search.model, REFINE_SCHEDULE[-1],
                                search.min_ridge)
        found.append(Registration(cam, final, matches, n_all, n_plausible))
    return found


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
