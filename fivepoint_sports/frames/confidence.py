"""How far to trust a frame's camera: ``confidence``, the probability that it is right, and the
status it gives (``ok`` at :data:`MIN_CONFIDENCE` or more, else ``uncertain``: the camera is
kept in the row, not thrown away).

The probability is a logistic function of six things a cold fit knows of itself: the share of
the court's samples in view that found a line (``matched_fraction``), the share of the frame's
line pixels on and about the court that the court explains (``explained_fraction``), how well
the lines fix the focal length (its standard deviation over itself, on a log scale), how
close the search's best other camera came (``checks["rival_ratio"]``: its score over the
chosen one's, 1.5 at most, and 1.5 where the chosen one's is not positive), and how the court
agrees with the outline of the playing surface found: the share of the surface it covers
(``checks["surface_covered"]``) and the share of the court in view that lies on it
(``checks["court_on_surface"]``; another sport's court, of another size, fits some of a
frame's lines but not the floor). It was fitted on the real sets of ``../shared/data`` (WC14,
VNL, tennis, Bundesliga, basketball_gasby, and their frames calibrated with other sports'
courts: 967 cameras, 130 of them wrong), with the fits that match as little as
:data:`.MIN_SHORT_FRACTION` kept; see :data:`CONFIDENCE_WEIGHTS` for what it gives and, left
out set by set, how it carries over. Besides, a camera no broadcast could have is never trusted,
however well its court fits the lines (:func:`plausible_position`): its lens under
:data:`MIN_CAMERA_HEIGHT_M`, or standing where the players run (over the court or its free zone,
lower than :data:`OVERHEAD_MIN_M`).
"""

from __future__ import annotations

import math
from dataclasses import replace

from ..camera import Camera
from ..courts.model import Court
from .result import FrameResult

#: a camera less likely than this to be right is ``uncertain`` (``--min-confidence``)
MIN_CONFIDENCE = 0.5

#: the logistic's weights of (matched fraction, explained share, ln(std_focal / focal), rival
#: ratio, surface covered, court on the surface) and its constant, fitted by maximum likelihood
#: (``benchmarks/real_data.py``'s per-frame rows at e3f7f20 with the two surface checks, the
#: cameras under MIN_CAMERA_HEIGHT_M left out). At 0.5, against the four-input weights before
#: (11.98, 5.61, -1.06, -1.58, -12.68), as the benchmark measured them: the real sets' wrong
#: cameras among the trusted 7 of 835 -> 7 of 832 (0.84 %; tennis 2 -> 1, VNL 1 -> 2, one at
#: 0.50), right cameras made uncertain 9 -> 12 (dfl 0 -> 2, basketball 9 -> 10), frames given
#: another sport's court and trusted 31 -> 16 of 122. Each set left out of the fit and judged by
#: the others' fit: 6 of 819 wrong trusted (0.73 %), 24 right made uncertain (dfl 4, basketball
#: 20), 27 wrong-court cameras trusted (35 with the four inputs alone, refitted the same way)
CONFIDENCE_WEIGHTS = (14.83, 7.51, -0.78, -1.12, 5.81, 4.57, -24.03)
#: the surface checks taken where a camera was computed without them: the real sets' right
#: cameras' medians
TYPICAL_SURFACE_COVERED = 0.78
TYPICAL_COURT_ON_SURFACE = 1.0
#: a camera lower than this (m, its centre above the court plane) is implausible: a broadcast
#: camera stands on a tripod, a shoulder or a rail, and one lower sees the court at a grazing
#: angle. The real sets' right cameras stand 2.7 m high or more (basketball_gasby's courtside
#: camera; WC14 12 m, tennis 4.7 m); of the cameras fitted with another sport's court, 4 of the
#: 36 that reached ``ok`` stood 0.5-0.8 m high (a tennis court laid on a pitch's lines, a
#: badminton court on a tennis court's)
MIN_CAMERA_HEIGHT_M = 1.0
#: a camera over the playing area or its free zone (``Court.free_zone``, where the rulebook lets
#: nothing stand during play) hangs from the roof or a cable rig, above the clear height the
#: indoor rulebooks keep over the court (FIVB Rule 1.1: 7 m): one lower stands where the players
#: run. Of the real sets' frames fitted with another sport's court, 5 of the 16 cameras that
#: reached ``ok`` stood so (a badminton court laid on a volleyball court's lines puts the camera
#: 0.4-1.3 m beyond its sidelines, 6 m up; a tennis court on a pitch's, 1.5 m beyond, 2 m up);
#: no right camera did (the nearest, 2.6 m beyond a basketball sideline, 2.8 m up)
OVERHEAD_MIN_M = 7.0
#: the rival ratio taken where the search kept none (a camera computed elsewhere)
NO_RIVAL = 0.0
#: the focal length's relative standard deviation taken where the lines give none (they do
#: not fix it): as large as the focal length itself (as the fit took it)
UNFIXED_FOCAL_STD = 1.0


def confidence(matched_fraction: float, explained_fraction: float | None,
               focal_std_rel: float | None, rival_ratio: float = NO_RIVAL,
               surface_covered: float = TYPICAL_SURFACE_COVERED,
               court_on_surface: float = TYPICAL_COURT_ON_SURFACE) -> float:
    """The probability (0-1) that a camera fitted so is right (see :data:`CONFIDENCE_WEIGHTS`);
    an unknown explained share counts as a half, an unknown focal error as
    :data:`UNFIXED_FOCAL_STD`."""
    explained = 0.5 if explained_fraction is None or not math.isfinite(explained_fraction) \
        else explained_fraction
    rel = focal_std_rel if focal_std_rel is not None and math.isfinite(focal_std_rel) \
        and focal_std_rel > 0 else UNFIXED_FOCAL_STD
    wm, we, wf, wr, ws, wc, w0 = CONFIDENCE_WEIGHTS
    z = wm * matched_fraction + we * explained + wf * math.log(rel) + wr * rival_ratio \
        + ws * surface_covered + wc * court_on_surface + w0
    return 1.0 / (1.0 + math.exp(-z)) if z > -50 else 0.0


def plausible_position(camera: Camera, court: Court | None = None) -> bool:
    """Whether a broadcast camera could stand where ``camera`` does: its centre at least
    :data:`MIN_CAMERA_HEIGHT_M` above the court plane and, over ``court``'s playing area grown
    by its free zone, at least :data:`OVERHEAD_MIN_M`."""
    x, y, z = (float(v) for v in camera.centre)
    if z < MIN_CAMERA_HEIGHT_M:
        return False
    if court is None or z >= OVERHEAD_MIN_M:
        return True
    return abs(x) >= court.half_length + court.free_zone or \
        abs(y) >= court.half_width + court.free_zone


def judged(result: FrameResult, min_confidence: float = MIN_CONFIDENCE,
           court: Court | None = None) -> FrameResult:
    """The result with its camera's :func:`confidence` and the status that gives: ``ok`` at
    ``min_confidence`` or more, else ``uncertain``; a result without a camera as it is. A
    camera no broadcast could have (:func:`plausible_position`, on ``court`` when given) has
    confidence 0."""
    if not result.has_camera:
        return result
    focal_std = result.std.get("focal_px")
    p = confidence(result.matched_fraction, result.explained_fraction,
                   None if focal_std is None else focal_std / result.camera.focal_px,
                   result.checks.get("rival_ratio", NO_RIVAL),
                   result.checks.get("surface_covered", TYPICAL_SURFACE_COVERED),
                   result.checks.get("court_on_surface", TYPICAL_COURT_ON_SURFACE))
    if not plausible_position(result.camera, court):
        p = 0.0
    return replace(result, confidence=p, status="ok" if p >= min_confidence else "uncertain")
