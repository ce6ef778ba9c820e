"""How far a camera is trusted: ``confidence`` and the ``uncertain`` status (frames.confidence)."""

from __future__ import annotations

import itertools
from pathlib import Path

import cv2
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from fivepoint_sports import load_court
from fivepoint_sports.camera import Camera
from fivepoint_sports.frames.cold import COURT_CHECK_BELOW, calibrate_image
from fivepoint_sports.frames.confidence import (
    MIN_CONFIDENCE,
    confidence,
    judged,
    plausible_position,
)
from fivepoint_sports.frames.result import FrameResult

SAMPLES = Path(__file__).resolve().parents[2] / "samples"
share = st.floats(0.0, 1.0)


@settings(max_examples=200, deadline=None)
@given(share, share, st.floats(1e-4, 1.0), st.floats(0.0, 1.5), share, share,
       st.floats(0.01, 0.5))
def test_confidence_grows_with_what_the_image_confirms(matched: float, explained: float,
                                                        focal_std: float, rival: float,
                                                        covered: float, on_surface: float,
                                                        step: float) -> None:
    args = (matched, explained, focal_std, rival, covered, on_surface)
    p = confidence(*args)
    assert 0.0 <= p <= 1.0
    # more of what the image confirms: no less sure; a wider focal error or a closer rival: no
    # surer
    up = (min(matched + step, 1.0), min(explained + step, 1.0), focal_std * (1 + step),
          rival + step, min(covered + step, 1.0), min(on_surface + step, 1.0))
    for k, sign in enumerate((1, 1, -1, -1, 1, 1)):
        changed = args[:k] + (up[k],) + args[k + 1:]
        assert sign * (confidence(*changed) - p) >= 0.0, k


def test_a_court_off_the_playing_surface_is_doubted() -> None:
    # the same lines' fit, its court on the floor found and half of it over the crowd
    on_floor = confidence(0.7, 0.7, 0.03, 0.0, 0.8, 1.0)
    assert on_floor > 0.9
    assert confidence(0.7, 0.7, 0.03, 0.0, 0.8, 0.5) < on_floor
    assert confidence(0.7, 0.7, 0.03, 0.0, 0.1, 1.0) < MIN_CONFIDENCE < on_floor


def test_the_fits_a_broadcast_gives_and_those_it_does_not() -> None:
    # a whole court confirmed with a well-fixed focal length and no rival, and the wrong fits
    # seen on the real sets (their medians: matched 0.57, explained 0.48, focal 3.5 %, rival
    # 1.04)
    assert confidence(0.9, 0.75, 0.02) > 0.97
    assert confidence(0.57, 0.48, 0.035, 1.04) < MIN_CONFIDENCE
    # what is not known counts against: no explained share, no focal error bar
    assert confidence(0.9, None, None) < confidence(0.9, 0.75, 0.02)


def test_judged_keeps_the_camera_and_says_whether_to_trust_it() -> None:
    camera = Camera.look_at([0.0, -20.0, 8.0], [0.0, 0.0, 0.0], 1500.0, [640.0, 360.0])
    fit = FrameResult("ok", camera, "homography", matched_fraction=0.6, explained_fraction=0.4,
                      std={"focal_px": 60.0}, checks={"rival_ratio": 1.2})
    doubted = judged(fit)
    assert doubted.status == "uncertain" and doubted.camera is camera
    assert doubted.confidence == confidence(0.6, 0.4, 0.04, 1.2) < MIN_CONFIDENCE
    assert judged(fit, min_confidence=0.0).status == "ok"
    # a short fit the search kept is judged the same way
    short = FrameResult("uncertain", camera, "homography", matched_fraction=0.5,
                        explained_fraction=0.95, std={"focal_px": 15.0})
    assert judged(short).status == "ok"
    none = FrameResult("no_fit", matched_fraction=0.3)
    assert judged(none) is none and none.confidence is None


def test_a_camera_no_broadcast_could_have_is_never_trusted() -> None:
    # the same fit, its camera 0.6 m and 3 m above the court (a low courtside camera)
    std = {"focal_px": 20.0}
    for height, trusted in ((0.6, False), (3.0, True)):
        camera = Camera.look_at([0.0, -20.0, height], [0.0, 0.0, 0.0], 1500.0, [640.0, 360.0])
        fit = judged(FrameResult("ok", camera, "homography", matched_fraction=0.95,
                                 explained_fraction=0.9, std=std))
        assert fit.ok is trusted and fit.has_camera
        assert (fit.confidence == 0.0) is not trusted


@pytest.mark.parametrize(("centre", "trusted"), [
    ((0.0, -4.0, 6.0), False),    # over volleyball's free zone, 0.5 m beyond the sideline, 6 m up
    ((0.0, -7.6, 6.0), True),     # beyond the 3 m free zone
    ((-10.0, -2.0, 2.5), False),  # in the free zone behind the end line
    ((-12.1, -2.0, 2.5), True),   # beyond it
    ((0.0, 0.0, 12.0), True),     # hung over the court, above the clear height
])
def test_a_camera_where_the_players_run_is_never_trusted(centre: tuple[float, float, float],
                                                          trusted: bool) -> None:
    court = load_court("volleyball")
    assert court.free_zone == 3.0
    camera = Camera.look_at(list(centre), [0.0, 0.0, 0.0], 1500.0, [640.0, 360.0])
    assert plausible_position(camera, court) is trusted
    assert plausible_position(camera)  # without the court, only its height is judged
    fit = judged(FrameResult("ok", camera, "homography", matched_fraction=0.95,
                             explained_fraction=0.9, std={"focal_px": 20.0}), court=court)
    assert fit.ok is trusted and fit.has_camera and (fit.confidence == 0.0) is not trusted


def test_a_calibrated_sample_is_sure_and_a_demanding_minimum_makes_it_uncertain() -> None:
    image = cv2.imread(str(SAMPLES / "tennis_frame.jpg"))
    court = load_court("tennis")
    result = calibrate_image(image, court)
    assert result.ok and result.confidence > 0.97
    doubted = calibrate_image(image, court, min_confidence=1.0)
    assert doubted.status == "uncertain" and not doubted.ok and doubted.has_camera
    assert np.allclose(doubted.camera.homography / doubted.camera.homography[2, 2],
                       result.camera.homography / result.camera.homography[2, 2])


SPORTS = ("soccer", "tennis", "volleyball", "badminton", "basketball")


@pytest.mark.parametrize(("sport", "court_name"), list(itertools.product(SPORTS, SPORTS)))
def test_a_sample_frame_is_trusted_with_its_own_court_only(sport: str, court_name: str) -> None:
    # every sample frame against every court, as a user who picked the wrong one would run it
    image = cv2.imread(str(SAMPLES / f"{sport}_frame.jpg"))
    result = calibrate_image(image, load_court(court_name), check_court=True)
    if court_name == sport:
        assert result.ok and result.confidence > 0.9
    else:
        assert result.status in ("uncertain", "no_court", "no_fit"), result.status
        better = result.better_court
        assert better in ("", sport)  # when another court fits more surely, it is the right one
        if better:
            assert result.checks["other_court_confidence"] > result.confidence


def test_a_sure_camera_is_not_checked_against_the_other_courts() -> None:
    image = cv2.imread(str(SAMPLES / "tennis_frame.jpg"))
    result = calibrate_image(image, load_court("tennis"), check_court=True)
    assert result.ok and result.confidence >= COURT_CHECK_BELOW
    assert "other_court_confidence" not in result.checks


def test_a_court_line_in_view_and_missing_counts_against_the_camera() -> None:
    from dataclasses import replace as replaced

    from fivepoint_sports.frames.line_fit import confirmed_line_share
    from fivepoint_sports.register.model import model_lines

    image = cv2.imread(str(SAMPLES / "tennis_frame.jpg"))
    court = load_court("tennis")
    result = calibrate_image(image, court, keep_debug=True)
    matches, model = result.debug["matches"], model_lines(court)
    camera, shape = result.camera, image.shape[:2]
    assert result.checks["lines_confirmed"] == confirmed_line_share(camera, matches, model,
                                                                    shape) == 1.0
    # one long line's matches taken away: it is in view and no longer confirmed
    lines, counts = np.unique(matches.line_index, return_counts=True)
    gone = lines[np.argmax(counts)]
    keep = matches.line_index != gone
    fewer = replaced(matches, world=matches.world[keep], image=matches.image[keep],
                     normals=matches.normals[keep], line_index=matches.line_index[keep])
    share = confirmed_line_share(camera, fewer, model, shape)
    judged_lines = round(1 / (1 - share))
    assert share < 1.0 and judged_lines >= 4  # one of the lines in view
    assert 0.0 <= result.checks["rival_ratio"] <= 1.5
