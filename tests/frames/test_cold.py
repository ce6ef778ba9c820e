"""Automatic calibration of one frame: exact recovery on synthetic frames of every sport, hard
cases, and the calibrate command."""

from __future__ import annotations

import csv
from pathlib import Path

import cv2
import numpy as np
import pytest
from conftest import rotation_error_deg
from synthetic import court_candidates, draw_frame
from typer.testing import CliRunner

from fivepoint_sports import Camera, load_court
from fivepoint_sports.cli import app
from fivepoint_sports.frames.cold import calibrate_image
from fivepoint_sports.outputs.camera_csv import STD_COLUMNS
from fivepoint_sports.outputs.debug_sheet import draw_debug
from fivepoint_sports.register.search import canonical_camera

# each sport's main camera, asymmetric (off the court's symmetry planes, a little roll)
SCENES = {
    "tennis": Camera.look_at([-29.0, 1.1, 10.5], [-2.0, 0.3, 0.0], 1500.0, [640.0, 360.0], 0.8),
    "soccer": Camera.look_at([3.0, -62.0, 19.0], [24.0, 2.0, 0.0], 1300.0, [640.0, 360.0], -0.6),
    "volleyball": Camera.look_at([0.4, -19.0, 7.5], [0.5, 0.2, 0.0], 1150.0, [640.0, 360.0],
                                 0.5),
    "badminton": Camera.look_at([-16.0, 0.6, 7.0], [-1.0, 0.1, 0.0], 1250.0, [640.0, 360.0],
                                -0.7),
    "basketball": Camera.look_at([1.5, -19.0, 8.0], [3.0, 0.5, 0.0], 1050.0, [640.0, 360.0],
                                 0.4),
}
SURFACES = {"tennis": (150, 98, 58), "soccer": (60, 125, 70), "volleyball": (90, 140, 200),
            "badminton": (80, 120, 60), "basketball": (110, 160, 205)}


def _errors(cam: Camera, truth: Camera) -> tuple[float, float, float]:
    return (abs(cam.focal_px / truth.focal_px - 1),
            float(np.linalg.norm(cam.centre - truth.centre)), rotation_error_deg(cam.R, truth.R))


@pytest.mark.parametrize("sport", sorted(SCENES))
def test_recovers_the_camera_of_a_synthetic_frame(sport: str) -> None:
    court, truth = load_court(sport), SCENES[sport]
    img = draw_frame(court, truth, surface=SURFACES[sport], seed=1, occluders=6)
    result = calibrate_image(img, court)
    assert result.ok, result.status
    df, dc, dr = _errors(result.camera, truth)
    assert df < 0.01 and dr < 0.2 and dc < 0.02 * np.linalg.norm(truth.centre)
    # the keypoints it reports are where the camera puts them
    for name, uv in result.keypoints.items():
        p = truth.project(np.array(court.keypoints[name])[None])[0]
        assert np.linalg.norm(p - uv) < 2.0, name
    assert result.reproj_rms_px < 1.0


def test_frame_without_a_court() -> None:
    rng = np.random.default_rng(4)
    img = cv2.GaussianBlur(rng.integers(0, 255, (720, 1280, 3), dtype=np.uint8), (0, 0), 3)
    result = calibrate_image(img, load_court("soccer"))
    assert not result.ok and result.status in ("no_court", "no_fit")
    assert result.camera is None


def test_half_the_court_hidden() -> None:
    court, truth = load_court("tennis"), SCENES["tennis"]
    img = draw_frame(court, truth, surface=SURFACES["tennis"], seed=2)
    img[:, 700:] = (40, 45, 50)  # the right part of the frame is stands
    result = calibrate_image(img, court)
    if result.has_camera:  # calibrating from what is left is fine; a wrong camera is not
        df, _, dr = _errors(result.camera, truth)
        assert df < 0.03 and dr < 0.5
        # (a court half over the stands is doubted: the stands could be the floor's edge)
    else:
        assert result.status in ("no_court", "no_fit")


def test_heavy_occlusion() -> None:
    court, truth = load_court("volleyball"), SCENES["volleyball"]
    img = draw_frame(court, truth, surface=SURFACES["volleyball"], seed=3, occluders=40)
    result = calibrate_image(img, court)
    assert result.ok
    df, _, dr = _errors(result.camera, truth)
    assert df < 0.02 and dr < 0.3


@pytest.mark.parametrize(
    "image",
    [
        np.zeros((720, 1280, 3), np.float32),  # not 8-bit
        np.zeros((10, 10, 3), np.uint8),  # too small
        np.zeros((720, 1280, 4), np.uint8),  # four channels
        "frame.jpg",  # not an array
    ],
)
def test_bad_images_raise(image) -> None:
    with pytest.raises(ValueError, match="image"):
        calibrate_image(image, load_court("tennis"))


def test_calibrate_command(tmp_path: Path) -> None:
    court, truth = load_court("tennis"), SCENES["tennis"]
    good = tmp_path / "frames"
    good.mkdir()
    cv2.imwrite(str(good / "a.png"), draw_frame(court, truth, surface=SURFACES["tennis"]))
    (good / "broken.jpg").write_bytes(b"not an image")
    out = tmp_path / "cams.csv"
    debug = tmp_path / "debug"
    runner = CliRunner(env={"COLUMNS": "200"})
    result = runner.invoke(app, ["calibrate", str(good), str(tmp_path / "missing.png"),
                                 "--court", "tennis", "--csv", str(out),
                                 "--debug-dir", str(debug)])
    assert result.exit_code == 1  # bad inputs make the batch fail at the end
    assert "Traceback" not in result.output
    rows = {Path(r["source"]).name: r for r in csv.DictReader(open(out))}
    assert rows["a.png"]["status"] == "ok"
    assert float(rows["a.png"]["focal_px"]) == pytest.approx(truth.focal_px, rel=0.01)
    assert rows["a.png"]["method"] in ("homography", "five_point")
    # the error bars: the truth within two of them
    std = float(rows["a.png"]["std_focal_px"])
    assert 0 < std and abs(float(rows["a.png"]["focal_px"]) - truth.focal_px) < 2 * std
    assert all(float(rows["a.png"][c]) > 0 for c in STD_COLUMNS)
    assert rows["broken.jpg"]["status"] == "unreadable" and rows["broken.jpg"]["focal_px"] == ""
    assert rows["broken.jpg"]["std_focal_px"] == ""
    assert rows["missing.png"]["status"] == "missing"
    assert (debug / "a.jpg").exists()


def test_calibrate_command_unknown_court(tmp_path: Path) -> None:
    runner = CliRunner()
    result = runner.invoke(app, ["calibrate", "x.png", "--court", "cricket", "--csv",
                                 str(tmp_path / "c.csv")])
    assert result.exit_code == 1 and "unknown court" in result.output


@pytest.mark.parametrize("sport", sorted(SCENES))
def test_every_candidate_camera_explains_its_own_matches(sport: str) -> None:
    # a candidate refined in one half-turn of the court and reported in the other must carry
    # its matches into the reported frame: its world samples project onto their image points
    court, truth = load_court(sport), SCENES[sport]
    candidates = court_candidates(
        draw_frame(court, truth, surface=SURFACES[sport], seed=1, occluders=6), court)
    assert candidates
    for reg in candidates:
        m = reg.matches
        assert len(m.world) >= 40
        off = np.sum((reg.camera.project(m.world) - m.image) * m.normals, axis=1)
        assert np.abs(off).max() <= 3.0 + 1e-6
        # and the reported frame is the one CONVENTIONS.md fixes
        assert canonical_camera(reg.camera, court) is reg.camera


def test_a_frame_that_fits_no_court_is_looked_at_again(monkeypatch) -> None:
    # the first look's registration finds nothing (as when the line detector's draw lost a court
    # line): the second look, the pixel grid scanned half-turned, gives the camera
    import fivepoint_sports.frames.cold as pipeline

    court, truth = load_court("soccer"), SCENES["soccer"]
    img = draw_frame(court, truth, surface=SURFACES["soccer"], seed=1, occluders=6)
    looks = []
    detect, register = pipeline.detect_lines, pipeline.register_court

    def detect_lines(evidence, **kw):
        looks.append(kw.get("look", 0))
        return detect(evidence, **kw)

    def register_court(*args, **kw):  # the first look's registration finds nothing
        return [] if not any(looks[1:]) else register(*args, **kw)

    monkeypatch.setattr(pipeline, "detect_lines", detect_lines)
    monkeypatch.setattr(pipeline, "register_court", register_court)
    result = calibrate_image(img, court, keep_debug=True)
    assert result.ok and result.debug["look"] == 1
    assert looks[0] == 0 and looks[-1] == 1  # the other surfaces (first look) came between
    df, dc, dr = _errors(result.camera, truth)
    assert df < 0.01 and dr < 0.2 and dc < 0.02 * np.linalg.norm(truth.centre)
    # nor when its lines explain too little of its line pixels (texture, not a court)
    looks.clear()
    monkeypatch.setattr(pipeline, "MIN_LINE_SHARE", 1.01)
    assert calibrate_image(img, court).status == "no_fit" and set(looks) == {0}
    # without another look the frame stays unfitted
    looks.clear()
    monkeypatch.setattr(pipeline, "MIN_LINE_SHARE", 0.0)
    monkeypatch.setattr(pipeline, "MAX_LOOKS", 1)
    assert calibrate_image(img, court).status == "no_fit" and set(looks) == {0}


def test_a_circle_without_its_line_gives_way_to_the_next(monkeypatch) -> None:
    # the end of the centre circle without the halfway line, and the penalty area with its arc
    # (as in WC14's frame 172): with chords only, the centre circle makes no hypothesis and the
    # penalty arc on the penalty area's front does; with two lines the first circle suffices
    import fivepoint_sports.frames.cold as pipeline
    import fivepoint_sports.register.search as search

    court = load_court("soccer")
    truth = Camera.from_angles(74.8, 83.6, 0.0, [0.4, -73.9, 13.5], 3200.0, [639.5, 359.5])
    img = draw_frame(court, truth, surface=SURFACES["soccer"], seed=1, occluders=12)
    result = calibrate_image(img, court, keep_debug=True)
    assert result.ok and len(result.debug["ellipses"]) == 1
    df, dc, dr = _errors(result.camera, truth)
    assert df < 0.01 and dr < 0.2 and dc < 0.01 * np.linalg.norm(truth.centre)
    monkeypatch.setattr(search, "arc_line_hypotheses", lambda *args: np.zeros((0, 3, 3)))
    result = calibrate_image(img, court, keep_debug=True)
    assert result.ok and len(result.debug["ellipses"]) == 2
    df, dc, dr = _errors(result.camera, truth)
    assert df < 0.01 and dr < 0.2 and dc < 0.01 * np.linalg.norm(truth.centre)
    monkeypatch.setattr(pipeline, "MAX_ELLIPSES", 1)
    assert not calibrate_image(img, court).ok  # (the lines grouped otherwise fit it wrongly,
    monkeypatch.setattr(pipeline, "ALTERNATIVE_GROUPINGS", 0)  # and the fit is doubted)
    assert calibrate_image(img, court).status == "no_fit"


@pytest.mark.parametrize("centre, target, focal", [
    ((2.0, -18.0, 8.0), (2.0, 3.5), 2200.0), ((2.0, -18.0, 8.0), (2.5, 2.0), 2600.0),
    ((3.0, -16.0, 7.0), (3.0, 2.5), 2400.0)])
def test_a_centre_court_basketball_view_is_calibrated_from_its_circles(
        monkeypatch, centre: tuple[float, ...], target: tuple[float, float], focal: float
) -> None:
    # the halfway line, the far sideline, the centre circle and the three-point arc: one line
    # of each direction, no chord of a large circle; two lines and a circle's ellipse do it
    import fivepoint_sports.register.search as search

    court = load_court("basketball")
    truth = Camera.look_at(list(centre), [*target, 0.0], focal, [640.0, 360.0], 0.3)
    img = draw_frame(court, truth, surface=SURFACES["basketball"], seed=1, occluders=8)
    result = calibrate_image(img, court)
    assert result.ok, result.status
    df, dc, dr = _errors(result.camera, truth)
    assert df < 0.005 and dr < 0.1 and dc < 0.005 * np.linalg.norm(truth.centre)
    monkeypatch.setattr(search, "arc_line_hypotheses", lambda *args: np.zeros((0, 3, 3)))
    # (what is left matches too little to be trusted: no camera, or an uncertain one)
    assert calibrate_image(img, court).status in ("no_fit", "uncertain")


@pytest.mark.parametrize("scale", [0.75, 1.5])
def test_a_frame_of_another_size_is_calibrated_at_the_working_width(scale: float) -> None:
    # 960 x 540 and 1920 x 1080: calibrated resized to 1280 px wide, reported in its own pixels
    court = load_court("soccer")
    truth = SCENES["soccer"].resized(scale)
    size = (round(1280 * scale), round(720 * scale))
    img = draw_frame(court, truth, size=size, surface=SURFACES["soccer"], seed=1, occluders=6)
    result = calibrate_image(img, court, keep_debug=True)
    assert result.ok, result.status
    np.testing.assert_allclose(result.camera.principal_point, [size[0] / 2, size[1] / 2])
    df, dc, dr = _errors(result.camera, truth)
    assert df < 0.01 and dr < 0.2 and dc < 0.02 * np.linalg.norm(truth.centre)
    for name, uv in result.keypoints.items():
        p = truth.project(np.array(court.keypoints[name])[None])[0]
        assert np.linalg.norm(p - uv) < 2.0 * scale, name
    assert result.debug["working_scale"] == pytest.approx(1 / scale)
    assert result.debug["evidence"].shape == (720, 1280)  # the debug stays at the working size
    assert draw_debug(img, result, court).shape == (1440, 2560, 3)


def test_a_result_is_mapped_back_to_the_frame_pixels() -> None:
    # camera, keypoints, reference points and RMS of a frame calibrated at twice its size
    from fivepoint_sports.frames.result import FrameResult
    from fivepoint_sports.frames.working_size import to_frame_pixels

    cam = SCENES["soccer"]
    big = FrameResult("ok", cam.with_stats(1.0, None).resized(2.0), "five_point",
                      {"a": (101.5, 41.5)}, {"b": (21.5, 61.5)}, 0.8, 0.9)
    to_frame_pixels(big, 2.0)
    assert big.camera.focal_px == pytest.approx(cam.focal_px)
    np.testing.assert_allclose(big.camera.principal_point, cam.principal_point)
    assert big.camera.rms_px == pytest.approx(1.0) and big.reproj_rms_px == pytest.approx(0.4)
    assert big.keypoints == {"a": (50.5, 20.5)} and big.reference_points == {"b": (10.5, 30.5)}


def test_working_scale() -> None:
    from fivepoint_sports.frames.working_size import working_scale

    assert working_scale((720, 1280)) == 1.0 and working_scale((640, 1138)) == 1.0
    assert working_scale((1280, 720)) == 1.0  # a portrait frame of the same diagonal
    assert working_scale((1080, 1920)) == pytest.approx(2 / 3)
    assert working_scale((360, 640)) == pytest.approx(2.0)
    assert working_scale((32, 90000)) == 1.0  # resizing would leave a side under 32 px
