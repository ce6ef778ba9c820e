"""Rerun recordings: Chen's ground construction, the footprint, and a recording of three frames
read back with ``rerun.chunk.RrdReader`` (entity paths, values, clears, timelines)."""

from __future__ import annotations

import math
import shutil
import socket
import subprocess
from collections import defaultdict
from pathlib import Path

import numpy as np
import pytest
from synthetic import draw_frame

from fivepoint_sports import Camera, load_court
from fivepoint_sports.frames.result import FrameResult
from fivepoint_sports.outputs.construction import (
    chen_geometry,
    ground_footprint,
    l2_image_direction,
    segment_through,
)
from fivepoint_sports.outputs.drawn_court import clipped_to_image, object_polylines
from fivepoint_sports.outputs.recording import Recording

W, H = 320, 180
REFERENCE = "right_near_goal_post_top"


def _cross2(a: np.ndarray, b: np.ndarray) -> float:
    return float(a[0] * b[1] - a[1] * b[0])


def _collinear(p: np.ndarray, q: np.ndarray, r: np.ndarray) -> float:
    """sin of the angle at p between p->q and p->r (0 for collinear points)."""
    u, v = q - p, r - p
    return abs(_cross2(u, v)) / (np.linalg.norm(u) * np.linalg.norm(v))


def _parallel(a: np.ndarray, b: np.ndarray) -> float:
    """|sin| of the angle between two 3-D vectors."""
    return float(np.linalg.norm(np.cross(a, b)) / (np.linalg.norm(a) * np.linalg.norm(b)))


CAMERAS = {
    "soccer_side": Camera.look_at([3.1, -61.7, 18.9], [20.3, 1.7, 0.0], 1400.0, [641.0, 359.5],
                                  roll_deg=-0.8),
    "soccer_small": Camera.look_at([-7.3, -58.2, 21.4], [24.0, 0.5, 0.0], 360.0, [W / 2, H / 2],
                                   roll_deg=1.3),
    "tennis_end": Camera.look_at([-29.0, 1.1, 10.5], [-2.0, 0.3, 0.0], 1500.0, [640.0, 360.0],
                                 roll_deg=0.8),
    "steep_rolled": Camera.look_at([2.0, -15.0, 30.0], [4.0, -3.0, 0.0], 900.0, [640.0, 360.0],
                                   roll_deg=25.0),
}


# ---------------------------------------------------------------------------------------------
# Chen's construction


@pytest.mark.parametrize("name", sorted(CAMERAS))
def test_chen_geometry_l2_and_l3(name):
    cam = CAMERAS[name]
    court = load_court("soccer")
    E = np.array(court.keypoints[REFERENCE])
    e = cam.project([E])[0]
    geo = chen_geometry(cam, (E, e))
    assert set(geo) == {"G_prime", "P0", "P1", "Pe", "E_prime"}
    C = cam.centre
    G, P0, P1, Pe, Ep = (geo[k] for k in ("G_prime", "P0", "P1", "Pe", "E_prime"))
    np.testing.assert_array_equal(G, C[:2])
    np.testing.assert_array_equal(Ep, E[:2])
    # P0 is on the optical axis, in front of the camera
    ray0 = np.r_[P0, 0.0] - C
    assert _parallel(ray0, cam.optical_axis) < 1e-12
    assert ray0 @ cam.optical_axis > 0
    # P1 is seen one normalised unit from the principal point along l2, (-sin roll, cos roll)
    roll = math.radians(cam.roll_deg)
    np.testing.assert_allclose(l2_image_direction(cam), [-math.sin(roll), math.cos(roll)],
                               atol=1e-12)
    np.testing.assert_allclose(
        cam.project([np.r_[P1, 0.0]])[0],
        cam.principal_point + cam.focal_px * np.array([-math.sin(roll), math.cos(roll)]),
        atol=1e-7)
    # L2: G', P1, P0 collinear; L3: Pe, E', G' collinear, with Pe on the ray through E
    assert _collinear(G, P1, P0) < 1e-10
    assert _collinear(G, Ep, Pe) < 1e-10
    assert _parallel(np.r_[Pe, 0.0] - C, E - C) < 1e-10
    np.testing.assert_allclose(cam.project([np.r_[Pe, 0.0]])[0], e, atol=1e-7)


def test_chen_geometry_without_reference_and_unreachable_points():
    cam = CAMERAS["soccer_side"]
    assert set(chen_geometry(cam)) == {"G_prime", "P0", "P1"}
    # a level camera: the optical axis never meets the ground, P1 (45 degrees down) still does
    level = Camera.from_angles(90.0, 90.0, 0.0, [0.0, -50.0, 10.0], 1000.0, [640.0, 360.0])
    geo = chen_geometry(level)
    assert np.isnan(geo["P0"]).all()
    np.testing.assert_allclose(geo["P1"], [0.0, -40.0], atol=1e-9)
    # a reference above the camera: its ray does not reach the ground
    high = np.array([0.0, 0.0, 20.0])
    geo = chen_geometry(level, (high, level.project([high])[0]))
    assert np.isnan(geo["Pe"]).all()


def test_line_through_spans_the_points_and_beyond():
    pts = [np.array([0.0, 0.0]), np.array([2.0, 1.0]), np.array([10.0, 5.0])]
    seg = segment_through(pts, margin=0.1)
    length = math.hypot(10.0, 5.0)
    np.testing.assert_allclose(seg[0], -0.1 * np.array([10.0, 5.0]), atol=1e-12)
    np.testing.assert_allclose(seg[1], 1.1 * np.array([10.0, 5.0]), atol=1e-12)
    assert math.isclose(np.linalg.norm(seg[1] - seg[0]), 1.2 * length)
    assert segment_through([pts[0], np.full(2, np.nan)]) is None


def test_footprint_is_the_image_outline_on_the_ground():
    # looking steeply down: the whole image sees the ground, the footprint's vertices are the
    # image corners back-projected
    cam = CAMERAS["steep_rolled"]
    fp = ground_footprint(cam, (1280, 720), 1000.0)
    assert fp.shape == (5, 2)
    np.testing.assert_array_equal(fp[0], fp[-1])
    corners = np.array([[0, 0], [1280, 0], [1280, 720], [0, 720]], float)
    np.testing.assert_allclose(cam.project(np.column_stack([fp[:4], np.zeros(4)])), corners,
                               atol=1e-6)
    # a level camera: the horizon crosses the image; the footprint is cut at the depth limit
    level = Camera.from_angles(90.0, 88.0, 0.0, [0.0, -50.0, 10.0], 1000.0, [640.0, 360.0])
    fp = ground_footprint(level, (1280, 720), 200.0)
    depth = level.to_camera(np.column_stack([fp[:-1], np.zeros(len(fp) - 1)]))[:, 2]
    assert depth.max() == pytest.approx(200.0, rel=1e-9)
    assert (depth > 0).all()
    uv = level.project(np.column_stack([fp[:-1], np.zeros(len(fp) - 1)]))
    assert (uv >= -1e-6).all() and (uv[:, 0] <= 1280 + 1e-6).all() \
        and (uv[:, 1] <= 720 + 1e-6).all()
    # looking up: no footprint
    up = Camera.from_angles(90.0, 150.0, 0.0, [0.0, -50.0, 10.0], 1000.0, [640.0, 360.0])
    assert ground_footprint(up, (1280, 720), 200.0) is None


# ---------------------------------------------------------------------------------------------
# A recording, read back


def read_rrd(path: Path) -> tuple[dict[str, list[dict]], set[str], set[str]]:
    """{entity: rows}, the static entities and the timeline names of a .rrd file's recording.

    Each row is {column: value} for one logged row: timeline columns (``frame`` int, ``time``
    timedelta) and component columns such as ``Points2D:positions`` (a list of instances)."""
    from rerun.chunk import RrdReader

    rows: dict[str, list[dict]] = defaultdict(list)
    static: set[str] = set()
    timelines: set[str] = set()
    for chunk in RrdReader(path).stream().to_chunks():
        entity = chunk.entity_path.lstrip("/")
        if chunk.is_static:
            static.add(entity)
        timelines.update(chunk.timeline_names)
        batch = chunk.to_record_batch()
        names = [n for n in batch.schema.names if n != "rerun.controls.RowId"]
        columns = {n: batch.column(n).to_pylist() for n in names}
        for i in range(batch.num_rows):
            rows[entity].append({n: columns[n][i] for n in names})
    return rows, static, timelines


def at_frame(rows: list[dict], frame: int, component: str):
    """The value of ``component`` logged at ``frame`` (exactly one such row)."""
    found = [r[component] for r in rows if r.get("frame") == frame and component in r]
    assert len(found) == 1, f"{component} at frame {frame}: {len(found)} rows"
    return found[0]


def frames_with(rows: list[dict], component: str) -> list[int]:
    return sorted(r["frame"] for r in rows if component in r)


@pytest.fixture(scope="module")
def scene():
    court = load_court("soccer")
    cam = CAMERAS["soccer_small"]
    E = np.array(court.keypoints[REFERENCE])
    e = tuple(float(v) for v in cam.project([E])[0])
    uv = cam.project(court.keypoint_array(court.ground_keypoints))
    inside = [(n, p) for n, p in zip(court.ground_keypoints, uv)
              if np.isfinite(p).all() and 0 <= p[0] < W and 0 <= p[1] < H]
    keypoints = {n: (float(p[0]), float(p[1])) for n, p in inside[:6]}
    assert len(keypoints) >= 4 and 0 <= e[0] < W and 0 <= e[1] < H
    image = draw_frame(court, cam, size=(W, H))
    return court, cam, keypoints, {REFERENCE: e}, image


@pytest.fixture(scope="module")
def recorded(scene, tmp_path_factory):
    court, cam, keypoints, refs, image = scene
    path = tmp_path_factory.mktemp("rrd") / "run.rrd"
    results = [
        FrameResult("ok", cam, "five_point", keypoints, refs, reproj_rms_px=0.42,
                    std={"focal_px": 12.5, "pan_deg": 0.05, "cam_z": 0.3}, confidence=0.93),
        FrameResult("no_fit"),
        FrameResult("ok", cam, "homography", keypoints, {}, reproj_rms_px=None),
    ]
    with Recording(path, court, application_id="fivepoint") as rec:
        for i, result in enumerate(results):
            rec.log_frame(index=i, time_s=0.04 * i, image=image, result=result)
    return path, read_rrd(path)


def test_recording_entities_and_static_content(recorded):
    _, (rows, static, timelines) = recorded
    expected = {
        "birdseye/court", "birdseye/G_prime", "birdseye/P0", "birdseye/P1", "birdseye/Pe",
        "birdseye/E_prime", "birdseye/L2", "birdseye/L3", "birdseye/footprint",
        "image", "image/keypoints", "image/court",
        "world/court", "world/objects", "world/reference_points", "world/camera",
        "world/camera/image",
        "plots/focal_px", "plots/pan_deg", "plots/tilt_deg", "plots/roll_deg",
        "plots/cam_x", "plots/cam_y", "plots/cam_z", "plots/reproj_rms_px", "plots/confidence",
    }
    assert expected <= set(rows)
    assert {"birdseye/court", "world/court", "world/objects", "world/reference_points"} <= static
    assert not static & {"birdseye/G_prime", "image", "world/camera"}
    # the plots' styles are static, their values per frame
    assert "plots/focal_px" in static and frames_with(rows["plots/focal_px"], "Scalars:scalars")
    # the bird's-eye view is drawn mirrored in y (far side up); its values stay court metres
    (flip,) = [r for r in rows["birdseye"] if "Transform3D:scale" in r]
    assert flip["Transform3D:scale"] == [[1.0, -1.0, 1.0]]
    # the image is stored once: not in the frustum too
    assert not frames_with(rows["world/camera/image"], "EncodedImage:blob")
    assert {"frame", "time"} <= timelines
    court = load_court("soccer")
    strips = rows["birdseye/court"][0]["LineStrips2D:strips"]
    assert len(strips) == len(court.lines)
    refs = rows["world/reference_points"][0]
    assert set(refs["Points3D:labels"]) == set(court.off_plane_points)


def test_recording_values(recorded, scene):
    _, (rows, _, _) = recorded
    court, cam, keypoints, refs, _ = scene
    # G' is the camera's (cam_x, cam_y) (positions are stored as float32)
    g = at_frame(rows["birdseye/G_prime"], 0, "Points2D:positions")
    np.testing.assert_allclose(g, [cam.centre[:2]], rtol=1e-6, atol=1e-6)
    geo = chen_geometry(cam, (court.keypoints[REFERENCE], refs[REFERENCE]))
    for entity, key in (("P0", "P0"), ("P1", "P1"), ("Pe", "Pe"), ("E_prime", "E_prime")):
        p = at_frame(rows[f"birdseye/{entity}"], 0, "Points2D:positions")
        np.testing.assert_allclose(p, [geo[key]], rtol=1e-6, atol=1e-5)
    # L2 runs through G', P1 and P0; L3 through Pe, E' and G'
    for entity, keys in (("L2", ("G_prime", "P1", "P0")), ("L3", ("Pe", "E_prime", "G_prime"))):
        (seg,) = at_frame(rows[f"birdseye/{entity}"], 0, "LineStrips2D:strips")
        a, b = np.array(seg, float)
        for k in keys:
            assert abs(_cross2(b - a, geo[k] - a)) / np.linalg.norm(b - a) < 1e-3  # metres
    # the footprint is a closed strip whose vertices project into the image
    (fp,) = at_frame(rows["birdseye/footprint"], 0, "LineStrips2D:strips")
    fp = np.array(fp, float)
    np.testing.assert_array_equal(fp[0], fp[-1])
    uv = cam.project(np.column_stack([fp, np.zeros(len(fp))]))
    assert (uv > -1e-2).all() and (uv[:, 0] < W + 1e-2).all() and (uv[:, 1] < H + 1e-2).all()
    # scalars are float64: exact
    assert at_frame(rows["plots/focal_px"], 0, "Scalars:scalars") == [cam.focal_px]
    pan, tilt, roll = cam.angles_deg
    assert at_frame(rows["plots/pan_deg"], 0, "Scalars:scalars")[0] == pytest.approx(pan)
    assert at_frame(rows["plots/tilt_deg"], 2, "Scalars:scalars")[0] == pytest.approx(tilt)
    assert at_frame(rows["plots/roll_deg"], 0, "Scalars:scalars")[0] == pytest.approx(roll)
    assert at_frame(rows["plots/reproj_rms_px"], 0, "Scalars:scalars") == [0.42]
    assert at_frame(rows["plots/confidence"], 0, "Scalars:scalars") == [0.93]
    # the position, and the error bands a result has: the value -+ its std
    assert at_frame(rows["plots/cam_z"], 0, "Scalars:scalars") == [cam.centre[2]]
    for side, sign in (("low", -1), ("high", 1)):
        assert at_frame(rows[f"plots/focal_px/{side}"], 0, "Scalars:scalars") == [
            cam.focal_px + sign * 12.5]
        assert at_frame(rows[f"plots/cam_z/{side}"], 0, "Scalars:scalars")[0] == \
            pytest.approx(cam.centre[2] + sign * 0.3)
    assert not frames_with(rows["plots/tilt_deg/low"], "Scalars:scalars")
    # the camera: Transform3D parent-from-child (camera -> world): translation C, matrix R^T
    # (rerun stores 3 x 3 matrices column-major)
    t = at_frame(rows["world/camera"], 0, "Transform3D:translation")
    np.testing.assert_allclose(t, [cam.centre], rtol=1e-6)
    (m,) = at_frame(rows["world/camera"], 0, "Transform3D:mat3x3")
    np.testing.assert_allclose(np.reshape(m, (3, 3), order="F"), cam.R.T, atol=1e-6)
    (k,) = at_frame(rows["world/camera/image"], 0, "Pinhole:image_from_camera")
    np.testing.assert_allclose(np.reshape(k, (3, 3), order="F"), cam.K, rtol=1e-6)
    assert at_frame(rows["world/camera/image"], 0, "Pinhole:resolution") == [[W, H]]
    # the images are JPEG; the keypoints carry their names, the reference point its own colour
    assert at_frame(rows["image"], 1, "EncodedImage:media_type") == ["image/jpeg"]
    labels = at_frame(rows["image/keypoints"], 0, "Points2D:labels")
    assert labels == [*keypoints, REFERENCE]
    pos = at_frame(rows["image/keypoints"], 0, "Points2D:positions")
    np.testing.assert_allclose(pos, [*keypoints.values(), refs[REFERENCE]], atol=1e-3)
    colours = at_frame(rows["image/keypoints"], 0, "Points2D:colors")
    assert len(set(colours)) == 2 and colours[-1] != colours[0]
    # the court drawn back: its strips lie (mostly) in the image
    strips = at_frame(rows["image/court"], 0, "LineStrips2D:strips")
    pts = np.vstack([np.array(s, float) for s in strips])
    inside = (pts[:, 0] >= 0) & (pts[:, 0] <= W) & (pts[:, 1] >= 0) & (pts[:, 1] <= H)
    assert inside.sum() > 50


def test_recording_timelines_and_clears(recorded, scene):
    _, (rows, _, _) = recorded
    frames = {r["frame"] for entity in rows.values() for r in entity if "frame" in r}
    assert frames == {0, 1, 2}
    times = sorted({r["time"].total_seconds() for r in rows["image"]})
    assert times == pytest.approx([0.0, 0.04, 0.08])
    assert frames_with(rows["image"], "EncodedImage:blob") == [0, 1, 2]  # failed frames too
    # the failed frame clears every per-frame entity ...
    for entity in ("birdseye/G_prime", "birdseye/P0", "birdseye/P1", "birdseye/Pe",
                   "birdseye/E_prime", "birdseye/L2", "birdseye/L3", "birdseye/footprint",
                   "image/keypoints", "image/court", "plots/focal_px", "plots/reproj_rms_px"):
        assert frames_with(rows[entity], "Clear:is_recursive") == [1], entity
    assert at_frame(rows["world/camera"], 1, "Clear:is_recursive") == [False]
    assert at_frame(rows["world/camera/image"], 1, "Clear:is_recursive") == [False]
    # ... and the homography-only frame has Pe, E' and L3 from the court's off-plane point
    # through the camera, labelled predicted in their own colour (no rms)
    court, cam, _, refs, _ = scene
    measured = at_frame(rows["birdseye/Pe"], 0, "Points2D:colors")
    for entity, label in (("birdseye/Pe", "Pe"), ("birdseye/E_prime", "E'"),
                          ("birdseye/L3", "L3")):
        kind = "Points2D" if entity != "birdseye/L3" else "LineStrips2D"
        assert at_frame(rows[entity], 2, f"{kind}:labels") == [f"{label} (predicted)"]
    assert at_frame(rows["birdseye/Pe"], 2, "Points2D:colors") != measured
    (E_prime,) = at_frame(rows["birdseye/E_prime"], 2, "Points2D:positions")
    in_view = {n: cam.project([p])[0] for n, p in court.off_plane_points.items()}
    nearest = min(in_view, key=lambda n: np.linalg.norm(in_view[n] - [W / 2, H / 2]))
    np.testing.assert_allclose(E_prime, court.off_plane_points[nearest][:2], atol=1e-4)
    assert frames_with(rows["birdseye/G_prime"], "Points2D:positions") == [0, 2]
    assert frames_with(rows["plots/reproj_rms_px"], "Scalars:scalars") == [0]
    assert frames_with(rows["plots/pan_deg/high"], "Scalars:scalars") == [0]
    assert frames_with(rows["plots/pan_deg/high"], "Clear:is_recursive") == [1]
    assert frames_with(rows["plots/focal_px"], "Scalars:scalars") == [0, 2]


def test_rerun_cli_verifies_the_file(recorded):
    if shutil.which("rerun") is None:
        pytest.skip("the `rerun` command line tool is not on PATH")
    path, _ = recorded
    out = subprocess.run(["rerun", "rrd", "verify", str(path)], capture_output=True, text=True,
                         timeout=120)
    assert out.returncode == 0, out.stderr
    assert "1 file verified" in out.stdout + out.stderr


def test_frames_without_image_or_time(tmp_path, scene):
    court, cam, keypoints, _, _ = scene
    path = tmp_path / "bare.rrd"
    with Recording(path, court, blueprint=False) as rec:
        rec.log_frame(index=5, result=FrameResult("ok", cam, "homography", keypoints),
                      image_size=(W, H))
        rec.log_frame(index=6, result=None)
    with pytest.raises(RuntimeError):
        rec.log_frame(index=7)
    rows, _, _ = read_rrd(path)
    assert "image" not in rows
    assert frames_with(rows["birdseye/G_prime"], "Points2D:positions") == [5]
    assert frames_with(rows["birdseye/G_prime"], "Clear:is_recursive") == [6]
    assert all("time" not in r for r in rows["birdseye/G_prime"])
    assert at_frame(rows["world/camera/image"], 5, "Pinhole:resolution") == [[W, H]]


def test_the_court_is_drawn_back_through_the_lens(tmp_path, scene):
    """A lensed camera's court and posts are drawn where it projects them: bent lines, not the
    pinhole's straight ones."""
    court, cam, keypoints, _, _ = scene
    lensed = cam.with_lens(0.3)
    path = tmp_path / "lens.rrd"
    with Recording(path, court, blueprint=False) as rec:
        rec.log_frame(index=0, result=FrameResult("ok", lensed, "homography", keypoints),
                      image_size=(W, H))
    rows, _, _ = read_rrd(path)
    world = court.polylines(0.25) + object_polylines(court)
    drawn = np.vstack([lensed.project(p) for p in world])
    drawn = drawn[np.isfinite(drawn).all(axis=1)]
    bows = []
    for strip in at_frame(rows["image/court"], 0, "LineStrips2D:strips"):  # posts among them
        uv = np.array(strip, float)
        a, b = uv[0], uv[-1]  # its farthest point from the chord: 0 for a straight strip
        if np.linalg.norm(b - a) > 1.0:  # not a closed ring
            bows.append(max(abs(_cross2(b - a, p - a)) / np.linalg.norm(b - a) for p in uv))
        # each vertex is the lensed projection of a court point (stored as float32), but
        # where a line is cut at the frame's border
        assert ((uv >= -1e-3) & (uv <= [W + 1e-3, H + 1e-3])).all()
        gap = np.linalg.norm(uv[1:-1, None] - drawn[None], axis=2).min(axis=1)
        assert gap.max(initial=0.0) < 1e-3
    assert max(bows) > 2.0  # px: the lens bends the long lines


def test_lines_are_cut_at_the_frame_border():
    size = (100, 50)
    # across the frame, in and out twice, through a point behind the camera (NaN)
    uv = np.array([[-50, 25], [50, 25], [150, 25], [150, 40], [60, 40], [np.nan, np.nan],
                   [20, 45], [40, 45]], float)
    pieces = clipped_to_image(uv, size)
    assert len(pieces) == 3
    np.testing.assert_allclose(pieces[0], [[0, 25], [50, 25], [100, 25]])
    np.testing.assert_allclose(pieces[1], [[100, 40], [60, 40]])
    np.testing.assert_allclose(pieces[2], [[20, 45], [40, 45]])
    assert clipped_to_image(np.array([[-10.0, -10], [-5, 60]]), size) == []  # never in view
    # a diagonal through a corner region is cut where it crosses the borders
    (piece,) = clipped_to_image(np.array([[-10.0, 60], [110, -60]]), size)
    np.testing.assert_allclose(piece, [[0, 50], [50, 0]])


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def test_spawn_and_serve_are_best_effort(tmp_path, scene, monkeypatch):
    """Without the `rerun` command, spawn and serve warn and the file is still written."""
    import fivepoint_sports.outputs.recording as recording

    court, cam, keypoints, _, image = scene
    monkeypatch.setattr(recording.shutil, "which", lambda name: None)
    path = tmp_path / "viewerless.rrd"
    with pytest.warns(RuntimeWarning, match="cannot spawn"), \
            pytest.warns(RuntimeWarning, match="cannot serve"):
        rec = Recording(path, court, spawn=True, serve=True, spawn_port=_free_port(),
                        serve_port=_free_port())
    with rec:
        rec.log_frame(index=0, time_s=0.0, image=image,
                      result=FrameResult("ok", cam, "homography", keypoints))
    assert rec.web_url is None and rec.viewer_url is None
    rows, _, _ = read_rrd(path)
    assert frames_with(rows["plots/focal_px"], "Scalars:scalars") == [0]
