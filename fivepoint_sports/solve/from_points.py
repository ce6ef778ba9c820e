"""Calibration from any set of correspondences: the entry the detectors feed.

Three closed-form starts, each refined by bundle adjustment over every point:

- ``five_point``: Chen's method on the best-conditioned 4 + 1 subset (four ground points spanning
  the largest, least flat image quadrilateral; the off-plane point with the most parallax);
- ``homography``: no off-plane point: the ground homography (normalised DLT over all ground
  points) with the principal point known gives the focal length from the orthogonality and equal
  length of r1 and r2 (Zhang 2000, Sec. 3.1, one view, square pixels), then R and C;
- ``dlt3d``: six or more points not on one plane: the paper's 3D-calib baseline, the DLT of the
  3 x 4 projection matrix and its RQ decomposition (H&Z, Sec. 7.1 and 6.2.4).
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import scipy.linalg

from ..camera import Camera
from ..errors import DegenerateConfigurationError
from ..geometry import apply_homography, homography_dlt, to_homogeneous
from .covariance import angle_std_deg
from .five_point import solve_five_point
from .refine import refine

#: |Z| (m) below which a point counts as on the court plane
GROUND_TOL_M = 1e-6
#: at most this many ground points enter the 4-point subset search (spread-out ones first)
MAX_SUBSET_CANDIDATES = 10


@dataclass(frozen=True)
class CalibrationResult:
    """A calibrated camera with how it was obtained.

    ``method``: ``five_point``, ``homography`` or ``dlt3d``; ``subset``: indices of the points the
    closed form used (A, B, C, D, E for ``five_point``); ``residuals_px``: per-point reprojection
    error after refinement; ``std``: standard deviations of focal, centre and angles.
    """

    camera: Camera
    method: str
    n_points: int
    subset: tuple[int, ...]
    residuals_px: np.ndarray
    names: tuple[str, ...] | None = None
    std: dict[str, float] = field(default_factory=dict)

    @property
    def rms_px(self) -> float:
        return float(np.sqrt(np.mean(self.residuals_px**2)))


def _as_arrays(image_points: Any, world_points: Any) -> tuple[np.ndarray, np.ndarray,
                                                              tuple[str, ...] | None]:
    """Accept arrays, or a {name: (u, v)} mapping with a {name: (x, y, z)} mapping."""
    if isinstance(image_points, Mapping):
        if not isinstance(world_points, Mapping):
            raise ValueError("named `image_points` need `world_points` as a {name: (x, y, z)} "
                             "mapping, e.g. `court.keypoints`")
        missing = [n for n in image_points if n not in world_points]
        if missing:
            raise ValueError(f"no world coordinates for {', '.join(map(repr, missing))}")
        names = tuple(image_points)
        x = np.array([image_points[n] for n in names], dtype=float).reshape(-1, 2)
        X = np.array([world_points[n] for n in names], dtype=float).reshape(-1, 3)
        return x, X, names
    x = np.asarray(image_points, dtype=float)
    X = np.asarray(world_points, dtype=float)
    if x.ndim != 2 or x.shape[1] != 2 or X.ndim != 2 or X.shape[1] != 3 or len(x) != len(X):
        raise ValueError(f"`image_points` must be (M, 2) and `world_points` (M, 3) with the "
                         f"same M, got {x.shape} and {X.shape}")
    return x, X, None


def _min_corner_area(x: np.ndarray) -> float:
    """Smallest |twice the area| of the four corner triangles of a 4-point set (4, 2)."""
    areas = []
    for i, j, k in ((0, 1, 2), (0, 1, 3), (0, 2, 3), (1, 2, 3)):
        a, b, c = x[i], x[j], x[k]
        areas.append(abs((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])))
    return min(areas)


def _spread_order(x: np.ndarray, n: int) -> np.ndarray:
    """Indices of up to n points by farthest-point sampling (the most spread-out first)."""
    chosen = [int(np.argmax(np.linalg.norm(x - x.mean(axis=0), axis=1)))]
    dist = np.linalg.norm(x - x[chosen[0]], axis=1)
    while len(chosen) < min(n, len(x)):
        nxt = int(np.argmax(dist))
        chosen.append(nxt)
        dist = np.minimum(dist, np.linalg.norm(x - x[nxt], axis=1))
    return np.array(chosen)


def best_ground_quadruple(x: np.ndarray) -> tuple[int, int, int, int]:
    """Indices of the four image points (M, 2) whose quadrilateral is largest with no three
    corners near a line: the largest smallest-corner-triangle."""
    candidates = _spread_order(x, MAX_SUBSET_CANDIDATES) if len(x) > MAX_SUBSET_CANDIDATES \
        else np.arange(len(x))
    best, best_score = None, -1.0
    for quad in itertools.combinations(candidates.tolist(), 4):
        score = _min_corner_area(x[list(quad)])
        if score > best_score:
            best, best_score = quad, score
    assert best is not None
    return best


def camera_from_homography(H: np.ndarray, principal_point: Any,
                           image_size: tuple[int, int] | None = None) -> Camera:
    """Camera from a court-plane homography with a known principal point and square pixels.

    With b_i the columns of H in principal-point-centred pixels, r_i ~ (b_ix / f, b_iy / f, b_iz);
    r1 . r2 = 0 and |r1| = |r2| are linear in w = 1 / f^2 and are solved in least squares. A
    measured homography is never exactly a camera's, and this algebraic fit can land far from
    it in the image (a median 23 px over the frame for WC14's annotated homographies): with
    ``image_size`` (w, h) the camera is then adjusted to map the ground seen at a grid over
    the frame where H does (2.5 px).
    """
    camera = _camera_from_homography(H, principal_point)
    return camera if image_size is None else _closest_in_view(camera, H, image_size)


def _closest_in_view(camera: Camera, H: np.ndarray, image_size: tuple[int, int]) -> Camera:
    """``camera`` adjusted (Levenberg-Marquardt) to project the ground points that H maps to a
    grid over the image onto that grid, at the grid points below both horizons."""
    w, h = image_size
    uv = np.stack(np.meshgrid(np.linspace(0, w, 9), np.linspace(0, h, 6)), -1).reshape(-1, 2)
    X = to_homogeneous(uv) @ np.linalg.inv(H / np.linalg.norm(H)).T
    X /= np.abs(X).max()
    below = np.isfinite(camera.backproject_to_ground(uv)[:, 0])
    if below.sum() < 6:
        return camera
    side = np.sign(np.median(X[below, 2]))  # H's own side of its horizon, where the camera sees
    keep = below & (X[:, 2] * side > 1e-12)
    if keep.sum() < 6:
        return camera
    ground = np.column_stack([X[keep, :2] / X[keep, 2:], np.zeros(keep.sum())])
    try:
        # the grid is no measurement: no residual or covariance to report
        return refine(camera, uv[keep], ground, max_iterations=20).with_stats(None, None)
    except (DegenerateConfigurationError, ValueError, np.linalg.LinAlgError):
        return camera


def _camera_from_homography(H: np.ndarray, principal_point: Any) -> Camera:
    """The algebraic camera of :func:`camera_from_homography`."""
    H = np.asarray(H, dtype=float)
    pp = np.asarray(principal_point, dtype=float)
    scale = max(float(np.abs(pp).max()), 1.0)
    T = np.array([[1 / scale, 0, -pp[0] / scale], [0, 1 / scale, -pp[1] / scale], [0, 0, 1]])
    B = T @ H
    B /= np.linalg.norm(B)
    b1, b2, b3 = B[:, 0], B[:, 1], B[:, 2]
    a = np.array([b1[0] * b2[0] + b1[1] * b2[1],
                  b1[0] ** 2 + b1[1] ** 2 - b2[0] ** 2 - b2[1] ** 2])
    c = np.array([b1[2] * b2[2], b1[2] ** 2 - b2[2] ** 2])
    if float(a @ a) < 1e-24 or float(c @ c) < 1e-14 * float(a @ a):
        raise DegenerateConfigurationError(
            "the homography does not determine the focal length (the image plane is parallel to "
            "the court): add an off-plane point")
    w = -float(a @ c) / float(a @ a)
    if not w > 0:
        raise DegenerateConfigurationError(
            "the homography implies no real focal length: the ground points are inconsistent "
            "with a pinhole camera with this principal point")
    f = 1.0 / math.sqrt(w)
    Kinv = np.diag([1 / f, 1 / f, 1.0])
    r1, r2, t = Kinv @ b1, Kinv @ b2, Kinv @ b3
    lam = 0.5 * (np.linalg.norm(r1) + np.linalg.norm(r2))
    U, _, Vt = np.linalg.svd(np.column_stack([r1, r2]) / lam, full_matrices=False)
    r12 = U @ Vt
    t = t / lam
    if t[2] < 0:  # H had the other sign; the court must lie in front of the camera
        r12, t = -r12, -t
    R = np.column_stack([r12[:, 0], r12[:, 1], np.cross(r12[:, 0], r12[:, 1])])
    return Camera(f * scale, R, -R.T @ t, pp)


def dlt_projection(x: np.ndarray, X: np.ndarray) -> np.ndarray:
    """Normalised DLT of the 3 x 4 projection matrix from M >= 6 points not on one plane."""
    x = np.asarray(x, float).reshape(-1, 2)
    X = np.asarray(X, float).reshape(-1, 3)
    if len(x) < 6:
        raise DegenerateConfigurationError(f"the 3-D DLT needs at least 6 points, got {len(x)}")
    mx, mX = x.mean(axis=0), X.mean(axis=0)
    sx = math.sqrt(2) / np.linalg.norm(x - mx, axis=1).mean()
    sX = math.sqrt(3) / np.linalg.norm(X - mX, axis=1).mean()
    sv = np.linalg.svd((X - mX) * sX, compute_uv=False)
    if sv[2] < 1e-6 * sv[0]:
        raise DegenerateConfigurationError("the 3-D DLT needs points that are not all on one plane")
    Tx = np.array([[sx, 0, -sx * mx[0]], [0, sx, -sx * mx[1]], [0, 0, 1]])
    TX = np.diag([sX, sX, sX, 1.0])
    TX[:3, 3] = -sX * mX
    xn = to_homogeneous(x) @ Tx.T
    Xn = to_homogeneous(X) @ TX.T
    A = np.zeros((2 * len(x), 12))
    A[0::2, 0:4] = Xn
    A[0::2, 8:12] = -xn[:, 0:1] * Xn
    A[1::2, 4:8] = Xn
    A[1::2, 8:12] = -xn[:, 1:2] * Xn
    Pn = np.linalg.svd(A)[2][-1].reshape(3, 4)
    return np.linalg.solve(Tx, Pn @ TX)


def decompose_projection(P: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """P = K [R | -R C] by RQ decomposition; returns K (K[2, 2] = 1, positive diagonal), R, C."""
    P = np.asarray(P, float)
    K, R = scipy.linalg.rq(P[:, :3])
    S = np.diag(np.sign(np.diag(K)))
    K, R = K @ S, S @ R
    if np.linalg.det(R) < 0:
        R = -R
        P = -P
    C = -np.linalg.solve(P[:, :3], P[:, 3])
    return K / K[2, 2], R, C


def camera_from_dlt3d(x: np.ndarray, X: np.ndarray, principal_point: Any) -> tuple[Camera,
                                                                                    np.ndarray]:
    """The 3D-calib baseline: DLT, decomposition, focal = mean of fx and fy; also returns K."""
    K, R, C = decompose_projection(dlt_projection(x, X))
    return Camera(0.5 * (K[0, 0] + K[1, 1]), R, C, principal_point), K


_Start = tuple[str, Camera, tuple[int, ...]]


def _closed_form_starts(x: np.ndarray, X: np.ndarray, pp: np.ndarray, ground: np.ndarray,
                        off_plane: np.ndarray, allowed: set[str]
                        ) -> tuple[list[_Start], list[str]]:
    """The closed-form cameras of the points x (M, 2), X (M, 3) that apply, in the order
    ``five_point``, ``homography``, ``dlt3d`` (ties go to the earlier), each as (method,
    camera, indices of the points it used), and why those that apply failed.

    ``ground`` and ``off_plane`` index the points on and off the court plane; ``allowed``
    names the methods to try."""
    starts: list[_Start] = []
    errors: list[str] = []
    if len(ground) >= 4:
        H = None
        try:
            H = homography_dlt(X[ground, :2], x[ground])
        except DegenerateConfigurationError as exc:
            errors.append(f"homography: {exc}")
        if H is not None and "five_point" in allowed and len(off_plane):
            quad = tuple(int(ground[i]) for i in best_ground_quadruple(x[ground]))
            parallax = np.linalg.norm(x[off_plane] - apply_homography(H, X[off_plane, :2]), axis=1)
            e = int(off_plane[int(np.argmax(parallax))])
            subset = (*quad, e)
            try:
                starts.append(("five_point", solve_five_point(x[list(subset)], X[list(subset)],
                                                              pp), subset))
            except DegenerateConfigurationError as exc:
                errors.append(f"five_point: {exc}")
        if H is not None and "homography" in allowed:
            try:
                starts.append(("homography", camera_from_homography(H, pp), tuple(ground.tolist())))
            except DegenerateConfigurationError as exc:
                errors.append(f"homography: {exc}")
    if len(x) >= 6 and len(off_plane) and "dlt3d" in allowed:
        try:
            starts.append(("dlt3d", camera_from_dlt3d(x, X, pp)[0], tuple(range(len(x)))))
        except (DegenerateConfigurationError, np.linalg.LinAlgError) as exc:
            errors.append(f"dlt3d: {exc}")
    return starts, errors


def _best_refined(starts: list[_Start], x: np.ndarray, X: np.ndarray, refine_camera: bool
                  ) -> tuple[float, str, Camera, tuple[int, ...]] | None:
    """(mean squared reprojection error over the points x (M, 2), X (M, 3), method, camera,
    subset) of the start that, bundle-adjusted over all of them (if ``refine_camera`` and
    M >= 4), reprojects them best (inf where a point falls behind); None when every
    refinement failed. Ties (the same minimum from several starts) go to the earlier,
    Chen-first method."""
    best: tuple[float, str, Camera, tuple[int, ...]] | None = None
    for method, start, subset in starts:
        if refine_camera and len(x) >= 4:
            try:
                cam = refine(start, x, X)
            except DegenerateConfigurationError:
                continue
        else:
            cam = start
        err = cam.reprojection_errors(x, X)
        score = float(np.mean(err**2)) if np.isfinite(err).all() else math.inf
        if best is None or score < best[0] * (1.0 - 1e-9) - 1e-12:
            best = (score, method, cam, subset)
    return best


def calibrate_points(image_points: Any, world_points: Any, principal_point: Any, *,
                     refine_camera: bool = True, methods: tuple[str, ...] | None = None,
                     ) -> CalibrationResult:
    """Calibrate from any correspondences: the best closed form, refined over all points.

    Parameters
    ----------
    image_points : (M, 2) array_like or {name: (u, v)}
    world_points : (M, 3) array_like or {name: (x, y, z)} (e.g. ``court.keypoints``)
    principal_point : (2,) array_like
    refine_camera : bool
        Bundle-adjust over all M points (default).
    methods : tuple of str, optional
        Restrict the closed forms tried (``five_point``, ``homography``, ``dlt3d``).

    Every applicable closed form is tried; the one with the lowest refined reprojection error wins.
    Raises :class:`.DegenerateConfigurationError` when none applies.
    """
    x, X, names = _as_arrays(image_points, world_points)
    if not (np.isfinite(x).all() and np.isfinite(X).all()):
        raise DegenerateConfigurationError("the correspondences contain NaN or infinite values")
    pp = np.asarray(principal_point, dtype=float)
    ground = np.flatnonzero(np.abs(X[:, 2]) <= GROUND_TOL_M)
    off_plane = np.flatnonzero(np.abs(X[:, 2]) > GROUND_TOL_M)
    allowed = set(methods or ("five_point", "homography", "dlt3d"))
    starts, errors = _closed_form_starts(x, X, pp, ground, off_plane, allowed)
    if not starts:
        why = "; ".join(errors) if errors else (
            f"{len(ground)} ground and {len(off_plane)} off-plane points: need 4 ground points "
            "(plus off-plane ones for the five-point method) or 6 points not on one plane")
        raise DegenerateConfigurationError(f"no camera from these points: {why}")
    best = _best_refined(starts, x, X, refine_camera)
    if best is None or not math.isfinite(best[0]):
        raise DegenerateConfigurationError("no start put every point in front of the camera")
    _, method, cam, subset = best
    residuals = cam.reprojection_errors(x, X)
    std = angle_std_deg(cam) if cam.covariance is not None and 2 * len(x) > 7 else {}
    return CalibrationResult(cam, method, len(x), subset, residuals, names, std)
