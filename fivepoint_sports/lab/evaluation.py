"""Evaluation metrics for single-frame calibration: pitch IoU, keypoint and camera errors.

Every homography here maps court-plane points ``(X, Y, 1)`` (metres, CONVENTIONS.md court frame)
to image pixels, signed so that ground points in front of the camera have ``w > 0``.  The two IoU
measures are those of the sports-field registration literature:

* **IoU_part** -- the part of the pitch seen in the image: GT against prediction, compared on the
  pitch plane.  Used by Homayounfar et al. (CVPR 2017), Sharma et al. (WACV 2018), Chen & Little
  (SCCvSD, CVPRW 2019; ``IouUtil.iou_on_template_uot`` in lood339/SCCvSD), Jiang et al.
  (sportsfield_release, WACV 2020), Chu et al. (KpSFR, CVPRW 2022).
* **IoU_whole** -- the whole pitch as the prediction draws it into the image, read back onto the
  ground with the GT homography, against the pitch itself: the template warped by
  ``H_gt^-1 H_pred``.  Same sources (Homayounfar et al., SCCvSD, sportsfield_release, KpSFR).

Both are rasterised on a grid of the pitch plane (cell centres, ``cell_m`` apart) and computed
with vectorised numpy, with the sign of ``w`` respected (a point that a homography sends behind
the camera -- above the horizon -- is never "seen"); the reference implementations warp image
masks with ``cv2.warpPerspective`` / ``grid_sample``, which ignore that sign.

The other helpers: projecting court points through a homography, per-keypoint pixel errors,
camera errors (relative focal, position, rotation angle) and robust summaries.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable, Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..camera import Camera
from ..courts.model import Court

#: default pitch (FIFA 105 x 68 m); the WC14 annotation template is 115 x 74 yd
DEFAULT_LENGTH_M = 105.0
DEFAULT_WIDTH_M = 68.0
#: the WorldCup 2014 (Homayounfar et al.) template, 115 x 74 yd, in metres
WC14_TEMPLATE_M = (115 * 0.9144, 74 * 0.9144)
DEFAULT_CELL_M = 0.25

ImageSize = tuple[int, int]


def as_homography(H: Any) -> np.ndarray:
    """``H`` as a finite (3, 3) float array (ValueError otherwise)."""
    M = np.asarray(H, dtype=float)
    if M.shape != (3, 3) or not np.isfinite(M).all():
        raise ValueError(f"expected a finite 3 x 3 homography, got shape {M.shape}")
    return M


def orient_homography(H: Any, image_size: ImageSize) -> np.ndarray:
    """``H`` with the sign of CONVENTIONS.md: visible ground points have ``w > 0``.

    A homography is defined up to scale, sign included, but which half-plane of the court is "in
    front of the camera" depends on the sign.  A broadcast camera looks down, so the middle of
    the image's bottom edge always sees the ground: ``H`` is negated if that pixel back-projects
    to ``w < 0``.  (For a camera looking up, with the horizon below the image, this would be
    wrong; no sports camera does that.)  A correctly signed ``H`` is returned unchanged.
    """
    M = as_homography(H)
    w, h = image_size
    try:
        back = np.linalg.solve(M, np.array([w / 2.0, float(h), 1.0]))
    except np.linalg.LinAlgError:
        return M
    return -M if back[2] < 0 else M


def apply_homography_w(H: np.ndarray, X: np.ndarray, Y: np.ndarray
                       ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Homogeneous image of the plane points ``(X, Y)`` (arrays of any one shape): (x, y, w)."""
    x = H[0, 0] * X + H[0, 1] * Y + H[0, 2]
    y = H[1, 0] * X + H[1, 1] * Y + H[1, 2]
    w = H[2, 0] * X + H[2, 1] * Y + H[2, 2]
    return x, y, w


def project_plane_points(H: Any, XY: Any) -> np.ndarray:
    """(N, 2) court-plane points (m) -> (N, 2) pixels through ``H``; NaN where ``w <= 0``
    (behind the camera / above the horizon)."""
    M = as_homography(H)
    P = np.asarray(XY, dtype=float).reshape(-1, 2)
    x, y, w = apply_homography_w(M, P[:, 0], P[:, 1])
    with np.errstate(divide="ignore", invalid="ignore"):
        uv = np.column_stack([x / w, y / w])
    uv[~(w > 0)] = np.nan
    return uv


def back_project_pixels(H: Any, uv: Any) -> np.ndarray:
    """(N, 2) pixels -> (N, 2) court-plane points through ``H^-1``; NaN where the pixel does
    not see the ground in front of the camera (or ``H`` is singular)."""
    M = as_homography(H)
    p = np.asarray(uv, dtype=float).reshape(-1, 2)
    try:
        Minv = np.linalg.inv(M)
    except np.linalg.LinAlgError:
        return np.full_like(p, np.nan)
    X, Y, W = apply_homography_w(Minv, p[:, 0], p[:, 1])
    with np.errstate(divide="ignore", invalid="ignore"):
        out = np.column_stack([X / W, Y / W])
    out[~(W > 0)] = np.nan
    return out


def project_court_keypoints(H: Any, court: Court, names: Iterable[str] | None = None
                            ) -> dict[str, tuple[float, float]]:
    """Pixels of the court's ground keypoints (Z = 0) through ``H``, by name.

    ``names`` restricts the set (points off the ground are skipped: a homography cannot project
    them).  Points behind the camera are left out.
    """
    pts = court.keypoints
    chosen = list(names) if names is not None else list(pts)
    chosen = [n for n in chosen if n in pts and abs(pts[n][2]) < 1e-9]
    if not chosen:
        return {}
    uv = project_plane_points(H, [pts[n][:2] for n in chosen])
    return {n: (float(u), float(v)) for n, (u, v) in zip(chosen, uv) if np.isfinite(u)}


def inside_image(u: np.ndarray, v: np.ndarray, image_size: ImageSize) -> np.ndarray:
    """Boolean mask of pixel positions inside ``[0, w] x [0, h]``."""
    w, h = image_size
    return (u >= 0) & (u <= w) & (v >= 0) & (v <= h)


def plane_grid(half_x: float, half_y: float, cell_m: float) -> tuple[np.ndarray, np.ndarray]:
    """Cell centres of a regular grid covering ``[-half_x, half_x] x [-half_y, half_y]``, as
    two 2-D arrays (X, Y); the cells tile the rectangle exactly when ``cell_m`` divides it,
    else the last cell overhangs by less than one cell."""
    if not cell_m > 0:
        raise ValueError("cell_m must be positive")
    nx = max(1, int(math.ceil(2 * half_x / cell_m - 1e-9)))
    ny = max(1, int(math.ceil(2 * half_y / cell_m - 1e-9)))
    xs = -half_x + (np.arange(nx) + 0.5) * (2 * half_x / nx)
    ys = -half_y + (np.arange(ny) + 0.5) * (2 * half_y / ny)
    return np.meshgrid(xs, ys)


def _visible(H: np.ndarray, X: np.ndarray, Y: np.ndarray, image_size: ImageSize) -> np.ndarray:
    """Plane points that ``H`` sends inside the image and in front of the camera (w > 0)."""
    x, y, w = apply_homography_w(H, X, Y)
    ok = w > 0
    with np.errstate(divide="ignore", invalid="ignore"):
        u = np.where(ok, x / np.where(ok, w, 1.0), np.nan)
        v = np.where(ok, y / np.where(ok, w, 1.0), np.nan)
    return ok & inside_image(u, v, image_size)


def _visible_through(camera: Camera, X: np.ndarray, Y: np.ndarray, image_size: ImageSize
                     ) -> np.ndarray:
    """Plane points that ``camera`` projects, through its lens, inside the image."""
    uv = camera.project(np.column_stack([X.ravel(), Y.ravel(), np.zeros(X.size)]))
    u, v = uv[:, 0].reshape(X.shape), uv[:, 1].reshape(X.shape)
    with np.errstate(invalid="ignore"):
        return np.isfinite(u) & inside_image(u, v, image_size)


def _iou(a: np.ndarray, b: np.ndarray) -> float:
    union = int(np.count_nonzero(a | b))
    if union == 0:
        return float("nan")
    return int(np.count_nonzero(a & b)) / union


def iou_part(H_gt: Any, H_pred: Any, image_size: ImageSize,
             court_length: float = DEFAULT_LENGTH_M, court_width: float = DEFAULT_WIDTH_M,
             cell_m: float = DEFAULT_CELL_M, orient: bool = True) -> float:
    """IoU of the pitch area seen in the image, GT against prediction, on the pitch plane.

    Definition (P the pitch rectangle ``[-L/2, L/2] x [-W/2, W/2]``, I the image rectangle
    ``[0, w] x [0, h]``)::

        A = { X in P : H_gt X lies in I with w > 0 }      = P ∩ H_gt^-1(I)
        B = { X in P : H_pred X lies in I with w > 0 }    = P ∩ H_pred^-1(I)
        IoU_part = |A ∩ B| / |A ∪ B|

    the areas counted on a grid of ``cell_m`` cells over P.  This is the "IoU_part" of
    Homayounfar et al. (2017) and of SCCvSD (Chen & Little 2019, ``iou_on_template_uot``, which
    warps an all-white frame onto the 115 x 74 yd template with each homography's inverse and
    compares the masks); here the test "in front of the camera" (``w > 0``) is explicit.  It only
    judges the part of the pitch in view, so it is blind to errors outside it.

    Parameters
    ----------
    H_gt, H_pred : (3, 3)
        Court plane (X, Y, 1) in metres -> image pixels.  Scale-invariant; with ``orient`` the
        sign is normalised by :func:`orient_homography`, so any non-zero multiple gives the
        same IoU.  ``H_pred`` may be a :class:`.Camera`: B is then what it projects into the
        image through its lens (a homography maps to undistorted pixels).
    image_size : (w, h)
        Image width and height, pixels.
    court_length, court_width : float
        The pitch, metres (for WC14 use :data:`WC14_TEMPLATE_M`, the annotation template).
    cell_m : float
        Grid cell (m).  0.25 m: 420 x 272 cells on a full pitch.

    Returns
    -------
    float
        In [0, 1]; NaN when neither homography sees any of the pitch; 0 for a singular or
        non-finite prediction.
    """
    Hg = as_homography(H_gt)
    if orient:
        Hg = orient_homography(Hg, image_size)
    X, Y = plane_grid(court_length / 2, court_width / 2, cell_m)
    if isinstance(H_pred, Camera):
        return _iou(_visible(Hg, X, Y, image_size), _visible_through(H_pred, X, Y, image_size))
    try:
        Hp = as_homography(H_pred)
    except ValueError:
        return 0.0
    if orient:
        Hp = orient_homography(Hp, image_size)
    return _iou(_visible(Hg, X, Y, image_size), _visible(Hp, X, Y, image_size))


def iou_whole(H_gt: Any, H_pred: Any, image_size: ImageSize,
              court_length: float = DEFAULT_LENGTH_M, court_width: float = DEFAULT_WIDTH_M,
              cell_m: float = DEFAULT_CELL_M, margin: float = 1.0, orient: bool = True) -> float:
    """IoU of the whole pitch as the prediction places it, seen through the GT, and the pitch.

    Definition (P the pitch rectangle, G a grid over P enlarged by ``margin`` times the pitch's
    length and width on every side, so that a prediction that puts the pitch elsewhere is
    penalised for the area it covers there)::

        M = H_pred^-1 · H_gt                     (both signed so that visible ground has w > 0)
        A = P
        B = { X in G : (Y1, Y2, Y3) = M (X, Y, 1) has Y3 > 0 and (Y1 / Y3, Y2 / Y3) in P }
          = (H_gt^-1 H_pred)(P)         -- the template warped by H_gt^-1 · H_pred
        IoU_whole = |A ∩ B| / |A ∪ B|

    ``Y3 > 0`` says that the two homographies agree on which side of the camera the ray of X
    lies: for a ground point in front of the true camera (``w_gt > 0``) it means that the pixel
    where X appears is, for the prediction, ground in front of its camera; a ground point behind
    the true camera (``w_gt < 0``; a broadcast camera at the half-way line panned towards one
    goal has the near corner at the other end behind it) is matched through the same ray
    extended backwards.  So identical homographies give B = P exactly, whatever the view.

    Which way round, and why: ``H_pred`` draws the pitch P into the image (the overlay a
    viewer would see); ``H_gt^-1`` reads that drawing back onto the real ground.  So B is the
    ground area the prediction *claims* is pitch, in true court coordinates, and the IoU compares
    it with where the pitch really is.  A ground point X belongs to B when the pixel where it
    truly appears (``H_gt X``) is, according to the prediction, a pitch point
    (``H_pred^-1 H_gt X`` in P).  This is "IoU_whole" as Homayounfar et al. (2017) and SCCvSD
    (Chen & Little 2019) describe it: the whole template warped by ``H_gt^-1 · H_pred`` against
    the template (the SCCvSD repository's code implements only IoU_part).  sportsfield_release
    (Jiang et al. 2020, ``utils/metrics.py``) rasterises it on a template zoomed out 4 x (a
    margin of 1.5 template sizes on each side; 1 here by default).  Implementations are not
    consistent about warping with this matrix or its inverse; both give the same IoU for shifts
    and for scalings about the centre, and agree to first order in small errors.

    Properties: a pure shift of the pitch by d along X gives ``(L - d) / (L + d)``.  The half
    turn (X, Y) -> (-X, -Y) maps the pitch onto itself, so IoU_whole cannot see a left/right
    swap (IoU_part does).  The grid is ``(1 + 2 margin)^2`` times the pitch: ~1 M cells at
    0.25 m and margin 1, ~40 ms.

    Parameters
    ----------
    H_gt, H_pred, image_size, court_length, court_width, cell_m, orient :
        As in :func:`iou_part`; ``image_size`` is only used to fix the sign of the homographies.
    margin : float
        Width of the band around the pitch, as a fraction of its length (along X) and width
        (along Y), included in the grid.  A prediction covering area beyond it is undercounted.

    Returns
    -------
    float
        In [0, 1]; 0 for a singular or non-finite prediction.
    """
    Hg = as_homography(H_gt)
    try:
        Hp = as_homography(H_pred)
        if orient:
            Hp = orient_homography(Hp, image_size)
        Hp_inv = np.linalg.inv(Hp)
    except (ValueError, np.linalg.LinAlgError):
        return 0.0
    if not np.isfinite(Hp_inv).all():
        return 0.0
    if orient:
        Hg = orient_homography(Hg, image_size)
    half_l, half_w = court_length / 2, court_width / 2
    X, Y = plane_grid(half_l * (1 + 2 * margin), half_w * (1 + 2 * margin), cell_m)
    in_pitch = (np.abs(X) <= half_l) & (np.abs(Y) <= half_w)
    # image of X under the GT (homogeneous, not divided: its sign matters), then back onto
    # the ground with the prediction
    bx, by, bw = apply_homography_w(Hp_inv @ Hg, X, Y)
    ok = bw > 0
    safe = np.where(ok, bw, 1.0)
    claimed = ok & (np.abs(bx / safe) <= half_l) & (np.abs(by / safe) <= half_w)
    return _iou(in_pitch, claimed)



def pixels_on_ground(H: Any, image_size: ImageSize) -> np.ndarray:
    """(h, w, 2): the court point (m) each pixel centre sees through ``H`` (or a
    :class:`.Camera`, through its lens), NaN where it does not see the ground in front of the
    camera (above the horizon). Computed once a frame, for every region scored on it."""
    w, h = image_size
    v, u = np.mgrid[0:h, 0:w]
    pixels = np.column_stack([u.ravel(), v.ravel()]).astype(float)
    if isinstance(H, Camera):
        return H.backproject_to_ground(pixels).reshape(h, w, 2)
    ground = back_project_pixels(orient_homography(H, image_size), pixels)
    return ground.reshape(h, w, 2)


def region_mask(ground: np.ndarray, inside: Callable[[np.ndarray, np.ndarray], np.ndarray]
                ) -> np.ndarray:
    """(h, w) bool: the pixels whose ground point (:func:`pixels_on_ground`) lies in a court
    region, ``inside(X, Y)`` on arrays of court metres; pixels above the horizon are outside."""
    X, Y = ground[..., 0], ground[..., 1]
    with np.errstate(invalid="ignore"):
        mask = np.asarray(inside(X, Y), bool)
    return mask & np.isfinite(X)


def polygons_mask(polygons: Iterable[Any], image_size: ImageSize) -> np.ndarray:
    """(h, w) bool: the pixels (centres) that annotated polygons (each a flat ``[x, y, x, y,
    ...]`` list or an (N, 2) array, pixels) cover."""
    import cv2

    w, h = image_size
    mask = np.zeros((h, w), np.uint8)
    for poly in polygons:
        pts = np.round(np.asarray(poly, float).reshape(-1, 2)).astype(np.int32)
        if len(pts) >= 3:
            cv2.fillPoly(mask, [pts], 1)
    return mask.astype(bool)


def region_iou(ground: np.ndarray, inside: Callable[[np.ndarray, np.ndarray], np.ndarray],
               polygons: Iterable[Any]) -> float:
    """IoU in the image of a court region as a camera draws it (:func:`region_mask` of its
    :func:`pixels_on_ground`) and the annotated polygons of that region
    (:func:`polygons_mask`): the score of a calibration against region annotations
    (basketball's court, paint, three-point area); NaN where neither covers a pixel."""
    h, w = ground.shape[:2]
    pred = region_mask(ground, inside)
    gt = polygons_mask(polygons, (w, h))
    union = int(np.count_nonzero(pred | gt))
    return float(np.count_nonzero(pred & gt)) / union if union else float("nan")


def shift_homography(H: Any, dx: float, dy: float = 0.0) -> np.ndarray:
    """``H · T``, T the court-plane translation by (dx, dy): the homography of a camera that
    sees the pitch shifted by (-dx, -dy) (a point X is drawn where H draws X + d)."""
    T = np.array([[1.0, 0.0, dx], [0.0, 1.0, dy], [0.0, 0.0, 1.0]])
    return as_homography(H) @ T


def half_turn_homography(H: Any) -> np.ndarray:
    """``H · diag(-1, -1, 1)``: the same view of the court turned half a turn about Z."""
    return as_homography(H) @ np.diag([-1.0, -1.0, 1.0])


def keypoint_errors(pred: Mapping[str, Any], gt: Mapping[str, Any]) -> dict[str, float]:
    """Pixel distance between predicted and GT positions of every keypoint named in both.

    Values are ``(u, v)`` (extra items, such as a visibility flag, are ignored).  Names whose
    prediction or GT is not finite are left out.
    """
    names = [n for n in pred if n in gt]
    if not names:
        return {}
    p = np.array([[float(pred[n][0]), float(pred[n][1])] for n in names])
    g = np.array([[float(gt[n][0]), float(gt[n][1])] for n in names])
    d = np.hypot(p[:, 0] - g[:, 0], p[:, 1] - g[:, 1])
    return {n: float(e) for n, e in zip(names, d) if np.isfinite(e)}


def project_camera_points(camera: Camera, points: Mapping[str, Any]
                          ) -> dict[str, tuple[float, float]]:
    """Pixels of named court points ``{name: (x, y[, z])}`` through a camera (z defaults to
    0); points behind it are left out."""
    names = list(points)
    if not names:
        return {}
    X = np.array([[float(c) for c in points[n]] + [0.0] * (3 - len(points[n])) for n in names])
    uv = camera.project(X[:, :3])
    return {n: (float(u), float(v)) for n, (u, v) in zip(names, uv) if np.isfinite(u)}


def rotation_angle_deg(R1: Any, R2: Any) -> float:
    """Angle of ``R1 R2^T`` in degrees, through the chord ``2 asin(||R1 - R2||_F / (2 sqrt 2))``
    (``||R1 - R2||_F = 2 sqrt 2 sin(angle / 2)``), which is accurate near zero where the trace
    formula loses half its digits."""
    d = np.linalg.norm(np.asarray(R1, dtype=float) - np.asarray(R2, dtype=float))
    return math.degrees(2.0 * math.asin(min(1.0, d / (2.0 * math.sqrt(2.0)))))


def camera_errors(est: Camera, truth: Camera, symmetric: bool = False) -> dict[str, float]:
    """Errors of an estimated camera against the truth.

    Returns ``{"focal_rel": |f - f_true| / f_true, "position_m": ||C - C_true||,
    "rotation_deg": angle of R R_true^T}``.  With ``symmetric`` the better of ``est`` and its
    half-turned equivalent (:meth:`.Camera.half_turned`, the same view of a court that looks the
    same after a half turn) is scored; by default the pose must match as reported (CONVENTIONS.md
    fixes which of the two is reported).
    """
    candidates = [est, est.half_turned()] if symmetric else [est]
    best: dict[str, float] | None = None
    for cam in candidates:
        e = {"focal_rel": abs(cam.focal_px - truth.focal_px) / truth.focal_px,
             "position_m": float(np.linalg.norm(cam.centre - truth.centre)),
             "rotation_deg": rotation_angle_deg(cam.R, truth.R)}
        if best is None or e["rotation_deg"] + e["position_m"] < (best["rotation_deg"]
                                                                   + best["position_m"]):
            best = e
    assert best is not None
    return best


@dataclass(frozen=True)
class Summary:
    """Median, 90th percentile, mean, min and max of the finite values, and how many."""

    n: int
    median: float
    p90: float
    mean: float
    min: float
    max: float

    def fmt(self, scale: float = 1.0, digits: int = 2) -> str:
        """``"median / p90 / mean"`` scaled, or ``"-"`` without values."""
        if self.n == 0:
            return "-"
        return " / ".join(f"{scale * v:.{digits}f}" for v in (self.median, self.p90, self.mean))


def summarise(values: Iterable[float | None]) -> Summary:
    """:class:`Summary` of the finite values (None and NaN are skipped)."""
    a = np.array([float(v) for v in values if v is not None], dtype=float)
    a = a[np.isfinite(a)]
    if a.size == 0:
        nan = float("nan")
        return Summary(0, nan, nan, nan, nan, nan)
    return Summary(int(a.size), float(np.median(a)), float(np.percentile(a, 90)),
                   float(a.mean()), float(a.min()), float(a.max()))
