"""``fivepoint render``: a broadcast-like clip with the truth of every frame."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from ..errors import CourtFileError
from .common import COURT_METAVAR, COURT_NAMES, console, fail


def _size(text: str) -> tuple[int, int]:
    try:
        w, h = (int(v) for v in text.lower().split("x"))
    except ValueError:
        raise ValueError(f"--size must look like 1280x720, got {text!r}") from None
    return w, h


def render(
    sport: Annotated[str, typer.Argument(
        help=f"Court: {COURT_NAMES} or a court YAML path.", metavar=COURT_METAVAR,
        show_default=False)],
    out: Annotated[Path, typer.Option(
        help="The clip to write; the truth goes beside it.", dir_okay=False,
        metavar="FILE.mp4", show_default=False)],
    frames: Annotated[int, typer.Option(help="Number of frames.", metavar="N")] = 100,
    seed: Annotated[int, typer.Option(help="Random seed: same seed, same clip.",
                                      metavar="N")] = 0,
    size: Annotated[str, typer.Option(help="Frame size in pixels.", metavar="WxH")
                    ] = "1280x720",
    surface: Annotated[str | None, typer.Option(
        help="One of the court's surfaces (e.g. tennis' clay).", metavar="NAME")] = None,
    hard_floor: Annotated[bool, typer.Option(
        "--hard-floor", help="Paint an indoor floor's hard cases (two woods, a logo...).")
    ] = False,
    lens: Annotated[float, typer.Option(
        help="A zoom lens' pincushion, px^-2 at 1280 px wide (real: ~7e-8); 0: pinhole.",
        metavar="K")] = 0.0,
) -> None:
    """Render a broadcast-like clip with the truth of every frame.

    The truth goes beside the clip: <stem>_truth.csv has each frame's camera,
    <stem>_truth.json every named point's pixel position and visibility.

    \b
    Example:
      fivepoint render tennis --out clip.mp4 --frames 200 --seed 1
    """
    from ..synth.clip import render_clip

    try:
        with console.status(f"rendering {frames} frames of {sport}..."):
            result = render_clip(sport, out, frames=frames, seed=seed, size=_size(size),
                                 surface=surface, hard=hard_floor, lens=lens)
    except (CourtFileError, ValueError, OSError) as exc:
        message = str(exc)  # in the options' names, not render_clip's arguments'
        for argument, option in (("out_path", "--out"), ("frames", "--frames"),
                                 ("size", "--size"), ("seed", "--seed"),
                                 ("surface", "--surface"), ("lens", "--lens")):
            message = message.replace(f"`{argument}`", option)
        raise fail(message) from None
    shots = f"{result.shots} shot" + ("s" if result.shots != 1 else "")
    console.print(f"{result.frames} frames ({shots}) -> {result.video}, truth in "
                  f"{result.truth_csv.name} and {result.truth_json.name} "
                  f"({result.render_fps:.1f} frames/s)")
