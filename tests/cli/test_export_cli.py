"""``fivepoint export``: a camera CSV to OpenCV, COLMAP and SoccerNet files from the command
line, and a clear one-line error (no traceback) for each kind of bad input."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from fivepoint_sports.camera import Camera
from fivepoint_sports.cli import app
from fivepoint_sports.outputs.camera_csv import CameraCsvWriter
from fivepoint_sports.outputs.export import read_export

runner = CliRunner(env={"COLUMNS": "200"})
CAM = Camera.look_at([5.0, -60.0, 18.0], [0.0, 0.0, 0.0], 1400.0, (640.0, 360.0),
                     roll_deg=0.7).with_lens(0.1)
GROUND = np.array([[0.0, 0.0, 0.0], [20.0, 10.0, 0.0], [-35.0, 25.0, 0.0], [52.5, 34.0, 0.0]])


@pytest.fixture
def cameras(tmp_path: Path) -> Path:
    path = tmp_path / "cameras.csv"
    with CameraCsvWriter(path, extra_columns=("k1", "k2", "width", "height")) as out:
        out.write(source="match.mp4", frame=0, camera=CAM, width=1280, height=720)
        out.write(source="match.mp4", frame=1, status="no_court")
        out.write(source="match.mp4", frame=2, camera=CAM, width=1280, height=720)
    return path


@pytest.mark.parametrize(("fmt", "files"), [
    ("opencv", ["match_000000.yml", "match_000002.yml"]),
    ("colmap", ["cameras.txt", "images.txt", "points3D.txt"]),
    ("soccernet", ["match_000000.json", "match_000002.json"]),
])
def test_export_writes_the_files(tmp_path: Path, cameras: Path, fmt: str, files: list) -> None:
    out = tmp_path / "out" / fmt  # created, parents too
    result = runner.invoke(app, ["export", str(cameras), "--format", fmt, "--out", str(out)])
    assert result.exit_code == 0, result.output
    assert f"2 cameras ({fmt})" in result.output
    assert "1 row without an ok camera skipped (1 no_court)" in result.output
    assert sorted(p.name for p in out.iterdir()) == files
    back = read_export(out, fmt)
    assert len(back) == 2
    for _, cam in back:
        np.testing.assert_allclose(cam.project(GROUND), CAM.project(GROUND), rtol=0, atol=1e-6)


@pytest.mark.parametrize(("args", "message"), [
    (["missing.csv", "--format", "opencv"], "CAMERAS.csv: 'missing.csv' does not exist"),
    (["notes.txt", "--format", "opencv"], "not a camera CSV"),
    (["sub", "--format", "opencv"], "CAMERAS.csv: 'sub' is not a file"),
    (["cameras.csv", "--format", "nerf"], "--format: unknown format 'nerf'; use one of opencv"),
])
def test_bad_input_is_one_clear_line(tmp_path: Path, cameras: Path, monkeypatch: pytest.MonkeyPatch,
                                     args: list, message: str) -> None:
    monkeypatch.chdir(tmp_path)
    (tmp_path / "notes.txt").write_text("just some notes\n")
    (tmp_path / "sub").mkdir()
    result = runner.invoke(app, ["export", *args, "--out", "out"])
    assert result.exit_code == 1, result.output
    assert message in result.output and "Traceback" not in result.output
    assert result.output.count("error:") == 1
    assert not (tmp_path / "out").exists()  # judged before anything is made


def test_out_that_cannot_be_a_folder(tmp_path: Path, cameras: Path) -> None:
    blocker = tmp_path / "file"
    blocker.write_text("")
    for out, message in ((blocker, "is a file, not a folder"),
                         (blocker / "sub", "--out: cannot create")):
        result = runner.invoke(app, ["export", str(cameras), "--format", "colmap",
                                     "--out", str(out)])
        assert result.exit_code == 1, result.output
        assert message in result.output and "Traceback" not in result.output
