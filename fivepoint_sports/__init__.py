"""fivepoint-sports: sports-broadcast camera calibration from a single frame (Chen 2016).

The public API, flat (``from fivepoint_sports import ...``):

- from points: :func:`solve_five_point` (Chen's closed form), :func:`solve_five_point_batch`,
  :func:`refine` (bundle adjustment), :func:`calibrate_points` (any correspondences, error bars);
- the camera and courts: :class:`Camera`, :func:`load_court`, :func:`list_courts`, :class:`Court`;
- from images: :func:`calibrate_image` (one frame), :class:`Tracker` (a clip's frames in order),
  :func:`iter_cameras` (every frame of images, folders and videos as the CLI calibrates them:
  :class:`FrameRecord` s), :func:`calibrate_inputs` (the same with each frame's image);
- outputs: :func:`read_camera_csv`, :func:`camera_from_row` and :class:`CameraCsvWriter` (the
  CSV of CONVENTIONS.md),
  :class:`Recording` (rerun);
- synthetic broadcasts with their truth: :func:`render_clip`, :func:`render_frame`.

All but the camera and the courts are imported when first used (SciPy, OpenCV, rerun and the
renderer are not loaded by ``import fivepoint_sports``: the command line starts fast).
"""

from __future__ import annotations

import importlib
from importlib.metadata import PackageNotFoundError
from importlib.metadata import version as _package_version
from typing import TYPE_CHECKING, Any

from .camera import Camera, angles_from_rotation, rotation_from_angles
from .courts.loader import list_courts, load_court
from .courts.model import Court
from .errors import CourtFileError, DegenerateConfigurationError

if TYPE_CHECKING:
    from .batch.run import calibrate_inputs, iter_cameras
    from .frames.cold import calibrate_image
    from .frames.result import FrameRecord, FrameResult
    from .frames.tracking import Tracker
    from .outputs.camera_csv import CameraCsvWriter, camera_from_row, read_camera_csv
    from .outputs.recording import Recording
    from .solve.five_point import CameraBatch, solve_five_point, solve_five_point_batch
    from .solve.from_points import CalibrationResult, calibrate_points
    from .solve.refine import refine
    from .synth.clip import render_clip
    from .synth.renderer import render_frame

try:
    __version__ = _package_version("fivepoint-sports")
except PackageNotFoundError:  # run from a checkout that is not installed
    __version__ = "0+unknown"

#: the public names imported on first use, and their modules
_LAZY = {
    "CameraBatch": "solve.five_point",
    "solve_five_point": "solve.five_point",
    "solve_five_point_batch": "solve.five_point",
    "CalibrationResult": "solve.from_points",
    "calibrate_points": "solve.from_points",
    "refine": "solve.refine",
    "calibrate_image": "frames.cold",
    "FrameResult": "frames.result",
    "FrameRecord": "frames.result",
    "Tracker": "frames.tracking",
    "calibrate_inputs": "batch.run",
    "iter_cameras": "batch.run",
    "read_camera_csv": "outputs.camera_csv",
    "camera_from_row": "outputs.camera_csv",
    "CameraCsvWriter": "outputs.camera_csv",
    "Recording": "outputs.recording",
    "render_clip": "synth.clip",
    "render_frame": "synth.renderer",
}


def __getattr__(name: str) -> Any:
    if name in _LAZY:
        value = getattr(importlib.import_module(f".{_LAZY[name]}", __name__), name)
        globals()[name] = value
        return value
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted(__all__)


__all__ = [
    "CalibrationResult",
    "Camera",
    "CameraBatch",
    "CameraCsvWriter",
    "Court",
    "CourtFileError",
    "DegenerateConfigurationError",
    "FrameRecord",
    "FrameResult",
    "Recording",
    "Tracker",
    "__version__",
    "angles_from_rotation",
    "calibrate_image",
    "calibrate_inputs",
    "calibrate_points",
    "camera_from_row",
    "iter_cameras",
    "list_courts",
    "load_court",
    "read_camera_csv",
    "refine",
    "render_clip",
    "render_frame",
    "rotation_from_angles",
    "solve_five_point",
    "solve_five_point_batch",
]
