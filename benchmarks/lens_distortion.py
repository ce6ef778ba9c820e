"""Are the frames pinhole? The bow of long straight court lines, the lens we fit, and what a bow
does to our focal with and without the lens model.

A pinhole camera images a straight court line as a straight line. A lens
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
   **1b.** The lens our calibration fits (``k1`` of CONVENTIONS.md's radial model, as ``k1 /
   f^2`` in the same px^-2 of a 1280-wide frame): median over the frames calibrated with a
   lens, the share above 0, and the corner shift; beside the bows, the same question asked of
   the whole line fit.
2. **The measurement checked, and what a bow costs**: the soccer renders warped with a
   pincushion of the largest measured ``k`` (and half of it): the ``k`` that part 1 reads on
   them (it reads a known pincushion short, and the pinhole renders a little negative: compare
   the real frames' reading with these, not with 0), the signed median focal error of our
   calibration against the true camera, as a pinhole (``lens=False``) and with the lens fitted,
   the median |focal error| and rotation error with the lens, and how far its ``k1`` is from the
   warp's (``k f^2``).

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
    result = calibrate_image(image, court, model=model, find_reference=False, keep_debug=True,
                             lens=False)  # the bow against a pinhole's straight lines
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


def fitted_lens_row(name: str, frames: Iterator[np.ndarray], court: Court, model: ModelLines
                    ) -> str:
    """The lens our calibration fits (``k1 / f^2``, px^-2 of a 1280-wide frame, as the bows
    read it) over the frames it calibrates: median, share above 0, frames with a lens."""
    ks, n = [], 0
    for image in frames:
        result = calibrate_image(image, court, model=model)
        if result.ok:
            n += 1
            cam = result.camera
            if not cam.is_pinhole:
                ks.append(cam.k1 / cam.focal_px ** 2 * (image.shape[1] / 1280) ** 2)
    if not ks:
        return f"{name:<22} {n:>6} calibrated, none with a lens fitted"
    k = float(np.median(ks))
    return (f"{name:<22} {n:>6} {len(ks):>6} {k:>+12.2e} {100 * np.mean(np.array(ks) > 0):>9.0f} %"
            f" {k * CORNER_PX ** 3:>+11.1f}")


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
    print("\n1b. the lens the calibration fits (k1 / f^2 in px^-2 of a 1280-wide frame)")
    print(f"{'dataset':<22} {'frames':>6} {'lensed':>6} {'median k':>12} {'k > 0':>11} "
          f"{'corner px':>11}")
    for name, court_name in (("wc14", "soccer"), ("volleyball_vnl", "volleyball")):
        if (DATA / name / "annotations.json").exists():
            court = load_court(court_name)
            print(fitted_lens_row(name, data_frames(name, args.limit), court,
                                  models[court_name]), flush=True)
    print(fitted_lens_row("renders soccer", (im for im, _ in renders), soccer,
                          models["soccer"]), flush=True)
    k_real = max(measured) if measured else 7e-8
    print(f"\n2. soccer renders warped by a pincushion (k = {k_real:.2e}: "
          f"{'the largest measured' if measured else 'no data: a typical WC14 value'})")
    print(f"{'k applied':>10} {'k measured':>11} {'calibrated':>11} "
          f"{'focal, pinhole':>15} {'focal, lens':>12} {'|focal|, lens':>14} "
          f"{'rot, lens':>10} {'k1 error':>9}")
    for k in (0.0, k_real / 2, k_real):
        warped = [(pincushion(image, k) if k else image, truth) for image, truth in renders]
        _, k_read = bow_row("", (im for im, _ in warped), soccer, models["soccer"])
        pinhole, lensed, absolute, rotation, k1_err = [], [], [], [], []
        for image, truth in warped:
            for lens, errs in ((False, pinhole), (True, lensed)):
                result = calibrate_image(image, soccer, model=models["soccer"], lens=lens)
                if result.ok:
                    errs.append(result.camera.focal_px / truth.focal_px - 1)
                    if lens:
                        absolute.append(abs(errs[-1]))
                        rotation.append(rotation_error_deg(result.camera.R, truth.R))
                        # k px^-2 at this frame's size is k1 = k f^2 on normalised coordinates
                        true_k1 = k * truth.focal_px ** 2
                        k1_err.append(abs(result.camera.k1 - true_k1) / true_k1 if k else
                                      abs(result.camera.k1))
        k1_text = _median(k1_err, 100.0, ".1f") + " %" if k else _median(k1_err, 1.0, ".3f")
        print(f"{k:>10.2e} {k_read:>+11.2e} {len(lensed):>5} / {len(renders):<4} "
              f"{_median(pinhole):>13} % {_median(lensed):>10} % "
              f"{_median(absolute, fmt='.2f'):>12} % {_median(rotation, 1.0, '.3f'):>10} "
              f"{k1_text:>9}", flush=True)
    print("k1 error: |k1 - k f^2| / (k f^2) with a lens applied, |k1| without; rot: median "
          "rotation error (deg)")
    return 0


def _median(a: list[float], scale: float = 100.0, fmt: str = "+.2f") -> str:
    return f"{scale * np.median(a):{fmt}}" if a else "-"


def rotation_error_deg(R: np.ndarray, R_true: np.ndarray) -> float:
    """The angle (deg) of the rotation between two camera rotations."""
    c = (np.trace(R @ R_true.T) - 1) / 2
    return float(np.degrees(np.arccos(np.clip(c, -1.0, 1.0))))


if __name__ == "__main__":
    raise SystemExit(main())
