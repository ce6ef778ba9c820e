"""Line pixels, lines, direction families and ellipses on synthetic images."""

from __future__ import annotations

import itertools
import math
from dataclasses import replace

import cv2
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from fivepoint_sports import load_court
from fivepoint_sports.detect.ellipses import detect_ellipse, detect_ellipses
from fivepoint_sports.detect.lines import (
    LOOKS,
    ImageLine,
    bending,
    detect_lines,
    hough_segments,
    lines_on_surface,
    painted_lines,
)
from fivepoint_sports.detect.pixels import (
    BRIGHT_LINES,
    DARK_LINES,
    EITHER_LINES,
    mask_nonzero,
    oriented,
    oriented_gray,
)
from fivepoint_sports.detect.ridge import (
    LineEvidence,
    line_evidence,
    line_polarities,
    ridge_strength,
)
from fivepoint_sports.detect.surface import grown_convex, surface_margin, surface_mask
from fivepoint_sports.detect.vanishing import group_by_direction


def _field(h: int = 480, w: int = 640, seed: int = 0) -> np.ndarray:
    rng = np.random.default_rng(seed)
    img = np.full((h, w, 3), (60, 125, 70), np.float32)
    img[: h // 5] = (50, 50, 60)  # stands above the field
    img += rng.normal(0, 3.0, img.shape)
    return img


def test_a_line_is_found_where_it_was_drawn() -> None:
    img = _field()
    # a 4 px wide line from (50, 400) to (600, 150), drawn with sub-pixel precision
    p, q = np.array([50.3, 400.7]), np.array([600.1, 150.2])
    cv2.line(img, tuple((p * 16).astype(int)), tuple((q * 16).astype(int)), (240, 240, 240), 4,
             cv2.LINE_AA, shift=4)
    ev = line_evidence(np.clip(img, 0, 255).astype(np.uint8))
    lines = detect_lines(ev)
    assert lines, "no line found"
    best = lines[0]
    d = (q - p) / np.linalg.norm(q - p)
    n_true = np.array([-d[1], d[0]])
    angle = math.degrees(math.acos(min(1.0, abs(float(best.normal @ n_true)))))
    assert angle < 0.2
    # both drawn end points lie on the fitted line within half a pixel
    for point in (p, q):
        assert abs(point @ best.normal - best.offset) < 0.5


def test_ridge_ignores_edges_and_flat_texture() -> None:
    gray = np.zeros((100, 200), np.float32)
    gray[:, 100:] = 200.0  # a step edge of 200 grey levels, no line
    gray[:, 50:53] += 120.0  # a 3 px line of 120 on the dark side
    strength, normal = ridge_strength(gray, slope_weight=0.5)
    line, edge = strength[:, 48:56].max(), strength[:, 90:110].max()
    assert edge < 0.6 * line  # a 200-level step against a 120-level line
    plain, _ = ridge_strength(gray, slope_weight=0.0)
    assert plain[:, 90:110].max() > edge  # the slope term is what suppresses the edge
    assert abs(normal[50, 51, 0]) > 0.99  # across the vertical line: along x
    flat = ridge_strength(np.random.default_rng(0).normal(100, 2, (100, 200)).astype(np.float32))
    assert flat[0].max() < 0.15 * line


def test_surface_mask_covers_the_field_not_the_stands() -> None:
    img = np.clip(_field(), 0, 255).astype(np.uint8)
    mask = surface_mask(img)
    assert mask[300:].mean() > 0.95
    assert mask[:60].mean() < 0.05


def _crowd(rng: np.random.Generator, shape: tuple[int, ...], mean: float) -> np.ndarray:
    """Spectators: blobs of every grey level, textured at the scale of a head."""
    small = rng.uniform(mean - 60, mean + 60, (shape[0] // 6 + 1, shape[1] // 6 + 1))
    return cv2.resize(small, (shape[1], shape[0]), interpolation=cv2.INTER_NEAREST)


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_grey_surface_mask_picks_the_court_not_the_crowd(seed: int) -> None:
    # a grey indoor frame from a high camera: textured crowd above, a light court with a dark
    # free zone round it, and a near crowd below that is dark, so nearly smooth, and as large as
    # the court; the surface is the smooth light court, not the most common grey
    rng = np.random.default_rng(seed)
    h, w = 480, 640
    img = np.empty((h, w), np.float32)
    img[:160] = _crowd(rng, (160, w), 90.0)
    img[160:360] = 70.0  # free zone
    img[190:340, 80:560] = 215.0  # court
    img[360:] = np.clip(_crowd(rng, (h - 360, w), 12.0), 9, 15)  # dark near crowd, low contrast
    img += rng.normal(0, 1.5, img.shape)
    mask = surface_mask(np.clip(img, 0, 255).astype(np.uint8))
    assert mask[195:335, 85:555].mean() > 0.98  # the court
    assert mask[:120].mean() < 0.05 and mask[400:].mean() < 0.05  # neither crowd


@settings(max_examples=60, deadline=None)
@given(st.integers(0, 2**32 - 1), st.integers(3, 12), st.integers(1, 30))
def test_grown_convex_is_the_dilation(seed: int, corners: int, margin: int) -> None:
    # the surface mask's margin: exactly cv2.dilate by the elliptic element, for polygons in
    # the frame (as the surface's hull is) reaching its edges or not
    rng = np.random.default_rng(seed)
    h, w = 90, 160
    pts = np.clip(rng.integers([-40, -40], [w + 40, h + 40], (corners, 2)), 0,
                  [w - 1, h - 1]).astype(np.int32)
    mask = np.zeros((h, w), np.uint8)
    cv2.fillConvexPoly(mask, cv2.convexHull(pts), 1)
    disc = cv2.getStructuringElement(cv2.MORPH_ELLIPSE, (2 * margin + 1,) * 2)
    np.testing.assert_array_equal(grown_convex(mask, margin), cv2.dilate(mask, disc) > 0)


def test_hough_segments_of_every_look_end_on_the_lines() -> None:
    # the grid scanned half-turned or transposed, the segments mapped back to the frame: each
    # end on a pixel of its line (a flat line catches an error in y, steep ones one in x)
    h, w = 360, 640
    ends = [((40, 300), (600, 250)), ((100, 40), (160, 330)), ((620, 20), (380, 340))]
    masks = []
    for p, q in ends:
        m = np.zeros((h, w), np.uint8)
        cv2.line(m, p, q, 1, 1)
        masks.append(m.astype(bool))
    pixels = np.any(masks, axis=0)
    for look in range(len(LOOKS)):
        segs = hough_segments(pixels, 60.0, look).astype(int)
        assert len(segs) >= 3
        on = [[bool(m[y0, x0] and m[y1, x1]) for m in masks] for x0, y0, x1, y1 in segs]
        assert all(any(row) for row in on), look
        assert set(np.flatnonzero(np.any(on, axis=0))) == {0, 1, 2}, look
    with pytest.raises(ValueError, match="look"):
        hough_segments(pixels, 60.0, len(LOOKS))


def test_hough_segments_of_the_looks_are_other_draws() -> None:
    # among clutter the scan order decides which segments the transform takes: each look is
    # another draw, not the first one again
    rng = np.random.default_rng(3)
    pixels = rng.random((360, 640)) < 0.04
    for p, q in (((40, 300), (600, 250)), ((100, 40), (160, 330))):
        m = pixels.astype(np.uint8)
        cv2.line(m, p, q, 1, 1)
        pixels = m.astype(bool)
    draws = [hough_segments(pixels, 40.0, look) for look in range(len(LOOKS))]
    for a, b in itertools.combinations(draws, 2):
        assert {tuple(s) for s in a} != {tuple(s) for s in b}


def test_surface_mask_of_the_next_colours() -> None:
    # a side camera's view: a hall floor in front of it (the most common colour), the court
    # and its surround further off; the next peaks of the colour histogram are the others
    rng = np.random.default_rng(0)
    h, w = 480, 640
    img = np.empty((h, w, 3), np.float32)
    img[:120] = np.stack([_crowd(rng, (120, w), 110.0) for _ in range(3)], axis=-1)
    img[120:300] = (150, 70, 30)  # blue surround (BGR)
    img[150:280, 100:540] = (70, 140, 40)  # green court
    img[300:] = (90, 150, 200)  # wooden floor
    img += rng.normal(0, 1.5, img.shape)
    img = np.clip(img, 0, 255).astype(np.uint8)
    assert surface_mask(img)[330:].mean() > 0.95  # the floor wins
    masks = [surface_mask(img, rank=k) for k in (1, 2)]
    court = [m[155:275, 105:535].mean() for m in masks]
    assert max(court) > 0.98 and all(m[360:].mean() < 0.05 for m in masks)
    assert not surface_mask(img, rank=3).any()  # there is no fourth colour


def _lab_frame(sun_ab: tuple[float, float], shade_ab: tuple[float, float], h: int = 480,
               w: int = 640) -> np.ndarray:
    """A BGR frame from Lab colours: stands above, the surface in sun, a band of shade below."""
    lab = np.zeros((h, w, 3), np.float32)
    lab[: h // 5] = (40.0, 0.0, 0.0)
    lab[h // 5:] = (60.0, *sun_ab)
    lab[3 * h // 4:] = (32.0, *shade_ab)
    lab += np.random.default_rng(0).normal(0, 0.4, lab.shape)
    lab8 = np.clip(lab * [255 / 100, 1, 1] + [0, 128, 128], 0, 255).astype(np.uint8)
    return cv2.cvtColor(lab8, cv2.COLOR_LAB2BGR)


@pytest.mark.parametrize("surface_deg, turn_deg, in_mask", [
    (120.0, 0.0, True), (120.0, 10.0, True), (120.0, -10.0, False),  # grass: blue is up the hue
    (45.0, -10.0, True), (45.0, 10.0, False)])  # clay: blue is down the hue
def test_shade_turns_towards_blue(surface_deg: float, turn_deg: float, in_mask: bool) -> None:
    # a surface in shade at 0.55 of its chroma: lit by the sky, its hue turns towards blue
    # (WC14's grass: 9 deg at this ratio), never away from it
    hue = math.radians(surface_deg + turn_deg)
    sun = (44.0 * math.cos(math.radians(surface_deg)), 44.0 * math.sin(math.radians(surface_deg)))
    shade = (24.2 * math.cos(hue), 24.2 * math.sin(hue))
    mask = surface_mask(_lab_frame(sun, shade))
    assert mask[130:340].mean() > 0.98
    assert (mask[400:].mean() > 0.98) == in_mask
    assert mask[400:].mean() > 0.98 or mask[400:].mean() < 0.05


def _line(p: tuple[float, float], q: tuple[float, float], support: int) -> ImageLine:
    p_, q_ = np.asarray(p, float), np.asarray(q, float)
    d = (q_ - p_) / np.linalg.norm(q_ - p_)
    n = np.array([-d[1], d[0]])
    return ImageLine(n, float(n @ p_), np.array([p_, q_]), support)


def test_a_family_of_one_is_of_the_other_direction() -> None:
    # three touchline-like lines meet far to the right; a stray line of nearly their direction
    # (2 deg off their point, the most supported left) crosses the halfway line mid-way: the
    # second family is the halfway line, not the stray
    vp = np.array([6000.0, 100.0])
    family = [_line((0.0, y), tuple(np.array([0.0, y]) + 0.15 * (vp - [0.0, y])), 800)
              for y in (150.0, 400.0, 650.0)]
    angle = math.atan2(100.0 - 560.0, 6000.0) + math.radians(2.0)
    stray = _line((100.0, 560.0), (1200.0, 560.0 + 1100.0 * math.tan(angle)), 700)
    halfway = _line((640.0, 200.0), (650.0, 700.0), 400)
    a, b = group_by_direction(family + [stray, halfway], image_diagonal=1468.6)
    assert len(a) == 3 and all(any(ln is f for f in family) for ln in a)
    assert len(b) == 1 and b[0] is halfway


def test_a_second_family_points_away_from_the_first() -> None:
    # as above, but two stray lines of nearly the first direction (3 deg off its point) meet
    # each other far off: they are no family of the other direction, the halfway line is
    vp = np.array([6000.0, 100.0])
    family = [_line((0.0, y), tuple(np.array([0.0, y]) + 0.15 * (vp - [0.0, y])), 800)
              for y in (150.0, 400.0, 650.0)]
    strays = []
    for y0, off in ((560.0, 3.0), (690.0, 3.5)):
        angle = math.atan2(100.0 - y0, 6000.0) + math.radians(off)
        strays.append(_line((100.0, y0), (1200.0, y0 + 1100.0 * math.tan(angle)), 600))
    halfway = _line((900.0, 200.0), (910.0, 520.0), 400)
    a, b = group_by_direction(family + strays + [halfway], image_diagonal=1468.6)
    assert len(a) == 3 and all(any(ln is f for f in family) for ln in a)
    assert len(b) == 1 and b[0] is halfway


def test_another_grouping_puts_the_keys_sides_together() -> None:
    # the lines of a EuroLeague end view (640 x 360 at 1280 x 720): the key's two sides,
    # parallel in the image, and three strays: the score bug's top edge, a chord of the
    # three-point arc and a piece of it. The bug's edge and the piece meet the near side at a
    # point that gathers more support than the two sides' own, which split between the families
    near = _line((79.0, 510.0), (596.0, 540.0), 498)
    far = _line((244.0, 432.0), (699.0, 458.0), 379)
    bug = _line((121.0, 619.0), (464.0, 619.0), 300)
    piece = _line((536.0, 383.0), (762.0, 418.0), 148)
    chord = _line((294.0, 626.0), (657.0, 587.0), 277)
    lines = [near, far, bug, piece, chord]

    def together(families: tuple[list[ImageLine], list[ImageLine]]) -> bool:
        return any({id(near), id(far)} <= {id(ln) for ln in fam} for fam in families)

    first = group_by_direction(lines, image_diagonal=1468.6)
    assert not together(first)
    second = group_by_direction(lines, image_diagonal=1468.6, rank=1)
    assert together(second) and {id(ln) for ln in second[0]} == {id(near), id(far)}
    assert all(ln.family == 0 for ln in second[0]) and all(ln.family == 1 for ln in second[1])
    assert all(ln.family == -1 for ln in lines if all(ln is not f for f in second[0] + second[1]))
    # each rank is another grouping
    groupings = {tuple(sorted(id(ln) for ln in group_by_direction(
        lines, image_diagonal=1468.6, rank=k)[0])) for k in range(3)}
    assert len(groupings) == 3


@pytest.mark.parametrize("radius, straight", [(1500.0, True), (600.0, False)])
def test_short_lines_bend_beyond_their_noise(radius: float, straight: bool) -> None:
    # a 90 px piece of a circle in a 1280 x 720 frame: bending on 1500 px (1 diagonal) it
    # leaves its chord by 0.7 px, within the pixels' noise, and is straight; on 600 px, by 1.7
    img = _field(720, 1280)
    t = np.linspace(-45.0, 45.0, 60) / radius
    arc = np.column_stack([640 + radius * np.sin(t), 500 - radius * (1 - np.cos(t))])
    cv2.polylines(img, [np.rint(arc * 16).astype(np.int32)], False, (235, 235, 235), 3,
                  cv2.LINE_AA, shift=4)
    frame = np.clip(img, 0, 255).astype(np.uint8)
    lines = [ln for ln in detect_lines(line_evidence(frame)) if ln.midpoint[1] > 300]
    assert len(lines) == 1 and lines[0].straight == straight


@pytest.mark.parametrize("diagonal", [None, 800.0])
def test_lines_split_into_two_vanishing_directions(diagonal: float | None) -> None:
    img = _field()
    vp1, vp2 = np.array([2000.0, 40.0]), np.array([-900.0, 60.0])
    for t in np.linspace(0.2, 0.8, 4):
        start = np.array([t * 640, 470.0])
        for vp in (vp1, vp2):
            end = start + 0.35 * (vp - start)
            cv2.line(img, tuple(start.astype(int)), tuple(end.astype(int)), (235, 235, 235), 3,
                     cv2.LINE_AA)
    lines = detect_lines(line_evidence(np.clip(img, 0, 255).astype(np.uint8)))
    a, b = group_by_direction(lines, image_diagonal=diagonal)
    assert len(a) >= 3 and len(b) >= 3
    for family in (a, b):
        # every line of a family points at the same vanishing point
        vps = [vp1, vp2]
        errs = [np.mean([abs(np.append(vp, 1) @ ln.homogeneous) for ln in family]) for vp in vps]
        assert min(errs) < 15.0  # px, at vanishing points 1000-2000 px away


@given(radius=st.floats(300, 5000), span=st.floats(0.05, 0.4), angle=st.floats(0, 2 * np.pi),
       straight=st.booleans())
@settings(max_examples=60, deadline=None)
def test_bending_is_one_over_the_radius(radius: float, span: float, angle: float,
                                        straight: bool) -> None:
    # pixels on an arc of a circle (or on its chord) around the line through its ends
    t = np.linspace(-span / 2, span / 2, 200)
    pts = np.column_stack([radius * np.sin(t), radius * (1 - np.cos(t))])
    if straight:
        pts[:, 1] = 0.0
    c, s_ = math.cos(angle), math.sin(angle)
    pts = pts @ np.array([[c, s_], [-s_, c]]) + [640.0, 360.0]
    normal = np.array([-s_, c])
    offset = float(np.mean(pts @ normal))
    expected = 0.0 if straight else 1.0 / radius
    assert bending(pts, normal, offset) == pytest.approx(expected, rel=0.02, abs=1e-7)


def test_pieces_of_a_circle_join_no_family() -> None:
    # a halfway line, the far touchline across it and a flat centre circle whose top and bottom
    # pass for short lines: the lines make a family each, the circle's pieces none
    img = _field(480, 960)
    cv2.ellipse(img, (480, 300), (300, 54), 0.0, 0, 360, (235, 235, 235), 3, cv2.LINE_AA)
    cv2.line(img, (484, 100), (496, 470), (235, 235, 235), 3, cv2.LINE_AA)
    cv2.line(img, (0, 105), (959, 100), (235, 235, 235), 3, cv2.LINE_AA)
    frame = np.clip(img, 0, 255).astype(np.uint8)
    lines = painted_lines(detect_lines(line_evidence(frame)), frame)  # not the stands' edge
    assert any(ln.bend > 1.0 for ln in lines)  # the circle's pieces are found as lines
    a, b = group_by_direction(lines, image_diagonal=math.hypot(480, 960))
    families = sorted([a, b], key=lambda f: abs(f[0].normal[0]) if f else 0)
    assert [len(f) for f in families] == [1, 1]
    touchline, halfway = families[0][0], families[1][0]
    assert abs(touchline.normal[1]) > 0.99 and abs(halfway.normal[0]) > 0.99


def test_lines_crossing_mid_way_are_no_family() -> None:
    # two lines of different directions cross on both painted segments: their crossing is no
    # vanishing point, each is a family of its own
    img = _field()
    cv2.line(img, (60, 300), (600, 330), (235, 235, 235), 3, cv2.LINE_AA)
    cv2.line(img, (330, 120), (300, 470), (235, 235, 235), 3, cv2.LINE_AA)
    frame = np.clip(img, 0, 255).astype(np.uint8)
    lines = painted_lines(detect_lines(line_evidence(frame)), frame)  # not the stands' edge
    assert len(lines) == 2
    a, b = group_by_direction(lines, image_diagonal=800.0)
    assert len(a) == 1 and len(b) == 1
    a, b = group_by_direction(lines)  # without the image's size: any crossing will do
    assert len(a) == 2 and not b


def test_a_shadows_bright_rim_does_not_take_the_touchlines_family() -> None:
    # WC14's frame 182: a roof's shadow across the pitch, its edge given a bright rim by the
    # broadcast's sharpening, passes for a painted line and meets the far touchline and the
    # boards' foot at a point of its own; with its support it outweighed the faint near
    # touchline in the shade and drew the family there. Its sides differ by four times its
    # contrast (paint 0.24): weighed by that, the touchlines make the family, and two short
    # lines across them the other (the rim, alone, outweighed them too)
    img = _field(480, 960)
    yy, xx = np.mgrid[0:480, 0:960]
    edge = 330 - 80 * xx / 959
    img[(yy > edge) & (yy > 96)] *= 0.6
    img[(np.abs(yy - (edge - 1.5)) < 1.5) & (yy > 96)] += 14
    for y in (120, 140):  # the far touchline and the boards' foot
        cv2.line(img, (0, y), (959, y + 10), (235, 235, 235), 3, cv2.LINE_AA)
    cv2.line(img, (0, 440), (420, 444), (140, 160, 140), 3, cv2.LINE_AA)  # in the shade
    for x0, x1 in ((560, 520), (760, 740)):  # across, in the sun
        cv2.line(img, (x0, 160), (x1, 250), (235, 235, 235), 3, cv2.LINE_AA)
    frame = np.clip(img, 0, 255).astype(np.uint8)
    lines = painted_lines(detect_lines(line_evidence(frame)), frame)
    assert len(lines) == 6
    along = [ln for ln in lines if abs(ln.normal[1]) > 0.9]
    rim = min(along, key=lambda ln: abs(ln.normal[1]))  # the steepest of them
    near = max(along, key=lambda ln: ln.midpoint[1])
    across = [ln for ln in lines if abs(ln.normal[1]) <= 0.9]
    assert len(across) == 2
    assert rim.paint < 0.5 and all(ln.paint > 0.9 for ln in lines if ln is not rim)
    a, b = group_by_direction(lines, image_diagonal=math.hypot(480, 960))
    assert len(a) == 3 and any(ln is near for ln in a) and all(ln is not rim for ln in a)
    assert {id(ln) for ln in b} == {id(ln) for ln in across}
    for ln in lines:  # the same lines unweighed: the rim's family
        ln.paint = 1.0
    a, _ = group_by_direction(lines, image_diagonal=math.hypot(480, 960))
    assert any(ln is rim for ln in a) and all(ln is not near for ln in a)


def test_parallel_lines_are_one_family() -> None:
    # lines parallel in the image too (their vanishing point at infinity, a long lens)
    img = _field()
    for y in (200, 280, 360, 440):
        cv2.line(img, (40, y), (600, y + 40), (235, 235, 235), 3, cv2.LINE_AA)
    frame = np.clip(img, 0, 255).astype(np.uint8)
    lines = painted_lines(detect_lines(line_evidence(frame)), frame)
    a, b = group_by_direction(lines, image_diagonal=800.0)
    assert len(a) == 4 and not b


@pytest.mark.parametrize("width", [2, 4, 6, 8, 10, 12])
def test_painted_lines_of_any_width_are_kept(width: int) -> None:
    img = _field()
    cv2.line(img, (40, 300), (600, 340), (235, 235, 235), width, cv2.LINE_AA)
    frame = np.clip(img, 0, 255).astype(np.uint8)
    lines = [ln for ln in detect_lines(line_evidence(frame)) if ln.midpoint[1] > 200]
    assert lines and painted_lines(lines, frame) == lines


def test_shadow_edges_are_not_painted_lines() -> None:
    # the edge of a stand's shadow is straight and brighter than the shade, not than the sun
    img = _field()
    img[300:] *= 0.55  # shade in front
    cv2.line(img, (40, 200), (620, 220), (235, 235, 235), 3, cv2.LINE_AA)  # a painted line
    frame = np.clip(img, 0, 255).astype(np.uint8)
    lines = detect_lines(line_evidence(frame))
    assert any(abs(ln.offset - ln.normal @ [320, 300]) < 4 for ln in lines)  # the edge, found
    painted = painted_lines(lines, frame)
    assert len(painted) == 1 and abs(painted[0].normal @ [330, 210] - painted[0].offset) < 2


def test_a_boards_lettering_is_not_a_court_line() -> None:
    # a red board behind the far touchline, in the margin the surface's mask is grown by: the
    # white line along its lettering passes for a painted line, but it stands off the surface
    h, w = 720, 1280
    img = np.full((h, w, 3), (60, 125, 70), np.float32)
    img[:170] = (50, 50, 60)
    img[170:200] = (40, 40, 190)
    for y in (185, 215):  # the board's line, the touchline
        cv2.line(img, (0, y), (w, y), (235, 235, 235), 3, cv2.LINE_AA)
    cv2.line(img, (300, 720), (700, 215), (235, 235, 235), 3, cv2.LINE_AA)
    img += np.random.default_rng(0).normal(0, 3.0, img.shape)
    frame = np.clip(img, 0, 255).astype(np.uint8)
    ev = line_evidence(frame)
    painted = painted_lines(detect_lines(ev), frame)
    assert sorted(round(ln.midpoint[1]) for ln in painted) == [185, 215, 465]
    kept = lines_on_surface(painted, ev, frame)
    assert sorted(round(ln.midpoint[1]) for ln in kept) == [215, 465]
    # a court line on grass that the surface's hull leaves out (as a thin strip of grass before
    # the boards), 20 px outside it: the surface's colour on both sides keeps it
    field = np.zeros_like(ev.field)
    field[235 - surface_margin(ev.shape):] = True
    kept = lines_on_surface(painted, replace(ev, field=field), frame)
    assert sorted(round(ln.midpoint[1]) for ln in kept) == [215, 465]
    # a grey frame has no colour to tell by: all are kept
    grey = cv2.cvtColor(cv2.cvtColor(frame, cv2.COLOR_BGR2GRAY), cv2.COLOR_GRAY2BGR)
    assert len(lines_on_surface(painted, ev, grey)) == len(painted)


def _ellipse_params(img: np.ndarray) -> tuple:
    """The ellipse the detector finds in a frame, as the pipeline calls it."""
    ev = line_evidence(np.clip(img, 0, 255).astype(np.uint8))
    lines = detect_lines(ev)
    group_by_direction(lines)
    e = detect_ellipse(ev, lines)
    assert e is not None
    return e.params


def test_ellipse_of_a_circle_is_found() -> None:
    img = _field()
    cv2.ellipse(img, (320, 300), (180, 60), 3.0, 0, 360, (235, 235, 235), 3, cv2.LINE_AA)
    (cx, cy), (a2, b2), _ = _ellipse_params(img)
    assert (cx, cy) == pytest.approx((320, 300), abs=2.0)
    assert sorted((a2 / 2, b2 / 2)) == pytest.approx([60, 180], abs=3.0)


def test_ellipses_are_found_best_supported_first() -> None:
    # a centre circle and, smaller, a penalty arc: the second is looked for among the pixels
    # the first does not hold
    img = _field()
    cv2.ellipse(img, (200, 330), (150, 50), 2.0, 0, 360, (235, 235, 235), 3, cv2.LINE_AA)
    cv2.ellipse(img, (500, 260), (90, 30), -4.0, 0, 360, (235, 235, 235), 3, cv2.LINE_AA)
    ev = line_evidence(np.clip(img, 0, 255).astype(np.uint8))
    lines = detect_lines(ev)
    found = detect_ellipses(ev, lines, 3)
    assert len(found) == 2  # nothing else is an ellipse
    assert [e.params[0] for e in found] == [pytest.approx((200, 330), abs=2.0),
                                             pytest.approx((500, 260), abs=2.0)]
    assert sorted(found[1].params[1]) == pytest.approx([60, 180], abs=4.0)
    assert found[0].support > found[1].support
    assert [e.params for e in detect_ellipses(ev, lines, 1)] == [found[0].params]
    assert [e.params for e in detect_ellipses(ev, lines, 2, found=found[:1])] == \
        [e.params for e in found]


@pytest.mark.parametrize("seed", range(20))
def test_flat_centre_circle_among_straight_lines(seed: int) -> None:
    # a broadcast centre-circle view: a flat ellipse (axis ratio 0.18) cut by the halfway line,
    # the far touchline above it and bright lettering on the boards behind; the circle's flat
    # top and bottom pass for short straight lines, and a thin ellipse through the lettering
    # collects as many pixels as the circle
    rng = np.random.default_rng(seed)
    h, w = 480, 960
    img = np.full((h, w, 3), (60, 125, 70), np.float32)
    img[:60] = (50, 50, 60)
    img += rng.normal(0, 3.0, img.shape)
    centre, axes = (480 + rng.uniform(-20, 20), 300 + rng.uniform(-10, 10)), (300, 54)
    cv2.ellipse(img, (round(centre[0] * 16), round(centre[1] * 16)), (axes[0] * 16, axes[1] * 16),
                0.0, 0, 360, (235, 235, 235), 3, cv2.LINE_AA, shift=4)
    cv2.line(img, (int(centre[0]), 90), (int(centre[0]) + 12, 470), (235, 235, 235), 3, cv2.LINE_AA)
    cv2.line(img, (0, 95), (w - 1, 92), (235, 235, 235), 3, cv2.LINE_AA)  # far touchline
    for x in range(10, w - 30, 37):  # lettering on the boards, just above the touchline
        for y in (72, 82):
            cv2.line(img, (x, y), (x + 20, y), (240, 240, 240), 2, cv2.LINE_AA)
    for t in rng.uniform(0, 2 * np.pi, 10):  # players on the circle join its arcs
        px, py = centre[0] + axes[0] * np.cos(t), centre[1] + axes[1] * np.sin(t)
        cv2.rectangle(img, (int(px - 8), int(py - 40)), (int(px + 8), int(py + 5)), (30, 30, 160),
                      -1)
    (cx, cy), (a2, b2), _ = _ellipse_params(img)
    assert (cx, cy) == pytest.approx(centre, abs=2.5)
    assert sorted((a2 / 2, b2 / 2)) == pytest.approx(sorted(axes), abs=3.0)


def test_deterministic() -> None:
    img = np.clip(_field(seed=3), 0, 255).astype(np.uint8)
    cv2.line(img, (10, 400), (630, 300), (240, 240, 240), 3)
    a = detect_lines(line_evidence(img))
    b = detect_lines(line_evidence(img.copy()))
    assert [ln.offset for ln in a] == [ln.offset for ln in b]


def test_blank_image_has_no_lines() -> None:
    img = np.clip(_field(seed=5)[200:], 0, 255).astype(np.uint8)  # grass only
    assert detect_lines(line_evidence(img)) == []


def test_two_sided_test_removes_a_step_edge() -> None:
    img = np.clip(_field(seed=5), 0, 255).astype(np.uint8)  # stands above grass: one edge
    assert detect_lines(line_evidence(img))  # the plain ridge takes the edge for a line
    assert detect_lines(line_evidence(img, side_contrast=6.0)) == []


def test_a_lone_line_outweighs_a_family_of_short_strays() -> None:
    # the halfway line of a centre view has no partner of its direction; two short strays
    # that meet each other (beyond their ends) must not take its place as the second family
    vp = np.array([6000.0, 100.0])
    family = [_line((0.0, y), tuple(np.array([0.0, y]) + 0.15 * (vp - [0.0, y])), 800)
              for y in (150.0, 400.0, 650.0)]
    halfway = _line((380.0, 710.0), (370.0, 170.0), 500)
    strays = [_line((130.0, 330.0), (300.0, 300.0), 140),
              _line((570.0, 410.0), (660.0, 375.0), 70)]
    a, b = group_by_direction(family + strays + [halfway], image_diagonal=1468.6)
    assert len(a) == 3 and all(any(ln is f for f in family) for ln in a)
    assert len(b) == 1 and b[0] is halfway
    # a family that outweighs the line stays
    strays = [_line(s.endpoints[0], s.endpoints[1], 300) for s in strays]
    a, b = group_by_direction(family + strays + [halfway], image_diagonal=1468.6)
    assert len(b) == 2 and all(any(ln is s for s in strays) for ln in b)


@pytest.mark.parametrize("kind", ["bool", "uint8", "empty", "strided", "float"])
def test_mask_nonzero_is_np_nonzero(kind: str) -> None:
    rng = np.random.default_rng(3)
    mask = rng.random((37, 53)) < 0.2
    mask = {"bool": mask, "uint8": mask.astype(np.uint8) * 7, "empty": np.zeros_like(mask),
            "strided": mask[::2, 1::3], "float": mask * 0.5}[kind]
    for got, want in zip(mask_nonzero(mask), np.nonzero(mask), strict=True):
        assert got.dtype == want.dtype
        np.testing.assert_array_equal(got, want)


def test_dark_lines_are_the_ridges_of_the_turned_frame() -> None:
    # a dark 4 px line on a light grey floor: looking for dark lines finds it on its centre;
    # looking for bright ones finds only its light flanks, a line's half width or more off it
    rng = np.random.default_rng(3)
    img = np.full((480, 640, 3), (200, 200, 204), np.float32) + rng.normal(0, 2.0, (480, 640, 3))
    img[:96] = (60, 50, 40)
    p, q = np.array([40.0, 420.0]), np.array([600.0, 160.0])
    cv2.line(img, (40, 420), (600, 160), (45, 45, 50), 4, cv2.LINE_AA)
    img = np.clip(img, 0, 255).astype(np.uint8)
    normal = np.array([q[1] - p[1], p[0] - q[0]]) / np.linalg.norm(q - p)

    def offsets(evidence: LineEvidence) -> np.ndarray:  # of its pixels near the drawn line
        ys, xs = np.nonzero(evidence.pixels[150:430, 60:580])
        d = np.abs((np.column_stack([xs + 60, ys + 150]) - p) @ normal)
        return d[d < 8]

    dark = line_evidence(img, polarity=DARK_LINES)
    assert dark.polarity == DARK_LINES
    assert len(offsets(dark)) > 400 and np.median(offsets(dark)) < 1.0
    bright = offsets(line_evidence(img, polarity=BRIGHT_LINES))
    assert len(bright) == 0 or np.median(bright) > 2.0
    lines = detect_lines(dark)
    assert lines and abs(abs(float(lines[0].normal @ normal)) - 1) < 1e-4


def test_line_polarities_follow_the_court_model() -> None:
    court = load_court("basketball")
    assert line_polarities(court) == (BRIGHT_LINES, DARK_LINES, EITHER_LINES)
    painted = replace(court, line_colour=(30, 30, 30))
    assert line_polarities(painted) == (DARK_LINES, BRIGHT_LINES, EITHER_LINES)
    with pytest.raises(ValueError, match="polarity"):
        oriented_gray(np.zeros((8, 8), np.uint8), 3)
    gray = np.arange(6, dtype=np.float32).reshape(2, 3)
    assert np.array_equal(oriented(gray, DARK_LINES), 255 - gray)
    assert oriented(gray, BRIGHT_LINES) is gray


def _lab_image(regions: list[tuple[slice, slice, tuple[float, float, float]]], h: int = 480,
               w: int = 640, noise: float = 0.6) -> np.ndarray:
    """A BGR frame painted from Lab colours (L 0-100, a, b) region by region."""
    lab = np.zeros((h, w, 3), np.float32)
    for rows, cols, colour in regions:
        lab[rows, cols] = colour
    lab += np.random.default_rng(1).normal(0, noise, lab.shape)
    lab8 = np.clip(lab * [255 / 100, 1, 1] + [0, 128, 128], 0, 255).astype(np.uint8)
    return cv2.cvtColor(lab8, cv2.COLOR_LAB2BGR)


def test_a_floor_of_two_woods_is_one_surface() -> None:
    # a floor of two tones of wood (the same light and hue, a third of the chroma on the
    # right), parted by a player: both are the surface
    img = _lab_image([(slice(0, 96), slice(None), (30.0, 0.0, 0.0)),
                      (slice(96, None), slice(0, 320), (75.0, 3.0, 25.0)),
                      (slice(96, None), slice(320, None), (76.0, -1.0, 9.0)),
                      (slice(150, 480), slice(300, 340), (20.0, 10.0, -10.0))])
    mask = surface_mask(img)
    assert mask[200:460, 20:280].mean() > 0.98
    assert mask[200:460, 360:620].mean() > 0.98
    # the shade rule's darker tones are not this rule's (test_shade_turns_towards_blue)


@pytest.mark.parametrize("textured", ["spotlit", "unlit"])
def test_a_spotlit_floor_and_the_wood_beside_it_are_one_surface(textured: str) -> None:
    # a glossy floor whose left half a spotlight pales (lighter, a third of the chroma): the
    # grain and mirrored lights make one half textured, 9.5 grey levels at the surface's scale,
    # over the smoothness the surface's colour is taken at, and the other half, smooth, is the
    # seed. Either way both halves are floor, the blue boards above are not
    img = _lab_image([(slice(0, 96), slice(None), (35.0, 30.0, -45.0)),
                      (slice(96, None), slice(0, 320), (81.0, -1.0, 7.0)),
                      (slice(96, None), slice(320, None), (75.0, 2.0, 22.0)),
                      (slice(150, 480), slice(300, 340), (20.0, 10.0, -10.0))])
    lab = cv2.cvtColor(img, cv2.COLOR_BGR2LAB).astype(np.float32)
    grain = np.repeat(np.repeat(np.random.default_rng(3).normal(0, 9.0, (120, 160)), 4, axis=0),
                      4, axis=1)
    cols = slice(0, 300) if textured == "spotlit" else slice(340, None)
    lab[96:, cols, 0] += grain[96:, cols]
    mask = surface_mask(cv2.cvtColor(np.clip(lab, 0, 255).astype(np.uint8), cv2.COLOR_LAB2BGR))
    assert mask[200:460, 20:280].mean() > 0.98
    assert mask[200:460, 360:620].mean() > 0.98
    assert mask[:60].mean() < 0.05


def test_a_grey_floor_is_told_from_a_grey_crowd_by_its_light() -> None:
    # a light grey floor below coloured boards, a crowd of dark clothes (as grey) along its
    # front: the crowd is not the floor, though its chroma is the floor's
    rng = np.random.default_rng(2)
    crowd = np.where(rng.random((13, 80)) < 0.5, 20.0, 45.0)
    crowd = np.repeat(np.repeat(crowd, 8, axis=0), 8, axis=1)[:100, :640]
    img = _lab_image([(slice(0, 96), slice(None), (45.0, 30.0, -45.0)),
                      (slice(96, 380), slice(None), (80.0, 0.0, -1.0))])
    lab = cv2.cvtColor(img, cv2.COLOR_BGR2LAB).astype(np.float32)
    lab[380:, :, 0] = crowd * 255 / 100
    img = cv2.cvtColor(lab.astype(np.uint8), cv2.COLOR_LAB2BGR)
    mask = surface_mask(img)
    assert mask[120:360].mean() > 0.98
    assert mask[420:].mean() < 0.05


def test_lines_of_either_polarity_are_found_on_their_centres() -> None:
    # a dark line on a light wood and a light line on a darker one, in one frame: looking for
    # lines of either polarity finds both on their centres, not the flanks of the dark one
    img = _lab_image([(slice(0, 96), slice(None), (30.0, 10.0, 10.0)),
                      (slice(96, None), slice(0, 320), (80.0, 3.0, 20.0)),
                      (slice(96, None), slice(320, None), (55.0, 6.0, 28.0))])
    cv2.line(img, (160, 130), (160, 470), (40, 40, 40), 4, cv2.LINE_AA)
    cv2.line(img, (480, 130), (480, 470), (245, 245, 245), 4, cv2.LINE_AA)
    ev = line_evidence(img, polarity=EITHER_LINES)
    assert ev.polarity == EITHER_LINES and ev.gray is None
    for x in (160, 480):
        cols = np.nonzero(ev.pixels[200:400, x - 8:x + 9])[1] + x - 8
        assert len(cols) > 150 and np.all(np.abs(cols - x) <= 1)
    # the two lines, and the step between the woods, which is no painted line of either kind
    lines = detect_lines(ev)
    xs = [round(float(ln.midpoint[0])) for ln in lines]
    assert 160 in xs and 480 in xs
    painted = painted_lines(lines, img, polarity=EITHER_LINES)
    assert sorted(round(float(ln.midpoint[0])) for ln in painted) == [160, 480]


def test_a_dark_line_beside_a_darker_band_is_painted() -> None:
    # a boundary line, dark grey, between a light grey floor and a dark blue band: neither
    # brighter nor darker than both sides, but off the edge between them in colour; the bare
    # edge of the band is no line
    img = _lab_image([(slice(None), slice(0, 320), (80.0, 0.0, 0.0)),
                      (slice(None), slice(320, None), (22.0, 8.0, -35.0))])
    with_line = img.copy()
    cv2.line(with_line, (316, 0), (316, 479), (60, 60, 60), 5, cv2.LINE_AA)
    line = _line((316.0, 20.0), (316.0, 460.0), 400)
    line.pixels = np.column_stack([np.full(200, 316.0), np.linspace(40, 440, 200)])
    edge = _line((320.0, 20.0), (320.0, 460.0), 400)
    edge.pixels = np.column_stack([np.full(200, 319.5), np.linspace(40, 440, 200)])
    assert painted_lines([line], with_line, polarity=EITHER_LINES) == [line]
    assert painted_lines([line], with_line) == []  # not brighter than both sides
    assert painted_lines([edge], img, polarity=EITHER_LINES) == []
