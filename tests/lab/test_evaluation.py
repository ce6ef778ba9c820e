"""Evaluation metrics: pitch IoU (part / whole), keypoint and camera errors."""

from __future__ import annotations

import json
import math
from pathlib import Path

import cv2
import numpy as np
import pytest

from fivepoint_sports.camera import Camera
from fivepoint_sports.courts.loader import load_court
from fivepoint_sports.lab.evaluation import (
    WC14_TEMPLATE_M,
    back_project_pixels,
    camera_errors,
    half_turn_homography,
    iou_part,
    iou_whole,
    keypoint_errors,
    orient_homography,
    pixels_on_ground,
    plane_grid,
    project_camera_points,
    project_court_keypoints,
    project_plane_points,
    region_iou,
    region_mask,
    rotation_angle_deg,
    shift_homography,
    summarise,
)

SIZE = (1280, 720)
PP = (640.0, 360.0)
L, W = 105.0, 68.0
WC14 = Path(__file__).resolve().parents[2] / ".." / "shared" / "data" / "wc14"


def broadcast() -> Camera:
    """Main camera at the half-way line, seeing the whole pitch."""
    return Camera.look_at([0.0, -60.0, 25.0], [0.0, 0.0, 0.0], 900.0, PP)


def top_down() -> Camera:
    """Looking straight down from 50 m: the image is a 40 x 22.5 m rectangle on the ground,
    image x along +X."""
    return Camera.from_angles(90.0, 0.0, 0.0, [0.0, 0.0, 50.0], 1600.0, PP)


def right_half() -> Camera:
    """A side camera zoomed on the right half."""
    return Camera.look_at([30.0, -55.0, 20.0], [38.0, 0.0, 0.0], 1800.0, PP)


def panned() -> Camera:
    """At the half-way line, 13 m up, panned hard towards the right goal: the near-left corner
    of the pitch is behind the camera (w < 0), as in a few WC14 frames."""
    return Camera.look_at([3.0, -68.0, 13.0], [60.0, -20.0, 0.0], 2500.0, PP)


def rotation(axis: list[float], deg: float) -> np.ndarray:
    a = np.asarray(axis, float)
    return cv2.Rodrigues(a / np.linalg.norm(a) * math.radians(deg))[0]


# -- IoU ----------------------------------------------------------------------------------------


@pytest.mark.parametrize("make", [broadcast, top_down, right_half, panned])
def test_identical_homographies_give_one(make):
    H = make().homography
    assert iou_part(H, H, SIZE) == 1.0
    assert iou_whole(H, H, SIZE) == 1.0


def test_panned_camera_has_pitch_behind_it():
    H = panned().homography
    X, Y = plane_grid(L / 2, W / 2, 1.0)
    w = H[2, 0] * X + H[2, 1] * Y + H[2, 2]
    assert (w < 0).any() and (w > 0).any()


def test_footprint_of_top_down_camera():
    H = top_down().homography
    X, Y = plane_grid(L / 2, W / 2, 0.25)
    uv = project_plane_points(H, np.column_stack([X.ravel(), Y.ravel()]))
    inside = (uv[:, 0] >= 0) & (uv[:, 0] <= 1280) & (uv[:, 1] >= 0) & (uv[:, 1] <= 720)
    assert inside.sum() * 0.25**2 == pytest.approx(40.0 * 22.5, rel=1e-9)


@pytest.mark.parametrize("d", [0.5, 1.3, 2.0, 5.0])
def test_shift_part_matches_rectangle_overlap(d):
    # the view is a 40 x 22.5 m rectangle; the prediction sees it shifted by d along X
    H = top_down().homography
    expected = (40.0 - d) / (40.0 + d)
    assert iou_part(H, shift_homography(H, d), SIZE) == pytest.approx(expected, rel=0.01)
    # across the pitch: the rectangle is 22.5 m that way
    expected_y = (22.5 - d) / (22.5 + d)
    assert iou_part(H, shift_homography(H, 0.0, d), SIZE) == pytest.approx(expected_y, rel=0.01)


@pytest.mark.parametrize("make", [broadcast, right_half, panned])
@pytest.mark.parametrize("d", [0.5, 1.3, 3.0])
def test_shift_whole_matches_rectangle_overlap(make, d):
    H = make().homography
    assert iou_whole(H, shift_homography(H, d), SIZE) == pytest.approx((L - d) / (L + d),
                                                                        rel=0.01)
    assert iou_whole(H, shift_homography(H, 0.0, -d), SIZE) == pytest.approx((W - d) / (W + d),
                                                                             rel=0.01)


def test_whole_penalises_a_pitch_put_elsewhere():
    H = broadcast().homography
    # shifted by a whole pitch length: no overlap, and the shifted pitch lies inside the margin
    assert iou_whole(H, shift_homography(H, 110.0), SIZE) == 0.0
    # scaled by 2 about the centre: the prediction draws a pitch 4 x the area -> IoU 1 / 4
    S = np.diag([0.5, 0.5, 1.0])  # a point X is drawn where H draws X / 2
    assert iou_whole(H, H @ S, SIZE) == pytest.approx(0.25, rel=0.01)
    assert iou_whole(H, H @ np.diag([2.0, 2.0, 1.0]), SIZE) == pytest.approx(0.25, rel=0.01)


def test_half_turn_of_a_half_view():
    H = right_half().homography
    Hturn = half_turn_homography(H)
    # the view shows the right half; the half-turned prediction puts it on the left
    assert iou_part(H, Hturn, SIZE) < 0.05
    # the pitch is symmetric under the half turn: IoU_whole cannot see it (documented)
    assert iou_whole(H, Hturn, SIZE) == pytest.approx(1.0)


@pytest.mark.parametrize("k", [3.7, 1e-4, -1.0, -250.0])
def test_scaling_the_homography_changes_nothing(k):
    H = broadcast().homography
    pred = Camera.look_at([1.5, -58.0, 24.0], [2.0, 1.0, 0.0], 930.0, PP).homography
    part, whole = iou_part(H, pred, SIZE), iou_whole(H, pred, SIZE)
    assert 0.5 < part < 1.0 and 0.5 < whole < 1.0
    assert iou_part(k * H, pred, SIZE) == part
    assert iou_part(H, k * pred, SIZE) == part
    assert iou_whole(k * H, k * pred, SIZE) == whole
    assert iou_whole(H, k * pred, SIZE) == whole


def test_orient_homography():
    H = broadcast().homography
    assert np.array_equal(orient_homography(H, SIZE), H)
    assert np.array_equal(orient_homography(-H, SIZE), H)


def test_bad_predictions_score_zero():
    H = broadcast().homography
    assert iou_part(H, np.full((3, 3), np.nan), SIZE) == 0.0
    assert iou_whole(H, np.zeros((3, 3)), SIZE) == 0.0
    assert iou_whole(H, np.full((3, 3), np.inf), SIZE) == 0.0


def test_iou_part_uses_the_given_pitch():
    H = top_down().homography
    # a 30 m long pitch inside the 40 m footprint: all of it is seen by both
    assert iou_part(H, shift_homography(H, 2.0), SIZE, court_length=30.0,
                    court_width=20.0) == pytest.approx(1.0)


# -- keypoints and projections -------------------------------------------------------------------


def test_region_iou_of_a_court_region_against_its_polygon():
    # the top-down camera sees a 40 x 22.5 m window at 40 px a metre: a 10 x 5 m rectangle is
    # a 400 x 200 px polygon; the same one moved 2.5 m along X overlaps it by three quarters
    cam = top_down()
    H = cam.homography

    def box(x0: float):
        return lambda X, Y: (np.abs(X - x0) <= 5.0) & (np.abs(Y) <= 2.5)

    corners = cam.project(np.array([[-5, -2.5, 0], [5, -2.5, 0], [5, 2.5, 0], [-5, 2.5, 0.0]]))
    ground = pixels_on_ground(H, SIZE)
    assert ground.shape == (SIZE[1], SIZE[0], 2)
    assert region_iou(ground, box(0.0), [corners.ravel().tolist()]) > 0.99
    assert region_iou(ground, box(2.5), [corners]) == pytest.approx(0.75 / 1.25, abs=0.01)
    assert region_iou(ground, box(100.0), [corners]) == 0.0  # far out of view
    assert math.isnan(region_iou(ground, box(100.0), []))
    # a camera that sees the horizon: the rows above it are sky, not ground behind the camera
    level = Camera.look_at([0.0, -60.0, 10.0], [0.0, 40.0, 0.0], 900.0, PP)
    mask = region_mask(pixels_on_ground(level.homography, SIZE),
                       lambda X, Y: np.ones_like(X, bool))
    horizon = PP[1] - 900.0 * math.tan(math.radians(90.0 - level.tilt_deg))
    rows = np.nonzero(mask.all(axis=1))[0]
    assert not mask[: int(horizon) - 1].any() and abs(rows.min() - horizon) < 1.5


def test_keypoint_errors_of_known_offsets():
    pred = {"a": (10.0, 10.0), "b": (0.0, 0.0), "c": (float("nan"), 1.0), "only_pred": (1, 1)}
    gt = {"a": (13.0, 14.0, 2), "b": [0.0, 0.0], "c": (1.0, 1.0), "only_gt": (5.0, 5.0)}
    assert keypoint_errors(pred, gt) == {"a": 5.0, "b": 0.0}
    assert keypoint_errors({}, gt) == {}


def test_court_keypoints_through_homography_match_camera():
    court = load_court("soccer")
    cam = broadcast()
    got = project_court_keypoints(cam.homography, court)
    ground = {n: p for n, p in court.keypoints.items() if p[2] == 0}
    assert set(got) == set(ground)
    ref = project_camera_points(cam, ground)
    for n in ground:
        assert np.allclose(got[n], ref[n], atol=1e-6)
    # off-plane points are not projected by a homography
    assert project_court_keypoints(cam.homography, court, ["left_near_goal_post_top"]) == {}


def test_points_behind_the_camera_are_nan():
    H = panned().homography
    uv = project_plane_points(H, [[-52.5, -34.0], [40.0, 0.0]])
    assert np.isnan(uv[0]).all() and np.isfinite(uv[1]).all()
    back = back_project_pixels(H, uv[1:])
    assert np.allclose(back, [[40.0, 0.0]], atol=1e-6)
    # the top of a level-ish view sees the sky
    sky = Camera.look_at([0.0, -60.0, 5.0], [0.0, 0.0, 4.0], 1000.0, PP)
    assert np.isnan(back_project_pixels(sky.homography, [[640.0, 0.0]])).all()


# -- cameras ---------------------------------------------------------------------------------


def test_camera_errors_of_known_perturbation():
    truth = broadcast()
    R = rotation([0.3, -1.0, 0.5], 0.1) @ truth.R
    est = Camera(truth.focal_px * 1.02, R, truth.centre + [3.0, 4.0, 0.0], truth.principal_point)
    e = camera_errors(est, truth)
    assert e["focal_rel"] == pytest.approx(0.02, rel=1e-9)
    assert e["position_m"] == pytest.approx(5.0, rel=1e-12)
    assert e["rotation_deg"] == pytest.approx(0.1, rel=1e-9)
    assert camera_errors(truth, truth) == {"focal_rel": 0.0, "position_m": 0.0,
                                           "rotation_deg": 0.0}


def test_rotation_angle_is_accurate_near_zero():
    R = broadcast().R
    for deg in (1e-7, 1e-4, 0.2, 30.0, 179.0):
        assert rotation_angle_deg(rotation([1.0, 2.0, 3.0], deg) @ R, R) == pytest.approx(
            deg, rel=1e-6)


def test_camera_errors_symmetric_option():
    truth = broadcast()
    turned = truth.half_turned()
    assert camera_errors(turned, truth)["rotation_deg"] == pytest.approx(180.0)
    sym = camera_errors(turned, truth, symmetric=True)
    assert sym["rotation_deg"] == pytest.approx(0.0, abs=1e-6)
    assert sym["position_m"] == pytest.approx(0.0, abs=1e-9)


def test_summarise():
    s = summarise([3.0, 1.0, None, float("nan"), 2.0])
    assert (s.n, s.median, s.mean, s.min, s.max) == (3, 2.0, 2.0, 1.0, 3.0)
    assert s.p90 == pytest.approx(2.8)
    assert summarise([]).n == 0 and summarise([]).fmt() == "-"


# -- on the real WC14 annotations (skipped without ../shared/data) ---------------------------------


@pytest.mark.skipif(not (WC14 / "annotations.json").is_file(),
                    reason="../shared/data/wc14 not present")
def test_wc14_ground_truth_against_itself_and_a_shift():
    frames = json.loads((WC14 / "annotations.json").read_text())["frames"]
    length, width = WC14_TEMPLATE_M
    for name in sorted(frames)[:12]:
        H = np.array(frames[name]["homography_world_to_image"])
        assert iou_part(H, H, SIZE, length, width) == 1.0, name
        assert iou_whole(H, H, SIZE, length, width) == 1.0, name
        got = iou_whole(H, shift_homography(H, 1.0), SIZE, length, width)
        assert got == pytest.approx((length - 1.0) / (length + 1.0), rel=2e-3), name


# -- the real-data benchmark's harness (benchmarks/real_data.py) ---------------------------------


def _benchmark_module():
    import importlib.util
    import sys

    if "real_data_bench" in sys.modules:
        return sys.modules["real_data_bench"]
    path = Path(__file__).resolve().parents[2] / "benchmarks" / "real_data.py"
    spec = importlib.util.spec_from_file_location("real_data_bench", path)
    module = importlib.util.module_from_spec(spec)
    sys.modules["real_data_bench"] = module  # dataclasses look their module up there
    spec.loader.exec_module(module)
    return module


def test_benchmark_skips_cleanly_without_data(tmp_path, monkeypatch, capsys):
    bench = _benchmark_module()
    monkeypatch.setattr(bench, "DATA", tmp_path / "no_such_folder")
    assert bench.main(["--self-test", "exact", "--skip", "renders", "hard-floors"]) == 0
    captured = capsys.readouterr()
    assert "not found: WC14, VNL, tennis, Bundesliga and basketball sections skipped" in (
        captured.err + captured.out)


@pytest.mark.skipif(not (WC14 / "annotations.json").is_file(),
                    reason="../shared/data/wc14 not present")
def test_benchmark_self_test_on_real_data(tmp_path, capsys):
    bench = _benchmark_module()
    assert bench.main(["--self-test", "exact", "--limit", "3", "--skip", "renders", "hard-floors",
                       "--out", str(tmp_path)]) == 0
    out = capsys.readouterr().out
    assert "HARNESS SELF-TEST" in out
    assert "100.0 / 100.0 (n=3)" in out
    assert "100.0 | 100.0 | 100.0 / 0 | 0 | 0 of 3" in out  # the oracle is perturbation-proof
    rows = (tmp_path / "real_data_frames.csv").read_text().splitlines()
    sets = ("volleyball_vnl", "tennis_real", "soccer_dfl", "basketball_gasby")
    assert len(rows) == 1 + 3 + 3 * sum((WC14.parent / s).is_dir() for s in sets)


def test_benchmark_stability_row_counts_moved_frames():
    bench = _benchmark_module()

    def outcome(status: str, iou: float):
        return bench.FrameOutcome("wc14", "f", status, 1.0, iou_part=iou)

    base = [outcome("ok", 0.95), outcome("ok", 0.90), outcome("no_fit", float("nan"))]
    perturbed = {"a": [outcome("ok", 0.94), outcome("no_fit", float("nan")), outcome("ok", 0.6)],
                 "b": list(base)}
    row = bench.wc14_stability_row("WC14", base, perturbed)
    # a: (0.94 + 0 + 0.6) / 3; moved: the failure (0.9 -> 0) and the new fit (0 -> 0.6)
    assert row.value == "51.3 | 61.7 / 2 | 0 of 3"
    assert "a | b" in row.metric


def test_benchmark_tells_labels_that_mirror_the_court():
    from fivepoint_sports.camera import Camera

    bench = _benchmark_module()
    camera = Camera.look_at([0.0, -60.0, 20.0], [0.0, 0.0, 0.0], 1000.0, [640.0, 360.0])
    ground = np.array([[-20.0, -30.0], [20.0, -30.0], [20.0, 30.0], [-20.0, 30.0]])
    H = camera.homography
    assert not bench.mirrored_labels(H, ground)
    # the far touchline's points labelled as the near one's: a reflection, which no camera sees
    assert bench.mirrored_labels(H @ np.diag([1.0, -1.0, 1.0]), ground)
    assert bench.mirrored_labels(H @ np.diag([-1.0, 1.0, 1.0]), ground)
    assert not bench.mirrored_labels(H @ np.diag([-1.0, -1.0, 1.0]), ground)  # a half turn


def test_benchmark_counts_a_raising_calibrator_as_failed():
    bench = _benchmark_module()

    def broken(image, court, truth):
        raise RuntimeError("boom")

    truth = bench.Truth("x", "0", SIZE, H=broadcast().homography)
    out = bench.calibrate(broken, np.zeros((720, 1280, 3), np.uint8), load_court("soccer"), truth)
    assert out.status == "error:RuntimeError" and not out.ok and "boom" in out.error


def test_benchmark_posts_row_and_nan_iou_as_failure():
    bench = _benchmark_module()
    court = load_court("soccer")
    cam = Camera.from_angles(90.0, 80.0, 0.0, [48.0, -40.0, 12.0], 2500.0, [640.0, 360.0])
    name = "right_near_goal_post_top"
    X = np.asarray(court.keypoints[name], float)
    uv = cam.project([X])[0] + [3.0, 4.0]  # measured 5 px from our camera's projection

    class Result:
        reference_points = {name: tuple(uv)}

    out = bench.FrameOutcome("wc14", "f", "ok", 1.0, result=Result(), camera=cam,
                             iou_part=0.9, iou_whole=float("nan"))
    truth = bench.Truth("wc14", "f", SIZE, camera=cam, camera_checked=True)
    row = bench.wc14_posts_row("WC14", [out], [truth], court)
    template = [bench.WC14_TEMPLATE_M[0] / 2, X[1], X[2]]  # the derived camera's own goal
    theirs = np.linalg.norm(cam.project([template])[0] - uv)
    assert 5.0 < theirs < 20.0  # the template's goal line is 8 cm further out
    assert row.value == f"{theirs:.1f} / 5.0 (n=1 in 1 frames)"
    truth.camera_checked = False  # unchecked derived cameras are no reference
    assert bench.wc14_posts_row("WC14", [out], [truth], court).value == "-"
    # an ok frame whose IoU_whole is NaN counts 0 with the failures, not skipped
    rows = {r.metric: r.value for r in bench.wc14_rows("WC14", [out], False)}
    assert rows["IoU_whole mean / median (%), failures as 0"].startswith("0.0 / 0.0 (n=1)")
    assert rows["IoU_whole mean / median (%), calibrated frames"] == "-"
