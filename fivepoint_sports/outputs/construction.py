"""Chen's construction on the ground, from a camera: the camera footprint G', P0 under the
principal point, P1, the line L2 through them, and, for an off-plane point, Pe, E' and L3; the
image's outline on the ground.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ..camera import Camera

#: L2 and L3 are drawn past their outermost points by this share of their length
LINE_MARGIN = 0.15


def _ground_of_ray(centre: np.ndarray, direction: np.ndarray) -> np.ndarray:
    """(x, y) where the ray ``centre + s direction`` (s > 0) meets Z = 0; NaN if it does not
    (or only at a level ray's rounding-error distance)."""
    dz = float(direction[2]) / float(np.linalg.norm(direction))
    if not (dz < -1e-12 and centre[2] > 0.0):
        return np.full(2, np.nan)
    s = -float(centre[2]) / float(direction[2])
    return centre[:2] + s * direction[:2]


def l2_image_direction(camera: Camera) -> np.ndarray:
    """Unit image direction (pixels) of l2 at the principal point: the image of the downward
    vertical through it, i.e. towards the vanishing point of world verticals.

    With ``R = Rz(roll) R0`` it is ``(-sin roll, cos roll)`` (straight down the image for a level
    camera).  It is the camera-frame component of world 'down' across the optical axis; looking
    straight down (where that vanishes) it falls back to the image y axis.
    """
    down_cam = -camera.R[:, 2]  # world (0, 0, -1) in camera axes
    a = down_cam[:2]
    n = float(np.hypot(a[0], a[1]))
    return a / n if n > 1e-12 else np.array([0.0, 1.0])


def predicted_reference(camera: Camera, off_plane: dict[str, Any],
                        image_size: tuple[int, int]) -> tuple[str, np.ndarray, np.ndarray] | None:
    """The court's off-plane point the camera sees nearest the image centre, with its predicted
    image: ``(name, E, e)``, for Chen's construction where no off-plane point was measured
    (None when the court has none in front of the camera)."""
    if not off_plane:
        return None
    names = list(off_plane)
    E = np.array([off_plane[n] for n in names], float).reshape(-1, 3)
    e = camera.project(E)
    ok = np.isfinite(e).all(axis=1) & (camera.to_camera(E)[:, 2] > 0)
    if not ok.any():
        return None
    off_centre = np.linalg.norm(e - np.asarray(image_size, float) / 2, axis=1)
    k = int(np.argmin(np.where(ok, off_centre, np.inf)))
    return names[k], E[k], e[k]


def chen_geometry(camera: Camera,
                  reference: tuple[Any, Any] | None = None) -> dict[str, np.ndarray]:
    """Chen's (2016) ground construction for ``camera``, in court metres ((2,) arrays).

    - ``G_prime``: the camera footprint G' = (cam_x, cam_y), the foot of the camera centre.
    - ``P0``: where the optical axis meets the ground.
    - ``P1``: the ground point seen one normalised image unit (``focal_px`` pixels) from the
      principal point along l2, the image's vertical line through it
      (:func:`l2_image_direction`): the ray ``R^T (-sin roll, cos roll, 1)``, 45 degrees below
      the optical axis in the vertical plane that contains it.  That plane is vertical and holds
      the camera centre, so its ground trace L2 passes through G', P1 and P0 (collinear).
    - with ``reference = (E, e)``, an off-plane point E (x, y, z) in court metres and its image
      e (u, v) in pixels: ``Pe``, where the ray through e meets the ground
      (``camera.backproject_to_ground(e)``), and ``E_prime`` = (E_x, E_y), E's footprint.  The
      camera centre, E and Pe lie on one ray (exactly, for exact data), so their footprints
      G', E' and Pe are collinear: the line L3.

    A point the construction does not reach (the ray does not meet the ground: a level or
    upward optical axis, a camera at or below Z = 0, E above the camera) is NaN.
    """
    C = np.asarray(camera.centre, dtype=float)
    out = {"G_prime": C[:2].copy(), "P0": _ground_of_ray(C, camera.R[2])}
    a = l2_image_direction(camera)
    out["P1"] = _ground_of_ray(C, camera.R.T @ np.array([a[0], a[1], 1.0]))
    if reference is not None:
        E = np.asarray(reference[0], dtype=float).reshape(3)
        e = np.asarray(reference[1], dtype=float).reshape(1, 2)
        out["Pe"] = camera.backproject_to_ground(e)[0]
        out["E_prime"] = E[:2].copy()
    return out


def segment_through(points: list[np.ndarray], margin: float = LINE_MARGIN) -> np.ndarray | None:
    """(2, 2) segment along the line through ``points`` (finite ones), spanning them and
    ``margin`` of that span beyond each end; ``None`` with fewer than two distinct points."""
    pts = [np.asarray(p, float) for p in points if p is not None and np.isfinite(p).all()]
    if len(pts) < 2:
        return None
    P = np.array(pts)
    d = P[:, None, :] - P[None, :, :]
    i, j = np.unravel_index(np.argmax(np.einsum("ijk,ijk->ij", d, d)), d.shape[:2])
    u = P[j] - P[i]
    span = float(np.linalg.norm(u))
    if span < 1e-9:
        return None
    u /= span
    t = (P - P[i]) @ u
    lo, hi = float(t.min()), float(t.max())
    pad = margin * (hi - lo)
    return np.array([P[i] + (lo - pad) * u, P[i] + (hi + pad) * u])


def ground_footprint(camera: Camera, image_size: tuple[int, int],
                     max_depth_m: float) -> np.ndarray | None:
    """The image outline on the ground: (K, 2) court-metre vertices of a closed polygon (first
    vertex repeated last), or ``None`` when no part of the image sees the ground.

    The image rectangle is clipped to the part that sees the ground at a camera depth of at
    most ``max_depth_m`` (below the horizon, and not farther than that), then back-projected.
    Depth is linear in the image (``depth = -C_z / d_z`` with d_z linear in pixels), so the clip
    is a half-plane bounded by a line parallel to the horizon, and the ground is a plane, so
    straight image edges map to straight ground edges: the polygon's vertices are exact, no
    sampling of the edges is needed.
    """
    C = camera.centre
    if not (C[2] > 0 and max_depth_m > 0):
        return None
    w, h = image_size
    cx, cy = camera.principal_point
    f = camera.focal_px
    r3 = camera.R[:, 2]  # d_z = r3 . (x, y, 1) for the normalised ray (x, y, 1)

    def g(p: np.ndarray) -> float:  # <= 0 inside: sees the ground within max_depth_m
        return float(r3[0] * (p[0] - cx) / f + r3[1] * (p[1] - cy) / f + r3[2]
                     + C[2] / max_depth_m)

    poly = [np.array(p, float) for p in ((0, 0), (w, 0), (w, h), (0, h))]
    clipped: list[np.ndarray] = []
    for k, p in enumerate(poly):
        q = poly[(k + 1) % len(poly)]
        gp, gq = g(p), g(q)
        if gp <= 0:
            clipped.append(p)
        if (gp <= 0) != (gq <= 0):
            clipped.append(p + (gp / (gp - gq)) * (q - p))
    if len(clipped) < 3:
        return None
    ground = camera.backproject_to_ground(np.array(clipped))
    ground = ground[np.isfinite(ground).all(axis=1)]
    if len(ground) < 3:
        return None
    return np.vstack([ground, ground[:1]])
