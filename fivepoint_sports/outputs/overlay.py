"""The overlay video (``--overlay``): every frame with the court drawn back through its camera
and its status in a corner, for a person to check a whole match at a glance."""

from __future__ import annotations

from pathlib import Path
from types import TracebackType

import cv2
import numpy as np

from ..courts.model import Court
from ..frames.result import CAMERA_STATUSES, FrameRecord
from .drawn_court import court_polylines, draw_court

#: BGR: the court of a calibrated frame, and the corner's text
OVERLAY_COURT_BGR = (0, 255, 0)
STATUS_OK_BGR = (255, 255, 255)
STATUS_FAILED_BGR = (0, 0, 255)


def overlay_frame(image: np.ndarray, record: FrameRecord, court: Court,
                  polylines: list[np.ndarray] | None = None) -> np.ndarray:
    """A copy of ``image`` with the court drawn through the record's camera (where it has one;
    ``polylines`` the court's, :func:`.court_polylines`, where kept across frames) and, top
    left, its file, frame, status and method."""
    out = image.copy() if image.ndim == 3 else cv2.cvtColor(image, cv2.COLOR_GRAY2BGR)
    ok = record.status == "ok" and record.camera is not None
    if record.status in CAMERA_STATUSES and record.camera is not None:  # uncertain ones too
        draw_court(out, record.camera, court, OVERLAY_COURT_BGR,
                   thickness=max(1, round(out.shape[1] / 640)), polylines=polylines)
    text = f"{Path(record.source).name} {record.frame}  {record.status}"
    text += f" ({record.method})" if record.camera is not None and record.method else ""
    text += f" {record.confidence:.2f}" if record.confidence is not None else ""
    scale = out.shape[1] / 1600
    origin = (int(12 * scale) + 4, int(36 * scale) + 4)
    for colour, width in (((0, 0, 0), 4), (STATUS_OK_BGR if ok else STATUS_FAILED_BGR, 1)):
        cv2.putText(out, text, origin, cv2.FONT_HERSHEY_SIMPLEX, scale, colour,
                    max(1, round(width * scale * 1.5)), cv2.LINE_AA)
    return out


class OverlayVideo:
    """The overlay video of a run, as a sink of its records in plan order (codec mp4v, at
    ``fps``): each frame with an image drawn over, at the first frame's size (a later frame of
    another size is resized to it); an input that gave no frame is left out."""

    def __init__(self, path: str | Path, court: Court, fps: float = 25.0) -> None:
        if not fps > 0:
            raise ValueError(f"fps must be > 0, got {fps!r}")
        self.path, self.court, self.fps = Path(path), court, float(fps)
        self._polylines = court_polylines(court)  # drawn on every frame
        self._writer: cv2.VideoWriter | None = None
        self._size: tuple[int, int] | None = None
        self.frames = 0

    def __enter__(self) -> OverlayVideo:
        return self

    def __exit__(self, exc_type: type[BaseException] | None, exc: BaseException | None,
                 tb: TracebackType | None) -> None:
        self.close()

    def close(self) -> None:
        """Finish the file (what was written stays a playable video)."""
        if self._writer is not None:
            self._writer.release()
            self._writer = None

    def write(self, record: FrameRecord, image: np.ndarray | None = None) -> None:
        if image is None or record.error:
            return
        frame = overlay_frame(image, record, self.court, self._polylines)
        if self._writer is None:
            self._size = (frame.shape[1], frame.shape[0])
            self._writer = cv2.VideoWriter(str(self.path), cv2.VideoWriter_fourcc(*"mp4v"),
                                           self.fps, self._size)
            if not self._writer.isOpened():
                self._writer = None
                raise OSError(f"cannot open a video writer for {self.path} (codec mp4v)")
        if (frame.shape[1], frame.shape[0]) != self._size:
            frame = cv2.resize(frame, self._size, interpolation=cv2.INTER_AREA)
        self._writer.write(frame)
        self.frames += 1
