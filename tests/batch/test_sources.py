"""Reading a batch's inputs: image sizes from headers, and frames too large to decode."""

from __future__ import annotations

import struct
import zlib
from pathlib import Path

import cv2
import numpy as np
import pytest
from typer.testing import CliRunner

from fivepoint_sports.batch.sources import image_size, read_frames
from fivepoint_sports.cli import app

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
