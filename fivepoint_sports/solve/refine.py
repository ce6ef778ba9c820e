"""Refinement of one camera, focal, rotation and centre (7 parameters), by the Levenberg-Marquardt
loop of :mod:`.lm`: bundle adjustment over point correspondences (:func:`refine`) and the fit of a
court model to line pixels (:func:`refine_point_to_line`).

Chen (2016), Sec. V refines the closed-form camera by minimising the reprojection error; here
the rotation is updated as a left perturbation ``R <- exp([delta]x) R`` (a minimal, singularity-free
local parameterisation) and the Jacobian is analytic (H&Z, Sec. A6.2).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..camera import Camera, rodrigues
from .lm import Damping, levenberg_marquardt

#: parameter order of :attr:`.Camera.covariance`
PARAMETERS = ("focal_px", "rot_x", "rot_y", "rot_z", "cam_x", "cam_y", "cam_z")


def residuals_and_jacobian(f: float, R: np.ndarray, C: np.ndarray, pp: np.ndarray,
                           x: np.ndarray, X: np.ndarray,
                           jacobian: bool = True) -> tuple[np.ndarray, np.ndarray | None, float]:
    """Reprojection residuals (2M,) ordered u0, v0, u1, ... and their Jacobian (2M, 7) with
    respect to (f, delta, C). Also returns the smallest depth (<= 0: a point behind the camera).
    """
    Xc = (X - C) @ R.T
    z = Xc[:, 2]
    a = Xc[:, 0] / z
    b = Xc[:, 1] / z
    r = np.empty(2 * len(X))
    r[0::2] = f * a + pp[0] - x[:, 0]
    r[1::2] = f * b + pp[1] - x[:, 1]
    if not jacobian:
        return r, None, float(z.min())
    J = np.empty((2 * len(X), 7))
    J[0::2, 0] = a
    J[1::2, 0] = b
    # d(u, v)/d(delta) for R <- exp([delta]x) R
    J[0::2, 1] = -f * a * b
    J[0::2, 2] = f * (1.0 + a * a)
    J[0::2, 3] = -f * b
    J[1::2, 1] = -f * (1.0 + b * b)
    J[1::2, 2] = f * a * b
    J[1::2, 3] = f * a
    # d(u, v)/dC = -(f / z) (R_row - a R_2)
    fz = (f / z)[:, None]
    J[0::2, 4:7] = -fz * (R[0] - a[:, None] * R[2])
    J[1::2, 4:7] = -fz * (R[1] - b[:, None] * R[2])
    return r, J, float(z.min())


def line_residuals_and_jacobian(f: float, R: np.ndarray, C: np.ndarray, pp: np.ndarray,
                                x: np.ndarray, X: np.ndarray, n: np.ndarray,
                                jacobian: bool = True, k1: float = 0.0, k2: float = 0.0,
                                lens: bool = False,
                                ) -> tuple[np.ndarray, np.ndarray | None, float]:
    """Point-to-line residuals ``n . (pi(X) - x)`` (M,) and their Jacobian (M, 7), or (M, 8)
    with ``lens`` (the last column: d/dk1): the rows of :func:`residuals_and_jacobian`
    combined along each normal ``n`` (M, 2), without forming them (the refinement against line
    pixels spends most of its time here). ``pi`` projects through the radial lens ``k1``,
    ``k2`` of CONVENTIONS.md (0, 0: the pinhole)."""
    Xc = (X - C) @ R.T
    z = Xc[:, 2]
    a = Xc[:, 0] / z
    b = Xc[:, 1] / z
    n0, n1 = n[:, 0], n[:, 1]
    pinhole = k1 == 0.0 and k2 == 0.0
    if pinhole:
        g = 1.0
    else:
        r2 = a * a + b * b
        g = 1.0 + r2 * (k1 + k2 * r2)
    e = n0 * (f * a * g + pp[0] - x[:, 0]) + n1 * (f * b * g + pp[1] - x[:, 1])
    if not jacobian:
        return e, None, float(z.min())
    if not pinhole:  # the lens' Jacobian on (a, b) folded into the normals: d(u, v)/d(a, b) =
        # f [[g + 2 a^2 h, 2 a b h], [2 a b h, g + 2 b^2 h]], h = k1 + 2 k2 r^2
        h2 = 2.0 * (k1 + 2.0 * k2 * r2)
        m0 = n0 * (g + a * a * h2) + n1 * (a * b * h2)
        m1 = n0 * (a * b * h2) + n1 * (g + b * b * h2)
    else:
        m0, m1 = n0, n1
    J = np.empty((len(X), 8 if lens else 7))
    J[:, 0] = (n0 * a + n1 * b) * g
    J[:, 1] = m0 * (-f * a * b) + m1 * (-f * (1.0 + b * b))
    J[:, 2] = m0 * (f * (1.0 + a * a)) + m1 * (f * a * b)
    J[:, 3] = m0 * (-f * b) + m1 * (f * a)
    fz = (f / z)[:, None]
    J[:, 4:7] = m0[:, None] * (-fz * (R[0] - a[:, None] * R[2])) + \
        m1[:, None] * (-fz * (R[1] - b[:, None] * R[2]))
    if lens:
        J[:, 7] = f * (n0 * a + n1 * b) * (a * a + b * b)
    return e, J, float(z.min())


@dataclass(frozen=True)
class RefinementReport:
    """How a refinement went: iterations taken, costs (sum of squared residuals, px^2)."""

    iterations: int
    initial_cost: float
    final_cost: float
    converged: bool


#: a camera as the refinements move it: focal (px), world-to-camera rotation, centre (m)
CameraState = tuple[float, np.ndarray, np.ndarray]


def _moved(state: CameraState, delta: np.ndarray, fix_centre: bool = False
           ) -> CameraState | None:
    """``state`` moved by ``delta`` = (df, rotation vector, dC), the rotation as a left
    perturbation ``R <- exp([delta]x) R``; None where the focal length would not be positive."""
    f, R, C = state
    f_new = f + delta[0]
    if not f_new > 0:
        return None
    return f_new, rodrigues(delta[1:4]) @ R, C if fix_centre else C + delta[4:7]


@dataclass(frozen=True)
class Reprojection:
    """Bundle adjustment: the squared reprojection error of points ``X`` (M, 3) seen at
    ``x`` (M, 2)."""

    x: np.ndarray
    X: np.ndarray
    pp: np.ndarray

    def start(self, state: CameraState) -> tuple[float, np.ndarray, np.ndarray] | None:
        r, J, depth = residuals_and_jacobian(*state, self.pp, self.x, self.X)
        return (float(r @ r), J.T @ J, J.T @ r) if depth > 0 else None

    def cost(self, state: CameraState) -> float | None:
        r, _, depth = residuals_and_jacobian(*state, self.pp, self.x, self.X, False)
        return float(r @ r) if depth > 0 else None

    def normal_equations(self, state: CameraState) -> tuple[np.ndarray, np.ndarray]:
        r, J, _ = residuals_and_jacobian(*state, self.pp, self.x, self.X)
        return J.T @ J, J.T @ r

    def step(self, state: CameraState, delta: np.ndarray) -> CameraState | None:
        return _moved(state, delta)


#: a camera as the line fit moves it: :data:`CameraState` and the lens' k1
LensState = tuple[float, np.ndarray, np.ndarray, float]


@dataclass(frozen=True)
class LensPrior:
    """What the line fit assumes of k1 before the frame is seen: Gaussian, mean ``k1``,
    standard deviation ``sd`` (normalised units), as a cost term ``0.5 ((k1 - mean) / sd)^2``
    in the units of one line sample's squared pixel residual (``weight`` samples' worth: the
    data need that much evidence to move it by ``sd``)."""

    k1: float = 0.0
    sd: float = 0.1
    weight: float = 1.0

    def cost(self, k1: float) -> float:
        return 0.5 * self.weight * ((k1 - self.k1) / self.sd) ** 2


@dataclass(frozen=True)
class PointToLine:
    """A court model fitted to line pixels: the Huber cost of the distances ``n . (pi(X) - x)``
    (each row scaled by ``prior``), iteratively reweighted; ``fix_centre`` keeps C; with
    ``lens`` (a :class:`LensPrior`) k1 is adjusted too (k2 stays), else it stays."""

    x: np.ndarray
    X: np.ndarray
    n: np.ndarray
    pp: np.ndarray
    prior: np.ndarray
    huber_px: np.ndarray
    fix_centre: bool
    k2: float = 0.0
    lens: LensPrior | None = None

    def _residuals(self, state: LensState, jacobian: bool
                   ) -> tuple[np.ndarray, np.ndarray | None, float]:
        f, R, C, k1 = state
        return line_residuals_and_jacobian(f, R, C, self.pp, self.x, self.X, self.n, jacobian,
                                           k1, self.k2, self.lens is not None)

    def start(self, state: LensState) -> tuple[float, np.ndarray, np.ndarray] | None:
        e, J, depth = self._residuals(state, True)
        if depth <= 0:
            return None
        return (self._cost(e, state), *self._weighted_normal(e, J, state))

    def cost(self, state: LensState) -> float | None:
        e, _, depth = self._residuals(state, False)
        return self._cost(e, state) if depth > 0 else None

    def normal_equations(self, state: LensState) -> tuple[np.ndarray, np.ndarray]:
        e, J, _ = self._residuals(state, True)
        return self._weighted_normal(e, J, state)

    def _cost(self, e: np.ndarray, state: LensState) -> float:
        a, huber = np.abs(e), self.huber_px
        cost = float(np.sum(self.prior * np.where(a <= huber, 0.5 * e * e,
                                                   huber * (a - 0.5 * huber))))
        return cost + (self.lens.cost(state[3]) if self.lens is not None else 0.0)

    def _weighted_normal(self, e: np.ndarray, J: np.ndarray, state: LensState
                         ) -> tuple[np.ndarray, np.ndarray]:
        """The normal equations with the Huber weights at the residuals ``e`` (and the lens
        prior's term)."""
        if self.fix_centre:
            J = J[:, [0, 1, 2, 3, *range(7, J.shape[1])]]
        a, huber = np.abs(e), self.huber_px
        weights = self.prior * np.where(a <= huber, 1.0, huber / np.maximum(a, 1e-12))
        Jw = J * weights[:, None]
        JtJ, g = J.T @ Jw, Jw.T @ e
        if self.lens is not None:
            w = self.lens.weight / self.lens.sd ** 2
            JtJ[-1, -1] += w
            g[-1] += w * (state[3] - self.lens.k1)
        return JtJ, g

    def step(self, state: LensState, delta: np.ndarray) -> LensState | None:
        f, R, C, k1 = state
        moved = _moved((f, R, C), delta, self.fix_centre)
        if moved is None:
            return None
        return (*moved, k1 + delta[-1] if self.lens is not None else k1)


def _orthonormal(R: np.ndarray) -> np.ndarray:
    """The rotation nearest ``R``: re-orthonormalised against accumulated rounding."""
    U, _, Vt = np.linalg.svd(R)
    return U @ Vt


def refine(camera: Camera, image_points: Any, world_points: Any, *, max_iterations: int = 50,
           sigma_px: float | None = None, return_report: bool = False) -> Any:
    """Bundle-adjust ``camera`` (f, R, C; principal point fixed) over M >= 4 correspondences.

    Parameters
    ----------
    camera : Camera
        Starting point, e.g. from :func:`fivepoint_sports.solve_five_point`.
    image_points : (M, 2) array_like
        Pixels.
    world_points : (M, 3) array_like
        Court metres (any mix of ground and off-plane points).
    max_iterations : int
        Levenberg-Marquardt iterations at most.
    sigma_px : float, optional
        Known pixel noise for the covariance; by default estimated from the residuals,
        ``sigma^2 = cost / (2M - 7)``.
    return_report : bool
        Also return a :class:`RefinementReport`.

    Returns
    -------
    Camera
        With ``rms_px`` (over the M points) and ``covariance`` (7 x 7, in the order of
        :data:`PARAMETERS`; rotation in rad as a left perturbation). Never worse than the start:
        only steps that lower the cost are taken.
    """
    x = np.asarray(image_points, dtype=float).reshape(-1, 2)
    X = np.asarray(world_points, dtype=float).reshape(-1, 3)
    if len(x) != len(X):
        raise ValueError(f"`image_points` has {len(x)} rows but `world_points` has {len(X)}")
    if len(x) < 4:
        raise ValueError(f"refine needs at least 4 correspondences, got {len(x)}")
    if not (np.isfinite(x).all() and np.isfinite(X).all()):
        raise ValueError("`image_points` and `world_points` must be finite")
    pp = camera.principal_point
    fit = levenberg_marquardt(Reprojection(x, X, pp),
                              (camera.focal_px, camera.R.copy(), camera.centre.copy()),
                              damping=Damping(1e-4, 1e16, 1e-12),
                              max_iterations=max_iterations, min_step_ratio=1e-6)
    f, R, C = fit.state
    dof = 2 * len(x) - 7
    sigma2 = sigma_px**2 if sigma_px is not None else (fit.cost / dof if dof > 0 else math.nan)
    try:
        covariance = sigma2 * np.linalg.inv(fit.JtJ)
    except np.linalg.LinAlgError:
        covariance = np.full((7, 7), np.nan)
    refined = Camera(f, _orthonormal(R), C, pp, math.sqrt(fit.cost / len(x)), covariance)
    if return_report:
        return refined, RefinementReport(fit.iterations, fit.initial_cost, fit.cost,
                                         fit.converged)
    return refined


def refine_point_to_line(camera: Camera, world_points: Any, image_points: Any, normals: Any, *,
                         huber_px: Any = 1.5, max_iterations: int = 10,
                         weights: Any = None, fix_centre: bool = False,
                         lens: LensPrior | None = None) -> Camera:
    """Adjust f, R, C so that each world point (M, 3) projects onto the image line through its
    image point (M, 2) with unit normal (M, 2): Levenberg-Marquardt on ``n . (pi(X) - x)`` with
    Huber weights (iteratively reweighted), for fitting a court model to line pixels. A point
    correspondence enters as two rows with the normals (1, 0) and (0, 1); ``weights`` (M,)
    scale each row's squared residual; ``huber_px`` is a scalar or one per row;
    ``fix_centre`` keeps C and adjusts only f and R (a camera known to stand still). ``pi``
    projects through the camera's lens; with ``lens`` its k1 is adjusted too, under that
    prior (k2 is kept)."""
    X = np.asarray(world_points, float).reshape(-1, 3)
    x = np.asarray(image_points, float).reshape(-1, 2)
    n = np.asarray(normals, float).reshape(-1, 2)
    prior = np.ones(len(X)) if weights is None else np.asarray(weights, float).reshape(-1)
    huber = np.broadcast_to(np.asarray(huber_px, float), (len(X),))
    if len(X) < 7:
        raise ValueError(f"point-to-line refinement needs at least 7 points, got {len(X)}")
    pp = camera.principal_point
    fit = levenberg_marquardt(PointToLine(x, X, n, pp, prior, huber, fix_centre, camera.k2,
                                          lens),
                              (camera.focal_px, camera.R.copy(), camera.centre.copy(),
                               camera.k1),
                              damping=Damping(1e-3, 1e12, 1e-9),
                              max_iterations=max_iterations, min_relative_drop=1e-8)
    f, R, C, k1 = fit.state
    return Camera(f, _orthonormal(R), C, pp, k1=k1, k2=camera.k2)
