"""Speed and accuracy of the clip pipeline: cold detection on every frame against tracking, with
and without the shot's fixed camera position, and the ``fivepoint calibrate`` command end to end.

What it measures (one table; targets printed beside the figures)
----------------------------------------------------------------
For every sport (soccer, tennis, volleyball, badminton, basketball) one broadcast-like clip is
rendered (``fivepoint_sports.synth.clip.render_clip``, 1280 x 720, the sport's broadcast camera path
with its cuts, fixed seed) into a temporary folder; rendering is not timed. Each clip is then
decoded (``fivepoint_sports.batch.sources.read_frames``) and calibrated three ways, one after the
other, on one thread:

* ``cold``: ``calibrate_image`` on every frame (the court model's lines built once per clip, as
  ``fivepoint calibrate --no-track`` does);
* ``tracked``: ``Tracker(court, fix_position=False)``;
* ``tracked+fixed``: ``Tracker(court)`` (the default: once a shot's cameras agree on the
  position it is fixed and only rotation and focal are refined).

Figures per clip and mode:

* frames/s: frames / wall time of the decode + calibrate loop (decoding included; rendering,
  court loading and the ``Tracker``'s construction excluded);
* completeness: frames with status ``ok`` / frames of the clip (a frame that raises, or that
  could not be decoded, counts as failed; after a raise the tracker is replaced by a new one,
  so the next frame starts cold);
* focal error median (|f - f_true| / f_true, %), position error median (||C - C_true||, m) and
  rotation error median (deg, by the chord formula ``2 asin(||R - R_true||_F / (2 sqrt 2))``),
  over the calibrated frames, the pose as reported (CONVENTIONS.md fixes which of the two
  half-turn equivalents; no symmetric scoring);
* jitter: over the pairs of consecutive frames of one shot (the truth's ``shot`` column) both
  calibrated, the median absolute frame-to-frame change of the estimate minus that of the truth,
  for pan and tilt (deg), focal (%, relative to the earlier frame) and position (m). Positive:
  the estimate moves more than the camera did. (A median difference, not the median noise: 0
  means as steady as the truth, and an estimate that stays fixed while the camera moves shows a
  negative value.)
* methods: frames per ``method`` (5p five_point, h homography, t tracked, tf tracked_fixed,
  x failed).

``all`` rows pool the frames of the five clips (frames/s = all frames / all time). The
``fivepoint calibrate`` rows run the command (``python -m fivepoint_sports.cli calibrate CLIP
--court SPORT --csv OUT --quiet [--workers N]``, one run per clip since each has its own court)
and report the summed wall time of the five runs (Python start-up included) and the accuracy of
the CSVs it wrote. With ``--workers`` missing from ``fivepoint calibrate --help`` the 2-worker
row says "not available" and the 1-worker row runs without the option. The default chunk of a
parallel run (500 frames) holds a whole clip, so (not with ``--quick``, and where the command
has ``--chunk-frames``) a third row runs 2 workers on chunks of half a clip; its tracking starts
cold at each chunk, so its rows differ from the others'.

Targets: tracking >= 25 frames/s at 1280 x 720 on one core (both tracked modes), >= 98 %
calibrated, focal error median <= 1 %, position error median <= 0.3 m, rotation error median
<= 0.2 deg (every mode). A missed target is listed in the row's last column.

Everything runs on one thread: ``OMP_NUM_THREADS``, ``OPENBLAS_NUM_THREADS``, ``MKL_NUM_THREADS``
and ``OPENCV_FOR_THREADS_NUM`` are set to 1 before numpy is imported (the ``fivepoint``
subprocesses inherit them) and ``cv2.setNumThreads(1)``. Only the renders (untimed) run two at
a time, in separate processes.

Run
---
    python benchmarks/pipeline.py             # 120 frames per sport (3 shots each), a few minutes
    python benchmarks/pipeline.py --quick     # 40 frames per sport (one shot), cold on 8; < 1 min
    python benchmarks/pipeline.py --markdown  # the same table as Markdown
    python benchmarks/pipeline.py --out DIR   # also DIR/pipeline_frames.csv, every frame's errors

Deterministic for a given ``--seed`` (timings aside).
"""

from __future__ import annotations

import os

for _var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS",
             "OPENCV_FOR_THREADS_NUM"):
    os.environ[_var] = "1"

import cv2  # noqa: E402

cv2.setNumThreads(1)

import argparse  # noqa: E402
import csv  # noqa: E402
import math  # noqa: E402
import multiprocessing  # noqa: E402
import platform  # noqa: E402
import subprocess  # noqa: E402
import sys  # noqa: E402
import tempfile  # noqa: E402
import time  # noqa: E402
from collections.abc import Callable, Iterable  # noqa: E402
from concurrent.futures import ProcessPoolExecutor  # noqa: E402
from dataclasses import dataclass, field  # noqa: E402
from pathlib import Path  # noqa: E402
from typing import Any  # noqa: E402

import numpy as np  # noqa: E402

REPO = Path(__file__).resolve().parents[1]
if str(REPO) not in sys.path:
    sys.path.insert(0, str(REPO))

from fivepoint_sports.camera import Camera, angle_difference_deg  # noqa: E402
from fivepoint_sports.courts.loader import load_court  # noqa: E402
from fivepoint_sports.outputs.camera_csv import camera_from_row, read_camera_csv  # noqa: E402

SPORTS = ("soccer", "tennis", "volleyball", "badminton", "basketball")
SIZE = (1280, 720)
#: seed 1 gives every sport's 120-frame path three shots (main, another camera, main)
DEFAULT_SEED = 1
FULL_FRAMES, QUICK_FRAMES, QUICK_COLD_FRAMES = 120, 40, 8
MODES = ("cold", "tracked", "tracked+fixed")
TARGETS = {"fps": 25.0, "complete": 0.98, "focal": 0.01, "position_m": 0.3, "rotation_deg": 0.2}
METHOD_ABBREV = {"five_point": "5p", "homography": "h", "tracked": "t", "tracked_fixed": "tf"}


# ---------------------------------------------------------------------------------------------
# Frames and their scores


@dataclass
class TruthFrame:
    index: int
    shot: int
    camera: Camera | None


@dataclass
class Outcome:
    """One frame as a mode calibrated it."""

    index: int
    status: str
    method: str = ""
    camera: Camera | None = None
    error: str = ""
    time_s: float = math.nan

    @property
    def ok(self) -> bool:
        return self.status == "ok" and self.camera is not None


@dataclass
class Run:
    """One mode on one clip (or pooled clips)."""

    sport: str
    mode: str
    outcomes: list[Outcome]
    truth: list[TruthFrame]
    seconds: float
    note: str = ""
    groups: list[tuple[list[Outcome], list[TruthFrame]]] = field(default_factory=list)

    def __post_init__(self) -> None:
        if not self.groups:
            self.groups = [(self.outcomes, self.truth)]


def rotation_chord_deg(R1: np.ndarray, R2: np.ndarray) -> float:
    """Angle between two rotations, ``2 asin(||R1 - R2||_F / (2 sqrt 2))`` (accurate near 0)."""
    d = float(np.linalg.norm(np.asarray(R1, float) - np.asarray(R2, float)))
    return math.degrees(2.0 * math.asin(min(1.0, d / (2.0 * math.sqrt(2.0)))))


def frame_errors(est: Camera, truth: Camera) -> tuple[float, float, float]:
    """(focal relative, position m, rotation deg) of one frame."""
    return (abs(est.focal_px - truth.focal_px) / truth.focal_px,
            float(np.linalg.norm(est.centre - truth.centre)), rotation_chord_deg(est.R, truth.R))


def _changes(a: Camera, b: Camera) -> tuple[float, float, float, float]:
    """|change| from a to b: pan (deg), tilt (deg), focal (% of a's), position (m)."""
    pa, ta, _ = a.angles_deg
    pb, tb, _ = b.angles_deg
    return (abs(float(angle_difference_deg(pb, pa))), abs(tb - ta),
            100.0 * abs(b.focal_px - a.focal_px) / a.focal_px,
            float(np.linalg.norm(b.centre - a.centre)))


def _median(values: Iterable[float]) -> float:
    a = np.array([v for v in values if v is not None and math.isfinite(v)], dtype=float)
    return float(np.median(a)) if a.size else math.nan


@dataclass
class Scores:
    n: int
    n_ok: int
    focal: float
    position_m: float
    rotation_deg: float
    jitter: tuple[float, float, float, float]
    n_pairs: int
    methods: dict[str, int]
    failures: dict[str, int]

    @property
    def complete(self) -> float:
        return self.n_ok / self.n if self.n else math.nan


def score(run: Run) -> Scores:
    errs: list[tuple[float, float, float]] = []
    est_d: list[tuple[float, float, float, float]] = []
    true_d: list[tuple[float, float, float, float]] = []
    methods: dict[str, int] = {}
    failures: dict[str, int] = {}
    n = n_ok = 0
    for outcomes, truth in run.groups:
        by_index = {o.index: o for o in outcomes}
        previous: tuple[TruthFrame, Outcome] | None = None
        for t in truth:
            n += 1
            o = by_index.get(t.index) or Outcome(t.index, "missing")
            if o.ok and t.camera is not None:
                n_ok += 1
                key = METHOD_ABBREV.get(o.method, o.method or "?")
                methods[key] = methods.get(key, 0) + 1
                try:
                    errs.append(frame_errors(o.camera, t.camera))
                except (ValueError, FloatingPointError):
                    pass
            else:
                reason = o.status if o.status != "ok" else "no camera"
                failures[reason] = failures.get(reason, 0) + 1
                methods["x"] = methods.get("x", 0) + 1
            if previous is not None and previous[0].shot == t.shot and previous[1].ok and o.ok \
                    and previous[0].camera is not None and t.camera is not None:
                est_d.append(_changes(previous[1].camera, o.camera))
                true_d.append(_changes(previous[0].camera, t.camera))
            previous = (t, o)
    e = np.array(errs) if errs else np.full((1, 3), np.nan)
    jitter = tuple(_median(col_e) - _median(col_t) for col_e, col_t in
                   zip(zip(*est_d), zip(*true_d))) if est_d else (math.nan,) * 4
    return Scores(n, n_ok, _median(e[:, 0]), _median(e[:, 1]), _median(e[:, 2]),
                  jitter, len(est_d), methods, failures)  # type: ignore[arg-type]


# ---------------------------------------------------------------------------------------------
# Rendering (untimed, two at a time)


def render_one(sport: str, folder: str, frames: int, seed: int) -> tuple[str, str, float, int]:
    """Render one clip; returns (sport, error or "", seconds, shots)."""
    from fivepoint_sports.synth.clip import render_clip

    t0 = time.perf_counter()
    try:
        res = render_clip(sport, Path(folder) / f"{sport}.mp4", frames=frames, seed=seed,
                          size=SIZE)
        return sport, "", time.perf_counter() - t0, int(res.shots)
    except Exception as exc:  # a broken renderer must not stop the other clips
        return sport, f"{type(exc).__name__}: {exc}"[:160], time.perf_counter() - t0, 0


def render_all(folder: Path, frames: int, seed: int) -> dict[str, tuple[str, float, int]]:
    out: dict[str, tuple[str, float, int]] = {}
    try:
        ctx = multiprocessing.get_context("spawn")
        with ProcessPoolExecutor(max_workers=2, mp_context=ctx) as pool:
            futures = [pool.submit(render_one, s, str(folder), frames, seed) for s in SPORTS]
            for f in futures:
                sport, err, secs, shots = f.result()
                out[sport] = (err, secs, shots)
    except Exception:  # no process pool here: render in this process
        for s in SPORTS:
            if s not in out:
                sport, err, secs, shots = render_one(s, str(folder), frames, seed)
                out[sport] = (err, secs, shots)
    return out


def read_truth(folder: Path, sport: str) -> list[TruthFrame]:
    rows = read_camera_csv(folder / f"{sport}_truth.csv")
    out = []
    for i, row in enumerate(rows):
        try:
            cam = camera_from_row(row)
        except (ValueError, KeyError):
            cam = None
        out.append(TruthFrame(int(row.get("frame") or i), int(row.get("shot") or 0), cam))
    return out


# ---------------------------------------------------------------------------------------------
# The three in-process modes


def _exc_name(exc: BaseException) -> str:
    t = type(exc)
    return t.__qualname__ if t.__module__ == "builtins" else f"{t.__module__}.{t.__qualname__}"


def _one_line(text: str, n: int = 160) -> str:
    return " ".join(text.split())[:n]


def _safe_step(fn: Callable[[np.ndarray], Any], image: np.ndarray, index: int) -> Outcome:
    try:
        res = fn(image)
    except Exception as exc:
        return Outcome(index, f"raised {_exc_name(exc)}", error=_one_line(str(exc)))
    cam = getattr(res, "camera", None)
    return Outcome(index, str(getattr(res, "status", "?")), str(getattr(res, "method", "")), cam,
                   time_s=float(getattr(res, "time_s", math.nan) or math.nan))


def run_mode(mode: str, sport: str, video: Path, truth: list[TruthFrame], limit: int | None,
             ) -> Run:
    from fivepoint_sports.batch.sources import read_frames
    from fivepoint_sports.frames.cold import calibrate_image
    from fivepoint_sports.frames.tracking import Tracker
    from fivepoint_sports.register.model import model_lines

    court = load_court(sport)
    truth = truth[:limit] if limit else truth
    wanted = {t.index for t in truth}
    model = model_lines(court)
    raised = 0
    if mode == "cold":
        def step(image: np.ndarray) -> Any:
            return calibrate_image(image, court, model=model)
        make = None
    else:
        def make() -> Tracker:
            return Tracker(court, fix_position=(mode == "tracked+fixed"), model=model)
        tracker = make()

        def step(image: np.ndarray) -> Any:
            return tracker.step(image)
    outcomes: list[Outcome] = []
    t0 = time.perf_counter()
    try:
        for frame in read_frames(str(video)):
            if frame.index not in wanted:
                continue
            if frame.image is None:
                outcomes.append(Outcome(frame.index, frame.error or "unreadable"))
            else:
                o = _safe_step(step, frame.image, frame.index)
                if o.status.startswith("raised"):
                    raised += 1
                    if make is not None:  # its state is unknown after a raise: start afresh
                        tracker = make()
                outcomes.append(o)
            if limit and len(outcomes) >= len(truth):
                break
    except Exception as exc:  # the decoder itself failed: the frames not done count as failed
        outcomes.append(Outcome(-1, f"decode raised {_exc_name(exc)}", error=_one_line(str(exc))))
    seconds = time.perf_counter() - t0
    first = next((o for o in outcomes if o.error), None)
    note = f"{raised} frame(s) raised (first: frame {first.index}, {first.status[7:]}: " \
        f"{first.error})" if raised and first else ""
    return Run(sport, mode, outcomes, truth, seconds, note)


# ---------------------------------------------------------------------------------------------
# fivepoint calibrate, end to end


def _cli(args: list[str], timeout: float) -> subprocess.CompletedProcess:
    env = dict(os.environ, COLUMNS="250", NO_COLOR="1", TERM="dumb",
               PYTHONPATH=os.pathsep.join([str(REPO), os.environ.get("PYTHONPATH", "")]))
    return subprocess.run([sys.executable, "-m", "fivepoint_sports.cli", *args], cwd=REPO,
                          env=env, capture_output=True, text=True, timeout=timeout)


def cli_help() -> tuple[bool, bool, str]:
    """(``--workers`` listed, ``--chunk-frames`` listed, error or "")."""
    try:
        p = _cli(["calibrate", "--help"], 60)
    except Exception as exc:
        return False, False, f"{type(exc).__name__}: {exc}"
    if p.returncode != 0:
        tail = (p.stderr.strip().splitlines() or ["?"])[-1]
        return False, False, f"`fivepoint calibrate --help` failed: {tail}"[:200]
    return "--workers" in p.stdout, "--chunk-frames" in p.stdout, ""


def _timed_python() -> float:
    t0 = time.perf_counter()
    subprocess.run([sys.executable, "-c", "pass"], check=True)
    return time.perf_counter() - t0


def startup_s(runs: int = 5) -> float:
    """Median wall time (s) of ``fivepoint --help``: Python's start, the imports, the parse."""
    times = []
    for _ in range(runs):
        t0 = time.perf_counter()
        _cli(["--help"], 60)
        times.append(time.perf_counter() - t0)
    return float(np.median(times))


def run_cli(workers: int | None, clips: dict[str, Path], truths: dict[str, list[TruthFrame]],
            folder: Path, chunk_frames: int | None = None) -> Run:
    groups = []
    seconds = 0.0
    errors = []
    for sport, video in clips.items():
        out = folder / f"cli_w{workers or 0}_c{chunk_frames or 0}_{sport}.csv"
        args = ["calibrate", str(video), "--court", sport, "--csv", str(out), "--quiet"]
        if workers is not None:
            args += ["--workers", str(workers)]
        if chunk_frames is not None:
            args += ["--chunk-frames", str(chunk_frames)]
        t0 = time.perf_counter()
        try:
            p = _cli(args, 600)
            rc, err = p.returncode, _one_line((p.stderr.strip().splitlines() or [""])[-1])
        except Exception as exc:
            rc, err = -1, _one_line(f"{_exc_name(exc)}: {exc}")
        seconds += time.perf_counter() - t0
        outcomes = []
        if out.exists():
            try:
                for row in read_camera_csv(out):
                    try:
                        cam = camera_from_row(row)
                    except (ValueError, KeyError):
                        cam = None
                    outcomes.append(Outcome(int(row["frame"]), row.get("status", "?"),
                                            row.get("method", ""), cam))
            except (OSError, KeyError, ValueError) as exc:
                err = f"bad CSV: {exc}"
        if rc != 0:
            errors.append(f"{sport} exit {rc}: {err}"[:200])
        groups.append((outcomes, truths[sport]))
    all_out = [o for g in groups for o in g[0]]
    all_truth = [t for g in groups for t in g[1]]
    label = f"fivepoint calibrate, {workers} worker{'s' if workers != 1 else ''}" \
        if workers is not None else "fivepoint calibrate (no --workers)"
    if chunk_frames is not None:
        label += f", --chunk-frames {chunk_frames}"
    return Run("all", label, all_out, all_truth, seconds, "; ".join(errors), groups)


def same_rows(a: Run, b: Run) -> bool:
    """Whether two runs gave the same status and (to 1e-6) camera on every frame."""
    def key(run: Run) -> list[tuple]:
        out = []
        for outcomes, _ in run.groups:
            for o in outcomes:
                c = o.camera
                out.append((o.index, o.status) + (() if c is None else tuple(np.round(
                    np.r_[c.focal_px / 1e3, c.centre, c.R.ravel()], 6))))
        return out
    return key(a) == key(b)


# ---------------------------------------------------------------------------------------------
# The table


HEADERS = ("sport", "mode", "frames", "time s", "frames/s", "ok %", "focal %", "pos m",
           "rot deg", "jit pan", "jit tilt", "jit f %", "jit pos m", "methods", "missed")
TARGET_ROW = ("target", "", "", "", ">= 25 (track)", ">= 98", "<= 1", "<= 0.3", "<= 0.2",
              "", "", "", "", "", "")


def _f(x: float, digits: int) -> str:
    return "-" if x is None or not math.isfinite(x) else f"{x:.{digits}f}"


def row_cells(run: Run, fps_target: bool) -> tuple[str, ...]:
    s = score(run)
    fps = s.n / run.seconds if run.seconds > 0 and s.n else math.nan
    missed = []
    if fps_target and not fps >= TARGETS["fps"]:
        missed.append("fps")
    for key, value, ok in (("ok", s.complete, s.complete >= TARGETS["complete"]),
                           ("focal", s.focal, s.focal <= TARGETS["focal"]),
                           ("pos", s.position_m, s.position_m <= TARGETS["position_m"]),
                           ("rot", s.rotation_deg, s.rotation_deg <= TARGETS["rotation_deg"])):
        if not (math.isfinite(value) and ok):
            missed.append(key)
    order = ("5p", "h", "t", "tf", "x")
    methods = " ".join(f"{k}{s.methods[k]}" for k in order if s.methods.get(k)) + "".join(
        f" {k}{v}" for k, v in s.methods.items() if k not in order)
    jp, jt, jf, jc = s.jitter
    return (run.sport, run.mode, str(s.n), _f(run.seconds, 1), _f(fps, 1),
            _f(100 * s.complete, 1), _f(100 * s.focal, 2), _f(s.position_m, 3),
            _f(s.rotation_deg, 3), _f(jp, 4), _f(jt, 4), _f(jf, 3), _f(jc, 3), methods,
            ", ".join(missed))


def plain_table(rows: list[tuple[str, ...]]) -> str:
    widths = [max(len(r[i]) for r in [HEADERS, *rows]) for i in range(len(HEADERS))]
    right = set(range(2, 13))

    def fmt(r: tuple[str, ...]) -> str:
        return "  ".join(c.rjust(w) if i in right else c.ljust(w)
                         for i, (c, w) in enumerate(zip(r, widths))).rstrip()

    lines = [fmt(HEADERS), "  ".join("-" * w for w in widths)]
    previous = None
    for r in rows:
        if previous is not None and r[0] != previous:
            lines.append("")
        previous = r[0]
        lines.append(fmt(r))
    return "\n".join(lines)


def markdown_table(rows: list[tuple[str, ...]]) -> str:
    align = ["---" if i in (0, 1, 13, 14) else "---:" for i in range(len(HEADERS))]
    lines = ["| " + " | ".join(HEADERS) + " |", "| " + " | ".join(align) + " |"]
    lines += ["| " + " | ".join(c.replace("|", "\\|") for c in r) + " |" for r in rows]
    return "\n".join(lines)


def write_frames_csv(path: Path, runs: list[Run]) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    with open(path, "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["sport", "mode", "frame", "shot", "status", "method", "focal_rel_err",
                    "position_err_m", "rotation_err_deg", "focal_px", "cam_x", "cam_y", "cam_z",
                    "pan_deg", "tilt_deg", "roll_deg", "error"])
        for run in runs:
            for outcomes, truth in run.groups:
                by_index = {o.index: o for o in outcomes}
                sport = run.sport
                for t in truth:
                    o = by_index.get(t.index) or Outcome(t.index, "missing")
                    e: tuple[Any, ...] = ("", "", "")
                    c: tuple[Any, ...] = ("",) * 7
                    if o.ok and t.camera is not None:
                        e = tuple(f"{v:.6g}" for v in frame_errors(o.camera, t.camera))
                        c = tuple(f"{v:.6g}" for v in (o.camera.focal_px, *o.camera.centre,
                                                       *o.camera.angles_deg))
                    w.writerow([sport, run.mode, t.index, t.shot, o.status, o.method, *e, *c,
                                o.error])


# ---------------------------------------------------------------------------------------------
# Main


def _loadavg() -> str:
    try:
        return f"{os.getloadavg()[0]:.1f}"
    except (OSError, AttributeError):
        return "?"


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--quick", action="store_true",
                        help=f"{QUICK_FRAMES} frames per sport, cold detection on the first "
                             f"{QUICK_COLD_FRAMES} (default {FULL_FRAMES}, every frame)")
    parser.add_argument("--markdown", action="store_true", help="print the table as Markdown")
    parser.add_argument("--seed", type=int, default=DEFAULT_SEED, help="render seed")
    parser.add_argument("--frames", type=int, default=None, help="frames per sport")
    parser.add_argument("--cold-frames", type=int, default=None,
                        help="cold detection on the first N frames only")
    parser.add_argument("--no-cli", action="store_true", help="leave out fivepoint calibrate")
    parser.add_argument("--out", type=Path, default=None,
                        help="write every frame's result to DIR/pipeline_frames.csv")
    args = parser.parse_args(argv)
    frames = args.frames or (QUICK_FRAMES if args.quick else FULL_FRAMES)
    cold_limit = args.cold_frames or (QUICK_COLD_FRAMES if args.quick else None)
    if cold_limit is not None and cold_limit >= frames:
        cold_limit = None

    t_start = time.perf_counter()
    load_before = _loadavg()
    rows: list[tuple[str, ...]] = [TARGET_ROW]
    notes: list[str] = []
    runs: list[Run] = []
    with tempfile.TemporaryDirectory(prefix="fivepoint_pipeline_") as tmp_name:
        tmp = Path(tmp_name)
        t0 = time.perf_counter()
        rendered = render_all(tmp, frames, args.seed)
        render_s = time.perf_counter() - t0
        by_mode: dict[str, list[Run]] = {m: [] for m in MODES}
        clips: dict[str, Path] = {}
        truths: dict[str, list[TruthFrame]] = {}
        shots: dict[str, int] = {}
        for sport in SPORTS:
            err, _, n_shots = rendered.get(sport, ("not rendered", 0.0, 0))
            truth: list[TruthFrame] = []
            if not err:
                try:
                    truth = read_truth(tmp, sport)
                except Exception as exc:
                    err = f"truth unreadable: {type(exc).__name__}: {exc}"[:160]
            if err:
                rows.append((sport, "render failed", "", "", "", "", "", "", "", "", "", "",
                             "", err, ""))
                continue
            clips[sport], truths[sport], shots[sport] = tmp / f"{sport}.mp4", truth, n_shots
            for mode in MODES:
                run = run_mode(mode, sport, clips[sport], truth,
                               cold_limit if mode == "cold" else None)
                by_mode[mode].append(run)
                runs.append(run)
                rows.append(row_cells(run, mode != "cold"))
                if run.note:
                    notes.append(f"{sport} {mode}: {run.note}")
        for mode in MODES:
            if by_mode[mode]:
                pooled = Run("all", mode, [o for r in by_mode[mode] for o in r.outcomes],
                             [t for r in by_mode[mode] for t in r.truth],
                             sum(r.seconds for r in by_mode[mode]),
                             groups=[g for r in by_mode[mode] for g in r.groups])
                rows.append(row_cells(pooled, mode != "cold"))
                if mode != "cold":
                    steps = [1e3 * o.time_s for o in pooled.outcomes
                             if o.method in ("tracked", "tracked_fixed")]
                    colds = [1e3 * o.time_s for o in pooled.outcomes
                             if o.method not in ("tracked", "tracked_fixed")]
                    notes.append(f"{mode}: a tracked frame takes {_median(steps):.1f} ms "
                                 f"(median of {len(steps)}, FrameResult.time_s, decoding "
                                 f"excluded); its {len(colds)} other frames (cold starts and "
                                 f"failures) {_median(colds):.0f} ms")
        cli_runs: list[Run] = []
        bare = _median([_timed_python() for _ in range(5)])
        notes.append(f"start-up: `fivepoint --help` {startup_s():.2f} s (median of 5; "
                     f"Python alone {bare:.2f} s)")
        if args.no_cli:
            notes.append("fivepoint calibrate: left out (--no-cli)")
        elif clips:
            has_workers, has_chunks, help_error = cli_help()
            if help_error:
                for label in ("fivepoint calibrate, 1 worker", "fivepoint calibrate, 2 workers"):
                    rows.append(("all (CLI)", label, "", "", "", "", "", "", "", "", "", "", "",
                                 f"failed: {help_error}", ""))
            else:
                plan: list[tuple[int | None, int | None]] = [(1, None), (2, None)] \
                    if has_workers else [(None, None)]
                if has_workers and has_chunks and not args.quick:
                    # the default chunk (500 frames) holds a whole clip: 2 workers can only
                    # help a single clip when it is split
                    plan.append((2, max(frames // 2, 1)))
                for workers, chunk in plan:
                    run = run_cli(workers, clips, truths, tmp, chunk)
                    cli_runs.append(run)
                    runs.append(run)
                    cells = row_cells(run, False)
                    missed = ", ".join(x for x in ("run failed" if run.note else "", cells[14])
                                       if x)
                    rows.append(("all (CLI)",) + cells[1:14] + (missed,))
                    if run.note:
                        notes.append(f"{run.mode}: {run.note}")
                if not has_workers:
                    rows.append(("all (CLI)", "fivepoint calibrate, 2 workers", "", "", "", "",
                                 "", "", "", "", "", "", "", "not available (no --workers in "
                                 "`fivepoint calibrate --help`)", ""))
                for other in cli_runs[1:]:
                    if cli_runs[0].note or other.note or other.seconds <= 0:
                        continue
                    same = "identical" if same_rows(cli_runs[0], other) else "differ"
                    notes.append(f"{other.mode}: {cli_runs[0].seconds / other.seconds:.2f}x "
                                 f"the speed of 1 worker; rows {same} to 1 worker's")
                fixed = by_mode["tracked+fixed"]
                if cli_runs and not cli_runs[0].note and fixed:
                    in_proc = Run("all", "x", [], [], 0.0,
                                  groups=[(r.outcomes, r.truth) for r in fixed])
                    notes.append("fivepoint calibrate (first CLI row) vs in-process "
                                 "Tracker(court): rows "
                                 f"{'identical' if same_rows(cli_runs[0], in_proc) else 'DIFFER'}")
        if args.out is not None:
            write_frames_csv(args.out / "pipeline_frames.csv", runs)
            notes.append(f"per-frame results in {args.out / 'pipeline_frames.csv'}")
    total_s = time.perf_counter() - t_start

    shots_txt = ", ".join(f"{s} {n}" for s, n in shots.items())
    print(f"Pipeline benchmark: {frames} frames per sport at {SIZE[0]}x{SIZE[1]}, seed "
          f"{args.seed} (shots: {shots_txt or '-'}); one thread; "
          f"{platform.processor() or platform.machine()}, Python {platform.python_version()}, "
          f"OpenCV {cv2.__version__}, numpy {np.__version__}; {os.cpu_count()} CPUs, load "
          f"average {load_before} at the start, {_loadavg()} at the end")
    print()
    print(markdown_table(rows) if args.markdown else plain_table(rows))
    print()
    cold_txt = f"the first {cold_limit} frames" if cold_limit else "every frame"
    base_notes = [
        f"cold = calibrate_image on {cold_txt}; tracked = Tracker(fix_position=False); "
        "tracked+fixed = Tracker() (default); frames/s = frames / (decode + calibrate) wall "
        "time on one thread, rendering excluded",
        "errors are medians over calibrated frames (pose as reported, no half-turn); ok % "
        "counts a raised or undecoded frame as failed; jitter = median |frame-to-frame change| "
        "of the estimate minus that of the truth, within shots (pan/tilt deg, focal %, "
        "position m)",
        "methods: 5p five_point, h homography (cold), t tracked, tf tracked_fixed, x failed",
        "fivepoint calibrate: one run per clip (each its own --court), summed wall time "
        "including Python start-up, errors from the CSVs it wrote",
    ]
    for n in base_notes + notes:
        print(f"- {n}")
    print(f"- rendering {render_s:.0f} s (two at a time, untimed); total {total_s:.0f} s")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
