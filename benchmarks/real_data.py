"""Automatic single-frame calibration on real broadcast frames and on the project's own renders.

What it measures (one table; every figure printed beside its target)
--------------------------------------------------------------------
* **WorldCup 2014** (``../shared/data/wc14``, 70 frames, 1280 x 720; Homayounfar et al. 2017):
  completeness (status ``ok`` / all frames); IoU_part and IoU_whole
  (``fivepoint_sports.lab.evaluation``, on the dataset's 115 x 74 yd template), mean and median,
  over the calibrated frames and with failures counted as 0 (the literature's figures count every
  frame: the targets are checked on those); focal error (median and mean relative) against the
  derived cameras with ``fit_rms_px < 3``; the same split by frames with and without a goal in view.
  A goal is *in view* when its two post feet (through the GT homography) and its two post tops
  (2.44 m, through the derived camera) all project inside the image; goal lines at the
  template's +-57.5 yd, posts at +-3.66 m. A row checks the derived cameras in 3-D: how far
  they put the post tops that our five-point frames measured (RMS px, beside our cameras').
* **VNL volleyball** (``../shared/data/volleyball_vnl``, 206 frames, 1138 x 640 grey-scale):
  completeness, and the pixel error of the four annotated points (the attack lines crossing the
  sidelines): our camera (or, without one, our homography) projects the dataset's
  ``court_points_m`` at Z = 0; median, 90th percentile and mean over all annotated points
  (visibility 1 and 2); the wrong frames: ok, with a median point error over 1 % of the image
  diagonal.
* **Tennis broadcasts** (``tennis_real``, 260 stills of 163 clips, 1280 x 720 or 1920 x 1080)
  and **Bundesliga** (``soccer_dfl``, 196 stills, 1138 x 640): the same figures over their
  named court points (up to 14 and 26 a frame), without targets.
* **Basketball** (``basketball_gasby``, 137 frames of EuroLeague and Israeli-league broadcasts,
  640 x 360 and 1280 x 720): completeness; the IoU in the image of the annotated court region
  against the court our camera draws (inside its boundary lines), over the calibrated frames
  and with failures counted 0, and of the paint, the three-point areas and the centre circle;
  the wrong frames (ok with a court IoU under 0.7); also split into the EuroLeague frames and
  the rest.
* **Renders** (``fivepoint_sports.synth.clip.render_clip``, one short clip per sport with a fixed
  seed, or one per seed of ``--render-seeds`` pooled, 1280 x 720, in a temporary folder):
  completeness, keypoint error (the named keypoints we report against the visible truth points,
  median px), reprojection error (our camera projecting every visible truth point, median px),
  focal (median relative), position (median m) and rotation (median deg) errors against the true
  camera.
* **Hard floors**: the same for the indoor sports rendered with the hard cases of real indoor
  floors (``render_clip(hard=True)``: two tones of wood, a saturated out-of-bounds band, a logo
  across the centre line, another sport's lines in another colour, the lights mirrored in the
  floor); ``--skip hard-floors`` leaves them out.
* **Stability** on WC14: the same frames re-encoded (JPEG quality 95), with Gaussian noise of
  one grey level, and 3 % brighter (:data:`PERTURBATIONS`): IoU_part mean (failures 0) and the
  number of frames whose IoU_part moved by more than 0.05. No viewer sees these changes; a
  calibration they move was decided on a knife's edge, and the spread is an honest error bar on
  the WC14 figures (``--skip wc14-stability`` leaves it out: three more WC14 runs).
* **Resolution** on WC14: the frames resized to 640 x 360, 960 x 540 and 1920 x 1080
  (:data:`RESOLUTIONS`), each camera mapped back to 1280 x 720 (``Camera.resized``) and scored as
  above: IoU_part mean (failures 0) and median time (``--skip wc14-resolution``: three more runs).
* **Batch** on WC14: the frames as a user passes a batch of stills, through ``fivepoint
  calibrate`` with tracking on and with ``--no-track`` (:func:`run_wc14_batch`): tracking must
  change no frame, since consecutive stills look alike and no cut need show between them
  (``--skip wc14-batch``: two more runs).
* **Wrong court**: every 20th frame of each real set calibrated with courts of other sports
  (:data:`WRONG_COURTS`): how many come back ``ok`` (the target: none; ``--skip wrong-court``).
  The per-frame CSV gives each fit's matched and explained fractions, the self-checks' inputs.
* **Confidence**: over the real sets' frames with a camera (``ok`` and ``uncertain``, each
  judged right or wrong by its set's measure), the share right per bin of the ``confidence``
  column, the wrong frames among those at ``MIN_CONFIDENCE`` or more (target: at most 1 %),
  the right ones made uncertain, and the wrong-court cameras that reach it. The per-frame CSV
  has each frame's ``confidence`` and ``wrong``.
* **Time per frame** of ``calibrate_image`` (wall clock around the call), median and 90th
  percentile, per dataset, on one thread: ``OMP_NUM_THREADS``, ``OPENBLAS_NUM_THREADS``,
  ``MKL_NUM_THREADS`` and ``OPENCV_FOR_THREADS_NUM`` are set to 1 before numpy is imported and
  ``cv2.setNumThreads(1)`` (the target is for one core).

A frame whose calibration raises is counted as failed, with the exception type in its row.
``--out DIR`` writes every frame's figures to ``DIR/real_data_frames.csv`` (flushed row by row).

Harness self-test
-----------------
``--self-test [exact|noise|shift]`` replaces the calibrator by an *oracle* that reads the
ground truth: ``exact`` returns it (every IoU must be 100 %, every error 0), ``noise``
refits the homography to four well-spread ground points whose pixels carry ``--noise-px``
Gaussian noise (camera from that homography; keypoints = truth + the same noise), ``shift``
moves the pitch by ``--shift-m`` along X (IoU_whole must be (L - d) / (L + d), position error d).
It checks the harness and the metrics, not the pipeline; its output says so.

Run
---
    python benchmarks/real_data.py                 # everything (renders: 20 frames per sport)
    python benchmarks/real_data.py --quick         # renders: 10 frames per sport
    python benchmarks/real_data.py --skip wc14 vnl --render-seeds 2016 2 3 4 5   # more rigs
    python benchmarks/real_data.py --limit 10      # at most 10 frames per dataset
    python benchmarks/real_data.py --markdown --out /tmp/bench
    python benchmarks/real_data.py --self-test exact

The data folder is ``../shared/data`` next to the repository; without it the real-data sections
are skipped with a note.  Frames are read from there and never copied.
"""

from __future__ import annotations

import os

for _var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS",
             "OPENCV_FOR_THREADS_NUM"):
    os.environ[_var] = "1"

import argparse  # noqa: E402
import csv  # noqa: E402
import inspect  # noqa: E402
import itertools  # noqa: E402
import json  # noqa: E402
import math  # noqa: E402
import platform  # noqa: E402
import re  # noqa: E402
import subprocess  # noqa: E402
import sys  # noqa: E402
import tempfile  # noqa: E402
import time  # noqa: E402
import traceback  # noqa: E402
from collections.abc import Callable, Iterator  # noqa: E402
from dataclasses import dataclass, field  # noqa: E402
from pathlib import Path  # noqa: E402
from types import SimpleNamespace  # noqa: E402
from typing import Any  # noqa: E402

import cv2  # noqa: E402

cv2.setNumThreads(1)

import numpy as np  # noqa: E402

from fivepoint_sports.camera import Camera, angle_difference_deg  # noqa: E402
from fivepoint_sports.courts.loader import load_court  # noqa: E402
from fivepoint_sports.courts.model import Court  # noqa: E402
from fivepoint_sports.errors import DegenerateConfigurationError  # noqa: E402
from fivepoint_sports.frames.result import CAMERA_STATUSES  # noqa: E402
from fivepoint_sports.frames.working_size import to_working_size  # noqa: E402
from fivepoint_sports.geometry import homography_dlt  # noqa: E402
from fivepoint_sports.lab.evaluation import (  # noqa: E402
    WC14_TEMPLATE_M,
    back_project_pixels,
    camera_errors,
    iou_part,
    iou_whole,
    keypoint_errors,
    pixels_on_ground,
    project_camera_points,
    project_plane_points,
    region_iou,
    shift_homography,
    summarise,
)
from fivepoint_sports.outputs.camera_csv import camera_from_row, read_camera_csv  # noqa: E402
from fivepoint_sports.solve.covariance import STD_NAMES  # noqa: E402
from fivepoint_sports.solve.from_points import camera_from_homography  # noqa: E402

REPO = Path(__file__).resolve().parents[1]
DATA = REPO / ".." / "shared" / "data"
SPORTS = ("soccer", "tennis", "volleyball", "badminton", "basketball")
INDOOR_SPORTS = ("volleyball", "badminton", "basketball")
RENDER_SIZE = (1280, 720)
RENDER_SEED = 2016
#: derived WC14 cameras used as a focal / position check
WC14_FIT_RMS_MAX = 3.0
GOAL_POST_Y = 3.66
GOAL_HEIGHT = 2.44

TARGETS = {
    "wc14_complete": 0.90, "wc14_iou_part": 0.95, "wc14_iou_whole": 0.90, "wc14_focal": 0.03,
    "vnl_complete": 0.95, "vnl_kp_median": 3.0, "vnl_kp_p90": 8.0,
    "render_complete": 0.98, "render_focal": 0.01, "render_rotation": 0.2,
    "gasby_complete": 0.90, "gasby_iou_court": 0.90, "gasby_wrong": 0.02,
    "time_ms": 300.0,
}

CSV_FIELDS = (
    "dataset", "frame", "status", "error", "method", "time_ms", "n_points", "reproj_rms_px",
    "matched_fraction", "explained_fraction", "line_polarity", "std_focal_px", "width", "height",
    "wrong", "confidence", "check_lines_confirmed", "check_rival_ratio", "check_surface_covered",
    "check_court_on_surface", "check_other_court_confidence",
    "focal_px", "cam_x", "cam_y", "cam_z", "pan_deg", "tilt_deg", "roll_deg", "k1",
    "iou_part", "iou_whole", "iou_court", "iou_paint", "iou_three_point", "iou_centre_circle",
    "goal_in_view", "focal_rel_err", "position_err_m",
    "rotation_err_deg", "kp_n", "kp_median_px", "kp_max_px", "reproj_n", "reproj_median_px",
    "reproj_max_px", "h11", "h12", "h13", "h21", "h22", "h23", "h31", "h32", "h33",
)


# ---------------------------------------------------------------------------------------------
# Ground truth of one frame, and what a calibrator returned


@dataclass
class Truth:
    """What the harness knows about a frame (never shown to the real calibrator).

    ``H``: GT court-plane homography; ``camera``: true (renders) or derived (WC14) camera;
    ``camera_checked``: whether ``camera`` is good enough to score focal/position against;
    ``points``: GT pixels of named points; ``points_m``: their court coordinates;
    ``regions``: annotated polygons of court regions.
    """

    dataset: str
    frame: str
    image_size: tuple[int, int]
    H: np.ndarray | None = None
    camera: Camera | None = None
    camera_checked: bool = False
    points: dict[str, tuple[float, float]] = field(default_factory=dict)
    points_m: dict[str, tuple[float, float, float]] = field(default_factory=dict)
    goal_in_view: bool | None = None
    #: annotated image regions (basketball): class -> polygons (flat x, y lists, pixels)
    regions: dict[str, list[list[float]]] = field(default_factory=dict)
    #: the clip or game a still comes from
    group: str = ""
    #: the labels were a mirror image of the court (:func:`mirrored_labels`), and ``points_m``
    #: is their reflection across the long axis
    mirrored: bool = False


@dataclass
class OracleResult:
    """The stand-in calibrator's answer, shaped like ``frames.result.FrameResult``."""

    status: str
    camera: Camera | None
    method: str
    homography: np.ndarray | None
    keypoints: dict[str, tuple[float, float]]
    reference_points: dict[str, tuple[float, float]]
    n_points: int
    reproj_rms_px: float | None
    time_s: float


Calibrator = Callable[[np.ndarray, Court, Truth], Any]


def pipeline_calibrator(lens: bool = True) -> tuple[Calibrator | None, str]:
    """``calibrate_image`` with the default principal point (the image centre), its lens
    fitted (``lens``) or a pinhole, its court checked against the other sports' (as ``fivepoint
    calibrate`` does), or None and why not.  The truth is never passed to it."""
    try:
        from fivepoint_sports.frames.cold import calibrate_image
    except ImportError as exc:
        return None, f"fivepoint_sports.frames.cold is not importable ({exc})"

    def run(image: np.ndarray, court: Court, truth: Truth) -> Any:
        return calibrate_image(image, court, lens=lens, check_court=True)  # as the CLI does

    return run, "fivepoint_sports.frames.cold.calibrate_image" + ("" if lens else
                                                                  " (lens=False: a pinhole)")


def scored_view(out: FrameOutcome) -> Any:
    """What the image-space scores judge a calibration by: its camera where it has a lens
    (the court as it draws it through the lens), else its homography."""
    if out.camera is not None and not out.camera.is_pinhole:
        return out.camera
    return out.H


class Oracle:
    """Harness self-test: a calibrator that returns the ground truth, exact or perturbed.

    ``exact``: the GT homography, the GT/derived camera and the GT points.
    ``noise``: four ground points seen at well-spread pixels of the frame (15 % / 85 % across,
    50 % / 92 % down, or lower where the top sees the sky) get ``noise_px`` Gaussian pixel noise;
    the homography is refitted to them (exact four-point DLT), the camera computed from it
    (``camera_from_homography``, principal point at the image centre), and every GT point
    displaced by the same kind of noise.
    ``shift``: the homography ``H_gt · T(d, 0)`` (the pitch seen d metres along -X) and the camera
    moved by -d along X; points exact.
    """

    MODES = ("exact", "noise", "shift")

    def __init__(self, mode: str, noise_px: float, shift_m: float, seed: int) -> None:
        if mode not in self.MODES:
            raise ValueError(f"self-test mode must be one of {self.MODES}")
        self.mode, self.noise_px, self.shift_m = mode, noise_px, shift_m
        self.rng = np.random.default_rng(seed)

    def describe(self) -> str:
        if self.mode == "exact":
            return "oracle returning the ground truth exactly"
        if self.mode == "noise":
            return (f"oracle: GT homography refitted to 4 points with {self.noise_px:g} px "
                    f"Gaussian noise, camera from that homography, GT keypoints + "
                    f"{self.noise_px:g} px noise")
        return f"oracle: GT shifted by {self.shift_m:g} m along X (homography and camera)"

    def __call__(self, image: np.ndarray, court: Court, truth: Truth) -> OracleResult:
        t0 = time.perf_counter()
        H, cam, pts = truth.H, truth.camera, dict(truth.points)
        w, h = truth.image_size
        pp = np.array([w / 2.0, h / 2.0])
        if H is None:
            return OracleResult("no_truth", None, "oracle", None, {}, {}, 0, None, 0.0)
        if self.mode == "noise":
            H = self._noisy_homography(H, truth.image_size)
            try:
                cam = camera_from_homography(H, pp) if H is not None else None
            except ValueError:
                cam = None
            pts = {n: (u + self.rng.normal(0, self.noise_px), v + self.rng.normal(0, self.noise_px))
                   for n, (u, v) in pts.items()}
        elif self.mode == "shift":
            H = shift_homography(H, self.shift_m)
            if cam is not None:
                cam = Camera(cam.focal_px, cam.R, cam.centre - [self.shift_m, 0.0, 0.0],
                             cam.principal_point)
        if H is None:
            return OracleResult("no_fit", None, "oracle", None, {}, {}, 0, None, 0.0)
        ground = {n: p for n, p in pts.items() if truth.points_m.get(n, (0, 0, 0))[2] == 0}
        ref = {n: p for n, p in pts.items() if n not in ground}
        return OracleResult("ok", cam, f"oracle_{self.mode}", H, ground, ref, len(pts), None,
                            time.perf_counter() - t0)

    def _noisy_homography(self, H: np.ndarray, size: tuple[int, int]) -> np.ndarray | None:
        w, h = size
        for top in (0.5, 0.65, 0.8):
            px = np.array([[0.15, top], [0.85, top], [0.85, 0.92], [0.15, 0.92]]) * [w, h]
            ground = back_project_pixels(H, px)
            if np.isfinite(ground).all():
                noisy = px + self.rng.normal(0.0, self.noise_px, px.shape)
                return homography_dlt(ground, noisy)
        return None


# ---------------------------------------------------------------------------------------------
# Running one frame


@dataclass
class FrameOutcome:
    """Per-frame figures (NaN / None where not applicable)."""

    dataset: str
    frame: str
    status: str
    time_ms: float
    error: str = ""
    result: Any = None
    H: np.ndarray | None = None
    camera: Camera | None = None
    iou_part: float = float("nan")
    iou_whole: float = float("nan")
    goal_in_view: bool | None = None
    focal_rel: float = float("nan")
    position_m: float = float("nan")
    rotation_deg: float = float("nan")
    kp_errors: list[float] = field(default_factory=list)
    reproj_errors: list[float] = field(default_factory=list)
    #: each annotated point's distance from the image centre over the half-diagonal
    point_radius: list[float] = field(default_factory=list)
    #: |error| / reported std of focal, cam x, y, z, pan, tilt, roll (NaN without a std)
    std_ratio: np.ndarray = field(default_factory=lambda: np.full(7, np.nan))
    #: IoU in the image of each annotated court region (basketball): court, paint, ... (NaN
    #: for an annotated region of a frame not calibrated)
    region_iou: dict[str, float] = field(default_factory=dict)
    image_size: tuple[int, int] | None = None
    group: str = ""
    confidence: float = float("nan")
    #: scored against its labels' reflection (:func:`mirrored_labels`)
    mirrored_labels: bool = False

    @property
    def ok(self) -> bool:
        return self.status == "ok"

    @property
    def has_camera(self) -> bool:
        """``ok`` or ``uncertain`` with a camera or homography: what is scored (the tables'
        figures are of the ``ok`` frames; the confidence table is of both)."""
        return self.status in CAMERA_STATUSES and (self.H is not None or self.camera is not None)


def calibrate(calib: Calibrator, image: np.ndarray | None, court: Court, truth: Truth
              ) -> FrameOutcome:
    """Run the calibrator on one frame; exceptions become a failed frame, not a crash."""
    if image is None:
        return FrameOutcome(truth.dataset, truth.frame, "unreadable", float("nan"))
    t0 = time.perf_counter()
    try:
        res = calib(image, court, truth)
        ms = 1e3 * (time.perf_counter() - t0)
        status = str(getattr(res, "status", "no_status"))
        cam = getattr(res, "camera", None)
        H = getattr(res, "homography", None)
        if H is None and cam is not None:
            H = cam.homography
    except Exception as exc:  # count it, name it, go on
        ms = 1e3 * (time.perf_counter() - t0)
        return FrameOutcome(truth.dataset, truth.frame, f"error:{type(exc).__name__}", ms,
                            error=f"{type(exc).__name__}: {exc}"[:300])
    if status in CAMERA_STATUSES and H is None:
        status = f"{status}_without_homography"
    out = FrameOutcome(truth.dataset, truth.frame, status, ms, result=res, goal_in_view=None)
    if status in CAMERA_STATUSES:
        out.H, out.camera = np.asarray(H, dtype=float), cam
        confidence = getattr(res, "confidence", None)
        out.confidence = float("nan") if confidence is None else float(confidence)
    return out


def score_camera(out: FrameOutcome, truth: Truth) -> None:
    if out.camera is not None and truth.camera is not None and truth.camera_checked:
        e = camera_errors(out.camera, truth.camera)
        out.focal_rel, out.position_m, out.rotation_deg = (e["focal_rel"], e["position_m"],
                                                           e["rotation_deg"])
        out.std_ratio = std_ratios(out.camera, truth.camera, getattr(out.result, "std", {}))


def std_ratios(est: Camera, truth: Camera, std: dict[str, float]) -> np.ndarray:
    """|estimate - truth| / reported std of focal, centre x, y, z, pan, tilt, roll (NaN where
    no std is reported)."""
    angles = angle_difference_deg(est.angles_deg, truth.angles_deg)
    err = np.abs(np.concatenate([[est.focal_px - truth.focal_px], est.centre - truth.centre,
                                 angles]))
    sd = np.array([std.get(k, np.nan) for k in STD_NAMES], float)
    with np.errstate(all="ignore"):
        return np.where(sd > 0, err / sd, np.nan)


def predicted_pixels(out: FrameOutcome, points_m: dict[str, tuple[float, float, float]]
                     ) -> dict[str, tuple[float, float]]:
    """Our camera's pixels of named court points; through our homography where there is no
    camera (ground points only)."""
    if out.camera is not None:
        return project_camera_points(out.camera, points_m)
    if out.H is None:
        return {}
    ground = [n for n, p in points_m.items() if p[2] == 0]
    uv = project_plane_points(out.H, [points_m[n][:2] for n in ground]) if ground else []
    return {n: (float(a), float(b)) for n, (a, b) in zip(ground, uv) if np.isfinite(a)}


def score_points(out: FrameOutcome, truth: Truth) -> None:
    """The pixel error of every truth point as the calibrated camera projects it; a point the
    camera puts behind itself counts as a miss of unknown size (inf)."""
    errs = keypoint_errors(predicted_pixels(out, truth.points_m), truth.points)
    out.reproj_errors = [errs.get(n, math.inf) for n in truth.points]
    w, h = truth.image_size
    out.point_radius = [math.hypot(u - w / 2, v - h / 2) / math.hypot(w / 2, h / 2)
                        for u, v in (truth.points[n][:2] for n in truth.points)]


def safely(out: FrameOutcome, fn: Callable[[], None]) -> None:
    """Run a scoring step; an exception marks the frame instead of stopping the benchmark."""
    try:
        fn()
    except Exception as exc:
        out.status = f"eval_error:{type(exc).__name__}"
        out.error = (f"{type(exc).__name__}: {exc} | "
                     + traceback.format_exc(limit=2).replace("\n", " "))[:300]


# ---------------------------------------------------------------------------------------------
# Datasets


def _natural_key(name: str) -> list:
    return [int(t) if t.isdigit() else t for t in re.split(r"(\d+)", name)]


def wc14_goal_in_view(H: np.ndarray, cam: Camera, size: tuple[int, int]) -> bool:
    """Both posts of a goal in the image: feet through the GT H, tops through the derived
    camera, for either goal."""
    half = WC14_TEMPLATE_M[0] / 2
    w, h = size
    for side in (-1.0, 1.0):
        feet = project_plane_points(H, [[side * half, -GOAL_POST_Y], [side * half, GOAL_POST_Y]])
        tops = cam.project([[side * half, -GOAL_POST_Y, GOAL_HEIGHT],
                            [side * half, GOAL_POST_Y, GOAL_HEIGHT]])
        uv = np.vstack([feet, tops])
        if (np.isfinite(uv).all() and (uv[:, 0] >= 0).all() and (uv[:, 0] <= w).all()
                and (uv[:, 1] >= 0).all() and (uv[:, 1] <= h).all()):
            return True
    return False


def wc14_frames(limit: int | None) -> Iterator[tuple[np.ndarray | None, Truth]]:
    root = DATA / "wc14"
    for truth in wc14_truths(limit):
        yield cv2.imread(str(root / "images" / truth.frame), cv2.IMREAD_COLOR), truth


def wc14_truths(limit: int | None) -> Iterator[Truth]:
    """The WC14 ground truths, frame by frame (without reading the frames)."""
    root = DATA / "wc14"
    ann = json.loads((root / "annotations.json").read_text())
    size = tuple(ann.get("image_size", (1280, 720)))
    names = sorted(ann["frames"], key=_natural_key)[:limit]
    for name in names:
        fr = ann["frames"][name]
        H = np.array(fr["homography_world_to_image"], dtype=float)
        d = fr["derived_camera"]
        cam = Camera(d["focal_px"], d["R_world_to_camera"], d["centre_m"], d["principal_point"])
        truth = Truth("wc14", name, size, H=H, camera=cam,
                      camera_checked=d["fit_rms_px"] < WC14_FIT_RMS_MAX,
                      goal_in_view=wc14_goal_in_view(H, cam, size))
        yield truth


def _jpeg(image: np.ndarray, quality: int = 95) -> np.ndarray:
    ok, buf = cv2.imencode(".jpg", image, [cv2.IMWRITE_JPEG_QUALITY, quality])
    return cv2.imdecode(buf, cv2.IMREAD_COLOR) if ok else image


#: changes to a frame no viewer would notice, for the stability rows: a calibration that moves
#: under them was decided on a knife's edge
PERTURBATIONS: dict[str, Callable[[np.ndarray], np.ndarray]] = {
    "JPEG q95": _jpeg,
    "noise 1": lambda im: np.clip(np.rint(im + np.random.default_rng(0).normal(
        0.0, 1.0, im.shape)), 0, 255).astype(np.uint8),
    "light +3 %": lambda im: np.clip(np.rint(im.astype(np.float32) * 1.03), 0, 255
                                     ).astype(np.uint8),
}


#: frame sizes (scales of WC14's 1280 x 720) for the resolution row: users' frames come at
#: any size, and the detector's pixel scales were set at one
RESOLUTIONS = (0.5, 0.75, 1.5)


def resized_frame(scale: float) -> Callable[[np.ndarray], np.ndarray]:
    """The frame resized by ``scale`` as the pipeline resizes (INTER_AREA down, INTER_CUBIC up:
    how a frame of that size would have been made)."""
    return lambda image: to_working_size(image, scale)


def mapped_back(calib: Calibrator, scale: float) -> Calibrator:
    """``calib`` on a frame resized by ``scale``, its camera mapped back to the original pixels."""
    def run(image: np.ndarray, court: Court, truth: Truth) -> Any:
        res = calib(image, court, truth)
        cam = getattr(res, "camera", None)
        if cam is None:
            return res
        return SimpleNamespace(status=getattr(res, "status", "no_status"),
                               camera=cam.resized(1.0 / scale), homography=None)
    return run


def _part(o: FrameOutcome) -> float:
    """IoU_part of a frame, a failure counting 0."""
    return o.iou_part if o.ok and math.isfinite(o.iou_part) else 0.0


def wc14_resolution_row(name: str, outs: dict[float, list[FrameOutcome]]) -> Row:
    """IoU_part mean (failures 0) and median time at each of :data:`RESOLUTIONS`."""
    sizes = " | ".join(f"{round(1280 * k)} x {round(720 * k)}" for k in outs)
    means = " | ".join(_pct(float(np.mean([_part(o) for o in v]))) for v in outs.values())
    times = " | ".join(f"{summarise(o.time_ms for o in v).median:.0f}" for v in outs.values())
    return Row(name, f"resolution: IoU_part mean (%) / median ms, at {sizes}",
               f"{means} / {times}")


#: a calibrated WC14 frame is wrong when its IoU_part is under this
WC14_WRONG_IOU = 0.8


def run_wc14_batch(limit: int | None, tmp: Path, track: bool) -> dict[str, tuple[str, float]]:
    """The WC14 frames as a user passes a batch of stills, in one ``fivepoint calibrate`` run
    (a subprocess, so the CLI's own set-up counts): per frame its method and IoU_part (0 when
    not ``ok``). With ``track`` the tracker follows from one file to the next wherever it sees
    no cut: consecutive WC14 frames come from the same matches and look alike."""
    truths = list(wc14_truths(limit))
    files = [str(DATA / "wc14" / "images" / t.frame) for t in truths]
    out = tmp / f"wc14_batch_{'track' if track else 'no_track'}.csv"
    subprocess.run([sys.executable, "-m", "fivepoint_sports.cli", "calibrate", *files,
                    "--court", "soccer", "--csv", str(out), "--quiet",
                    "--track" if track else "--no-track"], check=False, capture_output=True)
    rows = {Path(r["source"]).name: r for r in csv.DictReader(out.open())} \
        if out.is_file() else {}
    length, width = WC14_TEMPLATE_M
    scored = {}
    for t in truths:
        r = rows.get(t.frame)
        iou = 0.0
        if r is not None and r["status"] == "ok":
            cam = camera_from_row(r)  # through its lens, where the row has one
            H = np.array([float(r[f"h{i}{j}"]) for i in (1, 2, 3) for j in (1, 2, 3)])
            iou = iou_part(t.H, cam if cam is not None and not cam.is_pinhole else
                           H.reshape(3, 3), t.image_size, length, width)
        scored[t.frame] = (r["method"] if r is not None else "", iou)
    return scored


def wc14_batch_row(name: str, tracked: dict[str, tuple[str, float]],
                   cold: dict[str, tuple[str, float]]) -> Row:
    """IoU_part mean (failures 0) and wrong ``ok`` frames of the batch run tracking on, against
    the same batch ``--no-track``: the target is that tracking changes nothing."""
    def summary(run: dict[str, tuple[str, float]]) -> tuple[float, int]:
        ious = [iou for _, iou in run.values()]
        return float(np.mean(ious)) if ious else math.nan, sum(0 < i < WC14_WRONG_IOU
                                                                  for i in ious)
    (mt, wt), (mc, wc) = summary(tracked), summary(cold)
    n_tracked = sum(m.startswith("tracked") for m, _ in tracked.values())
    moved = sum(abs(tracked[k][1] - cold[k][1]) > 0.01 for k in tracked if k in cold)
    return Row(name, "batch of files through the CLI: IoU_part mean (%) / wrong ok "
                     f"(IoU_part < {WC14_WRONG_IOU}), tracking on | --no-track",
               f"{_pct(mt, 2)} / {wt} | {_pct(mc, 2)} / {wc} ({n_tracked} frames tracked, "
               f"{moved} moved > 0.01)", "tracking = --no-track",
               bool(moved == 0 and wt <= wc))


def run_wc14(calib: Calibrator, limit: int | None, log: Callable[[FrameOutcome], None],
             perturb: Callable[[np.ndarray], np.ndarray] | None = None) -> list[FrameOutcome]:
    court = load_court("soccer")
    length, width = WC14_TEMPLATE_M
    outs = []
    for image, truth in wc14_frames(limit):
        if perturb is not None and image is not None:
            image = perturb(image)
        out = calibrate(calib, image, court, truth)
        out.goal_in_view = truth.goal_in_view

        def score(out: FrameOutcome = out, truth: Truth = truth) -> None:
            if out.has_camera:
                out.iou_part = iou_part(truth.H, scored_view(out), truth.image_size, length,
                                        width)
                out.iou_whole = iou_whole(truth.H, out.H, truth.image_size, length, width)
                score_camera(out, truth)

        safely(out, score)
        log(out)
        outs.append(out)
    return outs


#: the real sets of named court points: key -> (folder in DATA, court, table label, frame size
#: for the time row)
POINT_SETS = {
    "vnl": ("volleyball_vnl", "volleyball", "VNL volleyball", "1138x640"),
    "tennis": ("tennis_real", "tennis", "tennis broadcasts", "1280x720 / 1920x1080"),
    "dfl": ("soccer_dfl", "soccer", "Bundesliga", "1138x640"),
}
#: a calibrated frame of a point set is wrong when its points' median error exceeds this share
#: of the image diagonal (13-15 px at the sets' sizes; their labels fit a plane homography to
#: 0.5-4 px)
WRONG_POINT_SHARE = 0.01


def mirrored_labels(H: np.ndarray, ground: np.ndarray) -> bool:
    """Whether the labels' homography ``H`` (court plane -> image) maps the court as its mirror
    image about the labelled points ``ground`` (K, 2): no camera above the court sees that (the
    image of the court's X and Y axes turns the other way), so the labels swapped a side (on
    soccer_dfl, one frame labels the far touchline's points on the near one)."""
    x, y = ground.mean(axis=0)
    q = H @ np.array([x, y, 1.0])
    jacobian = (H[:2, :2] * q[2] - np.outer(q[:2], H[2, :2])) / q[2] ** 2
    return bool(np.linalg.det(jacobian) > 0)


def point_frames(key: str, limit: int | None) -> Iterator[tuple[np.ndarray | None, Truth]]:
    """The frames of a set of named court points (``annotations.json``: ``court_points_m`` and
    per frame ``keypoints_px`` with ``visibility``, and ``image_size`` per frame or for the
    set), in natural order; every annotated point counts (visibility 1 and 2). Labels that are
    a mirror image of the court (:func:`mirrored_labels`) are scored as their reflection across
    the long axis (the camera on the near side, as the sets' READMEs say), and counted."""
    root = DATA / POINT_SETS[key][0]
    ann = json.loads((root / "annotations.json").read_text())
    court_pts = {n: (float(p[0]), float(p[1]), 0.0) for n, p in ann["court_points_m"].items()}
    for name in sorted(ann["frames"], key=_natural_key)[:limit]:
        fr = ann["frames"][name]
        size = tuple(fr.get("image_size", ann.get("image_size", (1138, 640))))
        vis = fr.get("visibility", {})
        pts = {n: (float(u), float(v)) for n, (u, v) in fr["keypoints_px"].items()
               if n in court_pts and vis.get(n, 2) >= 1}
        names = list(pts)
        H = None
        if len(names) >= 4:
            try:
                H = homography_dlt(np.array([court_pts[n][:2] for n in names]),
                                   np.array([pts[n] for n in names]))
            except ValueError:
                H = None
        points_m = {n: court_pts[n] for n in names}
        mirrored = H is not None and mirrored_labels(H, np.array([court_pts[n][:2]
                                                                  for n in names]))
        if mirrored:
            points_m = {n: (x, -y, z) for n, (x, y, z) in points_m.items()}
            H = H @ np.diag([1.0, -1.0, 1.0])
        truth = Truth(key, name, size, H=H, points=pts, points_m=points_m,
                      group=fr.get("group", ""), mirrored=mirrored)
        yield cv2.imread(str(root / "images" / name), cv2.IMREAD_COLOR), truth


def run_point_set(calib: Calibrator, key: str, limit: int | None,
                  log: Callable[[FrameOutcome], None]) -> list[FrameOutcome]:
    court = load_court(POINT_SETS[key][1])
    outs = []
    for image, truth in point_frames(key, limit):
        out = calibrate(calib, image, court, truth)
        out.image_size, out.group = truth.image_size, truth.group
        out.mirrored_labels = truth.mirrored

        def score(out: FrameOutcome = out, truth: Truth = truth) -> None:
            if out.has_camera:
                score_points(out, truth)

        safely(out, score)
        log(out)
        outs.append(out)
    return outs


def basketball_regions(court: Court) -> dict[str, Callable[[np.ndarray, np.ndarray], np.ndarray]]:
    """The annotated classes of basketball_gasby as regions of the court model (at its lines'
    centre-lines): the court inside its boundary lines, the two restricted areas (the paint),
    the two three-point areas, the centre circle."""
    kp = court.keypoints
    ex, sy = kp["right_far_corner"][:2]
    lane_x, lane_y = kp["right_far_lane_corner"][:2]
    join_x, corner_y = kp["right_far_three_point_arc_end"][:2]
    arc = next(line for line in court.lines if line.kind == "arc" and "three_point" in line.name
               and line.centre is not None and line.centre[0] > 0)
    rim_x, r3 = float(arc.centre[0]), arc.radius
    r_centre = next(line for line in court.lines if line.name == "centre_circle").radius

    def three_point(X: np.ndarray, Y: np.ndarray) -> np.ndarray:
        ax = np.abs(X)
        straight = (ax >= join_x) & (np.abs(Y) <= corner_y)
        return (ax <= ex) & (straight | ((ax < join_x) & (np.hypot(ax - rim_x, Y) <= r3)))

    return {
        "court": lambda X, Y: (np.abs(X) <= ex) & (np.abs(Y) <= sy),
        "paint": lambda X, Y: (np.abs(X) >= lane_x) & (np.abs(X) <= ex) & (np.abs(Y) <= lane_y),
        "three_point": three_point,
        "centre_circle": lambda X, Y: np.hypot(X, Y) <= r_centre,
    }


#: basketball_gasby's classes -> our regions
GASBY_CLASSES = {"basketball-court": "court", "Paint": "paint",
                 "three point line": "three_point", "Center-circle": "centre_circle"}
#: a calibrated basketball frame is wrong when its court region's IoU is under this
GASBY_WRONG_IOU = 0.7


def gasby_frames(limit: int | None) -> Iterator[tuple[np.ndarray | None, Truth]]:
    root = DATA / "basketball_gasby"
    ann = json.loads((root / "annotations.json").read_text())
    for name in sorted(ann["frames"], key=_natural_key)[:limit]:
        fr = ann["frames"][name]
        regions = {GASBY_CLASSES[k]: v for k, v in fr["polygons_px"].items()
                   if k in GASBY_CLASSES}
        truth = Truth("gasby", name, tuple(fr["image_size"]), regions=regions,
                      group=fr.get("game", ""))
        yield cv2.imread(str(root / "images" / name), cv2.IMREAD_COLOR), truth


def run_gasby(calib: Calibrator, limit: int | None, log: Callable[[FrameOutcome], None]
              ) -> list[FrameOutcome]:
    court = load_court("basketball")
    inside = basketball_regions(court)
    outs = []
    for image, truth in gasby_frames(limit):
        out = calibrate(calib, image, court, truth)
        out.region_iou = dict.fromkeys(truth.regions, float("nan"))
        out.image_size, out.group = truth.image_size, truth.group

        def score(out: FrameOutcome = out, truth: Truth = truth) -> None:
            if out.has_camera and out.H is not None:
                ground = pixels_on_ground(scored_view(out), truth.image_size)
                out.region_iou = {k: region_iou(ground, inside[k], polys)
                                  for k, polys in truth.regions.items()}

        safely(out, score)
        log(out)
        outs.append(out)
    return outs


#: each real set's frames (every :data:`WRONG_COURT_EVERY`-th) against courts of other sports:
#: the court a user might pick by mistake, none the footage shows
WRONG_COURTS = {"wc14": ("tennis", "volleyball", "basketball"),
                "vnl": ("tennis", "badminton", "basketball"),
                "tennis": ("soccer", "volleyball", "badminton"),
                "dfl": ("tennis", "volleyball", "basketball"),
                "gasby": ("tennis", "volleyball", "badminton")}
WRONG_COURT_EVERY = 20


def _set_frames(key: str, limit: int | None) -> Iterator[tuple[np.ndarray | None, Truth]]:
    """The frames of the real set ``key`` of :data:`WRONG_COURTS`."""
    if key == "wc14":
        return wc14_frames(limit)
    if key == "gasby":
        return gasby_frames(limit)
    return point_frames(key, limit)


def run_wrong_courts(calib: Calibrator, limit: int | None, log: Callable[[FrameOutcome], None]
                     ) -> dict[str, list[FrameOutcome]]:
    """Every :data:`WRONG_COURT_EVERY`-th frame of each real set calibrated with each of its
    :data:`WRONG_COURTS`: any ``ok`` among them is wrong. Outcomes per set, all courts pooled;
    each logged as dataset ``wrong:<set>:<court>``."""
    outs: dict[str, list[FrameOutcome]] = {}
    for key, courts in WRONG_COURTS.items():
        folder = {"wc14": "wc14", "gasby": "basketball_gasby"}.get(key) or POINT_SETS[key][0]
        if not (DATA / folder / "annotations.json").is_file():
            continue
        for i, (image, truth) in enumerate(_set_frames(key, limit)):
            if i % WRONG_COURT_EVERY:
                continue
            for name in courts:
                out = calibrate(calib, image, load_court(name), truth)
                out.dataset = f"wrong:{key}:{name}"
                log(out)
                outs.setdefault(key, []).append(out)
    return outs


def wrong_court_rows(outs: dict[str, list[FrameOutcome]]) -> list[Row]:
    """Per set, how many of its frames calibrated with another sport's court came back ``ok``
    (the target: none)."""
    rows = []
    for key, part in outs.items():
        courts = ", ".join(WRONG_COURTS[key])
        n_ok = sum(o.ok for o in part)
        rows.append(Row(f"wrong court: {key}", f"ok of {len(part)} (every "
                        f"{WRONG_COURT_EVERY}th frame as {courts})", f"{n_ok}", "0",
                        n_ok == 0))
    return rows


#: the confidence table's bins
CONFIDENCE_BINS = (0.0, 0.1, 0.3, 0.5, 0.7, 0.9, 0.97, 1.0)


def confidence_rows(outs: list[FrameOutcome], wrong_court: list[FrameOutcome]) -> list[Row]:
    """How the ``confidence`` column is calibrated, over the real sets' frames with a camera
    (``ok`` and ``uncertain``, each judged right or wrong by its set's measure,
    :func:`is_wrong`): per confidence bin, the frames and the share right; the wrong frames
    among those trusted (``ok``: at :data:`.MIN_CONFIDENCE` or more, and no other sport's court
    fits them more surely; the target: at most 1 %); and the frames given another sport's
    court (all wrong) that are trusted."""
    from fivepoint_sports.frames.confidence import MIN_CONFIDENCE

    judged = [(o.confidence, is_wrong(o), o.ok) for o in outs if o.has_camera]
    judged = [(p, w, ok) for p, w, ok in judged if w is not None and math.isfinite(p)]
    cells = []
    for lo, hi in zip(CONFIDENCE_BINS[:-1], CONFIDENCE_BINS[1:]):
        part = [w for p, w, _ in judged if lo <= p < hi or (hi == 1.0 and p == 1.0)]
        right = f"{100 * (1 - sum(part) / len(part)):.0f} %" if part else "-"
        cells.append(f"[{lo:g}, {hi:g}): {len(part)}, {right}")
    name = f"confidence (real sets, {len(judged)} cameras)"
    rows = [Row(name, "per bin: cameras, share right", "; ".join(cells))]
    trusted = [w for _, w, ok in judged if ok]
    share = sum(trusted) / len(trusted) if trusted else float("nan")
    what = f"confidence >= {MIN_CONFIDENCE:g}, no other court surer"
    rows.append(Row(name, f"wrong among ok ({what})",
                    f"{sum(trusted)} of {len(trusted)} = {_pct(share, 2)} %", "<= 1 %",
                    _check(share, 0.01, False) if trusted else None))
    doubted = sum(not ok for _, w, ok in judged if not w)
    right = sum(not w for _, w, _ in judged)
    rows.append(Row(name, "right cameras uncertain", f"{doubted} of {right}"))
    if wrong_court:
        cams = [o for o in wrong_court if o.has_camera]
        sure = sum(o.ok for o in cams)
        rows.append(Row("confidence, wrong court", f"cameras ok ({what})",
                        f"{sure} of {len(cams)} cameras ({len(wrong_court)} frames)", "0",
                        sure == 0))
    return rows


def _call_render(render_clip: Callable[..., Any], sport: str, path: Path, frames: int,
                 seed: int, size: tuple[int, int], hard: bool = False) -> None:
    """``render_clip`` with whichever of the usual keyword names it takes."""
    params = inspect.signature(render_clip).parameters
    kwargs: dict[str, Any] = {"hard": True} if hard else {}
    if hard and "hard" not in params:
        raise TypeError("this render_clip paints no hard floors")
    for names, value in ((("frames", "n_frames", "num_frames"), frames), (("seed",), seed),
                         (("size", "image_size", "resolution"), size)):
        for n in names:
            if n in params:
                kwargs[n] = value
                break
    render_clip(sport, path, **kwargs)


def run_renders(calib: Calibrator, n_frames: int, limit: int | None, tmp: Path,
                log: Callable[[FrameOutcome], None], seeds: tuple[int, ...] = (RENDER_SEED,),
                sports: tuple[str, ...] = SPORTS, hard: bool = False,
                ) -> tuple[dict[str, list[FrameOutcome]], dict[str, str]]:
    """Render one clip per sport and seed and calibrate every frame (``hard``: on the indoor
    floors' hard cases, ``render_clip(hard=True)``).  Returns outcomes per sport (all seeds
    pooled) and a note per sport that could not be done."""
    from fivepoint_sports.synth.clip import render_clip

    outs: dict[str, list[FrameOutcome]] = {}
    notes: dict[str, str] = {}
    frames = min(n_frames, limit) if limit else n_frames
    for sport, seed in itertools.product(sports, seeds):
        path = tmp / f"{sport}_{seed}{'_hard' if hard else ''}.mp4"
        try:
            _call_render(render_clip, sport, path, frames, seed, RENDER_SIZE, hard)
            rows = read_camera_csv(path.with_name(f"{path.stem}_truth.csv"))
            truth_json = json.loads(path.with_name(f"{path.stem}_truth.json").read_text())
            court = load_court(sport)
        except Exception as exc:
            notes[sport] = f"render failed: {type(exc).__name__}: {exc}"[:200]
            continue
        points_of = {int(f["frame"]): f.get("points", {}) for f in truth_json.get("frames", [])}
        cap = cv2.VideoCapture(str(path))
        sport_outs = []
        for i, row in enumerate(rows[:frames]):
            ok, image = cap.read()
            cam = camera_from_row(row)
            index = int(row.get("frame", i) or i)
            pts = {n: (float(p[0]), float(p[1])) for n, p in points_of.get(index, {}).items()
                   if len(p) < 3 or bool(p[2])}
            pts = {n: p for n, p in pts.items() if n in court.keypoints}
            size = (image.shape[1], image.shape[0]) if ok else RENDER_SIZE
            name = f"{seed}:{index}" if len(seeds) > 1 else str(index)
            truth = Truth(sport, name, size, H=cam.homography if cam else None,
                          camera=cam, camera_checked=cam is not None, points=pts,
                          points_m={n: court.keypoints[n] for n in pts})
            out = calibrate(calib, image if ok else None, court, truth)
            if hard:
                out.dataset = f"{sport}_hard"

            def score(out: FrameOutcome = out, truth: Truth = truth) -> None:
                if out.ok:
                    score_camera(out, truth)
                    res = out.result
                    found = {**(getattr(res, "keypoints", None) or {}),
                             **(getattr(res, "reference_points", None) or {})}
                    out.kp_errors = list(keypoint_errors(found, truth.points).values())
                    score_points(out, truth)

            safely(out, score)
            log(out)
            sport_outs.append(out)
        cap.release()
        if not sport_outs:
            notes[sport] = "the clip had no frames"
        outs.setdefault(sport, []).extend(sport_outs)
    return outs, notes


# ---------------------------------------------------------------------------------------------
# Per-frame CSV


class FrameCsv:
    """Per-frame rows, flushed as they come (or nothing without ``--out``)."""

    def __init__(self, out_dir: Path | None) -> None:
        self.path = None if out_dir is None else out_dir / "real_data_frames.csv"
        self._fh = None
        self._writer: csv.DictWriter | None = None
        if self.path is not None:
            self.path.parent.mkdir(parents=True, exist_ok=True)
            self._fh = open(self.path, "w", newline="")  # noqa: SIM115
            self._writer = csv.DictWriter(self._fh, fieldnames=CSV_FIELDS)
            self._writer.writeheader()

    def __call__(self, o: FrameOutcome) -> None:
        if self._writer is None:
            return
        res = o.result
        wrong = is_wrong(o)
        row: dict[str, Any] = {
            "dataset": o.dataset, "frame": o.frame, "status": o.status, "error": o.error,
            "method": getattr(res, "method", ""), "time_ms": o.time_ms,
            "n_points": getattr(res, "n_points", ""),
            "reproj_rms_px": getattr(res, "reproj_rms_px", ""),
            "matched_fraction": getattr(res, "matched_fraction", ""),
            "explained_fraction": getattr(res, "explained_fraction", ""),
            "line_polarity": getattr(res, "line_polarity", ""),
            "std_focal_px": (getattr(res, "std", None) or {}).get("focal_px", ""),
            "width": o.image_size[0] if o.image_size else "",
            "height": o.image_size[1] if o.image_size else "",
            "wrong": "" if wrong is None else int(wrong),
            "confidence": o.confidence,
            **{f"check_{k}": v for k, v in (getattr(res, "checks", None) or {}).items()},
            "iou_part": o.iou_part, "iou_whole": o.iou_whole,
            **{f"iou_{k}": v for k, v in o.region_iou.items()},
            "goal_in_view": "" if o.goal_in_view is None else int(o.goal_in_view),
            "focal_rel_err": o.focal_rel, "position_err_m": o.position_m,
            "rotation_err_deg": o.rotation_deg,
        }
        for key, errs in (("kp", o.kp_errors), ("reproj", o.reproj_errors)):
            if errs:
                row[f"{key}_n"] = len(errs)
                row[f"{key}_median_px"] = float(np.median(errs))
                row[f"{key}_max_px"] = float(np.max(errs))
        if o.camera is not None:
            pan, tilt, roll = o.camera.angles_deg
            row.update(focal_px=o.camera.focal_px, cam_x=o.camera.centre[0],
                       cam_y=o.camera.centre[1], cam_z=o.camera.centre[2], pan_deg=pan,
                       tilt_deg=tilt, roll_deg=roll, k1=o.camera.k1)
        if o.H is not None:
            H = o.H / o.H[2, 2] if abs(o.H[2, 2]) > 1e-12 else o.H / np.linalg.norm(o.H)
            row.update({f"h{r + 1}{c + 1}": H[r, c] for r in range(3) for c in range(3)})
        self._writer.writerow({k: _fmt(v) for k, v in row.items()})
        assert self._fh is not None
        self._fh.flush()

    def close(self) -> None:
        if self._fh is not None:
            self._fh.close()


def _fmt(v: Any) -> str:
    if v is None:
        return ""
    if isinstance(v, (float, np.floating)):
        return "" if not math.isfinite(v) else f"{float(v):.6g}"
    return str(v)


# ---------------------------------------------------------------------------------------------
# The table


@dataclass
class Row:
    dataset: str
    metric: str
    value: str
    target: str = ""
    met: bool | None = None

    def cells(self) -> tuple[str, ...]:
        status = "" if self.met is None else ("met" if self.met else "MISSED")
        return (self.dataset, self.metric, self.value, self.target, status)


HEADERS = ("Dataset", "Metric", "Value", "Target", "")


def _pct(x: float, digits: int = 1) -> str:
    return "-" if not math.isfinite(x) else f"{100 * x:.{digits}f}"


def _check(value: float, target: float, at_least: bool) -> bool | None:
    if not math.isfinite(value):
        return False
    return value >= target if at_least else value <= target


def completeness_row(name: str, outs: list[FrameOutcome], target: float | None) -> Row:
    n = len(outs)
    k = sum(o.ok for o in outs)
    frac = k / n if n else float("nan")
    fails: dict[str, int] = {}
    for o in outs:
        if not o.ok:
            fails[o.status] = fails.get(o.status, 0) + 1
    why = (" (" + ", ".join(f"{s} {c}" for s, c in sorted(fails.items())) + ")") if fails else ""
    return Row(name, "completeness (ok / all)", f"{k}/{n} = {_pct(frac)} %{why}",
               "" if target is None else f">= {100 * target:g} %",
               None if target is None else _check(frac, target, True))


def time_row(name: str, outs: list[FrameOutcome], size: str, check: bool) -> Row:
    s = summarise(o.time_ms for o in outs)  # unreadable frames have no time (NaN)
    val = "-" if s.n == 0 else f"{s.median:.0f} / {s.p90:.0f} ({size})"
    return Row(name, "time per frame, median / p90 (ms)", val,
               f"<= {TARGETS['time_ms']:g} (median)" if check else "",
               _check(s.median, TARGETS["time_ms"], False) if check and s.n else None)


def wc14_rows(name: str, outs: list[FrameOutcome], with_time: bool) -> list[Row]:
    rows = [completeness_row(name, outs, TARGETS["wc14_complete"])]
    for key, label, target in (("iou_part", "IoU_part", TARGETS["wc14_iou_part"]),
                               ("iou_whole", "IoU_whole", TARGETS["wc14_iou_whole"])):
        calibrated = [getattr(o, key) for o in outs if o.ok]
        # an IoU that could not be computed (NaN) scores 0 too: summarise would skip it
        all0 = [getattr(o, key) if o.ok and math.isfinite(getattr(o, key)) else 0.0
                for o in outs]
        for label2, vals, check in (("calibrated frames", calibrated, False),
                                    ("failures as 0", all0, True)):
            s = summarise(vals)
            rows.append(Row(name, f"{label} mean / median (%), {label2}",
                            "-" if s.n == 0 else f"{_pct(s.mean)} / {_pct(s.median)} (n={s.n})",
                            f">= {100 * target:g} % (mean)" if check else "",
                            _check(s.mean, target, True) if check else None))
    s = summarise(o.focal_rel for o in outs)
    rows.append(Row(name, f"focal error median / mean (%), derived cameras fit < "
                          f"{WC14_FIT_RMS_MAX:g} px",
                    "-" if s.n == 0 else f"{_pct(s.median, 2)} / {_pct(s.mean, 2)} (n={s.n})",
                    f"<= {100 * TARGETS['wc14_focal']:g} % (median)",
                    _check(s.median, TARGETS["wc14_focal"], False) if s.n else None))
    rows.append(coverage_row(name, outs, "derived camera (uncertain; it set the factor)"))
    if with_time:
        rows.append(time_row(name, outs, "1280x720", True))
    return rows


def wc14_ceiling_row(name: str, truths: list[Truth]) -> Row:
    """IoU of each GT homography's own closest camera of our model (principal point at the
    image centre, square pixels) against the GT: what any camera can reach on this GT, as the
    annotated homographies are not exactly cameras'."""
    length, width = WC14_TEMPLATE_M
    part, whole = [], []
    for truth in truths:
        pp = np.array(truth.image_size, float) / 2.0
        try:
            H = camera_from_homography(truth.H, pp, truth.image_size).homography
        except DegenerateConfigurationError:  # a GT without a camera counts as 0
            part.append(0.0)
            whole.append(0.0)
            continue
        part.append(iou_part(truth.H, H, truth.image_size, length, width))
        whole.append(iou_whole(truth.H, H, truth.image_size, length, width))
    p, w = summarise(part), summarise(whole)
    return Row(name, "ceiling: GT's closest camera, IoU_part / IoU_whole mean (%)",
               f"{_pct(p.mean)} / {_pct(w.mean)} (n={p.n})")


def wc14_posts_row(name: str, outs: list[FrameOutcome], truths: list[Truth],
                   court: Court) -> Row:
    """How far the derived cameras (``fit_rms_px < 3``) put the post tops we measured (the
    five-point frames' reference points), RMS px, beside our own cameras' (which are fitted to
    them, with the lines): a check of the derived cameras' third dimension (height, focal
    length), which the homographies they come from fix only through the pinhole model."""
    half = WC14_TEMPLATE_M[0] / 2
    by_frame = {t.frame: t for t in truths}
    theirs, ours, frames = [], [], 0
    for o in outs:
        truth = by_frame.get(o.frame)
        refs = getattr(o.result, "reference_points", None) or {}
        if not (o.ok and refs and truth is not None and truth.camera_checked):
            continue
        frames += 1
        for point, uv in refs.items():
            X = np.asarray(court.keypoints[point], float)
            template = [math.copysign(half, X[0]), X[1], X[2]]  # the same post on the template
            theirs.append(np.linalg.norm(truth.camera.project([template])[0] - uv))
            ours.append(np.linalg.norm(o.camera.project([X])[0] - uv))
    if not theirs:
        return Row(name, "post tops measured: derived cameras' error", "-")
    theirs_rms, ours_rms = (float(np.sqrt(np.mean(np.square(e)))) for e in (theirs, ours))
    return Row(name, "post tops we measured: derived cameras' / ours' (fitted) RMS (px)",
               f"{theirs_rms:.1f} / {ours_rms:.1f} (n={len(theirs)} in {frames} frames)")


def wc14_stability_row(name: str, base: list[FrameOutcome],
                       perturbed: dict[str, list[FrameOutcome]]) -> Row:
    """IoU_part mean (failures 0) of the frames changed as :data:`PERTURBATIONS` says, and how
    many frames' IoU_part moved by more than 0.05 from the unchanged frames'."""
    means, moved = [], []
    for outs in perturbed.values():
        means.append(_pct(float(np.mean([_part(o) for o in outs]))))
        moved.append(str(sum(abs(_part(a) - _part(b)) > 0.05
                             for a, b in zip(base, outs, strict=True))))
    return Row(name, f"stability: IoU_part mean (%) / frames moved > 0.05, under "
                     f"{' | '.join(perturbed)}",
               f"{' | '.join(means)} / {' | '.join(moved)} of {len(base)}")


def point_rows(key: str, outs: list[FrameOutcome]) -> list[Row]:
    """A point set's rows: completeness, the pixel error of every annotated point (median, p90,
    mean; a point projected behind the camera counts as infinite), the wrong frames, the time.
    VNL's figures have targets; the others are reported."""
    _, _, name, size = POINT_SETS[key]
    vnl = key == "vnl"
    rows = [completeness_row(name, outs, TARGETS["vnl_complete"] if vnl else None)]
    errs = [e for o in outs if o.ok for e in o.reproj_errors]
    finite = [e for e in errs if math.isfinite(e)]
    s = summarise(finite)
    behind = len(errs) - len(finite)
    a = np.array(errs) if errs else np.array([np.nan])
    med = float(np.median(a)) if errs else float("nan")
    p90 = float(np.percentile(a, 90)) if errs else float("nan")
    extra = f", {behind} behind the camera" if behind else ""
    rows.append(Row(name, "point error median (px), our camera -> court_points_m",
                    "-" if not errs else f"{med:.2f} (n={len(errs)} points{extra})",
                    f"<= {TARGETS['vnl_kp_median']:g}" if vnl else "",
                    _check(med, TARGETS["vnl_kp_median"], False) if errs and vnl else None))
    rows.append(Row(name, "point error p90 / mean (px)",
                    "-" if not errs else f"{p90:.2f} / {s.mean:.2f}",
                    f"<= {TARGETS['vnl_kp_p90']:g} (p90)" if vnl else "",
                    _check(p90, TARGETS["vnl_kp_p90"], False) if errs and vnl else None))
    rows.append(radial_points_row(name, outs))
    rows.append(wrong_points_row(name, outs))
    rows.append(time_row(name, outs, size, False))
    return rows


#: the outer part of a frame, where a lens bends the most: points farther from the centre than
#: this share of the half-diagonal
OUTER_RADIUS = 2 / 3


def radial_points_row(name: str, outs: list[FrameOutcome]) -> Row:
    """The point error (median / p90, px) of the annotated points within :data:`OUTER_RADIUS`
    of the centre and beyond it: a lens shows in the outer part."""
    parts = {"inner": [], "outer": []}
    for o in outs:
        if o.ok:
            for e, r in zip(o.reproj_errors, o.point_radius):
                parts["outer" if r > OUTER_RADIUS else "inner"].append(e)
    text = []
    for part, errs in parts.items():
        a = np.array(errs, float)
        text.append(f"{part} {np.median(a):.2f} / {np.percentile(a, 90):.2f} (n={len(a)})"
                    if len(a) else f"{part} -")
    return Row(name, f"point error median / p90 (px), inner and outer (r > {OUTER_RADIUS:.2f} of "
                     "the half-diagonal)", "; ".join(text), "", None)


def is_wrong(o: FrameOutcome) -> bool | None:
    """Whether a frame reported ok (or uncertain, with a camera) is wrong by its set's
    measure (WC14: IoU_part; point sets: the median point error; basketball: the court's IoU);
    None where it has no camera or its set no measure."""
    if o.camera is None and o.H is None:
        return None
    if o.dataset == "wc14" and o.iou_part is not None and math.isfinite(o.iou_part):
        return o.iou_part < WC14_WRONG_IOU
    if o.reproj_errors and o.image_size is not None:
        return bool(np.median(o.reproj_errors) > WRONG_POINT_SHARE * math.hypot(*o.image_size))
    court_iou = o.region_iou.get("court") if o.region_iou else None
    if court_iou is not None and math.isfinite(court_iou):
        return court_iou < GASBY_WRONG_IOU
    return None


def wrong_points_row(name: str, outs: list[FrameOutcome]) -> Row:
    """The frames reported ok whose points' median error exceeds :data:`WRONG_POINT_SHARE` of
    the image diagonal: a wrong camera the tool did not know was wrong."""
    wrong = [o for o in outs if o.ok and is_wrong(o)]
    ok = sum(o.ok for o in outs)
    mirrored = [o.frame for o in outs if o.mirrored_labels]
    note = f" (labels mirrored, scored reflected: {', '.join(mirrored)})" if mirrored else ""
    return Row(name, f"wrong frames: ok with median point error > {100 * WRONG_POINT_SHARE:g} % "
                     "of the diagonal", f"{len(wrong)} of {ok} ok{note}")


def gasby_rows(name: str, outs: list[FrameOutcome]) -> list[Row]:
    """basketball_gasby's rows: completeness, the court region's IoU (calibrated, and failures
    counted 0), the paint's, three-point areas' and centre circle's IoU (failures 0), the
    wrong frames (ok with a court IoU under :data:`GASBY_WRONG_IOU`), the time."""
    rows = [completeness_row(name, outs, TARGETS["gasby_complete"])]

    def iou(o: FrameOutcome, k: str) -> float:
        v = o.region_iou.get(k, float("nan")) if o.ok else 0.0
        return 0.0 if o.ok and not math.isfinite(v) else v

    cal = summarise(o.region_iou.get("court") for o in outs if o.ok)
    every = summarise(iou(o, "court") for o in outs)
    rows.append(Row(name, "court IoU mean / median (%), calibrated frames",
                    "-" if cal.n == 0 else f"{_pct(cal.mean)} / {_pct(cal.median)} (n={cal.n})"))
    rows.append(Row(name, "court IoU mean / median (%), failures as 0",
                    "-" if every.n == 0 else
                    f"{_pct(every.mean)} / {_pct(every.median)} (n={every.n})",
                    f">= {100 * TARGETS['gasby_iou_court']:g} % (mean)",
                    _check(every.mean, TARGETS["gasby_iou_court"], True) if every.n else None))
    parts = []
    for k, label in (("paint", "paint"), ("three_point", "three-point"),
                     ("centre_circle", "centre circle")):
        sk = summarise(iou(o, k) for o in outs if k in o.region_iou)
        parts.append(f"{label} {_pct(sk.mean)} (n={sk.n})")
    rows.append(Row(name, "IoU mean (%), failures as 0, where annotated", ", ".join(parts)))
    wrong = sum(o.ok and iou(o, "court") < GASBY_WRONG_IOU for o in outs)
    frac = wrong / len(outs) if outs else float("nan")
    rows.append(Row(name, f"wrong frames: ok with court IoU < {GASBY_WRONG_IOU:g}",
                    f"{wrong} of {len(outs)} = {_pct(frac)} %",
                    f"<= {100 * TARGETS['gasby_wrong']:g} %",
                    _check(frac, TARGETS["gasby_wrong"], False) if outs else None))
    rows.append(time_row(name, outs, "640x360 / 1280x720", False))
    return rows


def render_rows(sport: str, outs: list[FrameOutcome], name: str | None = None) -> list[Row]:
    name = name or f"render {sport}"
    rows = [completeness_row(name, outs, TARGETS["render_complete"])]
    kp = summarise(e for o in outs if o.ok for e in o.kp_errors)
    rep_all = [e for o in outs if o.ok for e in o.reproj_errors]
    rep = float(np.median(rep_all)) if rep_all else float("nan")
    f = summarise(o.focal_rel for o in outs)
    p = summarise(o.position_m for o in outs)
    r = summarise(o.rotation_deg for o in outs)
    rows.append(Row(name, "keypoints found vs truth, median (px)",
                    "-" if kp.n == 0 else f"{kp.median:.2f} (n={kp.n})"))
    rows.append(Row(name, "camera reprojection of visible truth points, median (px)",
                    "-" if not rep_all else f"{rep:.2f} (n={len(rep_all)})"))
    rows.append(Row(name, "focal error median (%)", "-" if f.n == 0 else _pct(f.median, 3),
                    f"<= {100 * TARGETS['render_focal']:g} %",
                    _check(f.median, TARGETS["render_focal"], False)))
    rows.append(Row(name, "position error median (m)", "-" if p.n == 0 else f"{p.median:.3f}"))
    rows.append(Row(name, "rotation error median (deg)", "-" if r.n == 0 else f"{r.median:.3f}",
                    f"<= {TARGETS['render_rotation']:g}",
                    _check(r.median, TARGETS["render_rotation"], False)))
    rows.append(coverage_row(name, outs))
    rows.append(time_row(name, outs, f"{RENDER_SIZE[0]}x{RENDER_SIZE[1]}", True))
    return rows


def coverage_row(name: str, outs: list[FrameOutcome], what: str = "truth") -> Row:
    """How often the truth lies within 1 and 2 reported std (68 and 95 % for honest error
    bars, Gaussian errors): of the focal length, the centre's axes, the angles."""
    z = np.array([o.std_ratio for o in outs if o.ok and np.isfinite(o.std_ratio).any()]
                 ).reshape(-1, 7)
    label = f"error bars: {what} within 1 / 2 std (68 / 95 if honest)"
    if not len(z):
        return Row(name, label, "-")
    parts = []
    for group, cols in (("focal", [0]), ("centre", [1, 2, 3]), ("angles", [4, 5, 6])):
        v = z[:, cols].ravel()
        v = v[np.isfinite(v)]
        parts.append(f"{group} {100 * np.mean(v < 1):.0f} / {100 * np.mean(v < 2):.0f} %"
                     if len(v) else f"{group} -")
    return Row(name, label, f"{', '.join(parts)} (n={len(z)})")


def plain_table(rows: list[Row]) -> str:
    cells = [r.cells() for r in rows]
    widths = [max(len(c[i]) for c in [HEADERS, *cells]) for i in range(len(HEADERS))]
    lines = ["  ".join(f"{h:<{w}}" for h, w in zip(HEADERS, widths)).rstrip(),
             "  ".join("-" * w for w in widths)]
    previous = None
    for r, c in zip(rows, cells):
        if previous is not None and r.dataset.split(",")[0] != previous:
            lines.append("")
        previous = r.dataset.split(",")[0]
        lines.append("  ".join(f"{x:<{w}}" for x, w in zip(c, widths)).rstrip())
    return "\n".join(lines)


def markdown_table(rows: list[Row]) -> str:
    lines = ["| " + " | ".join(HEADERS) + " |", "| --- | --- | ---: | --- | --- |"]
    lines += ["| " + " | ".join(c.replace("|", "\\|") for c in r.cells()) + " |" for r in rows]
    return "\n".join(lines)


# ---------------------------------------------------------------------------------------------
# Main


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--quick", action="store_true", help="10 render frames per sport (20)")
    parser.add_argument("--limit", type=int, default=None, help="at most N frames per dataset")
    parser.add_argument("--markdown", action="store_true", help="print the table as Markdown")
    parser.add_argument("--out", type=Path, default=None,
                        help="write per-frame results to DIR/real_data_frames.csv")
    parser.add_argument("--self-test", nargs="?", const="noise", default=None,
                        choices=Oracle.MODES, metavar="{exact,noise,shift}",
                        help="HARNESS SELF-TEST: an oracle reading the ground truth replaces "
                             "the calibrator (default mode: noise)")
    parser.add_argument("--noise-px", type=float, default=2.0, help="self-test noise (px)")
    parser.add_argument("--shift-m", type=float, default=1.0, help="self-test shift (m)")
    parser.add_argument("--seed", type=int, default=0, help="self-test noise seed")
    parser.add_argument("--skip", nargs="*", default=[],
                        choices=["wc14", "wc14-stability", "wc14-resolution", "wc14-batch", "vnl",
                                 "tennis", "dfl", "gasby", "wrong-court", "renders", "hard-floors"],
                        help="sections to leave out")
    parser.add_argument("--no-lens", action="store_true",
                        help="calibrate pinhole cameras (no lens fitted): the figures before "
                             "the lens model, for comparison")
    parser.add_argument("--render-seeds", type=int, nargs="+", default=[RENDER_SEED],
                        help=f"render seeds, each a clip per sport, pooled (default "
                             f"{RENDER_SEED}; e.g. 2016 2 3 4 5: other camera rigs and light)")
    args = parser.parse_args(argv)

    notes: list[str] = []
    if args.self_test:
        oracle = Oracle(args.self_test, args.noise_px, args.shift_m, args.seed)
        calib: Calibrator | None = oracle
        label = f"HARNESS SELF-TEST ({oracle.describe()}) -- not a result of the pipeline"
    else:
        calib, label = pipeline_calibrator(lens=not args.no_lens)
        if calib is None:
            print(f"{label}: nothing to benchmark yet (python benchmarks/real_data.py --self-test "
                  "checks the harness on the ground truth)")
            return 0
    t_start = time.perf_counter()
    csv_out = FrameCsv(args.out)
    rows: list[Row] = []
    timings: dict[str, float] = {}
    real_outs: list[FrameOutcome] = []
    wrong_court_outs: list[FrameOutcome] = []
    data = DATA.resolve()
    have_data = data.is_dir()
    try:
        if not have_data:
            notes.append(f"{data} not found: WC14, VNL, tennis, Bundesliga and basketball "
                         "sections skipped")
            print(notes[-1], file=sys.stderr)
        if have_data and "wc14" not in args.skip:
            if (data / "wc14" / "annotations.json").is_file():
                t0 = time.perf_counter()
                outs = run_wc14(calib, args.limit, csv_out)
                timings["wc14"] = time.perf_counter() - t0
                real_outs += outs
                rows += wc14_rows(f"WC14 ({len(outs)} frames)", outs, True)
                truths = list(wc14_truths(args.limit))
                rows.append(wc14_ceiling_row(f"WC14 ({len(outs)} frames)", truths))
                rows.append(wc14_posts_row(f"WC14 ({len(outs)} frames)", outs, truths,
                                           load_court("soccer")))
                if "wc14-stability" not in args.skip:
                    t0 = time.perf_counter()
                    # a self-test's oracle draws its noise afresh for each run, as in the first
                    perturbed = {k: run_wc14(Oracle(args.self_test, args.noise_px, args.shift_m,
                                                    args.seed) if args.self_test else calib,
                                             args.limit, lambda o: None, f)
                                 for k, f in PERTURBATIONS.items()}
                    timings["wc14 stability"] = time.perf_counter() - t0
                    rows.append(wc14_stability_row(f"WC14 ({len(outs)} frames)", outs,
                                                   perturbed))
                if "wc14-resolution" not in args.skip and not args.self_test:
                    t0 = time.perf_counter()
                    sized = {k: run_wc14(mapped_back(calib, k), args.limit, lambda o: None,
                                         resized_frame(k)) for k in RESOLUTIONS}
                    timings["wc14 resolution"] = time.perf_counter() - t0
                    rows.append(wc14_resolution_row(f"WC14 ({len(outs)} frames)", sized))
                if "wc14-batch" not in args.skip and not args.self_test:
                    t0 = time.perf_counter()
                    with tempfile.TemporaryDirectory(prefix="fivepoint_wc14_") as tmp:
                        batch = {track: run_wc14_batch(args.limit, Path(tmp), track)
                                 for track in (True, False)}
                    timings["wc14 batch"] = time.perf_counter() - t0
                    rows.append(wc14_batch_row(f"WC14 ({len(outs)} frames)", batch[True],
                                               batch[False]))
                goal = [o for o in outs if o.goal_in_view]
                rest = [o for o in outs if not o.goal_in_view]
                rows += wc14_rows(f"WC14, goal in view ({len(goal)})", goal, False)
                rows += wc14_rows(f"WC14, no goal in view ({len(rest)})", rest, False)
            else:
                notes.append("wc14/annotations.json not found: WC14 skipped")
        for key in POINT_SETS:
            if not have_data or key in args.skip:
                continue
            if (data / POINT_SETS[key][0] / "annotations.json").is_file():
                t0 = time.perf_counter()
                outs = run_point_set(calib, key, args.limit, csv_out)
                timings[key] = time.perf_counter() - t0
                real_outs += outs
                rows += point_rows(key, outs)
            else:
                notes.append(f"{POINT_SETS[key][0]}/annotations.json not found: skipped")
        if any(k in timings for k in POINT_SETS):
            notes.append("the point sets: our camera (or, without one, our homography) "
                         "projects each set's court_points_m; every annotated point counts "
                         "(visibility 1 and 2); VNL's frames are 1138 x 640 grey-scale (a "
                         "stretched 640 x 640 export resized to square pixels), its four points "
                         "the attack lines x sidelines on the sideline's outer edge (the model's "
                         "line-centre crossings are 2.5 cm inside, ~1 px); tennis_real and "
                         "soccer_dfl are independent stills, main and other cameras")
        if have_data and "gasby" not in args.skip:
            if (data / "basketball_gasby" / "annotations.json").is_file():
                t0 = time.perf_counter()
                outs = run_gasby(calib, args.limit, csv_out)
                timings["gasby"] = time.perf_counter() - t0
                real_outs += outs
                euro = [o for o in outs if "EuroLeague" in o.group]
                rest = [o for o in outs if "EuroLeague" not in o.group]
                rows += gasby_rows(f"basketball_gasby ({len(outs)} frames)", outs)
                for league, part in (("EuroLeague", euro), ("Israeli league", rest)):
                    if part and len(part) < len(outs):
                        rows += gasby_rows(f"basketball_gasby, {league} ({len(part)})", part)
                notes.append("basketball_gasby: IoU in the image of the annotated polygons "
                             "(rough) against the regions our camera draws (the court inside "
                             "its boundary lines, both paints, both three-point areas, the centre "
                             "circle, at the model's line centre-lines); failures count 0")
            else:
                notes.append("basketball_gasby/annotations.json not found: skipped")
        if have_data and "wrong-court" not in args.skip and not args.self_test:
            t0 = time.perf_counter()
            by_set = run_wrong_courts(calib, args.limit, csv_out)
            rows += wrong_court_rows(by_set)
            timings["wrong court"] = time.perf_counter() - t0
            wrong_court_outs = [o for part in by_set.values() for o in part]
        if "renders" not in args.skip:
            try:
                import fivepoint_sports.synth.clip  # noqa: F401
                have_render = True
            except ImportError as exc:
                have_render = False
                notes.append(f"renders skipped: fivepoint_sports.synth is not importable "
                             f"({exc})")
            if have_render:
                n_frames = 10 if args.quick else 20
                t0 = time.perf_counter()
                with tempfile.TemporaryDirectory(prefix="fivepoint_renders_") as tmp:
                    per_sport, render_notes = run_renders(calib, n_frames, args.limit,
                                                          Path(tmp), csv_out,
                                                          tuple(args.render_seeds))
                timings["renders"] = time.perf_counter() - t0
                for sport in SPORTS:
                    if sport in render_notes:
                        rows.append(Row(f"render {sport}", "skipped", render_notes[sport]))
                    if per_sport.get(sport):
                        rows += render_rows(sport, per_sport[sport])
                seeds = ", ".join(map(str, args.render_seeds))
                notes.append(f"renders: {n_frames} frames per sport and seed, seeds {seeds}, "
                             f"{RENDER_SIZE[0]} x {RENDER_SIZE[1]}, rendered into a temporary "
                             "folder (per-frame times are of calibrate_image alone)")
        if "hard-floors" not in args.skip:
            n_frames = 10 if args.quick else 20
            t0 = time.perf_counter()
            with tempfile.TemporaryDirectory(prefix="fivepoint_hard_") as tmp:
                per_sport, render_notes = run_renders(calib, n_frames, args.limit, Path(tmp),
                                                      csv_out, tuple(args.render_seeds),
                                                      INDOOR_SPORTS, hard=True)
            timings["hard floors"] = time.perf_counter() - t0
            for sport in INDOOR_SPORTS:
                name = f"render {sport}, hard floor"
                if sport in render_notes:
                    rows.append(Row(name, "skipped", render_notes[sport]))
                if per_sport.get(sport):
                    rows += render_rows(sport, per_sport[sport], name)
            notes.append("hard floors: the indoor renders with two tones of wood, a saturated "
                         "out-of-bounds band, a logo across the centre line, another sport's "
                         "lines and the lights mirrored in the floor (render_clip(hard=True))")
        if real_outs:
            rows += confidence_rows(real_outs, wrong_court_outs)
    finally:
        csv_out.close()
    elapsed = time.perf_counter() - t_start

    title = f"Real-data benchmark: {label}"
    print(title)
    print()
    print(markdown_table(rows) if args.markdown else plain_table(rows))
    print()
    for n in notes:
        print(f"- {n}")
    print("- IoU on the WC14 template (115 x 74 yd); IoU_part: the pitch area in view, GT vs "
          "prediction; IoU_whole: the pitch warped by H_gt^-1 H_pred vs the pitch, on a grid "
          "with a one-pitch margin (fivepoint_sports/lab/evaluation.py); targets are checked on "
          "the mean with failures as 0; the ceiling row scores each GT homography's closest "
          "pinhole camera (principal point at the centre, square pixels, fitted to it over the "
          "frame) against the GT itself: the annotations are not exactly cameras, so no camera "
          "reaches 100")
    spent = ", ".join(f"{k} {v:.1f} s" for k, v in timings.items())
    print(f"- total {elapsed:.1f} s ({spent}); Python {platform.python_version()}, "
          f"numpy {np.__version__}, OpenCV {cv2.__version__}, {platform.machine()}")
    if csv_out.path is not None:
        print(f"- per-frame results: {csv_out.path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
