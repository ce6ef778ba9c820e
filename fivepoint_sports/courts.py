"""Court models: the rulebook geometry of sports courts and pitches, loaded from YAML.

A court file (``courts/<name>.yaml``, or any path) declares, in the court frame of CONVENTIONS.md
(origin at the centre, X along the long axis, Y across, Z up, metres):

``name``, ``description``
    Strings.
``parameters``
    ``name: number`` or ``name: {default: number, min: number, max: number, doc: text}``;
    :func:`load_court` overrides the defaults (``load_court("volleyball", net_height=2.24)``).
``derived``
    ``name: expression``, evaluated in order from the parameters and earlier derived values.
``extent``
    ``{length, width}``: the playing area (``Court.length``, ``Court.width``).
``line_colour``, ``surfaces``
    RGB 0-255; ``surfaces: {name: {playing: RGB, surround: RGB}}``, the first is the default.
``keypoints``
    Ground points, ``name: [x, y]`` or ``name: {x, y, kind}``, at the crossing of the lines'
    centre-lines; ``kind`` is ``junction`` (default: where two or more lines meet), ``end`` (the
    end of a line that meets no other) or ``spot`` (a mark the rulebook defines otherwise).
``lines``
    A list of ``{name, kind, width, ...}``: ``segment`` (``from``, ``to``), ``circle``
    (``centre``, ``radius``) or ``arc`` (``centre``, ``radius`` and ``start_deg``/``end_deg`` or
    ``from``/``to``; an arc runs counter-clockwise seen from above, from +X towards +Y).  A point
    is a keypoint's name or ``[x, y]``.  A segment's paint extends half its width beyond each end
    (square caps), so a line that meets another ends at the crossing of their centre-lines.
``objects``
    Off-plane reference objects: ``{name, kind, colour, points, cylinders, quads, rings}`` with
    ``points: {name: [x, y, z]}``, ``cylinders: [{from, to, radius}]``, ``quads: [{corners}]``
    (four points) and ``rings: [{centre, radius}]`` (horizontal circles); a point there is any
    named point or ``[x, y, z]``.

Every number may be an arithmetic expression (a string) of the parameters and derived values:
numbers, names, ``+ - * /``, unary minus, parentheses and ``sqrt()``, evaluated by walking the
:mod:`ast` tree (never ``eval``).

Mirroring: a ``{x}`` or ``{y}`` in the name of a keypoint, line, object, object point or
geometry part declares it once and generates its mirror image across X = 0 or Y = 0 as well.
``{x}`` becomes ``left`` (x < 0) or ``right`` (x > 0); ``{y}`` becomes ``near`` (y < 0, the main
camera's side, see CONVENTIONS.md) or ``far`` (y > 0).  A named point with ``{x}`` is declared
with x > 0 (``{y}``: y > 0).  Inside an object the object's placeholders are fixed for each of
its copies; a part's other placeholders generate copies of the part.  References (point names in
lines and parts) may use the placeholders of the item they are in and are filled in for each
copy; literal coordinates are reflected with the copy.
"""

from __future__ import annotations

import ast
import difflib
import itertools
import math
import operator
import re
from collections.abc import Callable, Iterable, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any, NoReturn

import cv2
import numpy as np
import yaml
from rich.table import Table

COURTS_DIR = Path(__file__).resolve().parent.parent / "courts"

RGB = tuple[int, int, int]
Point3 = tuple[float, float, float]

LINE_KINDS = ("segment", "circle", "arc")
POINT_KINDS = ("junction", "end", "spot")
OBJECT_KINDS = ("goal", "net_post", "net", "antenna", "backboard", "rim", "post", "other")
#: what ``{x}`` / ``{y}`` become for a positive (+1) or negative (-1) coordinate
TOKENS = {"x": {1: "right", -1: "left"}, "y": {1: "far", -1: "near"}}
#: how far (m) an arc's ``from``/``to`` point may lie off its radius
ON_RADIUS_TOL = 1e-3


class CourtFileError(ValueError):
    """A court file, court name or parameter is wrong; the message names file, field and problem."""

    def __init__(self, file: str | None, problem: str, field: str | None = None) -> None:
        self.file, self.field, self.problem = file, field, problem
        where = f"field `{field}`: " if field else ""
        super().__init__(f"{file}: {where}{problem}" if file else f"{where}{problem}")


# ---------------------------------------------------------------------------------------------
# Safe arithmetic


_BINOPS: dict[type, Callable[[float, float], float]] = {
    ast.Add: operator.add,
    ast.Sub: operator.sub,
    ast.Mult: operator.mul,
    ast.Div: operator.truediv,
}
_UNOPS: dict[type, Callable[[float], float]] = {ast.UAdd: operator.pos, ast.USub: operator.neg}
_FUNCS: dict[str, Callable[[float], float]] = {"sqrt": math.sqrt}


def evaluate(expr: float | str, names: Mapping[str, float]) -> float:
    """Value of a number, or of an arithmetic expression of ``names``.

    Allowed: numbers, names, ``+ - * /``, unary ``-``/``+``, parentheses and ``sqrt(...)``.

    Raises
    ------
    ValueError
        Saying what is wrong: unknown name, forbidden syntax, division by zero, ...
    """
    if isinstance(expr, bool) or not isinstance(expr, (int, float, str)):
        raise ValueError(f"expected a number or an expression, got {_show(expr)}")
    if isinstance(expr, str):
        if len(expr) > 500:
            raise ValueError("expression longer than 500 characters")
        try:
            tree = ast.parse(expr.strip(), mode="eval")
        except SyntaxError:
            raise ValueError(f"cannot parse {expr!r} as an arithmetic expression") from None
        value = _eval_node(tree.body, names)
    else:
        value = float(expr)
    if not math.isfinite(value):
        raise ValueError(f"{expr!r} is not a finite number")
    return value


def _eval_node(node: ast.AST, names: Mapping[str, float]) -> float:
    if isinstance(node, ast.Constant) and type(node.value) in (int, float):
        return float(node.value)
    if isinstance(node, ast.Name):
        if node.id in names:
            return float(names[node.id])
        raise ValueError(f"unknown name `{node.id}`{_did_you_mean(node.id, names)}")
    if isinstance(node, ast.BinOp) and type(node.op) in _BINOPS:
        left, right = _eval_node(node.left, names), _eval_node(node.right, names)
        if isinstance(node.op, ast.Div) and right == 0:
            raise ValueError("division by zero")
        return _BINOPS[type(node.op)](left, right)
    if isinstance(node, ast.UnaryOp) and type(node.op) in _UNOPS:
        return _UNOPS[type(node.op)](_eval_node(node.operand, names))
    if (
        isinstance(node, ast.Call)
        and isinstance(node.func, ast.Name)
        and node.func.id in _FUNCS
        and len(node.args) == 1
        and not node.keywords
    ):
        arg = _eval_node(node.args[0], names)
        if arg < 0:
            raise ValueError(f"sqrt of a negative number ({arg:g})")
        return _FUNCS[node.func.id](arg)
    raise ValueError(
        f"`{ast.unparse(node)}` is not allowed (only numbers, names, + - * /, parentheses, sqrt())"
    )


def _show(value: Any) -> str:
    text = repr(value)
    return text if len(text) <= 60 else text[:57] + "..."


def _is_real(value: Any) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(value)


def _did_you_mean(name: str, known: Iterable[str]) -> str:
    close = difflib.get_close_matches(name, list(known), n=3)
    return f" (did you mean {', '.join(f'`{c}`' for c in close)}?)" if close else ""


# ---------------------------------------------------------------------------------------------
# The model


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
    source: Path | None = None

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
                hint = _did_you_mean(n, self.keypoints)
                raise KeyError(f"court {self.name!r} has no point {n!r}{hint}")
        return np.array([self.keypoints[n] for n in names], dtype=float).reshape(-1, 3)

    def close_matches(self, name: str, n: int = 5) -> list[str]:
        """Point names that look like ``name`` (for "did you mean" messages)."""
        return difflib.get_close_matches(name, list(self.keypoints), n=n)


# ---------------------------------------------------------------------------------------------
# Loading


def list_courts() -> list[str]:
    """Names of the courts shipped in the top-level ``courts/`` folder."""
    return sorted(p.stem for p in COURTS_DIR.glob("*.yaml"))


def load_court(name_or_path: str | Path, **params: float) -> Court:
    """Load a court by name (``courts/<name>.yaml``) or from a YAML file path.

    ``params`` override the file's parameter defaults.  Raises :class:`CourtFileError` for an
    unknown name, an unreadable or malformed file, or an unknown or out-of-range parameter.
    """
    path = _court_path(name_or_path)
    file = _display(path)
    try:
        data = yaml.safe_load(path.read_text(encoding="utf-8"))
    except OSError as exc:
        raise CourtFileError(file, f"cannot read the file: {exc.strerror or exc}") from None
    except yaml.YAMLError as exc:
        raise CourtFileError(file, f"not valid YAML: {exc}") from None
    return _Builder(file, params).build(data, path)


def _court_path(name_or_path: str | Path) -> Path:
    text = str(name_or_path)
    looks_like_path = "/" in text or "\\" in text or text.endswith((".yaml", ".yml"))
    if isinstance(name_or_path, Path) or looks_like_path:
        path = Path(name_or_path)
        if not path.is_file():
            raise CourtFileError(text, "a folder, not a court file" if path.is_dir() else
                                 "no such court file")
        return path
    known = list_courts()
    if text in known:
        return COURTS_DIR / f"{text}.yaml"
    close = difflib.get_close_matches(text, known, n=3, cutoff=0.5)
    hint = f"; close matches: {', '.join(close)}" if close else ""
    raise CourtFileError(
        None,
        f"unknown court {text!r}; known courts: {', '.join(known)}{hint} "
        "(or give the path of a YAML file)",
    )


def _display(path: Path) -> str:
    try:
        return str(path.resolve().relative_to(Path.cwd().resolve()))
    except ValueError:
        return str(path)


_IDENT = re.compile(r"[a-z_][a-z0-9_]*")
_TEMPLATE = re.compile(r"(?:[a-z0-9_]|\{[xy]\})+")
_FULL_CIRCLE = 360.0


def _join(field: str, key: str | int) -> str:
    if isinstance(key, int):
        return f"{field}[{key}]"
    return f"{field}.{key}" if field else key


def _axes(template: str) -> tuple[str, ...]:
    return tuple(a for a in "xy" if "{" + a + "}" in template)


def _copies(axes: Iterable[str], bound: Mapping[str, int]) -> list[dict[str, int]]:
    """Sign flips (x, y) for each mirror copy: the free axes take -1 and +1, bound ones stay."""
    free = [a for a in axes if a not in bound]
    return [
        {"x": 1, "y": 1, **bound, **dict(zip(free, signs, strict=True))}
        for signs in itertools.product((-1, 1), repeat=len(free))
    ]


def _fill(template: str, flips: Mapping[str, int]) -> str:
    for a in "xy":
        template = template.replace("{" + a + "}", TOKENS[a][flips[a]])
    return template


def _mirror_deg(deg: float, flips: Mapping[str, int]) -> float:
    a = math.radians(deg)
    return math.degrees(math.atan2(flips["y"] * math.sin(a), flips["x"] * math.cos(a)))


class _Builder:
    """Validates a parsed court file and builds the :class:`Court` (one use per file)."""

    def __init__(self, file: str, overrides: Mapping[str, Any]) -> None:
        self.file = file
        self.overrides = dict(overrides)
        self.names: dict[str, float] = {}  # parameters and derived values
        self.points: dict[str, Point3] = {}
        self.kinds: dict[str, str] = {}
        self.origin: dict[str, str] = {}  # point name -> the field that declared it

    # -- schema helpers ------------------------------------------------------------------------

    def fail(self, field: str | None, problem: str) -> NoReturn:
        raise CourtFileError(self.file, problem, field)

    def mapping(self, value: Any, field: str) -> dict[str, Any]:
        if not isinstance(value, dict):
            self.fail(field, f"expected a mapping, got {_show(value)}")
        for key in value:
            if not isinstance(key, str):
                self.fail(field, f"keys must be strings, got {_show(key)}")
        return value

    def fields(
        self, value: Any, field: str, required: Iterable[str], optional: Iterable[str] = ()
    ) -> dict[str, Any]:
        value = self.mapping(value, field)
        required, allowed = list(required), [*required, *optional]
        for key in value:
            if key not in allowed:
                self.fail(
                    _join(field, key),
                    f"unknown key{_did_you_mean(key, allowed)}; allowed: {', '.join(allowed)}",
                )
        for key in required:
            if key not in value:
                self.fail(_join(field, key), "required but missing")
        return value

    def sequence(self, value: Any, field: str, length: int | None = None) -> list[Any]:
        if not isinstance(value, list):
            self.fail(field, f"expected a list, got {_show(value)}")
        if length is not None and len(value) != length:
            self.fail(field, f"expected a list of {length} items, got {len(value)}")
        return value

    def text(self, value: Any, field: str) -> str:
        if not isinstance(value, str) or not value.strip():
            self.fail(field, f"expected a non-empty string, got {_show(value)}")
        return value

    def number(self, value: Any, field: str, positive: bool = False) -> float:
        """A number or an expression of the parameters (and, if asked, a positive one)."""
        what = "a positive number" if positive else "a number"
        try:
            result = evaluate(value, self.names)
        except ValueError as exc:
            self.fail(field, f"expected {what}, got {_show(value)}: {exc}")
        if positive and result <= 0:
            shown = _show(value) + (f" (= {result:g})" if isinstance(value, str) else "")
            self.fail(field, f"expected {what}, got {shown}")
        return result

    def literal(self, value: Any, field: str, what: str = "") -> float:
        if not _is_real(value):
            self.fail(field, f"{what}expected a number, got {_show(value)}")
        return float(value)

    def rgb(self, value: Any, field: str) -> RGB:
        items = self.sequence(value, field, 3)
        if not all(isinstance(c, int) and not isinstance(c, bool) and 0 <= c <= 255 for c in items):
            self.fail(field, f"expected [r, g, b] with integers 0-255, got {_show(value)}")
        return (items[0], items[1], items[2])

    def template(self, name: Any, field: str) -> tuple[str, ...]:
        """Check a (possibly mirrored) name; return its placeholders' axes."""
        if not isinstance(name, str) or not _TEMPLATE.fullmatch(name):
            self.fail(
                field, f"bad name {_show(name)}: use snake_case, with {{x}} or {{y}} if mirrored"
            )
        for a in "xy":
            if name.count("{" + a + "}") > 1:
                self.fail(field, f"bad name {name!r}: {{{a}}} appears twice")
        return _axes(name)

    # -- sections ------------------------------------------------------------------------------

    def build(self, data: Any, path: Path | None) -> Court:
        top = self.fields(
            data,
            "",
            required=(
                "name",
                "description",
                "extent",
                "line_colour",
                "surfaces",
                "keypoints",
                "lines",
            ),
            optional=("parameters", "derived", "objects"),
        )
        name = self.text(top["name"], "name")
        parameters = self.parameters(top.get("parameters"))
        self.derived(top.get("derived"))
        extent = self.fields(top["extent"], "extent", ("length", "width"))
        length = self.number(extent["length"], "extent.length", positive=True)
        width = self.number(extent["width"], "extent.width", positive=True)
        line_colour = self.rgb(top["line_colour"], "line_colour")
        surfaces = self.surfaces(top["surfaces"])
        self.keypoints(top["keypoints"])
        objects_raw = self.sequence(top.get("objects", []), "objects")
        object_copies = [
            self.object_points(raw, _join("objects", i)) for i, raw in enumerate(objects_raw)
        ]
        lines = [
            line
            for i, raw in enumerate(self.sequence(top["lines"], "lines"))
            for line in self.line(raw, _join("lines", i))
        ]
        objects = [self.object_geometry(copy) for copies in object_copies for copy in copies]
        return Court(
            name=name,
            description=self.text(top["description"], "description"),
            parameters=parameters,
            keypoints=dict(self.points),
            point_kinds=dict(self.kinds),
            lines=lines,
            objects=objects,
            surfaces=surfaces,
            line_colour=line_colour,
            length=length,
            width=width,
            source=path,
        )

    def identifier(self, name: str, field: str) -> None:
        if not _IDENT.fullmatch(name) or name in _FUNCS:
            self.fail(field, f"bad name {name!r}: use a lower-case identifier (not `sqrt`)")
        if name in self.names:
            self.fail(field, f"`{name}` is already defined")

    def parameters(self, raw: Any) -> dict[str, float]:
        raw = self.mapping({} if raw is None else raw, "parameters")
        for key in self.overrides:
            if key not in raw:
                known = ", ".join(raw) or "none"
                hint = _did_you_mean(key, raw)
                self.fail(None, f"unknown parameter `{key}`{hint}; parameters: {known}")
        values = {}
        for name, spec in raw.items():
            field = _join("parameters", name)
            self.identifier(name, field)
            lo = hi = None
            if isinstance(spec, dict):
                spec = self.fields(spec, field, ("default",), ("min", "max", "doc"))
                default = self.literal(spec["default"], _join(field, "default"))
                lo = self.literal(spec["min"], _join(field, "min")) if "min" in spec else None
                hi = self.literal(spec["max"], _join(field, "max")) if "max" in spec else None
            else:
                default = self.literal(spec, field)
            value = default
            if name in self.overrides:
                value = self.literal(self.overrides[name], field, "given value: ")
            source = "given" if name in self.overrides else "default"
            if lo is not None and value < lo:
                self.fail(field, f"{source} value {value:g} is below the minimum {lo:g}")
            if hi is not None and value > hi:
                self.fail(field, f"{source} value {value:g} is above the maximum {hi:g}")
            values[name] = self.names[name] = float(value)
        return values

    def derived(self, raw: Any) -> None:
        for name, expr in self.mapping({} if raw is None else raw, "derived").items():
            field = _join("derived", name)
            self.identifier(name, field)
            self.names[name] = self.number(expr, field)

    def surfaces(self, raw: Any) -> dict[str, Surface]:
        out = {}
        for name, spec in self.mapping(raw, "surfaces").items():
            field = _join("surfaces", name)
            spec = self.fields(spec, field, ("playing",), ("surround",))
            playing = self.rgb(spec["playing"], _join(field, "playing"))
            surround = self.rgb(spec.get("surround", spec["playing"]), _join(field, "surround"))
            out[name] = Surface(name, playing, surround)
        if not out:
            self.fail("surfaces", "at least one surface is required")
        return out

    def add_point(self, name: str, xyz: Point3, kind: str, field: str) -> None:
        if name in self.points:
            self.fail(field, f"point `{name}` is declared twice (also by `{self.origin[name]}`)")
        self.points[name], self.kinds[name], self.origin[name] = xyz, kind, field

    def coordinates(self, spec: Any, field: str, axes: tuple[str, ...]) -> tuple[float, ...]:
        """``[x, y(, z)]`` or ``{x, y(, z)}`` -> numbers, in the order given by ``axes``."""
        if isinstance(spec, list):
            items = self.sequence(spec, field, len(axes))
            return tuple(self.number(v, _join(field, i)) for i, v in enumerate(items))
        spec = self.fields(spec, field, axes)
        return tuple(self.number(spec[a], _join(field, a)) for a in axes)

    def check_positive(
        self, name: str, xyz: tuple[float, ...], axes: Iterable[str], field: str
    ) -> None:
        for a in axes:
            if xyz["xy".index(a)] <= 0:
                self.fail(
                    _join(field, a),
                    f"must be > 0: `{name}` has {{{a}}}, so it declares the point on the positive "
                    f"side and its mirror image is generated",
                )

    def keypoints(self, raw: Any) -> None:
        for template, spec in self.mapping(raw, "keypoints").items():
            field = _join("keypoints", template)
            axes = self.template(template, field)
            kind = "junction"
            if isinstance(spec, dict):
                spec = self.fields(spec, field, ("x", "y"), ("kind",))
                kind = spec.get("kind", kind)
                if kind not in POINT_KINDS:
                    self.fail(
                        _join(field, "kind"),
                        f"expected one of {', '.join(POINT_KINDS)}, got {_show(kind)}",
                    )
                spec = {"x": spec["x"], "y": spec["y"]}
            elif not isinstance(spec, list):
                self.fail(field, f"expected [x, y] or {{x, y, kind}}, got {_show(spec)}")
            x, y = self.coordinates(spec, field, ("x", "y"))
            self.check_positive(template, (x, y), axes, field)
            for f in _copies(axes, {}):
                self.add_point(_fill(template, f), (f["x"] * x, f["y"] * y, 0.0), kind, field)

    def ref(
        self,
        value: str,
        field: str,
        flips: Mapping[str, int],
        active: Iterable[str],
        pool: Mapping[str, Point3],
    ) -> Point3:
        """The point a (mirrored) name refers to, for one copy."""
        if not _TEMPLATE.fullmatch(value):
            self.fail(field, f"bad point name {_show(value)}")
        for a in _axes(value):
            if a not in active:
                self.fail(field, f"`{value}` uses {{{a}}} but the name of its item has no {{{a}}}")
        name = _fill(value, flips)
        if name not in pool:
            what = "ground keypoint" if pool is not self.points else "point"
            self.fail(field, f"unknown {what} `{name}`{_did_you_mean(name, pool)}")
        return pool[name]

    def point(
        self, value: Any, field: str, flips: Mapping[str, int], active: Iterable[str], dim: int
    ) -> np.ndarray:
        """A point given by name or as literal coordinates (reflected for this copy)."""
        if isinstance(value, str):
            ground = {n: p for n, p in self.points.items() if self.kinds[n] != "reference"}
            pool = ground if dim == 2 else self.points
            return np.array(self.ref(value, field, flips, active, pool)[:dim], dtype=float)
        if not isinstance(value, list):
            shape = "[x, y]" if dim == 2 else "[x, y, z]"
            self.fail(field, f"expected a point name or {shape}, got {_show(value)}")
        xyz = self.coordinates(value, field, ("x", "y", "z")[:dim])
        return np.array([flips["x"] * xyz[0], flips["y"] * xyz[1], *xyz[2:]], dtype=float)

    def line(self, raw: Any, field: str) -> list[CourtLine]:
        spec = self.fields(
            raw,
            field,
            ("name", "kind", "width"),
            ("from", "to", "centre", "radius", "start_deg", "end_deg", "colour"),
        )
        template, kind = spec["name"], spec["kind"]
        axes = self.template(template, _join(field, "name"))
        if kind not in LINE_KINDS:
            self.fail(
                _join(field, "kind"), f"expected one of {', '.join(LINE_KINDS)}, got {_show(kind)}"
            )
        geometry = {
            "segment": (("from", "to"), ()),
            "circle": (("centre", "radius"), ()),
            "arc": (("centre", "radius"), ("from", "to", "start_deg", "end_deg")),
        }[kind]
        given = set(spec) - {"name", "kind", "width", "colour"}
        for key in geometry[0]:
            if key not in given:
                self.fail(_join(field, key), f"required for a {kind}")
        for key in given - set(geometry[0]) - set(geometry[1]):
            self.fail(_join(field, key), f"not used by a {kind}")
        if kind == "arc" and given - set(geometry[0]) not in (
            {"from", "to"},
            {"start_deg", "end_deg"},
        ):
            self.fail(field, "an arc needs either `from` and `to` or `start_deg` and `end_deg`")
        width = self.number(spec["width"], _join(field, "width"), positive=True)
        colour = self.rgb(spec["colour"], _join(field, "colour")) if "colour" in spec else None
        out = []
        for f in _copies(axes, {}):
            name = _fill(template, f)

            def pt(key: str, f: dict[str, int] = f) -> np.ndarray:
                return self.point(spec[key], _join(field, key), f, axes, 2)

            if kind == "segment":
                start, end = pt("from"), pt("to")
                if np.linalg.norm(end - start) < 1e-9:
                    self.fail(field, f"segment `{name}` has zero length")
                out.append(CourtLine(name, kind, width, start=start, end=end, colour=colour))
                continue
            centre = pt("centre")
            radius = self.number(spec["radius"], _join(field, "radius"), positive=True)
            start_deg, end_deg = 0.0, _FULL_CIRCLE
            if kind == "arc":
                start_deg, end_deg = self.arc_angles(spec, field, f, axes, centre, radius)
            out.append(
                CourtLine(
                    name,
                    kind,
                    width,
                    centre=centre,
                    radius=radius,
                    start_deg=start_deg,
                    end_deg=end_deg,
                    colour=colour,
                )
            )
        return out

    def arc_angles(
        self,
        spec: dict[str, Any],
        field: str,
        flips: Mapping[str, int],
        axes: Iterable[str],
        centre: np.ndarray,
        radius: float,
    ) -> tuple[float, float]:
        """Counter-clockwise start and end angles (deg) of one copy of an arc; a reflection turns
        the arc's direction round, so an odd number of them swaps its ends."""
        odd = flips["x"] * flips["y"] < 0
        if "from" in spec:
            angles = []
            for key in ("from", "to"):
                v = self.point(spec[key], _join(field, key), flips, axes, 2) - centre
                if abs(float(np.linalg.norm(v)) - radius) > ON_RADIUS_TOL:
                    self.fail(
                        _join(field, key),
                        f"{_show(spec[key])} is {np.linalg.norm(v):.4f} m from the centre, "
                        f"not on the radius {radius:.4f}",
                    )
                angles.append(math.degrees(math.atan2(v[1], v[0])))
            start, end = angles[::-1] if odd else angles
            sweep = (end - start) % _FULL_CIRCLE
            if sweep < 1e-9:
                self.fail(field, "`from` and `to` are the same point (use kind: circle)")
        else:
            a = self.number(spec["start_deg"], _join(field, "start_deg"))
            b = self.number(spec["end_deg"], _join(field, "end_deg"))
            sweep = b - a
            if not 0 < sweep <= _FULL_CIRCLE:
                self.fail(field, "end_deg must exceed start_deg by more than 0 and at most 360")
            start = _mirror_deg(b if odd else a, flips)
        start %= _FULL_CIRCLE
        return start, start + sweep

    def object_points(self, raw: Any, field: str) -> list[dict[str, Any]]:
        """Declare an object's named points (all copies); the geometry comes once all are known."""
        spec = self.fields(
            raw, field, ("name", "kind", "colour"), ("points", "cylinders", "quads", "rings")
        )
        axes = self.template(spec["name"], _join(field, "name"))
        if spec["kind"] not in OBJECT_KINDS:
            self.fail(
                _join(field, "kind"),
                f"expected one of {', '.join(OBJECT_KINDS)}, got {_show(spec['kind'])}",
            )
        colour = self.rgb(spec["colour"], _join(field, "colour"))
        points_field = _join(field, "points")
        raw_points = self.mapping(spec.get("points", {}), points_field)
        copies = []
        for f in _copies(axes, {}):
            bound = {a: f[a] for a in axes}
            points: dict[str, Point3] = {}
            for template, coords in raw_points.items():
                pfield = _join(points_field, template)
                paxes = self.template(template, pfield)
                for a in axes:
                    if a not in paxes:
                        self.fail(pfield, f"must contain {{{a}}}, like its object's name")
                xyz = self.coordinates(coords, pfield, ("x", "y", "z"))
                self.check_positive(template, xyz, paxes, pfield)
                for pf in _copies(paxes, bound):
                    name = _fill(template, pf)
                    points[name] = (pf["x"] * xyz[0], pf["y"] * xyz[1], xyz[2])
                    self.add_point(name, points[name], "reference", pfield)
            copies.append(
                {
                    "field": field,
                    "spec": spec,
                    "name": _fill(spec["name"], f),
                    "flips": bound,
                    "axes": axes,
                    "colour": colour,
                    "points": points,
                }
            )
        return copies

    def parts(
        self, copy: dict[str, Any], key: str, required: tuple[str, ...]
    ) -> Iterable[tuple[dict[str, Any], str, dict[str, int], tuple[str, ...]]]:
        """Each copy of each geometry part of one object copy: (spec, field, flips, active axes)."""
        field = _join(copy["field"], key)
        for i, raw in enumerate(self.sequence(copy["spec"].get(key, []), field)):
            pfield = _join(field, i)
            spec = self.fields(raw, pfield, required, ("name",))
            axes = self.template(spec.get("name", "part"), _join(pfield, "name"))
            active = tuple(sorted(set(axes) | set(copy["axes"])))
            for f in _copies(axes, copy["flips"]):
                yield spec, pfield, f, active

    def object_geometry(self, copy: dict[str, Any]) -> ReferenceObject:
        cylinders, quads, rings = [], [], []
        for spec, field, f, active in self.parts(copy, "cylinders", ("from", "to", "radius")):
            base = self.point(spec["from"], _join(field, "from"), f, active, 3)
            top = self.point(spec["to"], _join(field, "to"), f, active, 3)
            radius = self.number(spec["radius"], _join(field, "radius"), positive=True)
            cylinders.append((base, top, radius))
        for spec, field, f, active in self.parts(copy, "quads", ("corners",)):
            cfield = _join(field, "corners")
            corners = self.sequence(spec["corners"], cfield, 4)
            pts = [self.point(c, _join(cfield, j), f, active, 3) for j, c in enumerate(corners)]
            quads.append(np.stack(pts))
        for spec, field, f, active in self.parts(copy, "rings", ("centre", "radius")):
            centre = self.point(spec["centre"], _join(field, "centre"), f, active, 3)
            rings.append(
                (centre, self.number(spec["radius"], _join(field, "radius"), positive=True))
            )
        return ReferenceObject(
            name=copy["name"],
            kind=copy["spec"]["kind"],
            points=copy["points"],
            colour=copy["colour"],
            cylinders=cylinders,
            quads=quads,
            rings=rings,
        )


# ---------------------------------------------------------------------------------------------
# Presentation


def court_table(court: Court) -> Table:
    """A rich table of every named point: ground keypoints, then reference points, with x, y, z."""
    owner = {p: obj for obj in court.objects for p in obj.points}
    table = Table(
        title=f"{court.name}: {court.description} ({court.length:.4g} x {court.width:.4g} m)"
    )
    table.add_column("point")
    table.add_column("kind")
    for axis in "xyz":
        table.add_column(f"{axis} (m)", justify="right")
    section = None
    for name, (x, y, z) in court.keypoints.items():
        kind = court.point_kinds[name]
        if section is not None and (kind == "reference") != section:
            table.add_section()
        section = kind == "reference"
        label = f"{owner[name].kind} ({owner[name].name})" if name in owner else kind
        table.add_row(name, label, f"{x:.3f}", f"{y:.3f}", f"{z:.3f}")
    return table


def _bgr(rgb: RGB) -> tuple[int, int, int]:
    return (int(rgb[2]), int(rgb[1]), int(rgb[0]))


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


def draw_birdseye(
    court: Court,
    path: str | Path | None = None,
    px_per_m: float | None = None,
    margin_m: float = 3.0,
    surface: str | None = None,
    labels: bool = True,
) -> np.ndarray:
    """Draw a labelled bird's-eye diagram of the court and write it as PNG to ``path`` (if given).

    +X points right and +Y up (the near side, y < 0, at the bottom).  The image covers the
    playing area plus ``margin_m`` on every side: ``round((length + 2 margin) px_per_m)`` pixels
    wide and ``round((width + 2 margin) px_per_m)`` high; ``px_per_m`` defaults to a 1600 px wide
    image.  Lines are drawn at their true width, ground keypoints as dots, reference points as
    crosses (labelled with their height).  Returns the image (BGR, as written).
    """
    px = px_per_m if px_per_m is not None else 1600.0 / (court.length + 2 * margin_m)
    if px <= 0 or margin_m < 0:
        raise ValueError("px_per_m must be positive and margin_m non-negative")
    half_x, half_y = court.half_length + margin_m, court.half_width + margin_m
    w, h = round(2 * half_x * px), round(2 * half_y * px)
    shift = 4  # fractional bits for sub-pixel drawing

    def to_px(xy: np.ndarray, fixed: bool = True) -> np.ndarray:
        xy = np.atleast_2d(np.asarray(xy, dtype=float))[:, :2]
        uv = np.stack([(xy[:, 0] + half_x) * px, (half_y - xy[:, 1]) * px], axis=1)
        return np.round(uv * (1 << shift)).astype(np.int32) if fixed else uv

    surf = court.surfaces[surface] if surface is not None else court.surface
    img = np.empty((h, w, 3), np.uint8)
    img[:] = _bgr(surf.surround)
    area = np.array([[-1, -1], [1, -1], [1, 1], [-1, 1]]) * [court.half_length, court.half_width]
    cv2.fillPoly(img, [to_px(area)], _bgr(surf.playing), cv2.LINE_AA, shift)
    for line in court.lines:
        colour = _bgr(line.colour or court.line_colour)
        cv2.fillPoly(img, [to_px(p) for p in paint_outlines(line)], colour, cv2.LINE_AA, shift)
        cv2.polylines(img, [to_px(line.sample(0.1))], False, colour, 1, cv2.LINE_AA, shift)
    for obj in court.objects:
        colour = _bgr(obj.colour)
        for quad in obj.quads:
            cv2.polylines(img, [to_px(quad)], True, colour, 1, cv2.LINE_AA, shift)
        for base, top, radius in obj.cylinders:  # seen from above: the axis, at true thickness
            (u0, v0), (u1, v1) = to_px(np.stack([base, top]))
            thickness = max(1, round(2 * radius * px))
            cv2.line(img, (u0, v0), (u1, v1), colour, thickness, cv2.LINE_AA, shift)
        for centre, radius in obj.rings:
            c = to_px(centre)[0]
            cv2.circle(
                img,
                (int(c[0]), int(c[1])),
                round(radius * px * (1 << shift)),
                colour,
                2,
                cv2.LINE_AA,
                shift,
            )
    # markers, then labels on a translucent backing (cv2 5's text width depends on thickness,
    # so no outlined text)
    labels_at: list[tuple[str, tuple[int, int], tuple[int, int, int]]] = []
    ground_colour, reference_colour = (30, 30, 200), (170, 50, 10)
    for name, p in court.ground_keypoints.items():
        uv = to_px(np.array(p), False)[0]
        cv2.circle(img, (int(uv[0]), int(uv[1])), 3, ground_colour, -1, cv2.LINE_AA)
        labels_at.append((name, (int(uv[0]) + 5, int(uv[1]) - 5), ground_colour))
    stacked: dict[tuple[float, float], list[str]] = {}
    for name, (x, y, z) in court.reference_points.items():
        stacked.setdefault((round(x, 3), round(y, 3)), []).append(f"{name} z={z:.2f}")
    for (x, y), names in stacked.items():
        uv = to_px(np.array([x, y]), False)[0]
        at = (int(uv[0]), int(uv[1]))
        cv2.drawMarker(img, at, reference_colour, cv2.MARKER_TILTED_CROSS, 9, 2, cv2.LINE_AA)
        for k, label in enumerate(names):
            labels_at.append((label, (at[0] + 6, at[1] + 4 + 12 * k), reference_colour))
    title = f"{court.name}: {court.length:.4g} x {court.width:.4g} m"
    labels_at = [(title, (8, 20), (20, 20, 20))] + (labels_at if labels else [])
    font, scale = cv2.FONT_HERSHEY_SIMPLEX, 0.35
    backing = img.copy()
    for k, (label, (u, v), _) in enumerate(labels_at):
        (tw, th), base = cv2.getTextSize(label, font, 0.6 if k == 0 else scale, 1)
        cv2.rectangle(backing, (u - 2, v - th - 2), (u + tw + 2, v + base), (245, 245, 245), -1)
    img = cv2.addWeighted(backing, 0.6, img, 0.4, 0.0)
    for k, (label, org, colour) in enumerate(labels_at):
        cv2.putText(img, label, org, font, 0.6 if k == 0 else scale, colour, 1, cv2.LINE_AA)
    if path is not None and not cv2.imwrite(str(path), img):
        raise OSError(f"could not write {path}")
    return img
