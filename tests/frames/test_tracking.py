"""Tracking through a rendered clip, cuts, the fixed position, and the clip command."""

from __future__ import annotations

import csv
from pathlib import Path

import numpy as np
import pytest
from conftest import rotation_error_deg
from synthetic import draw_frame
from typer.testing import CliRunner

from fivepoint_sports import Camera, load_court
from fivepoint_sports.batch.sources import read_frames
from fivepoint_sports.cli import app
from fivepoint_sports.frames.cold import calibrate_image
from fivepoint_sports.frames.tracking import Tracker, is_cut
from fivepoint_sports.outputs.camera_csv import camera_from_row, read_camera_csv
from fivepoint_sports.synth.clip import render_clip

SAMPLE = Path(__file__).resolve().parents[2] / "samples" / "tennis_broadcast.mp4"


@pytest.fixture(scope="module")
def clip(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A short soccer clip with a cut (seed chosen for one), rendered once for the module."""
    out = tmp_path_factory.mktemp("clip") / "soccer.mp4"
    render_clip("soccer", out, frames=40, seed=4, size=(960, 540))
    return out


def test_tracks_a_clip_and_restarts_after_cuts(clip: Path) -> None:
    court = load_court("soccer")
    truth = [camera_from_row(r) for r in read_camera_csv(clip.with_name("soccer_truth.csv"))]
    shots = [int(r["shot"]) for r in read_camera_csv(clip.with_name("soccer_truth.csv"))]
    tracker = Tracker(court)
    methods, errs = [], []
    for frame in read_frames(str(clip)):
        result = tracker.step(frame.image)
        assert result.ok, (frame.index, result.status)
        # tracked at 1280 x 720, reported in the clip's 960 x 540 pixels
        np.testing.assert_allclose(result.camera.principal_point, [480.0, 270.0], atol=1e-9)
        methods.append(result.method)
        t = truth[frame.index]
        errs.append((abs(result.camera.focal_px / t.focal_px - 1),
                     rotation_error_deg(result.camera.R, t.R)))
    cold = {i for i, m in enumerate(methods) if m in ("homography", "five_point")}
    cuts = {i for i in range(1, len(shots)) if shots[i] != shots[i - 1]}
    assert 0 in cold and cuts <= cold  # every cut restarts from the detector
    assert len(cold) <= len(cuts) + 3  # and otherwise it tracks
    errs = np.array(errs)
    assert np.median(errs[:, 0]) < 0.01 and np.median(errs[:, 1]) < 0.2


def test_fixed_position_within_a_shot() -> None:
    court = load_court("tennis")
    tracker = Tracker(court)
    methods = [tracker.step(f.image).method for f in read_frames(str(SAMPLE)) if f.index < 40]
    assert "tracked_fixed" in methods
    first = methods.index("tracked_fixed")
    assert all(m == "tracked_fixed" for m in methods[first:])  # one shot: stays fixed


#: pairs of stills of one pitch, the second a nearby view (target moved by dx, dy m, zoomed):
#: close enough that no cut is seen and the first's camera tracks onto the second's lines
#: wrongly (7.2 m and 2.8 m off, matched 0.42 and 0.66) unless it must explain them as well
#: as its shot did
STILL_PAIRS = [((0.95, 9.01, 1473.0), (10.77, -2.26, 0.9905), 0),
               ((-10.98, 5.22, 1331.8), (-1.28, -1.54, 1.0147), 32)]


@pytest.mark.parametrize("view, move, seed", STILL_PAIRS)
def test_stills_in_a_row_are_not_tracked_onto_each_other(
        view: tuple[float, float, float], move: tuple[float, float, float], seed: int) -> None:
    court = load_court("soccer")
    (x, y, f), (dx, dy, zoom) = view, move
    cams = [Camera.look_at([0.0, -60.0, 18.0], [x, y, 0.0], f, [640.0, 360.0]),
            Camera.look_at([0.0, -60.0, 18.0], [x + dx, y + dy, 0.0], f * zoom, [640.0, 360.0])]
    images = [draw_frame(court, cam, surface=(60, 125, 70), seed=s, occluders=6)
              for cam, s in zip(cams, (seed, seed + 1000))]
    tracker = Tracker(court)
    for cam, image in zip(cams, images):
        tracked, cold = tracker.step(image), calibrate_image(image, court)
        assert tracked.ok and cold.ok
        assert np.linalg.norm(tracked.camera.centre - cam.centre) < 0.5
        np.testing.assert_allclose(tracked.camera.centre, cold.camera.centre, atol=1e-6)


def test_cut_detector() -> None:
    rng = np.random.default_rng(0)
    a = rng.uniform(0, 255, (36, 64)).astype(np.float32)
    assert not is_cut(a, a + rng.normal(0, 3, a.shape).astype(np.float32))
    assert is_cut(a, 255 - a)
    assert is_cut(None, a)


def test_calibrate_a_clip_with_recording_and_resume(tmp_path: Path) -> None:
    runner = CliRunner(env={"COLUMNS": "200"})
    out, rrd = tmp_path / "cams.csv", tmp_path / "cams.rrd"
    result = runner.invoke(app, ["calibrate", str(SAMPLE), "--court", "tennis", "--csv",
                                 str(out), "--rrd", str(rrd), "--quiet"])
    assert result.exit_code == 0, result.output
    rows = list(csv.DictReader(open(out)))
    assert len(rows) == 100 and all(r["status"] == "ok" for r in rows)
    assert rows[10]["time_s"] == "0.4" and rows[10]["frame"] == "10"
    assert {r["method"] for r in rows} >= {"tracked_fixed"}
    assert rrd.stat().st_size > 100_000
    # an interrupted run: keep half the rows, resume, get the same frames back
    lines = out.read_text().splitlines(keepends=True)
    out.write_text("".join(lines[:51]))
    result = runner.invoke(app, ["calibrate", str(SAMPLE), "--court", "tennis", "--csv",
                                 str(out), "--resume", "--quiet"])
    assert result.exit_code == 0, result.output
    again = list(csv.DictReader(open(out)))
    assert [int(r["frame"]) for r in again] == list(range(100))
    truth = [camera_from_row(r) for r in read_camera_csv(SAMPLE.with_name(
        "tennis_broadcast_truth.csv"))]
    f_err = [abs(float(r["focal_px"]) / truth[int(r["frame"])].focal_px - 1) for r in again]
    assert np.median(f_err) < 0.01


def test_bad_video_gets_a_row_and_a_failing_exit(tmp_path: Path) -> None:
    broken = tmp_path / "broken.mp4"
    broken.write_bytes(SAMPLE.read_bytes()[:5000])  # truncated
    runner = CliRunner(env={"COLUMNS": "200"})
    out = tmp_path / "c.csv"
    result = runner.invoke(app, ["calibrate", str(broken), str(tmp_path / "none.mp4"),
                                 "--court", "tennis", "--csv", str(out), "--quiet"])
    assert result.exit_code == 1 and "Traceback" not in result.output
    status = {Path(r["source"]).name: r["status"] for r in csv.DictReader(open(out))}
    assert status == {"broken.mp4": "unreadable", "none.mp4": "missing"}


def test_a_killed_run_loses_nothing_and_resumes(tmp_path: Path) -> None:
    import signal
    import subprocess
    import sys
    import time

    out = tmp_path / "cams.csv"
    cmd = [sys.executable, "-m", "fivepoint_sports.cli", "calibrate", str(SAMPLE), "--court",
           "tennis", "--csv", str(out), "--quiet", "--no-track"]
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline:
        if out.exists() and out.read_text().count("\n") >= 4:
            break
        time.sleep(0.05)
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    rows = list(csv.DictReader(open(out)))
    assert 3 <= len(rows) < 100
    whole = [r for r in rows if r.get("h33")]
    assert len(whole) >= len(rows) - 1  # at most the row being written is cut
    runner = CliRunner(env={"COLUMNS": "200"})
    result = runner.invoke(app, ["calibrate", str(SAMPLE), "--court", "tennis", "--csv",
                                 str(out), "--resume", "--quiet"])
    assert result.exit_code == 0, result.output
    frames = [int(r["frame"]) for r in csv.DictReader(open(out))]
    assert sorted(frames) == list(range(100)) and len(frames) == 100


def test_a_shot_through_a_zoom_lens_shares_its_k1_and_follows_the_zoom(tmp_path: Path) -> None:
    """Through the pincushion real broadcasts show, falling as the lens zooms in: a tracked
    shot keeps its cold start's k1 while the zoom holds, fits it again once the focal length
    has moved, and stays within 10 % of the lens' own."""
    out = tmp_path / "zoom.mp4"
    render_clip("soccer", out, frames=48, seed=3, cuts=False, lens=7.4e-8)
    truth = [camera_from_row(r) for r in read_camera_csv(out.with_name("zoom_truth.csv"))]
    assert truth[-1].focal_px / truth[0].focal_px - 1 > 0.06  # the clip zooms in
    tracker = Tracker(load_court("soccer"))
    k1, k1_err, focal_err = [], [], []
    for frame in read_frames(str(out)):
        result = tracker.step(frame.image)
        assert result.ok, (frame.index, result.status)
        t = truth[frame.index]
        k1.append(result.camera.k1)
        k1_err.append(abs(result.camera.k1 / t.k1 - 1))
        focal_err.append(abs(result.camera.focal_px / t.focal_px - 1))
    assert max(k1_err) < 0.1 and np.median(focal_err) < 0.005
    assert len(set(k1)) >= 2  # fitted again as the zoom moved
    assert k1[1:10] == [k1[0]] * 9  # and shared while it held
