"""Court models against rulebook figures.

The expected numbers are written here from the rulebooks, independently of courts/*.yaml.  Per
CONVENTIONS.md keypoints lie on the lines' centre-lines, so each rulebook distance (taken to the
edge of a line that the rulebook names) is corrected by half a line width, spelled out.
"""

# ruff: noqa: E501  (the tables below keep one case a line)
from __future__ import annotations

import copy
import math
import time
from pathlib import Path
from typing import Any

import cv2
import numpy as np
import pytest
import yaml

from fivepoint_sports.cli.courts import court_table
from fivepoint_sports.courts.expressions import evaluate
from fivepoint_sports.courts.loader import list_courts, load_court, read_yaml
from fivepoint_sports.courts.model import Court, CourtLine, points_on_line
from fivepoint_sports.errors import CourtFileError
from fivepoint_sports.outputs.court_diagram import draw_birdseye

COURTS = ["badminton", "basketball", "basketball_nba", "soccer", "tennis", "volleyball"]
FT, INCH = 0.3048, 0.0254
SIDES = {"x": {-1: "left", 1: "right"}, "y": {-1: "near", 1: "far"}}


def mirror_images(template: str, x: float, y: float, z: float) -> dict[str, tuple[float, ...]]:
    """The points a mirrored name stands for, by the naming scheme (left/right = -x/+x,
    near/far = -y/+y), written out here rather than taken from the loader."""
    out = {}
    for sx in (-1, 1) if "{x}" in template else (1,):
        for sy in (-1, 1) if "{y}" in template else (1,):
            name = template.replace("{x}", SIDES["x"][sx]).replace("{y}", SIDES["y"][sy])
            out[name] = (sx * x, sy * y, z)
    return out


@pytest.fixture(scope="module")
def courts() -> dict[str, Court]:
    return {name: load_court(name) for name in COURTS}


# (court, point name, x, y, z): rulebook figure, minus/plus half a line width where the rule
# measures to a line's edge.
SOCCER_H = 0.12 / 2  # Law 1: lines (and goal posts) at most 12 cm wide; the model's default
FIBA_H = 0.05 / 2  # FIBA Art. 2.4: lines 5 cm
NBA_H = 1 * INCH  # NBA Rule 1: lines 2 in
EXPECTED = [
    # soccer, 105 x 68 m, lines belong to the areas they bound
    ("soccer", "{x}_{y}_corner", 52.5 - SOCCER_H, 34 - SOCCER_H, 0),
    ("soccer", "{y}_halfway_line_end", 0, 34 - SOCCER_H, 0),
    ("soccer", "centre_spot", 0, 0, 0),
    ("soccer", "{y}_centre_circle_halfway", 0, 9.15 - SOCCER_H, 0),
    (
        "soccer",
        "{x}_{y}_penalty_area_corner",
        52.5 - 16.5 + SOCCER_H,
        7.32 / 2 + 16.5 - SOCCER_H,
        0,
    ),
    ("soccer", "{x}_{y}_penalty_area_goal_line", 52.5 - SOCCER_H, 20.16 - SOCCER_H, 0),
    ("soccer", "{x}_{y}_goal_area_corner", 52.5 - 5.5 + SOCCER_H, 3.66 + 5.5 - SOCCER_H, 0),
    ("soccer", "{x}_penalty_mark", 52.5 - SOCCER_H - 11, 0, 0),
    (
        "soccer",
        "{x}_{y}_penalty_arc_end",
        36 + SOCCER_H,
        math.sqrt((9.15 - SOCCER_H) ** 2 - ((52.5 - SOCCER_H - 11) - (36 + SOCCER_H)) ** 2),
        0,
    ),
    ("soccer", "{x}_{y}_corner_arc_touchline", 52.5 - SOCCER_H - (1 - SOCCER_H), 34 - SOCCER_H, 0),
    ("soccer", "{x}_{y}_goal_post_top", 52.5 - SOCCER_H, 7.32 / 2, 2.44),
    ("soccer", "{x}_{y}_goal_post_foot", 52.5 - SOCCER_H, 3.66, 0),
    # tennis, ITF Rule 1: to the outside of the lines; lines 5 cm, baseline 10 cm (the default)
    ("tennis", "{x}_{y}_doubles_corner", 23.77 / 2 - 0.05, 10.97 / 2 - 0.025, 0),
    ("tennis", "{x}_{y}_singles_baseline", 11.885 - 0.05, 8.23 / 2 - 0.025, 0),
    ("tennis", "{x}_service_t", 6.40 - 0.025, 0, 0),
    ("tennis", "{x}_{y}_service_line_sideline", 6.40 - 0.025, 4.115 - 0.025, 0),
    ("tennis", "{x}_centre_mark", 11.885 - 0.05, 0, 0),
    ("tennis", "{y}_net_post_top", 0, 5.485 + 0.914, 1.07),
    ("tennis", "{y}_net_post_foot", 0, 5.485 + 0.914, 0),
    ("tennis", "net_centre_top", 0, 0, 0.914),
    # volleyball, FIVB 1.3: lines 5 cm inside the 18 x 9 m; attack line's rear edge at 3 m
    ("volleyball", "{x}_{y}_corner", 9 - 0.025, 4.5 - 0.025, 0),
    ("volleyball", "{x}_{y}_attack_line_end", 3 - 0.025, 4.5 - 0.025, 0),
    ("volleyball", "{y}_centre_line_end", 0, 4.475, 0),
    ("volleyball", "{y}_net_top_sideline", 0, 4.475, 2.43),
    ("volleyball", "{y}_antenna_tip", 0, 4.5 + 0.005, 2.43 + 0.80),
    ("volleyball", "{y}_net_post_top", 0, 4.5 + 1.0, 2.55),
    # badminton, BWF Law 1: lines (40 mm) part of the areas they define
    ("badminton", "{x}_{y}_corner", 6.70 - 0.02, 3.05 - 0.02, 0),
    ("badminton", "{x}_{y}_singles_back", 6.70 - 0.02, 2.59 - 0.02, 0),
    ("badminton", "{x}_{y}_short_service_singles", 1.98 + 0.02, 2.59 - 0.02, 0),
    ("badminton", "{x}_{y}_long_service_doubles", 6.70 - 0.76 - 0.02, 3.05 - 0.02, 0),
    ("badminton", "{x}_short_service_centre", 1.98 + 0.02, 0, 0),
    ("badminton", "{x}_back_centre", 6.68, 0, 0),
    ("badminton", "net_centre_top", 0, 0, 1.524),
    ("badminton", "{y}_net_post_top", 0, 3.03, 1.55),
    # FIBA: 28 x 15 m to the boundary lines' inner edges
    ("basketball", "{x}_{y}_corner", 14 + FIBA_H, 7.5 + FIBA_H, 0),
    ("basketball", "{y}_centre_line_sideline", 0, 7.5 + FIBA_H, 0),
    ("basketball", "{y}_centre_circle_centre_line", 0, 1.80 - FIBA_H, 0),
    ("basketball", "{x}_{y}_lane_endline", 14 + FIBA_H, 2.45 - FIBA_H, 0),
    ("basketball", "{x}_{y}_lane_corner", 14 - 5.80 + FIBA_H, 2.45 - FIBA_H, 0),
    ("basketball", "{x}_{y}_free_throw_line_end", 14 - 5.80 + FIBA_H, 3.60 / 2 - FIBA_H, 0),
    ("basketball", "{x}_{y}_three_point_endline", 14 + FIBA_H, 7.5 - 0.90 - FIBA_H, 0),
    (
        "basketball",
        "{x}_{y}_three_point_arc_end",
        14 - 1.575 - math.sqrt((6.75 - FIBA_H) ** 2 - (7.5 - 0.90 - FIBA_H) ** 2),
        6.6 - FIBA_H,
        0,
    ),
    ("basketball", "{x}_{y}_backboard_bottom", 14 - 1.20, 1.80 / 2, 2.90),
    ("basketball", "{x}_{y}_backboard_top", 12.80, 0.90, 2.90 + 1.05),
    ("basketball", "{x}_rim_centre", 14 - 1.575, 0, 3.05),
    # NBA: 94 x 50 ft; lane 16 ft wide, free-throw line 19 ft from the baseline
    ("basketball_nba", "{x}_{y}_corner", 47 * FT + NBA_H, 25 * FT + NBA_H, 0),
    ("basketball_nba", "{x}_{y}_lane_corner", (47 - 19) * FT + NBA_H, 8 * FT - NBA_H, 0),
    ("basketball_nba", "{x}_{y}_lane_endline", 47 * FT + NBA_H, 8 * FT - NBA_H, 0),
    ("basketball_nba", "{x}_{y}_three_point_endline", 47 * FT + NBA_H, 22 * FT - NBA_H, 0),
    ("basketball_nba", "{x}_{y}_free_throw_circle", 28 * FT + NBA_H, 6 * FT - NBA_H, 0),
    ("basketball_nba", "{x}_rim_centre", (47 - 4 - 0.5 - 0.75) * FT, 0, 10 * FT),
    ("basketball_nba", "{x}_{y}_backboard_top", 43 * FT, 3 * FT, (9.5 + 3.5) * FT),
]


@pytest.mark.parametrize(
    ("court_name", "template", "x", "y", "z"), EXPECTED, ids=[f"{r[0]}:{r[1]}" for r in EXPECTED]
)
def test_rulebook_points(
    courts: dict[str, Court], court_name: str, template: str, x: float, y: float, z: float
) -> None:
    court = courts[court_name]
    for name, expected in mirror_images(template, x, y, z).items():
        assert name in court.keypoints, f"{name} missing; close: {court.close_matches(name)}"
        assert court.keypoints[name] == pytest.approx(expected, abs=1e-6), name


def test_list_courts() -> None:
    assert list_courts() == COURTS


@pytest.mark.parametrize("court_name", COURTS)
def test_ground_keypoints_lie_on_lines(courts: dict[str, Court], court_name: str) -> None:
    """A junction is on two or more lines' centre-lines (within 1 mm), a line end on one."""
    court = courts[court_name]
    for name, point in court.ground_keypoints.items():
        assert point[2] == 0
        kind = court.point_kinds[name]
        on = [line.name for line in court.lines if name in points_on_line(line, {name: point})]
        needed = {"junction": 2, "end": 1, "spot": 0}[kind]
        assert len(on) >= needed, f"{name} ({kind}) is on {on}"


@pytest.mark.parametrize("court_name", COURTS)
def test_half_turn_symmetry(courts: dict[str, Court], court_name: str) -> None:
    """Every named point and every line's samples map onto the court under a half turn about Z."""
    court = courts[court_name]
    points = court.keypoint_array(court.keypoints)
    turned = points * [-1, -1, 1]
    gaps = np.linalg.norm(turned[:, None, :] - points[None, :, :], axis=2).min(axis=1)
    assert gaps.max() < 1e-9
    for samples in court.polylines(max_step=0.5):
        for p in samples * [-1, -1, 1]:
            assert min(line.distance(p) for line in court.lines) < 1e-9


@pytest.mark.parametrize("court_name", COURTS)
def test_point_groups(courts: dict[str, Court], court_name: str) -> None:
    court = courts[court_name]
    ground, reference = court.ground_keypoints, court.reference_points
    assert set(ground) | set(reference) == set(court.keypoints)
    assert not set(ground) & set(reference)
    assert all(p[2] == 0 for p in ground.values())
    assert court.off_plane_points and all(p[2] > 0 for p in court.off_plane_points.values())
    assert set(court.off_plane_points) <= set(reference)
    assert reference == {n: p for obj in court.objects for n, p in obj.points.items()}


def test_reference_points_include_feet(courts: dict[str, Court]) -> None:
    soccer = courts["soccer"]
    assert soccer.reference_points["left_near_goal_post_foot"][2] == 0
    assert "left_near_goal_post_foot" not in soccer.off_plane_points
    assert "left_near_goal_post_foot" not in soccer.ground_keypoints
    goals = [obj for obj in soccer.objects if obj.kind == "goal"]
    assert [g.name for g in goals] == ["left_goal", "right_goal"]
    assert len(goals[0].cylinders) == 3  # two posts and the crossbar


def test_soccer_dimensions_are_parameters() -> None:
    court = load_court("soccer", length=100, width=64)
    assert court.length == 100 and court.width == 64
    assert court.keypoints["right_far_corner"] == pytest.approx((50 - 0.06, 32 - 0.06, 0))
    assert court.keypoints["left_near_corner"] == pytest.approx((-49.94, -31.94, 0))
    # the penalty area is fixed to the goal, not to the pitch width
    assert court.keypoints["right_far_penalty_area_corner"] == pytest.approx(
        (50 - 16.5 + 0.06, 20.10, 0)
    )
    thin = load_court("soccer", line_width=0.10)
    assert thin.keypoints["right_far_corner"] == pytest.approx((52.45, 33.95, 0))


def test_volleyball_women_net_height() -> None:
    women = load_court("volleyball", net_height=2.24)
    for side in ("near", "far"):
        assert women.keypoints[f"{side}_net_top_sideline"][2] == pytest.approx(2.24)
        assert women.keypoints[f"{side}_antenna_tip"][2] == pytest.approx(2.24 + 0.80)
    assert load_court("volleyball").parameters["net_height"] == 2.43


@pytest.mark.parametrize(
    ("params", "message"),
    [
        ({"net_heigth": 2.24}, "unknown parameter `net_heigth` (did you mean `net_height`?)"),
        ({"net_height": 3.5}, "above the maximum"),  # out of the declared range
        ({"net_height": "tall"}, "expected a number, got 'tall'"),
        ({"post_offset": True}, "expected a number, got True"),  # bools are not numbers
    ],
)
def test_bad_parameters(params: dict[str, Any], message: str) -> None:
    with pytest.raises(CourtFileError, match="volleyball.yaml") as err:
        load_court("volleyball", **params)
    assert message in str(err.value)


def test_unknown_court_name_lists_close_matches() -> None:
    with pytest.raises(CourtFileError) as err:
        load_court("tenis")
    message = str(err.value)
    assert "close matches: tennis" in message
    assert all(name in message for name in COURTS)
    with pytest.raises(CourtFileError, match="no such court file"):
        load_court("nowhere/futsal.yaml")


def test_fiba_three_point_arc(courts: dict[str, Court]) -> None:
    """Arc of 6.75 m (outer edge) about the point 1.575 m from the end line, towards the centre."""
    arc = next(line for line in courts["basketball"].lines if line.name == "right_three_point_arc")
    assert arc.kind == "arc" and arc.radius == pytest.approx(6.75 - FIBA_H)
    assert arc.centre == pytest.approx([14 - 1.575, 0])
    samples = arc.sample(0.05)
    assert samples[:, 0].min() == pytest.approx(14 - 1.575 - 6.725, abs=1e-4)
    assert samples[:, 0].max() < 14


def test_points_on_line(courts: dict[str, Court]) -> None:
    tennis = courts["tennis"]
    baseline = next(line for line in tennis.lines if line.name == "right_baseline")
    assert baseline.width == 0.10
    assert sorted(points_on_line(baseline, tennis.ground_keypoints)) == sorted(
        ["right_near_doubles_corner", "right_far_doubles_corner", "right_near_singles_baseline",
         "right_far_singles_baseline", "right_centre_mark"]
    )  # fmt: skip
    assert points_on_line(baseline, {"post_top": (11.835, 0, 1.0)}) == []  # off the ground


@pytest.mark.parametrize("court_name", COURTS)
def test_polylines(courts: dict[str, Court], court_name: str) -> None:
    court = courts[court_name]
    polylines = court.polylines(max_step=0.2)
    assert len(polylines) == len(court.lines)
    for line, pts in zip(court.lines, polylines, strict=True):
        assert pts.ndim == 2 and pts.shape[1] == 3 and len(pts) >= 2
        assert np.all(pts[:, 2] == 0)
        assert np.linalg.norm(np.diff(pts, axis=0), axis=1).max() <= 0.2 + 1e-9
        assert max(line.distance(p) for p in pts) < 1e-9


def test_keypoint_array_and_close_matches(courts: dict[str, Court]) -> None:
    tennis = courts["tennis"]
    arr = tennis.keypoint_array(["left_near_doubles_corner", "near_net_post_top"])
    assert arr.shape == (2, 3)
    assert arr[1] == pytest.approx([0, -(5.485 + 0.914), 1.07])
    assert tennis.keypoint_array([]).shape == (0, 3)
    with pytest.raises(KeyError, match="left_near_doubles_corner"):
        tennis.keypoint_array(["left_near_dubles_corner"])
    assert tennis.close_matches("left_near_dubles_corner")[0] == "left_near_doubles_corner"


def test_court_table(courts: dict[str, Court]) -> None:
    table = court_table(courts["basketball"])
    assert table.row_count == len(courts["basketball"].keypoints)
    assert [c.header for c in table.columns] == ["point", "kind", "x (m)", "y (m)", "z (m)"]


@pytest.mark.parametrize("court_name", ["tennis", "soccer"])
def test_draw_birdseye(tmp_path: Path, courts: dict[str, Court], court_name: str) -> None:
    court = courts[court_name]
    path = tmp_path / f"{court_name}.png"
    img = draw_birdseye(court, path, px_per_m=20, margin_m=2)
    expected = (round((court.width + 4) * 20), round((court.length + 4) * 20), 3)
    assert img.shape == expected
    written = cv2.imread(str(path))
    assert written is not None and written.shape == expected
    assert np.array_equal(written, img)


def test_draw_birdseye_paints_lines_at_their_place(courts: dict[str, Court]) -> None:
    tennis = courts["tennis"]
    img = draw_birdseye(tennis, px_per_m=100, margin_m=1, labels=False)
    # a point on the far doubles sideline, 3 m from the net: white; 20 cm inside it: court blue
    on_line = img[round((5.485 + 1 - 5.46) * 100), round((11.885 + 1 + 3) * 100)]
    inside = img[round((5.485 + 1 - 5.26) * 100), round((11.885 + 1 + 3) * 100)]
    assert on_line.min() > 230
    assert tuple(inside[::-1]) == tennis.surface.playing


# --------------------------------------------------------------------------------------------
# User court files and malformed files

MINIMAL: dict[str, Any] = {
    "name": "mini",
    "description": "a 10 x 6 m rectangle",
    "parameters": {"length": {"default": 10, "min": 5, "max": 20}},
    "derived": {"hx": "length/2"},
    "extent": {"length": "length", "width": 6},
    "line_colour": [255, 255, 255],
    "surfaces": {"plain": {"playing": [0, 128, 0]}},
    "keypoints": {"{x}_{y}_corner": ["hx", 3], "centre": {"x": 0, "y": 0, "kind": "spot"}},
    "lines": [
        {"name": "{y}_side", "kind": "segment", "width": 0.05, "from": "left_{y}_corner", "to": "right_{y}_corner"},
        {"name": "{x}_end", "kind": "segment", "width": 0.05, "from": "{x}_near_corner", "to": "{x}_far_corner"},
        {"name": "circle", "kind": "circle", "width": 0.05, "centre": "centre", "radius": 1},
        {"name": "{x}_arc", "kind": "arc", "width": 0.05, "centre": [1.5, 0], "radius": 1, "start_deg": 90, "end_deg": 270},
    ],
    "objects": [
        {
            "name": "{y}_post",
            "kind": "post",
            "colour": [0, 0, 0],
            "points": {"{y}_post_top": [0, 3.5, 1]},
            "cylinders": [{"from": [0, 3.5, 0], "to": "{y}_post_top", "radius": 0.05}],
        }
    ],
}  # fmt: skip


def write(tmp_path: Path, data: Any, name: str = "courts/x.yaml") -> Path:
    path = tmp_path / name
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(yaml.safe_dump(data, sort_keys=False) if not isinstance(data, str) else data)
    return path


def test_user_court_file(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(tmp_path)
    path = write(tmp_path, MINIMAL)
    court = load_court("courts/x.yaml", length=12)
    assert court.name == "mini" and court.length == 12 and court.source == Path("courts/x.yaml")
    assert load_court(path).keypoints == load_court("courts/x.yaml").keypoints
    assert court.keypoints["left_near_corner"] == (-6, -3, 0)
    assert court.keypoints["far_post_top"] == (0, 3.5, 1)
    assert [obj.name for obj in court.objects] == ["near_post", "far_post"]
    base, top, radius = court.objects[0].cylinders[0]
    assert base == pytest.approx([0, -3.5, 0]) and top == pytest.approx([0, -3.5, 1])
    # an arc declared once for x > 0 (bulging towards -x) and mirrored (bulging towards +x)
    arcs = {line.name: line for line in court.lines if line.kind == "arc"}
    assert arcs["right_arc"].sample(0.1)[:, 0].min() == pytest.approx(0.5)
    assert arcs["left_arc"].sample(0.1)[:, 0].max() == pytest.approx(-0.5)
    assert court.ground_keypoints["centre"] == (0, 0, 0) and court.point_kinds["centre"] == "spot"


DELETE = object()


def mutate(data: dict[str, Any], path: tuple[Any, ...], value: Any) -> dict[str, Any]:
    data = copy.deepcopy(data)
    target = data
    for key in path[:-1]:
        target = target[key]
    if value is DELETE:
        del target[path[-1]]
    else:
        target[path[-1]] = value
    return data


# (where to change MINIMAL, the new value, field named in the message, part of the problem)
MALFORMED = [
    # coordinates no court has: one overflowed, one took 45 s and 4.8 GB
    (("keypoints", "centre"), [1e300, 0], "keypoints.centre[0]", "within +-1000"),
    (("keypoints", "centre"), [1e6, 0], "keypoints.centre[0]", "within +-1000"),
    (("extent", "width"), 5e4, "extent.width", "within +-1000"),
    # a free zone of negative width
    (("extent", "free_zone"), "-1 - length", "extent.free_zone", "expected a number >= 0"),
    # a post top below the ground
    (("objects", 0, "points", "{y}_post_top"), [0, 3.5, -1], "objects[0].points.{y}_post_top.z", "below the court's plane"),
    # a word where a width belongs
    (("lines", 3, "width"), "wide", "lines[3].width", "expected a positive number, got 'wide'"),
    # a negative width
    (("lines", 0, "width"), -0.05, "lines[0].width", "expected a positive number, got -0.05"),
    # a width expression that comes out negative
    (("lines", 0, "width"), "0.05 - hx", "lines[0].width", "(= -4.95)"),
    # a point with one coordinate
    (("keypoints", "{x}_{y}_corner"), ["hx"], "keypoints.{x}_{y}_corner", "expected a list of 2 items"),
    # a misspelt parameter in an expression
    (("keypoints", "centre", "x"), "lenght/2", "keypoints.centre.x", "unknown name `lenght` (did you mean `length`?)"),
    # code instead of arithmetic
    (("keypoints", "centre", "x"), "__import__('os').getcwd()", "keypoints.centre.x", "is not allowed"),
    # powers are not part of the expression language
    (("keypoints", "centre", "y"), "hx**2", "keypoints.centre.y", "is not allowed"),
    # an unknown keypoint kind
    (("keypoints", "centre", "kind"), "blob", "keypoints.centre.kind", "expected one of junction, end, spot"),
    # a mirrored point declared on the negative side
    (("keypoints", "{x}_{y}_corner"), [-5, 3], "keypoints.{x}_{y}_corner.x", "must be > 0"),
    # a typo in a referenced keypoint
    (("lines", 0, "from"), "left_{y}_cornr", "lines[0].from", "unknown ground keypoint `left_near_cornr`"),
    # a reference using a placeholder its line does not have
    (("lines", 2, "centre"), "{x}_near_corner", "lines[2].centre", "uses {x}"),
    # an unknown line kind
    (("lines", 0, "kind"), "spline", "lines[0].kind", "expected one of segment, circle, arc"),
    # a circle without a radius
    (("lines", 2, "radius"), DELETE, "lines[2].radius", "required for a circle"),
    # a segment with a radius
    (("lines", 0, "radius"), 2, "lines[0].radius", "not used by a segment"),
    # an arc given both by angles and by end points
    (("lines", 3, "from"), [1.5, 1], "lines[3]", "an arc needs either"),
    # an arc whose end angle is before its start
    (("lines", 3, "end_deg"), 80, "lines[3]", "end_deg must exceed start_deg"),
    # a name that is not snake_case
    (("lines", 1, "name"), "{x}_End", "lines[1].name", "bad name"),
    # lines given as a mapping
    (("lines",), {"a": 1}, "lines", "expected a list"),
    # a misspelt top-level key
    (("colour",), [1, 2, 3], "colour", "unknown key (did you mean `line_colour`?)"),
    # a required section left out
    (("extent",), DELETE, "extent", "required but missing"),
    # a colour channel out of range
    (("surfaces", "plain", "playing"), [0, 128, 300], "surfaces.plain.playing", "integers 0-255"),
    # a parameter default that is not a number
    (("parameters", "length", "default"), "ten", "parameters.length.default", "expected a number"),
    # a parameter default outside its own range
    (("parameters", "length", "default"), 30, "parameters.length", "above the maximum 20"),
    # a derived value dividing by zero
    (("derived", "hx"), "length/0", "derived.hx", "division by zero"),
    # a derived value shadowing a parameter
    (("derived", "length"), 3, "derived.length", "already defined"),
    # an unknown object kind
    (("objects", 0, "kind"), "flag", "objects[0].kind", "expected one of goal"),
    # an object point without z
    (("objects", 0, "points", "{y}_post_top"), [0, 3.5], "objects[0].points.{y}_post_top", "expected a list of 3 items"),
    # an object point that lacks its object's placeholder
    (("objects", 0, "points", "post_top"), [0, 3.5, 1], "objects[0].points.post_top", "must contain {y}"),
    # an object point whose name is already taken
    (("objects", 0, "points", "left_{y}_corner"), [-5, 3, 0], "objects[0].points.left_{y}_corner", "declared twice"),
    # a geometry part using a placeholder its object does not have
    (("objects", 0, "cylinders", 0, "to"), "{x}_post_top", "objects[0].cylinders[0].to", "uses {x}"),
    # a geometry part without a radius
    (("objects", 0, "cylinders", 0, "radius"), DELETE, "objects[0].cylinders[0].radius", "required but missing"),
]  # fmt: skip


@pytest.mark.parametrize(
    ("where", "value", "field", "problem"), MALFORMED, ids=[m[2] + ":" + m[3] for m in MALFORMED]
)
def test_malformed_file(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, where: tuple[Any, ...], value: Any,
    field: str, problem: str,
) -> None:  # fmt: skip
    monkeypatch.chdir(tmp_path)
    write(tmp_path, mutate(MINIMAL, where, value))
    with pytest.raises(CourtFileError) as err:
        load_court("courts/x.yaml")
    message = str(err.value)
    assert message.startswith(f"courts/x.yaml: field `{field}`: "), message
    assert problem in message, message
    assert err.value.file == "courts/x.yaml" and err.value.field == field
    assert isinstance(err.value, ValueError)


@pytest.mark.parametrize(
    ("text", "problem"),
    [
        ("name: [unclosed\n", "not valid YAML"),  # a YAML syntax error
        ("- just\n- a list\n", "expected a mapping"),  # not a mapping at the top
        ("", "expected a mapping, got None"),  # an empty file
    ],
)
def test_unparsable_file(tmp_path: Path, text: str, problem: str) -> None:
    path = write(tmp_path, text, "bad.yaml")
    with pytest.raises(CourtFileError, match="bad.yaml") as err:
        load_court(path)
    assert problem in str(err.value)


#: a "billion laughs": a few hundred bytes whose aliases expand to 9^9 values
ALIAS_BOMB = "a: &a [" + ", ".join(["lol"] * 9) + "]\n" + "".join(
    f"{b}: &{b} [" + ", ".join([f"*{a}"] * 9) + "]\n" for a, b in zip("abcdefgh", "bcdefghi")
) + "name: *i\nlength: *i\n"


def test_a_key_given_twice_is_refused(tmp_path: Path) -> None:
    text = yaml.safe_dump(MINIMAL, sort_keys=False).replace(
        "  centre:", "  '{x}_{y}_corner': [1, 1]\n  centre:", 1)
    path = write(tmp_path, text, "twice.yaml")
    with pytest.raises(CourtFileError, match=r"`\{x\}_\{y\}_corner` is given twice"):
        load_court(path)


def test_an_alias_bomb_is_refused_before_anything_is_built(tmp_path: Path) -> None:
    path = write(tmp_path, ALIAS_BOMB, "bomb.yaml")
    t0 = time.perf_counter()
    with pytest.raises(CourtFileError, match="aliases expand it past"):
        load_court(path)
    assert time.perf_counter() - t0 < 5.0  # (it took minutes and gigabytes)
    # a few aliases are plain YAML and fine
    assert read_yaml("a: &x [1, 2]\nb: *x\n") == {"a": [1, 2], "b": [1, 2]}
    with pytest.raises(yaml.YAMLError, match="contains it"):
        read_yaml("a: &x [1, *x]\n")


# --------------------------------------------------------------------------------------------
# The expression evaluator


def test_evaluate() -> None:
    names = {"length": 105.0, "w": 0.12}
    assert evaluate("length/2 - 16.5", names) == 36.0
    assert evaluate("-(w/2) + sqrt(9)", names) == pytest.approx(2.94)
    assert evaluate(7, names) == 7.0
    for bad in [
        "length**2",
        "__import__('os')",
        "length.real",
        "[1]",
        "1 if w else 2",
        "lambda: 1",
        "sqrt(-1)",
        "sqrt(1, 2)",
        "abs(-1)",
        "1/0",
        "1e308*10",
        "nan_name",
        "",
        True,
        None,
    ]:
        with pytest.raises(ValueError):
            evaluate(bad, names)  # type: ignore[arg-type]


def test_court_line_geometry() -> None:
    seg = CourtLine("s", "segment", 0.05, start=np.array([0.0, 0.0]), end=np.array([1.0, 0.0]))
    assert seg.distance((0.5, 0.2)) == pytest.approx(0.2)
    assert seg.distance((2.0, 0.0)) == pytest.approx(1.0)
    arc = CourtLine(
        "a", "arc", 0.05, centre=np.array([0.0, 0.0]), radius=1.0, start_deg=0, end_deg=90
    )
    assert arc.distance((0.0, 1.0)) == pytest.approx(0.0, abs=1e-12)
    # off the arc: the distance to its nearer end
    assert arc.distance((-1.0, 0.0)) == pytest.approx(math.sqrt(2))
    samples = arc.sample(0.01)
    assert samples[0] == pytest.approx([1, 0, 0]) and samples[-1] == pytest.approx([0, 1, 0])
