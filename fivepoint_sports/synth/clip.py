"""Broadcast-like clips with their truth, and the shipped samples.

Regenerate the samples (``samples/tennis_broadcast.mp4`` with its truth, and
``samples/<sport>_points.yaml`` with ``samples/<sport>_frame.jpg``)::

    python -m fivepoint_sports.synth samples/

Measure the frame rate of :func:`render_clip` per sport::

    python -m fivepoint_sports.synth --benchmark
"""

from __future__ import annotations

import json
import sys
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

import cv2
import numpy as np
import yaml

from ..courts.loader import load_court
from ..courts.model import Court
from ..outputs.camera_csv import CameraCsvWriter
from .camera_paths import CameraPath, broadcast_camera_path
from .people import People, simulate_people
from .renderer import SHUTTER_FRACTION, Renderer, check_size, clear_renderers, get_renderer

SPORTS = ("soccer", "tennis", "volleyball", "badminton", "basketball")


@dataclass(frozen=True)
class ClipResult:
    """What :func:`render_clip` wrote and how fast."""

    video: Path
    truth_csv: Path
    truth_json: Path
    frames: int
    fps: float
    size: tuple[int, int]
    court: str
    shots: int
    seconds: float
    setup_seconds: float

    @property
    def render_fps(self) -> float:
        """Frames rendered (and encoded) per second of wall time, setup included."""
        return self.frames / self.seconds if self.seconds > 0 else float("inf")


def _blur_vector(path: CameraPath, i: int) -> tuple[float, float]:
    """Image motion (px) during frame i's exposure: the central point's motion between the
    neighbouring frames of the same shot, times the shutter fraction."""
    cams = path.cameras
    lo = i - 1 if i > 0 and path.shot[i - 1] == path.shot[i] else i
    hi = i + 1 if i + 1 < len(cams) and path.shot[i + 1] == path.shot[i] else i
    if hi == lo:
        return (0.0, 0.0)
    cam = cams[i]
    X = cam.centre + cam.optical_axis * 40.0
    g = cam.backproject_to_ground(cam.principal_point[None])[0]
    if np.isfinite(g).all():
        X = np.array([g[0], g[1], 0.0])
    a, b = cams[lo].project(X[None])[0], cams[hi].project(X[None])[0]
    m = (b - a) / (hi - lo) * SHUTTER_FRACTION
    return (float(m[0]), float(m[1])) if np.isfinite(m).all() else (0.0, 0.0)


def _check_clip_args(frames: Any, seed: Any, fps: Any, size: Any, out_path: str | Path
                     ) -> tuple[float, tuple[int, int], Path]:
    """Validate :func:`render_clip`'s numbers and output path (see there); returns the frame
    rate as a float, the checked size and the video's path."""
    if isinstance(frames, bool) or not isinstance(frames, (int, np.integer)) or frames < 1:
        raise ValueError(f"`frames` must be an integer >= 1, got {frames!r}")
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
        raise ValueError(f"`seed` must be a non-negative integer, got {seed!r}")
    try:
        fps = float(fps)
    except (TypeError, ValueError):
        raise ValueError(f"`fps` must be a number, got {fps!r}") from None
    if not 0 < fps <= 240:
        raise ValueError(f"`fps` must be in (0, 240], got {fps}")
    size = check_size(size)
    out = Path(out_path)
    if out.suffix.lower() != ".mp4":
        raise ValueError(f"`out_path` must end in .mp4 (the codec is mp4v), got {str(out)!r}")
    if not out.parent.is_dir():
        raise ValueError(f"the output folder {str(out.parent)!r} does not exist; create it first")
    return fps, size, out


def _clip_court(sport_or_court: str | Path | Court, surface: str | None) -> Court:
    """The court to render (loaded by name or path), checking that it has ``surface``."""
    court = load_court(sport_or_court) if isinstance(sport_or_court, (str, Path)) else \
        sport_or_court
    if not isinstance(court, Court):
        raise ValueError(f"`sport_or_court` must be a court name or a Court, got "
                         f"{type(sport_or_court).__name__}")
    if surface is not None and surface not in court.surfaces:
        raise ValueError(f"`surface` must be one of {', '.join(court.surfaces)} for "
                         f"{court.name}, got {surface!r}")
    return court


def _write_frames(out: Path, csv_path: Path, renderer: Renderer, path: CameraPath,
                  crowd: list[People] | None, fps: float, size: tuple[int, int],
                  progress: Callable[[int, int], None] | None) -> list[dict[str, Any]]:
    """Render every frame of ``path``, writing the video ``out`` and the truth CSV; returns
    the per-frame truth points for the JSON."""
    writer = cv2.VideoWriter(str(out), cv2.VideoWriter_fourcc(*"mp4v"), fps, size)
    if not writer.isOpened():
        raise OSError(f"cannot open a video writer for {out} (codec mp4v)")
    frames_json = []
    try:
        with CameraCsvWriter(csv_path, extra_columns=("shot", "camera_name", "k1", "k2")
                             ) as table:
            for i, cam in enumerate(path.cameras):
                img, truth = renderer.render(cam, crowd[i] if crowd else None, i / fps,
                                             _blur_vector(path, i), i, path.rig[i])
                writer.write(img)
                table.write(source=out.name, frame=i, time_s=i / fps, status="ok", camera=cam,
                            n_points=truth.n_visible, reproj_rms_px=0.0, shot=int(path.shot[i]),
                            camera_name=path.rig[i])
                frames_json.append({"frame": i, "points": truth.to_json()})
                if progress is not None:
                    progress(i + 1, len(path))
    finally:
        writer.release()
    return frames_json


#: the frame width (px) at which a lens' pixel distortion is given (as lens_distortion.py
#: reads it off real frames)
LENS_REFERENCE_WIDTH = 1280


def with_zoom_lens(path: CameraPath, pincushion: float) -> CameraPath:
    """``path`` seen through a broadcast zoom lens: a pincushion of ``pincushion`` px^-2 (at a
    frame :data:`LENS_REFERENCE_WIDTH` px wide; a point ``r`` px from the centre moves out by
    ``pincushion r^3``) at the path's widest zoom, falling as the lens zooms in (a zoom lens
    bends less at its long end): ``k1 = pincushion' f f_min`` on normalised coordinates,
    ``pincushion'`` scaled to the frame's width, ``f_min`` the path's shortest focal length."""
    if not (np.isfinite(pincushion) and pincushion >= 0):
        raise ValueError(f"`lens` must be a pincushion >= 0 (px^-2), got {pincushion!r}")
    if pincushion == 0:
        return path
    scaled = pincushion * (LENS_REFERENCE_WIDTH / path.size[0]) ** 2
    f_min = min(c.focal_px for c in path.cameras)
    cameras = [c.with_lens(scaled * c.focal_px * f_min) for c in path.cameras]
    return replace(path, cameras=cameras)


def render_clip(sport_or_court: str | Court, out_path: str | Path, frames: int = 100,
                seed: int = 0, size: tuple[int, int] = (1280, 720), fps: float = 25.0, *,
                surface: str | None = None, people: bool = True, cuts: bool = True,
                hard: bool = False, lens: float = 0.0,
                progress: Callable[[int, int], None] | None = None) -> ClipResult:
    """Render a broadcast-like clip and its ground truth.

    Writes ``out_path`` (mp4, codec mp4v), ``<stem>_truth.csv`` (the camera per frame, the
    CSV of CONVENTIONS.md with extra columns ``shot`` (shot index, it increments at each cut)
    and ``camera_name`` (the rig), ``n_points`` = visible named points) and
    ``<stem>_truth.json`` (per frame every named point's ``[u, v, visible]``).

    Parameters
    ----------
    sport_or_court : str or Court
        Court name (``soccer``, ``tennis``, ...), court file path or model.
    out_path : str or Path
        The video file, ``.mp4``, in an existing folder.
    frames : int
        Number of frames (>= 1).
    seed : int
        Seed of everything random: same seed, same clip.
    size : (2,) tuple of int
        (width, height), even, 64-4096 px.
    fps : float
        Frame rate (> 0, <= 240).
    surface : str, optional
        One of the court's surfaces (e.g. tennis ``clay``).
    people, cuts : bool
        Draw players and officials; cut to other cameras now and then.
    hard : bool
        Paint an indoor floor's hard cases (see :class:`.Renderer`).
    lens : float
        A zoom lens' pincushion (px^-2 at a 1280 px frame, :func:`with_zoom_lens`; real
        broadcasts read about 7e-8); 0: a pinhole. The truth CSV's ``k1``, ``k2`` give each
        frame's.
    progress : callable, optional
        Called as ``progress(done, total)`` after each frame.

    Raises
    ------
    ValueError
        A bad argument (the message says which and why); an unknown court name raises
        :class:`~fivepoint_sports.errors.CourtFileError` (a ValueError).
    """
    t_start = time.perf_counter()
    fps, size, out = _check_clip_args(frames, seed, fps, size, out_path)
    court = _clip_court(sport_or_court, surface)
    csv_path = out.with_name(out.stem + "_truth.csv")
    json_path = out.with_name(out.stem + "_truth.json")

    path = with_zoom_lens(broadcast_camera_path(court, int(frames), fps, size, int(seed), cuts),
                          float(lens))
    crowd = simulate_people(court, path.play, fps, int(seed)) if people else None
    renderer = get_renderer(court, size, int(seed), surface, hard)
    setup = time.perf_counter() - t_start
    frames_json = _write_frames(out, csv_path, renderer, path, crowd, fps, size, progress)
    doc = {"source": out.name, "court": court.name, "surface": renderer.surface,
           "size": list(size), "fps": fps, "seed": int(seed),
           "point_kinds": dict(court.point_kinds),
           "world": {n: list(p) for n, p in court.keypoints.items()},
           "frames": frames_json}
    json_path.write_text(json.dumps(doc, separators=(",", ":")))
    seconds = time.perf_counter() - t_start
    return ClipResult(out, csv_path, json_path, int(frames), fps, size, court.name,
                      int(path.shot.max()) + 1, seconds, setup)


def make_points_sample(sport: str, path: str | Path, seed: int = 0,
                       size: tuple[int, int] = (1280, 720), image_path: str | Path | None = None,
                       frames: int = 300) -> dict[str, Any]:
    """Write a points YAML (for ``fivepoint solve``) from one rendered frame of ``sport``:
    the first frame of its broadcast path with an off-plane point and at least four ground
    points visible; every visible named point's truth pixel (0.01 px) and the truth camera.

    ``image_path`` also saves that frame (JPEG or PNG).  Returns the YAML document.
    """
    court = load_court(sport)
    size = check_size(size)
    cam_path = broadcast_camera_path(court, frames, 25.0, size, seed, cuts=True)
    crowd = simulate_people(court, cam_path.play, 25.0, seed)
    renderer = get_renderer(court, size, seed)
    off_plane = set(court.off_plane_points)
    chosen = None
    for i, cam in enumerate(cam_path.cameras):
        if i % 3:
            continue
        img, truth = renderer.render(cam, crowd[i], i / 25.0, (0.0, 0.0), i, cam_path.rig[i])
        vis = [n for n, v in zip(truth.names, truth.visible) if v]
        if any(n in off_plane for n in vis) and sum(n not in off_plane for n in vis) >= 4:
            chosen = (i, img, truth)
            break
    if chosen is None:
        raise RuntimeError(f"no frame of {sport} seed {seed} shows an off-plane point")
    i, img, truth = chosen
    cam = truth.camera
    pan, tilt, roll = cam.angles_deg
    doc = {
        "court": court.name,
        "image_size": list(size),
        "points": {n: [round(float(u), 2), round(float(v), 2)] for n, (u, v), vis in
                   zip(truth.names, truth.uv, truth.visible) if vis},
        "truth": {"focal_px": round(cam.focal_px, 4), "cam_x": round(float(cam.centre[0]), 4),
                  "cam_y": round(float(cam.centre[1]), 4), "cam_z": round(float(cam.centre[2]), 4),
                  "pan_deg": round(pan, 5), "tilt_deg": round(tilt, 5), "roll_deg": round(roll, 5)},
    }
    header = (f"# {court.name}: truth points of frame {i} of a rendered broadcast "
              f"(fivepoint_sports.synth.clip.make_points_sample({sport!r}, seed={seed}));\n"
              f"# camera {cam_path.rig[i]!r}; visible named points only, pixels rounded to 0.01.\n")
    Path(path).write_text(header + yaml.safe_dump(doc, sort_keys=False, default_flow_style=None,
                                                  width=100))
    if image_path is not None:
        cv2.imwrite(str(image_path), img, [cv2.IMWRITE_JPEG_QUALITY, 90])
    return doc


#: seeds of the shipped samples: the clip's has two cuts (main, side camera, main)
SAMPLE_CLIP_SEED, SAMPLE_POINTS_SEED = 11, 3


def write_samples(folder: str | Path = "samples") -> list[Path]:
    """Regenerate the shipped samples: the tennis clip (100 frames) with its truth, and a
    points YAML (with its frame as JPEG) per sport."""
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    written = []
    res = render_clip("tennis", folder / "tennis_broadcast.mp4", frames=100,
                      seed=SAMPLE_CLIP_SEED)
    written += [res.video, res.truth_csv, res.truth_json]
    for sport in SPORTS:
        y, j = folder / f"{sport}_points.yaml", folder / f"{sport}_frame.jpg"
        make_points_sample(sport, y, seed=SAMPLE_POINTS_SEED, image_path=j)
        written += [y, j]
    return written


def benchmark(frames: int = 50, size: tuple[int, int] = (1280, 720),
              folder: str | Path = "/tmp") -> dict[str, ClipResult]:
    """Time :func:`render_clip` per sport on one OpenCV thread."""
    cv2.setNumThreads(1)
    out = {}
    for sport in SPORTS:
        clear_renderers()
        out[sport] = render_clip(sport, Path(folder) / f"bench_{sport}.mp4", frames=frames,
                                 seed=1, size=size)
    return out


def main(argv: Sequence[str] | None = None) -> int:
    args = list(sys.argv[1:] if argv is None else argv)
    if args and args[0] == "--benchmark":
        for sport, r in benchmark().items():
            per = (r.seconds - r.setup_seconds) / r.frames
            print(f"{sport:11s} {r.render_fps:6.1f} frames/s overall, {1 / per:6.1f} frames/s "
                  f"after {r.setup_seconds:.2f} s setup ({r.frames} frames {r.size[0]}x"
                  f"{r.size[1]})")
        return 0
    for p in write_samples(args[0] if args else "samples"):
        print(p, f"{p.stat().st_size / 1e6:.2f} MB")
    return 0

