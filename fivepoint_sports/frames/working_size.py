"""The frame size the detector's pixel scales were set at, and the mapping of a frame (and its
result) to and from it.
"""

from __future__ import annotations

import math
from typing import Any

import cv2
import numpy as np

from ..camera import resized_pixels, resized_points
from .result import FrameResult

#: the frame size (px) the pixel scales of the detector and the search (ridge widths, match,
#: support and merge distances, segment lengths) were set at. A frame whose diagonal is more
#: than :data:`WORKING_RANGE` times shorter or longer is resized to this one's diagonal
#: (INTER_AREA down, INTER_CUBIC up) and its camera mapped back. WC14 (IoU_part mean, 94.5 %
#: at 1280 x 720) resized to 640 x 360: 76.7 -> 92.8 %; to 960 x 540: 89.3 -> 94.4 %; to
#: 1024 x 576: 92.6 -> 93.6 %; to 1920 x 1080: 93.6 -> 94.3 % in half the time. This assumes
#: lines as wide as in a frame resized from a broadcast (a 640 x 360 frame drawn with 3 px
#: lines loses by the resizing)
WORKING_SIZE = (1280, 720)
#: ... frames within this factor of it are calibrated as they are: resampling gains nothing
#: there (WC14 at 1536 x 864: 94.8 % as it is, 94.4 % resized; VNL's 1138 x 640: mean point
#: error 2.52 px as it is, 3.39 px resized)
WORKING_RANGE = 1.2


def frame_principal_point(shape: tuple[int, ...], principal_point: Any = None) -> np.ndarray:
    """``principal_point`` as an array, or the centre of a frame of this shape by default."""
    h, w = shape[:2]
    return np.array([w / 2.0, h / 2.0]) if principal_point is None \
        else np.asarray(principal_point, dtype=float)


def working_scale(shape: tuple[int, ...]) -> float:
    """The factor a frame of this shape is resized by to be calibrated: to the diagonal of
    :data:`WORKING_SIZE`, unless within :data:`WORKING_RANGE` of it, or unless that would leave
    a side under 32 px (then 1)."""
    h, w = shape[:2]
    scale = math.hypot(*WORKING_SIZE) / math.hypot(w, h)
    if 1.0 / WORKING_RANGE <= scale <= WORKING_RANGE or min(h, w) * scale < 32:
        return 1.0
    return scale


def to_working_size(image: np.ndarray, scale: float) -> np.ndarray:
    """The frame resized by ``scale`` (INTER_AREA down, INTER_CUBIC up)."""
    return cv2.resize(image, None, fx=scale, fy=scale,
                      interpolation=cv2.INTER_AREA if scale < 1 else cv2.INTER_CUBIC)


def at_working_size(image: np.ndarray, principal_point: Any = None,
                    ) -> tuple[np.ndarray, np.ndarray, float]:
    """The frame as it is calibrated: resized to the working size where it must be
    (:func:`working_scale`), with its principal point there (default: the frame's centre, which
    maps to the resized frame's centre) and the scale (1: as it is). :func:`to_frame_pixels`
    maps its result back."""
    scale = working_scale(image.shape)
    pp = resized_pixels(frame_principal_point(image.shape, principal_point), scale)
    return (image if scale == 1.0 else to_working_size(image, scale)), pp, scale


def to_frame_pixels(result: FrameResult, scale: float, keep_debug: bool = False) -> None:
    """``result`` of a frame resized by ``scale`` mapped back to the frame's pixels (in place);
    with ``keep_debug`` its ``debug`` stays at the working size, with the scale to draw it at."""
    back = 1.0 / scale
    if result.camera is not None:
        result.camera = result.camera.resized(back)
    result.keypoints = resized_points(result.keypoints, back)
    result.reference_points = resized_points(result.reference_points, back)
    if result.reproj_rms_px is not None:
        result.reproj_rms_px *= back
    if "focal_px" in result.std:
        result.std = {**result.std, "focal_px": result.std["focal_px"] * back}
    if keep_debug:
        result.debug["working_scale"] = scale
