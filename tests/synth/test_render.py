"""The broadcast renderer: determinism, the truth against the pixels, occlusion, the clip writer,
argument checks, the camera paths and the points samples.

Renders are small or few (each court's textures take about a second to paint), so the file runs
in well under 30 s.
"""

from __future__ import annotations

import csv
import json
import math
from pathlib import Path

import cv2
import numpy as np
import pytest
import yaml

from fivepoint_sports.camera import Camera
from fivepoint_sports.courts.loader import load_court
from fivepoint_sports.errors import CourtFileError
from fivepoint_sports.outputs.camera_csv import CSV_COLUMNS, camera_from_row, read_camera_csv
from fivepoint_sports.synth.camera_paths import broadcast_camera_path, broadcast_rigs
from fivepoint_sports.synth.clip import make_points_sample, render_clip
from fivepoint_sports.synth.people import People
from fivepoint_sports.synth.renderer import Renderer, render_frame
from fivepoint_sports.synth.venue import (
    CAMERA_CLEARANCE_M,
    camera_clearance,
    stand_floor,
    venue_for,
)

W, H = 1280, 720


@pytest.fixture(scope="module")
def tennis():
    return load_court("tennis")


@pytest.fixture(scope="module")
def tennis_main(tennis) -> Camera:
    """The tennis main camera of a broadcast path (behind the x < 0 baseline)."""
    return broadcast_camera_path(tennis, 1, 25.0, (W, H), seed=4).cameras[0]


def gray(img: np.ndarray) -> np.ndarray:
    return cv2.cvtColor(img, cv2.COLOR_BGR2GRAY).astype(float)


def bilinear(img: np.ndarray, uv: np.ndarray) -> np.ndarray:
    """Values of a 2-D image at sub-pixel points (N, 2) (integer = pixel centre)."""
    x, y = uv[:, 0], uv[:, 1]
    x0, y0 = np.floor(x).astype(int), np.floor(y).astype(int)
    fx, fy = x - x0, y - y0
    return ((1 - fx) * (1 - fy) * img[y0, x0] + fx * (1 - fy) * img[y0, x0 + 1]
            + (1 - fx) * fy * img[y0 + 1, x0] + fx * fy * img[y0 + 1, x0 + 1])


# ---------------------------------------------------------------------------------------------
# determinism


def test_same_seed_same_frame_different_seed_different(tennis, tennis_main):
    from fivepoint_sports.synth import renderer as render

    render._RENDERERS.clear()  # rebuild the textures too
    a, ta = render_frame(tennis, tennis_main, seed=5)
    render._RENDERERS.clear()
    b, tb = render_frame(tennis, tennis_main, seed=5)
    c, tc = render_frame(tennis, tennis_main, seed=6)
    assert np.array_equal(a, b)
    assert ta.to_json() == tb.to_json()
    assert np.mean(np.abs(a.astype(int) - c.astype(int))) > 2.0
    # the camera is the same, so are the pixel positions; the people (hence visibility) differ
    assert np.allclose(ta.uv, tc.uv, equal_nan=True)


def test_same_seed_same_clip(tmp_path):
    runs = []
    for k in range(2):
        folder = tmp_path / str(k)
        folder.mkdir()
        r = render_clip("badminton", folder / "c.mp4", frames=4, seed=11, size=(320, 180))
        runs.append((r.truth_csv.read_text(), json.loads(r.truth_json.read_text())))
    assert runs[0] == runs[1]
    other = render_clip("badminton", tmp_path / "d.mp4", frames=4, seed=12, size=(320, 180))
    assert other.truth_csv.read_text() != runs[0][0]


# ---------------------------------------------------------------------------------------------
# the truth against the pixels


def test_keypoints_land_on_painted_lines(tennis, tennis_main):
    """At every visible ground keypoint the image is line-bright; half a metre off the lines
    it is not."""
    img, truth = render_frame(tennis, tennis_main, people=None, overlay=False, seed=2)
    g = gray(img)
    ground = set(tennis.ground_keypoints)
    names = [n for n, v in zip(truth.names, truth.visible) if v and n in ground]
    assert len(names) >= 12
    uv = np.array([truth.points[n][:2] for n in names])
    on = bilinear(g, uv)
    # surround: a ring 9-13 px away, median (lines cross it, but take up little of it)
    ring = np.array([[math.cos(a), math.sin(a)] for a in np.linspace(0, 2 * math.pi, 24)])
    around = np.array([np.median(bilinear(g, np.clip(p + r * ring, 1, [W - 2, H - 2])))
                       for p in uv for r in (11.0,)])
    assert (on - around > 35).all(), dict(zip(names, np.round(on - around)))
    # controls: the middles of the service boxes and of the back courts
    off = np.array([[sx * x, sy * 2.0, 0.0] for sx in (-1, 1) for sy in (-1, 1)
                    for x in (3.2, 9.0)])
    off_uv = tennis_main.project(off)
    assert (bilinear(g, off_uv) < np.median(on) - 60).all()


def test_line_centre_is_where_the_truth_says(tennis, tennis_main):
    """Sub-pixel: across the near baseline the paint's intensity centroid sits on the projected
    centre-line (the texture, warp and projection agree on the pixel convention)."""
    img, _ = render_frame(tennis, tennis_main, people=None, overlay=False, effects=False)
    g = gray(img)
    bx = tennis.keypoints["left_centre_mark"][0]  # baseline centre-line, x < 0
    errors = []
    for y in (-3.5, -2.0, 2.0, 3.5):
        a, b = tennis_main.project(np.array([[bx, y - 0.01, 0], [bx, y + 0.01, 0]]))
        u0 = round(float(a[0]))
        v_line = a[1] + (b[1] - a[1]) * (u0 - a[0]) / (b[0] - a[0])  # centre-line at column u0
        rows = np.arange(round(v_line) - 9, round(v_line) + 10)
        prof = g[rows, u0]
        bg = np.median(np.r_[prof[:4], prof[-4:]])
        wgt = np.clip(prof - bg - 8, 0, None)
        errors.append(float((wgt * rows).sum() / wgt.sum() - v_line))
    assert np.abs(errors).max() < 0.3, errors


def test_csv_camera_reproduces_json_pixels(tmp_path):
    r = render_clip("tennis", tmp_path / "t.mp4", frames=5, seed=3, size=(640, 360))
    doc = json.loads(r.truth_json.read_text())
    court = load_court("tennis")
    rows = read_camera_csv(r.truth_csv)
    assert len(rows) == len(doc["frames"]) == 5
    names = list(court.keypoints)
    X = court.keypoint_array(names)
    for row, fr in zip(rows, doc["frames"]):
        cam = camera_from_row(row)
        assert cam is not None
        uv = cam.project(X)
        got = np.array([fr["points"][n][:2] for n in names], dtype=float)
        assert np.allclose(uv, got, atol=2e-3, equal_nan=True)
        assert int(row["n_points"]) == sum(fr["points"][n][2] for n in names)


def test_points_outside_the_image_or_behind_the_camera_are_not_visible(tennis):
    # zoomed in on the near service line: most points fall outside the image
    zoom = Camera.look_at([-24.0, 1.0, 6.0], [-6.4, -2.0, 0.0], 5000.0, [W / 2, H / 2], 0.7)
    _, t = render_frame(tennis, zoom, people=None, overlay=False)
    outside = ~t.in_image & np.isfinite(t.uv[:, 0])
    assert outside.sum() >= 8
    assert not t.visible[outside].any()
    u, v = t.uv[outside].T
    assert ((u < 0) | (u > W - 1) | (v < 0) | (v > H - 1)).all()
    # standing by the net post looking along +x: the x < 0 half is behind the camera
    mid = Camera.look_at([0.5, -7.0, 1.7], [11.0, -7.0, 0.0], 900.0, [W / 2, H / 2])
    _, t = render_frame(tennis, mid, people=None, overlay=False)
    behind = mid.to_camera(tennis.keypoint_array(t.names))[:, 2] <= 0
    assert behind.sum() >= 8
    assert np.isnan(t.uv[behind]).all() and not t.visible[behind].any()
    js = t.to_json()
    assert all(js[n] == [None, None, False] for n, b in zip(t.names, behind) if b)


# ---------------------------------------------------------------------------------------------
# occlusion


def test_a_player_hides_the_keypoint_behind_him(tennis, tennis_main):
    name = "right_near_service_line_sideline"
    K = np.array(tennis.keypoints[name])
    C = tennis_main.centre
    # on the camera's ray to K where the ray passes 1.1 m above the ground
    t = 1.0 - 1.1 / C[2]
    at = (C + t * (K - C))[:2]
    alone = People.standing([[at[0] + 6.0, at[1] + 3.0]], names=["elsewhere"])
    _, free = render_frame(tennis, tennis_main, people=alone, overlay=False)
    assert free.points[name][2]
    player = People.standing([at], names=["blocker"])
    img, hidden = render_frame(tennis, tennis_main, people=player, overlay=False)
    assert not hidden.points[name][2]
    assert hidden.occluded_by[name] == "blocker"
    assert hidden.in_image[hidden.names.index(name)]
    # the player is really painted there (his kit, not the court's blue or the line's white)
    u, v = np.round(hidden.uv[hidden.names.index(name)]).astype(int)
    assert img[v, u, 2] > img[v, u, 0] + 40  # a red shirt or skin, not blue court


def test_a_net_post_hides_the_keypoint_behind_it(tennis):
    name = "right_near_service_line_sideline"
    K = np.array(tennis.keypoints[name])
    M = np.array([0.0, -6.44, 0.5])  # on the near post's axis side, beyond the net's end
    C = K + 2.5 * (M - K)
    cam = Camera.look_at(C, K, 1500.0, [W / 2, H / 2])
    _, t = render_frame(tennis, cam, people=None, overlay=False)
    assert not t.points[name][2]
    assert t.occluded_by[name] == "near_net_post"
    # a camera a metre higher looks over the post
    cam2 = Camera.look_at(C + [0, 0, 1.5], K, 1500.0, [W / 2, H / 2])
    _, t2 = render_frame(tennis, cam2, people=None, overlay=False)
    assert t2.points[name][2]


def test_an_object_does_not_hide_its_own_points(tennis, tennis_main):
    _, t = render_frame(tennis, tennis_main, people=None, overlay=False)
    for n in ("near_net_post_top", "far_net_post_top", "net_centre_top"):
        assert t.points[n][2], t.occluded_by.get(n)


# ---------------------------------------------------------------------------------------------
# the clip writer


def test_clip_writes_a_readable_mp4_and_truth(tmp_path):
    r = render_clip("badminton", tmp_path / "clip.mp4", frames=7, seed=2, size=(320, 180),
                    fps=30)
    cap = cv2.VideoCapture(str(r.video))
    frames = []
    while True:
        ok, f = cap.read()
        if not ok:
            break
        frames.append(f)
    cap.release()
    assert len(frames) == 7 and frames[0].shape == (180, 320, 3)
    with open(r.truth_csv, newline="") as fh:
        header = next(csv.reader(fh))
    assert header[:len(CSV_COLUMNS)] == list(CSV_COLUMNS)
    assert "shot" in header
    rows = read_camera_csv(r.truth_csv)
    assert len(rows) == 7
    assert [int(x["frame"]) for x in rows] == list(range(7))
    assert all(x["source"] == "clip.mp4" and x["status"] == "ok" for x in rows)
    assert float(rows[3]["time_s"]) == pytest.approx(3 / 30)
    doc = json.loads(r.truth_json.read_text())
    assert doc["size"] == [320, 180] and doc["court"] == "badminton" and doc["fps"] == 30
    assert len(doc["frames"]) == 7 and doc["frames"][6]["frame"] == 6
    assert set(doc["frames"][0]["points"]) == set(load_court("badminton").keypoints)


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"size": (1280,)}, "size"),  # one number
        ({"size": (321, 180)}, "even"),  # odd width
        ({"size": (32, 32)}, "between"),  # too small
        ({"size": (640.0, 360)}, "integer"),  # floats
        ({"frames": 0}, "frames"),  # no frames
        ({"frames": 2.5}, "frames"),  # not a count
        ({"fps": 0}, "fps"),  # no frame rate
        ({"seed": -1}, "seed"),  # numpy seeds are non-negative
        ({"surface": "ice"}, "surface"),  # not one of the court's
        ({"out": "clip.avi"}, ".mp4"),  # another container
        ({"out": "missing/clip.mp4"}, "does not exist"),  # no such folder
    ],
)
def test_bad_arguments_raise_value_error(tmp_path, kwargs, match):
    out = tmp_path / kwargs.pop("out", "clip.mp4")
    with pytest.raises(ValueError, match=match):
        render_clip("tennis", out, **{"frames": 2, "size": (320, 180), **kwargs})


def test_unknown_sport_is_a_court_file_error(tmp_path):
    with pytest.raises(CourtFileError, match="unknown court"):
        render_clip("curling", tmp_path / "c.mp4", frames=1)


# ---------------------------------------------------------------------------------------------
# camera paths and samples


@pytest.mark.parametrize("sport", ["soccer", "tennis", "volleyball", "badminton", "basketball"])
def test_broadcast_path_follows_the_conventions(sport):
    court = load_court(sport)
    path = broadcast_camera_path(court, 250, 25.0, (W, H), seed=1)
    again = broadcast_camera_path(court, 250, 25.0, (W, H), seed=1)
    assert all(np.array_equal(a.R, b.R) for a, b in zip(path.cameras, again.cameras))
    for cam in path.cameras:
        x, y, z = cam.centre
        if abs(y) <= court.half_width:  # end-on: behind the x < 0 end
            assert x < -court.half_length
        else:
            assert y < 0
        assert z > 2.0
    # smooth within a shot: no jumps of more than 1 degree of pan or 2 % of focal per frame
    for i in range(1, len(path)):
        if path.shot[i] == path.shot[i - 1]:
            a, b = path.cameras[i - 1], path.cameras[i]
            assert abs(a.pan_deg - b.pan_deg) < 1.0
            assert abs(a.focal_px / b.focal_px - 1) < 0.02
    assert path.shot[-1] >= 1  # ten seconds of broadcast has a cut
    # the court stays in view: the image centre looks at the playing area, and most of the
    # image below the horizon shows the court and its surround
    grid = np.stack(np.meshgrid(np.linspace(0, W - 1, 9), np.linspace(0, H - 1, 7)), -1)
    for cam in path.cameras[::10]:
        g = cam.backproject_to_ground(cam.principal_point[None])[0]
        assert abs(g[0]) <= court.half_length + 1 and abs(g[1]) <= court.half_width + 1
        gg = cam.backproject_to_ground(grid.reshape(-1, 2))
        near = ((np.abs(gg[:, 0]) < court.half_length + 8)
                & (np.abs(gg[:, 1]) < court.half_width + 8))
        assert near.mean() > 0.5


def test_points_sample_has_an_off_plane_point_and_its_truth(tmp_path):
    doc = make_points_sample("badminton", tmp_path / "p.yaml", seed=3,
                             image_path=tmp_path / "p.jpg")
    loaded = yaml.safe_load((tmp_path / "p.yaml").read_text())
    assert loaded == doc
    assert loaded["court"] == "badminton" and loaded["image_size"] == [W, H]
    court = load_court("badminton")
    assert any(n in court.off_plane_points for n in loaded["points"])
    assert sum(n in court.ground_keypoints for n in loaded["points"]) >= 4
    t = loaded["truth"]
    cam = Camera.from_angles(t["pan_deg"], t["tilt_deg"], t["roll_deg"],
                             [t["cam_x"], t["cam_y"], t["cam_z"]], t["focal_px"], [W / 2, H / 2])
    names = list(loaded["points"])
    uv = cam.project(court.keypoint_array(names))
    assert np.abs(uv - np.array([loaded["points"][n] for n in names])).max() < 0.05
    assert Path(tmp_path / "p.jpg").stat().st_size > 10_000


# ---------------------------------------------------------------------------------------------
# the court is in view: no stand (least of all the camera's own) walls it off


def court_in_view(renderer: Renderer, cam: Camera) -> tuple[int, int, float]:
    """Render ``cam`` (nobody on court, no effects or overlay): (ground keypoints inside the
    image and in front of the camera, those of them the truth sees, fraction of playing-surface
    sample pixels that show the ground texture as the bare ground warp paints it)."""
    court = renderer.court
    img, truth = renderer.render(cam, None, effects=False, overlay=False)
    ground = [i for i, n in enumerate(truth.names) if n in set(court.ground_keypoints)]
    n_in, n_seen = int(truth.in_image[ground].sum()), int(truth.visible[ground].sum())
    bare = renderer.background.copy()
    renderer._draw_ground(bare, cam)
    w, h = renderer.size
    xs, ys = np.meshgrid(np.linspace(-0.9, 0.9, 19) * court.half_length,
                         np.linspace(-0.9, 0.9, 9) * court.half_width)
    X = np.column_stack([xs.ravel(), ys.ravel(), np.zeros(xs.size)])
    uv = cam.project(X)
    ok = np.isfinite(uv).all(1) & (cam.to_camera(X)[:, 2] > 1.0)
    ok[ok] = (uv[ok] >= 2).all(1) & (uv[ok, 0] <= w - 3) & (uv[ok, 1] <= h - 3)
    if ok.sum() < 10:
        return n_in, n_seen, 1.0
    u, v = np.round(uv[ok]).T.astype(int)
    same = np.abs(img[v, u].astype(int) - bare[v, u].astype(int)).max(1) < 30
    return n_in, n_seen, float(same.mean())


@pytest.fixture(scope="module")
def small_renderers():
    return {}


# seeds 0, 5 and 9 of tennis put the main camera under the x < 0 stand's seating (it filled
# the frame); badminton and basketball have cameras behind that end too
@pytest.mark.parametrize(("sport", "seeds"), [("tennis", (0, 5, 9, 11)),
                                              ("badminton", (1, 2, 8)),
                                              ("basketball", (8, 15))])
def test_the_court_is_in_view_along_broadcast_paths(sport, seeds, small_renderers):
    court = load_court(sport)
    size = (640, 360)
    r = small_renderers.setdefault(sport, Renderer(court, size, seed=0))
    for seed in seeds:
        path = broadcast_camera_path(court, 120, 25.0, size, seed=seed, cuts=True)
        frames = [i for i in range(len(path)) if path.cut_before(i)] + [len(path) - 1]
        for i in frames:
            cam = path.cameras[i]
            where = f"{sport} seed {seed} frame {i} ({path.rig[i]}, centre {cam.centre})"
            assert camera_clearance(court, cam.centre) >= CAMERA_CLEARANCE_M - 1e-9, where
            n_in, n_seen, same = court_in_view(r, cam)
            if n_in >= 4:
                assert n_seen >= 4, (where, n_in, n_seen)
            assert same > 0.6, (where, same)


def test_a_camera_inside_a_stand_does_not_see_the_stand(small_renderers):
    """The bug report's camera (drawn under the x < 0 stand's seating by an older path): the
    stand's shell is seen from the court side only, so from inside it the court shows."""
    court = load_court("tennis")
    cam = Camera.from_angles(2.0788, 71.9831, 0.5014, [-31.0364, -0.3677, 8.6402],
                             2172.35 / 2, [320, 180])
    assert camera_clearance(court, cam.centre) < 0  # really inside the stand
    r = small_renderers.setdefault("tennis", Renderer(court, (640, 360), seed=0))
    n_in, n_seen, same = court_in_view(r, cam)
    assert n_in >= 12 and n_seen == n_in
    assert same > 0.8
    # above the seats (on a platform) the rows in front stay below the view
    lifted = Camera.from_angles(2.0788, 71.9831, 0.5014, [-31.0364, -0.3677, 10.3],
                                2172.35 / 2, [320, 180])
    n_in, n_seen, same = court_in_view(r, lifted)
    assert n_in >= 8 and n_seen == n_in and same > 0.8


def test_camera_rigs_never_stand_inside_the_stands():
    """Every sport's every rig, over many seeds: on a platform above the seating under it (or
    clear of the stands), never inside or behind a stand."""
    for sport in ("soccer", "tennis", "volleyball", "badminton", "basketball",
                  "basketball_nba"):
        court = load_court(sport)
        lifted = 0
        for seed in range(60):
            for rig in broadcast_rigs(court, seed):
                clear = camera_clearance(court, rig.centre)
                assert clear >= CAMERA_CLEARANCE_M - 1e-9, (sport, seed, rig.name, rig.centre)
                lifted += stand_floor(court, venue_for(court), rig.centre[:2]) > 0
        if sport in ("tennis", "badminton"):
            assert lifted  # some of their cameras do stand in the x < 0 stand


# ---------------------------------------------------------------------------------------------
# indoor hard cases


def test_a_hard_floor_paints_the_floor_not_the_court():
    # the same camera and seed on a hard floor: the same truth (the court's lines and points
    # do not move), other pixels: a saturated band outside the lines, a second tone inside
    court = load_court("basketball")
    cam = broadcast_camera_path(court, 1, 25.0, (W, H), seed=6).cameras[0]
    plain, t_plain = render_frame(court, cam, (W, H), seed=6, people=None)
    hard, t_hard = render_frame(court, cam, (W, H), seed=6, people=None, hard=True)
    again, _ = render_frame(court, cam, (W, H), seed=6, people=None, hard=True)
    assert np.array_equal(hard, again)
    assert np.allclose(t_plain.uv, t_hard.uv, equal_nan=True)
    assert t_plain.to_json() == t_hard.to_json()
    # a point of the band (0.75 m beyond the far sideline) and one of the second tone (the
    # disc about the centre, beside the logo)
    band, tone = cam.project(np.array([[-2.0, court.half_width + 0.75, 0.0], [3.5, 0.0, 0.0]]))
    for u, v in (band, tone):
        assert 0 <= u < W and 0 <= v < H
        a = plain[int(v) - 2:int(v) + 3, int(u) - 2:int(u) + 3].astype(float)
        b = hard[int(v) - 2:int(v) + 3, int(u) - 2:int(u) + 3].astype(float)
        assert np.abs(a - b).mean() > 10.0


def test_renderers_of_other_paints_are_not_shared():
    # the renderer cache tells courts apart by their colours and the hard floor too
    from dataclasses import replace

    from fivepoint_sports.synth.renderer import get_renderer

    court = load_court("badminton")
    white = get_renderer(court, (320, 180), seed=1)
    dark = get_renderer(replace(court, line_colour=(20, 20, 20)), (320, 180), seed=1)
    hard = get_renderer(court, (320, 180), seed=1, hard=True)
    assert white is not dark and white is not hard and dark is not hard
    assert hard.hard and not white.hard
    assert get_renderer(court, (320, 180), seed=1, hard=True) is hard


def test_a_lens_bends_the_picture_where_its_truth_says(tennis, tennis_main):
    """Through a pincushion lens each keypoint is drawn where the lensed camera projects it
    (the truth), not where the pinhole would put it (up to tens of pixels at the corners)."""
    lensed = tennis_main.with_lens(0.25)
    img, truth = render_frame(tennis, lensed, people=None, overlay=False, seed=2)
    g = gray(img)
    ground = set(tennis.ground_keypoints)
    names = [n for n, v in zip(truth.names, truth.visible) if v and n in ground]
    X = tennis.keypoint_array(names)
    uv = np.array([truth.points[n][:2] for n in names])
    np.testing.assert_allclose(uv, lensed.project(X), atol=1e-9)
    moved = np.linalg.norm(uv - tennis_main.project(X), axis=1)
    assert moved.max() > 5.0  # the lens moves the far corners' points
    ring = np.array([[math.cos(a), math.sin(a)] for a in np.linspace(0, 2 * math.pi, 24)])
    around = np.array([np.median(bilinear(g, np.clip(p + 11.0 * ring, 1, [W - 2, H - 2])))
                       for p in uv])
    assert (bilinear(g, uv) - around > 35).all()  # the paint is at the lensed points
    far = moved > 5.0
    pinhole_uv = tennis_main.project(X[far])
    assert (bilinear(g, pinhole_uv) < bilinear(g, uv[far]) - 20).all()


def test_a_clip_through_a_zoom_lens_says_its_lens_per_frame(tmp_path):
    r = render_clip("tennis", tmp_path / "t.mp4", frames=4, seed=3, size=(640, 360),
                    lens=7.4e-8)
    rows = read_camera_csv(r.truth_csv)
    cams = [camera_from_row(row) for row in rows]
    f_min = min(c.focal_px for c in cams)
    for cam in cams:  # 7.4e-8 px^-2 at 1280 px is 2.96e-7 at 640 px; k1 = that f f_min
        assert cam.k1 == pytest.approx(7.4e-8 * 4 * cam.focal_px * f_min, rel=1e-9)
        assert cam.k2 == 0.0
    doc = json.loads(r.truth_json.read_text())
    court = load_court("tennis")
    names = list(court.keypoints)
    got = np.array([doc["frames"][0]["points"][n][:2] for n in names], dtype=float)
    np.testing.assert_allclose(cams[0].project(court.keypoint_array(names)), got, atol=2e-3)
    with pytest.raises(ValueError, match="lens"):
        render_clip("tennis", tmp_path / "u.mp4", frames=2, lens=-1e-8)
