"""What a camera's line matches say about it: the RMS of the fit, the keypoints and the share
of the lines in view the image confirms, the error bars of the camera, and its lens
(:func:`fit_lens`).
"""

from __future__ import annotations

import math

import numpy as np

from ..camera import Camera
from ..courts.model import Court
from ..detect.ridge import LineEvidence
from ..errors import DegenerateConfigurationError
from ..register.matching import LineMatches, match_samples, project_samples
from ..register.model import ModelLines
from ..solve.covariance import angle_std_deg, line_fit_covariance
from ..solve.refine import LensPrior, refine_point_to_line

#: what a cold fit assumes of the lens before the frame is seen: a pinhole, give or take this
#: much (px) at the frame's corner (a broadcast lens' pincushion bends a 1280 x 720 frame's
#: corner by about 30 px), worth one line sample: where the lines reach out from the centre
#: they decide
COLD_LENS_CORNER_PX = 30.0
#: search distances (px) of the rounds of :func:`fit_lens`
LENS_SCHEDULE = (3.0, 2.0)
#: ... and, in a wide view, of a second fit that starts wider: a pinhole registration of a wide
#: zoom's view leaves the court's far ends, where its barrel bends them most, 10-20 px off,
#: out of the narrow search's reach. On the Bundesliga frames (f 850-1000 px at 1138 px wide)
#: it brought 33 frames' point errors down by more than 1 px (2e57b9_9_11: 14.4 -> 10.5 px,
#: 42ba34_3_4: 8.4 -> 2.0 px); in long views (VNL, WC14) the wide search let k1 run to 0.4-0.7,
#: where the lines hardly fix it, and moved frames the wrong way
WIDE_LENS_SCHEDULE = (12.0, 6.0, 3.0, 2.0)
#: a wide view: the image's farthest corner at least this far from the principal point, over
#: the focal length (a half-diagonal field of view of 26.6 deg or more)
WIDE_VIEW = 0.5

#: a keypoint is confirmed by matched samples of two of its lines within this radius (px)
CONFIRM_RADIUS_PX = 20.0


def confirmed_keypoints(camera: Camera, matches: LineMatches, court: Court,
                        image_size: tuple[int, int]) -> dict[str, tuple[float, float]]:
    """Ground keypoints in view that the image confirms: matched samples of at least two court
    lines (one for a line end) lie within :data:`CONFIRM_RADIUS_PX` of the projected point."""
    w, h = image_size
    names = [n for n, k in court.point_kinds.items() if k in ("junction", "end")]
    if not names or not len(matches.world):
        return {}
    uv = camera.project(court.keypoint_array(names))
    matched_uv = camera.project(matches.world)
    out = {}
    for name, p in zip(names, uv):
        if not (np.isfinite(p).all() and 0 <= p[0] <= w - 1 and 0 <= p[1] <= h - 1):
            continue
        near = np.linalg.norm(matched_uv - p, axis=1) <= CONFIRM_RADIUS_PX
        lines_near = len(np.unique(matches.line_index[near]))
        if lines_near >= (1 if court.point_kinds[name] == "end" else 2):
            out[name] = (float(p[0]), float(p[1]))
    return out


#: a court line in view is confirmed when this share of its samples there found a line pixel
LINE_CONFIRMED_SHARE = 0.25
#: ... counting the lines with at least this many samples in view (one per 3 px: 45 px)
LINE_IN_VIEW_SAMPLES = 15


def confirmed_line_share(camera: Camera, matches: LineMatches, model: ModelLines,
                         shape: tuple[int, int]) -> float:
    """The share of the court lines in view (:data:`LINE_IN_VIEW_SAMPLES`, along their whole
    visible length) that the image confirms (:data:`LINE_CONFIRMED_SHARE` of their samples
    matched): a line predicted in view and missing counts against the camera, however well its
    other lines fit. 1 where no line is long enough in view to judge."""
    idx, _, _ = project_samples(camera, model, shape, 3)
    n_lines = int(model.line_index.max()) + 1 if len(model.line_index) else 0
    in_view = np.bincount(model.line_index[idx], minlength=n_lines)
    matched = np.bincount(matches.line_index, minlength=n_lines)[:n_lines]
    judged = in_view >= LINE_IN_VIEW_SAMPLES
    if not judged.any():
        return 1.0
    return float(np.mean(matched[judged] >= LINE_CONFIRMED_SHARE * in_view[judged]))


#: what the line fit's own standard deviations miss on real frames (a court a little off the
#: model's, the lens, the principal point, a neighbouring fit as good), as a factor on them.
#: Measured: against WC14's derived cameras (fit < 3 px, themselves uncertain) the median
#: |error| / std is 2.7 (focal), 3.6 (centre), 2.7 (angles), against 0.67 for honest Gaussian
#: bars; VNL's annotated points lie a median 4.2 of the std predicted along their error from
#: the camera (1.18 if honest): factors 4.0, 5.3, 4.0 and 3.6 (/tmp/s9/zwc.py, zvnl.py). The
#: centre's bars stay about a quarter short on WC14
REAL_ERROR_FACTOR = 4.0


def line_fit_std(camera: Camera, matches: LineMatches, lens: bool = False
                 ) -> dict[str, float]:
    """Standard deviations of a camera from its line matches (focal px, centre m,
    pan/tilt/roll deg; with ``lens``, k1 fitted too and its own, ``k1``): those of a fit to
    them, errors shared along a line included
    (:func:`~fivepoint_sports.solve.covariance.line_fit_covariance`), times
    :data:`REAL_ERROR_FACTOR`; empty when the matches cannot fix the camera. A five-point
    camera's off-plane point is not among them: its bars are those of its lines alone."""
    cov = line_fit_covariance(camera, matches.world, matches.image, matches.normals,
                              matches.line_index, lens=lens)
    if cov is None:
        return {}
    cov = REAL_ERROR_FACTOR ** 2 * cov
    std = angle_std_deg(camera.with_stats(None, cov))
    if lens:
        std["k1"] = float(np.sqrt(max(cov[7, 7], 0.0)))
    return std


def lens_prior(camera: Camera, shape: tuple[int, ...], k1: float, corner_px: float
               ) -> LensPrior:
    """A prior on k1 about ``k1`` whose standard deviation moves the image's farthest corner
    by ``corner_px`` (``k1`` on normalised coordinates moves a point ``r`` px out by
    ``k1 r^3 / f^2``: the same pixels are a larger k1 at a longer focal length), worth one
    line sample."""
    corner = _corner_distance(camera, shape)
    return LensPrior(k1, corner_px * camera.focal_px ** 2 / corner ** 3, 1.0)


def _corner_distance(camera: Camera, shape: tuple[int, ...]) -> float:
    """The distance (px) from ``camera``'s principal point to the farthest corner of an image
    of ``shape``: where its lens bends the picture most."""
    h, w = shape[:2]
    cx, cy = camera.principal_point
    return math.hypot(max(cx, w - cx), max(cy, h - cy))


def fit_lens(camera: Camera, evidence: LineEvidence, model: ModelLines, floor: float,
             ) -> tuple[Camera, LineMatches]:
    """The camera with its lens' k1 fitted to the line pixels beside f, R and C (rounds of
    match and refine, :data:`LENS_SCHEDULE`, and in a wide view :data:`WIDE_LENS_SCHEDULE`
    too, under a pinhole's prior, :data:`COLD_LENS_CORNER_PX`), and its matches at 3 px. Of
    the fits, the one matching most samples (then the lower RMS); the camera as it was where
    each matches fewer samples or fits them worse (a frame whose lines cannot tell the lens
    from the rest)."""
    before = match_samples(camera, evidence, model, 3.0, floor)
    before_rms = residual_rms(camera, before)
    wide = _corner_distance(camera, evidence.shape) >= WIDE_VIEW * camera.focal_px
    best, best_matches, best_key = camera, before, None
    for schedule in (LENS_SCHEDULE, WIDE_LENS_SCHEDULE) if wide else (LENS_SCHEDULE,):
        fitted = _lens_rounds(camera, before, evidence, model, floor, schedule)
        if fitted is None:
            continue
        lensed, after = fitted
        rms = residual_rms(lensed, after)
        if len(after.world) < len(before.world) or rms > before_rms:
            continue
        key = (len(after.world), -rms)  # most samples matched, then the lower RMS
        if best_key is None or key > best_key:
            best, best_matches, best_key = lensed, after, key
    return best, best_matches


def _lens_rounds(camera: Camera, before: LineMatches, evidence: LineEvidence,
                 model: ModelLines, floor: float, schedule: tuple[float, ...],
                 ) -> tuple[Camera, LineMatches] | None:
    """:func:`fit_lens`'s rounds of ``schedule`` from ``camera`` (whose 3 px matches are
    ``before``), and the fit's matches at 3 px; None where a round fails."""
    prior = lens_prior(camera, evidence.shape, 0.0, COLD_LENS_CORNER_PX)
    lensed = camera
    try:
        for search in schedule:
            matches = before if lensed is camera and search == 3.0 else \
                match_samples(lensed, evidence, model, search, floor)
            lensed = refine_point_to_line(lensed, matches.world, matches.image, matches.normals,
                                          huber_px=1.5, max_iterations=10, lens=prior)
    except (DegenerateConfigurationError, ValueError, np.linalg.LinAlgError):
        return None
    return lensed, match_samples(lensed, evidence, model, 3.0, floor)


def residual_rms(camera: Camera, matches: LineMatches) -> float:
    """RMS distance (px) of the matched line samples to their lines, those within 3 px."""
    if not len(matches.world):
        return math.nan
    e = np.sum((camera.project(matches.world) - matches.image) * matches.normals, axis=1)
    e = e[np.abs(e) <= 3.0]
    return float(np.sqrt(np.mean(e * e))) if len(e) else math.nan
