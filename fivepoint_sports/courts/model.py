"""The court model: painted lines, named points and off-plane reference objects, in the
court frame of CONVENTIONS.md (origin at the centre, X along the long axis, Y across, Z up,
metres). :mod:`.loader` builds one from a YAML file.
"""

from __future__ import annotations

import difflib
import itertools
import math
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:  # importlib.resources.abc is Python 3.11's
    from importlib.resources.abc import Traversable

RGB = tuple[int, int, int]
#: a colour as OpenCV draws it
BGR = tuple[int, int, int]
Point3 = tuple[float, float, float]


def did_you_mean(name: str, known: Iterable[str]) -> str:
    close = difflib.get_close_matches(name, list(known), n=3)
    return f" (did you mean {', '.join(f'`{c}`' for c in close)}?)" if close else ""


def bgr(rgb: Sequence[int]) -> BGR:
    """A court file's RGB colour in OpenCV's channel order."""
    return (int(rgb[2]), int(rgb[1]), int(rgb[0]))


@dataclass(frozen=True, eq=False)
class CourtLine:
    """A painted line: ``kind`` "segment" (``start``, ``end``), "circle" or "arc" (``centre``,
    ``radius``, counter-clockwise from ``start_deg`` to ``end_deg``); ``width`` in metres.
    Coordinates are of the line's centre-line, on Z = 0."""

    name: str
    kind: str
    width: float
    start: np.ndarray | None = None
    end: np.ndarray | None = None
    centre: np.ndarray | None = None
    radius: float = 0.0
    start_deg: float = 0.0
    end_deg: float = 360.0
    colour: RGB | None = None

    @property
    def sweep_deg(self) -> float:
        """Angle an arc or circle covers (360 for a circle)."""
        return self.end_deg - self.start_deg

    def sample(self, max_step: float = 0.25) -> np.ndarray:
        """(K, 3) points along the centre-line, at most ``max_step`` apart (arcs also at most
        22.5 degrees apart), ends included."""
        if max_step <= 0:
            raise ValueError("max_step must be positive")
        if self.kind == "segment":
            assert self.start is not None and self.end is not None
            n = max(1, math.ceil(float(np.linalg.norm(self.end - self.start)) / max_step))
            t = np.linspace(0.0, 1.0, n + 1)[:, None]
            xy = self.start + t * (self.end - self.start)
        else:
            assert self.centre is not None
            sweep = math.radians(self.sweep_deg)
            n = max(math.ceil(self.radius * sweep / max_step), math.ceil(sweep / (math.pi / 8)), 2)
            a = np.linspace(math.radians(self.start_deg), math.radians(self.end_deg), n + 1)
            xy = self.centre + self.radius * np.stack([np.cos(a), np.sin(a)], axis=1)
        return np.hstack([xy, np.zeros((len(xy), 1))])

    def distance(self, xy: Iterable[float]) -> float:
        """Distance (m) from a ground point (x, y) to the centre-line."""
        p = np.asarray(list(xy)[:2], dtype=float)
        if self.kind == "segment":
            assert self.start is not None and self.end is not None
            d = self.end - self.start
            t = float(np.clip(np.dot(p - self.start, d) / np.dot(d, d), 0.0, 1.0))
            return float(np.linalg.norm(p - (self.start + t * d)))
        assert self.centre is not None
        v = p - self.centre
        angle = math.degrees(math.atan2(v[1], v[0]))
        if (angle - self.start_deg) % 360.0 <= self.sweep_deg + 1e-9 or self.sweep_deg >= 360.0:
            return abs(float(np.linalg.norm(v)) - self.radius)
        a = np.radians([self.start_deg, self.end_deg])
        ends = self.centre + self.radius * np.stack([np.cos(a), np.sin(a)], axis=1)
        return float(np.min(np.linalg.norm(ends - p, axis=1)))


def points_on_line(
    line: CourtLine, points: Mapping[str, Iterable[float]], tol: float = 1e-3
) -> list[str]:
    """Names of the ``points`` (name -> (x, y[, z])) within ``tol`` m of the line's centre-line
    (and on the ground, |z| <= tol)."""
    out = []
    for name, p in points.items():
        q = [float(c) for c in p]
        if (len(q) < 3 or abs(q[2]) <= tol) and line.distance(q) <= tol:
            out.append(name)
    return out


@dataclass(frozen=True, eq=False)
class ReferenceObject:
    """An off-plane object (goal, net, post, backboard, rim, ...): named points and simple 3-D
    geometry for rendering: ``cylinders`` (base (3,), top (3,), radius), ``quads`` ((4, 3)
    corners), ``rings`` (centre (3,), radius; horizontal circles)."""

    name: str
    kind: str
    points: dict[str, Point3]
    colour: RGB
    cylinders: list[tuple[np.ndarray, np.ndarray, float]]
    quads: list[np.ndarray]
    rings: list[tuple[np.ndarray, float]]


@dataclass(frozen=True)
class Surface:
    """Typical colours of a playing surface (RGB 0-255): the playing area and its surround."""

    name: str
    playing: RGB
    surround: RGB


@dataclass(frozen=True, eq=False)
class Court:
    """A court model in court coordinates (metres).

    ``keypoints`` holds every named point, ground keypoints (Z = 0) first, then the points of the
    reference objects; ``point_kinds`` says which: "junction", "end", "spot" or "reference".
    ``free_zone`` is the width (m) of the clear area around the playing area (``length`` x
    ``width``) where the rulebook lets nothing stand during play: no camera but one hung above.
    """

    name: str
    description: str
    parameters: dict[str, float]
    keypoints: dict[str, Point3]
    point_kinds: dict[str, str]
    lines: list[CourtLine]
    objects: list[ReferenceObject]
    surfaces: dict[str, Surface]
    line_colour: RGB
    length: float
    width: float
    free_zone: float = 0.0
    source: Path | Traversable | None = None

    def __repr__(self) -> str:
        return (
            f"Court({self.name!r}, {self.length:.4g} x {self.width:.4g} m, "
            f"{len(self.ground_keypoints)} ground keypoints, {len(self.lines)} lines, "
            f"{len(self.objects)} objects)"
        )

    @property
    def half_length(self) -> float:
        return self.length / 2

    @property
    def half_width(self) -> float:
        return self.width / 2

    @property
    def surface(self) -> Surface:
        """The default (first) surface."""
        return next(iter(self.surfaces.values()))

    @property
    def ground_keypoints(self) -> dict[str, Point3]:
        """Keypoints of the markings (Z = 0): line crossings, line ends and spots."""
        return {n: p for n, p in self.keypoints.items() if self.point_kinds[n] != "reference"}

    @property
    def reference_points(self) -> dict[str, Point3]:
        """Named points of the reference objects, their feet (Z = 0) included."""
        return {n: p for n, p in self.keypoints.items() if self.point_kinds[n] == "reference"}

    @property
    def off_plane_points(self) -> dict[str, Point3]:
        """Named points with Z > 0."""
        return {n: p for n, p in self.keypoints.items() if p[2] > 0}

    def polylines(self, max_step: float = 0.25) -> list[np.ndarray]:
        """Every line's centre-line as (K, 3) points at most ``max_step`` m apart."""
        return [line.sample(max_step) for line in self.lines]

    def keypoint_array(self, names: Iterable[str]) -> np.ndarray:
        """(N, 3) coordinates of the named points (KeyError, with close matches, if unknown)."""
        names = list(names)
        for n in names:
            if n not in self.keypoints:
                hint = did_you_mean(n, self.keypoints)
                raise KeyError(f"court {self.name!r} has no point {n!r}{hint}")
        return np.array([self.keypoints[n] for n in names], dtype=float).reshape(-1, 3)

    def close_matches(self, name: str, n: int = 5) -> list[str]:
        """Point names that look like ``name`` (for "did you mean" messages)."""
        return difflib.get_close_matches(name, list(self.keypoints), n=n)


def paint_outlines(line: CourtLine, max_sector_deg: float = 180.0,
                   step_m: float = 0.05) -> list[np.ndarray]:
    """Outline(s) (M, 2) in metres of a line's paint: segments with square caps (the painted
    width, half of it beyond each end), arcs and circles as ring sectors of at most
    ``max_sector_deg``, sampled every ``step_m`` along the centre-line."""
    half = line.width / 2
    if line.kind == "segment":
        assert line.start is not None and line.end is not None
        d = (line.end - line.start) / np.linalg.norm(line.end - line.start)
        n = np.array([-d[1], d[0]]) * half
        a, b = line.start - d * half, line.end + d * half
        return [np.array([a + n, b + n, b - n, a - n])]
    assert line.centre is not None
    pieces = max(1, math.ceil(line.sweep_deg / max_sector_deg))
    bounds = np.linspace(line.start_deg, line.end_deg, pieces + 1)
    outlines = []
    for lo, hi in itertools.pairwise(bounds):
        steps = max(8, math.ceil(line.radius * math.radians(hi - lo) / step_m))
        a = np.radians(np.linspace(lo, hi, steps + 1))
        unit = np.stack([np.cos(a), np.sin(a)], axis=1)
        outer = line.centre + (line.radius + half) * unit
        inner = line.centre + max(line.radius - half, 0.0) * unit[::-1]
        outlines.append(np.vstack([outer, inner]))
    return outlines
