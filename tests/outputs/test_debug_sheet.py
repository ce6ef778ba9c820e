"""The debug sheet's summary line."""

from __future__ import annotations

from fivepoint_sports import Camera
from fivepoint_sports.detect.pixels import DARK_LINES, EDGE_LINES, EITHER_LINES
from fivepoint_sports.frames.result import FrameResult
from fivepoint_sports.outputs.debug_sheet import sheet_title


def test_the_debug_sheet_says_when_the_lines_were_not_bright() -> None:
    camera = Camera.look_at([0.0, -30.0, 10.0], [0.0, 0.0, 0.0], 1000.0, [640.0, 360.0])
    assert "lines" not in sheet_title(FrameResult("ok", camera, "homography"))
    assert sheet_title(FrameResult("ok", camera, "homography", line_polarity=DARK_LINES)
                       ).endswith(" dark lines")
    assert sheet_title(FrameResult("ok", camera, "homography", line_polarity=EITHER_LINES)
                       ).endswith(" lines of either tone")
    assert sheet_title(FrameResult("no_fit")) == "no_fit  points=0"


def test_the_debug_sheet_says_how_sure_the_camera_is() -> None:
    camera = Camera.look_at([0.0, -30.0, 10.0], [0.0, 0.0, 0.0], 1000.0, [640.0, 360.0])
    title = sheet_title(FrameResult("uncertain", camera, "homography", confidence=0.314,
                                    line_polarity=EDGE_LINES))
    assert title.startswith("uncertain homography")
    assert " confidence=0.31 " in title and title.endswith(" lines seen as colour edges")


def test_the_debug_sheet_names_the_court_that_fits_better() -> None:
    camera = Camera.look_at([0.0, -30.0, 10.0], [0.0, 0.0, 0.0], 1000.0, [640.0, 360.0])
    doubted = FrameResult("uncertain", camera, "homography", confidence=0.6,
                          better_court="volleyball")
    assert " confidence=0.60 (volleyball fits better)" in sheet_title(doubted)
    assert "fits better" not in sheet_title(FrameResult("ok", camera, "homography"))
