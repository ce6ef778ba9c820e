"""Camera model: angles both ways, projection, OpenCV interop, serialisation."""

from __future__ import annotations

import cv2
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from fivepoint_sports.camera import (
    Camera,
    angle_difference_deg,
    angles_from_rotation,
    is_rotation,
    level_rotation,
    resized_pixels,
    rotation_from_angles,
)

# an asymmetric fixture: cx != cy, a camera off every symmetry plane, roll != 0
CAM = Camera.from_angles(97.3, 67.2, -4.1, [3.3, -41.7, 17.9], 1345.6, [641.5, 357.25])
POINTS = np.array([[0.0, 0.0, 0.0], [11.9, 5.5, 0.0], [-6.4, -4.1, 0.0], [2.0, 3.0, 2.44],
                   [-30.0, 20.0, 1.0]])


@given(pan=st.floats(-179.9, 180.0), tilt=st.floats(0.5, 179.5), roll=st.floats(-179.9, 180.0))
@settings(max_examples=300, deadline=None)
def test_angles_round_trip(pan: float, tilt: float, roll: float) -> None:
    R = rotation_from_angles(pan, tilt, roll)
    assert is_rotation(R)
    p, t, r = angles_from_rotation(R)
    assert p == pytest.approx(pan, abs=1e-7)
    assert t == pytest.approx(tilt, abs=1e-7)
    assert r == pytest.approx(roll, abs=1e-7)


def test_angle_signs_match_conventions() -> None:
    # pan 0, tilt 90: level, looking along +X; image x (right) is -Y, image y (down) is -Z
    R = level_rotation(0.0, 90.0)
    np.testing.assert_allclose(R, [[0, -1, 0], [0, 0, -1], [1, 0, 0]], atol=1e-15)
    # pan 90 looks along +Y; tilt 0 looks straight down
    np.testing.assert_allclose(level_rotation(90.0, 90.0)[2], [0, 1, 0], atol=1e-15)
    np.testing.assert_allclose(level_rotation(37.0, 0.0)[2], [0, 0, -1], atol=1e-15)
    # roll: the horizon's angle from the image x axis towards y. A level camera with roll 10 deg
    # sees the horizon's points to the right lower in the image (larger v).
    cam = Camera.from_angles(0.0, 80.0, 10.0, [0, 0, 10.0], 1000.0, [640, 360])
    far = cam.project([[1e6, -1e5, 0.0], [1e6, 1e5, 0.0]])  # right of the axis has -Y
    slope = np.degrees(np.arctan2(far[0, 1] - far[1, 1], far[0, 0] - far[1, 0]))
    assert slope == pytest.approx(10.0, abs=1e-3)


def test_straight_down_reports_pan_with_zero_roll() -> None:
    R = rotation_from_angles(30.0, 0.0, 7.0)
    pan, tilt, roll = angles_from_rotation(R)
    assert (pan, tilt, roll) == pytest.approx((37.0, 0.0, 0.0), abs=1e-9)  # pan + roll
    np.testing.assert_allclose(rotation_from_angles(pan, tilt, roll), R, atol=1e-12)


def test_look_at_puts_target_on_principal_point() -> None:
    cam = Camera.look_at([3.0, -40.0, 18.0], [10.0, 5.0, 0.0], 1800.0, [640.0, 360.0], 2.0)
    np.testing.assert_allclose(cam.project([[10.0, 5.0, 0.0]])[0], [640.0, 360.0], atol=1e-9)
    assert cam.roll_deg == pytest.approx(2.0)


def test_projection_agrees_with_opencv() -> None:
    ours = CAM.project(POINTS)
    theirs, _ = cv2.projectPoints(POINTS, CAM.rvec, CAM.tvec, CAM.K, None)
    np.testing.assert_allclose(ours, theirs.reshape(-1, 2), atol=1e-9)


def test_opencv_round_trip() -> None:
    back = Camera.from_opencv(CAM.rvec, CAM.tvec, CAM.focal_px, CAM.principal_point)
    np.testing.assert_allclose(back.R, CAM.R, atol=1e-12)
    np.testing.assert_allclose(back.centre, CAM.centre, atol=1e-9)


def test_matrices_are_consistent() -> None:
    P = CAM.P
    Xh = np.column_stack([POINTS, np.ones(len(POINTS))])
    x = Xh @ P.T
    np.testing.assert_allclose(x[:, :2] / x[:, 2:], CAM.project(POINTS), atol=1e-9)
    ground = POINTS[POINTS[:, 2] == 0]
    g = np.column_stack([ground[:, :2], np.ones(len(ground))]) @ CAM.homography.T
    assert np.all(g[:, 2] > 0)  # visible ground points have w > 0
    np.testing.assert_allclose(g[:, :2] / g[:, 2:], CAM.project(ground), atol=1e-9)


def test_backproject_inverts_project_on_the_ground() -> None:
    ground = POINTS[POINTS[:, 2] == 0]
    np.testing.assert_allclose(CAM.backproject_to_ground(CAM.project(ground)), ground[:, :2],
                               atol=1e-9)
    # a pixel above the horizon sees no ground
    assert np.isnan(CAM.backproject_to_ground([[640.0, -1e5]])).all()


def test_points_behind_the_camera_project_to_nan() -> None:
    behind = CAM.centre - 10 * CAM.optical_axis
    assert np.isnan(CAM.project(behind[None])).all()


def test_dict_round_trip_and_half_turn() -> None:
    back = Camera.from_dict(CAM.to_dict())
    np.testing.assert_allclose(back.R, CAM.R, atol=1e-15)
    turned = CAM.half_turned()
    flipped = POINTS * [-1, -1, 1]
    np.testing.assert_allclose(turned.project(flipped), CAM.project(POINTS), atol=1e-9)
    assert turned.pan_deg == pytest.approx(CAM.pan_deg + 180.0 - 360.0 * (CAM.pan_deg > 0))


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"focal_px": -1.0}, "focal_px"),  # negative focal
        ({"focal_px": float("nan")}, "focal_px"),  # NaN focal
        ({"R": np.eye(2)}, "R"),  # wrong shape
        ({"centre": [1.0, 2.0]}, "centre"),  # 2-D centre
        ({"principal_point": [1.0, np.inf]}, "principal_point"),  # infinite
    ],
)
def test_bad_camera_fields_raise(kwargs: dict, message: str) -> None:
    fields = {"focal_px": 1000.0, "R": np.eye(3), "centre": [0, 0, 1.0],
              "principal_point": [640, 360]}
    fields.update(kwargs)
    with pytest.raises(ValueError, match=message):
        Camera(**fields)


@settings(max_examples=50, deadline=None)
@given(st.floats(0.2, 5.0))
def test_resized_camera_sees_the_resized_image(scale: float) -> None:
    # cv2.resize maps pixel centres u -> scale u + (scale - 1) / 2; resizing back is the identity
    cam = Camera.look_at([3.0, -62.0, 19.0], [24.0, 2.0, 0.0], 1300.0, [640.0, 360.0], -0.6)
    X = np.array([[0.0, 0.0, 0.0], [30.0, -20.0, 0.0], [52.5, 3.66, 2.44]])
    np.testing.assert_allclose(cam.resized(scale).project(X),
                               scale * cam.project(X) + 0.5 * (scale - 1.0), atol=1e-9)
    back = cam.resized(scale).resized(1.0 / scale)
    np.testing.assert_allclose(back.principal_point, cam.principal_point, atol=1e-9)
    assert back.focal_px == pytest.approx(cam.focal_px) and np.array_equal(back.R, cam.R)


@pytest.mark.parametrize("scale", [0.5, 0.75, 1.5, 2.0])
def test_resized_pixels_is_where_cv2_resize_puts_a_point(scale: float) -> None:
    # a Gaussian dot at a sub-pixel position, resized as the pipeline resizes frames: its
    # centroid lands where resized_pixels says (INTER_AREA down, INTER_CUBIC up)
    h, w = 120, 160
    p = np.array([61.3, 47.8])
    ys, xs = np.mgrid[:h, :w]
    dot = np.exp(-((xs - p[0]) ** 2 + (ys - p[1]) ** 2) / (2 * 3.0**2)).astype(np.float32)
    out = cv2.resize(dot, None, fx=scale, fy=scale,
                     interpolation=cv2.INTER_AREA if scale < 1 else cv2.INTER_CUBIC)
    ys2, xs2 = np.mgrid[:out.shape[0], :out.shape[1]]
    centroid = np.array([np.sum(xs2 * out), np.sum(ys2 * out)]) / np.sum(out)
    np.testing.assert_allclose(centroid, resized_pixels(p, scale), atol=0.01)


def test_resized_camera_keeps_its_statistics_in_the_new_pixels() -> None:
    cam = Camera.look_at([3.0, -62.0, 19.0], [24.0, 2.0, 0.0], 1300.0, [640.0, 360.0], -0.6)
    cov = np.diag(np.arange(1.0, 8.0))
    small = cam.with_stats(0.8, cov).resized(0.5)
    assert small.rms_px == pytest.approx(0.4)
    np.testing.assert_allclose(small.covariance, np.diag([0.25, 2, 3, 4, 5, 6, 7]))


def test_angle_differences_wrap_across_the_half_turn() -> None:
    # pans either side of +-180 differ by little, elementwise
    np.testing.assert_allclose(angle_difference_deg([179.0, -179.0, 10.0, 0.0],
                                                    [-179.0, 179.0, 350.0, 540.0]),
                               [-2.0, 2.0, 20.0, -180.0])
    assert float(angle_difference_deg(-90.0, 90.0)) == -180.0


@st.composite
def lensed_cameras(draw: st.DrawFn) -> Camera:
    """A broadcast-like camera looking at the court through a radial lens (pincushion or
    barrel, up to a 720p corner's few tens of pixels and more)."""
    pan, tilt, roll = draw(st.floats(-180, 180)), draw(st.floats(55, 85)), draw(st.floats(-5, 5))
    centre = [draw(st.floats(-20, 20)), draw(st.floats(-80, -20)), draw(st.floats(5, 40))]
    f = draw(st.floats(600, 4000))
    k1, k2 = draw(st.floats(-0.3, 0.4)), draw(st.floats(-0.1, 0.1))
    return Camera.from_angles(pan, tilt, roll, centre, f, [641.5, 357.25]).with_lens(k1, k2)


def _in_frame(camera: Camera, n: int = 200) -> np.ndarray:
    """Ground points whose pinhole images fill a 1280 x 720 frame."""
    uv = np.random.default_rng(0).uniform([0, 0], [1280, 720], (n, 2))
    ground = camera.with_lens(0.0).backproject_to_ground(uv)
    ground = ground[np.isfinite(ground).all(1)]
    return np.column_stack([ground, np.zeros(len(ground))])


@given(camera=lensed_cameras())
@settings(max_examples=60, deadline=None)
def test_a_lensed_camera_projects_as_opencv_and_undistorts_back(camera: Camera) -> None:
    X = _in_frame(camera)
    K, dist, rvec, tvec = camera.to_opencv()
    np.testing.assert_array_equal(dist, [camera.k1, camera.k2, 0.0, 0.0])
    uv = camera.project(X)
    ok = np.isfinite(uv).all(1)  # inside where the lens folds back (a strong barrel)
    opencv = cv2.projectPoints(X[ok], rvec, tvec, K, dist)[0].reshape(-1, 2)
    np.testing.assert_allclose(uv[ok], opencv, atol=1e-6)
    np.testing.assert_allclose(camera.undistort(uv[ok]), camera.project_undistorted(X[ok]),
                               atol=1e-6)
    np.testing.assert_allclose(camera.distort(camera.project_undistorted(X[ok])), uv[ok],
                               atol=1e-9)
    np.testing.assert_allclose(camera.backproject_to_ground(uv[ok]), X[ok, :2], atol=1e-6)
    # the homography is the pinhole's: to undistorted pixels
    w = np.column_stack([X[ok, :2], np.ones(ok.sum())]) @ camera.homography.T
    np.testing.assert_allclose(w[:, :2] / w[:, 2:], camera.project_undistorted(X[ok]),
                               atol=1e-6)


def test_a_lens_survives_every_copy_and_is_checked() -> None:
    cam = CAM.with_lens(0.12, -0.03)
    for copy in (cam.half_turned(), cam.resized(0.5), cam.with_stats(1.0, None),
                 Camera.from_dict(cam.to_dict())):
        assert (copy.k1, copy.k2) == (0.12, -0.03)
    assert Camera.from_dict(CAM.to_dict()).is_pinhole and "k1" not in CAM.to_dict()
    # resizing an image keeps the lens on normalised coordinates: the same points, scaled
    np.testing.assert_allclose(cam.resized(0.5).project(POINTS),
                               resized_pixels(cam.project(POINTS), 0.5), atol=1e-9)
    with pytest.raises(ValueError, match="k1"):
        CAM.with_lens(float("nan"))
    # beyond where a barrel lens folds back (1 + 3 k1 r^2 = 0), nothing is projected
    barrel = CAM.with_lens(-0.4)
    edge = np.sqrt(1 / (3 * 0.4))
    rays = np.array([[0.99 * edge, 0.0, 1.0], [1.01 * edge, 0.0, 1.0]]) * 10
    uv = barrel.project(rays @ CAM.R + CAM.centre)  # camera coordinates to court metres
    assert np.isfinite(uv[0]).all() and np.isnan(uv[1]).all()
