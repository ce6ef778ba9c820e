"""Chen's five-point solver: exact recovery, special cases, batch == scalar, degeneracies."""

from __future__ import annotations

import math

import numpy as np
import pytest
from conftest import broadcast_scene, rotation_error_deg
from hypothesis import HealthCheck, given, settings

from fivepoint_sports import (
    Camera,
    DegenerateConfigurationError,
    solve_five_point,
    solve_five_point_batch,
)
from fivepoint_sports.lab.paper_simulation import paper_camera, paper_points

PAPER = paper_camera()
FIVE, _ = paper_points()


def assert_same_camera(est: Camera, truth: Camera, rtol: float = 1e-6) -> None:
    assert est.focal_px == pytest.approx(truth.focal_px, rel=rtol)
    scale = max(np.linalg.norm(truth.centre), 1.0)
    assert np.linalg.norm(est.centre - truth.centre) <= rtol * scale
    assert rotation_error_deg(est.R, truth.R) <= math.degrees(rtol)


def test_paper_camera_is_recovered_exactly() -> None:
    cam = solve_five_point(PAPER.project(FIVE), FIVE, PAPER.principal_point)
    assert_same_camera(cam, PAPER, rtol=1e-10)
    assert cam.angles_deg == pytest.approx((-135.0, 65.0, -5.0), abs=1e-9)


@given(scene=broadcast_scene())
@settings(max_examples=300, deadline=None, suppress_health_check=[HealthCheck.filter_too_much,
                                                                  HealthCheck.too_slow])
def test_exact_recovery_on_broadcast_cameras(scene) -> None:
    truth, world, image, _ = scene
    cam = solve_five_point(image, world, truth.principal_point)
    assert_same_camera(cam, truth, rtol=1e-6)
    np.testing.assert_allclose(cam.project(world), image, atol=1e-5)


def _on_l2(offset_m: float) -> np.ndarray:
    """E 1 m up, 3 m ahead of the camera's footprint along the pan direction, moved sideways."""
    pan = math.radians(PAPER.pan_deg)
    fwd = np.array([math.cos(pan), math.sin(pan)])
    side = np.array([-fwd[1], fwd[0]])
    foot = PAPER.centre[:2] + 3.0 * fwd + offset_m * side
    return np.vstack([FIVE[:4], [*foot, 1.0]])


@pytest.mark.parametrize(
    "offset_m",
    [
        0.0,  # the special case: E's image on l2, L2 = L3
        1e-9,  # a hair off l2: the intersection is hopeless, the right angle exact
        1e-5,  # a fraction of a pixel off l2
        1e-3,  # about a pixel off l2
        0.3,  # well off: the general case
    ],
)
def test_special_and_near_special_cases_are_exact(offset_m: float) -> None:
    world = _on_l2(offset_m)
    cam = solve_five_point(PAPER.project(world), world, PAPER.principal_point)
    assert_same_camera(cam, PAPER, rtol=1e-9)


def test_special_case_e_image_lies_on_l2() -> None:
    world = _on_l2(0.0)
    e = PAPER.project(world[4:])[0] - PAPER.principal_point
    roll = math.radians(PAPER.roll_deg)
    down = np.array([-math.sin(roll), math.cos(roll)])
    assert abs(e[0] * down[1] - e[1] * down[0]) < 1e-9  # the fixture is the special case


@pytest.mark.parametrize("tilt", [0.0, 1e-6, 0.01, 1.0, 10.0])  # straight down and nearly
def test_camera_looking_down(tilt: float) -> None:
    truth = Camera.from_angles(30.0, tilt, 0.0 if tilt == 0 else 7.0, [0.3, 0.2, 5.0], 1000.0,
                               [640.0, 360.0])
    world = np.array([[-1, -1, 0], [1.2, -1, 0], [1, 1.1, 0], [-1, 1, 0], [0.9, 0.4, 1.5]])
    cam = solve_five_point(truth.project(world), world, truth.principal_point)
    assert_same_camera(cam, truth, rtol=1e-7)


def test_noise_gives_bounded_errors() -> None:
    rng = np.random.default_rng(7)
    x = PAPER.project(FIVE)
    errs = []
    for _ in range(200):
        cam = solve_five_point(x + rng.normal(0, 1.0, x.shape), FIVE, PAPER.principal_point)
        errs.append([abs(cam.focal_px / 1200 - 1), np.linalg.norm(cam.centre - PAPER.centre),
                     rotation_error_deg(cam.R, PAPER.R)])
    median = np.median(errs, axis=0)
    # sigma = 1 px on a 1 m square seen from 3.4 m: a few percent, centimetres, under a degree
    assert median[0] < 0.05 and median[1] < 0.15 and median[2] < 1.0


@given(scene=broadcast_scene())
@settings(max_examples=50, deadline=None, suppress_health_check=[HealthCheck.filter_too_much,
                                                                 HealthCheck.too_slow])
def test_batch_equals_scalar(scene) -> None:
    truth, world, image, _ = scene
    rng = np.random.default_rng(0)
    images = image + rng.normal(0, 2.0, (16, 5, 2))
    batch = solve_five_point_batch(images, world, truth.principal_point)
    for i in range(len(images)):
        try:
            cam = solve_five_point(images[i], world, truth.principal_point)
        except DegenerateConfigurationError:
            assert not batch.ok[i]
            continue
        assert batch.ok[i]
        assert batch.focal_px[i] == pytest.approx(cam.focal_px, rel=1e-9)
        np.testing.assert_allclose(batch.R[i], cam.R, atol=1e-9)
        np.testing.assert_allclose(batch.centre[i], cam.centre, rtol=1e-9, atol=1e-9)


def test_batch_flags_degenerate_frames() -> None:
    x = PAPER.project(FIVE)
    images = np.repeat(x[None], 4, axis=0)
    images[1, 2] = images[1, 1]  # two image points coincide
    images[2, 0] = np.nan  # missing value
    images[3, 4] = [800.0, -5000.0]  # E far above the horizon: no camera below it
    batch = solve_five_point_batch(images, FIVE, PAPER.principal_point)
    assert batch.ok.tolist() == [True, False, False, False]
    assert np.isnan(batch.focal_px[1:]).all()
    assert batch[0].focal_px == pytest.approx(1200.0)
    with pytest.raises(DegenerateConfigurationError, match="frame 1"):
        batch[1]


def test_batch_with_per_frame_world_points_and_principal_points() -> None:
    x = PAPER.project(FIVE)
    batch = solve_five_point_batch(np.stack([x, x]), np.stack([FIVE, FIVE]),
                                   np.stack([PAPER.principal_point] * 2))
    assert batch.ok.all() and len(batch) == 2


def _bad_inputs() -> list:
    x = PAPER.project(FIVE)
    pp = PAPER.principal_point
    rows = [
        (x[:4], FIVE[:4], pp, "shape"),  # four points, not five
        (x, FIVE[:, :2], pp, "world_points"),  # 2-D world points
        (np.where(np.arange(10).reshape(5, 2) == 3, np.nan, x), FIVE, pp, "NaN"),  # NaN pixel
        (x, FIVE, [np.inf, 450.0], "NaN or infinite"),  # infinite principal point
        (x, FIVE + [[0, 0, 0.2], *[[0, 0, 0]] * 4], pp, "A is not on the court plane"),  # A off Z=0
        (x, FIVE * [1, 1, 0], pp, "E .* lies on the court plane"),  # E on the ground
        (x, np.vstack([[0, 0, 0], [1, 0, 0], [2, 0, 0], [0, 1, 0], [0, 0, 1]]), pp,
         "collinear in the court"),  # A, B, C on one court line
        (np.vstack([x[0], x[1], 2 * x[1] - x[0], x[3], x[4]]), FIVE, pp,
         "collinear in the image"),  # A, B, C on one image line
        (np.vstack([x[:4], x[2]]), FIVE, pp, "coincide"),  # E's image on C's
        (x[[0, 1, 2, 3, 4]] * [1, -1] + [0, 900], FIVE, pp, "."),  # mirrored image
    ]
    return rows


@pytest.mark.parametrize(("x", "X", "pp", "message"), _bad_inputs())
def test_degenerate_input_raises_a_clear_error(x, X, pp, message: str) -> None:
    with pytest.raises(DegenerateConfigurationError, match=message):
        solve_five_point(x, X, pp)


def test_camera_that_would_be_below_the_ground_is_refused() -> None:
    # E 1 m *below* A but imaged where the real post top is: height comes out negative
    world = FIVE * [1, 1, -1]
    with pytest.raises(DegenerateConfigurationError, match="below the ground"):
        solve_five_point(PAPER.project(FIVE), world, PAPER.principal_point)


def test_principal_point_above_the_horizon_is_refused() -> None:
    with pytest.raises(DegenerateConfigurationError, match="horizon"):
        solve_five_point(PAPER.project(FIVE), FIVE, [800.0, -3000.0])


def test_ground_points_behind_the_camera_are_refused() -> None:
    x = PAPER.project(FIVE)
    x[0] = [800.0, -2000.0]  # A above the horizon: behind the camera
    with pytest.raises(DegenerateConfigurationError):
        solve_five_point(x, FIVE, PAPER.principal_point)


def test_routes_can_be_chosen() -> None:
    world = _on_l2(0.0)  # the special case
    x = PAPER.project(world)
    assert_same_camera(solve_five_point(x, world, PAPER.principal_point, route="right_angle"),
                       PAPER, rtol=1e-9)
    with pytest.raises(DegenerateConfigurationError, match="parallel"):
        solve_five_point(x, world, PAPER.principal_point, route="intersection")
    general = _on_l2(0.5)
    for route in ("intersection", "right_angle", "best"):
        cam = solve_five_point(PAPER.project(general), general, PAPER.principal_point, route=route)
        assert_same_camera(cam, PAPER, rtol=1e-9)
    batch = solve_five_point_batch(x[None], world, PAPER.principal_point, route="intersection")
    assert not batch.ok[0]
    with pytest.raises(ValueError, match="route"):
        solve_five_point(x, world, PAPER.principal_point, route="fastest")
