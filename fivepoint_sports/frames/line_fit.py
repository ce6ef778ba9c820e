"""What a camera's line matches say about it: the RMS of the fit, the keypoints the image
confirms, the error bars of the camera.
"""

from __future__ import annotations

import math

import numpy as np

from ..camera import Camera
from ..courts.model import Court
from ..register.matching import LineMatches
from ..solve.covariance import angle_std_deg, line_fit_covariance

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


#: what the line fit's own standard deviations miss on real frames (a court a little off the
#: model's, the lens, the principal point, a neighbouring fit as good), as a factor on them.
#: Measured: against WC14's derived cameras (fit < 3 px, themselves uncertain) the median
#: |error| / std is 2.7 (focal), 3.6 (centre), 2.7 (angles), against 0.67 for honest Gaussian
#: bars; VNL's annotated points lie a median 4.2 of the std predicted along their error from
#: the camera (1.18 if honest): factors 4.0, 5.3, 4.0 and 3.6 (/tmp/s9/zwc.py, zvnl.py). The
#: centre's bars stay about a quarter short on WC14
REAL_ERROR_FACTOR = 4.0


def line_fit_std(camera: Camera, matches: LineMatches) -> dict[str, float]:
    """Standard deviations of a camera from its line matches (focal px, centre m,
    pan/tilt/roll deg): those of a fit to them, errors shared along a line included
    (:func:`~fivepoint_sports.solve.covariance.line_fit_covariance`), times
    :data:`REAL_ERROR_FACTOR`; empty when the matches cannot fix the camera. A five-point
    camera's off-plane point is not among them: its bars are those of its lines alone."""
    cov = line_fit_covariance(camera, matches.world, matches.image, matches.normals,
                              matches.line_index)
    if cov is None:
        return {}
    return angle_std_deg(camera.with_stats(None, REAL_ERROR_FACTOR ** 2 * cov))


def residual_rms(camera: Camera, matches: LineMatches) -> float:
    """RMS distance (px) of the matched line samples to their lines, those within 3 px."""
    if not len(matches.world):
        return math.nan
    e = np.sum((camera.project(matches.world) - matches.image) * matches.normals, axis=1)
    e = e[np.abs(e) <= 3.0]
    return float(np.sqrt(np.mean(e * e))) if len(e) else math.nan
