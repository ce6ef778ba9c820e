"""Model samples matched to the image and the camera refined on them: each projected sample
looks along its line's normal for the ridge's maximum, and the camera (f, R, C) is adjusted by
Levenberg-Marquardt on those point-to-line distances with a shrinking search range and robust
weights. Shared by the cold registration and the tracker.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import cv2
import numpy as np

from ..camera import Camera
from ..detect.ridge import LineEvidence
from ..errors import DegenerateConfigurationError
from ..solve.refine import refine_point_to_line
from .model import ModelLines

#: search half-widths (px) of the successive line refinements
REFINE_SCHEDULE = (24.0, 12.0, 6.0, 3.0)
#: Levenberg-Marquardt iterations at each search but the last
REFINE_COARSE_ITERATIONS = 4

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
    boards' foot, a shadow's edge) is not; :func:`~fivepoint_sports.detect.lines.painted_lines`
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
    camera, _ = refine_levels(camera, evidence, model, min_ridge, schedule)
    matches = match_samples(camera, evidence, model, schedule[-1], min_ridge)
    return camera, matches


def refine_levels(camera: Camera, evidence: LineEvidence, model: ModelLines, min_ridge: float,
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


def ridge_floor(evidence: LineEvidence) -> float:
    """The weakest ridge strength of the line pixels: a matched maximum must reach it."""
    vals = evidence.ridge[evidence.pixels]
    return float(np.percentile(vals, 5)) if vals.size else math.inf
