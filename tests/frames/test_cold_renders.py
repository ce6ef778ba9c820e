"""Automatic calibration of the project's own rendered broadcast frames, every sport, several
seeds, camera paths and zooms: the renderer's truth says how close it comes."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest
from conftest import rotation_error_deg

from fivepoint_sports import Camera, load_court
from fivepoint_sports.courts.model import Court, Surface
from fivepoint_sports.detect.pixels import DARK_LINES, EDGE_LINES
from fivepoint_sports.frames.cold import calibrate_image
from fivepoint_sports.frames.tracking import Tracker
from fivepoint_sports.synth.camera_paths import broadcast_camera_path
from fivepoint_sports.synth.people import simulate_people
from fivepoint_sports.synth.renderer import get_renderer, render_frame

SPORTS = ("soccer", "tennis", "volleyball", "badminton", "basketball")
CASES = [(sport, seed, frame) for sport in SPORTS for seed, frame in ((5, 0), (6, 60))]


@pytest.mark.parametrize(("sport", "seed", "frame"), CASES)
def test_rendered_frame(sport: str, seed: int, frame: int) -> None:
    court = load_court(sport)
    path = broadcast_camera_path(court, frame + 1, seed=seed, cuts=False)
    truth = path.cameras[frame]
    image, frame_truth = render_frame(court, truth, (1280, 720), seed=seed,
                                      time_s=frame / path.fps)
    result = calibrate_image(image, court)
    assert result.ok, result.status
    cam = result.camera
    # bounds for any single frame; the medians over clips (focal <= 1 %, rotation <= 0.2 deg)
    # are measured by benchmarks/real_data.py
    assert abs(cam.focal_px / truth.focal_px - 1) < 0.03
    assert rotation_error_deg(cam.R, truth.R) < 0.5
    assert np.linalg.norm(cam.centre - truth.centre) < 0.03 * np.linalg.norm(truth.centre)
    # every keypoint it reports is where the truth has it (those the truth sees)
    seen = {n: uv for n, (u, v, vis) in frame_truth.points.items() if vis
            for uv in [(u, v)]}
    errors = [np.hypot(*(np.subtract(uv, seen[n]))) for n, uv in result.keypoints.items()
              if n in seen]
    assert errors and np.median(errors) < 2.0


#: cut-away cameras of the pipeline benchmark's clips (seed 1) that no frame of calibrated: the
#: badminton side camera (the wooden hall floor in front of it is the most common colour) and
#: the soccer camera high behind a goal (a penalty arc, the penalty-area front and the halfway
#: line, no line of the other direction)
CLIP_CASES = [("badminton", 80, "side"), ("soccer", 90, "high_behind_left")]


@pytest.mark.parametrize(("sport", "frame", "rig"), CLIP_CASES)
def test_cut_away_camera_of_a_clip(sport: str, frame: int, rig: str) -> None:
    court = load_court(sport)
    path = broadcast_camera_path(court, 120, seed=1)
    assert path.rig[frame] == rig
    truth = path.cameras[frame]
    people = simulate_people(court, path.play, path.fps, seed=1)[frame]
    image, _ = get_renderer(court, (1280, 720), seed=1).render(
        truth, people, frame / path.fps, frame_index=frame, look=rig)
    result = calibrate_image(image, court)
    assert result.ok, result.status
    cam = result.camera
    assert abs(cam.focal_px / truth.focal_px - 1) < 0.01
    assert np.linalg.norm(cam.centre - truth.centre) < 0.01 * np.linalg.norm(truth.centre)


def test_court_half_in_shade() -> None:
    # a rendered tennis main camera whose far half lies in a stand's shadow: darker, less
    # chroma, the same hue; the shaded half's lines must count or the fit slides to the near
    # half (before: focal 62 % off, the camera 14 m too far)
    court = load_court("tennis")
    path = broadcast_camera_path(court, 1, seed=2)
    truth = path.cameras[0]
    image, _ = render_frame(court, truth, (1280, 720), seed=2, time_s=0.0)
    result = calibrate_image(image, court)
    assert result.ok, result.status
    assert abs(result.camera.focal_px / truth.focal_px - 1) < 0.01
    assert np.linalg.norm(result.camera.centre - truth.centre) < 0.01 * np.linalg.norm(
        truth.centre)


def _dark_lined(sport: str) -> Court:
    """The sport's court painted otherwise than its rules say: dark lines on a light grey floor
    (as some arenas are)."""
    return replace(load_court(sport), line_colour=(40, 40, 48),
                   surfaces={"grey": Surface("grey", (196, 198, 204), (130, 140, 160))})


@pytest.mark.parametrize(("sport", "seed", "frame"), [("basketball", 6, 60), ("badminton", 7, 30)])
def test_dark_lines_on_a_light_floor(sport: str, seed: int, frame: int) -> None:
    # found first with the model that says so (dark lines), and with the bundled court (white
    # lines) too: its bright lines give no court there, the other polarity's do
    painted = _dark_lined(sport)
    path = broadcast_camera_path(painted, frame + 1, seed=seed, cuts=False)
    truth = path.cameras[frame]
    image, _ = render_frame(painted, truth, (1280, 720), seed=seed, time_s=frame / path.fps)
    for court in (painted, load_court(sport)):
        result = calibrate_image(image, court)
        assert result.ok, result.status
        assert result.line_polarity == DARK_LINES
        assert abs(result.camera.focal_px / truth.focal_px - 1) < 0.02
        assert rotation_error_deg(result.camera.R, truth.R) < 0.3


def test_dark_lines_are_tracked() -> None:
    # the tracker looks for the lines as the cold fit found them: dark
    court = _dark_lined("basketball")
    path = broadcast_camera_path(court, 8, seed=6, cuts=False)
    renderer = get_renderer(court, (1280, 720), seed=6)
    tracker = Tracker(court)
    methods = []
    for i, truth in enumerate(path.cameras):
        image, _ = renderer.render(truth, None, i / path.fps, frame_index=i)
        result = tracker.step(image)
        assert result.ok, (i, result.status)
        assert result.line_polarity == DARK_LINES
        assert abs(result.camera.focal_px / truth.focal_px - 1) < 0.02
        methods.append(result.method)
    assert methods[0] in ("homography", "five_point")
    assert set(methods[1:]) <= {"tracked", "tracked_fixed"}


@pytest.mark.parametrize(("sport", "seed", "frame"), [("basketball", 2016, 12),
                                                     ("volleyball", 6, 60)])
def test_hard_indoor_floor(sport: str, seed: int, frame: int) -> None:
    # two tones of wood, a saturated band, a logo across the centre, another sport's lines in
    # another colour, the lights in a glossy floor: the court's own lines still give the camera
    court = load_court(sport)
    path = broadcast_camera_path(court, frame + 1, seed=seed, cuts=False)
    truth = path.cameras[frame]
    image, _ = render_frame(court, truth, (1280, 720), seed=seed, time_s=frame / path.fps,
                            hard=True)
    result = calibrate_image(image, court)
    assert result.ok, result.status
    assert abs(result.camera.focal_px / truth.focal_px - 1) < 0.02
    assert rotation_error_deg(result.camera.R, truth.R) < 0.3


@pytest.mark.parametrize(("sport", "seed"), [("soccer", 5), ("tennis", 6), ("basketball", 5)])
def test_a_broadcast_lens_is_measured_and_the_focal_comes_back(sport: str, seed: int) -> None:
    """Through a zoom lens of the pincushion real broadcasts show (7.4e-8 px^-2 at 1280 px),
    the cold fit reads k1 and its focal length is the lens' own, not the pinhole's that bends
    the error into the zoom (+1.1 % on such renders before)."""
    court = load_court(sport)
    path = broadcast_camera_path(court, 1, seed=seed, cuts=False)
    truth = path.cameras[0].with_lens(7.4e-8 * path.cameras[0].focal_px ** 2)
    image, _ = render_frame(court, truth, (1280, 720), seed=seed)
    result = calibrate_image(image, court)
    assert result.ok, result.status
    assert result.camera.k1 == pytest.approx(truth.k1, rel=0.1)
    assert abs(result.camera.focal_px / truth.focal_px - 1) < 0.005
    assert 0 < result.std["k1"] < 0.5
    # and a pinhole's frame keeps its pinhole
    image, _ = render_frame(court, path.cameras[0], (1280, 720), seed=seed)
    assert abs(calibrate_image(image, court).camera.k1) < 0.1 * truth.k1


def test_a_wide_view_through_a_strong_lens_is_fitted_to_its_far_ends() -> None:
    # a wide view (f 700 px at 1280 px) bent strongly (k1 0.15): a pinhole registration leaves
    # the pitch's ends out of the narrow lens search's reach (its corner flags 10.6 px off
    # before the wide search); the wide search brings them in
    court = load_court("soccer")
    truth = Camera.look_at([0.0, -62.0, 22.0], [0.0, 0.0, 0.0], 700.0,
                           [640.0, 360.0]).with_lens(0.15)
    image, _ = render_frame(court, truth, (1280, 720), seed=3)
    result = calibrate_image(image, court)
    assert result.ok, result.status
    assert result.camera.k1 == pytest.approx(0.15, rel=0.05)
    X = np.array([[x, y, 0.0] for x in (-52.5, -36.0, 0.0, 36.0, 52.5)
                  for y in (-34.0, -20.16, 0.0, 20.16, 34.0)])
    error = np.linalg.norm(result.camera.project(X) - truth.project(X), axis=1)
    assert error.max() < 3.0


def test_lines_seen_only_as_the_edges_of_painted_areas() -> None:
    # lines painted in the floor's own colour (invisible as lines) over a painted key, centre
    # circle and surround: the court is found, and tracked, from the colour edges of its areas
    # (a view of the centre circle and a key's corner, seed 6's frame 60, fits 4-6 % off in
    # focal length: two areas' edges hold the camera less well than the lines would)
    seed, frame = 2016, 12
    court = load_court("basketball")
    unseen = replace(court, line_colour=court.surfaces["maple"].playing)
    path = broadcast_camera_path(unseen, frame + 3, seed=seed, cuts=False)
    tracker = Tracker(court)
    methods = []
    for i in (frame, frame + 1, frame + 2):
        truth = path.cameras[i]
        image, _ = render_frame(unseen, truth, (1280, 720), seed=seed, time_s=i / path.fps)
        result = tracker.step(image)
        assert result.ok, (i, result.status)
        assert result.line_polarity == EDGE_LINES
        assert abs(result.camera.focal_px / truth.focal_px - 1) < 0.02
        assert rotation_error_deg(result.camera.R, truth.R) < 1.0
        methods.append(result.method)
    assert methods[0] in ("homography", "five_point")
    assert set(methods[1:]) <= {"tracked", "tracked_fixed"}
