"""Projective-geometry helpers: normalised DLT homographies, homogeneous lines, the horizon.

References: Hartley & Zisserman, *Multiple View Geometry*, 2nd ed. (H&Z), Sec. 4.1 and 4.4.
"""

from __future__ import annotations

import numpy as np

from .errors import DegenerateConfigurationError


def to_homogeneous(x: np.ndarray) -> np.ndarray:
    """(N, d) -> (N, d + 1) with a trailing 1."""
    x = np.asarray(x, dtype=float)
    return np.concatenate([x, np.ones(x.shape[:-1] + (1,))], axis=-1)


def from_homogeneous(x: np.ndarray) -> np.ndarray:
    """(N, d + 1) -> (N, d), dividing by the last coordinate (inf/nan at infinity)."""
    x = np.asarray(x, dtype=float)
    with np.errstate(divide="ignore", invalid="ignore"):
        return x[..., :-1] / x[..., -1:]


def apply_homography(H: np.ndarray, x: np.ndarray) -> np.ndarray:
    """Map (N, 2) points through the (3, 3) homography ``H``."""
    return from_homogeneous(to_homogeneous(np.asarray(x, float).reshape(-1, 2)) @ np.asarray(H).T)


def line_through(p: np.ndarray, q: np.ndarray) -> np.ndarray:
    """Homogeneous line through two (2,) or homogeneous (3,) points: ``l = p × q``."""
    p, q = np.asarray(p, float), np.asarray(q, float)
    if p.shape[-1] == 2:
        p = to_homogeneous(p)
    if q.shape[-1] == 2:
        q = to_homogeneous(q)
    return np.cross(p, q)


def intersect(l: np.ndarray, m: np.ndarray) -> np.ndarray:
    """Homogeneous intersection of two homogeneous lines: ``x = l × m`` (w = 0 if parallel)."""
    return np.cross(np.asarray(l, float), np.asarray(m, float))


def horizon(H: np.ndarray) -> np.ndarray:
    """Vanishing line of the court plane: the line through H·(1,0,0) and H·(0,1,0).

    With H signed so that visible ground points have w > 0, ``l · x < 0`` for image points ``x``
    below the horizon (on the court side).
    """
    H = np.asarray(H, float)
    return np.cross(H[:, 0], H[:, 1])


def normalising_transform(x: np.ndarray) -> np.ndarray:
    """Hartley's similarity T: centroid to the origin, mean distance sqrt(2) (H&Z Alg. 4.2)."""
    x = np.asarray(x, float).reshape(-1, 2)
    centroid = x.mean(axis=0)
    mean_dist = np.linalg.norm(x - centroid, axis=1).mean()
    if not mean_dist > 0:
        raise DegenerateConfigurationError("all points coincide: cannot normalise them")
    s = np.sqrt(2.0) / mean_dist
    return np.array([[s, 0.0, -s * centroid[0]], [0.0, s, -s * centroid[1]], [0.0, 0.0, 1.0]])


def homography_dlt(X: np.ndarray, x: np.ndarray) -> np.ndarray:
    """Normalised DLT homography mapping plane points ``X`` (N, 2) to image points ``x`` (N, 2).

    N = 4 gives the exact solution, N > 4 the algebraic least-squares one (H&Z Alg. 4.2).
    The result has unit Frobenius norm and is signed so that the points have w > 0 where
    they can (the majority sign).
    """
    X = np.asarray(X, float).reshape(-1, 2)
    x = np.asarray(x, float).reshape(-1, 2)
    if len(X) != len(x) or len(X) < 4:
        raise ValueError(f"need N >= 4 matching points, got {len(X)} plane and {len(x)} image "
                         "points")
    T_world, T_image = normalising_transform(X), normalising_transform(x)
    Xn = to_homogeneous(X) @ T_world.T
    xn = to_homogeneous(x) @ T_image.T
    n = len(X)
    A = np.zeros((2 * n, 9))
    A[0::2, 3:6] = -xn[:, 2:3] * Xn
    A[0::2, 6:9] = xn[:, 1:2] * Xn
    A[1::2, 0:3] = xn[:, 2:3] * Xn
    A[1::2, 6:9] = -xn[:, 0:1] * Xn
    _, sv, Vt = np.linalg.svd(A)
    if sv[7] < 1e-12 * sv[0]:  # a second null vector: the system is rank-deficient
        raise DegenerateConfigurationError(
            "the points do not determine a homography (three or more of them are collinear)")
    Hn = Vt[-1].reshape(3, 3)
    H = np.linalg.solve(T_image, Hn @ T_world)
    H /= np.linalg.norm(H)
    w = (to_homogeneous(X) @ H.T)[:, 2]
    return -H if np.sum(np.sign(w)) < 0 else H


def collinear(a: np.ndarray, b: np.ndarray, c: np.ndarray, rtol: float = 1e-9) -> bool:
    """True if three (2,) points lie on one line, relative to their spread."""
    a, b, c = (np.asarray(p, float) for p in (a, b, c))
    area2 = abs((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]))
    scale = max(np.sum((b - a) ** 2), np.sum((c - a) ** 2), np.sum((c - b) ** 2))
    return bool(area2 <= rtol * scale)


def polygon_area(x: np.ndarray) -> float:
    """Signed shoelace area of the (N, 2) polygon."""
    x = np.asarray(x, float)
    return 0.5 * float(np.sum(x[:, 0] * np.roll(x[:, 1], -1) - np.roll(x[:, 0], -1) * x[:, 1]))


def homographies_from_four(X: np.ndarray, x: np.ndarray, pairs: tuple[np.ndarray, np.ndarray]
                           | None = None) -> np.ndarray:
    """Exact homographies of K four-point sets at once: (K, 4, 2) plane points to (K, 4, 2)
    image points -> (K, 3, 3), unit Frobenius norm, signed so that the first point has w > 0.
    With ``pairs = (iX, ix)`` (index arrays), the homographies of the sets X[iX] to x[ix]:
    each set's basis is then computed once however often it is paired.

    The projective-basis construction (H&Z, Sec. 2.3): with A, B the matrices taking the basis
    to the plane and image points, ``H = B adj(A)``. Degenerate sets give NaN.
    """
    X = np.asarray(X, float)
    x = np.asarray(x, float)

    def basis(p: np.ndarray) -> np.ndarray:
        ph = np.concatenate([p, np.ones(p.shape[:-1] + (1,))], axis=-1)  # (K, 4, 3)
        M = np.swapaxes(ph[:, :3], 1, 2)  # columns p0 p1 p2
        lam = np.einsum("kij,kj->ki", _adjugate(M), ph[:, 3])
        return M * lam[:, None, :]

    iX, ix = pairs if pairs is not None else (slice(None), slice(None))
    H = basis(x)[ix] @ _adjugate(basis(X))[iX]
    first = X[iX, 0]
    with np.errstate(invalid="ignore", divide="ignore"):
        H /= np.sqrt(np.einsum("kij,kij->k", H, H))[:, None, None]
        w0 = H[:, 2, 0] * first[:, 0] + H[:, 2, 1] * first[:, 1] + H[:, 2, 2]
    return H * np.where(w0 < 0, -1.0, 1.0)[:, None, None]


def _adjugate(M: np.ndarray) -> np.ndarray:
    """adj(M) = det(M) M^-1 of (K, 3, 3) matrices: rows are cross products of the columns."""
    c0, c1, c2 = M[..., :, 0], M[..., :, 1], M[..., :, 2]
    return np.stack([np.cross(c1, c2), np.cross(c2, c0), np.cross(c0, c1)], axis=-2)
