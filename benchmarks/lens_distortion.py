"""Are the frames pinhole? The bow of long straight court lines, and what a bow does to our focal.

CONVENTIONS.md fixes a pinhole camera: a straight court line images as a straight line. A lens
with radial distortion ``p_d = c + (p - c)(1 + k |p - c|^2)`` (pixels about the principal point
``c``) bends it: a line at signed distance ``d`` from ``c`` leaves its chord by the parabola
``k d s^2`` along it (``s`` along the line), so each line's quadratic coefficient over ``d``
estimates ``k``. ``k > 0`` is pincushion (lines bow towards the centre), ``k < 0`` barrel.

1. **Measured bow**: on each frame, our own camera (``calibrate_image``) says which detected
   lines (``painted_lines``, at least :data:`MIN_LENGTH_PX` long, at least :data:`MIN_OFFSET_PX`
   from the centre) are court lines (their pixels within 0.7 m of a straight model line on the
   ground); per frame, ``k`` is the length-weighted mean of its lines', scaled to a frame 1280
   px wide (``k (w / 1280)^2``: VNL's frames are 1138 px wide). Reported: frames with such
   lines, lines, the median ``k``, the share of frames with ``k > 0``, and the shift that ``k``
   gives a corner of a 1280 x 720 frame relative to its centre (``k r^3``, r = 734 px).
   Datasets: WC14 and VNL (``../shared/data``, when present) and the project's soccer renders
   (pinhole by construction: what the measurement reads on straight lines).
2. **The measurement checked, and what a bow costs**: the soccer renders warped with a
   pincushion of the largest measured ``k`` (and half of it): the ``k`` that part 1 reads on
   them (it reads a known pincushion short, and the pinhole renders a little negative: compare
   the real frames' reading with these, not with 0), and the signed median focal error of our
   calibration against the true camera.

Run::

    python benchmarks/lens_distortion.py            # both parts (about two minutes)
    python benchmarks/lens_distortion.py --frames 10
"""

from __future__ import annotations

import os

for _var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS",
             "OPENCV_FOR_THREADS_NUM"):
    os.environ[_var] = "1"

import argparse  # noqa: E402
import csv  # noqa: E402
import json  # noqa: E402
import tempfile  # noqa: E402
from collections.abc import Iterator  # noqa: E402
from pathlib import Path  # noqa: E402

import cv2  # noqa: E402
import numpy as np  # noqa: E402
from real_data import DATA, _natural_key  # noqa: E402  (this folder; the same data and order)

from fivepoint_sports.courts.loader import load_court  # noqa: E402
from fivepoint_sports.courts.model import Court  # noqa: E402
from fivepoint_sports.detect.lines import painted_lines  # noqa: E402
from fivepoint_sports.frames.cold import calibrate_image  # noqa: E402
from fivepoint_sports.outputs.camera_csv import camera_from_row  # noqa: E402
from fivepoint_sports.register.model import ModelLines, model_lines  # noqa: E402
from fivepoint_sports.synth.clip import render_clip  # noqa: E402

MIN_LENGTH_PX = 300.0
MIN_OFFSET_PX = 120.0
ON_LINE_M = 0.7
CORNER_PX = float(np.hypot(640, 360))


def line_bows(image: np.ndarray, court: Court, model: ModelLines) -> list[tuple[float, float]]:
    """(k, length) of each long straight court line in ``image``, judged by our own camera."""
    result = calibrate_image(image, court, model=model, find_reference=False, keep_debug=True)
    if not result.ok:
        return []
    c = result.camera.principal_point
    Hinv = np.linalg.inv(result.camera.homography)
    out = []
    for line in painted_lines(result.debug["lines"], image):  # the lines the camera came from
        p = np.asarray(line.pixels, float)
        if line.length < MIN_LENGTH_PX or len(p) < 40:
            continue
        g = np.c_[p, np.ones(len(p))] @ Hinv.T
        g = g[:, :2] / g[:, 2:]
        if not (any(np.median(np.abs(g[:, 1] - y)) < ON_LINE_M for y in model.y_levels)
                or any(np.median(np.abs(g[:, 0] - x)) < ON_LINE_M for x in model.x_levels)):
            continue
        m = p.mean(0)
        along, normal = np.linalg.svd(p - m)[2]
        offset = float((m - c) @ normal)
        if abs(offset) < MIN_OFFSET_PX:
            continue
        curvature = np.polyfit((p - m) @ along, (p - m) @ normal, 2)[0]
        out.append((float(curvature / offset), float(line.length)))
    return out


def data_frames(name: str, limit: int | None) -> Iterator[np.ndarray]:
    root = DATA / name
    ann = json.loads((root / "annotations.json").read_text())
    for frame in sorted(ann["frames"], key=_natural_key)[:limit]:  # as real_data.py does
        image = cv2.imread(str(root / "images" / frame), cv2.IMREAD_COLOR)
        if image is not None:
            yield image


def rendered(tmp: Path, frames: int) -> list[tuple[np.ndarray, object]]:
    """The soccer renders of seed 2016 and their true cameras."""
    clip = tmp / "soccer.mp4"
    render_clip("soccer", clip, frames=frames, seed=2016)
    with open(tmp / "soccer_truth.csv", newline="") as fh:
        truths = [camera_from_row(r) for r in csv.DictReader(fh)]
    cap = cv2.VideoCapture(str(clip))
    out = []
    for truth in truths:
        ok, image = cap.read()
        if ok and truth is not None:
            out.append((image, truth))
    return out


def pincushion(image: np.ndarray, k: float) -> np.ndarray:
    """``image`` as a lens with ``p_d = c + (p - c)(1 + k |p - c|^2)`` would show it."""
    h, w = image.shape[:2]
    c = np.array([w / 2, h / 2])
    u, v = np.meshgrid(np.arange(w, dtype=float) - c[0], np.arange(h, dtype=float) - c[1])
    rd = np.hypot(u, v)
    r = rd.copy()
    for _ in range(8):  # Newton on r (1 + k r^2) = r_d: the undistorted radius to sample
        r -= (r * (1 + k * r * r) - rd) / (1 + 3 * k * r * r)
    s = np.where(rd > 0, r / np.maximum(rd, 1e-12), 1.0)
    return cv2.remap(image, (c[0] + u * s).astype(np.float32),
                     (c[1] + v * s).astype(np.float32), cv2.INTER_LINEAR)


def bow_row(name: str, frames: Iterator[np.ndarray], court: Court, model: ModelLines
            ) -> tuple[str, float]:
    ks, n_lines = [], 0
    for image in frames:
        bows = line_bows(image, court, model)
        if bows:
            k, length = np.array(bows).T
            ks.append(float(np.sum(k * length) / length.sum()) * (image.shape[1] / 1280) ** 2)
            n_lines += len(bows)
    if not ks:
        return f"{name:<22} no frame with a long court line off the centre", float("nan")
    k = float(np.median(ks))
    return (f"{name:<22} {len(ks):>6} {n_lines:>6} {k:>+12.2e} "
            f"{100 * np.mean(np.array(ks) > 0):>9.0f} % {k * CORNER_PX ** 3:>+11.1f}"), k


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--frames", type=int, default=20, help="renders (default 20)")
    ap.add_argument("--limit", type=int, default=None, help="frames per dataset")
    args = ap.parse_args(argv)
    cv2.setNumThreads(1)
    soccer = load_court("soccer")
    models = {"soccer": model_lines(soccer)}
    print("1. measured bow of long straight court lines (k in px^-2 of a 1280-wide frame; "
          "k > 0: pincushion)")
    print(f"{'dataset':<22} {'frames':>6} {'lines':>6} {'median k':>12} {'k > 0':>11} "
          f"{'corner px':>11}")
    measured = []
    with tempfile.TemporaryDirectory() as tmp:
        renders = rendered(Path(tmp), args.frames)
    for name, court_name in (("wc14", "soccer"), ("volleyball_vnl", "volleyball")):
        if not (DATA / name / "annotations.json").exists():
            print(f"{name:<22} skipped: {DATA / name} is absent")
            continue
        court = load_court(court_name)
        model = models.setdefault(court_name, model_lines(court))
        row, k = bow_row(name, data_frames(name, args.limit), court, model)
        print(row, flush=True)
        if np.isfinite(k):
            measured.append(k)
    row, _ = bow_row("renders soccer", (im for im, _ in renders), soccer, models["soccer"])
    print(row, flush=True)
    k_real = max(measured) if measured else 7e-8
    print(f"\n2. soccer renders warped by a pincushion (k = {k_real:.2e}: "
          f"{'the largest measured' if measured else 'no data: a typical WC14 value'})")
    print(f"{'k applied':>10} {'k measured':>11} {'calibrated':>11} "
          f"{'focal error, signed median':>27}")
    for k in (0.0, k_real / 2, k_real):
        warped = [(pincushion(image, k) if k else image, truth) for image, truth in renders]
        _, k_read = bow_row("", (im for im, _ in warped), soccer, models["soccer"])
        errs = []
        for image, truth in warped:
            result = calibrate_image(image, soccer, model=models["soccer"])
            if result.ok:
                errs.append(result.camera.focal_px / truth.focal_px - 1)
        e = f"{100 * np.median(errs):+.2f} %" if errs else "-"
        print(f"{k:>10.2e} {k_read:>+11.2e} {len(errs):>5} / {len(renders):<4} {e:>27}",
              flush=True)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
