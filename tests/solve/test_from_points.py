"""calibrate_points: subset choice, homography-only and 3-D DLT starts, named points."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import broadcast_scene, rotation_error_deg
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from fivepoint_sports import Camera, DegenerateConfigurationError
from fivepoint_sports.geometry import homography_dlt
from fivepoint_sports.solve.from_points import (
    best_ground_quadruple,
    calibrate_points,
    camera_from_dlt3d,
    camera_from_homography,
)

# a tennis-like main camera behind and above a baseline, asymmetric
CAM = Camera.look_at([-27.0, 1.3, 9.5], [-3.0, 0.4, 0.0], 1850.0, [643.0, 355.0], roll_deg=1.7)
GROUND = np.array([[-11.885, -5.485, 0], [-11.885, 5.485, 0], [11.885, -5.485, 0],
                   [11.885, 5.485, 0], [-6.4, -4.115, 0], [-6.4, 4.115, 0], [6.4, -4.115, 0],
                   [6.4, 4.115, 0], [-6.4, 0, 0], [6.4, 0, 0], [0, -5.485, 0], [0, 5.485, 0]])
POSTS = np.array([[0.0, -6.4, 1.07], [0.0, 6.4, 1.07]])
ALL = np.vstack([GROUND, POSTS])


def test_exact_with_many_points() -> None:
    res = calibrate_points(CAM.project(ALL), ALL, CAM.principal_point)
    assert res.method == "five_point"
    assert res.n_points == len(ALL)
    assert res.camera.focal_px == pytest.approx(CAM.focal_px, rel=1e-9)
    assert res.rms_px < 1e-6
    assert res.subset[4] in (12, 13)  # E is a post top


def test_noisy_many_points_beat_the_minimal_subset() -> None:
    rng = np.random.default_rng(5)
    errs_all, errs_min = [], []
    for _ in range(40):
        x = CAM.project(ALL) + rng.normal(0, 1.0, (len(ALL), 2))
        full = calibrate_points(x, ALL, CAM.principal_point)
        sub = list(full.subset)
        minimal = calibrate_points(x[sub], ALL[sub], CAM.principal_point)
        errs_all.append(abs(full.camera.focal_px / CAM.focal_px - 1))
        errs_min.append(abs(minimal.camera.focal_px / CAM.focal_px - 1))
    assert np.median(errs_all) < np.median(errs_min)
    assert np.median(errs_all) < 0.01


def test_without_an_off_plane_point_uses_the_homography() -> None:
    res = calibrate_points(CAM.project(GROUND), GROUND, CAM.principal_point)
    assert res.method == "homography"
    assert res.camera.focal_px == pytest.approx(CAM.focal_px, rel=1e-8)
    np.testing.assert_allclose(res.camera.centre, CAM.centre, atol=1e-7)


def test_camera_from_homography_is_exact() -> None:
    H = homography_dlt(GROUND[:, :2], CAM.project(GROUND))
    cam = camera_from_homography(H, CAM.principal_point)
    assert cam.focal_px == pytest.approx(CAM.focal_px, rel=1e-9)
    assert rotation_error_deg(cam.R, CAM.R) < 1e-7


def test_dlt3d_recovers_the_camera_and_its_intrinsics() -> None:
    points = np.vstack([GROUND, POSTS, [[0, -6.4, 0.5], [0, 6.4, 0.5]]])
    cam, K = camera_from_dlt3d(CAM.project(points), points, CAM.principal_point)
    np.testing.assert_allclose(K, CAM.K, rtol=1e-6, atol=1e-5)
    np.testing.assert_allclose(cam.centre, CAM.centre, atol=1e-6)
    res = calibrate_points(CAM.project(points), points, CAM.principal_point, methods=("dlt3d",))
    assert res.method == "dlt3d" and res.rms_px < 1e-6


def test_named_points() -> None:
    names = [f"p{i}" for i in range(len(ALL))]
    image = dict(zip(names, CAM.project(ALL).tolist()))
    world = dict(zip(names, ALL.tolist()))
    res = calibrate_points(image, world, CAM.principal_point)
    assert res.names == tuple(names)
    assert res.camera.focal_px == pytest.approx(CAM.focal_px, rel=1e-9)
    with pytest.raises(ValueError, match="no world coordinates for 'nope'"):
        calibrate_points({"nope": (1.0, 2.0)}, world, CAM.principal_point)


def test_standard_deviations_come_with_the_result() -> None:
    rng = np.random.default_rng(2)
    x = CAM.project(ALL) + rng.normal(0, 1.0, (len(ALL), 2))
    res = calibrate_points(x, ALL, CAM.principal_point)
    assert set(res.std) >= {"focal_px", "cam_x", "pan_deg", "tilt_deg", "roll_deg"}
    assert 0 < res.std["focal_px"] < 0.05 * CAM.focal_px


def test_best_quadruple_prefers_a_large_well_shaped_quadrilateral() -> None:
    x = np.array([[0, 0], [100, 0], [100, 100], [0, 100], [50, 1], [50, 50.0]])
    assert sorted(best_ground_quadruple(x)) == [0, 1, 2, 3]


@pytest.mark.parametrize(
    ("x", "X", "message"),
    [
        (np.zeros((3, 2)), np.zeros((3, 3)), "need 4 ground points"),  # too few points
        (np.zeros((4, 2)), np.zeros((3, 3)), "same M"),  # mismatched
        (np.full((5, 2), np.nan), ALL[:5], "NaN"),  # missing values
    ],
)
def test_bad_input(x, X, message: str) -> None:
    with pytest.raises(ValueError, match=message):
        calibrate_points(x, X, CAM.principal_point)


def test_degenerate_raises_the_library_error() -> None:
    line = np.array([[0, 0, 0], [1, 0, 0], [2, 0, 0], [3, 0, 0.0]])
    with pytest.raises(DegenerateConfigurationError, match="collinear"):
        calibrate_points(CAM.project(line), line, CAM.principal_point)


def _grid_rms(cam: Camera, H: np.ndarray, algebraic: Camera) -> float:
    """RMS distance over a grid on the frame between where H and the camera map the ground that
    H sees there, at the grid points the algebraic camera sees the ground (what the in-view
    fit adjusts the camera on)."""
    uv = np.stack(np.meshgrid(np.linspace(0, 1280, 9), np.linspace(0, 720, 6)), -1).reshape(-1, 2)
    X = np.column_stack([uv, np.ones(len(uv))]) @ np.linalg.inv(H).T
    below = np.isfinite(algebraic.backproject_to_ground(uv)[:, 0])
    keep = below & (X[:, 2] * np.sign(np.median(X[below, 2])) > 0)
    ground = np.column_stack([X[keep, :2] / X[keep, 2:], np.zeros(keep.sum())])
    return float(np.sqrt(np.mean(np.sum((cam.project(ground) - uv[keep]) ** 2, axis=1))))


@given(scene=broadcast_scene(), seed=st.integers(0, 2**31))
@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.filter_too_much])
def test_camera_from_homography_in_view(scene: tuple, seed: int) -> None:
    cam, world, x, _ = scene
    ground = world[:4, :2]
    # exact data: exact either way
    H = homography_dlt(ground, x[:4])
    in_view = camera_from_homography(H, cam.principal_point, (1280, 720))
    assert in_view.focal_px == pytest.approx(cam.focal_px, rel=1e-6)
    # a measured homography is not quite a camera's: the frame's corners moved by ~2 px
    rng = np.random.default_rng(seed)
    corners = np.array([[0, 0], [1280, 0], [1280, 720], [0, 720]], float)
    A = homography_dlt(corners, corners + rng.normal(0, 2.0, (4, 2)))
    H_noisy = A @ H
    try:
        algebraic = camera_from_homography(H_noisy, cam.principal_point)
    except DegenerateConfigurationError:
        return
    in_view = camera_from_homography(H_noisy, cam.principal_point, (1280, 720))
    before = _grid_rms(algebraic, H_noisy, algebraic)
    after = _grid_rms(in_view, H_noisy, algebraic)
    assert after <= before + 1e-9
    assert after < 4.0  # over 300 random scenes: at most 2.4 px; the algebraic camera up to 23
