"""Reading a batch's inputs: image sizes from headers, frames too large to decode, and the
frames of a folder or glob of stills (their index, time and size; the recording's timeline)."""

from __future__ import annotations

import shutil
import struct
import zlib
from pathlib import Path

import cv2
import numpy as np
import pytest
from typer.testing import CliRunner

from fivepoint_sports import iter_cameras
from fivepoint_sports.batch.sources import expand_inputs, frame_positions, image_size, read_frames
from fivepoint_sports.cli import app
from fivepoint_sports.outputs.camera_csv import read_camera_csv

SAMPLE = Path(__file__).resolve().parents[2] / "samples" / "tennis_frame.jpg"


def _huge_png(path: Path, width: int, height: int) -> Path:
    """A PNG of ``width`` x ``height`` black pixels whose data stops after a few rows: a few
    kilobytes whose header promises gigabytes."""
    def chunk(kind: bytes, data: bytes) -> bytes:
        return (struct.pack(">I", len(data)) + kind + data
                + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF))
    rows = zlib.compress((b"\x00" * (1 + 3 * width)) * 4, 9)
    header = struct.pack(">IIBBBBB", width, height, 8, 2, 0, 0, 0)
    path.write_bytes(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", header) + chunk(b"IDAT", rows)
                     + chunk(b"IEND", b""))
    return path


@pytest.mark.parametrize("suffix, flags", [
    (".png", []), (".jpg", []), (".bmp", []), (".webp", []),
    (".webp", [cv2.IMWRITE_WEBP_QUALITY, 101]), (".jpg", [cv2.IMWRITE_JPEG_PROGRESSIVE, 1])])
def test_image_size_from_the_header(tmp_path: Path, suffix: str, flags: list[int]) -> None:
    path = tmp_path / f"frame{suffix}"
    assert cv2.imwrite(str(path), np.zeros((123, 457, 3), np.uint8), flags)
    assert image_size(path) == (457, 123)


def test_image_size_of_what_it_cannot_tell(tmp_path: Path) -> None:
    (tmp_path / "a.txt").write_text("not an image")
    assert image_size(tmp_path / "a.txt") is None
    assert image_size(tmp_path / "missing.png") is None
    assert image_size(_huge_png(tmp_path / "h.png", 40000, 30000)) == (40000, 30000)


def test_a_frame_too_large_is_not_decoded(tmp_path: Path) -> None:
    huge = _huge_png(tmp_path / "huge.png", 40000, 30000)
    (frame,) = read_frames(str(huge))
    assert frame.image is None and frame.error == "too_large"
    (frame,) = read_frames(str(SAMPLE), max_pixels=1000)
    assert frame.error == "too_large"
    (frame,) = read_frames(str(SAMPLE))
    assert frame.image is not None and frame.error == ""


def test_a_batch_goes_on_past_a_frame_too_large(tmp_path: Path) -> None:
    huge = _huge_png(tmp_path / "huge.png", 40000, 30000)
    out = tmp_path / "c.csv"
    result = CliRunner().invoke(app, ["calibrate", str(huge), str(SAMPLE), "--court", "tennis",
                                      "--csv", str(out), "--quiet"])
    assert result.exit_code == 1, result.output
    assert "Traceback" not in result.output and "too_large" in result.output
    rows = out.read_text().splitlines()[1:]
    assert rows[0].split(",")[3] == "too_large" and rows[1].split(",")[3] == "ok"
    # the bound is the user's: the sample itself is too large for 1000 pixels
    result = CliRunner().invoke(app, ["calibrate", str(SAMPLE), "--court", "tennis", "--csv",
                                      str(tmp_path / "d.csv"), "--max-pixels", "1000", "--quiet"])
    assert result.exit_code == 1 and "too_large" in (tmp_path / "d.csv").read_text()


def _clip(path: Path, frames: int = 100) -> Path:
    """A small MJPEG AVI of noise frames."""
    writer = cv2.VideoWriter(str(path), cv2.VideoWriter_fourcc(*"MJPG"), 25, (160, 90))
    rng = np.random.default_rng(0)
    for _ in range(frames):
        writer.write(rng.integers(0, 255, (90, 160, 3), dtype=np.uint8))
    writer.release()
    return path


def test_a_video_cut_short_ends_with_a_truncated_frame(tmp_path: Path) -> None:
    whole = _clip(tmp_path / "whole.avi", 30)
    frames = list(read_frames(str(whole)))
    assert len(frames) == 30 and all(f.error == "" for f in frames)
    cut = tmp_path / "cut.avi"
    cut.write_bytes(whole.read_bytes()[: int(0.4 * whole.stat().st_size)])
    frames = list(read_frames(str(cut)))
    assert 5 < len(frames) < 25
    assert all(f.image is not None for f in frames[:-1])
    assert frames[-1].error == "truncated" and frames[-1].index == len(frames) - 1
    result = CliRunner().invoke(app, ["calibrate", str(cut), "--court", "tennis", "--csv",
                                      str(tmp_path / "c.csv"), "--quiet", "--no-track"])
    assert result.exit_code == 1 and "truncated" in result.output
    assert (tmp_path / "c.csv").read_text().splitlines()[-1].split(",")[3] == "truncated"


def test_the_stills_of_a_folder_or_glob_are_its_frames_in_natural_order(tmp_path: Path) -> None:
    for name in ("f10.jpg", "f2.jpg", "f1.jpg", "notes.txt"):
        (tmp_path / name).write_bytes(b"")
    (tmp_path / "clip.mp4").write_bytes(b"")
    expected = [str(tmp_path / n) for n in ("clip.mp4", "f1.jpg", "f2.jpg", "f10.jpg")]
    assert expand_inputs([str(tmp_path)]) == expected
    assert expand_inputs([str(tmp_path / "f*.jpg")]) == expected[1:]
    assert frame_positions(expected) == [0, 0, 1, 2]  # a video's frames are its own
    # stills named one by one (a shell's glob) are numbered in their folder, as given
    named = [str(tmp_path / "f2.jpg"), str(tmp_path / "f1.jpg"), str(SAMPLE)]
    assert frame_positions(named) == [0, 1, 0]


def _rrd_status(path: Path) -> dict[int, str]:
    from rerun.chunk import RrdReader

    out = {}
    for chunk in RrdReader(path).stream().to_chunks():
        if chunk.entity_path.lstrip("/") != "status":
            continue
        batch = chunk.to_record_batch()
        frames = batch.column("frame").to_pylist()
        texts = batch.column("TextLog:text").to_pylist()
        out.update({f: t[0] for f, t in zip(frames, texts)})
    return out


def test_a_folder_of_stills_is_one_browsable_batch(tmp_path: Path) -> None:
    """Each still is the frame of its place in the folder (natural order), at frame / --fps
    seconds, with its size; the recording's timeline runs over them all, each naming its
    file; a resumed run calibrates only the still missing."""
    stills = tmp_path / "stills"
    stills.mkdir()
    for name in ("s10.jpg", "s2.jpg", "s1.jpg"):
        shutil.copy(SAMPLE, stills / name)
    out, rrd = tmp_path / "c.csv", tmp_path / "c.rrd"
    run = CliRunner().invoke(app, ["calibrate", str(stills), "--court", "tennis", "--csv",
                                   str(out), "--rrd", str(rrd), "--fps", "25", "--quiet"])
    assert run.exit_code == 0, run.output
    rows = read_camera_csv(out)
    assert [(Path(r["source"]).name, r["frame"], r["time_s"]) for r in rows] == [
        ("s1.jpg", "0", "0.0"), ("s2.jpg", "1", "0.04"), ("s10.jpg", "2", "0.08")]
    assert all((r["status"], r["width"], r["height"]) == ("ok", "1280", "720") for r in rows)
    status = _rrd_status(rrd)
    assert sorted(status) == [0, 1, 2] and status[2].startswith("s10.jpg frame 2: ok")
    # the same rows from Python, through the same engine
    records = list(iter_cameras(str(stills), "tennis", fps=25))
    assert [(r.frame, r.time_s, r.image_size) for r in records] == [
        (0, 0.0, (1280, 720)), (1, 0.04, (1280, 720)), (2, 0.08, (1280, 720))]
    assert [f"{r.camera.focal_px!r}" for r in records] == [r["focal_px"] for r in rows]
    # a run cut short after two stills, resumed: the third is calibrated, as frame 2
    lines = out.read_text().splitlines(keepends=True)
    out.write_text("".join(lines[:3]))
    run = CliRunner().invoke(app, ["calibrate", str(stills), "--court", "tennis", "--csv",
                                   str(out), "--fps", "25", "--resume", "--quiet"])
    assert run.exit_code == 0, run.output
    again = read_camera_csv(out)
    assert [r["frame"] for r in again] == ["0", "1", "2"] and again[2] == rows[2] | {
        "time_ms": again[2]["time_ms"]}
