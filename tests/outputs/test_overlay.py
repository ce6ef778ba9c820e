"""The overlay video: the court drawn through each frame's camera, the status in a corner."""

from __future__ import annotations

from pathlib import Path

import cv2
import numpy as np
from typer.testing import CliRunner

from fivepoint_sports import Camera, load_court
from fivepoint_sports.cli import app
from fivepoint_sports.frames.result import FrameRecord
from fivepoint_sports.outputs.overlay import OVERLAY_COURT_BGR, OverlayVideo, overlay_frame
from fivepoint_sports.synth.clip import render_clip

CAMERA = Camera.look_at([0.0, -24.0, 9.0], [0.0, 0.0, 0.0], 700.0, [320.0, 180.0])


def _frames(path: Path) -> list[np.ndarray]:
    cap = cv2.VideoCapture(str(path))
    out = []
    while True:
        ok, image = cap.read()
        if not ok:
            return out
        out.append(image)


def test_the_court_is_drawn_where_the_camera_sees_it() -> None:
    court = load_court("tennis")
    image = np.full((360, 640, 3), 40, np.uint8)
    record = FrameRecord("clip.mp4", 7, 0.28, "ok", camera=CAMERA, method="tracked")
    out = overlay_frame(image, record, court)
    assert (image == 40).all()  # drawn on a copy
    uv = CAMERA.project(np.array([court.keypoints[n] for n in court.ground_keypoints]))
    inside = uv[(uv[:, 0] > 5) & (uv[:, 0] < 635) & (uv[:, 1] > 50) & (uv[:, 1] < 355)]
    assert len(inside) >= 4
    for u, v in np.round(inside).astype(int):  # every line crossing in view is painted
        patch = out[v - 1:v + 2, u - 1:u + 2].reshape(-1, 3)
        assert (np.abs(patch - OVERLAY_COURT_BGR).max(axis=1) < 60).any(), (u, v)
    # a failed frame: no court, its status in red
    failed = overlay_frame(image, FrameRecord("clip.mp4", 8, 0.32, "no_fit"), court)
    drawn = np.abs(failed.astype(int) - 40).max(axis=2) > 30
    assert drawn[:60, :320].any() and not drawn[60:].any()
    assert (failed[:60, :320, 2] > 150).any()


def test_the_video_has_every_frame_at_the_first_frames_size(tmp_path: Path) -> None:
    court = load_court("tennis")
    path = tmp_path / "o.mp4"
    with OverlayVideo(path, court, fps=10) as video:
        for k, size in enumerate([(360, 640), (720, 1280), (360, 640)]):
            video.write(FrameRecord("a.jpg", k, None, "ok", camera=CAMERA),
                        np.zeros((*size, 3), np.uint8))
        video.write(FrameRecord("gone.jpg", 3, None, "missing", error="missing"), None)
    frames = _frames(path)
    assert video.frames == 3 and len(frames) == 3
    assert all(f.shape == (360, 640, 3) for f in frames)


def test_calibrate_writes_the_overlay_of_a_clip(tmp_path: Path) -> None:
    clip = tmp_path / "clip.mp4"
    render_clip("tennis", clip, frames=6, seed=2, size=(640, 360), cuts=False)
    out = tmp_path / "overlay.mp4"
    run = CliRunner().invoke(app, ["calibrate", str(clip), "--court", "tennis", "--csv",
                                   str(tmp_path / "c.csv"), "--overlay", str(out), "--quiet"])
    assert run.exit_code == 0, run.output
    frames, source = _frames(out), _frames(clip)
    assert len(frames) == 6 and frames[0].shape == source[0].shape
    green = (frames[3][:, :, 1] > 200) & (frames[3][:, :, 0] < 100) & (frames[3][:, :, 2] < 100)
    assert green.sum() > 500  # the court's lines drawn over the frame


def test_an_overlay_needs_a_serial_run_and_an_mp4(tmp_path: Path) -> None:
    for extra, message in ((["--workers", "2"], "without --workers"), ([], "must be an .mp4")):
        name = "o.mp4" if extra else "o.avi"
        run = CliRunner().invoke(app, ["calibrate", str(tmp_path), "--court", "tennis",
                                       "--csv", str(tmp_path / "c.csv"), "--overlay",
                                       str(tmp_path / name), *extra])
        text = " ".join(run.output.split())  # the console wraps long lines
        assert run.exit_code != 0 and message in text and "Traceback" not in text
