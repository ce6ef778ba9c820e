"""Automatic calibration of one frame: court lines, the court model fitted to them, the
off-plane reference point, and Chen's five-point solve over all the points found.

``calibrate_image`` runs, in order: line pixels and lines (:mod:`fivepoint_sports.detect`) on
the playing surface of the frame's most common colour (when that gives no court, of the next
colours; and when none does, the most common again for lines of the other polarity and of
either: dark lines on a light floor where the court model says white,
:func:`.line_polarities`; and last the colour edges of the painted areas the lines bound,
:mod:`.detect.edges`), the court
model's registration and its sub-pixel refinement against the line pixels
(:mod:`fivepoint_sports.register`; where the lines' two families fit no court, other groupings
of them, :data:`ALTERNATIVE_GROUPINGS`; when no surface fits, the first is looked at again:
:data:`MAX_LOOKS`), the keypoints the image confirms, the off-plane points measured where the
ground calibration predicts them (:mod:`fivepoint_sports.detect.references`), and, when one is
found, the five-point solve and a joint refinement over the line samples and the points. Its
result says how it went (``status``) and which method gave the camera (``method``).
"""

from __future__ import annotations

import time
from dataclasses import dataclass, replace
from typing import Any

import cv2
import numpy as np

from ..camera import Camera
from ..courts.loader import other_courts
from ..courts.model import Court
from ..detect.edges import edge_evidence
from ..detect.ellipses import ImageEllipse, detect_ellipses
from ..detect.lines import LOOKS, ImageLine, detect_lines
from ..detect.pixels import EDGE_LINES
from ..detect.references import fit_features, measure_reference_points, smoothed_gray
from ..detect.ridge import LineEvidence, frame_ridge, line_evidence, line_polarities
from ..detect.vanishing import court_families, label_families
from ..errors import DegenerateConfigurationError
from ..register.matching import LineMatches, match_samples, ridge_floor
from ..register.model import ModelLines, large_circles, model_lines
from ..register.scoring import court_on_surface, explained_share, surface_agreement
from ..register.search import Registration, canonical_camera, register_court
from ..solve.covariance import line_sample_variance
from ..solve.from_points import calibrate_points
from ..solve.refine import refine_point_to_line
from .confidence import MIN_CONFIDENCE, judged
from .line_fit import (
    confirmed_keypoints,
    confirmed_line_share,
    fit_lens,
    line_fit_std,
    residual_rms,
)
from .result import FrameResult
from .working_size import at_working_size, to_frame_pixels

#: playing-surface colours tried, most common first (``surface_mask``'s rank): when the first
#: gives no court fit, the next ones are, and the fit with the highest matched fraction is
#: kept. Before the badminton side camera's court, the hall floor in front of it, a dark grey
#: and the court's green (whose mask misses the court's shadowed half) come; the 4th colour,
#: the court's surround, gave every right fit (matched 0.86-0.90; wrong fits 0.35-0.65)
SURFACE_CANDIDATES = 4
#: a fit is trusted when at least this share of the model samples in view found a line pixel
#: (when set, before the search's prescreen: WC14 and its three stability variants, 273 fits:
#: right 0.58-0.99, wrong 0.50-0.53; VNL: right 0.655 or more, eight wrong 0.565-0.611, of
#: which the prescreen later put most right; renders: right 0.86-0.97),
MIN_MATCHED_FRACTION = 0.55
#: a fit matching less than that, but this much, is kept as the frame's camera when no fit
#: matches enough, for its :func:`.confidence` to judge (status ``ok`` or ``uncertain``): on
#: basketball_gasby's EuroLeague frames, thin lines at 640 x 360 leave right fits 0.40-0.55
MIN_SHORT_FRACTION = 0.40
#: and at least this many did
MIN_MATCHED = 40
#: and the court it draws (inside its boundary lines) covers at least this share of the playing
#: surface found: a camera that lays the whole court on a few lines of one side (the far
#: sideline, a rail) explains little of the floor. On the real sets' right fits the share is
#: 0.22 or more (tennis, whose surface is the court's surround; WC14 0.69, Bundesliga 0.65,
#: VNL 0.52, basketball 0.44); the basketball frames' three wrong fits had 0.05-0.08, one of
#: Bundesliga's nine 0.03 (its others, 0.67-0.93, are not told so)
MIN_COURT_COVERAGE = 0.15
#: line detections tried before a frame is given up: when no surface fits with the first, the
#: most common surface is looked at again with the pixel grid scanned in another order
#: (:data:`detect.lines.LOOKS`; the detector's random draw can lose a court line among clutter).
#: On the 560 frames of WC14 and its seven perturbed versions, the first look left 19 unfitted,
#: 8 of them frame 172; the other three looks fit the other 11 (IoU_part 0.85-0.99). On four
#: versions not used to choose them (JPEG q80, noise 2, blur 1 px, gamma 0.9) they fit 10 more
#: frames, IoU_part mean 91.2 -> 94.2 %, one of them wrongly (172 under gamma, matched 0.60, a
#: camera 1.3 m above the pitch; the right fits they gave matched 0.58-0.99). All these frames
#: pass the gate below.
MAX_LOOKS = 4
#: ... if the first look's lines hold at least this share of the surface's line pixels: the
#: frames the other looks fitted hold 0.20-0.37, WC14's own frames 0.14 or more (median 0.35);
#: crops of WC14's crowd 0.01-0.60, those of 27 000 line pixels or more (600-800 ms with the
#: looks) 0.01-0.12
MIN_LINE_SHARE = 0.13
#: ellipses a frame's registration may use: the second is looked for only when the first fits
#: no court (WC14's 172, the centre circle without the halfway line beside the penalty arc: 69
#: -> 70 of 70 frames, IoU_part 94.5 -> 95.9 %; using both always cost 50 ms a frame and moved
#: a frame that fitted, 185, 0.990 -> 0.972)
MAX_ELLIPSES = 2

#: other groupings of a frame's lines into the court's two directions tried where the first fits
#: no court (:func:`_regrouped`): stray lines (a score bug's edge, a three-point arc's chords) can
#: meet one court line at a point that outweighs its own family's, splitting a half-court
#: view's parallel lines (the key's sides) between the two families. On basketball_gasby, two
#: more groupings: 110 -> 112 of 137 frames ``ok`` (EuroLeague 14 -> 16, none wrong), two
#: ``no_fit`` frames ``uncertain`` (one of them right); WC14, VNL, tennis, Bundesliga, the
#: wrong-court rows and the renders unchanged, frame for frame; the EuroLeague frames' mean
#: time 5.0 -> 5.8 s (a frame that fits at once never regroups)
ALTERNATIVE_GROUPINGS = 2

#: an ``ok`` camera less sure than this is checked against the bundled courts of other sizes
#: (``check_court``): on the real sets, the frames calibrated with another sport's court
#: reached 0.50-0.92 where ``ok``, and each frame's own court fitted it more surely than any
#: other (of 45 frames, every 20th of each set, each with 3 other courts); 14 % of the sets'
#: right ``ok`` cameras are less sure than this and pay for the check
COURT_CHECK_BELOW = 0.97

#: candidates scoring within this share of the best are told apart by the court's objects
CLOSE_SCORE = 0.75
#: the error (px, each coordinate) of a measured off-plane point, which weighs it against the
#: line samples in the joint refinement. Measured on WC14: the 39 goal-post tops found in its
#: goal frames lie an RMS 2.4 px (2.7 across a post, 2.1 along it) from where the lines-only
#: cameras put them (their own error included); and with one post of a goal in the joint fit,
#: the other is predicted best (RMS across the post 2.4 px, against 2.7 with no post and 2.8
#: with the post pinned) at about the weight this gives
POINT_ERROR_PX = 2.5
#: a joint camera must reproject each off-plane point within this distance (px): a point with
#: POINT_ERROR_PX in each coordinate lies within it 86 % of the time before the joint fit draws
#: the camera to it; a post found on the board behind it (6-9 px off on WC14) does not ...
MAX_POINT_RESIDUAL_PX = 2.0 * POINT_ERROR_PX
#: ... and the line samples within this factor of the lines-only camera's RMS
LINE_RMS_SLACK = 1.5


def _check_image(image: Any) -> np.ndarray:
    if not isinstance(image, np.ndarray) or image.dtype != np.uint8 or image.ndim not in (2, 3) \
            or (image.ndim == 3 and image.shape[2] != 3) or min(image.shape[:2]) < 32:
        raise ValueError("`image` must be an 8-bit BGR (H, W, 3) or grey (H, W) array of at "
                         f"least 32 x 32 pixels, got {getattr(image, 'shape', type(image))}")
    return image


def calibrate_image(image: np.ndarray, court: Court, principal_point: Any = None, *,
                    model: ModelLines | None = None, find_reference: bool = True,
                    lens: bool = True, keep_debug: bool = False,
                    min_confidence: float = MIN_CONFIDENCE, check_court: bool = False,
                    ) -> FrameResult:
    """Calibrate one frame against ``court``.

    Parameters
    ----------
    image : (H, W, 3) BGR or (H, W) uint8 array
    court : Court
    principal_point : (2,) array_like, optional
        Defaults to the image centre.
    model : ModelLines, optional
        ``model_lines(court)``, to reuse across frames.
    find_reference : bool
        Look for the court's off-plane reference points (default).
    lens : bool
        Fit the lens' radial distortion k1 to the line pixels (:func:`.fit_lens`; default);
        False: a pinhole.
    keep_debug : bool
        Keep the intermediate evidence in ``result.debug`` (for drawing).
    min_confidence : float
        A camera whose :func:`.confidence` is under this is ``uncertain`` (kept, not trusted).
    check_court : bool
        Doubt a camera less sure than :data:`COURT_CHECK_BELOW` when a bundled court of
        another size fits the frame more surely (:func:`_court_checked`: the footage is of
        another sport); the check costs a calibration per such court.

    A frame much smaller or larger than :data:`.WORKING_SIZE` is calibrated resized to it
    (:func:`.working_scale`); the result (camera, points, RMS) is in the frame's own pixels.
    Never raises for an image it cannot calibrate: ``status`` says why.
    """
    image = _check_image(image)
    t0 = time.perf_counter()
    scale = 1.0  # (where the frame cannot even be resized, there is nothing to map back)
    try:
        image, pp, scale = at_working_size(image, principal_point)
        result = judged(_calibrate(image, court, pp, model, _Fit(find_reference, lens),
                                   keep_debug), min_confidence, court)
        if check_court:
            result = _court_checked(result, image, court, pp, lens, min_confidence)
    except (cv2.error, np.linalg.LinAlgError, FloatingPointError) as exc:
        # a numerical dead end in some corner of the search is a failed frame, not a crash
        result = FrameResult("error", debug={"error": f"{type(exc).__name__}: {exc}"})
    if scale != 1.0:
        to_frame_pixels(result, scale, keep_debug)
    result.time_s = time.perf_counter() - t0
    return result


def _court_checked(result: FrameResult, image: np.ndarray, court: Court, pp: np.ndarray,
                   lens: bool, min_confidence: float) -> FrameResult:
    """``result`` (an ``ok`` camera less sure than :data:`COURT_CHECK_BELOW`) made
    ``uncertain`` if the frame fits one of :func:`.other_courts` more surely: the footage is
    of another sport. The best other court's confidence is ``checks["other_court_confidence"]``
    and, where it beat ``result``'s, its name ``better_court``."""
    if not result.ok or result.confidence is None or result.confidence >= COURT_CHECK_BELOW:
        return result
    best, name = 0.0, ""
    for other in other_courts(court):
        fit = judged(_calibrate(image, other, pp, None, _Fit(False, lens, quick=True), False),
                     min_confidence, other)
        if fit.has_camera and fit.confidence is not None and fit.confidence > best:
            best, name = fit.confidence, other.name
    result.checks["other_court_confidence"] = best
    if best > result.confidence:
        result = replace(result, status="uncertain", better_court=name)
    return result


@dataclass(frozen=True)
class _Fit:
    """What a cold fit looks for besides the court's lines; ``quick``: one look only (the
    court's own line polarity on the most common surface colour, the line detector's first
    draw), enough to tell which court a frame shows."""

    find_reference: bool = True
    lens: bool = True
    quick: bool = False


def _calibrate(image: np.ndarray, court: Court, pp: np.ndarray, model: ModelLines | None,
               options: _Fit, keep_debug: bool) -> FrameResult:
    """The frame's lines looked for with the polarity the court says first (bright lines on a
    darker floor for the bundled courts), then, when they give no court, with the other
    polarity and with either (:func:`.line_polarities`) on the most common surface colour
    only, and last as the colour edges of the painted areas (:func:`.edge_evidence`: lines too
    thin or too faint to show as ridges, along a key or a three-point area painted another
    tone). On basketball_gasby's EuroLeague frames, whose thin lines are dark on light wood,
    the other polarity: 7 -> 12 of 40 calibrated, none wrong.

    A fit that matches enough of the court ends the looks even where its confidence is low:
    going on to the most confident of all the looks' fits calibrated one EuroLeague frame more
    but made 24 more of the 122 wrong-court cameras ``ok`` (more looks, more chances for a wrong
    fit to look sure) and the real sets' wrong cameras among the trusted 0.84 -> 1.07 %."""
    model = model or model_lines(court)
    failed = []
    polarities = line_polarities(court)[:1] if options.quick else \
        line_polarities(court) + (EDGE_LINES,)
    for k, polarity in enumerate(polarities):
        fit = _calibrate_polarity(image, court, pp, model, options, keep_debug, polarity,
                                  SURFACE_CANDIDATES if k == 0 and not options.quick else 1)
        if fit.ok:
            return fit
        failed.append(fit)
    short = [fit for fit in failed if fit.has_camera]
    if short:  # no fit matched enough: the best of those that matched less
        return max(short, key=lambda fit: fit.matched_fraction)
    return failed[0]  # why the court's own polarity failed is what a failed frame reports


def _calibrate_polarity(image: np.ndarray, court: Court, pp: np.ndarray, model: ModelLines,
                        options: _Fit, keep_debug: bool, polarity: int,
                        surfaces: int = SURFACE_CANDIDATES) -> FrameResult:
    """:func:`_calibrate` with lines of one ``polarity``: the first ``surfaces`` surface
    colours in turn, then the other looks."""
    if polarity == EDGE_LINES:
        def evidence_of(rank: int) -> LineEvidence:
            return edge_evidence(image, court, rank)
    else:
        ridge = frame_ridge(image, polarity)  # the same for every surface

        def evidence_of(rank: int) -> LineEvidence:
            return line_evidence(image, court, surface_rank=rank, ridge=ridge,
                                 polarity=polarity)
    first_evidence = evidence_of(0)
    first_lines = detect_lines(first_evidence)
    first = result = _calibrate_surface(image, first_evidence, court, pp, model, options,
                                        keep_debug, lines=first_lines)
    short = [first] if first.has_camera else []
    if not result.ok:
        # the most common smooth colour need not be the court's (a hall floor in front of a side
        # camera): the next ones, and the fit that the image confirms best
        fits = []
        for rank in range(1, surfaces):
            evidence = evidence_of(rank)
            if not evidence.field.any():
                break  # no further surface colour
            fit = _calibrate_surface(image, evidence, court, pp, model, options,
                                     keep_debug)
            (fits if fit.ok else short if fit.has_camera else []).append(fit)
        if fits:
            result = max(fits, key=lambda fit: fit.matched_fraction)
    # another look at a court whose line was lost, not at texture (a crowd, a close-up), whose
    # line pixels the lines hardly explain
    share = sum(ln.support for ln in first_lines) / max(int(first_evidence.pixels.sum()), 1)
    looks = min(MAX_LOOKS, len(LOOKS)) if not result.ok and first.status in (
        "no_fit", "uncertain") and share >= MIN_LINE_SHARE and not options.quick else 1
    for look in range(1, looks):
        fit = _calibrate_surface(image, first_evidence, court, pp, model, options,
                                 keep_debug, look)
        if fit.ok:
            result = fit
            break
        if fit.has_camera:
            short.append(fit)
    if not result.ok and short:
        result = max(short, key=lambda fit: fit.matched_fraction)
    return result


def _calibrate_surface(image: np.ndarray, evidence: LineEvidence, court: Court, pp: np.ndarray,
                       model: ModelLines, options: _Fit, keep_debug: bool, look: int = 0,
                       lines: list[ImageLine] | None = None) -> FrameResult:
    """:func:`calibrate_image` on the line evidence of one playing-surface colour, with the
    lines :func:`.detect_lines` finds with ``look`` (``lines``, when already found)."""
    h, w = image.shape[:2]
    debug: dict[str, Any] = {"evidence": evidence, "look": look} if keep_debug else {}

    def done(result: FrameResult) -> FrameResult:
        result.debug = debug
        return result

    if evidence.pixels.sum() < 50:
        return done(FrameResult("no_court"))
    lines = detect_lines(evidence, look=look) if lines is None else lines
    families = court_families(lines, evidence, image)
    if keep_debug:
        debug["lines"] = lines
    circles = bool(large_circles(court))
    ellipses = detect_ellipses(evidence, lines, 1) if circles else []
    if keep_debug:
        debug["ellipses"] = ellipses
    if not families[0] or (not families[1] and not ellipses):
        # one direction of lines alone fixes no court, unless with a circle
        return done(FrameResult("no_court" if len(lines) < 3 else "no_fit"))
    gray = smoothed_gray(image)
    reg, fraction, rival = _registered(evidence, families, court, pp, model, ellipses, gray)
    if (reg is None or fraction < MIN_MATCHED_FRACTION) and ellipses and MAX_ELLIPSES > 1:
        # the first circle may show without the line it needs (the centre circle without the
        # halfway line): the next ones too (a penalty arc on the penalty area's front)
        more = detect_ellipses(evidence, lines, MAX_ELLIPSES, found=ellipses)
        if len(more) > len(ellipses):
            again, fraction_again, rival_again = _registered(evidence, families, court, pp,
                                                             model, more, gray)
            if reg is None or (again is not None and fraction_again > fraction):
                reg, fraction, rival, ellipses = again, fraction_again, rival_again, more
                if keep_debug:
                    debug["ellipses"] = ellipses
    if reg is None:  # stray lines may have drawn the families apart: the other groupings
        reg, fraction, rival = _regrouped(lines, evidence, image, families, court, pp, model,
                                          ellipses, gray, fraction)
    if reg is None:
        return done(FrameResult("no_fit", matched_fraction=fraction))
    floor = ridge_floor(evidence)
    camera, matches = fit_lens(reg.camera, evidence, model, floor) if options.lens else (
        reg.camera, match_samples(reg.camera, evidence, model, 3.0, floor))
    keypoints = confirmed_keypoints(camera, matches, court, (w, h))
    refs: dict[str, tuple[float, float]] = {}
    method = "homography"
    if options.find_reference:
        refs = measure_reference_points(image, evidence, camera, court, gray)
    if refs:
        try:
            joint = _five_point_joint(camera, keypoints, refs, matches, court, pp)
        except (DegenerateConfigurationError, ValueError, np.linalg.LinAlgError):
            joint = None
        joint_matches = None if joint is None else _agrees(joint, camera, matches, refs,
                                                            evidence, model, court, floor)
        if joint_matches is not None:
            camera, method, matches = joint, "five_point", joint_matches
        else:
            refs = {}
    if keep_debug:
        debug["matches"] = matches
    line_px = np.concatenate([ln.pixels for ln in lines] or [np.zeros((0, 2))])
    explained = explained_share(camera, court, np.round(line_px), evidence.shape)
    status = "ok" if fraction >= MIN_MATCHED_FRACTION else "uncertain"  # (short: a fallback)
    checks = {"lines_confirmed": confirmed_line_share(camera, matches, model, evidence.shape),
              "rival_ratio": rival, **_surface_checks(camera, evidence, court)}
    return done(FrameResult(status, camera, method, keypoints, refs, residual_rms(camera, matches),
                            fraction, std=line_fit_std(camera, matches, lens=options.lens),
                            line_polarity=evidence.polarity, explained_fraction=explained,
                            checks=checks))


def _regrouped(lines: list[ImageLine], evidence: LineEvidence, image: np.ndarray,
               families: tuple[list[ImageLine], list[ImageLine]], court: Court, pp: np.ndarray,
               model: ModelLines, ellipses: list[ImageEllipse], gray: np.ndarray,
               fraction: float) -> tuple[Registration | None, float, float]:
    """Where the frame's line ``families`` fit no court, :func:`_registered` with its other
    groupings (:data:`ALTERNATIVE_GROUPINGS`, :func:`.court_families`' ranks), the first that
    fits; (None, ``fraction``, 0) where none does. The lines' family labels are those of the
    grouping that fitted, else of the first."""
    tried = [_grouping(families)]
    for rank in range(1, ALTERNATIVE_GROUPINGS + 1):
        other = court_families(lines, evidence, image, rank)
        grouping = _grouping(other)
        if grouping in tried or not other[0] or (not other[1] and not ellipses):
            continue
        tried.append(grouping)
        reg, fraction_other, rival = _registered(evidence, other, court, pp, model, ellipses,
                                                 gray)
        if reg is not None:
            return reg, fraction_other, rival
    label_families(families, lines)
    return None, fraction, 0.0


def _grouping(families: tuple[list[ImageLine], list[ImageLine]]) -> tuple[tuple[int, ...], ...]:
    """Which lines (their identities) each family holds: two groupings alike fit alike."""
    return tuple(tuple(sorted(id(ln) for ln in fam)) for fam in families)


def _surface_checks(camera: Camera, evidence: LineEvidence, court: Court) -> dict[str, float]:
    """How the camera's court agrees with the playing surface found: the share of the surface
    the court covers (``surface_covered``, :func:`.surface_agreement` without surroundings) and
    the share of the court in view that lies on the surface (``court_on_surface``,
    :func:`.court_on_surface`). Another sport's court, of another size, fits some of a frame's
    lines but not the floor's outline."""
    return {"surface_covered": _surface_covered(camera, evidence, court),
            "court_on_surface": court_on_surface(camera, evidence.field, court)}


def _surface_covered(camera: Camera, evidence: LineEvidence, court: Court) -> float:
    """The share of the playing surface that the camera's court (inside its boundary lines, no
    surroundings) covers: :func:`.surface_agreement` on a grid of 18 rows."""
    return float(surface_agreement(camera.homography[None], evidence, court, grid=18,
                                   margin=0.0)[0])


def _registered(evidence: LineEvidence, families: tuple[list[ImageLine], list[ImageLine]],
                court: Court, pp: np.ndarray, model: ModelLines, ellipses: list[ImageEllipse],
                gray: np.ndarray) -> tuple[Registration | None, float, float]:
    """The best registration (:func:`.register_court`, then :func:`_confirmed_by_objects`) and
    its matched fraction; None if it matches too little of the court in view (under
    :data:`MIN_SHORT_FRACTION`: the caller tells a short fit from a whole) or its court
    covers too little of the playing surface (:data:`MIN_COURT_COVERAGE`); and the best other
    candidate's score over its own (0 without one)."""
    candidates = register_court(evidence, families, court, pp, model, ellipses=ellipses)
    if not candidates:
        return None, 0.0, 0.0
    reg = _confirmed_by_objects(candidates, gray, court) if court.objects else candidates[0]
    other = max((c.score for c in candidates if c is not reg), default=0.0)
    rival = float(np.clip(other / reg.score, 0.0, 1.5)) if reg.score > 0 else 1.5
    matched = len(reg.matches.world)
    fraction = matched / max(reg.matches.in_view, 1)
    if matched < MIN_MATCHED or fraction < MIN_SHORT_FRACTION:
        return None, fraction, rival
    if _surface_covered(reg.camera, evidence, court) < MIN_COURT_COVERAGE:
        return None, fraction, rival
    return reg, fraction, rival


def _confirmed_by_objects(candidates: list[Registration], gray: np.ndarray,
                          court: Court) -> Registration:
    """Among cameras that explain the lines almost equally well (within
    :data:`CLOSE_SCORE`), the one whose predicted goals, posts, nets or boards the image
    shows: a court's lines alone can fit two ways in a narrow view, its objects cannot."""
    best = candidates[0]
    close = [c for c in candidates if c.score >= CLOSE_SCORE * best.score]
    if len(close) < 2:
        return best
    support = [sum(f.support for f in fit_features(gray, c.camera, court)) for c in close]
    return close[int(np.argmax(support))] if max(support) > 0 else best


def _agrees(joint: Camera, lines_only: Camera, lines_matches: LineMatches,
            refs: dict[str, tuple[float, float]], evidence: Any, model: ModelLines, court: Court,
            floor: float) -> LineMatches | None:
    """The joint camera's line matches if it explains both the off-plane points and the lines:
    every point within :data:`MAX_POINT_RESIDUAL_PX` and the line samples about as well as the
    lines-only camera did (with ``lines_matches``); else None (a point measured on the
    wrong edge would pull the camera off the lines)."""
    before = residual_rms(lines_only, lines_matches)
    after_matches = match_samples(joint, evidence, model, 3.0, floor)
    after = residual_rms(joint, after_matches)
    points = joint.project(court.keypoint_array(list(refs)))
    worst = float(np.max(np.linalg.norm(points - np.array(list(refs.values())), axis=1)))
    ok = (worst <= MAX_POINT_RESIDUAL_PX and after <= LINE_RMS_SLACK * before + 0.1
          and len(after_matches.world) >= 0.9 * len(lines_matches.world))
    return after_matches if ok else None


def _five_point_joint(camera: Camera, keypoints: dict[str, tuple[float, float]],
                      refs: dict[str, tuple[float, float]], matches: LineMatches, court: Court,
                      pp: np.ndarray) -> Camera:
    """Chen's five-point solve over the confirmed keypoints and the measured off-plane points
    (undistorted by the lines' lens: the solve is a pinhole's), then one refinement over the
    line samples and those points together, through that lens."""
    names = list(keypoints) + list(refs)
    image_pts = {**keypoints, **refs}
    undistorted = camera.undistort(np.array([image_pts[n] for n in names], float))
    result = calibrate_points(dict(zip(names, map(tuple, undistorted))), court.keypoints, pp,
                              methods=("five_point",))
    cam = canonical_camera(result.camera, court).with_lens(camera.k1, camera.k2)
    ref_world = court.keypoint_array(list(refs))
    ref_image = np.array([refs[n] for n in refs])
    X = np.vstack([matches.world, ref_world, ref_world])
    x = np.vstack([matches.image, ref_image, ref_image])
    normals = np.vstack([matches.normals, np.tile([1.0, 0.0], (len(refs), 1)),
                         np.tile([0.0, 1.0], (len(refs), 1))])
    # the off-plane points carry what the lines cannot (the focal length of a narrow view),
    # each weighed by its error against what one line sample's unit weight stands for (errors
    # shared along a line make that far more than a sample's own noise)
    per_sample = line_sample_variance(camera, matches.world, matches.image, matches.normals,
                                      matches.line_index)
    if per_sample is None:  # (a registration has MIN_MATCHED samples: not seen)
        raise DegenerateConfigurationError("too few line samples to weigh the points against")
    w_point = per_sample / POINT_ERROR_PX ** 2
    weights = np.concatenate([np.ones(len(matches.world)), np.full(2 * len(refs), w_point)])
    # a measured point is no outlier to be down-weighted like a stray line sample
    huber = np.concatenate([np.full(len(matches.world), 1.5), np.full(2 * len(refs), 20.0)])
    return refine_point_to_line(cam, X, x, normals, weights=weights, huber_px=huber)
