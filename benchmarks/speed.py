"""Where the time goes, in one table: a cold frame and a tracked frame at 1280 x 720 and
1920 x 1080, the decode of the same frames (the floor no calibration goes under), a tracked
frame with its decode and its CSV row (what ``fivepoint calibrate`` does per frame), and the
start-up of the command line.

For each size a soccer clip of one shot (no cuts, players on) is rendered into a temporary
folder (not timed) and then, on one thread:

* decode: ``batch.sources.read_frames`` over the clip, per frame (each frame let go, as a run
  does);
* cold: ``calibrate_image`` on the first ``--cold`` frames, per frame (median and p90);
* tracked: a ``Tracker`` over the clip, per frame after the first (which is cold);
* tracked + decode + CSV: the same, timed around the decode, the step and the row's write
  (``outputs.camera_csv.CsvSink``), per frame;
* start-up: ``fivepoint --help`` (median of 5) and Python alone.

Targets (issue 23): cold 1280 x 720 <= 100 ms median, <= 150 ms p90; tracked 1920 x 1080 with
decode <= 20 ms, 1280 x 720 <= 10 ms; start-up overhead <= 0.4 s. The profile of a cold
frame by stage is ``benchmarks/profile_cold.py``'s.

Run::

    python benchmarks/speed.py            # 60 frames per size, cold on 8; about a minute
    python benchmarks/speed.py --quick    # 20 frames, cold on 4
"""

from __future__ import annotations

import os

for _var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS",
             "OPENCV_FOR_THREADS_NUM"):
    os.environ.setdefault(_var, "1")

import argparse  # noqa: E402
import subprocess  # noqa: E402
import sys  # noqa: E402
import tempfile  # noqa: E402
import time  # noqa: E402
from pathlib import Path  # noqa: E402

import cv2  # noqa: E402
import numpy as np  # noqa: E402

from fivepoint_sports import load_court  # noqa: E402
from fivepoint_sports.batch.sources import read_frames  # noqa: E402
from fivepoint_sports.frames.cold import calibrate_image  # noqa: E402
from fivepoint_sports.frames.result import FrameRecord  # noqa: E402
from fivepoint_sports.frames.tracking import Tracker  # noqa: E402
from fivepoint_sports.outputs.camera_csv import CsvSink  # noqa: E402
from fivepoint_sports.synth.clip import render_clip  # noqa: E402

cv2.setNumThreads(1)

SIZES = ((1280, 720), (1920, 1080))
#: (row, size, target ms, on the median) of the issue's targets
TARGETS = {("cold", 720): 100.0, ("tracked + decode + CSV", 1080): 20.0,
           ("tracked + decode + CSV", 720): 10.0}


def _ms(values: list[float]) -> tuple[float, float]:
    """Median and 90th percentile (ms) of times in seconds."""
    a = 1e3 * np.asarray(values, float)
    return float(np.median(a)), float(np.percentile(a, 90))


def time_size(size: tuple[int, int], frames: int, cold: int, folder: Path
              ) -> dict[str, tuple[float, float]]:
    """The per-frame times (median, p90 ms) of one size: decode, cold, tracked, tracked with
    decode and CSV row."""
    clip = folder / f"soccer_{size[1]}.mp4"
    render_clip("soccer", clip, frames=frames, seed=3, size=size, cuts=False)
    court = load_court("soccer")
    decode = []  # frames not kept: a run lets each go (kept, each costs fresh memory)
    t = time.perf_counter()
    for _ in read_frames(str(clip)):
        now = time.perf_counter()
        decode.append(now - t)
        t = now
    images = [frame.image for frame in read_frames(str(clip))]
    cold_times = []
    for image in images[:cold]:
        t = time.perf_counter()
        calibrate_image(image, court)
        cold_times.append(time.perf_counter() - t)
    tracker, tracked = Tracker(court), []
    for image in images:
        t = time.perf_counter()
        tracker.step(image)
        tracked.append(time.perf_counter() - t)
    whole, tracker = [], Tracker(court)
    with CsvSink(folder / f"cameras_{size[1]}.csv") as sink:
        frames_read = read_frames(str(clip))
        t = time.perf_counter()
        for frame in frames_read:
            result = tracker.step(frame.image)
            sink.write(FrameRecord.of(frame, result))
            now = time.perf_counter()
            whole.append(now - t)
            t = now
    return {"decode": _ms(decode), "cold": _ms(cold_times), "tracked": _ms(tracked[1:]),
            "tracked + decode + CSV": _ms(whole[1:])}


def startup() -> tuple[float, float]:
    """Median wall time (s) of ``fivepoint --help`` and of Python alone (5 runs each)."""
    def run(args: list[str]) -> float:
        t = time.perf_counter()
        subprocess.run(args, check=True, capture_output=True)
        return time.perf_counter() - t

    cli = [sys.executable, "-m", "fivepoint_sports.cli", "--help"]
    return (float(np.median([run(cli) for _ in range(5)])),
            float(np.median([run([sys.executable, "-c", "pass"]) for _ in range(5)])))


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--quick", action="store_true", help="20 frames per size, cold on 4")
    ap.add_argument("--frames", type=int, default=60, help="frames per size (default 60)")
    ap.add_argument("--cold", type=int, default=8, help="frames timed cold (default 8)")
    args = ap.parse_args(argv)
    frames, cold = (20, 4) if args.quick else (args.frames, args.cold)
    rows = []
    with tempfile.TemporaryDirectory(prefix="fivepoint_speed_") as tmp:
        for size in SIZES:
            for name, (median, p90) in time_size(size, frames, cold, Path(tmp)).items():
                target = TARGETS.get((name, size[1]))
                verdict = "" if target is None else ("met" if median <= target else "MISSED")
                rows.append((name, f"{size[0]} x {size[1]}", f"{median:.1f}", f"{p90:.1f}",
                             "" if target is None else f"<= {target:g}", verdict))
    cli_s, python_s = startup()
    print(f"speed: soccer renders, {frames} frames per size (one shot), cold on {cold}, "
          f"one thread; load average {os.getloadavg()[0]:.2f}\n")
    header = ("per frame", "size", "median ms", "p90 ms", "target", "")
    widths = [max(len(r[i]) for r in [header, *rows]) for i in range(len(header))]
    for r in [header, *rows]:
        print("  ".join(c.ljust(w) for c, w in zip(r, widths)).rstrip())
    overhead = cli_s - python_s
    print(f"\nstart-up: fivepoint --help {cli_s:.2f} s, Python alone {python_s:.2f} s, "
          f"overhead {overhead:.2f} s (target <= 0.4: {'met' if overhead <= 0.4 else 'MISSED'})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
