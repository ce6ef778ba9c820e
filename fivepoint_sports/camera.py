"""Pinhole camera in court coordinates (see CONVENTIONS.md).

``x_cam = R (X - C)``, OpenCV axes (x right, y down, z forward), square pixels, zero skew,
``u = f x/z + cx``, ``v = f y/z + cy``.  Angles follow Chen (2016): pan (omega) is the azimuth of
the optical axis' ground trace from +X towards +Y, tilt (phi) the angle between the optical axis
and straight down, roll (theta) the horizon's angle in the image, with ``R = Rz(roll) R0``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

#: below this tilt (deg) the optical axis is taken as vertical: pan and roll are then one angle,
#: which is reported as pan (roll = 0).
STRAIGHT_DOWN_TILT_DEG = 1e-7


def rot_z(angle_rad: float) -> np.ndarray:
    """Rz(a) = [[cos a, -sin a, 0], [sin a, cos a, 0], [0, 0, 1]]."""
    c, s = math.cos(angle_rad), math.sin(angle_rad)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def level_rotation(pan_deg: float, tilt_deg: float) -> np.ndarray:
    """R0: world-to-camera rotation of a camera with a level image x axis.

    Rows are the camera axes in court coordinates: z (optical axis) has azimuth ``pan`` and makes
    the angle ``tilt`` with straight down; x is horizontal, to the right; y = z × x points down.
    """
    w, p = math.radians(pan_deg), math.radians(tilt_deg)
    z = np.array([math.sin(p) * math.cos(w), math.sin(p) * math.sin(w), -math.cos(p)])
    x = np.array([math.sin(w), -math.cos(w), 0.0])
    return np.stack([x, np.cross(z, x), z])


def rotation_from_angles(pan_deg: float, tilt_deg: float, roll_deg: float) -> np.ndarray:
    """World-to-camera rotation ``R = Rz(roll) R0(pan, tilt)``."""
    return rot_z(math.radians(roll_deg)) @ level_rotation(pan_deg, tilt_deg)


def angles_from_rotation(R: np.ndarray) -> tuple[float, float, float]:
    """(pan, tilt, roll) in degrees from a world-to-camera rotation; inverse of
    :func:`rotation_from_angles` with pan in (-180, 180], tilt in [0, 180], roll in (-180, 180].

    Looking straight down, pan and roll act alike; the angle is then reported as pan, roll 0.
    """
    R = np.asarray(R, dtype=float)
    axis = R[2]
    tilt = math.degrees(math.acos(max(-1.0, min(1.0, -axis[2]))))
    if tilt < STRAIGHT_DOWN_TILT_DEG:
        # x axis = (sin w, -cos w, 0) when roll = 0
        return _wrap180(math.degrees(math.atan2(R[0, 0], -R[0, 1]))), tilt, 0.0
    pan = math.degrees(math.atan2(axis[1], axis[0]))
    up = R[:, 2]  # world up in camera axes = (sin p sin r, -sin p cos r, -cos p)
    roll = math.degrees(math.atan2(up[0], -up[1]))
    return _wrap180(pan), tilt, _wrap180(roll)


def angle_difference_deg(a: Any, b: Any) -> np.ndarray:
    """``a - b`` in degrees, elementwise, wrapped to [-180, 180): pans either side of +-180
    differ by little. (A NumPy scalar for scalars.)"""
    return (np.asarray(a, float) - np.asarray(b, float) + 180.0) % 360.0 - 180.0


def _wrap180(deg: float) -> float:
    """Angle in (-180, 180]."""
    wrapped = math.fmod(deg, 360.0)
    if wrapped <= -180.0:
        wrapped += 360.0
    elif wrapped > 180.0:
        wrapped -= 360.0
    return wrapped


def resized_pixels(uv: Any, scale: float) -> np.ndarray:
    """Pixel positions (..., 2) in the image resized by ``scale``, as ``cv2.resize`` maps pixel
    centres: ``u' = scale u + (scale - 1) / 2``."""
    return scale * np.asarray(uv, dtype=float) + 0.5 * (scale - 1.0)


def resized_points(points: dict[str, tuple[float, float]], scale: float
                   ) -> dict[str, tuple[float, float]]:
    """Named pixel positions in the image resized by ``scale`` (:func:`resized_pixels`)."""
    return {n: (float(u), float(v)) for n, (u, v) in
            ((n, resized_pixels(uv, scale)) for n, uv in points.items())}


def is_rotation(R: np.ndarray, atol: float = 1e-9) -> bool:
    """True for a proper 3 x 3 rotation (orthonormal, det +1)."""
    R = np.asarray(R, dtype=float)
    return R.shape == (3, 3) and np.allclose(R @ R.T, np.eye(3), atol=atol) and np.linalg.det(R) > 0


def rodrigues(delta: np.ndarray) -> np.ndarray:
    """exp([delta]x), the rotation by |delta| rad about delta."""
    kx, ky, kz = (float(v) for v in delta)
    theta = math.sqrt(kx * kx + ky * ky + kz * kz)
    if theta < 1e-12:
        return np.array([[1.0, -kz, ky], [kz, 1.0, -kx], [-ky, kx, 1.0]])
    kx, ky, kz = kx / theta, ky / theta, kz / theta
    s, c = math.sin(theta), math.cos(theta)
    v = 1.0 - c
    return np.array([
        [c + kx * kx * v, kx * ky * v - kz * s, kx * kz * v + ky * s],
        [ky * kx * v + kz * s, c + ky * ky * v, ky * kz * v - kx * s],
        [kz * kx * v - ky * s, kz * ky * v + kx * s, c + kz * kz * v],
    ])


def radial_factor(ab: np.ndarray, k1: float, k2: float) -> np.ndarray:
    """``1 + k1 r^2 + k2 r^4`` of normalised points ``ab`` (N, 2): the lens' scaling of each
    point's distance from the principal point."""
    r2 = np.einsum("ij,ij->i", ab, ab)
    return 1.0 + r2 * (k1 + k2 * r2)


def fold_radius2(k1: float, k2: float) -> float:
    """The squared normalised radius where the lens' image radius stops growing (the first
    positive root of ``1 + 3 k1 s + 5 k2 s^2``; inf for a lens that never folds): beyond it
    the polynomial model folds back and means nothing."""
    a, b = 5.0 * k2, 3.0 * k1  # a s^2 + b s + 1 = 0, solved stably (a may be tiny or 0)
    disc = b * b - 4.0 * a
    if disc < 0 or (a == 0.0 and b == 0.0):
        return math.inf
    q = -0.5 * (b + math.copysign(math.sqrt(disc), b))
    roots = [1.0 / q if q != 0.0 else math.inf, q / a if a != 0.0 else math.inf]
    return min((r for r in roots if r > 0), default=math.inf)


def undistort_radius(rd: Any, k1: float, k2: float, iterations: int = 20) -> np.ndarray:
    """The undistorted normalised radius ``ru`` with ``ru (1 + k1 ru^2 + k2 ru^4) = rd``, by
    Newton's method from ``ru = rd`` (vectorised); NaN where there is none on the branch
    that starts at 0 (a strong barrel lens folds back beyond its largest image radius)."""
    rd = np.asarray(rd, dtype=float)
    ru = rd.copy()
    for _ in range(iterations):
        r2 = ru * ru
        g = ru * (1.0 + r2 * (k1 + k2 * r2)) - rd
        dg = 1.0 + r2 * (3.0 * k1 + 5.0 * k2 * r2)
        with np.errstate(divide="ignore", invalid="ignore"):
            step = g / dg
        ru = ru - step
        if np.all(np.abs(step[np.isfinite(step)]) < 1e-15):
            break
    r2 = ru * ru
    bad = ~np.isfinite(ru) | (ru < 0) | (1.0 + r2 * (3.0 * k1 + 5.0 * k2 * r2) <= 0) | (
        np.abs(ru * (1.0 + r2 * (k1 + k2 * r2)) - rd) > 1e-9 * np.maximum(rd, 1.0))
    return np.where(bad, np.nan, ru)


@dataclass(frozen=True, eq=False)
class Camera:
    """A calibrated broadcast camera.

    Parameters
    ----------
    focal_px : float
        Focal length in pixels (square pixels).
    R : (3, 3) ndarray
        World-to-camera rotation, ``x_cam = R (X - C)``.
    centre : (3,) ndarray
        Camera centre C in court metres.
    principal_point : (2,) ndarray
        (cx, cy) in pixels, origin at the top-left corner of the image.
    rms_px, covariance :
        Set by :func:`fivepoint_sports.refine`: reprojection RMS over the points used, and the
        7 x 7 covariance of (f, rotation vector (rad, a left perturbation of R), C).
    k1, k2 : float
        Radial lens distortion on normalised coordinates (CONVENTIONS.md, OpenCV's model with
        ``distCoeffs = [k1, k2, 0, 0]``): :meth:`project` distorts, :meth:`undistort` and
        :meth:`backproject_to_ground` undo it; :attr:`homography` maps to undistorted pixels.
        0 and 0: a pinhole.
    """

    focal_px: float
    R: np.ndarray
    centre: np.ndarray
    principal_point: np.ndarray
    rms_px: float | None = None
    covariance: np.ndarray | None = field(default=None, repr=False)
    k1: float = 0.0
    k2: float = 0.0

    def __post_init__(self) -> None:
        R = np.asarray(self.R, dtype=float)
        C = np.asarray(self.centre, dtype=float).reshape(-1)
        pp = np.asarray(self.principal_point, dtype=float).reshape(-1)
        if not (math.isfinite(self.focal_px) and self.focal_px > 0):
            raise ValueError(f"`focal_px` must be a positive finite number, got {self.focal_px!r}.")
        if R.shape != (3, 3) or not np.isfinite(R).all():
            raise ValueError(f"`R` must be a finite 3 x 3 rotation matrix, got shape {R.shape}.")
        if C.shape != (3,) or not np.isfinite(C).all():
            raise ValueError(f"`centre` must be 3 finite numbers, got shape {C.shape}.")
        if pp.shape != (2,) or not np.isfinite(pp).all():
            raise ValueError(f"`principal_point` must be 2 finite numbers, got shape {pp.shape}.")
        for name in ("k1", "k2"):
            value = getattr(self, name)
            if not (isinstance(value, (int, float, np.floating)) and math.isfinite(value)):
                raise ValueError(f"`{name}` must be a finite number, got {value!r}.")
            object.__setattr__(self, name, float(value))
        object.__setattr__(self, "focal_px", float(self.focal_px))
        object.__setattr__(self, "R", R)
        object.__setattr__(self, "centre", C)
        object.__setattr__(self, "principal_point", pp)

    # -- construction -------------------------------------------------------------------------
    @classmethod
    def trusted(cls, focal_px: float, R: np.ndarray, centre: np.ndarray,
                principal_point: np.ndarray) -> Camera:
        """Construct without validation, for solvers whose output is valid by construction
        (float focal, (3, 3), (3,) and (2,) float arrays)."""
        cam = object.__new__(cls)
        for name, value in (("focal_px", float(focal_px)), ("R", R), ("centre", centre),
                            ("principal_point", principal_point), ("rms_px", None),
                            ("covariance", None), ("k1", 0.0), ("k2", 0.0)):
            object.__setattr__(cam, name, value)
        return cam

    @classmethod
    def from_angles(
        cls,
        pan_deg: float,
        tilt_deg: float,
        roll_deg: float,
        centre: Any,
        focal_px: float,
        principal_point: Any,
    ) -> Camera:
        """Camera from pan/tilt/roll (deg), centre (m), focal (px) and principal point (px)."""
        return cls(focal_px, rotation_from_angles(pan_deg, tilt_deg, roll_deg), centre,
                   principal_point)

    @classmethod
    def look_at(cls, centre: Any, target: Any, focal_px: float, principal_point: Any,
                roll_deg: float = 0.0) -> Camera:
        """Camera at ``centre`` whose optical axis passes through ``target`` (court metres)."""
        d = np.asarray(target, float) - np.asarray(centre, float)
        pan = math.degrees(math.atan2(d[1], d[0]))
        tilt = math.degrees(math.atan2(math.hypot(d[0], d[1]), -d[2]))
        return cls.from_angles(pan, tilt, roll_deg, centre, focal_px, principal_point)

    @classmethod
    def from_opencv(cls, rvec: Any, tvec: Any, focal_px: float, principal_point: Any) -> Camera:
        """Camera from OpenCV's ``rvec``/``tvec`` (``x_cam = Rodrigues(rvec) X + tvec``)."""
        import cv2

        R, _ = cv2.Rodrigues(np.asarray(rvec, dtype=float).reshape(3, 1))
        t = np.asarray(tvec, dtype=float).reshape(3)
        return cls(focal_px, R, -R.T @ t, principal_point)

    @classmethod
    def from_dict(cls, d: dict[str, Any]) -> Camera:
        """Inverse of :meth:`to_dict`."""
        try:
            R = rotation_from_angles(d["pan_deg"], d["tilt_deg"], d["roll_deg"]) if "R" not in d \
                else np.asarray(d["R"], dtype=float)
            return cls(float(d["focal_px"]), R, d["centre"], d["principal_point"],
                       k1=float(d.get("k1", 0.0)), k2=float(d.get("k2", 0.0)))
        except KeyError as exc:
            raise ValueError(f"camera dict is missing the field {exc.args[0]!r}") from None

    # -- derived quantities -------------------------------------------------------------------
    @property
    def K(self) -> np.ndarray:
        """(3, 3) intrinsic matrix."""
        cx, cy = self.principal_point
        f = self.focal_px
        return np.array([[f, 0.0, cx], [0.0, f, cy], [0.0, 0.0, 1.0]])

    @property
    def tvec(self) -> np.ndarray:
        """t = -R C, so that ``x_cam = R X + t`` (OpenCV's tvec)."""
        return -self.R @ self.centre

    @property
    def rvec(self) -> np.ndarray:
        """OpenCV rotation vector (Rodrigues) of R."""
        import cv2

        return cv2.Rodrigues(self.R)[0].reshape(3)

    @property
    def dist_coeffs(self) -> np.ndarray:
        """OpenCV's distortion coefficients ``[k1, k2, 0, 0]``."""
        return np.array([self.k1, self.k2, 0.0, 0.0])

    @property
    def is_pinhole(self) -> bool:
        """No lens distortion (``k1 = k2 = 0``)."""
        return self.k1 == 0.0 and self.k2 == 0.0

    def to_opencv(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """``(K, dist, rvec, tvec)`` such that ``cv2.projectPoints(X, rvec, tvec, K, dist)``
        gives :meth:`project`'s pixels."""
        return self.K, self.dist_coeffs, self.rvec, self.tvec

    def with_lens(self, k1: float, k2: float = 0.0) -> Camera:
        """The same camera through a lens of distortion ``k1``, ``k2``."""
        return Camera(self.focal_px, self.R, self.centre, self.principal_point, self.rms_px,
                      self.covariance, k1, k2)

    @property
    def P(self) -> np.ndarray:
        """(3, 4) projection matrix K [R | -R C]."""
        return self.K @ np.column_stack([self.R, self.tvec])

    @property
    def homography(self) -> np.ndarray:
        """(3, 3) court-plane (X, Y, 1) to pixels: K [r1 r2 -R C], normalised to unit Frobenius
        norm with visible ground points at w > 0."""
        H = self.K @ np.column_stack([self.R[:, 0], self.R[:, 1], self.tvec])
        return H / np.linalg.norm(H)

    @property
    def pan_deg(self) -> float:
        return angles_from_rotation(self.R)[0]

    @property
    def tilt_deg(self) -> float:
        return angles_from_rotation(self.R)[1]

    @property
    def roll_deg(self) -> float:
        return angles_from_rotation(self.R)[2]

    @property
    def angles_deg(self) -> tuple[float, float, float]:
        """(pan, tilt, roll) in degrees."""
        return angles_from_rotation(self.R)

    @property
    def optical_axis(self) -> np.ndarray:
        """Unit optical axis in court coordinates."""
        return self.R[2].copy()

    # -- projection ---------------------------------------------------------------------------
    def to_camera(self, X: Any) -> np.ndarray:
        """(N, 3) court metres -> (N, 3) camera coordinates."""
        X = np.asarray(X, dtype=float).reshape(-1, 3)
        return (X - self.centre) @ self.R.T

    def project(self, X: Any) -> np.ndarray:
        """(N, 3) court metres -> (N, 2) pixels, through the lens. Points behind the camera,
        or beyond where the lens model folds back (:func:`fold_radius2`), give NaN."""
        Xc = self.to_camera(X)
        z = Xc[:, 2:3]
        with np.errstate(divide="ignore", invalid="ignore"):
            ab = Xc[:, :2] / z
        behind = z[:, 0] <= 0
        if not self.is_pinhole:
            behind |= np.einsum("ij,ij->i", ab, ab) > fold_radius2(self.k1, self.k2)
            ab = ab * radial_factor(ab, self.k1, self.k2)[:, None]
        uv = self.focal_px * ab + self.principal_point
        uv[behind] = np.nan
        return uv

    def project_undistorted(self, X: Any) -> np.ndarray:
        """(N, 3) court metres -> (N, 2) undistorted pixels (the pinhole's; what
        :attr:`homography` maps the ground to). Points behind the camera give NaN."""
        return Camera.trusted(self.focal_px, self.R, self.centre,
                              self.principal_point).project(X)

    def distort(self, uv: Any) -> np.ndarray:
        """(N, 2) undistorted pixels -> (N, 2) pixels through the lens."""
        uv = np.asarray(uv, dtype=float).reshape(-1, 2)
        if self.is_pinhole:
            return uv.copy()
        ab = (uv - self.principal_point) / self.focal_px
        return self.focal_px * ab * radial_factor(ab, self.k1, self.k2)[:, None] + \
            self.principal_point

    def undistort(self, uv: Any) -> np.ndarray:
        """(N, 2) pixels through the lens -> (N, 2) undistorted pixels (:func:`undistort_radius`;
        NaN where the lens folds back, beyond the image of any ray)."""
        uv = np.asarray(uv, dtype=float).reshape(-1, 2)
        if self.is_pinhole:
            return uv.copy()
        d = (uv - self.principal_point) / self.focal_px
        rd = np.hypot(d[:, 0], d[:, 1])
        ru = undistort_radius(rd, self.k1, self.k2)
        with np.errstate(divide="ignore", invalid="ignore"):
            scale = np.where(rd > 0, ru / rd, 1.0)
        return self.focal_px * d * scale[:, None] + self.principal_point

    def backproject_to_ground(self, uv: Any) -> np.ndarray:
        """(N, 2) pixels -> (N, 2) court-plane points (Z = 0) seen there; NaN above the horizon."""
        uv = self.undistort(uv)
        rays = np.column_stack([(uv - self.principal_point) / self.focal_px, np.ones(len(uv))])
        d = rays @ self.R  # camera rays in court axes (R^T r)
        with np.errstate(divide="ignore", invalid="ignore"):
            s = -self.centre[2] / d[:, 2]
        out = self.centre[:2] + s[:, None] * d[:, :2]
        out[~(s > 0)] = np.nan
        return out

    def reprojection_errors(self, x: Any, X: Any) -> np.ndarray:
        """(N,) pixel distances between observed ``x`` (N, 2) and projected ``X`` (N, 3)."""
        return np.linalg.norm(self.project(X) - np.asarray(x, dtype=float).reshape(-1, 2), axis=1)

    # -- symmetry and serialisation -----------------------------------------------------------
    def half_turned(self) -> Camera:
        """The equivalent camera for a court turned half a turn about Z (X, Y -> -X, -Y)."""
        Rz180 = np.diag([-1.0, -1.0, 1.0])
        return Camera(self.focal_px, self.R @ Rz180, Rz180 @ self.centre, self.principal_point,
                      self.rms_px, self.covariance, self.k1, self.k2)

    def resized(self, scale: float) -> Camera:
        """The camera of the image resized by ``scale`` (:func:`resized_pixels`): the same pose;
        the focal length, the RMS and the focal length's rows of the covariance scaled."""
        cov = None
        if self.covariance is not None:
            J = np.diag([scale] + [1.0] * (len(self.covariance) - 1))
            cov = J @ self.covariance @ J
        return Camera(scale * self.focal_px, self.R, self.centre,
                      resized_pixels(self.principal_point, scale),
                      None if self.rms_px is None else scale * self.rms_px, cov,
                      self.k1, self.k2)  # on normalised coordinates: the same lens

    def with_stats(self, rms_px: float | None, covariance: np.ndarray | None) -> Camera:
        """A copy carrying a residual RMS and a parameter covariance."""
        return Camera(self.focal_px, self.R, self.centre, self.principal_point, rms_px,
                      covariance, self.k1, self.k2)

    def to_dict(self) -> dict[str, Any]:
        """Plain JSON/YAML-ready dict (floats and lists only)."""
        pan, tilt, roll = self.angles_deg
        d: dict[str, Any] = {
            "focal_px": self.focal_px,
            "principal_point": self.principal_point.tolist(),
            "centre": self.centre.tolist(),
            "pan_deg": pan,
            "tilt_deg": tilt,
            "roll_deg": roll,
            "R": self.R.tolist(),
        }
        if not self.is_pinhole:
            d["k1"], d["k2"] = self.k1, self.k2
        if self.rms_px is not None:
            d["rms_px"] = float(self.rms_px)
        return d

    def __repr__(self) -> str:
        pan, tilt, roll = self.angles_deg
        c = ", ".join(f"{v:.3f}" for v in self.centre)
        lens = "" if self.is_pinhole else f", k1={self.k1:.4g}, k2={self.k2:.4g}"
        return (f"Camera(focal_px={self.focal_px:.2f}, centre=({c}), pan={pan:.3f}, "
                f"tilt={tilt:.3f}, roll={roll:.3f}{lens})")
