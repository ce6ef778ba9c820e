"""Off-plane reference points (goal-post tops, net-post tops, net corners, backboard corners),
measured where the ground calibration predicts them.

Every reference object of the court model is a set of straight 3-D features: post and crossbar
axes (its cylinders) and board or net edges (its quads' sides). With the camera from the ground
lines each feature is projected; across it, the image is searched for the feature's thin ridge
(bright or dark, whichever the image shows) and a line is fitted to what is found. A named point
where two features meet (a post top under a crossbar, a board corner) is the crossing of their
lines; a point at the free end of one feature (a net-post top) is where the ridge ends along the
fitted line. Points farther from their prediction than the ground calibration's uncertainty
allows are dropped.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import cv2
import numpy as np

from ..camera import Camera
from ..courts.model import Court
from .lines import fit_line
from .pixels import to_gray
from .ridge import LineEvidence

#: a feature must project at least this long (px) to be measured
MIN_FEATURE_PX = 18.0
#: half-width (px) of the search across a feature, at least, and as a share of its length
SEARCH_PX = 8.0
SEARCH_FRACTION = 0.06
#: a ridge must stand out by this many grey levels
MIN_CONTRAST = 10.0
#: a measured point may lie this far (px, or share of the image width) from its prediction
MAX_SHIFT_PX = 14.0
MAX_SHIFT_FRACTION = 0.02
#: a feature whose end lies this close (m) to a named point is measured for it
NEAR_M = 0.25


def _closest_point(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Midpoint of the closest points of the 3-D lines through a (2, 3) and b (2, 3)."""
    da, db = a[1] - a[0], b[1] - b[0]
    w0 = a[0] - b[0]
    A = np.array([[da @ da, -da @ db], [da @ db, -db @ db]])
    rhs = -np.array([da @ w0, db @ w0])
    try:
        s, t = np.linalg.solve(A, rhs)
    except np.linalg.LinAlgError:
        return a[1]
    return 0.5 * (a[0] + s * da + b[0] + t * db)


@dataclass
class FittedFeature:
    """An image line fitted to one 3-D feature: unit normal, offset, the 3-D ends and their
    projections, and the ridge profile along the fitted line (for finding a free end)."""

    normal: np.ndarray
    offset: float
    ends_world: np.ndarray
    ends_image: np.ndarray
    polarity: float
    support: float


def _features(court: Court) -> list[tuple[str, np.ndarray, np.ndarray]]:
    """(object name, 3-D start, 3-D end) of every straight feature of the reference objects."""
    out = []
    for obj in court.objects:
        for base, top, _ in obj.cylinders:
            out.append((obj.name, np.asarray(base, float), np.asarray(top, float)))
        edges = [(np.asarray(q, float)[i], np.asarray(q, float)[(i + 1) % 4])
                 for q in obj.quads for i in range(4)]
        for a, b in edges:
            # an edge two quads share (the seam down the middle of a net) is no visible edge
            shared = sum(1 for c, d in edges if (np.allclose(a, c) and np.allclose(b, d))
                         or (np.allclose(a, d) and np.allclose(b, c)))
            if shared == 1:
                out.append((obj.name, a, b))
    return out


def _sample(gray: np.ndarray, u: np.ndarray, v: np.ndarray) -> np.ndarray:
    return cv2.remap(gray, u.astype(np.float32), v.astype(np.float32), cv2.INTER_LINEAR,
                     borderMode=cv2.BORDER_REPLICATE)


def fit_feature(gray: np.ndarray, camera: Camera, start: np.ndarray, end: np.ndarray,
                ) -> FittedFeature | None:
    """Find the feature start -> end (court metres) near its projection and fit its line."""
    h, w = gray.shape
    ends = camera.project(np.stack([start, end]))
    if not np.isfinite(ends).all():
        return None
    d = ends[1] - ends[0]
    length = float(np.hypot(*d))
    if length < MIN_FEATURE_PX:
        return None
    if not ((ends >= 2).all() and (ends[:, 0] <= w - 3).all() and (ends[:, 1] <= h - 3).all()):
        return None
    tangent = d / length
    normal = np.array([-tangent[1], tangent[0]])
    reach = max(SEARCH_PX, SEARCH_FRACTION * length)
    t = np.linspace(0.1, 0.9, max(8, int(length / 3)))
    offsets = np.arange(-reach, reach + 0.5, 0.5)
    base = ends[0][None, :] + t[:, None] * d[None, :]
    pu = base[:, 0, None] + offsets[None, :] * normal[0]
    pv = base[:, 1, None] + offsets[None, :] * normal[1]
    prof = _sample(gray, pu, pv)
    k = 6  # half a ridge's width and its sides, in samples of 0.5 px
    core = prof[:, k:-k]
    response = core - 0.5 * (prof[:, :-2 * k] + prof[:, 2 * k:])
    # polarity: bright or dark ridge, whichever is stronger along the feature
    bright = np.median(response.max(axis=1))
    dark = np.median((-response).max(axis=1))
    polarity = 1.0 if bright >= dark else -1.0
    r = polarity * response
    best = np.argmax(r, axis=1)
    strength = r[np.arange(len(t)), best]
    found = strength >= MIN_CONTRAST
    if found.sum() < max(5, 0.4 * len(t)):
        return None
    pts = base[found] + offsets[k:-k][best[found], None] * normal[None, :]
    n, c = fit_line(pts)
    resid = np.abs(pts @ n - c)
    keep = resid <= max(1.5, 3 * np.median(resid))
    if keep.sum() < 5:
        return None
    n, c = fit_line(pts[keep])
    return FittedFeature(n, c, np.stack([start, end]), ends, polarity, float(found.mean()))


def free_end(gray: np.ndarray, feature: FittedFeature, at_end: int) -> np.ndarray | None:
    """Where the feature's ridge ends near its end ``at_end`` (0 or 1), along the fitted line."""
    n, c = feature.normal, feature.offset
    a, b = feature.ends_image
    # project the predicted ends on the fitted line
    a = a - (a @ n - c) * n
    b = b - (b @ n - c) * n
    d = b - a
    length = float(np.hypot(*d))
    tangent = d / length
    if at_end == 0:
        a, b, tangent = b, a, -tangent
    # walk from the middle of the feature towards the end and past it
    s = np.arange(0.5 * length, 1.25 * length, 0.5)
    line = a[None, :] + s[:, None] * tangent[None, :]
    k = 3.0
    centre = _sample(gray, line[:, 0], line[:, 1])
    left = _sample(gray, line[:, 0] + k * n[0], line[:, 1] + k * n[1])
    right = _sample(gray, line[:, 0] - k * n[0], line[:, 1] - k * n[1])
    response = feature.polarity * (centre - 0.5 * (left + right))
    on = response >= 0.5 * max(MIN_CONTRAST, float(np.median(response[: len(s) // 3 + 1])))
    if not on[: len(s) // 3 + 1].mean() > 0.6:
        return None
    # the end: the first run of >= 4 samples (2 px) off the ridge
    off = ~on
    for i in range(len(off) - 4):
        if off[i:i + 4].all():
            return line[i]
    return None


def smoothed_gray(image: np.ndarray) -> np.ndarray:
    """The float32 grey image the feature search samples."""
    return cv2.GaussianBlur(to_gray(image), (0, 0), 0.8)


def fit_features(gray: np.ndarray, camera: Camera, court: Court) -> list[FittedFeature]:
    """The reference objects' features found where ``camera`` predicts them."""
    fitted = []
    for _, start, end in _features(court):
        f = fit_feature(gray, camera, start, end)
        if f is not None:
            fitted.append(f)
    return fitted


def measure_reference_points(image: np.ndarray, evidence: LineEvidence | None, camera: Camera,
                             court: Court, gray: np.ndarray | None = None,
                             ) -> dict[str, tuple[float, float]]:
    """Named off-plane points (Z > 0) found in the image, in pixels; empty when none is."""
    gray = smoothed_gray(image) if gray is None else gray
    h, w = gray.shape
    fitted = fit_features(gray, camera, court)
    max_shift = max(MAX_SHIFT_PX, MAX_SHIFT_FRACTION * w)
    out: dict[str, tuple[float, float]] = {}
    for name, xyz in court.off_plane_points.items():
        X = np.asarray(xyz, float)
        predicted = camera.project(X[None])[0]
        if not (np.isfinite(predicted).all() and 0 <= predicted[0] < w and 0 <= predicted[1] < h):
            continue
        # features ending at the point (model axes end a post's half width off its corner)
        meeting = [(f, k) for f in fitted for k in (0, 1)
                   if np.linalg.norm(f.ends_world[k] - X) <= NEAR_M]
        point, anchor = None, None
        if len(meeting) >= 2:
            # the crossing of the two best-supported features near the point
            (f1, k1), (f2, k2) = sorted(meeting, key=lambda m: -m[0].support)[:2]
            if abs(f1.normal @ f2.normal) < math.cos(math.radians(20)):
                p = np.cross([*f1.normal, -f1.offset], [*f2.normal, -f2.offset])
                point = p[:2] / p[2]
                anchor = _closest_point(f1.ends_world, f2.ends_world)
        elif len(meeting) == 1:
            point = free_end(gray, *meeting[0])
            anchor = meeting[0][0].ends_world[meeting[0][1]]
        if point is None:
            continue
        # what was measured is the image of the features' meeting point (or end); the named
        # point lies a few centimetres from it: carry the measurement over by the camera
        point = point + predicted - camera.project(anchor[None])[0]
        if np.hypot(*(point - predicted)) <= max_shift:
            out[name] = (float(point[0]), float(point[1]))
    return out
