"""Error bars of a refined camera: standard deviations of focal, centre and pan/tilt/roll from
its covariance, and the covariance of a camera fitted to line samples whose errors are shared
along each line.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ..camera import Camera, angle_difference_deg, rodrigues
from .refine import line_residuals_and_jacobian

#: the keys of :func:`angle_std_deg` (and of ``FrameResult.std``), in its order
STD_NAMES = ("focal_px", "cam_x", "cam_y", "cam_z", "pan_deg", "tilt_deg", "roll_deg")


def angle_std_deg(camera: Camera) -> dict[str, float]:
    """Standard deviations of focal, centre and pan/tilt/roll from ``camera.covariance``.

    The angle deviations propagate the rotation block through the (numerically differentiated)
    map from the rotation perturbation to (pan, tilt, roll).
    """
    cov = camera.covariance
    if cov is None:
        raise ValueError("the camera carries no covariance: run `refine` first")
    base = np.array(camera.angles_deg)
    eps = 1e-7
    D = np.empty((3, 3))
    for i in range(3):
        delta = np.zeros(3)
        delta[i] = eps
        pert = Camera(camera.focal_px, rodrigues(delta) @ camera.R, camera.centre,
                      camera.principal_point)
        D[:, i] = angle_difference_deg(pert.angles_deg, base) / eps
    angle_cov = D @ cov[1:4, 1:4] @ D.T
    std = np.sqrt(np.clip(np.diag(cov), 0, None))
    a_std = np.sqrt(np.clip(np.diag(angle_cov), 0, None))
    return dict(zip(STD_NAMES, map(float, [std[0], *std[4:7], *a_std])))


#: the least error (px) a whole line's samples share: the paint a little off the model's line,
#: a blurred or bent stretch. Measured on WC14: over the 31 frames with 10 or more court lines
#: matched, the between-line variance of the residuals averages 0.68 px^2 (0.83 px), the
#: within-line noise 0.72 px
LINE_ERROR_PX = 0.75
#: the normal matrix (columns scaled to unit diagonal) counts as singular when its smallest
#: eigenvalue is below this fraction of its largest
SINGULAR_RATIO = 1e-10


def line_fit_covariance(camera: Camera, world_points: Any, image_points: Any, normals: Any,
                        line_index: Any, *, inlier_px: float = 3.0, fix_centre: bool = False,
                        line_error_px: float = LINE_ERROR_PX, lens: bool = False,
                        ) -> np.ndarray | None:
    """Covariance (7 x 7, in the order of :data:`.PARAMETERS`) of a camera fitted to line samples
    (as by :func:`.refine_point_to_line`), with errors shared along each line: the residuals
    are modelled as a per-line offset (variance ``sa2``) plus independent noise (``se2``), so
    ``cov = se2 B + sa2 B (sum_l S_l S_l^T) B`` with ``B = (J^T J)^-1`` and ``S_l`` the sum of
    the Jacobian rows of line ``l``. ``se2`` is the within-line variance of the residuals;
    ``sa2`` the between-line one where the lines outnumber the parameters by 3, never below
    ``line_error_px`` squared. Samples farther than ``inlier_px`` from their line are left
    out; ``fix_centre``: C is known (zero rows and columns). The residuals are those through
    the camera's lens; with ``lens`` its k1 is a parameter too (8 x 8, k1 last). None when the
    samples cannot fix the camera."""
    columns = [0, 1, 2, 3] + ([] if fix_centre else [4, 5, 6]) + ([7] if lens else [])
    model = _line_error_model(camera, world_points, image_points, normals, line_index,
                              inlier_px, columns, line_error_px)
    if model is None:
        return None
    se2, sa2, JtJ, S = model
    k = len(JtJ)
    if _scaled_normal(JtJ)[2] < k:  # some combination of parameters is not fixed
        return None
    B = np.linalg.inv(JtJ)
    block = se2 * B + sa2 * B @ (S.T @ S) @ B
    cov = np.zeros((8, 8) if lens else (7, 7))
    cov[np.ix_(columns, columns)] = block
    return cov


def line_sample_variance(camera: Camera, world_points: Any, image_points: Any, normals: Any,
                         line_index: Any, *, inlier_px: float = 3.0,
                         line_error_px: float = LINE_ERROR_PX) -> float | None:
    """The variance (px^2) per line sample that, were the samples independent, would give a
    fit to them the spread :func:`line_fit_covariance` gives it:
    ``se2 + sa2 tr(B S^T S) / rank``, the mean of the eigenvalues of that covariance relative
    to ``B``, over the ``rank`` directions the samples fix (``B`` a pseudo-inverse). What a
    line sample's unit weight stands for, for weighing other measurements beside it; None
    without samples to model."""
    model = _line_error_model(camera, world_points, image_points, normals, line_index,
                              inlier_px, list(range(7)), line_error_px)
    if model is None:
        return None
    se2, sa2, JtJ, S = model
    normal, scale, rank = _scaled_normal(JtJ)
    B = np.linalg.pinv(normal, rcond=SINGULAR_RATIO)
    StS = S.T @ S / np.outer(scale, scale)
    return se2 + sa2 * float(np.trace(B @ StS)) / max(rank, 1)


def _scaled_normal(JtJ: np.ndarray) -> tuple[np.ndarray, np.ndarray, int]:
    """The normal matrix with its parameters in comparable units (unit diagonal), the scale of
    each, and its rank: the eigenvalues above :data:`SINGULAR_RATIO` of the largest."""
    scale = np.sqrt(np.maximum(JtJ.diagonal(), 1e-300))
    normal = JtJ / np.outer(scale, scale)
    eig = np.linalg.eigvalsh(normal)
    return normal, scale, int(np.sum(eig > SINGULAR_RATIO * eig[-1]))


def _line_error_model(camera: Camera, world_points: Any, image_points: Any, normals: Any,
                      line_index: Any, inlier_px: float, columns: list[int],
                      line_error_px: float,
                      ) -> tuple[float, float, np.ndarray, np.ndarray] | None:
    """``(se2, sa2, J^T J, S)`` of :func:`line_fit_covariance` over the parameters
    ``columns`` (of f, the rotation, C, k1); None with no more inlying samples than
    parameters."""
    k = len(columns)
    X = np.asarray(world_points, float).reshape(-1, 3)
    x = np.asarray(image_points, float).reshape(-1, 2)
    n = np.asarray(normals, float).reshape(-1, 2)
    lines = np.asarray(line_index).reshape(-1)
    e, J, _ = line_residuals_and_jacobian(camera.focal_px, camera.R, camera.centre,
                                          camera.principal_point, x, X, n, True, camera.k1,
                                          camera.k2, lens=7 in columns)
    keep = np.abs(e) <= inlier_px
    e, J, lines = e[keep], J[np.ix_(keep, columns)], lines[keep]
    if len(e) <= k:
        return None
    _, group = np.unique(lines, return_inverse=True)
    group = group.reshape(-1)
    n_lines = int(group.max()) + 1
    count = np.bincount(group)
    mean = np.bincount(group, e) / count
    se2 = float(np.sum((e - mean[group]) ** 2)) / max(len(e) - n_lines, 1)
    sa2 = line_error_px ** 2
    if n_lines >= k + 3:  # the fit absorbs k of the lines' offsets
        sa2 = max(sa2, (float(np.sum(count * mean ** 2)) / (n_lines - k) - se2) /
                  float(count.mean()))
    S = np.zeros((n_lines, k))
    np.add.at(S, group, J)
    return se2, sa2, J.T @ J, S
