"""Small geometry and raster helpers of the renderer: clipping against the near plane, a
half-plane and the image box, point-in-polygon, fixed-point polygon fills, planes, smooth
random fields.
"""

from __future__ import annotations

from typing import Any

import cv2
import numpy as np

#: nearest distance (m) in front of the camera that is drawn
NEAR_M = 0.05


def clip_near(Xc: np.ndarray, near: float = NEAR_M) -> np.ndarray:
    """Sutherland-Hodgman clip of a camera-frame polygon (M, 3) to z >= near."""
    out: list[np.ndarray] = []
    m = len(Xc)
    for i in range(m):
        a, b = Xc[i], Xc[(i + 1) % m]
        ina, inb = a[2] >= near, b[2] >= near
        if ina:
            out.append(a)
        if ina != inb:
            t = (near - a[2]) / (b[2] - a[2])
            out.append(a + t * (b - a))
    return np.array(out, dtype=float).reshape(-1, 3)


def clip_halfplane(P: np.ndarray, n: np.ndarray, c: float) -> np.ndarray:
    """Clip a 2-D polygon (M, 2) to n . p + c >= 0."""
    out: list[np.ndarray] = []
    s = P @ n + c
    m = len(P)
    for i in range(m):
        j = (i + 1) % m
        if s[i] >= 0:
            out.append(P[i])
        if (s[i] >= 0) != (s[j] >= 0):
            t = s[i] / (s[i] - s[j])
            out.append(P[i] + t * (P[j] - P[i]))
    return np.array(out, dtype=float).reshape(-1, 2)


def clip_box(P: np.ndarray, w: int, h: int, pad: float) -> np.ndarray:
    """Clip a 2-D polygon to the image rectangle grown by ``pad`` pixels."""
    for n, c in (((1, 0), pad), ((-1, 0), w - 1 + pad), ((0, 1), pad), ((0, -1), h - 1 + pad)):
        if len(P) < 3:
            break
        P = clip_halfplane(P, np.array(n, dtype=float), c)
    return P


def inside_polygon(pts: np.ndarray, poly: np.ndarray) -> np.ndarray:
    """(N,) even-odd point-in-polygon test of points (N, 2) against a polygon (M, 2)."""
    x, y = pts[:, :1], pts[:, 1:2]
    x0, y0 = poly[:, 0], poly[:, 1]
    x1, y1 = np.roll(x0, -1), np.roll(y0, -1)
    straddle = (y0 > y) != (y1 > y)
    with np.errstate(divide="ignore", invalid="ignore"):
        xc = x0 + (y - y0) * (x1 - x0) / (y1 - y0)
    return (straddle & (x < xc)).sum(axis=1) % 2 == 1


def fixed_point(P: np.ndarray) -> np.ndarray:
    """Polygon (M, 2) in pixels -> int32 fixed point with 4 fractional bits (cv2 ``shift=4``)."""
    return np.round(P * 16.0).astype(np.int32)


def fill_polygon(img: np.ndarray, P: np.ndarray, colour: Any, aa: bool = True) -> None:
    cv2.fillPoly(img, [fixed_point(P)], colour, cv2.LINE_AA if aa else cv2.LINE_8, 4)


def plane_through(points: np.ndarray) -> np.ndarray:
    """(4,) plane (n, d) with n . X = d through the first three non-collinear of ``points``."""
    p0 = points[0]
    for i in range(1, len(points) - 1):
        for j in range(i + 1, len(points)):
            n = np.cross(points[i] - p0, points[j] - p0)
            if np.linalg.norm(n) > 1e-9:
                n = n / np.linalg.norm(n)
                return np.append(n, n @ p0)
    return np.array([0.0, 0.0, 1.0, p0[2]])


def smoothstep(x: np.ndarray) -> np.ndarray:
    x = np.clip(x, 0.0, 1.0)
    return x * x * (3 - 2 * x)


def low_frequency_field(rng: np.random.Generator, shape: tuple[int, int], cells: tuple[int, int],
              dtype: type = np.float32) -> np.ndarray:
    """Smooth random field of unit-ish amplitude: random values on a coarse grid, cubic resize."""
    coarse = rng.standard_normal((max(2, cells[0]), max(2, cells[1]))).astype(np.float32)
    return cv2.resize(coarse, (shape[1], shape[0]), interpolation=cv2.INTER_CUBIC).astype(dtype)
