"""Speed and accuracy of the five-point solver against PoseLib's P4Pf and COLMAP's pose estimator.

What it measures
----------------
* **Speed** (median of many timed calls after a warm-up, ``time.perf_counter_ns``, in µs) on the
  paper's simulated camera (Chen 2016, Sec. VII-A, 1600 x 900), each call on another of 200
  frames with sigma = 1 px noise (refine's iterations depend on the noise):

  - ``solve_five_point`` on one frame;
  - ``solve_five_point_batch`` on N = 10,000 frames, reported per frame;
  - ``refine`` (bundle adjustment of f, R, C) over the five points, started from the noisy
    five-point solution;
  - ``poselib.p4pf`` run on the four subsets "three ground points + E", keeping the solution that
    reprojects the left-out ground point best (the whole thing is timed);
  - ``pycolmap.estimate_and_refine_absolute_pose`` with ``estimate_focal_length`` and
    ``refine_focal_length`` (SIMPLE_PINHOLE, principal point at the image centre, LO-RANSAC with
    P4Pf on the five points, then the Ceres refinement).

  Targets for our rows: solve <= 50 µs, batch <= 5 µs per frame, refine <= 600 µs.

* **Accuracy** at sigma = 1 px Gaussian pixel noise, every method on the *same* noisy points:
  the paper's camera plus random broadcast-like cameras (20-80 m away, 5-30 m high, focal
  1500-6000 px, 1280 x 720 images, principal point at the centre) looking at four ground points
  spread over the visible court and one point 1-3 m above the ground, all inside the image.
  Reported: median and mean relative focal error (%), median camera-position error (m), median
  rotation error (deg, the angle of R_est R_true^T) and failures (no camera returned).

* **Exact-data check**: before anything else every method must recover the true camera from
  noise-free points (the paper's camera and a few random ones); otherwise its row says WARNING.
  This guards the conversions: PoseLib and COLMAP use ``x_cam = R X + t`` (so C = -R^T t), and
  PoseLib's P4Pf returns its focal in the units of the image points given to it (here pixels
  relative to the principal point).

COLMAP is run with its defaults apart from ``estimate_focal_length``, ``refine_focal_length`` and
a fixed RANSAC seed: its refinement uses a Cauchy loss of scale 1 px (not plain least squares), and
its RANSAC threshold of 12 px makes it fail when no P4Pf sample explains the fifth point that well.

PoseLib and pycolmap are optional (``pip install -e ".[bench]"``); without them their rows say
"not installed".

Run
---
    python benchmarks/solver.py              # 500 accuracy trials, a few seconds
    python benchmarks/solver.py --quick      # 200 trials, fewer timing runs
    python benchmarks/solver.py --markdown   # the same table as Markdown, for the README

Deterministic for a given ``--seed`` (timings aside).
"""

from __future__ import annotations

import argparse
import math
import platform
import statistics
import sys
import time
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from fivepoint_sports.camera import Camera, rodrigues
from fivepoint_sports.errors import DegenerateConfigurationError
from fivepoint_sports.lab.paper_simulation import paper_camera, paper_points
from fivepoint_sports.solve.five_point import solve_five_point, solve_five_point_batch
from fivepoint_sports.solve.refine import refine

try:
    import poselib
except ImportError:  # optional
    poselib = None
try:
    import pycolmap
except ImportError:  # optional
    pycolmap = None

SIGMA_PX = 1.0
IMAGE_SIZE = (1280, 720)
BATCH_N = 10_000
#: noisy frames of the paper's camera the single-frame timings cycle through
TIMING_FRAMES = 200
TARGETS_US = {"solve": 50.0, "batch": 5.0, "refine": 600.0}
#: subsets "three ground points + E" given to P4Pf, and the ground point each leaves out
P4PF_SUBSETS = tuple(((*(j for j in range(4) if j != left_out), 4), left_out)
                     for left_out in (3, 2, 1, 0))
#: exact-data tolerances: relative focal, position relative to the camera's distance, rotation
EXACT_TOL = {"focal_rel": 1e-6, "position_rel": 1e-6, "rotation_deg": 1e-5}


# -- scenes -----------------------------------------------------------------------------------
@dataclass(frozen=True)
class Scene:
    camera: Camera
    world: np.ndarray  # (5, 3): A-D on the ground, E above it
    image_size: tuple[int, int]

    @property
    def exact(self) -> np.ndarray:
        return self.camera.project(self.world)


def paper_scene() -> Scene:
    from fivepoint_sports.lab.paper_simulation import IMAGE_SIZE as PAPER_IMAGE_SIZE

    return Scene(paper_camera(), paper_points()[0], PAPER_IMAGE_SIZE)


def _inside(uv: np.ndarray, size: tuple[int, int], margin: float = 0.0) -> bool:
    return bool(np.isfinite(uv).all() and (uv[:, 0] >= margin).all()
                and (uv[:, 0] <= size[0] - margin).all() and (uv[:, 1] >= margin).all()
                and (uv[:, 1] <= size[1] - margin).all())


def random_scene(rng: np.random.Generator) -> Scene:
    """A broadcast-like camera and five court points seen by it (rejection sampling)."""
    w, h = IMAGE_SIZE
    pp = np.array([w / 2, h / 2])
    margin = 10.0
    while True:
        focal = rng.uniform(1500.0, 6000.0)
        distance = rng.uniform(20.0, 80.0)
        height = rng.uniform(5.0, 30.0)
        azimuth = rng.uniform(-math.pi, math.pi)
        target = np.array([*rng.uniform(-20.0, 20.0, 2), 0.0])
        centre = target + [distance * math.cos(azimuth), distance * math.sin(azimuth), height]
        camera = Camera.look_at(centre, target, focal, pp, roll_deg=rng.uniform(-3.0, 3.0))
        # one ground point per image quadrant, kept apart from the centre lines: spread over
        # the visible court
        lo = np.array([[margin, margin], [0.6 * w, margin], [0.6 * w, 0.6 * h], [margin, 0.6 * h]])
        uv = lo + rng.uniform(0.0, 1.0, (4, 2)) * [0.4 * w - margin, 0.4 * h - margin]
        ground = camera.backproject_to_ground(uv)
        if not np.isfinite(ground).all():
            continue
        if (np.linalg.norm(ground - centre[:2], axis=1) > 3.0 * distance).any():
            continue  # points near the horizon: not court points
        foot = camera.backproject_to_ground(rng.uniform([margin, h * 0.3], [w - margin, h - margin],
                                                        size=(1, 2)))
        if not np.isfinite(foot).all():
            continue
        world = np.vstack([np.column_stack([ground, np.zeros(4)]),
                           [foot[0, 0], foot[0, 1], rng.uniform(1.0, 3.0)]])
        if _inside(camera.project(world), IMAGE_SIZE):
            return Scene(camera, world, IMAGE_SIZE)


# -- errors -----------------------------------------------------------------------------------
def rotation_error_deg(R_est: np.ndarray, R_true: np.ndarray) -> float:
    """Angle of R_est R_true^T, from ||R_est - R_true||_F = 2 sqrt(2) sin(angle / 2) (accurate
    for small angles, unlike the arccos of the trace)."""
    s = float(np.linalg.norm(R_est - R_true)) / (2.0 * math.sqrt(2.0))
    return math.degrees(2.0 * math.asin(min(1.0, s)))


def camera_errors(est: Camera, truth: Camera) -> tuple[float, float, float]:
    """(relative focal error, position error m, rotation error deg)."""
    return (abs(est.focal_px - truth.focal_px) / truth.focal_px,
            float(np.linalg.norm(est.centre - truth.centre)),
            rotation_error_deg(est.R, truth.R))


# -- methods: (5, 2) pixels, (5, 3) metres, principal point, image size -> Camera or None -------
def run_five_point(x: np.ndarray, X: np.ndarray, pp: np.ndarray, size: tuple) -> Camera | None:
    try:
        return solve_five_point(x, X, pp)
    except DegenerateConfigurationError:
        return None


def run_five_point_ba(x: np.ndarray, X: np.ndarray, pp: np.ndarray, size: tuple) -> Camera | None:
    try:
        return refine(solve_five_point(x, X, pp), x, X)
    except DegenerateConfigurationError:
        return None


def scipy_refine(start: Camera, x: np.ndarray, X: np.ndarray) -> Camera:
    """The same bundle adjustment (f, rotation vector about the start, C; plain least squares)
    with scipy's Levenberg-Marquardt and its finite-difference Jacobian: the baseline that the
    hand-written `refine` is meant to beat."""
    from scipy.optimize import least_squares

    def cam_of(p: np.ndarray) -> Camera:
        return Camera(p[0], rodrigues(p[1:4]) @ start.R, p[4:], start.principal_point)

    def fun(p: np.ndarray) -> np.ndarray:
        return (cam_of(p).project(X) - x).ravel()

    p0 = np.concatenate([[start.focal_px], np.zeros(3), start.centre])
    return cam_of(least_squares(fun, p0, method="lm").x)


def run_scipy_ba(x: np.ndarray, X: np.ndarray, pp: np.ndarray, size: tuple) -> Camera | None:
    try:
        return scipy_refine(solve_five_point(x, X, pp), x, X)
    except DegenerateConfigurationError:
        return None


def _from_world_to_cam(R: np.ndarray, t: np.ndarray, focal: float, pp: np.ndarray) -> Camera:
    """PoseLib / COLMAP ``x_cam = R X + t`` -> our ``x_cam = R (X - C)``, C = -R^T t."""
    R = np.asarray(R, dtype=float)
    return Camera(float(focal), R, -R.T @ np.asarray(t, dtype=float).reshape(3), pp)


def run_p4pf(x: np.ndarray, X: np.ndarray, pp: np.ndarray, size: tuple) -> Camera | None:
    """P4Pf on each "three ground points + E" subset; the solution that reprojects the left-out
    ground point best wins. P4Pf gets pixels relative to the principal point and returns its
    focal in those units, i.e. pixels."""
    xc = x - pp
    best, best_err = None, math.inf
    for subset, left_out in P4PF_SUBSETS:
        idx = list(subset)
        poses, focals = poselib.p4pf(xc[idx], X[idx], True)
        for pose, f in zip(poses, focals, strict=True):
            if not (f > 0 and math.isfinite(f)):
                continue
            Xc = pose.R @ X[left_out] + pose.t
            if Xc[2] <= 0:
                continue
            err = math.hypot(f * Xc[0] / Xc[2] - xc[left_out, 0],
                             f * Xc[1] / Xc[2] - xc[left_out, 1])
            if err < best_err:
                best, best_err = (pose.R, pose.t, f), err
    if best is None:
        return None
    return _from_world_to_cam(best[0], best[1], best[2], pp)


_COLMAP_OPTIONS: dict = {}


def _colmap_options() -> tuple:
    if not _COLMAP_OPTIONS:
        est = pycolmap.AbsolutePoseEstimationOptions()
        est.estimate_focal_length = True
        est.ransac.random_seed = 0  # deterministic RANSAC
        ref = pycolmap.AbsolutePoseRefinementOptions()
        ref.refine_focal_length = True  # off by default
        _COLMAP_OPTIONS.update(est=est, ref=ref)
    return _COLMAP_OPTIONS["est"], _COLMAP_OPTIONS["ref"]


def run_pycolmap(x: np.ndarray, X: np.ndarray, pp: np.ndarray, size: tuple) -> Camera | None:
    """COLMAP's LO-RANSAC (P4Pf minimal solver) + Ceres refinement of pose and focal. The camera
    is updated in place with the estimated focal; the initial focal value does not matter."""
    est, ref = _colmap_options()
    cam = pycolmap.Camera(model="SIMPLE_PINHOLE", width=int(size[0]), height=int(size[1]),
                          params=[float(max(size)), float(pp[0]), float(pp[1])])
    result = pycolmap.estimate_and_refine_absolute_pose(x, X, cam, est, ref)
    if result is None:
        return None
    pose = result["cam_from_world"]
    return _from_world_to_cam(pose.rotation.matrix(), pose.translation, cam.params[0], pp)


@dataclass
class Method:
    name: str
    run: Callable | None  # None: not installed
    target_key: str | None = None
    time_us: float | None = None
    time_error: str | None = None
    errors: list = field(default_factory=list)
    failures: int = 0
    exact_worst: tuple | None = None  # worst (focal rel, position rel, rotation deg)
    exact_failures: int = 0
    exact_total: int = 0


# -- timing -----------------------------------------------------------------------------------
def median_time_us(fn: Callable[[int], object], runs: int, warmup: int, inputs: int = 1) -> float:
    """Median wall time of ``fn(k)`` in µs, k cycling over ``inputs`` prepared inputs."""
    for k in range(warmup):
        fn(k % inputs)
    samples = []
    for k in range(runs):
        i = k % inputs
        t0 = time.perf_counter_ns()
        fn(i)
        samples.append(time.perf_counter_ns() - t0)
    return statistics.median(samples) / 1000.0


# -- benchmark --------------------------------------------------------------------------------
def exact_check(method: Method, scenes: list[Scene]) -> None:
    worst = np.zeros(3)
    method.exact_total = len(scenes)
    for scene in scenes:
        pp = scene.camera.principal_point
        est = method.run(scene.exact, scene.world, pp, scene.image_size)
        if est is None:
            method.exact_failures += 1
            continue
        df, dc, dr = camera_errors(est, scene.camera)
        dist = float(np.linalg.norm(scene.camera.centre - scene.world[:4].mean(axis=0)))
        worst = np.maximum(worst, [df, dc / dist, dr])
    method.exact_worst = tuple(worst)


def exact_ok(method: Method) -> bool:
    w = method.exact_worst
    return (method.exact_failures == 0 and w is not None and w[0] <= EXACT_TOL["focal_rel"]
            and w[1] <= EXACT_TOL["position_rel"] and w[2] <= EXACT_TOL["rotation_deg"])


def benchmark(trials: int, quick: bool, seed: int) -> tuple[list[Method], dict]:
    rng = np.random.default_rng(seed)
    methods = [
        Method("5P-calib (solve_five_point)", run_five_point, "solve"),
        Method("5P-calib batch, per frame (N = 10,000)", None, "batch"),
        Method("5P-calib + BA (refine, 5 points)", run_five_point_ba, "refine"),
        Method("5P-calib + scipy least_squares (same BA)", run_scipy_ba),
        Method("poselib p4pf (4 subsets, best by 5th point)",
               run_p4pf if poselib is not None else None),
        Method("pycolmap (P4Pf RANSAC + focal refine)",
               run_pycolmap if pycolmap is not None else None),
    ]
    batch = methods[1]

    # scenes: the paper's camera, then random broadcast cameras; noise drawn once, shared
    scenes = [paper_scene()] + [random_scene(rng) for _ in range(trials - 1)]
    noisy = [s.exact + rng.normal(0.0, SIGMA_PX, (5, 2)) for s in scenes]

    # 0. exact data: every method must return the true camera
    check_scenes = scenes[:25]
    for m in methods:
        if m.run is not None:
            exact_check(m, check_scenes)
    xs = np.stack([s.exact for s in check_scenes])
    cams = solve_five_point_batch(xs, np.stack([s.world for s in check_scenes]),
                                  np.stack([s.camera.principal_point for s in check_scenes]))
    worst = np.zeros(3)
    batch.exact_total = len(check_scenes)
    for i, s in enumerate(check_scenes):
        if not cams.ok[i]:
            batch.exact_failures += 1
            continue
        df, dc, dr = camera_errors(cams[i], s.camera)
        dist = float(np.linalg.norm(s.camera.centre - s.world[:4].mean(axis=0)))
        worst = np.maximum(worst, [df, dc / dist, dr])
    batch.exact_worst = tuple(worst)

    # 1. accuracy, same noisy points for every method
    for m in methods:
        if m.run is None:
            continue
        for scene, x in zip(scenes, noisy, strict=True):
            est = m.run(x, scene.world, scene.camera.principal_point, scene.image_size)
            if est is None:
                m.failures += 1
            else:
                m.errors.append(camera_errors(est, scene.camera))
    cams = solve_five_point_batch(np.stack(noisy), np.stack([s.world for s in scenes]),
                                  np.stack([s.camera.principal_point for s in scenes]))
    for i, scene in enumerate(scenes):
        if cams.ok[i]:
            batch.errors.append(camera_errors(cams[i], scene.camera))
        else:
            batch.failures += 1

    # 2. speed, on the paper's camera with sigma = 1 px: each call gets another noisy frame
    # (the iterations of refine, and the solver's route, depend on the noise)
    paper = scenes[0]
    pp, X, size = paper.camera.principal_point, paper.world, paper.image_size
    trng = np.random.default_rng(seed + 1)
    xt = paper.exact + trng.normal(0.0, SIGMA_PX, (TIMING_FRAMES, 5, 2))
    starts = []
    for x in xt:
        try:
            starts.append((x, solve_five_point(x, X, pp)))
        except DegenerateConfigurationError:
            pass
    if not starts:
        methods[2].time_error = "no five-point start"
    runs = 1000 if quick else 5000
    xb = paper.exact + trng.normal(0.0, SIGMA_PX, (BATCH_N, 5, 2))
    timed = [
        (methods[0], lambda i: solve_five_point(xt[i], X, pp), runs, len(xt), 1),
        (batch, lambda i: solve_five_point_batch(xb, X, pp), 8 if quick else 30, 1, BATCH_N),
        (methods[2], lambda i: refine(starts[i][1], starts[i][0], X), runs // 3, len(starts), 1),
        (methods[3], lambda i: scipy_refine(starts[i][1], starts[i][0], X), runs // 10,
         len(starts), 1),
        (methods[4], lambda i: run_p4pf(xt[i], X, pp, size), runs, len(xt), 1),
        (methods[5], lambda i: run_pycolmap(xt[i], X, pp, size), runs // 3, len(xt), 1),
    ]
    for m, fn, n, inputs, per in timed:
        if m.time_error or (m.run is None and m is not batch):
            continue
        try:
            m.time_us = median_time_us(fn, n, max(2, n // 10), inputs) / per
        except Exception as exc:  # report, don't crash: the table is still useful
            m.time_error = f"{type(exc).__name__}: {exc}"
    info = {"trials": trials, "seed": seed, "exact_scenes": len(check_scenes)}
    return methods, info


# -- output -----------------------------------------------------------------------------------
HEADERS = ("Method", "Time (µs)", "Target (µs)", "Median focal err (%)", "Mean focal err (%)",
           "Median pos. err (m)", "Median rot. err (deg)", "Failures", "Exact-data check")


def rows(methods: list[Method], trials: int) -> list[tuple[str, ...]]:
    out = []
    for m in methods:
        if m.run is None and m.target_key != "batch":
            out.append((m.name, "not installed", "", "", "", "", "", "", "not installed"))
            continue
        target = TARGETS_US.get(m.target_key) if m.target_key else None
        tgt = f"<= {target:g}" if target is not None else ""
        if m.time_us is None:
            t = f"error ({m.time_error[:60]})" if m.time_error else "-"
        else:
            t = f"{m.time_us:.1f}" if m.time_us < 1000 else f"{m.time_us:,.0f}"
            if target is not None:
                tgt += " (met)" if m.time_us <= target else " (MISSED)"
        if m.errors:
            e = np.array(m.errors)
            acc = (f"{100 * np.median(e[:, 0]):.2f}", f"{100 * np.mean(e[:, 0]):.2f}",
                   f"{np.median(e[:, 1]):.3f}", f"{np.median(e[:, 2]):.3f}")
        else:
            acc = ("-", "-", "-", "-")
        w = m.exact_worst
        if exact_ok(m):
            check = f"ok (df/f {w[0]:.0e}, rot {w[2]:.0e} deg)"
        elif m.exact_failures == m.exact_total:
            check = f"WARNING: no camera on any of {m.exact_total} exact scenes"
        else:
            check = (f"WARNING: {m.exact_failures}/{m.exact_total} failed, worst df/f "
                     f"{w[0]:.1e}, dC/dist {w[1]:.1e}, rot {w[2]:.1e} deg")
        out.append((m.name, t, tgt, *acc, f"{m.failures}/{trials}", check))
    return out


def plain_table(table: list[tuple[str, ...]]) -> str:
    widths = [max(len(r[i]) for r in [HEADERS, *table]) for i in range(len(HEADERS))]
    line = "  ".join("-" * w for w in widths)
    fmt = [f"{h:<{w}}" for h, w in zip(HEADERS, widths, strict=True)]
    lines = ["  ".join(fmt).rstrip(), line]
    for r in table:
        cells = [f"{c:<{w}}" if i in (0, 2, 8) else f"{c:>{w}}"
                 for i, (c, w) in enumerate(zip(r, widths, strict=True))]
        lines.append("  ".join(cells).rstrip())
    return "\n".join(lines)


def markdown_table(table: list[tuple[str, ...]]) -> str:
    align = ["---", "---:", "---", "---:", "---:", "---:", "---:", "---:", "---"]
    lines = ["| " + " | ".join(h.replace("|", "\\|") for h in HEADERS) + " |",
             "| " + " | ".join(align) + " |"]
    lines += ["| " + " | ".join(c.replace("|", "\\|") for c in r) + " |" for r in table]
    return "\n".join(lines)


def versions() -> str:
    parts = [f"Python {platform.python_version()}", f"numpy {np.__version__}"]
    parts.append(f"poselib {getattr(poselib, '__version__', '?')}" if poselib is not None
                 else "poselib not installed")
    parts.append(f"pycolmap {pycolmap.__version__}" if pycolmap is not None
                 else "pycolmap not installed")
    return ", ".join(parts) + f"; {platform.machine()}"


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--quick", action="store_true", help="200 trials, fewer timing runs")
    parser.add_argument("--markdown", action="store_true", help="print the table as Markdown")
    parser.add_argument("--trials", type=int, default=None, help="accuracy trials (500; 200 quick)")
    parser.add_argument("--seed", type=int, default=2016)
    args = parser.parse_args(argv)
    trials = args.trials or (200 if args.quick else 500)
    t0 = time.perf_counter()
    methods, info = benchmark(trials, args.quick, args.seed)
    elapsed = time.perf_counter() - t0
    table = rows(methods, trials)
    title = (f"Five-point calibration benchmark: sigma = {SIGMA_PX:g} px, {trials} trials "
             f"(paper's camera + broadcast cameras 20-80 m away, 5-30 m high, f 1500-6000 px), "
             f"seed {info['seed']}; times: median over calls on {TIMING_FRAMES} noisy frames of "
             f"the paper's camera; {versions()}")
    notes = ("Accuracy over the trials each method solved. 'Exact-data check': recovery of the "
             f"true camera from noise-free points on {info['exact_scenes']} scenes (tolerances: "
             f"df/f {EXACT_TOL['focal_rel']:g}, dC/distance {EXACT_TOL['position_rel']:g}, "
             f"rotation {EXACT_TOL['rotation_deg']:g} deg). "
             "Refine time excludes the five-point start.")
    if args.markdown:
        print(f"**{title}**\n\n{markdown_table(table)}\n\n{notes}")
    else:
        print(f"{title}\n\n{plain_table(table)}\n\n{notes}")
    print(f"(finished in {elapsed:.1f} s)", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
