"""Frame-to-frame tracking of a broadcast camera.

After a calibrated frame, the next is solved from the previous camera: the court's lines are
projected, the image is searched along their normals for the line's bright ridge (a 1-D profile
test, no full-frame detector), and the camera is refined on those point-to-line distances. A shot
cut (the picture changes at once) or a lost track (too few lines found) sends the next frame back
to the cold detector. A broadcast main camera stands still and only pans, tilts and zooms: once
a shot's cameras agree on the position, it is fixed at their median and each frame refines only
the rotation and the focal length, which removes the depth-focal trade-off from every frame.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

import cv2
import numpy as np

from ..camera import Camera
from ..courts.model import Court
from ..detect.pixels import BRIGHT_LINES, EDGE_LINES, EITHER_LINES, oriented
from ..errors import DegenerateConfigurationError
from ..register.matching import LineMatches, across, profile_peaks, project_samples
from ..register.model import ModelLines, model_lines
from ..solve.refine import LensPrior, refine_point_to_line
from .cold import calibrate_image
from .confidence import MIN_CONFIDENCE
from .line_fit import confirmed_keypoints, lens_prior, line_fit_std, residual_rms
from .result import TRACKED_METHODS, FrameResult
from .working_size import at_working_size, to_frame_pixels, to_working_size

#: searches (px) of the tracking refinement, wide to narrow
TRACK_SCHEDULE = (10.0, 5.0, 3.0)
#: Levenberg-Marquardt iterations at each search of the schedule but the last, and at the last
TRACK_ITERATIONS = (3, 6)
#: a profile's ridge must stand this many grey levels above its sides
MIN_PROFILE_CONTRAST = 6.0
#: a track is lost when fewer than this share of the samples in view find their line
MIN_TRACK_FRACTION = 0.4
#: ... or fewer than this share of what the shot's frames found (the median of its last
#: :data:`SHOT_MEMORY` frames, the cold start's own measured the tracker's way): a view that
#: changed without a cut the thumbnails see (one still of a pitch after another, a cut to a
#: camera alike) explains the frame worse than its shot did
MIN_SHOT_SHARE = 0.8
SHOT_MEMORY = 10
#: a cut: the mean absolute difference of two small grey thumbnails above this (grey levels)
CUT_THRESHOLD = 16.0
#: every this many tracked frames the detector looks again: a track started on a wrong fit, or
#: carried over a cut too alike to see, is replaced by a fresh detection that explains the lines
#: better
RECHECK_EVERY = 25
#: frames of a shot that must agree before the position is fixed, and how well (m, relative to
#: the distance to the court centre)
FIX_AFTER_FRAMES = 15
FIX_SPREAD = 0.01
#: a shot's lens is shared while its zoom holds; once the focal length has moved this share
#: from the frame that last fitted k1, the next frame fits it again, under a prior about the
#: shot's k1 that moves the frame's corner by :data:`TRACK_LENS_CORNER_PX` (px)
LENS_REFIT_ZOOM = 0.05
TRACK_LENS_CORNER_PX = 10.0


def _thumbnail(gray: np.ndarray) -> np.ndarray:
    return cv2.resize(gray, (64, 36), interpolation=cv2.INTER_AREA).astype(np.float32)


def _working_gray(image: np.ndarray, principal_point: np.ndarray | None = None
                  ) -> tuple[np.ndarray, np.ndarray, float]:
    """The frame's float32 grey levels at the working size (:func:`.at_working_size`), its
    principal point there and the scale: the grey frame resized (a third of the colour
    frame's resizing, 6 of 10 ms a 1080p frame)."""
    gray = image if image.ndim == 2 else cv2.cvtColor(image, cv2.COLOR_BGR2GRAY)
    gray, pp, scale = at_working_size(gray, principal_point)
    return gray.astype(np.float32), pp, scale


def shot_thumbnail(image: np.ndarray) -> np.ndarray:
    """The thumbnail of a frame that the cut test compares (:func:`is_cut`), as
    :meth:`Tracker.step` makes it: grey, at the working size, 64 x 36."""
    return _thumbnail(_working_gray(image)[0])


def _k1_std(std: dict[str, float]) -> dict[str, float]:
    """The lens' part of a fit's error bars (``k1``; empty where it has none)."""
    return {"k1": std["k1"]} if "k1" in std else {}


def is_cut(previous: np.ndarray | None, current: np.ndarray) -> bool:
    """A shot cut between two thumbnails (the picture changes at once)."""
    return previous is None or float(np.mean(np.abs(previous - current))) > CUT_THRESHOLD


def match_profiles(camera: Camera, gray: np.ndarray, model: ModelLines, search_px: float,
                   polarity: int = BRIGHT_LINES) -> LineMatches:
    """Model samples projected with ``camera``, each matched to the brightest thin ridge along
    its normal within ``search_px``: the grey profile's response ``g(o) - (g(o - 3) + g(o + 3))
    / 2`` (``gray`` oriented to the lines' ``polarity``; its magnitude for
    :data:`.EITHER_LINES`), or, for lines seen as edges (:data:`.EDGE_LINES`), the steepest
    step ``|g(o + 1) - g(o - 1)|``, so that no full-frame detector is needed."""
    inner = int(math.ceil(search_px))
    idx, uv, normal = project_samples(camera, model, gray.shape, inner + 3)
    prof = across(gray, uv, normal, inner + 3)
    if polarity == EDGE_LINES:
        response = np.abs(prof[:, 4:-2] - prof[:, 2:-4])
    else:
        response = prof[:, 3:-3] - 0.5 * (prof[:, :-6] + prof[:, 6:])  # offsets -inner..inner
    if polarity == EITHER_LINES:
        response = np.abs(response)
    offset, peak, interior = profile_peaks(response)
    ok = interior & (peak >= MIN_PROFILE_CONTRAST)
    found = uv + offset[:, None] * normal
    return LineMatches(model.samples[idx[ok]], found[ok], normal[ok], model.line_index[idx[ok]],
                       int(len(idx)))


def track_frame(camera: Camera, gray: np.ndarray, model: ModelLines,
                fixed_centre: np.ndarray | None = None, polarity: int = BRIGHT_LINES,
                lens: LensPrior | None = None) -> tuple[Camera, LineMatches]:
    """The camera of this frame from the previous one: match, refine, narrow the search (lines
    of that ``polarity`` in ``gray`` oriented to it: :func:`match_profiles`). The lens stays
    the previous camera's unless ``lens`` frees k1 under that prior (freed on every frame, k1
    trades with the focal length: 0.25 % median focal error on pinhole renders against
    0.11 %)."""
    for search in TRACK_SCHEDULE:
        matches = match_profiles(camera, gray, model, search, polarity)
        if len(matches.world) < 12:
            break
        start = camera if fixed_centre is None else Camera(
            camera.focal_px, camera.R, fixed_centre, camera.principal_point, k1=camera.k1,
            k2=camera.k2)
        camera = refine_point_to_line(start, matches.world, matches.image, matches.normals,
                                      huber_px=1.5, max_iterations=TRACK_ITERATIONS[
                                          search == TRACK_SCHEDULE[-1]],
                                      fix_centre=fixed_centre is not None, lens=lens)
    return camera, match_profiles(camera, gray, model, TRACK_SCHEDULE[-1], polarity)


@dataclass
class Tracker:
    """Calibrates the frames of one clip in order, tracking between cold detections.

    ``step(image)`` returns the frame's :class:`.FrameResult`; its ``method`` says how:
    ``five_point`` / ``homography`` (cold), ``tracked`` or ``tracked_fixed`` (the shot's fixed
    position). ``shot`` counts the cuts seen. A shot's lens is its cold start's while the zoom
    holds and is fitted again as the zoom moves (:data:`LENS_REFIT_ZOOM`; ``lens`` False: a
    pinhole, no k1 fitted). A shot starts from a cold fit whose confidence reaches
    ``min_confidence`` (an ``ok`` one), and its tracked frames carry that confidence;
    ``check_court``: cold fits are checked against the other courts (:func:`.calibrate_image`).
    """

    court: Court
    principal_point: np.ndarray | None = None
    fix_position: bool = True
    model: ModelLines | None = None
    lens: bool = True
    min_confidence: float = MIN_CONFIDENCE
    check_court: bool = False
    shot: int = 0
    _camera: Camera | None = field(default=None, repr=False)
    _thumb: np.ndarray | None = field(default=None, repr=False)
    _centres: list[np.ndarray] = field(default_factory=list, repr=False)
    _fixed: np.ndarray | None = field(default=None, repr=False)
    _since_check: int = field(default=0, repr=False)
    _pp: np.ndarray | None = field(default=None, repr=False)  # at the working size
    _polarity: int = field(default=BRIGHT_LINES, repr=False)  # of the shot's lines
    _fractions: list[float] = field(default_factory=list, repr=False)  # the shot's, in order
    _explained: float | None = field(default=None, repr=False)  # the cold start's
    _confidence: float | None = field(default=None, repr=False)  # the cold start's
    _lens_std: dict[str, float] = field(default_factory=dict, repr=False)  # of the last fit
    _lens_focal: float = field(default=0.0, repr=False)  # the focal length k1 was fitted at

    def __post_init__(self) -> None:
        self.model = self.model or model_lines(self.court)

    def step(self, image: np.ndarray) -> FrameResult:
        t0 = time.perf_counter()
        # tracked at the size the cold detector works at (its search distances are pixels); the
        # colour frame is resized only for a cold detection
        gray, self._pp, scale = _working_gray(image, self.principal_point)

        def colour() -> np.ndarray:  # (a step detects cold at most once: made when it does)
            return image if scale == 1.0 else to_working_size(image, scale)

        thumb = _thumbnail(gray)
        cut = is_cut(self._thumb, thumb)
        self._thumb = thumb
        if cut and self._thumb is not None:
            self.shot += 1 if self._camera is not None else 0
            self._reset()
        result = None
        if self._camera is not None:
            # the lines as the cold fit found them
            result = self._track(oriented(gray, self._polarity), gray.shape[1], gray.shape[0])
            self._since_check += 1
            if result is not None and self._since_check >= RECHECK_EVERY:
                result = self._recheck(colour(), gray, result)
        if result is None:
            self._reset()
            result = self._cold(colour(), gray)
        if scale != 1.0:
            to_frame_pixels(result, scale)
        result.time_s = time.perf_counter() - t0
        return result

    def _cold(self, image: np.ndarray, gray: np.ndarray) -> FrameResult:
        result = calibrate_image(image, self.court, self._pp, model=self.model, lens=self.lens,
                                 min_confidence=self.min_confidence,
                                 check_court=self.check_court)
        self._since_check = 0
        if result.ok:
            self._start(result, gray)
        return result

    def _start(self, cold: FrameResult, gray: np.ndarray) -> None:
        """Track from the cold fit ``cold`` of the frame of grey image ``gray``: what the shot's
        frames must explain is first what this fit explains, matched the tracker's way."""
        self._camera, self._centres = cold.camera, [cold.camera.centre]
        self._polarity = cold.line_polarity
        matches = match_profiles(cold.camera, oriented(gray, self._polarity), self.model,
                                 TRACK_SCHEDULE[-1], self._polarity)
        self._fractions = [len(matches.world) / max(matches.in_view, 1)]
        self._explained = cold.explained_fraction
        self._confidence = cold.confidence
        self._lens_std = _k1_std(cold.std)
        self._lens_focal = cold.camera.focal_px

    def _recheck(self, image: np.ndarray, gray: np.ndarray, tracked: FrameResult) -> FrameResult:
        """Detect afresh; keep the track unless the detection explains the lines clearly better
        (then the track restarts from it)."""
        cold = calibrate_image(image, self.court, self._pp, model=self.model, lens=self.lens,
                               min_confidence=self.min_confidence,
                               check_court=self.check_court)
        self._since_check = 0
        if cold.ok and cold.matched_fraction > tracked.matched_fraction + 0.1:
            self._reset()
            self._start(cold, gray)
            return cold
        return tracked

    def _reset(self) -> None:
        self._camera, self._centres, self._fixed, self._fractions = None, [], None, []

    def _track(self, gray: np.ndarray, w: int, h: int) -> FrameResult | None:
        prior = None
        if self.lens and abs(self._camera.focal_px / self._lens_focal - 1) > LENS_REFIT_ZOOM:
            prior = lens_prior(self._camera, gray.shape, self._camera.k1, TRACK_LENS_CORNER_PX)
        try:
            cam, matches = track_frame(self._camera, gray, self.model, self._fixed,
                                       self._polarity, prior)
        except (DegenerateConfigurationError, ValueError, np.linalg.LinAlgError, cv2.error):
            return None
        fraction = len(matches.world) / max(matches.in_view, 1)
        shot = float(np.median(self._fractions[-SHOT_MEMORY:])) if self._fractions else 0.0
        if len(matches.world) < 30 or fraction < max(MIN_TRACK_FRACTION, MIN_SHOT_SHARE * shot):
            return None
        self._camera = cam
        self._fractions.append(fraction)
        if prior is not None:
            self._lens_focal = cam.focal_px
            self._lens_std = _k1_std(line_fit_std(cam, matches, lens=True))
        method = TRACKED_METHODS[0] if self._fixed is None else TRACKED_METHODS[1]
        if self.fix_position and self._fixed is None:
            self._centres.append(cam.centre)
            if len(self._centres) >= FIX_AFTER_FRAMES:
                C = np.array(self._centres[-FIX_AFTER_FRAMES:])
                centre = np.median(C, axis=0)
                spread = float(np.max(np.linalg.norm(C - centre, axis=1)))
                if spread <= FIX_SPREAD * max(np.linalg.norm(centre), 1.0):
                    self._fixed = centre
        rms = residual_rms(cam, matches)
        keypoints = confirmed_keypoints(cam, matches, self.court, (w, h))
        # a fixed centre is itself an estimate: the error bars are those of the frame's own
        # fit, the centre free
        return FrameResult("ok", cam, method, keypoints, {}, rms, fraction,
                           std={**line_fit_std(cam, matches), **self._lens_std},
                           line_polarity=self._polarity,
                           explained_fraction=self._explained, confidence=self._confidence)
