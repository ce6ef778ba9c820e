"""The court model as the registration sees it: samples along every court line, in two
direction families (lines of constant y, lines of constant x) and the circles.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..courts.model import Court, CourtLine

#: circles and arcs smaller than this (m) give no hypotheses (corner arcs, spots)
CIRCLE_MIN_RADIUS = 3.0
#: ... but with two lines (:func:`large_circles`) circles down to this one do: basketball's
#: centre and free-throw circles (1.8 m) are what a centre-court view shows with the halfway
#: line and the far sideline (on the EuroLeague frames 2 -> 4 of 40 fitted, none wrongly);
#: corner arcs and spots (1 m or less) stay too small for their ellipse to place a court
ARC_LINE_MIN_RADIUS = 1.5


@dataclass(frozen=True)
class ModelLines:
    """The court's straight lines by direction, and samples along every line for scoring.

    ``y_levels``: y of the lines along X; ``x_levels``: x of the lines along Y; ``samples``:
    (S, 3) points on the lines (every ``step`` m); ``tangents``: (S, 3) unit directions there;
    ``line_index``: (S,) which court line each sample lies on; ``thinning``: every how many
    of the full samples these are (see :func:`coarse_model`).
    """

    y_levels: np.ndarray
    x_levels: np.ndarray
    samples: np.ndarray
    tangents: np.ndarray
    line_index: np.ndarray
    thinning: int = 1


def model_lines(court: Court, step: float = 0.5) -> ModelLines:
    """Levels of the court's straight lines and samples on all its lines."""
    ys, xs = set(), set()
    pts, tans, idx = [], [], []
    for k, line in enumerate(court.lines):
        poly = line.sample(step)
        if len(poly) < 2:
            continue
        if line.kind == "segment":
            d = line.end - line.start
            if abs(d[1]) < 1e-9 * max(abs(d[0]), 1.0):
                ys.add(round(float(line.start[1]), 4))
            elif abs(d[0]) < 1e-9 * max(abs(d[1]), 1.0):
                xs.add(round(float(line.start[0]), 4))
        t = np.gradient(poly, axis=0)
        t /= np.linalg.norm(t, axis=1, keepdims=True) + 1e-12
        pts.append(poly)
        tans.append(t)
        idx.append(np.full(len(poly), k))
    return ModelLines(np.array(sorted(ys)), np.array(sorted(xs)), np.vstack(pts),
                      np.vstack(tans), np.concatenate(idx))


def large_circles(court: Court) -> list[tuple[float, float, float]]:
    """The (xc, yc, r) of every court circle or arc of radius at least
    :data:`ARC_LINE_MIN_RADIUS`: those whose ellipse the registration can start from (with two
    lines, :func:`.arc_line_hypotheses`); empty when the court has none, and then no ellipse
    need be looked for."""
    return [(float(c.centre[0]), float(c.centre[1]), float(c.radius)) for c in court.lines
            if c.kind in ("circle", "arc") and c.radius >= ARC_LINE_MIN_RADIUS]


def circle_chords(court: Court, model: ModelLines) -> list[tuple[float, ...]]:
    """The (xc, yc, r, x0, h) of every court circle or arc (of radius at least
    :data:`CIRCLE_MIN_RADIUS`) and court line x = x0 that meets it at painted points (half-chord
    h): what :func:`.circle_hypotheses` can use."""
    return [(float(c.centre[0]), float(c.centre[1]), float(c.radius), x0,
             math.sqrt(max(float(c.radius) ** 2 - (x0 - float(c.centre[0])) ** 2, 0.0)))
            for c in court.lines if c.kind in ("circle", "arc")
            and c.radius >= CIRCLE_MIN_RADIUS for x0 in _chords(c, model.x_levels)]


def _chords(circle: CourtLine, x_levels: np.ndarray) -> list[float]:
    """The court lines of constant x (their x) that meet a circle at painted points: a circle's
    diameter, and the line an arc's two ends lie on (a penalty arc's penalty-area front)."""
    xc, r = float(circle.centre[0]), float(circle.radius)
    if circle.kind == "circle":
        wanted = xc
    else:
        ends = xc + r * np.cos(np.radians([circle.start_deg, circle.end_deg]))
        if abs(ends[0] - ends[1]) > 1e-6:
            return []
        wanted = float(ends.mean())
    return [float(x) for x in x_levels if abs(x - wanted) < 1e-6]


def coarse_model(model: ModelLines, every: int = 6) -> ModelLines:
    """Every ``every``-th sample, for a first cheap scoring."""
    return ModelLines(model.y_levels, model.x_levels, model.samples[::every],
                      model.tangents[::every], model.line_index[::every],
                      model.thinning * every)
