"""What the calibration of one frame gives: :class:`FrameResult` (with the evidence, in this
process) and :class:`FrameRecord` (its CSV row and what the recording needs, as plain picklable
data: what a worker sends back).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..batch.sources import Frame
from ..camera import Camera


@dataclass
class FrameResult:
    """The calibration of one frame.

    ``status`` is ``ok`` or why not (``no_court``: no court lines; ``no_fit``: no court model
    explains them; ``bad_image``); ``method`` ``five_point`` (an off-plane point was measured) or
    ``homography`` (ground lines only); ``keypoints`` and ``reference_points`` are the named
    ground and off-plane points found (pixels); ``reproj_rms_px`` the RMS distance of the
    matched line samples (and points) to the image evidence; ``std`` the standard deviations
    of the camera from the line samples (:func:`line_fit_std`: ``focal_px``, ``cam_x`` ..
    ``cam_z`` in m, ``pan_deg``, ``tilt_deg``, ``roll_deg``), empty when they cannot fix it.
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

    @property
    def ok(self) -> bool:
        return self.status == "ok"

    @property
    def n_points(self) -> int:
        return len(self.keypoints) + len(self.reference_points)

    @property
    def homography(self) -> np.ndarray | None:
        return None if self.camera is None else self.camera.homography


@dataclass
class FrameRecord:
    """A frame's CSV row as plain, picklable data (what a worker sends back), with what the
    recording needs besides the image. ``error`` is set (``missing``, ``unreadable``, ...)
    for an input that could not be read; ``camera`` is :meth:`Camera.to_dict`."""

    source: str
    frame: int
    time_s: float | None
    status: str
    error: str = ""
    camera: dict[str, Any] | None = None
    method: str = ""
    reproj_rms_px: float | None = None
    n_points: int = 0
    matched_fraction: float = 0.0
    time_ms: float = 0.0
    keypoints: dict[str, tuple[float, float]] = field(default_factory=dict)
    reference_points: dict[str, tuple[float, float]] = field(default_factory=dict)
    image_size: tuple[int, int] | None = None
    std: dict[str, float] = field(default_factory=dict)

    @classmethod
    def of(cls, frame: Frame, result: FrameResult | None) -> FrameRecord:
        if result is None:
            return cls(frame.source, frame.index, frame.time_s, frame.error, frame.error)
        size = None if frame.image is None else (frame.image.shape[1], frame.image.shape[0])
        return cls(frame.source, frame.index, frame.time_s, result.status, "",
                   None if result.camera is None else result.camera.to_dict(), result.method,
                   result.reproj_rms_px, result.n_points, round(result.matched_fraction, 4),
                   round(1e3 * result.time_s, 1), dict(result.keypoints),
                   dict(result.reference_points), size, dict(result.std))

    def camera_object(self) -> Camera | None:
        """The camera, bit for bit the one calibrated."""
        d = self.camera
        if d is None:
            return None
        return Camera.trusted(d["focal_px"], np.array(d["R"], dtype=float),
                              np.array(d["centre"], dtype=float),
                              np.array(d["principal_point"], dtype=float))

    def result(self) -> FrameResult:
        """A FrameResult without the debug evidence, e.g. for the recording."""
        return FrameResult(self.status, self.camera_object(), self.method, dict(self.keypoints),
                           dict(self.reference_points), self.reproj_rms_px,
                           self.matched_fraction, self.time_ms / 1e3, std=dict(self.std))

    def csv_fields(self) -> dict[str, Any]:
        """Keyword arguments of :meth:`CameraCsvWriter.write
        <fivepoint_sports.outputs.camera_csv.CameraCsvWriter.write>` (extra columns ``method``,
        ``matched_fraction``, ``time_ms`` and the :data:`STD_COLUMNS`)."""
        if self.error:
            return {"source": self.source, "frame": self.frame, "status": self.error}
        return {"source": self.source, "frame": self.frame, "time_s": self.time_s,
                "status": self.status, "camera": self.camera_object(),
                "reproj_rms_px": self.reproj_rms_px, "n_points": self.n_points,
                "method": self.method, "matched_fraction": self.matched_fraction,
                "time_ms": self.time_ms, **{f"std_{k}": v for k, v in self.std.items()}}
