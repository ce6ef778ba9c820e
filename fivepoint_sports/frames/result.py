"""What the calibration of one frame gives: :class:`FrameResult` (with the evidence, in this
process) and :class:`FrameRecord` (its CSV row and what the recording needs, as plain picklable
data: what a worker sends back).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np

from ..camera import Camera

if TYPE_CHECKING:  # a batch's frame is only read here: frames does not depend on batch
    from ..batch.sources import Frame

#: the ``method`` of a frame the tracker carried from the frame before (``tracked_fixed``: at
#: its shot's fixed position); any other row's frame was calibrated cold
TRACKED_METHODS = ("tracked", "tracked_fixed")
#: the statuses of a frame with a camera: ``ok``, and ``uncertain``, a camera the tool does not
#: trust (its ``confidence`` under the run's minimum, :mod:`.confidence`); every other status
#: says why a frame has none
CAMERA_STATUSES = ("ok", "uncertain")


@dataclass
class FrameResult:
    """The calibration of one frame.

    ``status`` is ``ok``, ``uncertain`` (a camera not to be trusted) or why there is none
    (``no_court``: no court lines; ``no_fit``: no court model explains them;
    ``bad_image``); ``method`` ``five_point`` (an off-plane point was measured) or
    ``homography`` (ground lines only); ``keypoints`` and ``reference_points`` are the named
    ground and off-plane points found (pixels); ``reproj_rms_px`` the RMS distance of the
    matched line samples (and points) to the image evidence; ``std`` the standard deviations
    of the camera from the line samples (:func:`.line_fit_std`: ``focal_px``, ``cam_x`` ..
    ``cam_z`` in m, ``pan_deg``, ``tilt_deg``, ``roll_deg``), empty when they cannot fix it;
    ``line_polarity`` whether the lines were found brighter (1) or darker (-1) than the floor,
    or of either polarity (0), or seen as the colour edges of painted areas (2)
    (``detect.pixels.BRIGHT_LINES`` / ``DARK_LINES`` / ``EITHER_LINES`` / ``EDGE_LINES``: what
    tracking looks for next); ``explained_fraction`` the share of the
    frame's detected line pixels on and about the court that its projected lines explain
    (:func:`.explained_share`; for a tracked frame, that of its shot's cold start);
    ``confidence`` the probability (0-1) that the camera is right (:func:`.confidence`; None
    without a camera); ``checks`` what a cold fit's self-checks measured: ``lines_confirmed``
    (:func:`.confirmed_line_share`), ``rival_ratio``, the score of the best other camera the
    search found over the chosen one's (0 without one), ``surface_covered``, the share of the
    playing surface its court covers, ``court_on_surface``, the share of its court in view
    that lies on the surface (:func:`.court_on_surface`), and, where the court was checked
    against the other sports' (``calibrate_image(check_court=True)``), ``other_court_confidence``,
    the best of their confidences; ``better_court`` names that court where it beat this one
    (the frame is then ``uncertain``: the footage is likely of that sport).
    """

    status: str
    camera: Camera | None = None
    method: str = ""
    keypoints: dict[str, tuple[float, float]] = field(default_factory=dict)
    reference_points: dict[str, tuple[float, float]] = field(default_factory=dict)
    reproj_rms_px: float | None = None
    matched_fraction: float = 0.0
    time_s: float = 0.0
    debug: dict[str, Any] = field(default_factory=dict, repr=False)
    std: dict[str, float] = field(default_factory=dict)
    line_polarity: int = 1
    explained_fraction: float | None = None
    confidence: float | None = None
    checks: dict[str, float] = field(default_factory=dict)
    better_court: str = ""

    @property
    def ok(self) -> bool:
        return self.status == "ok"

    @property
    def has_camera(self) -> bool:
        """``ok`` or ``uncertain``: a camera, trusted or not."""
        return self.status in CAMERA_STATUSES and self.camera is not None

    @property
    def n_points(self) -> int:
        return len(self.keypoints) + len(self.reference_points)

    @property
    def homography(self) -> np.ndarray | None:
        return None if self.camera is None else self.camera.homography


@dataclass
class FrameRecord:
    """A frame's CSV row and what the other outputs need besides the image, as plain picklable
    data (what a worker sends back). ``error`` is set (``missing``, ``unreadable``, ...) for an
    input that could not be read; ``debug_sheet`` the JPEG of the frame's debug sheet, in a run
    that draws them (:mod:`fivepoint_sports.outputs.debug_sheet`); ``better_court`` the court
    of another sport that fits the frame more surely, where the court check found one."""

    source: str
    frame: int
    time_s: float | None
    status: str
    error: str = ""
    camera: Camera | None = None
    method: str = ""
    reproj_rms_px: float | None = None
    n_points: int = 0
    matched_fraction: float = 0.0
    time_ms: float = 0.0
    keypoints: dict[str, tuple[float, float]] = field(default_factory=dict)
    reference_points: dict[str, tuple[float, float]] = field(default_factory=dict)
    image_size: tuple[int, int] | None = None
    std: dict[str, float] = field(default_factory=dict)
    debug_sheet: bytes | None = field(default=None, repr=False)
    confidence: float | None = None
    better_court: str = ""

    @classmethod
    def of(cls, frame: Frame, result: FrameResult | None) -> FrameRecord:
        """The record of a frame and its calibration (None for an input that gave no image)."""
        if result is None:
            return cls(frame.source, frame.index, frame.time_s, frame.error, frame.error)
        size = None if frame.image is None else (frame.image.shape[1], frame.image.shape[0])
        return cls(frame.source, frame.index, frame.time_s, result.status, "", result.camera,
                   result.method, result.reproj_rms_px, result.n_points,
                   round(result.matched_fraction, 4), round(1e3 * result.time_s, 1),
                   dict(result.keypoints), dict(result.reference_points), size,
                   dict(result.std), confidence=None if result.confidence is None else
                   round(result.confidence, 4),
                   better_court=result.better_court)
