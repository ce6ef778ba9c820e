"""fivepoint-sports: broadcast camera calibration from court points (Chen 2016)."""

from importlib.metadata import PackageNotFoundError
from importlib.metadata import version as _package_version

from .camera import Camera, angles_from_rotation, rotation_from_angles
from .courts.loader import list_courts, load_court
from .courts.model import Court
from .errors import CourtFileError, DegenerateConfigurationError
from .solve.five_point import CameraBatch, solve_five_point, solve_five_point_batch
from .solve.from_points import CalibrationResult, calibrate_points
from .solve.refine import refine

try:
    __version__ = _package_version("fivepoint-sports")
except PackageNotFoundError:  # run from a checkout that is not installed
    __version__ = "0+unknown"

__all__ = [
    "CalibrationResult",
    "Camera",
    "CameraBatch",
    "Court",
    "CourtFileError",
    "DegenerateConfigurationError",
    "__version__",
    "angles_from_rotation",
    "calibrate_points",
    "list_courts",
    "load_court",
    "refine",
    "rotation_from_angles",
    "solve_five_point",
    "solve_five_point_batch",
]
