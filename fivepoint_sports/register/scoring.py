"""How well a hypothesis explains the frame: the projected model's samples near a line pixel
count for it, those on the playing surface far from any count against, and so do line pixels it
leaves unexplained; discounted where the projected court disagrees with the surface found.
"""

from __future__ import annotations

import cv2
import numpy as np

from ..camera import Camera
from ..courts.model import Court
from ..detect.ridge import LineEvidence
from .model import ModelLines

#: a sample counts as explained within this many pixels of a line pixel, as missed beyond twice
MATCH_PX = 3.0
#: what a projected line length with no line pixel near it costs, against one that has one
MISS_PENALTY = 1.0
#: a sample of a court line earns for at most this much image length (px), per full sample it
#: stands for
MAX_SAMPLE_PX = 8.0
#: what a detected line pixel the court leaves unexplained costs, against a matched pixel of
#: projected line
UNEXPLAINED_PENALTY = 0.5
#: how strongly a low surface agreement discounts a hypothesis
AGREEMENT_POWER = 2.0
#: the surroundings counted as court in :func:`surface_agreement`, in court sizes
AGREEMENT_MARGIN = 0.6


def surface_agreement(Hs: np.ndarray, evidence: LineEvidence, court: Court,
                      grid: int = 9, margin: float = AGREEMENT_MARGIN) -> np.ndarray:
    """Fraction of the playing-surface mask (on a coarse grid of image points, ``grid`` rows)
    that each homography maps onto the court or its surroundings (``margin`` court sizes around
    it): a hypothesis that squeezes the court into a corner of the surface scores low."""
    h, w = evidence.shape
    gu, gv = np.meshgrid(np.linspace(0, w - 1, grid * w // max(h, 1)), np.linspace(0, h - 1, grid))
    pts = np.column_stack([gu.ravel(), gv.ravel()])
    on_field = evidence.field[pts[:, 1].astype(int), pts[:, 0].astype(int)]
    pts = pts[on_field]
    if not len(pts):
        return np.ones(len(Hs))
    margin_m = margin * max(court.length, court.width)
    half = np.array([court.length / 2 + margin_m, court.width / 2 + margin_m])
    ph = np.column_stack([pts, np.ones(len(pts))])
    with np.errstate(all="ignore"):
        # the rows of every inverse times the grid: one matrix product, (K, 3, S)
        G = (np.linalg.inv(Hs).reshape(-1, 3) @ ph.T).reshape(len(Hs), 3, len(pts))
        # behind the camera: the ground point's w under H has the opposite sign
        w = Hs[:, 2, 0, None] * G[:, 0] + Hs[:, 2, 1, None] * G[:, 1] + Hs[:, 2, 2, None] * G[:, 2]
        ahead = w * G[:, 2] > 0
        inside = ahead & (np.abs(G[:, 0] / G[:, 2]) <= half[0]) & \
            (np.abs(G[:, 1] / G[:, 2]) <= half[1])
    return inside.mean(axis=1)


def court_on_surface(camera: Camera, field: np.ndarray, court: Court, grid: int = 21) -> float:
    """The share of the court inside its boundary lines (on a grid of ``grid`` rows across its
    width, spaced as closely along it) that ``camera`` puts, where in view, on the playing
    surface ``field`` (H, W bool): a court laid over the crowd or the boards is not the one the
    floor shows. A court hidden by what stands in front of it (the front rows before the near
    sideline) is doubted too: the image cannot tell the two apart. 1 where none of it is in
    view."""
    h, w = field.shape
    cols = max(2, round(grid * court.length / max(court.width, 1e-9)))
    gx, gy = np.meshgrid(np.linspace(-court.length / 2, court.length / 2, cols),
                         np.linspace(-court.width / 2, court.width / 2, grid))
    X = np.column_stack([gx.ravel(), gy.ravel(), np.zeros(gx.size)])
    uv = camera.project(X)  # (NaN behind the camera)
    in_view = np.isfinite(uv).all(axis=1) & (uv[:, 0] >= 0) & (uv[:, 0] < w) & \
        (uv[:, 1] >= 0) & (uv[:, 1] < h)
    if not in_view.any():
        return 1.0
    px = uv[in_view].astype(int)
    return float(field[px[:, 1], px[:, 0]].mean())


def agreement_factor(agreement: np.ndarray) -> np.ndarray:
    """How the surface agreement scales a line score: ``agreement ** AGREEMENT_POWER``."""
    return agreement ** AGREEMENT_POWER


def agreed(scores: np.ndarray, agreement: np.ndarray) -> np.ndarray:
    """Line scores weighed by the surface agreement (:func:`agreement_factor`): a positive score
    shrinks with a poor agreement and a negative one grows more negative (a product alone would
    lift it towards 0)."""
    f = agreement_factor(agreement)
    return np.where(scores >= 0, scores * f, scores * (2.0 - f))


def line_gain(evidence: LineEvidence) -> np.ndarray:
    """What a unit of projected court line earns at each pixel (flattened, float32): up to 1
    near a line pixel, less :data:`MISS_PENALTY` on the surface farther than twice
    :data:`MATCH_PX` from every one; one look-up per sample in :func:`score_hypotheses`."""
    d = evidence.distance.ravel()
    gain = np.clip(1.0 - d / np.float32(MATCH_PX), 0.0, 1.0)
    gain[(d > 2 * MATCH_PX) & evidence.field.ravel()] -= np.float32(MISS_PENALTY)
    return gain.astype(np.float32, copy=False)


def score_hypotheses(Hs: np.ndarray, evidence: LineEvidence, model: ModelLines,
                     chunk: int = 512, gain: np.ndarray | None = None) -> np.ndarray:
    """How well each homography's projected court explains the line pixels (higher is better):
    the image length (px) of projected court lines within :data:`MATCH_PX` of a line pixel
    (closer counts more), less :data:`MISS_PENALTY` times the length on the playing surface
    farther than twice that.
    Each sample stands for the image length of its stretch of line (at most
    :data:`MAX_SAMPLE_PX` per full sample it stands for), so that a hypothesis that crowds the
    court into a small patch of line pixels earns nothing for it.
    ``gain``: :func:`line_gain` of the evidence, when already at hand."""
    h, w = evidence.shape
    step = np.linalg.norm(np.diff(model.samples[:2, :2], axis=0)) if len(model.samples) > 1 \
        else 0.5
    Xh = np.column_stack([model.samples[:, :2], np.ones(len(model.samples))])
    Xt = np.column_stack([model.samples[:, :2] + step * model.tangents[:, :2],
                          np.ones(len(model.samples))])
    scores = np.empty(len(Hs))
    # a thinned sample stands for as many full ones: its cap too, or a coarse score would
    # favour courts crowded into a small patch (whose samples stay under the cap) over the
    # court at its size
    cap = MAX_SAMPLE_PX * model.thinning
    gain = line_gain(evidence) if gain is None else gain
    Xh, Xt = Xh.T.astype(np.float32), Xt.T.astype(np.float32)
    for s in range(0, len(Hs), chunk):
        # the rows of all K homographies times the samples: one matrix product, (K, 3, S)
        Hk = Hs[s:s + chunk].astype(np.float32).reshape(-1, 3)
        P = (Hk @ Xh).reshape(-1, 3, Xh.shape[1])
        Q = (Hk @ Xt).reshape(P.shape)
        with np.errstate(all="ignore"):
            u = P[:, 0] / P[:, 2]
            v = P[:, 1] / P[:, 2]
            length = np.hypot(Q[:, 0] / Q[:, 2] - u, Q[:, 1] / Q[:, 2] - v)
            inside = (P[:, 2] > 0) & (Q[:, 2] > 0) & (u >= 0) & (u <= w - 1) & \
                (v >= 0) & (v <= h - 1)
            length = np.where(inside, np.minimum(length, cap), 0.0)
            index = np.where(inside, v.astype(np.int32) * w + u.astype(np.int32), 0)
        scores[s:s + chunk] = np.sum(gain[index] * length, axis=1)
    return scores


def unexplained_support(camera: Camera, polylines: list[np.ndarray], pixels: np.ndarray,
                        shape: tuple[int, int]) -> float:
    """How many of the ``pixels`` ((P, 2): those of the detected court-direction lines and of the
    detected ellipse, as the search gathers them) the camera's court (its ``polylines``) does not
    explain, farther than 4 px from every projected court line: a camera that fits a look-alike edge
    (a free zone's border, a board's foot) leaves the real line unexplained, one that shows a corner
    of the court only leaves the circle."""
    h, w = shape
    drawn = np.zeros((h, w), np.uint8)
    polylines = [p for p in polylines if len(p)]
    if not polylines:
        return float(len(pixels))
    uv = camera.project(np.concatenate(polylines))
    finite = np.isfinite(uv).all(axis=1)
    ok = finite & (np.abs(uv) < 4 * max(h, w)).all(axis=1)
    # a run of each polyline starts at its first point and at each point not ok (far or
    # behind the camera; the far ones are drawn, as the start of the next run)
    starts = ~ok
    starts[np.cumsum([0] + [len(p) for p in polylines[:-1]])] = True
    run = np.cumsum(starts)[finite]
    uv = np.round(np.clip(uv[finite], -2.0**30, 2.0**30)).astype(np.int32)  # int32-safe
    runs = [r for r in np.split(uv, np.flatnonzero(np.diff(run)) + 1) if len(r) >= 2]
    if runs:
        cv2.polylines(drawn, runs, False, 1, 9)
    return float(np.sum(drawn[pixels[:, 1], pixels[:, 0]] == 0))


#: how far beyond the court's outline (a share of its length and width) the image's lines
#: count for :func:`explained_share`: a court's surround, not the stands
EXPLAINED_MARGIN = 0.1


def explained_share(camera: Camera, court: Court, pixels: np.ndarray,
                    shape: tuple[int, int]) -> float:
    """The share of the detected lines' ``pixels`` ((P, 2), in the image of ``shape``) on and
    about the camera's court (its outline grown by :data:`EXPLAINED_MARGIN`) that lie on one of
    its projected lines (:func:`unexplained_support`): the check the matched fraction cannot
    make. That one asks whether the image shows the model; this asks whether the model explains
    the image's lines. The wrong court for the footage (a tennis frame as badminton), or a
    court laid on look-alike lines, leaves painted lines over the floor unexplained. 1.0 when no
    line pixel lies there."""
    h, w = shape
    grown = 1.0 + EXPLAINED_MARGIN
    half_x, half_y = grown * court.length / 2, grown * court.width / 2
    pixels = np.asarray(pixels, int).reshape(-1, 2)
    inside = (pixels[:, 0] >= 0) & (pixels[:, 0] < w) & (pixels[:, 1] >= 0) & (pixels[:, 1] < h)
    pixels = pixels[inside]
    if not len(pixels):
        return 1.0
    with np.errstate(all="ignore"):
        ground = camera.backproject_to_ground(pixels.astype(float))
    near = (np.abs(ground[:, 0]) <= half_x) & (np.abs(ground[:, 1]) <= half_y)
    near &= np.isfinite(ground).all(axis=1)
    if not near.any():
        return 1.0
    unexplained = unexplained_support(camera, court.polylines(0.5), pixels[near], shape)
    return 1.0 - unexplained / float(near.sum())
