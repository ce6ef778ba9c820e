"""``fivepoint render``: a broadcast-like clip with the truth of every frame."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from ..errors import CourtFileError
from .common import console, fail


def _size(text: str) -> tuple[int, int]:
    try:
        w, h = (int(v) for v in text.lower().split("x"))
    except ValueError:
        raise ValueError(f"--size must look like 1280x720, got {text!r}") from None
    return w, h


def render(
    sport: Annotated[str, typer.Argument(help="Court name or YAML path.")],
    out: Annotated[Path, typer.Option(help="The clip to write (.mp4); the truth goes beside it.",
                                      dir_okay=False)],
    frames: Annotated[int, typer.Option(help="Number of frames.")] = 100,
    seed: Annotated[int, typer.Option(help="Random seed: same seed, same clip.")] = 0,
    size: Annotated[str, typer.Option(help="WIDTHxHEIGHT in pixels.")] = "1280x720",
    surface: Annotated[str | None, typer.Option(help="One of the court's surfaces (e.g. clay)."
                                                )] = None,
    hard_floor: Annotated[bool, typer.Option(
        help="Paint an indoor floor's hard cases: two tones of wood, a saturated band, a logo "
             "across the centre line, another sport's lines, the lights mirrored in the "
             "floor.")] = False,
    lens: Annotated[float, typer.Option(
        help="A zoom lens' pincushion, px^-2 at a 1280 px frame (real broadcasts read about "
             "7e-8; the truth CSV's k1, k2 give each frame's); 0: a pinhole.")] = 0.0,
) -> None:
    """Render a broadcast-like clip with the ground truth of every frame."""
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
