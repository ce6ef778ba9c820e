"""Where a cold frame's time goes: ``calibrate_image`` under cProfile, its stages' share.

Frames: the WC14 images (``../shared/data/wc14``, when present) and soccer, tennis and
basketball renders at 1280 x 720 (rendered first, untimed). Each stage is a function of the
cold path; its time is cumulative (what it calls included), per frame, and its share is of
``calibrate_image``'s own cumulative time. Stages nest (the registration calls the line
matching), so the shares do not add up to 100 %. One thread, as the other benchmarks.

    python benchmarks/profile_cold.py [--frames 8]
"""

from __future__ import annotations

import os

for _var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS",
             "OPENCV_FOR_THREADS_NUM"):
    os.environ[_var] = "1"

import argparse  # noqa: E402
import cProfile  # noqa: E402
import pstats  # noqa: E402
import tempfile  # noqa: E402
from pathlib import Path  # noqa: E402

import cv2  # noqa: E402
from real_data import DATA, _natural_key  # noqa: E402  (this folder; the same data and order)

from fivepoint_sports.batch.sources import read_frames  # noqa: E402
from fivepoint_sports.courts.loader import load_court  # noqa: E402
from fivepoint_sports.frames.cold import calibrate_image  # noqa: E402
from fivepoint_sports.synth.clip import render_clip  # noqa: E402

#: the cold path's stages: (module path ending, function name, what it is)
STAGES = (
    ("frames/cold.py", "calibrate_image", "the whole cold frame"),
    ("detect/ridge.py", "line_evidence", "line pixels: surface, ridges, masks"),
    ("detect/surface.py", "surface_mask", "the playing surface's colours"),
    ("detect/ridge.py", "frame_ridge", "Hessian ridges"),
    ("detect/lines.py", "detect_lines", "straight lines from the pixels"),
    ("detect/vanishing.py", "court_families", "lines grouped by vanishing point"),
    ("detect/ellipses.py", "detect_ellipses", "circles' ellipses"),
    ("register/search.py", "register_court", "registration: hypotheses scored"),
    ("register/hypotheses.py", "enumerate_hypotheses", "hypotheses from line quadruples"),
    ("register/scoring.py", "surface_agreement", "the court against the surface"),
    ("register/matching.py", "match_samples", "model samples to line pixels"),
    ("frames/line_fit.py", "fit_lens", "the lens fit (k1)"),
    ("solve/refine.py", "refine_point_to_line", "point-to-line refinements"),
    ("detect/references.py", "measure_reference_points", "posts and other off-plane points"),
    ("register/scoring.py", "explained_share", "the explained share"),
    ("frames/line_fit.py", "line_fit_std", "error bars"),
)


def frames(count: int, folder: Path) -> list[tuple[str, object, object]]:
    """(label, image, court) of the frames profiled."""
    out = []
    wc14 = DATA / "wc14" / "images"
    if wc14.is_dir():
        soccer = load_court("soccer")
        for name in sorted((p.name for p in wc14.glob("*.jpg")), key=_natural_key)[:count]:
            out.append(("wc14", cv2.imread(str(wc14 / name)), soccer))
    for sport in ("soccer", "tennis", "basketball"):
        clip = folder / f"{sport}.mp4"
        render_clip(sport, clip, frames=count, seed=1, size=(1280, 720), people=True)
        court = load_court(sport)
        out.extend((f"render {sport}", f.image, court) for f in read_frames(str(clip)))
    return out


def stage_rows(stats: pstats.Stats, n_frames: int) -> list[tuple[str, str, float, float, int]]:
    """(stage, what, ms per frame, share of the cold frame, calls) for each of :data:`STAGES`
    that ran."""
    found: dict[tuple[str, str], tuple[int, float]] = {}
    for (file, _line, name), (_cc, calls, _tt, ct, _callers) in stats.stats.items():
        for suffix, func, _ in STAGES:
            if name == func and file.replace(os.sep, "/").endswith(suffix):
                prev = found.get((suffix, func), (0, 0.0))
                found[(suffix, func)] = (prev[0] + calls, prev[1] + ct)
    whole = found.get((STAGES[0][0], STAGES[0][1]), (0, 0.0))[1] or 1.0
    return [(f"{suffix.split('/')[0]}.{func}", what, 1000 * ct / n_frames, ct / whole, calls)
            for suffix, func, what in STAGES if (suffix, func) in found
            for calls, ct in [found[(suffix, func)]]]


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--frames", type=int, default=8, help="frames per set (default 8)")
    args = ap.parse_args(argv)
    with tempfile.TemporaryDirectory() as tmp:
        todo = frames(args.frames, Path(tmp))
    sets = sorted({label for label, _, _ in todo})
    print(f"cold-frame profile: {len(todo)} frames ({', '.join(sets)}), one thread, cProfile "
          "(its overhead included: the times run about 1.3x the unprofiled ones)\n")
    for label in sets:
        profile = cProfile.Profile()
        chosen = [(image, court) for lab, image, court in todo if lab == label]
        profile.enable()
        for image, court in chosen:
            calibrate_image(image, court)
        profile.disable()
        rows = stage_rows(pstats.Stats(profile), len(chosen))
        print(f"{label} ({len(chosen)} frames)")
        print(f"  {'stage':34s} {'ms/frame':>9s} {'share':>6s} {'calls':>6s}  what")
        for stage, what, ms, share, calls in rows:
            print(f"  {stage:34s} {ms:9.1f} {100 * share:5.0f}% {calls:6d}  {what}")
        print()
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
