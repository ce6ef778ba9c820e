"""``fivepoint project``: points through a camera CSV from the command line."""

from __future__ import annotations

import csv
import re
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from fivepoint_sports.camera import Camera
from fivepoint_sports.cli import app
from fivepoint_sports.outputs.camera_csv import RUN_COLUMNS, CameraCsvWriter

runner = CliRunner(env={"COLUMNS": "200"})
CAM = Camera.look_at([5.0, -60.0, 18.0], [0.0, 0.0, 0.0], 1400.0, (640.0, 360.0),
                     roll_deg=0.7).with_lens(0.1)
FEET = np.array([[0.0, 0.0, 0.0], [20.0, 10.0, 0.0], [-35.0, 25.0, 0.0]])


@pytest.fixture
def cameras(tmp_path: Path) -> Path:
    path = tmp_path / "cameras.csv"
    with CameraCsvWriter(path, extra_columns=RUN_COLUMNS) as out:
        out.write(source="match.mp4", frame=0, camera=CAM, method="five_point",
                  std_focal_px=10.0, std_cam_x=0.2, std_cam_y=0.2, std_cam_z=0.2,
                  std_pan_deg=0.05, std_tilt_deg=0.05, std_roll_deg=0.05, std_k1=0.01)
        out.write(source="match.mp4", frame=1, status="no_court")
    return path


def read(path: Path) -> list[dict[str, str]]:
    with open(path, newline="") as fh:
        return list(csv.DictReader(fh))


def test_foot_points_onto_the_pitch_and_back(tmp_path: Path, cameras: Path) -> None:
    feet = tmp_path / "feet.csv"
    lines = ["frame,id,u,v,team"] + [f"0,{i},{float(u)!r},{float(v)!r},home"
                                     for i, (u, v) in enumerate(CAM.project(FEET))]
    feet.write_text("\n".join(lines + ["1,9,600,500,away", "5,9,600,500,away"]) + "\n")
    out = tmp_path / "pitch.csv"
    result = runner.invoke(app, ["project", str(cameras), str(feet), "--out", str(out)])
    assert result.exit_code == 0, result.output
    assert "5 points" in result.output and "3 ok, 2 no_camera" in result.output
    rows = read(out)
    assert list(rows[0]) == ["frame", "id", "u", "v", "team", "x_m", "y_m", "std_x_m",
                             "std_y_m", "status"]
    np.testing.assert_allclose([[float(r["x_m"]), float(r["y_m"])] for r in rows[:3]],
                               FEET[:, :2], atol=1e-9)
    assert all(float(r["std_x_m"]) > 0 and float(r["std_y_m"]) > 0 for r in rows[:3])
    assert [r["status"] for r in rows[3:]] == ["no_camera"] * 2 and rows[3]["x_m"] == ""
    # and back to pixels: the ok rows
    ground = tmp_path / "ground.csv"
    ground.write_text("frame,id,x_m,y_m\n" + "".join(
        f"0,{r['id']},{r['x_m']},{r['y_m']}\n" for r in rows[:3]) + "0,7,0,-100\n")
    image = tmp_path / "image.csv"
    result = runner.invoke(app, ["project", str(cameras), str(ground), "--out", str(image),
                                 "--to-image"])
    assert result.exit_code == 0, result.output
    assert "3 ok, 1 behind" in result.output
    back = read(image)
    assert list(back[0]) == ["frame", "id", "x_m", "y_m", "u", "v", "status"]
    np.testing.assert_allclose([[float(r["u"]), float(r["v"])] for r in back[:3]],
                               CAM.project(FEET), atol=1e-6)
    assert back[3]["status"] == "behind" and back[3]["u"] == ""


@pytest.mark.parametrize(("points", "extra", "message"), [
    (None, [], r"POINTS.csv: '.*nowhere.csv' does not exist"),
    ("frame,id,x,y\n0,1,2,3\n", [], r"feet.csv: no column u, v"),
    ("frame,id,u,v\n0,1,left,3\n", [], r"feet.csv: line 2: u 'left' is not a number"),
    ("frame,id,u,v\n0,1,2,3\n", ["--to-image"], r"feet.csv: no column x_m, y_m"),
])
def test_bad_input_is_one_line_and_exit_1(tmp_path: Path, cameras: Path, points: str | None,
                                          extra: list[str], message: str) -> None:
    feet = tmp_path / ("feet.csv" if points is not None else "nowhere.csv")
    if points is not None:
        feet.write_text(points)
    result = runner.invoke(app, ["project", str(cameras), str(feet), "--out",
                                 str(tmp_path / "out.csv"), *extra])
    assert result.exit_code == 1, result.output
    assert "Traceback" not in result.output and result.output.startswith("error:")
    assert len(result.output.strip().splitlines()) <= 2  # one message (wrapped at most once)
    assert re.search(message, " ".join(result.output.split())), result.output
    assert not (tmp_path / "out.csv").exists()


def test_cameras_that_are_no_camera_csv_and_ambiguous_frames(tmp_path: Path,
                                                             cameras: Path) -> None:
    feet = tmp_path / "feet.csv"
    feet.write_text("frame,u,v\n0,1,2\n")
    result = runner.invoke(app, ["project", str(feet), str(feet), "--out",
                                 str(tmp_path / "out.csv")])
    assert result.exit_code == 1 and "not a camera CSV" in result.output
    with CameraCsvWriter(cameras, append=True) as out:
        out.write(source="other.mp4", frame=0, camera=CAM)
    result = runner.invoke(app, ["project", str(cameras), str(feet), "--out",
                                 str(tmp_path / "out.csv")])
    assert result.exit_code == 1
    assert "frame 0 is in the camera CSV for several sources" in " ".join(result.output.split())
    result = runner.invoke(app, ["project", str(cameras), str(feet), "--out", str(feet)])
    assert result.exit_code == 1 and "is one of the inputs" in result.output


@pytest.mark.parametrize("to_image, header, added", [
    (False, "frame,id,u,v,team", ["x_m", "y_m", "std_x_m", "std_y_m", "status"]),
    (True, "frame,id,x_m,y_m", ["u", "v", "status"])])
def test_a_points_file_without_points_gives_the_header(tmp_path: Path, cameras: Path,
                                                       to_image: bool, header: str,
                                                       added: list[str]) -> None:
    points, out = tmp_path / "none.csv", tmp_path / "out.csv"
    points.write_text(header + "\n")
    result = runner.invoke(app, ["project", str(cameras), str(points), "--out", str(out),
                                 *(["--to-image"] if to_image else [])])
    assert result.exit_code == 0, result.output
    columns = list(dict.fromkeys([*header.split(","), *added]))
    assert out.read_text().splitlines() == [",".join(columns)]
