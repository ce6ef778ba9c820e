"""Points through a camera CSV's cameras: pixels to court metres (with error bars) and back."""

from __future__ import annotations

import csv
import math
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from fivepoint_sports.camera import Camera
from fivepoint_sports.outputs.camera_csv import RUN_COLUMNS, CameraCsvWriter, camera_fields
from fivepoint_sports.outputs.points import (
    GROUND_STD_NAMES,
    camera_std,
    court_to_image,
    ground_points_with_std,
    image_to_court,
    read_points_csv,
    write_points_csv,
)

PP = (640.0, 360.0)
#: a soccer main camera, and the same through a zoom lens' pincushion
PINHOLE = Camera.look_at([5.0, -60.0, 18.0], [0.0, 0.0, 0.0], 1400.0, PP, roll_deg=0.7)
LENS = PINHOLE.with_lens(0.12)
STD = {"focal_px": 14.0, "cam_x": 0.3, "cam_y": 0.3, "cam_z": 0.2, "pan_deg": 0.08,
       "tilt_deg": 0.08, "roll_deg": 0.05, "k1": 0.01}
#: court points on the pitch, all in view
GROUND = np.array([[x, y, 0.0] for x in (-30.0, -10.0, 0.0, 15.0, 35.0)
                   for y in (-25.0, -5.0, 10.0, 30.0)])


def write_cameras(path: Path, cameras: list[tuple[str, int, Camera | None]],
                  std: dict[str, float] | None = None) -> Path:
    """A camera CSV as `fivepoint calibrate` writes it: (source, frame, camera or None for a
    frame without one)."""
    with CameraCsvWriter(path, extra_columns=RUN_COLUMNS) as out:
        for source, frame, cam in cameras:
            if cam is None:
                out.write(source=source, frame=frame, status="no_court")
            else:
                out.write(source=source, frame=frame, camera=cam, method="five_point",
                          **{f"std_{k}": v for k, v in (std or {}).items()})
    return path


def camera_row(cam: Camera, frame: int = 0, source: str = "clip.mp4") -> dict[str, str]:
    """A camera CSV row in memory, its fields as the writer formats them."""
    fields = {k: repr(float(v)) for k, v in camera_fields(cam).items()}
    return {"source": source, "frame": str(frame), "status": "ok", **fields}


@pytest.mark.parametrize("cam", [PINHOLE, LENS], ids=["pinhole", "lens"])
def test_court_points_come_back_from_their_pixels(tmp_path: Path, cam: Camera) -> None:
    cams = write_cameras(tmp_path / "cams.csv", [("clip.mp4", 7, cam)], STD)
    uv = cam.project(GROUND)
    assert np.isfinite(uv).all()
    rows = image_to_court(cams, [{"frame": 7, "id": i, "u": u, "v": v}
                                 for i, (u, v) in enumerate(uv)])
    assert [r["status"] for r in rows] == ["ok"] * len(GROUND)
    XY = np.array([[r["x_m"], r["y_m"]] for r in rows])
    np.testing.assert_allclose(XY, GROUND[:, :2], rtol=0, atol=1e-9)
    back = court_to_image(cams, [{"frame": 7, "x_m": x, "y_m": y} for x, y in XY])
    np.testing.assert_allclose([[r["u"], r["v"]] for r in back], uv, rtol=0, atol=1e-7)
    # off the ground: z_m given, and the ground point under the pixel is where its ray lands
    top = court_to_image(cams, [{"frame": 7, "x_m": 0.0, "y_m": 0.0, "z_m": 2.44}])[0]
    assert top["status"] == "ok"
    np.testing.assert_allclose([top["u"], top["v"]], cam.project([[0.0, 0.0, 2.44]])[0])


@settings(max_examples=40, deadline=None)
@given(x=st.floats(-30, 30), y=st.floats(-90, -25), z=st.floats(6, 40),
       tx=st.floats(-40, 40), ty=st.floats(-25, 25), f=st.floats(700, 4000),
       roll=st.floats(-5, 5), k1=st.floats(-0.05, 0.2))
def test_any_camera_looking_at_the_ground_maps_its_pixels_back(
        x: float, y: float, z: float, tx: float, ty: float, f: float, roll: float,
        k1: float) -> None:
    cam = Camera.look_at([x, y, z], [tx, ty, 0.0], f, PP, roll_deg=roll).with_lens(k1)
    grid = np.array([[u, v] for u in np.linspace(0, 1280, 6) for v in np.linspace(0, 720, 5)])
    XY = cam.backproject_to_ground(grid)
    near = np.isfinite(XY[:, 0]) & (np.hypot(*(XY - cam.centre[:2]).T) < 300.0)
    assert near.sum() >= 5  # the grid's lower rows at least
    court = np.column_stack([XY[near], np.zeros(near.sum())])
    uv = cam.project(court)
    rows = image_to_court([camera_row(cam)], [{"frame": 0, "u": u, "v": v} for u, v in uv])
    assert all(r["status"] == "ok" for r in rows)
    np.testing.assert_allclose([[r["x_m"], r["y_m"]] for r in rows], court[:, :2].reshape(-1, 2),
                               rtol=0, atol=1e-9)
    back = court_to_image([camera_row(cam)], [{"frame": 0, "x_m": p[0], "y_m": p[1]}
                                              for p in court])
    np.testing.assert_allclose([[r["u"], r["v"]] for r in back], uv.reshape(-1, 2), atol=1e-6)


def test_the_propagated_std_matches_sampled_cameras() -> None:
    uv = LENS.project(GROUND[::3])
    XY, std = ground_points_with_std(LENS, STD, uv)
    rng = np.random.default_rng(5)
    pan, tilt, roll = LENS.angles_deg
    samples = []
    for _ in range(3000):
        d = {k: rng.normal(0.0, s) for k, s in STD.items()}
        moved = Camera.from_angles(
            pan + d["pan_deg"], tilt + d["tilt_deg"], roll + d["roll_deg"],
            LENS.centre + [d["cam_x"], d["cam_y"], d["cam_z"]], LENS.focal_px + d["focal_px"],
            PP).with_lens(LENS.k1 + d["k1"])
        samples.append(moved.backproject_to_ground(uv))
    sampled = np.std(np.array(samples), axis=0)
    np.testing.assert_allclose(std, sampled, rtol=0.15)
    np.testing.assert_allclose(np.mean(samples, axis=0), XY, atol=0.2 * std.max())


def test_the_std_grows_with_the_distance_from_the_camera() -> None:
    foot = PINHOLE.centre[:2]
    away = (np.array([0.0, 0.0]) - foot) / np.linalg.norm(foot)
    points = [foot + d * away for d in (30.0, 45.0, 60.0, 80.0, 110.0, 150.0)]
    uv = PINHOLE.project([[p[0], p[1], 0.0] for p in points])
    _, std = ground_points_with_std(PINHOLE, STD, uv)
    size = np.hypot(std[:, 0], std[:, 1])
    assert (np.diff(size) > 0).all(), size
    # each parameter on its own adds to the bars; none: no bars
    alone = [ground_points_with_std(PINHOLE, {k: STD[k]}, uv)[1] for k in GROUND_STD_NAMES]
    np.testing.assert_allclose(sum(s ** 2 for s in alone), std ** 2, rtol=1e-9)
    np.testing.assert_array_equal(ground_points_with_std(PINHOLE, {}, uv)[1], 0.0)


def test_std_columns_read_and_checked() -> None:
    row = {**camera_row(PINHOLE), "std_focal_px": "3.5", "std_cam_x": "", "std_k1": "0.01",
           "std_pan_deg": "nan"}
    assert camera_std(row) == {"focal_px": 3.5, "k1": 0.01}
    with pytest.raises(ValueError, match="no such camera parameter: focal"):
        ground_points_with_std(PINHOLE, {"focal": 1.0}, [[640.0, 500.0]])
    with pytest.raises(ValueError, match="std of pan_deg must be a finite number >= 0"):
        ground_points_with_std(PINHOLE, {"pan_deg": -1.0}, [[640.0, 500.0]])
    # a camera CSV without error bars: the points, no bars
    rows = image_to_court([camera_row(PINHOLE)], [{"frame": 0, "u": 640.0, "v": 500.0}])
    assert rows[0]["status"] == "ok" and math.isnan(rows[0]["std_x_m"])


def test_frames_without_a_camera_and_rays_above_the_horizon(tmp_path: Path) -> None:
    cams = write_cameras(tmp_path / "cams.csv", [("clip.mp4", 0, PINHOLE),
                                                 ("clip.mp4", 1, None)], STD)
    points = tmp_path / "feet.csv"
    points.write_text("frame,id,u,v,team,conf\n0,3,640.5,500,home,0.9\n1,3,641,501,home,0.8\n"
                      "2,4,10,20,away,0.7\n0,5,640,-400,away,0.6\n")
    rows = image_to_court(cams, points)
    assert [r["status"] for r in rows] == ["ok", "no_camera", "no_camera", "behind"]
    assert rows[0]["std_x_m"] > 0 and all(math.isnan(r["x_m"]) for r in rows[1:])
    out = tmp_path / "out.csv"
    write_points_csv(out, rows)
    with open(out, newline="") as fh:
        lines = list(csv.reader(fh))
    assert lines[0] == ["frame", "id", "u", "v", "team", "conf",
                        "x_m", "y_m", "std_x_m", "std_y_m", "status"]
    assert lines[1][:6] == ["0", "3", "640.5", "500", "home", "0.9"]  # kept as they were
    assert lines[2][6:] == ["", "", "", "", "no_camera"]
    # behind the camera
    behind = court_to_image(cams, [{"frame": 0, "x_m": 0.0, "y_m": -100.0}])[0]
    assert behind["status"] == "behind" and math.isnan(behind["u"])


def test_sources_tell_frames_apart(tmp_path: Path) -> None:
    other = Camera.look_at([0.0, -40.0, 12.0], [10.0, 5.0, 0.0], 2000.0, PP)
    cams = write_cameras(tmp_path / "cams.csv", [("a.mp4", 0, PINHOLE), ("b.mp4", 0, other)])
    X = np.array([[3.0, 4.0, 0.0]])
    points = [{"source": "b.mp4", "frame": "0", "u": u, "v": v} for u, v in other.project(X)]
    points += [{"source": "a.mp4", "frame": "0", "u": u, "v": v} for u, v in PINHOLE.project(X)]
    points += [{"source": "c.mp4", "frame": "0", "u": 1.0, "v": 2.0}]
    rows = image_to_court(cams, points)
    np.testing.assert_allclose([[r["x_m"], r["y_m"]] for r in rows[:2]], [[3.0, 4.0]] * 2,
                               atol=1e-9)
    assert rows[2]["status"] == "no_camera"
    with pytest.raises(ValueError, match=r"points\[0\]: frame 0 is in the camera CSV for "
                                         r"several sources \(a.mp4, b.mp4\)"):
        image_to_court(cams, [{"frame": 0, "u": 1.0, "v": 2.0}])


@pytest.mark.parametrize(("content", "message"), [
    ("frame,id,x,y\n0,1,2,3\n", r"feet.csv: no column u, v \(the header has frame, id, x, y\)"),
    ("frame,id,u,v\n0,1,2,3\n0,1,abc,3\n", r"feet.csv: line 3: u 'abc' is not a number"),
    ("frame,id,u,v\n0,1,2,nan\n", r"line 2: v 'nan' is not a finite number"),
    ("frame,id,u,v\nx,1,2,3\n", r"line 2: frame 'x' is not a frame index"),
    ("frame,id,u,v\n0,1,2,3,4\n", r"feet.csv: line 2: more fields than the header has"),
    ("", r"feet.csv: empty file"),
])
def test_bad_points_are_told_where(tmp_path: Path, content: str, message: str) -> None:
    cams = write_cameras(tmp_path / "cams.csv", [("clip.mp4", 0, PINHOLE)])
    points = tmp_path / "feet.csv"
    points.write_text(content)
    with pytest.raises(ValueError, match=message):
        image_to_court(cams, points)


def test_bad_points_in_python_are_told_where() -> None:
    with pytest.raises(ValueError, match=r"points\[1\]: no y_m; need frame, x_m, y_m"):
        court_to_image([camera_row(PINHOLE)], [{"frame": 0, "x_m": 1, "y_m": 2},
                                               {"frame": 0, "x_m": 1}])
    with pytest.raises(ValueError, match=r"points\[0\]: z_m 'high' is not a number"):
        court_to_image([camera_row(PINHOLE)], [{"frame": 0, "x_m": 1, "y_m": 2, "z_m": "high"}])
    broken = {**camera_row(PINHOLE), "focal_px": "wide"}
    with pytest.raises(ValueError, match="camera CSV, 'clip.mp4' frame 0: could not convert"):
        image_to_court([broken], [{"frame": 0, "u": 1.0, "v": 2.0}])


def test_the_points_csv_reader_names_each_line(tmp_path: Path) -> None:
    path = tmp_path / "feet.csv"
    path.write_bytes(b"\xef\xbb\xbfframe,u,v\n0,1,2\n3,4,5\n")  # as a spreadsheet saves it
    rows, where = read_points_csv(path)
    assert rows == [{"frame": "0", "u": "1", "v": "2"}, {"frame": "3", "u": "4", "v": "5"}]
    assert where == [f"{path}: line 2", f"{path}: line 3"]
