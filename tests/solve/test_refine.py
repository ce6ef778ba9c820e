"""Bundle adjustment: convergence, never worse than the start, agreement with scipy, error bars."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import broadcast_scene, rotation_error_deg
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from scipy.optimize import least_squares

from fivepoint_sports import Camera, solve_five_point
from fivepoint_sports.camera import rodrigues
from fivepoint_sports.lab.paper_simulation import paper_camera, paper_points
from fivepoint_sports.solve.covariance import (
    angle_std_deg,
    line_fit_covariance,
    line_sample_variance,
)
from fivepoint_sports.solve.refine import (
    LensPrior,
    line_residuals_and_jacobian,
    refine,
    refine_point_to_line,
    residuals_and_jacobian,
)

PAPER = paper_camera()
FIVE, CUBE = paper_points()


def test_analytic_jacobian_matches_finite_differences() -> None:
    x = PAPER.project(CUBE) + 0.7
    f, R, C, pp = PAPER.focal_px, PAPER.R, PAPER.centre, PAPER.principal_point
    _, J, _ = residuals_and_jacobian(f, R, C, pp, x, CUBE)
    eps = 1e-6
    for k in range(7):
        step = np.zeros(7)
        step[k] = eps
        plus = residuals_and_jacobian(f + step[0], rodrigues(step[1:4]) @ R, C + step[4:], pp, x,
                                      CUBE, jacobian=False)[0]
        step[k] = -eps
        minus = residuals_and_jacobian(f + step[0], rodrigues(step[1:4]) @ R, C + step[4:], pp,
                                       x, CUBE, jacobian=False)[0]
        np.testing.assert_allclose(J[:, k], (plus - minus) / (2 * eps), rtol=1e-5, atol=1e-4)


def test_converges_to_the_exact_camera_from_a_perturbed_start() -> None:
    start = Camera(PAPER.focal_px * 1.1, rodrigues(np.array([0.02, -0.01, 0.03])) @ PAPER.R,
                   PAPER.centre + [0.1, -0.2, 0.05], PAPER.principal_point)
    cam = refine(start, PAPER.project(CUBE), CUBE)
    assert cam.focal_px == pytest.approx(PAPER.focal_px, rel=1e-9)
    np.testing.assert_allclose(cam.centre, PAPER.centre, atol=1e-9)
    assert rotation_error_deg(cam.R, PAPER.R) < 1e-8
    assert cam.rms_px < 1e-8


@given(scene=broadcast_scene())
@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.filter_too_much,
                                                                 HealthCheck.too_slow])
def test_never_worse_than_its_start(scene) -> None:
    truth, world, image, _ = scene
    rng = np.random.default_rng(1)
    noisy = image + rng.normal(0, 1.5, image.shape)
    start = Camera(truth.focal_px * 1.05, rodrigues(rng.normal(0, 0.005, 3)) @ truth.R,
                   truth.centre + rng.normal(0, 0.3, 3), truth.principal_point)
    before = np.sum((start.project(world) - noisy) ** 2)
    cam, report = refine(start, noisy, world, return_report=True)
    after = np.sum((cam.project(world) - noisy) ** 2)
    assert after <= before
    assert report.final_cost == pytest.approx(after, rel=1e-9)


def _scipy_refine(start: Camera, x: np.ndarray, X: np.ndarray) -> float:
    def fun(p: np.ndarray) -> np.ndarray:
        cam = Camera(p[0], rodrigues(p[1:4]) @ start.R, p[4:], start.principal_point)
        return (cam.project(X) - x).ravel()

    p0 = np.concatenate([[start.focal_px], np.zeros(3), start.centre])
    return float(2 * least_squares(fun, p0, method="lm", xtol=1e-15, ftol=1e-15).cost)


def test_agrees_with_scipy_least_squares() -> None:
    rng = np.random.default_rng(3)
    for points in (FIVE, CUBE):
        x = PAPER.project(points) + rng.normal(0, 1.0, (len(points), 2))
        start = solve_five_point(x[:5], points[:5], PAPER.principal_point) if len(points) == 5 \
            else Camera(1250.0, PAPER.R, PAPER.centre + 0.05, PAPER.principal_point)
        ours = refine(start, x, points)
        ours_cost = np.sum((ours.project(points) - x) ** 2)
        assert ours_cost == pytest.approx(_scipy_refine(start, x, points), rel=1e-6)


def test_covariance_matches_the_spread_of_repeated_trials() -> None:
    """The predicted standard deviations (Jacobian covariance at the known sigma) agree with the
    empirical spread over repeated noisy trials within 25 %."""
    rng = np.random.default_rng(11)
    sigma = 0.5
    x = PAPER.project(CUBE)
    cams = []
    for _ in range(300):
        cams.append(refine(PAPER, x + rng.normal(0, sigma, x.shape), CUBE, sigma_px=sigma))
    predicted = angle_std_deg(cams[0])
    focal = np.std([c.focal_px for c in cams])
    centre = np.std([c.centre for c in cams], axis=0)
    tilt = np.std([c.tilt_deg for c in cams])
    assert focal == pytest.approx(predicted["focal_px"], rel=0.25)
    assert centre[2] == pytest.approx(predicted["cam_z"], rel=0.25)
    assert tilt == pytest.approx(predicted["tilt_deg"], rel=0.25)


@pytest.mark.parametrize(
    ("x", "X", "message"),
    [
        (np.zeros((3, 2)), np.zeros((3, 3)), "at least 4"),  # too few points
        (np.zeros((5, 2)), np.zeros((4, 3)), "rows"),  # mismatched counts
        (np.full((5, 2), np.nan), FIVE, "finite"),  # NaN pixels
    ],
)
def test_bad_input(x: np.ndarray, X: np.ndarray, message: str) -> None:
    with pytest.raises(ValueError, match=message):
        refine(PAPER, x, X)


def test_angle_std_needs_a_covariance() -> None:
    with pytest.raises(ValueError, match="refine"):
        angle_std_deg(PAPER)


Y_LEVELS = (-34.0, -25.0, -15.0, -5.0, 5.0, 15.0, 25.0, 34.0)
X_LEVELS = (-45.0, -30.0, -15.0, 0.0, 15.0, 30.0, 45.0)


def _line_samples(camera: Camera) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Samples (world, image, normal, line) of lines along x (0..7) and along y (8..14), where
    the camera sees them."""
    world, line = [], []
    for i, y in enumerate(Y_LEVELS):
        xs = np.linspace(-50.0, 50.0, 200)
        world.append(np.column_stack([xs, np.full_like(xs, y), 0 * xs]))
        line += [i] * len(xs)
    for i, x in enumerate(X_LEVELS):
        ys = np.linspace(-34.0, 34.0, 140)
        world.append(np.column_stack([np.full_like(ys, x), ys, 0 * ys]))
        line += [len(Y_LEVELS) + i] * len(ys)
    X, idx = np.vstack(world), np.array(line)
    uv = camera.project(X)
    along = np.where((idx < len(Y_LEVELS))[:, None], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0])
    t = camera.project(X + 0.01 * along) - uv
    t /= np.linalg.norm(t, axis=1, keepdims=True)
    seen = (uv[:, 0] > 0) & (uv[:, 0] < 1280) & (uv[:, 1] > 0) & (uv[:, 1] < 720)
    return X[seen], uv[seen], np.column_stack([-t[:, 1], t[:, 0]])[seen], idx[seen]


LINE_CAMERA = Camera.look_at([0.0, -70.0, 25.0], [0.0, 0.0, 0.0], 900.0, [640.0, 360.0])


@pytest.mark.parametrize("line_offset_px, per_family", [(0.75, 5), (0.75, 3), (1.5, 7),
                                                         (0.0, 5)])
def test_the_line_fit_covariance_covers_errors_shared_along_a_line(line_offset_px: float,
                                                                   per_family: int) -> None:
    # each line's samples shifted by one offset (sd line_offset_px) besides their own noise
    # (0.7 px): the focal length and the centre's errors fall within 1 / 2 std about 68 / 95 %
    # of the time, with the offsets' variance at its floor (0.75 px) or, with 14 lines,
    # estimated (1.5 px); without the shared term (as if every sample were independent), far
    # less
    truth = LINE_CAMERA
    X, uv, n, idx = _line_samples(truth)
    assert len(np.unique(idx)) == len(Y_LEVELS) + len(X_LEVELS)  # every line in view
    rng = np.random.default_rng(per_family)
    z, naive = [], []
    for _ in range(150):
        chosen = np.r_[rng.choice(len(Y_LEVELS), per_family, replace=False),
                       len(Y_LEVELS) + rng.choice(len(X_LEVELS), per_family, replace=False)]
        keep = np.isin(idx, chosen)
        offset = rng.normal(0.0, line_offset_px, 20)[idx] + rng.normal(0.0, 0.7, len(idx))
        seen = uv[keep] + offset[keep, None] * n[keep]
        cam = refine_point_to_line(truth, X[keep], seen, n[keep], max_iterations=30)
        err = np.abs(np.r_[cam.focal_px - truth.focal_px, cam.centre - truth.centre])
        for out, floor in ((z, 0.75), (naive, 0.0)):
            cov = line_fit_covariance(cam, X[keep], seen, n[keep], idx[keep] if floor else
                                      np.arange(int(keep.sum())), line_error_px=floor)
            out.append(err / np.sqrt(np.diag(cov)[[0, 4, 5, 6]]))
    z, naive = np.array(z), np.array(naive)
    if line_offset_px:
        assert 0.55 < np.mean(z < 1) < 0.85 and np.mean(z < 2) > 0.9
        assert np.mean(naive < 2) < 0.6
    else:  # the floor keeps it on the safe side
        assert np.mean(z < 1) > 0.9


@pytest.mark.parametrize("line_offset_px", [1.5, 0.0])
def test_the_line_sample_variance_is_what_a_unit_weight_stands_for(line_offset_px: float
                                                                  ) -> None:
    # a fit to all 15 lines with every sample weighted 1: its squared errors average about
    # line_sample_variance x (J^T J)^-1 (focal and centre), with each line's samples sharing an
    # offset (1.5 px) or only their own noise (0.7 px); the samples' own noise stands for
    # a hundredth of it with the offsets
    truth = LINE_CAMERA
    X, uv, n, idx = _line_samples(truth)
    rng = np.random.default_rng(11)
    z, own = [], []
    for _ in range(100):
        offset = rng.normal(0.0, line_offset_px, 20)[idx] + rng.normal(0.0, 0.7, len(idx))
        seen = uv + offset[:, None] * n
        cam = refine_point_to_line(truth, X, seen, n, max_iterations=30)
        c = line_sample_variance(cam, X, seen, n, idx, line_error_px=0.0)
        _, J, _ = line_residuals_and_jacobian(cam.focal_px, cam.R, cam.centre,
                                              cam.principal_point, seen, X, n)
        unit = np.diag(np.linalg.inv(J.T @ J))[[0, 4, 5, 6]]
        err2 = np.r_[cam.focal_px - truth.focal_px, cam.centre - truth.centre] ** 2
        z.append(err2 / (c * unit))
        own.append(err2 / (0.49 * unit))
    assert np.all((0.3 < np.mean(z, axis=0)) & (np.mean(z, axis=0) < 2.0))
    if line_offset_px:
        assert np.all(np.mean(own, axis=0) > 100)
    # it is the mean eigenvalue of the per-line covariance against (J^T J)^-1
    cov = line_fit_covariance(cam, X, seen, n, idx, line_error_px=0.0)
    inlying = np.abs(np.sum((cam.project(X) - seen) * n, axis=1)) <= 3.0
    assert c == pytest.approx(np.trace(J[inlying].T @ J[inlying] @ cov) / 7, rel=1e-6)


@pytest.mark.parametrize("lines", [[2], list(range(8)), [2, 9], [1, 3, 9]])
def test_the_line_fit_covariance_needs_lines_that_fix_the_camera(lines: list[int]) -> None:
    # one line, one family of parallel lines, two or three lines: fewer than seven constraints
    X, uv, n, idx = _line_samples(LINE_CAMERA)
    on = np.isin(idx, lines)
    assert on.sum() > 100
    assert line_fit_covariance(LINE_CAMERA, X[on], uv[on], n[on], idx[on]) is None
    # what a sample stands for still comes over the directions they fix: on exact samples the
    # floor's sa2 times at most the longest line's count
    c = line_sample_variance(LINE_CAMERA, X[on], uv[on], n[on], idx[on])
    assert 0 < c <= 0.75 ** 2 * np.bincount(idx[on]).max()
    on = np.isin(idx, [1, 3, 9, 11])  # two of each family fix it
    cov = line_fit_covariance(LINE_CAMERA, X[on], uv[on], n[on], idx[on])
    assert cov is not None and np.all(np.diag(cov) > 0)
    cov = line_fit_covariance(LINE_CAMERA, X[on], uv[on], n[on], idx[on], fix_centre=True)
    assert cov is not None and np.all(cov[4:, :] == 0) and np.all(np.diag(cov)[:4] > 0)


@given(k1=st.floats(-0.2, 0.35), f=st.floats(800, 2500), seed=st.integers(0, 10**6))
@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow])
def test_the_line_fit_recovers_the_lens_exactly_from_exact_line_pixels(k1: float, f: float,
                                                                        seed: int) -> None:
    truth = Camera.look_at([0.0, -70.0, 25.0], [0.0, 0.0, 0.0], f, [640.0, 360.0]
                           ).with_lens(k1)
    X, x, n, _ = _line_samples(truth)
    rng = np.random.default_rng(seed)
    start = Camera(f * rng.uniform(0.97, 1.03), rodrigues(rng.normal(0, 0.003, 3)) @ truth.R,
                   truth.centre + rng.normal(0, 0.3, 3), truth.principal_point)
    # the samples move along their lines as the camera moves: refit with matches redone
    cam = start
    for _ in range(4):
        cam = refine_point_to_line(cam, X, x, n, max_iterations=50, lens=LensPrior(sd=1.0))
    assert cam.k1 == pytest.approx(k1, abs=2e-4)
    assert cam.focal_px == pytest.approx(f, rel=1e-4)
    # a pinhole fit to the same pixels absorbs the lens into the focal length
    pinhole = refine_point_to_line(start, X, x, n, max_iterations=50)
    assert abs(pinhole.focal_px / f - 1) > 10 * abs(cam.focal_px / f - 1) or abs(k1) < 0.02


def test_lines_that_cannot_tell_leave_the_lens_at_its_prior() -> None:
    truth = Camera.look_at([0.0, -70.0, 25.0], [0.0, 0.0, 0.0], 900.0, [640.0, 360.0])
    X, x, n, _ = _line_samples(truth)
    near = np.linalg.norm(x - truth.principal_point, axis=1) < 60  # a patch at the centre
    cam = refine_point_to_line(truth, X[near], x[near], n[near], max_iterations=50,
                               lens=LensPrior(0.05, 0.1))
    assert cam.k1 == pytest.approx(0.05, abs=0.01)
    # and with noise on lines that reach the corners, the lens is found within its bar
    rng = np.random.default_rng(4)
    lensed = truth.with_lens(0.15)
    X, x, n, line = _line_samples(lensed)
    seen = x + n * rng.normal(0, 0.5, (len(x), 1))
    cam = refine_point_to_line(lensed.with_lens(0.0), X, seen, n, max_iterations=50,
                               lens=LensPrior())
    cov = line_fit_covariance(cam, X, seen, n, line, lens=True)
    assert cov is not None and cov.shape == (8, 8)
    assert abs(cam.k1 - 0.15) < 4 * np.sqrt(cov[7, 7]) + 1e-3
