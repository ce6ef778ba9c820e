"""Court hypotheses from exact image lines and conics."""

from __future__ import annotations

import cv2
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from synthetic import court_candidates, draw_frame

from fivepoint_sports import Camera, load_court
from fivepoint_sports.courts.model import Court
from fivepoint_sports.detect.ellipses import ImageEllipse
from fivepoint_sports.detect.lines import ImageLine
from fivepoint_sports.detect.ridge import LineEvidence, line_evidence
from fivepoint_sports.frames.cold import MIN_COURT_COVERAGE, calibrate_image
from fivepoint_sports.register.hypotheses import (
    arc_line_hypotheses,
    circle_hypotheses,
    plausible,
)
from fivepoint_sports.register.matching import (
    REFINE_SCHEDULE,
    brighter_on_both_sides,
    refine_camera_to_lines,
    refine_levels,
    ridge_floor,
)
from fivepoint_sports.register.model import coarse_model, model_lines
from fivepoint_sports.register.scoring import (
    agreed,
    explained_share,
    score_hypotheses,
    surface_agreement,
    unexplained_support,
)


def _image_line(camera: Camera, a: tuple[float, float], b: tuple[float, float]) -> ImageLine:
    """The exact image of the ground line through a and b."""
    uv = camera.project(np.array([[*a, 0.0], [*b, 0.0]]))
    d = (uv[1] - uv[0]) / np.linalg.norm(uv[1] - uv[0])
    n = np.array([-d[1], d[0]])
    return ImageLine(n, float(n @ uv[0]), uv, 100)


def _image_conic(camera: Camera, centre: tuple[float, float], r: float) -> np.ndarray:
    """The image of the ground circle: H^-T C H^-1."""
    xc, yc = centre
    C = np.array([[1.0, 0, -xc], [0, 1.0, -yc], [-xc, -yc, xc * xc + yc * yc - r * r]])
    Hi = np.linalg.inv(camera.homography)
    return Hi.T @ C @ Hi


def _closest_px(Hs: np.ndarray, camera: Camera, sport: str = "soccer") -> float:
    """Pixel distance, worst over the court's keypoints in view, of the hypothesis closest to
    the camera's homography (a hypothesis may map the court half-turned)."""
    court = load_court(sport)
    pts = np.array([p[:2] for p in court.keypoints.values()] + [[0.0, 0.0]])
    truth = camera.project(np.column_stack([pts, np.zeros(len(pts))]))
    seen = (truth[:, 0] > 0) & (truth[:, 0] < 1280) & (truth[:, 1] > 0) & (truth[:, 1] < 720)
    best = np.inf
    for H in Hs:
        for sign in (1.0, -1.0):
            q = np.column_stack([sign * pts[seen], np.ones(seen.sum())]) @ H.T
            uv = q[:, :2] / q[:, 2:]
            best = min(best, float(np.max(np.linalg.norm(uv - truth[seen], axis=1))))
    return best


@pytest.mark.parametrize("target_x, pan_offset", [(0.0, 0.0), (5.0, 8.0), (-6.0, -10.0)])
def test_centre_circle_halfway_line_and_touchline_give_the_camera(target_x: float,
                                                                 pan_offset: float) -> None:
    court = load_court("soccer")
    model = model_lines(court)
    cam = Camera.look_at([target_x + pan_offset, -75.0, 16.0], [target_x, 0.0, 0.0], 2400.0,
                         [640.0, 360.0])
    halfway = _image_line(cam, (0.0, -34.0), (0.0, 34.0))
    far = float(model.y_levels.max())  # the far touchline's centre-line
    touchline = _image_line(cam, (-30.0, far), (30.0, far))
    r = float(next(ln.radius for ln in court.lines if ln.name == "centre_circle"))
    ellipse = ImageEllipse(_image_conic(cam, (0.0, 0.0), r), 500)
    Hs = circle_hypotheses(ellipse, [touchline], [halfway], court, model)
    assert len(Hs) > 0
    assert _closest_px(Hs, cam) < 0.01


def test_penalty_arc_and_the_area_line_give_the_camera() -> None:
    # no line runs through the penalty mark: the area's line is a chord of the arc's circle
    court = load_court("soccer")
    model = model_lines(court)
    arc = next(ln for ln in court.lines if ln.name == "right_penalty_arc")
    xc, r = float(arc.centre[0]), float(arc.radius)
    area_x = float(next(x for x in model.x_levels if 0 < xc - x < r))
    cam = Camera.look_at([20.0, -60.0, 14.0], [38.0, 0.0, 0.0], 2200.0, [640.0, 360.0])
    area_line = _image_line(cam, (area_x, -20.0), (area_x, 20.0))
    near = float(model.y_levels.min())
    touchline = _image_line(cam, (20.0, near), (52.0, near))
    ellipse = ImageEllipse(_image_conic(cam, (xc, 0.0), r), 300)
    Hs = circle_hypotheses(ellipse, [touchline], [area_line], court, model)
    assert _closest_px(Hs, cam) < 0.01


@settings(max_examples=25, deadline=None)
@given(x=st.floats(4.0, 12.0), back=st.floats(12.0, 25.0), height=st.floats(5.0, 15.0),
       focal=st.floats(1200.0, 3000.0), same_family=st.booleans())
def test_three_point_arc_and_two_lines_give_a_half_court_camera(
        x: float, back: float, height: float, focal: float, same_family: bool) -> None:
    # a half-court view: the arc, the far sideline and the halfway line (or the lane's far
    # side), no line through the arc's centre or across it at painted points
    court = load_court("basketball")
    model = model_lines(court)
    arc = next(ln for ln in court.lines if ln.name == "right_three_point_arc")
    xc, r = float(arc.centre[0]), float(arc.radius)
    cam = Camera.look_at([x, -back, height], [x + 2.0, 2.0, 0.0], focal, [640.0, 360.0])
    far = float(model.y_levels.max())
    sideline = _image_line(cam, (0.0, far), (14.0, far))
    if same_family:
        lane_y = float(model.y_levels[-3])
        other = _image_line(cam, (8.0, lane_y), (14.0, lane_y))
        fam_a, fam_b = [sideline, other], []
    else:
        other = _image_line(cam, (0.0, -7.0), (0.0, 7.0))
        fam_a, fam_b = [sideline], [other]
    ellipse = ImageEllipse(_image_conic(cam, (xc, 0.0), r), 300)
    Hs = arc_line_hypotheses(ellipse, fam_a, fam_b, court, model)
    assert _closest_px(Hs, cam, "basketball") < 0.01
    kept = Hs[plausible(Hs, np.array([640.0, 360.0]), (1280, 720), court)]
    assert _closest_px(kept, cam, "basketball") < 0.01


def test_arc_line_hypotheses_need_a_circle_and_a_proper_ellipse() -> None:
    court = load_court("tennis")  # no circle
    model = model_lines(court)
    cam = Camera.look_at([0.0, -20.0, 8.0], [0.0, 0.0, 0.0], 1500.0, [640.0, 360.0])
    a = _image_line(cam, (-5.0, 5.46), (5.0, 5.46))
    b = _image_line(cam, (0.0, -5.0), (0.0, 5.0))
    ellipse = ImageEllipse(_image_conic(cam, (0.0, 0.0), 4.0), 300)
    assert arc_line_hypotheses(ellipse, [a], [b], court, model).shape == (0, 3, 3)
    flat = ImageEllipse(np.diag([1.0, 0.0, -1.0]), 300)  # two lines, not an ellipse
    basketball = load_court("basketball")
    assert arc_line_hypotheses(flat, [a], [b], basketball,
                               model_lines(basketball)).shape == (0, 3, 3)


def test_explained_share_counts_line_pixels_on_and_about_the_court() -> None:
    court = load_court("tennis")
    cam = Camera.look_at([0.0, -22.0, 9.0], [0.0, 0.0, 0.0], 1400.0, [640.0, 360.0])
    shape = (720, 1280)
    on = np.round(cam.project(np.column_stack([court.polylines(0.05)[0][:, :2],
                                               np.zeros(len(court.polylines(0.05)[0]))])))
    on = on[(on[:, 0] >= 0) & (on[:, 0] < 1280) & (on[:, 1] >= 0) & (on[:, 1] < 720)]
    assert explained_share(cam, court, on, shape) == pytest.approx(1.0)
    # a painted line of another sport along the court, 2 m from its centre line
    other = np.round(cam.project(np.column_stack([np.linspace(-9, 9, 200), np.full(200, 2.0),
                                                  np.zeros(200)])))
    share = explained_share(cam, court, np.vstack([on, other]), shape)
    assert share == pytest.approx(len(on) / (len(on) + len(other)), abs=0.02)
    # the stands (far beyond the court) do not count
    stands = np.round(cam.project(np.column_stack([np.linspace(-10, 10, 200), np.full(200, 30.0),
                                                   np.full(200, 5.0)])))
    assert explained_share(cam, court, np.vstack([on, stands]), shape) == pytest.approx(1.0)
    assert explained_share(cam, court, np.zeros((0, 2)), shape) == 1.0


def _soccer_view() -> tuple[Court, Camera, LineEvidence]:
    """A synthetic soccer frame's court, camera and line evidence."""
    court = load_court("soccer")
    truth = Camera.look_at([3.0, -62.0, 19.0], [24.0, 2.0, 0.0], 1300.0, [640.0, 360.0], -0.6)
    return court, truth, line_evidence(draw_frame(court, truth, surface=(60, 125, 70), seed=1),
                                       court)


@pytest.mark.parametrize("every", [6, 24])
def test_a_thinned_model_scores_the_court_as_the_full_one(every: int) -> None:
    # the search ranks hypotheses by thinned samples first: a thinned sample stands for its
    # whole stretch of line, so its cap grows with it, else a court at its size is scored
    # down against one crowded into a corner (whose samples stay under the cap)
    court, truth, evidence = _soccer_view()
    model = model_lines(court)
    H = truth.homography[None]
    full = score_hypotheses(H, evidence, model)[0]
    thinned = score_hypotheses(H, evidence, coarse_model(model, every))[0]
    assert full > 1000
    assert thinned == pytest.approx(full, rel=0.1)


def test_the_refinement_split_after_its_first_level_is_the_whole_refinement() -> None:
    # register_court refines its best hypotheses one level, ranks them again and takes the
    # best on from where they are: for those, the split run must be the unsplit one
    court, truth, evidence = _soccer_view()
    model = model_lines(court)
    start = Camera.look_at([4.0, -60.0, 18.0], [23.0, 3.0, 0.0], 1250.0, [640.0, 360.0], -0.2)
    floor = ridge_floor(evidence)
    whole, _ = refine_camera_to_lines(start, evidence, model, floor)
    first, going = refine_levels(start, evidence, model, floor, REFINE_SCHEDULE[:1],
                                  converge=False)
    assert going
    rest, _ = refine_levels(first, evidence, model, floor, REFINE_SCHEDULE[1:])
    np.testing.assert_array_equal(rest.R, whole.R)
    np.testing.assert_array_equal(rest.centre, whole.centre)
    assert rest.focal_px == whole.focal_px
    # and it found the camera
    assert abs(whole.focal_px / truth.focal_px - 1) < 0.01
    assert np.linalg.norm(whole.centre - truth.centre) < 0.5


@pytest.mark.parametrize("target_x", [-10.0, 0.0])
def test_the_circle_gives_the_camera_beside_few_lines(target_x: float) -> None:
    # at x = 0 the frame shows one line of each direction and the centre circle: no line
    # hypothesis, the circle's alone must reach the refinement; at -10, two and three lines
    court = load_court("soccer")
    truth = Camera.look_at([10.0, -60.0, 20.0], [target_x, 3.0, 0.0], 1600.0, [640.0, 360.0])
    found = court_candidates(draw_frame(court, truth, surface=(60, 125, 70), seed=1), court)
    assert found
    assert abs(found[0].camera.focal_px / truth.focal_px - 1) < 0.01
    assert np.linalg.norm(found[0].camera.centre - truth.centre) < 0.5


def test_a_poor_surface_agreement_lowers_every_score() -> None:
    # a product would lift a negative score towards 0 as the agreement falls
    scores = np.array([100.0, 100.0, -100.0, -100.0])
    out = agreed(scores, np.array([1.0, 0.5, 1.0, 0.5]))
    assert out[0] == 100.0 and out[1] < out[0]
    assert out[2] == -100.0 and out[3] < out[2]


def test_unexplained_support_counts_the_pixels_off_the_court() -> None:
    # pixels on a projected court line are explained, pixels 20 px off one are not; a court
    # with no polylines (or an empty one among them) explains nothing (or the same)
    court = load_court("soccer")
    camera = Camera.look_at([3.0, -62.0, 19.0], [24.0, 2.0, 0.0], 1300.0, [640.0, 360.0], -0.6)
    polylines = court.polylines(0.5)
    on = camera.project(np.array([[x, -court.half_width, 0.0] for x in np.linspace(-20, 50, 60)]))
    on = np.round(on[(on[:, 0] > 0) & (on[:, 0] < 1279) & (on[:, 1] > 25) & (on[:, 1] < 719)])
    off = on - [0, 20]
    pixels = np.vstack([on, off]).astype(int)
    assert len(on) > 10
    assert unexplained_support(camera, polylines, pixels, (720, 1280)) == len(off)
    assert unexplained_support(camera, polylines + [np.zeros((0, 3))], pixels,
                               (720, 1280)) == len(off)
    assert unexplained_support(camera, [], pixels, (720, 1280)) == len(pixels)


def test_brighter_on_both_sides_marks_a_line_not_a_step() -> None:
    # profiles along +u through (100, 25), offsets -5..5: a one-pixel line at +2, then a step
    # up at +2
    uv, normal = np.array([[100.0, 25.0]]), np.array([[1.0, 0.0]])
    line = np.full((50, 200), 100.0, np.float32)
    line[:, 102] = 120.0
    assert np.flatnonzero(brighter_on_both_sides(line, uv, normal, 5)[0]).tolist() == [7]
    step = np.full((50, 200), 100.0, np.float32)
    step[:, 102:] = 140.0
    assert not brighter_on_both_sides(step, uv, normal, 5).any()
    assert brighter_on_both_sides(line, np.zeros((0, 2)), np.zeros((0, 2)), 5).shape == (0, 11)


def _boards_behind_far_touchline(court: Court, truth: Camera, fade: float, behind_px: int,
                                 dotted_trim: bool = False) -> np.ndarray:
    """A synthetic frame (BGR) whose far touchline keeps ``fade`` of its contrast, with dark
    boards from ``behind_px`` behind it up, and (``dotted_trim``) dashes of a bright trim of
    about 2 px, as long gaps, along their foot; noise sd 2."""
    surface = np.array((60, 125, 70), np.float32)
    img = draw_frame(court, truth, surface=(60, 125, 70), line_px=1, noise=0.0)
    img = img.astype(np.float32)
    model = model_lines(court)
    far = [line.name for line in court.lines].index("far_touchline")
    uv = truth.project(model.samples[model.line_index == far])
    uv = uv[(uv[:, 0] > 10) & (uv[:, 0] < 1270)]
    top = [[uv[-1, 0], 0], [uv[0, 0], 0]]
    band = np.zeros(img.shape[:2], np.uint8)
    cv2.fillPoly(band, [np.vstack([uv + [0, 12], top]).astype(np.int32)], 1)
    img[band > 0] = surface + fade * (img[band > 0] - surface)
    foot = uv - [0, behind_px]
    cv2.fillPoly(img, [np.vstack([foot, top]).astype(np.int32)], (20, 20, 20))
    if dotted_trim:
        t = np.linspace(0.0, 1.0, 2000)
        s = np.linspace(0.0, 1.0, len(foot))
        trim = np.column_stack([np.interp(t, s, foot[:, 0]), np.interp(t, s, foot[:, 1])])
        for k in range(0, len(trim) - 1, 6):
            cv2.polylines(img, [trim[k:k + 3].astype(np.int32)], False, (200, 200, 200), 2)
    img += np.random.default_rng(0).normal(0, 2.0, img.shape)
    return np.clip(img, 0, 255).astype(np.uint8)


def test_a_faint_touchline_is_matched_before_the_foot_of_the_boards(monkeypatch) -> None:
    # a far touchline faded to a quarter of its contrast, a dark board whose foot runs 8 px
    # behind it: the foot's step edge is the stronger ridge, but not brighter on both sides
    import fivepoint_sports.register.matching as registration

    court = load_court("soccer")
    truth = Camera.look_at([3.0, -62.0, 19.0], [24.0, 2.0, 0.0], 1300.0, [640.0, 360.0], -0.6)
    img = _boards_behind_far_touchline(court, truth, 0.25, 8)
    evidence = line_evidence(img, court)
    model = model_lines(court)
    far = [line.name for line in court.lines].index("far_touchline")

    def far_offsets() -> np.ndarray:  # of the far touchline's matches from the true line
        m = registration.match_samples(truth, evidence, model, 12.0, ridge_floor(evidence))
        on = m.line_index == far
        return np.sum((m.image[on] - truth.project(m.world[on])) * m.normals[on], axis=1)

    offsets = far_offsets()
    assert len(offsets) >= 20 and np.mean(np.abs(offsets) < 1.0) > 0.9
    monkeypatch.setattr(registration, "ONE_SIDED_WEIGHT", 1.0)  # without the two-sided test
    assert np.median(np.abs(far_offsets())) > 4.0
    # a grey frame's lines can be as faint as its edges: no test there
    grey = cv2.cvtColor(img, cv2.COLOR_BGR2GRAY)
    assert evidence.gray is not None and line_evidence(grey, court).gray is None


@pytest.mark.parametrize("centre, ok", [
    ((0.0, -70.0, 18.0), True),     # the main camera, high in the stand
    ((-50.0, -36.5, 6.0), True),    # low beside the touchline, 1.5 m off the pitch
    ((-3.7, -33.8, 6.6), False),    # on the touchline (a look-alike with the families swapped)
    ((-13.3, 6.0, 1.6), False),     # on the pitch at a player's height
    ((-42.3, 8.1, 14.8), False),    # over the pitch, below a cable camera
    ((-20.0, 5.0, 30.0), True),     # a cable camera over the pitch
])
def test_a_camera_over_the_court_must_fly(centre: tuple[float, float, float], ok: bool) -> None:
    court = load_court("soccer")
    camera = Camera.look_at(centre, [centre[0] + 15.0, 0.0, 0.0], 1500.0, [640.0, 360.0])
    H = camera.homography
    assert plausible(H[None], np.array([640.0, 360.0]), (1280, 720), court)[0] == ok


def test_a_hypothesis_on_a_faint_touchline_is_not_dragged_to_a_dotted_trim(monkeypatch) -> None:
    # the halfway line, the centre circle and a far touchline at half its contrast; 14 px
    # behind it the dark boards with a dotted bright trim at their foot: too broken to be a
    # line of its own, but a ridge the refinement's widest search takes for the touchline
    import fivepoint_sports.register.search as registration

    court = load_court("soccer")
    truth = Camera.look_at([8.0, -80.0, 18.0], [10.0, 8.0, 0.0], 2600.0, [640.0, 360.0], -0.6)
    img = _boards_behind_far_touchline(court, truth, 0.5, 14, dotted_trim=True)

    def focal_error() -> float:
        return abs(court_candidates(img, court)[0].camera.focal_px / truth.focal_px - 1)

    assert focal_error() < 0.005
    result = calibrate_image(img, court)  # and the pipeline's pick among the candidates
    assert result.ok and abs(result.camera.focal_px / truth.focal_px - 1) < 0.005
    monkeypatch.setattr(registration, "NARROW_SCHEDULE", ())  # every start from the widest
    assert focal_error() > 0.2


def test_the_court_s_coverage_of_the_surface_tells_a_squeezed_court() -> None:
    # the true camera's pitch covers most of the surface the frame shows; a camera whose pitch
    # lies on a strip of it (the whole court on a few far lines) covers little
    # (frames.cold.MIN_COURT_COVERAGE refuses such a fit)
    court, truth, evidence = _soccer_view()
    far = Camera.look_at([3.0, -400.0, 19.0], [24.0, 2.0, 0.0], 1300.0, [640.0, 360.0], -0.6)
    Hs = np.stack([truth.homography, far.homography])
    tight = surface_agreement(Hs, evidence, court, grid=18, margin=0.0)
    assert tight[0] > 0.6 and tight[1] < MIN_COURT_COVERAGE
    loose = surface_agreement(Hs, evidence, court, grid=18)
    assert np.all(loose >= tight)


def test_court_on_surface_is_the_share_of_the_court_in_view_on_the_floor() -> None:
    from fivepoint_sports.camera import Camera
    from fivepoint_sports.register.scoring import court_on_surface

    court = load_court("tennis")
    camera = Camera.look_at([0.0, -30.0, 12.0], [0.0, 0.0, 0.0], 1200.0, [640.0, 360.0])
    corners = camera.project(np.array([[sx * court.length / 2, sy * court.width / 2, 0.0]
                                       for sx, sy in ((-1, -1), (1, -1), (1, 1), (-1, 1))]))
    floor = np.zeros((720, 1280), np.uint8)
    cv2.fillConvexPoly(floor, np.round(corners).astype(np.int32), 1)
    floor = cv2.dilate(floor, np.ones((7, 7), np.uint8))  # grown, as the surface mask is
    assert court_on_surface(camera, floor.astype(bool), court) == 1.0
    # the image's right half is stands: the court's half in it (x > 0 projects right of the
    # centre for this camera) is off the floor
    half = floor.astype(bool)
    half[:, 640:] = False
    assert 0.4 < court_on_surface(camera, half, court) < 0.6
    assert court_on_surface(camera, np.zeros_like(half), court) == 0.0
    # a court out of view is not judged
    away = Camera.look_at([0.0, -30.0, 12.0], [0.0, -60.0, 12.0], 1200.0, [640.0, 360.0])
    assert court_on_surface(away, half, court) == 1.0
