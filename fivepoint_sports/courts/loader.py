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
    ``{length, width}``: the playing area (``Court.length``, ``Court.width``); optionally
    ``free_zone``, the width (m) of the clear area the rulebook keeps around it, where no
    camera stands (``Court.free_zone``, default 0).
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

import difflib
import functools
import itertools
import math
import re
from collections.abc import Iterable, Mapping
from importlib.resources import files
from pathlib import Path
from typing import TYPE_CHECKING, Any, NoReturn

import numpy as np
import yaml

from ..errors import CourtFileError
from .expressions import FUNCTIONS, evaluate, show_value
from .model import RGB, Court, CourtLine, Point3, ReferenceObject, Surface, did_you_mean

if TYPE_CHECKING:  # importlib.resources.abc is Python 3.11's
    from importlib.resources.abc import Traversable


def _bundled() -> Path | Traversable:
    """The shipped court YAMLs: the repository's top-level ``courts/``, installed inside the
    package as ``fivepoint_sports.courts.bundled``; run from a checkout that is not installed,
    that folder itself."""
    try:
        return files("fivepoint_sports.courts.bundled")
    except ModuleNotFoundError:
        return Path(__file__).resolve().parents[2] / "courts"


BUNDLED = _bundled()

LINE_KINDS = ("segment", "circle", "arc")
POINT_KINDS = ("junction", "end", "spot")
OBJECT_KINDS = ("goal", "net_post", "net", "antenna", "backboard", "rim", "post", "other")
#: what ``{x}`` / ``{y}`` become for a positive (+1) or negative (-1) coordinate
TOKENS = {"x": {1: "right", -1: "left"}, "y": {1: "far", -1: "near"}}
#: how far (m) an arc's ``from``/``to`` point may lie off its radius
ON_RADIUS_TOL = 1e-3


def _is_real(value: Any) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(value)


def list_courts() -> list[str]:
    """Names of the courts shipped with the package (the repository's ``courts/`` folder)."""
    return sorted(p.name[:-5] for p in BUNDLED.iterdir() if p.name.endswith(".yaml"))


#: courts within this share of each other's length and of their width are one court to a
#: camera, whose lines fit either as well (FIBA's and the NBA's basketball courts: 2 %)
SAME_SIZE = 0.1


def other_courts(court: Court) -> list[Court]:
    """The bundled courts a camera can tell from ``court`` and from each other: those of
    another size (beyond :data:`SAME_SIZE` in length or width), each with its default
    parameters, the first of each size by name."""
    def same(a: Court, b: Court) -> bool:
        return abs(a.length - b.length) <= SAME_SIZE * b.length and \
            abs(a.width - b.width) <= SAME_SIZE * b.width
    others: list[Court] = []
    for other in map(_bundled_court, list_courts()):
        if not any(same(other, c) for c in [court, *others]):
            others.append(other)
    return others


@functools.cache
def _bundled_court(name: str) -> Court:
    """A bundled court, loaded once (courts are not changed once loaded)."""
    return load_court(name)


#: no court value (a coordinate or size in metres, an angle in degrees) lies beyond this: a
#: keypoint at 1e6 m took 45 s and 4.8 GB before numpy gave up
MAX_COURT_VALUE = 1000.0
#: a YAML document may expand, its aliases followed, to at most this many nodes: a "billion
#: laughs" file of a few hundred bytes expands to 10^9, and any message that shows a value of
#: it would take minutes and gigabytes to build. A court file has a few hundred
MAX_YAML_NODES = 100_000


class _BoundedLoader(yaml.SafeLoader):
    """PyYAML's safe loader that refuses a document expanding past :data:`MAX_YAML_NODES`
    before anything is built from it."""

    def compose_document(self) -> yaml.Node:
        node = super().compose_document()
        _expanded_size(node, {}, set())
        return node

    def construct_mapping(self, node: yaml.MappingNode, deep: bool = False) -> dict[Any, Any]:
        """A mapping, refusing a key given twice (YAML keeps the last without a word)."""
        seen = set()
        for key_node, _ in node.value:
            key = self.construct_object(key_node, deep=deep)
            if isinstance(key, str) and key in seen:
                raise yaml.constructor.ConstructorError(
                    None, None, f"`{key}` is given twice", key_node.start_mark)
            seen.add(key)
        return super().construct_mapping(node, deep=deep)


def _expanded_size(node: yaml.Node, sizes: dict[int, int], open_nodes: set[int]) -> int:
    """The node count of ``node`` with every alias followed (``sizes`` memoises shared nodes);
    a yaml.YAMLError past :data:`MAX_YAML_NODES` or for an alias inside its own anchor."""
    key = id(node)
    if key in sizes:
        return sizes[key]
    if key in open_nodes:
        raise yaml.YAMLError("an alias refers to the value that contains it")
    open_nodes.add(key)
    if isinstance(node, yaml.MappingNode):
        children = [n for pair in node.value for n in pair]
    elif isinstance(node, yaml.SequenceNode):
        children = list(node.value)
    else:
        children = []
    size = 1 + sum(_expanded_size(child, sizes, open_nodes) for child in children)
    open_nodes.discard(key)
    if size > MAX_YAML_NODES:
        raise yaml.YAMLError(f"its aliases expand it past {MAX_YAML_NODES} values")
    sizes[key] = size
    return size


def read_yaml(text: str) -> Any:
    """The document of a YAML text, safely (plain data only) and bounded
    (:data:`MAX_YAML_NODES`); yaml.YAMLError when malformed or too large."""
    return yaml.load(text, Loader=_BoundedLoader)  # noqa: S506 (a SafeLoader)


def load_court(name_or_path: str | Path, **params: float) -> Court:
    """Load a court by name (``courts/<name>.yaml``) or from a YAML file path.

    ``params`` override the file's parameter defaults.  Raises :class:`.CourtFileError` for an
    unknown name, an unreadable or malformed file, or an unknown or out-of-range parameter.
    """
    path = _court_path(name_or_path)
    file = _display(path)
    try:
        data = read_yaml(path.read_text(encoding="utf-8"))
    except OSError as exc:
        raise CourtFileError(file, f"cannot read the file: {exc.strerror or exc}") from None
    except yaml.YAMLError as exc:
        raise CourtFileError(file, f"not valid YAML: {exc}") from None
    return _Builder(file, params).build(data, path)


def _court_path(name_or_path: str | Path) -> Path | Traversable:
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
        return BUNDLED / f"{text}.yaml"
    close = difflib.get_close_matches(text, known, n=3, cutoff=0.5)
    hint = f"; close matches: {', '.join(close)}" if close else ""
    raise CourtFileError(
        None,
        f"unknown court {text!r}; known courts: {', '.join(known)}{hint} "
        "(or give the path of a YAML file)",
    )


def _display(path: Path | Traversable) -> str:
    """A court file's name in messages: relative to the working folder where it is inside it."""
    try:
        return str(Path(str(path)).resolve().relative_to(Path.cwd().resolve()))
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
    """Validates a parsed court file and builds the :class:`.Court` (one use per file)."""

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
            self.fail(field, f"expected a mapping, got {show_value(value)}")
        for key in value:
            if not isinstance(key, str):
                self.fail(field, f"keys must be strings, got {show_value(key)}")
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
                    f"unknown key{did_you_mean(key, allowed)}; allowed: {', '.join(allowed)}",
                )
        for key in required:
            if key not in value:
                self.fail(_join(field, key), "required but missing")
        return value

    def sequence(self, value: Any, field: str, length: int | None = None) -> list[Any]:
        if not isinstance(value, list):
            self.fail(field, f"expected a list, got {show_value(value)}")
        if length is not None and len(value) != length:
            self.fail(field, f"expected a list of {length} items, got {len(value)}")
        return value

    def text(self, value: Any, field: str) -> str:
        if not isinstance(value, str) or not value.strip():
            self.fail(field, f"expected a non-empty string, got {show_value(value)}")
        return value

    def number(self, value: Any, field: str, positive: bool = False) -> float:
        """A number or an expression of the parameters (and, if asked, a positive one), within
        :data:`MAX_COURT_VALUE`."""
        what = "a positive number" if positive else "a number"
        try:
            result = evaluate(value, self.names)
        except (ValueError, OverflowError) as exc:
            self.fail(field, f"expected {what}, got {show_value(value)}: {exc}")
        shown = show_value(value) + (f" (= {result:g})" if isinstance(value, str) else "")
        if positive and result <= 0:
            self.fail(field, f"expected {what}, got {shown}")
        self.check_bounded(result, field, shown)
        return result

    def literal(self, value: Any, field: str, what: str = "") -> float:
        if not _is_real(value):
            self.fail(field, f"{what}expected a number, got {show_value(value)}")
        self.check_bounded(float(value), field, show_value(value))
        return float(value)

    def check_bounded(self, value: float, field: str, shown: str) -> None:
        """Fail for a value no court has (metres, degrees): beyond :data:`MAX_COURT_VALUE`."""
        if abs(value) > MAX_COURT_VALUE:
            self.fail(field, f"expected a value within +-{MAX_COURT_VALUE:g} (metres or "
                             f"degrees; no court is larger), got {shown}")

    def rgb(self, value: Any, field: str) -> RGB:
        items = self.sequence(value, field, 3)
        if not all(isinstance(c, int) and not isinstance(c, bool) and 0 <= c <= 255 for c in items):
            self.fail(field, f"expected [r, g, b] with integers 0-255, got {show_value(value)}")
        return (items[0], items[1], items[2])

    def template(self, name: Any, field: str) -> tuple[str, ...]:
        """Check a (possibly mirrored) name; return its placeholders' axes."""
        if not isinstance(name, str) or not _TEMPLATE.fullmatch(name):
            self.fail(
                field,
                f"bad name {show_value(name)}: use snake_case, with {{x}} or {{y}} if mirrored",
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
        extent = self.fields(top["extent"], "extent", ("length", "width"), ("free_zone",))
        length = self.number(extent["length"], "extent.length", positive=True)
        width = self.number(extent["width"], "extent.width", positive=True)
        free_zone = self.number(extent.get("free_zone", 0), "extent.free_zone")
        if free_zone < 0:
            self.fail("extent.free_zone", f"expected a number >= 0, got {free_zone:g}")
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
            free_zone=free_zone,
            source=path,
        )

    def identifier(self, name: str, field: str) -> None:
        if not _IDENT.fullmatch(name) or name in FUNCTIONS:
            self.fail(field, f"bad name {name!r}: use a lower-case identifier (not `sqrt`)")
        if name in self.names:
            self.fail(field, f"`{name}` is already defined")

    def parameters(self, raw: Any) -> dict[str, float]:
        raw = self.mapping({} if raw is None else raw, "parameters")
        for key in self.overrides:
            if key not in raw:
                known = ", ".join(raw) or "none"
                hint = did_you_mean(key, raw)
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
                        f"expected one of {', '.join(POINT_KINDS)}, got {show_value(kind)}",
                    )
                spec = {"x": spec["x"], "y": spec["y"]}
            elif not isinstance(spec, list):
                self.fail(field, f"expected [x, y] or {{x, y, kind}}, got {show_value(spec)}")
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
            self.fail(field, f"bad point name {show_value(value)}")
        for a in _axes(value):
            if a not in active:
                self.fail(field, f"`{value}` uses {{{a}}} but the name of its item has no {{{a}}}")
        name = _fill(value, flips)
        if name not in pool:
            what = "ground keypoint" if pool is not self.points else "point"
            self.fail(field, f"unknown {what} `{name}`{did_you_mean(name, pool)}")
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
            self.fail(field, f"expected a point name or {shape}, got {show_value(value)}")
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
                _join(field, "kind"),
                f"expected one of {', '.join(LINE_KINDS)}, got {show_value(kind)}",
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
                        f"{show_value(spec[key])} is {np.linalg.norm(v):.4f} m from the centre, "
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
                f"expected one of {', '.join(OBJECT_KINDS)}, got {show_value(spec['kind'])}",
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
                if xyz[2] < 0:
                    self.fail(_join(pfield, "z"), f"must be >= 0: `{template}` would stand "
                                                  "below the court's plane")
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
