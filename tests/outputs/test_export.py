"""Exports of a camera CSV for OpenCV, COLMAP and SoccerNet: each read back (by the tool's own
reader where it can be had, and by ours) gives the cameras' pixels of the court to 1e-6 px."""

from __future__ import annotations

import json
import math
import tempfile
from pathlib import Path

import cv2
import numpy as np
import pytest
from conftest import broadcast_scene
from hypothesis import given, settings
from hypothesis import strategies as st

from fivepoint_sports.batch.sources import IMAGE_SUFFIXES
from fivepoint_sports.camera import Camera
from fivepoint_sports.courts.loader import load_court
from fivepoint_sports.outputs.camera_csv import CameraCsvWriter
from fivepoint_sports.outputs.export import (
    FORMATS,
    SOCCERNET_FROM_COURT,
    STILL_SUFFIXES,
    colmap_quaternions,
    export_cameras,
    read_export,
    soccernet_angles,
    soccernet_rotation,
)

#: the soccer pitch's keypoints and off-plane points (court metres)
PITCH = np.array(list(load_court("soccer").keypoints.values()), dtype=float)
COLUMNS = ("k1", "k2", "width", "height")

#: (source, frame, camera, size): a pinhole, zoom lenses (pincushion and barrel), an
#: off-centre principal point, a still; and a failed frame between them
CAMERAS = [
    ("match/clip.mp4", 0, Camera.look_at([0, -60, 15], [0, 0, 0], 1500, [640, 360]),
     (1280, 720)),
    ("match/clip.mp4", 1, Camera.look_at([8, -58, 16], [20, 5, 0], 2600, [640, 360],
                                         roll_deg=2.5).with_lens(0.25, -0.04), (1280, 720)),
    ("match/clip.mp4", 3, Camera.look_at([-5, -70, 25], [-30, -8, 0], 3200, [966.0, 537.5],
                                         roll_deg=-4.0).with_lens(-0.12), (1920, 1080)),
    ("stills/goal.jpg", 4, Camera.look_at([-70, -10, 12], [-45, 2, 1], 1800, [640, 360])
     .with_lens(0.08), None),
]


def write_csv(path: Path, cameras: list = CAMERAS, failed: bool = True) -> Path:
    """A camera CSV of ``cameras`` (with a failed row after the first, if ``failed``)."""
    with CameraCsvWriter(path, extra_columns=COLUMNS) as out:
        for k, (source, frame, cam, size) in enumerate(cameras):
            extra = {} if size is None else {"width": size[0], "height": size[1]}
            out.write(source=source, frame=frame, time_s=frame / 25, camera=cam, **extra)
            if failed and k == 0:
                out.write(source=source, frame=2, time_s=0.08, status="no_court")
    return path


def seen(cam: Camera, size: tuple[int, int] = (1280, 720), margin: float = 0.5) -> np.ndarray:
    """The pitch points the camera sees, within ``margin`` of the image beyond its edges."""
    uv = cam.project(PITCH)
    w, h = size
    inside = np.isfinite(uv).all(axis=1) & (np.abs(uv[:, 0] - w / 2) < (0.5 + margin) * w) & (
        np.abs(uv[:, 1] - h / 2) < (0.5 + margin) * h)
    return PITCH[inside]


def assert_same_pixels(a: Camera, b: Camera, X: np.ndarray, atol: float = 1e-6) -> None:
    assert len(X) >= 4
    np.testing.assert_allclose(a.project(X), b.project(X), rtol=0, atol=atol)


@pytest.fixture(scope="module")
def exported(tmp_path_factory: pytest.TempPathFactory) -> dict:
    """Each format exported once from the same CSV: {format: (out dir, result)}."""
    tmp = tmp_path_factory.mktemp("export")
    csv_path = write_csv(tmp / "cameras.csv")
    return {fmt: (tmp / fmt, export_cameras(csv_path, fmt, tmp / fmt / "new")) for fmt in FORMATS}


def out_dir(exported: dict, fmt: str) -> Path:
    return exported[fmt][0] / "new"


@pytest.mark.parametrize("fmt", FORMATS)
def test_every_format_reads_back_to_the_same_pixels(exported: dict, fmt: str) -> None:
    result = exported[fmt][1]
    assert result.exported == 4 and dict(result.skipped) == {"no_court": 1}
    back = read_export(out_dir(exported, fmt), fmt)
    assert len(back) == 4
    by_name = dict(back)
    for source, frame, cam, size in CAMERAS:
        name = f"{Path(source).stem}_{frame:06d}"
        if fmt == "colmap" and source.endswith(".jpg"):
            name = Path(source).name
        assert_same_pixels(by_name[name], cam, seen(cam, size or (1280, 720)))
        assert by_name[name].k1 == pytest.approx(cam.k1, abs=1e-15)


def test_opencv_yaml_is_what_cv2_projects(exported: dict) -> None:
    folder = out_dir(exported, "opencv")
    names = sorted(p.name for p in folder.iterdir())
    assert names == ["clip_000000.yml", "clip_000001.yml", "clip_000003.yml", "goal_000004.yml"]
    for (source, frame, cam, size), name in zip(CAMERAS, names):
        fs = cv2.FileStorage(str(folder / name), cv2.FILE_STORAGE_READ)
        K, dist, rvec, tvec = (fs.getNode(k).mat() for k in (
            "camera_matrix", "distortion_coefficients", "rvec", "tvec"))
        assert fs.getNode("source").string() == source
        assert int(fs.getNode("frame").real()) == frame
        assert (int(fs.getNode("image_width").real()), int(fs.getNode("image_height").real())
                ) == (size or (1280, 720))  # the still's from its principal point
        fs.release()
        assert K.shape == (3, 3) and dist.shape == (4, 1) and rvec.shape == tvec.shape == (3, 1)
        np.testing.assert_array_equal(dist.ravel(), [cam.k1, cam.k2, 0, 0])
        X = seen(cam)
        uv, _ = cv2.projectPoints(X, rvec, tvec, K, dist)
        np.testing.assert_allclose(uv.reshape(-1, 2), cam.project(X), rtol=0, atol=1e-6)


def test_colmap_text_model(exported: dict) -> None:
    folder = out_dir(exported, "colmap")
    cameras = (folder / "cameras.txt").read_text().splitlines()
    images = (folder / "images.txt").read_text().splitlines()
    points = (folder / "points3D.txt").read_text().splitlines()
    assert cameras[:3] == ["# Camera list with one line of data per camera:",
                           "#   CAMERA_ID, MODEL, WIDTH, HEIGHT, PARAMS[]",
                           "# Number of cameras: 4"]
    assert images[:4] == ["# Image list with two lines of data per image:",
                          "#   IMAGE_ID, QW, QX, QY, QZ, TX, TY, TZ, CAMERA_ID, NAME",
                          "#   POINTS2D[] as (X, Y, POINT3D_ID)",
                          "# Number of images: 4, mean observations per image: 0"]
    assert all(line.startswith("#") for line in points) and len(points) == 3
    cam_id, model, w, h, *params = cameras[4].split()
    cam = CAMERAS[1][2]
    assert (cam_id, model, w, h) == ("2", "RADIAL", "1280", "720")
    assert tuple(map(float, params)) == (cam.focal_px, 640.5, 360.5, cam.k1, cam.k2)  # +0.5
    assert images[5] == "" and images[7] == ""  # each image's (empty) line of 2-D points
    first = images[4].split()
    assert first[0] == first[8] == "1" and first[9] == "clip_000000"
    assert images[10].split()[9] == "goal.jpg"  # a still by its file name
    q = np.array(first[1:5], dtype=float)
    assert q[0] >= 0 and np.linalg.norm(q) == pytest.approx(1.0)
    np.testing.assert_allclose(np.array(first[5:8], dtype=float), CAMERAS[0][2].tvec, atol=1e-12)


def test_colmap_model_in_pycolmap(exported: dict) -> None:
    pycolmap = pytest.importorskip("pycolmap")
    rec = pycolmap.Reconstruction(str(out_dir(exported, "colmap")))
    assert len(rec.images) == 4 and len(rec.points3D) == 0
    by_name = {im.name: im for im in rec.images.values()}
    for source, frame, cam, _ in CAMERAS:
        name = Path(source).name if source.endswith(".jpg") else f"clip_{frame:06d}"
        image = by_name[name]
        assert str(rec.cameras[image.camera_id].model).endswith("RADIAL")
        X = seen(cam)
        uv = np.array([image.project_point(x) for x in X]) - 0.5  # COLMAP's pixel centres
        np.testing.assert_allclose(uv, cam.project(X), rtol=0, atol=1e-6)


def sn_project(d: dict, X_sn: np.ndarray) -> np.ndarray:
    """SoccerNet's camera model, as sn-calibration's Camera reads a JSON and projects: R the
    transpose of Rz(pan) Rx(tilt) Rz(roll), radial distortion a ratio of polynomials."""
    p, t, r = (math.radians(d[k]) for k in ("pan_degrees", "tilt_degrees", "roll_degrees"))

    def rz(a: float) -> np.ndarray:
        return np.array([[math.cos(a), -math.sin(a), 0], [math.sin(a), math.cos(a), 0],
                         [0, 0, 1]])

    rx = np.array([[1, 0, 0], [0, math.cos(t), -math.sin(t)], [0, math.sin(t), math.cos(t)]])
    R = (rz(p) @ rx @ rz(r)).T
    xc = (X_sn - np.array(d["position_meters"])) @ R.T
    xy = xc[:, :2] / xc[:, 2:]
    r2 = (xy ** 2).sum(axis=1)
    k = d["radial_distortion"]
    factor = (1 + k[0] * r2 + k[1] * r2 ** 2 + k[2] * r2 ** 3) / (
        1 + k[3] * r2 + k[4] * r2 ** 2 + k[5] * r2 ** 3)
    xy = xy * factor[:, None]
    return np.column_stack([d["x_focal_length"] * xy[:, 0] + d["principal_point"][0],
                            d["y_focal_length"] * xy[:, 1] + d["principal_point"][1]])


def test_soccernet_json_is_soccernets_camera(exported: dict) -> None:
    folder = out_dir(exported, "soccernet")
    for source, frame, cam, _ in CAMERAS:
        d = json.loads((folder / f"{Path(source).stem}_{frame:06d}.json").read_text())
        assert list(d) == ["pan_degrees", "tilt_degrees", "roll_degrees", "position_meters",
                           "x_focal_length", "y_focal_length", "principal_point",
                           "radial_distortion", "tangential_distortion",
                           "thin_prism_distortion"]
        assert d["radial_distortion"] == [cam.k1, cam.k2, 0, 0, 0, 0]
        assert d["tangential_distortion"] == [0, 0] and d["thin_prism_distortion"] == [0] * 4
        # its pitch frame: y and z reversed, so our main camera (y < 0, above) is at y > 0, z < 0
        x, y, z = d["position_meters"]
        assert (x, y, z) == (cam.centre[0], -cam.centre[1], -cam.centre[2]) and z < 0
        X = seen(cam)
        np.testing.assert_allclose(sn_project(d, X @ SOCCERNET_FROM_COURT), cam.project(X),
                                   rtol=0, atol=1e-6)
        pan, tilt, roll = cam.angles_deg  # the closed form for |roll| < 90
        assert d["pan_degrees"] == pytest.approx((90 - pan + 180) % 360 - 180, abs=1e-9)
        assert d["tilt_degrees"] == pytest.approx(tilt, abs=1e-9)
        assert d["roll_degrees"] == pytest.approx(-roll, abs=1e-9)
    main = json.loads((folder / "clip_000000.json").read_text())
    assert main["pan_degrees"] == pytest.approx(0.0, abs=1e-9)  # looking across, at +x's right


@settings(max_examples=25, deadline=None)
@given(scene=broadcast_scene("soccer"), k1=st.floats(-0.3, 0.3), k2=st.floats(-0.05, 0.05),
       fmt=st.sampled_from(FORMATS))
def test_random_cameras_round_trip(scene: tuple, k1: float, k2: float, fmt: str) -> None:
    cam = scene[0].with_lens(k1, k2)
    X = np.vstack([scene[1], seen(cam)])
    X = X[np.isfinite(cam.project(X)).all(axis=1)]
    with tempfile.TemporaryDirectory() as tmp:
        csv_path = write_csv(Path(tmp) / "c.csv", [("a.mp4", 7, cam, (1280, 720))])
        export_cameras(csv_path, fmt, Path(tmp) / "out")
        [(name, back)] = read_export(Path(tmp) / "out", fmt)
    assert name == "a_000007"
    assert_same_pixels(back, cam, X)


@settings(max_examples=50, deadline=None)
@given(pan=st.floats(-179.9, 179.9), tilt=st.floats(0.5, 179.5), roll=st.floats(-89.5, 89.5))
def test_soccernet_angles_invert_its_rotation(pan: float, tilt: float, roll: float) -> None:
    angles = np.array([[pan, tilt, roll]])
    np.testing.assert_allclose(soccernet_angles(soccernet_rotation(angles)), angles, atol=1e-8)


def test_soccernet_angles_straight_along_z() -> None:
    for tilt in (0.0, 180.0):
        R = soccernet_rotation(np.array([[30.0, tilt, 0.0]]))
        np.testing.assert_allclose(soccernet_rotation(soccernet_angles(R)), R, atol=1e-12)
        np.testing.assert_allclose(soccernet_angles(R), [[30.0, tilt, 0.0]], atol=1e-9)


def test_colmap_quaternions_are_hamiltons_w_first() -> None:
    rz90 = np.array([[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]])
    rx90 = np.array([[1.0, 0.0, 0.0], [0.0, 0.0, -1.0], [0.0, 1.0, 0.0]])
    h = math.sqrt(0.5)
    np.testing.assert_allclose(colmap_quaternions(np.stack([np.eye(3), rz90, rz90.T, rx90])),
                               [[1, 0, 0, 0], [h, 0, 0, h], [h, 0, 0, -h], [h, h, 0, 0]],
                               atol=1e-15)


def test_image_size_from_the_principal_point_without_size_columns(tmp_path: Path) -> None:
    cam = Camera.look_at([0, -60, 15], [0, 0, 0], 1500, [480.2, 269.6])
    path = tmp_path / "old.csv"
    with CameraCsvWriter(path) as out:  # a CSV of a version without width, height, k1, k2
        out.write(source="old.mp4", frame=5, camera=cam)
    export_cameras(path, "colmap", tmp_path / "m")
    line = (tmp_path / "m" / "cameras.txt").read_text().splitlines()[3].split()
    assert line[2:4] == ["960", "539"]


def test_names_that_would_clash_and_names_with_spaces(tmp_path: Path) -> None:
    cam = CAMERAS[0][2]
    clash = write_csv(tmp_path / "clash.csv", [("a/x.jpg", 0, cam, None),
                                               ("b/x.jpg", 0, cam, None)], failed=False)
    with pytest.raises(ValueError, match="a/x.jpg frame 0 and b/x.jpg frame 0"):
        export_cameras(clash, "opencv", tmp_path / "o")
    spaced = write_csv(tmp_path / "spaced.csv", [("my match.mp4", 3, cam, None),
                                                 ("my goal.png", 0, cam, None)], failed=False)
    export_cameras(spaced, "colmap", tmp_path / "c")
    assert [n for n, _ in read_export(tmp_path / "c", "colmap")] == ["my_match_000003",
                                                                     "my_goal.png"]
    export_cameras(spaced, "opencv", tmp_path / "s")
    assert (tmp_path / "s" / "my match_000003.yml").exists()


def test_rows_without_a_camera(tmp_path: Path) -> None:
    path = write_csv(tmp_path / "c.csv", CAMERAS[:2])
    text = path.read_text()
    cut = text[:text.rindex(",")]  # a killed run's last row, cut short
    (tmp_path / "cut.csv").write_text(cut)
    result = export_cameras(tmp_path / "cut.csv", "soccernet", tmp_path / "o")
    assert result.exported == 1 and dict(result.skipped) == {"no_court": 1, "cut_short": 1}
    lines = text.splitlines()
    bad = lines[1].split(",")
    bad[4] = "wide"  # focal_px
    (tmp_path / "bad.csv").write_text("\n".join([lines[0], ",".join(bad)]) + "\n")
    with pytest.raises(ValueError, match="line 2: an ok row without a camera"):
        export_cameras(tmp_path / "bad.csv", "opencv", tmp_path / "o")


def test_not_a_camera_csv_and_unknown_format(tmp_path: Path) -> None:
    (tmp_path / "x.csv").write_text("a,b\n1,2\n")
    with pytest.raises(ValueError, match="not a camera CSV"):
        export_cameras(tmp_path / "x.csv", "opencv", tmp_path / "o")
    with pytest.raises(ValueError, match="unknown format 'nerf'"):
        export_cameras(write_csv(tmp_path / "c.csv"), "nerf", tmp_path / "o")
    assert not (tmp_path / "o").exists()


def test_still_suffixes_are_the_batch_readers() -> None:
    assert STILL_SUFFIXES == IMAGE_SUFFIXES
