"""Broadcast-like renderer with ground truth: test data for court-line and keypoint detectors.

Renders what a sports broadcast shows: the playing surface (grass with mowing stripes and wear,
hard court or clay, hardwood planks) with its lines at rulebook width, the court's 3-D objects
(goals with nets, net posts, nets with their bands, antennae, backboards and rims), advertising
boards, stands with a crowd, a scoreboard overlay, players and officials moving about with their
shadows, uneven lighting, vignetting, motion blur when the camera pans fast, sensor noise, the
camera's edge enhancement and (in a clip) the mp4 codec.  Beside each clip it writes the truth:
the camera of every frame (the CSV of CONVENTIONS.md) and every named point's pixel position and
visibility (JSON).

How it works, and why it is fast (>= 10 frames/s at 1280 x 720 on one core):

- the ground is painted once per clip as a top-down texture (1-3 cm per texel) with a mip
  pyramid; a frame warps it with the camera's homography (:func:`cv2.warpPerspective`), in
  horizontal bands that each take the pyramid level matching their ground footprint, so that
  far grass and lines do not alias;
- boards and stands are textured quads warped into their bounding boxes only; objects, people
  and shadows are anti-aliased polygons projected from 3-D; everything is clipped to a near
  plane in front of the camera; a stand is a one-sided shell seen from the court side only
  (back-face culled), so that a camera in a stand never sees its own stand from inside;
- drawing follows the painter's algorithm: far venue, then the court's content sorted by depth
  (split at the net's plane where there is one), then the venue between the camera and the court,
  then screen overlays;
- visibility: a point is visible when it projects inside the image, in front of the camera, and
  no drawn polygon that covers its pixel lies in front of it (depth from the polygon's 3-D plane;
  translucent nets count as occluders, shadows do not; an object does not hide its own points).

Pixel convention: integer coordinates are pixel centres (OpenCV's), for the projection, the
warps and the polygon fills alike; ``u = f x/z + cx`` with the principal point at ``(w/2, h/2)``.

Clips and the shipped samples are made by :mod:`fivepoint_sports.synth.clip`.
"""

from __future__ import annotations

import math
from collections import OrderedDict
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import cv2
import numpy as np

from ..camera import Camera
from ..courts.loader import load_court
from ..courts.model import BGR, Court, ReferenceObject, bgr
from .people import (
    BODY_HALF_DEPTH_M,
    CAP_SLOTS,
    KIT_SHIRTS,
    POLY_SLOTS,
    People,
    figures,
    sport_people,
    stadiums,
)
from .raster import (
    NEAR_M,
    clip_box,
    clip_halfplane,
    clip_near,
    fill_polygon,
    fixed_point,
    inside_polygon,
    plane_through,
)
from .textures import (
    AD_COLOURS,
    Pyramid,
    board_texture,
    crowd_texture,
    ground_texture,
    mesh_texture,
    texel_footprint,
)
from .venue import STAND_SIDES, side_frame, stand_frame, venue_for

#: clip frame rate and exposure: the shutter is open for this fraction of a frame interval
SHUTTER_FRACTION = 0.5

#: a polygon hides a point only if it lies this much (m, plus 0.2 % of the depth) in front of it
DEPTH_TOL_M = 0.03

MIN_SIZE, MAX_SIZE = 64, 4096


@dataclass
class _Prim:
    """One drawable: ``draw(frame)`` paints it; ``polys`` (px) are what it covers, lying on the
    world ``plane`` (n, d) (None: a screen overlay in front of everything); ``owner`` is the
    object or person it belongs to (it does not hide its own points)."""

    layer: float
    depth: float
    owner: str
    draw: Callable[[np.ndarray], None]
    polys: list[np.ndarray] = field(default_factory=list)
    plane: np.ndarray | None = None


@dataclass(frozen=True)
class FrameTruth:
    """Ground truth of one rendered frame.

    ``names`` of every named point of the court (ground keypoints, then reference points);
    ``uv`` (N, 2) their pixels (NaN behind the camera); ``visible`` (N,) inside the image, in
    front of the camera and not occluded; ``in_image`` (N,) the first two only;
    ``occluded_by`` {name: owner} for points in the image hidden by an object or person.
    """

    camera: Camera
    size: tuple[int, int]
    names: tuple[str, ...]
    uv: np.ndarray
    visible: np.ndarray
    in_image: np.ndarray
    occluded_by: dict[str, str]

    @property
    def points(self) -> dict[str, tuple[float, float, bool]]:
        """{name: (u, v, visible)}."""
        return {n: (float(p[0]), float(p[1]), bool(v))
                for n, p, v in zip(self.names, self.uv, self.visible)}

    @property
    def n_visible(self) -> int:
        return int(self.visible.sum())

    def to_json(self) -> dict[str, list[Any]]:
        """{name: [u, v, visible]} with u, v rounded to 1e-4 px (null behind the camera)."""
        out: dict[str, list[Any]] = {}
        for n, (u, v), vis in zip(self.names, self.uv, self.visible):
            if np.isfinite(u) and np.isfinite(v):
                out[n] = [round(float(u), 4), round(float(v), 4), bool(vis)]
            else:
                out[n] = [None, None, False]
        return out


#: the spacing (px) of the grid on which :func:`through_lens` computes where each pixel looks
LENS_GRID_PX = 8


def through_lens(pinhole_frame: np.ndarray, camera: Camera) -> np.ndarray:
    """The pinhole camera's image of the scene as ``camera``'s lens bends it: each pixel takes
    the pinhole image at its undistorted position (computed every :data:`LENS_GRID_PX` px and
    interpolated: the field is smooth to well under 0.01 px)."""
    h, w = pinhole_frame.shape[:2]
    us = np.append(np.arange(0, w, LENS_GRID_PX, dtype=float), w - 1)
    vs = np.append(np.arange(0, h, LENS_GRID_PX, dtype=float), h - 1)
    grid = np.stack(np.meshgrid(us, vs), axis=-1).reshape(-1, 2)
    source = camera.undistort(grid).reshape(len(vs), len(us), 2).astype(np.float32)
    full_u = np.interp(np.arange(w), us, np.arange(len(us))).astype(np.float32)
    full_v = np.interp(np.arange(h), vs, np.arange(len(vs))).astype(np.float32)
    gu, gv = np.meshgrid(full_u, full_v)
    map_u = cv2.remap(source[..., 0], gu, gv, cv2.INTER_LINEAR)
    map_v = cv2.remap(source[..., 1], gu, gv, cv2.INTER_LINEAR)
    return cv2.remap(pinhole_frame, map_u, map_v, cv2.INTER_LINEAR,
                     borderMode=cv2.BORDER_REPLICATE)


def _through_lens_truth(pinhole: FrameTruth, camera: Camera, graphics: FrameTruth
                        ) -> FrameTruth:
    """The truth of a frame drawn through ``camera``'s lens: each point where the lens puts
    it (``graphics``: their pixels, in the image, and the broadcast graphics over them),
    hidden where the scene hid it from the pinhole."""
    scene_hidden = set(pinhole.occluded_by)
    occluded = {n: o for n, o in pinhole.occluded_by.items()}
    occluded.update(graphics.occluded_by)
    hidden = np.isin(np.array(pinhole.names), list(scene_hidden | set(occluded)))
    return FrameTruth(camera, pinhole.size, pinhole.names, graphics.uv,
                      graphics.in_image & ~hidden, graphics.in_image, occluded)


def _visibility(court: Court, cam: Camera, size: tuple[int, int], prims: list[_Prim],
                owners: dict[str, str]) -> FrameTruth:
    """Project every named point and decide its visibility against the drawn polygons."""
    names = tuple(court.keypoints)
    X = np.array([court.keypoints[n] for n in names], float).reshape(-1, 3)
    Xc = cam.to_camera(X)
    z = Xc[:, 2]
    uv = cam.project(X)
    w, h = size
    front = z > 0
    with np.errstate(invalid="ignore"):
        in_image = front & (uv[:, 0] >= 0) & (uv[:, 0] <= w - 1) & (uv[:, 1] >= 0) & (
            uv[:, 1] <= h - 1)
    occluded: dict[str, str] = {}
    best = np.full(len(names), np.inf)
    idx = np.flatnonzero(in_image)
    if len(idx):
        pts = uv[idx]
        rays = np.column_stack([(pts - cam.principal_point) / cam.focal_px, np.ones(len(idx))])
        rays_w = rays @ cam.R  # R^T r: camera rays in court axes, with camera z = 1
        own = [owners.get(names[i], "") for i in idx]
        tol = DEPTH_TOL_M + 0.002 * z[idx]
        for prim in prims:
            if not prim.polys:
                continue
            hit = np.zeros(len(idx), bool)
            for poly in prim.polys:
                lo, hi = poly.min(0), poly.max(0)
                cand = (pts[:, 0] >= lo[0]) & (pts[:, 0] <= hi[0]) & (pts[:, 1] >= lo[1]) & (
                    pts[:, 1] <= hi[1])
                if cand.any():
                    sub = np.flatnonzero(cand)
                    hit[sub] |= inside_polygon(pts[sub], poly)
            if not hit.any():
                continue
            if prim.plane is None:
                depth = np.zeros(len(idx))
            else:
                n, d = prim.plane[:3], prim.plane[3]
                with np.errstate(divide="ignore", invalid="ignore"):
                    depth = (d - n @ cam.centre) / (rays_w @ n)
                depth = np.where(depth > 0, depth, np.inf)
            for j in np.flatnonzero(hit & (depth < z[idx] - tol)):
                if own[j] and own[j] == prim.owner:
                    continue
                if depth[j] < best[idx[j]]:
                    best[idx[j]] = depth[j]
                    occluded[names[idx[j]]] = prim.owner
    visible = in_image & ~np.isin(np.array(names), list(occluded))
    return FrameTruth(cam, (int(w), int(h)), names, uv, visible, in_image, occluded)


@dataclass
class _Quad:
    """A textured or flat venue quad: corners c0 (bottom-left), c1 (bottom-right), c2, c3 (top)
    in court metres; ``outward`` its horizontal normal away from the court."""

    corners: np.ndarray
    outward: np.ndarray
    order: int  # 0 stands (drawn first), 1 walls, 2 boards
    texture: Pyramid | None = None
    colour: BGR = (60, 60, 60)
    name: str = "venue"
    #: one-sided quads (a stand's shell): the unit normal of the side it is seen from; a camera
    #: on the other side does not see it (back-face culling).  None: two-sided (boards)
    front: np.ndarray | None = None


@dataclass(frozen=True)
class _Look:
    """A camera's image character: gain image (vignetting, gradient, white balance)."""

    gain: np.ndarray


def _goal_nets(obj: ReferenceObject, rng: np.random.Generator) -> list[dict[str, Any]]:
    """A goal's net as meshes, back, roof and sides in this order: the back 1.8-2.3 m behind
    the goal line on the ground and 0.9-1.6 m behind it at the crossbar's height."""
    pts = np.array([p for cyl in obj.cylinders for p in cyl[:2]])
    gx = float(np.median(pts[:, 0]))
    y0, y1, zt = pts[:, 1].min(), pts[:, 1].max(), pts[:, 2].max()
    sgn = math.copysign(1.0, gx)
    dt, db = float(rng.uniform(0.9, 1.6)), float(rng.uniform(1.8, 2.3))

    def top(y: float) -> np.ndarray:
        return np.array([gx, y, zt])

    quads = [
        np.array([[gx + sgn * db, y0, 0], [gx + sgn * db, y1, 0],
                  [gx + sgn * dt, y1, zt], [gx + sgn * dt, y0, zt]]),  # back
        np.array([top(y0), top(y1), top(y1) + [sgn * dt, 0, 0],
                  top(y0) + [sgn * dt, 0, 0]]),  # roof
    ] + [np.array([[gx, y, 0], [gx + sgn * db, y, 0], [gx + sgn * dt, y, zt],
                   [gx, y, zt]]) for y in (y0, y1)]  # sides
    return [dict(kind="mesh", quad=q, owner=obj.name, colour=(235, 235, 235), cell=0.12,
                 alpha=0.55, diamond=True) for q in quads]


def _soccer_extras(court: Court, team_colours: list[BGR]) -> list[dict[str, Any]]:
    """Corner flags: a pole 1.55 m high and its flag at each corner of the field."""
    out: list[dict[str, Any]] = []
    corners = [n for n, k in court.point_kinds.items() if n.endswith("_corner")
               and k == "junction" and "area" not in n]
    for n in corners:
        x, y, _ = court.keypoints[n]
        out.append(dict(kind="cylinder", base=np.array([x, y, 0.0]),
                        top=np.array([x, y, 1.55]), radius=0.02, colour=(40, 200, 240),
                        owner=f"corner_flag_{n}", stripes=None))
        out.append(dict(kind="flag", at=np.array([x, y, 1.55]), owner=f"corner_flag_{n}",
                        colour=(40, 60, 230)))
    return out


def _basketball_extras(court: Court, team_colours: list[BGR]) -> list[dict[str, Any]]:
    """The stanchions holding the backboards (a padded base 1.5 m behind the end line, an arm
    over to the board) and the scorer's table."""
    hl, hw = court.half_length, court.half_width
    out: list[dict[str, Any]] = []
    for obj in court.objects:
        if obj.kind != "backboard" or not obj.quads:
            continue
        q = obj.quads[0]
        bx = float(q[:, 0].mean())
        sgn = math.copysign(1.0, bx)
        base_x = sgn * (hl + 1.5)
        base = np.array([base_x, 0.0, 0.0])
        out.append(dict(kind="box", centre=base + [0, 0, 0.55], size=(1.3, 1.1, 1.1),
                        colour=(120, 60, 20), owner=obj.name))
        top = np.array([base_x, 0.0, 1.1])
        arm = np.array([bx + sgn * 0.35, 0.0, float(q[:, 2].max()) + 0.1])
        out.append(dict(kind="cylinder", base=top, top=arm, radius=0.11,
                        colour=(60, 60, 64), owner=obj.name, stripes=None))
        out.append(dict(kind="cylinder", base=arm, top=arm - [sgn * 0.3, 0, 0.45],
                        radius=0.06, colour=(60, 60, 64), owner=obj.name, stripes=None))
    out.append(dict(kind="box", centre=np.array([0.0, -(hw + 2.2), 0.4]),
                    size=(7.0, 0.7, 0.8), colour=(35, 35, 40), owner="scorers_table",
                    venue=True))
    return out


def _volleyball_extras(court: Court, team_colours: list[BGR]) -> list[dict[str, Any]]:
    """Pads (in the second team's colour) round the net posts, the first referee's stand, the
    scorer's table."""
    hw = court.half_width
    out: list[dict[str, Any]] = []
    pad = tuple(int(c) for c in team_colours[1])
    for obj in court.objects:
        if obj.kind == "net_post":
            for base, _top, _r in obj.cylinders:
                out.append(dict(kind="cylinder", base=base, top=base + [0, 0, 2.0],
                                radius=0.13, colour=pad, owner=obj.name, stripes=None))
    out.append(dict(kind="box", centre=np.array([0.0, hw + 1.8, 0.72]),
                    size=(0.7, 0.8, 1.45), colour=(120, 120, 125), owner="referee_stand"))
    out.append(dict(kind="box", centre=np.array([0.0, -(hw + 3.6), 0.4]),
                    size=(3.0, 0.6, 0.8), colour=(140, 60, 30), owner="scorers_table",
                    venue=True))
    return out


def _tennis_extras(court: Court, team_colours: list[BGR]) -> list[dict[str, Any]]:
    """The umpire's chair beyond a net post, the net's centre strap."""
    hw = court.half_width
    post_y = max((abs(p[1]) for n, p in court.keypoints.items() if "net_post" in n),
                 default=hw + 0.9)
    return [dict(kind="box", centre=np.array([0.0, -(post_y + 1.45), 0.93]),
                 size=(0.7, 0.7, 1.85), colour=(40, 80, 40), owner="umpire_chair"),
            dict(kind="strap", owner="net")]


def _badminton_extras(court: Court, team_colours: list[BGR]) -> list[dict[str, Any]]:
    """The umpire's chair beside the net."""
    return [dict(kind="box", centre=np.array([0.0, -(court.half_width + 1.6), 0.6]),
                 size=(0.7, 0.7, 1.2), colour=(60, 60, 60), owner="umpire_chair")]


#: per sport, what broadcasts show that the court model does not hold (besides goal nets)
_SPORT_EXTRAS: dict[str, Callable[[Court, list[BGR]], list[dict[str, Any]]]] = {
    "soccer": _soccer_extras,
    "basketball": _basketball_extras,
    "volleyball": _volleyball_extras,
    "tennis": _tennis_extras,
    "badminton": _badminton_extras,
}


class Renderer:
    """Renders frames of one court: builds the textures and the venue once (deterministic by
    ``seed``), then :meth:`render` draws any camera and people.

    Parameters
    ----------
    court : Court
        The court model.
    size : (2,) tuple of int
        Image (width, height) in pixels.
    seed : int
        Seed of the textures, venue, crowd, kits, noise and looks.
    surface : str, optional
        One of ``court.surfaces`` (default: the court's first).
    hard : bool
        An indoor floor's hard cases: two tones, a saturated band, a logo across the centre,
        another sport's lines (``textures._hard_floor``) and the lights mirrored in a glossy
        floor (:meth:`_reflections`).
    """

    def __init__(self, court: Court, size: tuple[int, int] = (1280, 720), seed: int = 0,
                 surface: str | None = None, hard: bool = False) -> None:
        size = check_size(size)
        if surface is not None and surface not in court.surfaces:
            raise ValueError(f"`surface` must be one of {', '.join(court.surfaces)} for "
                             f"{court.name}, got {surface!r}")
        self.court, self.size, self.seed = court, size, int(seed)
        self.surface = surface or next(iter(court.surfaces))
        self.venue = venue_for(court)
        self.sport = court.name.split("_")[0]
        rng = np.random.default_rng([self.seed, 1])
        self.team_colours = [KIT_SHIRTS[i] for i in rng.choice(len(KIT_SHIRTS), 2, False)]
        self.hard = bool(hard)
        self.ground = ground_texture(court, self.venue, self.surface, rng, self.team_colours,
                                     self.hard)
        self.quads = self._venue_quads(rng)
        self.extras = self._extras(rng)
        self.owners = {p: obj.name for obj in court.objects for p in obj.points}
        self.mesh_cache: dict[tuple[int, int, bool], Pyramid] = {}
        self.sun = self._lights(rng)
        self.floor_colour = (70, 74, 78) if self.venue.kind == "stadium" else (60, 70, 84)
        w, h = size
        self.background = self._background(rng)
        noise_rng = np.random.default_rng([self.seed, 7])
        self.noise_sigma = float(noise_rng.uniform(2.0, 3.5))
        self.noise = [np.clip(noise_rng.standard_normal((h + 32, w + 32, 3), dtype=np.float32)
                              * self.noise_sigma, -120, 120).astype(np.int16) for _ in range(2)]
        self.sharpen = float(noise_rng.uniform(0.3, 0.7))
        self.looks: dict[str, _Look] = {}
        self.overlay = _Scoreboard(self.sport, size, np.random.default_rng([self.seed, 8]))

    # -- assets ------------------------------------------------------------------------------
    def _venue_quads(self, rng: np.random.Generator) -> list[_Quad]:
        """Boards (split in <= 12 m segments), stand front walls, seating and back walls.

        Boards are two-sided (their back is plain); a stand is a shell seen from the court
        only: its front wall and back wall face the court, its seating faces up, and a camera
        on the far side of one of them (inside or behind the stand) does not see it."""
        v, court = self.venue, self.court
        hw = court.half_width
        bx, by, bh = v.boards
        quads: list[_Quad] = []
        board_texel = 0.03 if v.kind == "stadium" and self.sport == "soccer" else 0.02

        for side in v.board_sides:
            start, d, out, length = side_frame(court, side, bx, by)
            if side in ("left", "right") and self.sport == "soccer":
                start, length = start + d * (hw + by - 22.0), 44.0  # boards behind the goal
            strip = board_texture(length, bh, board_texel, rng)
            nseg = max(1, math.ceil(length / 12.0))
            edges = np.linspace(0, strip.shape[1], nseg + 1).round().astype(int)
            for a, b in zip(edges[:-1], edges[1:]):
                s0, s1 = a * length / strip.shape[1], b * length / strip.shape[1]
                p0, p1 = start + d * s0, start + d * s1
                c = np.array([[*p0, 0.0], [*p1, 0.0], [*p1, bh], [*p0, bh]])
                tex = np.ascontiguousarray(strip[:, a:b])
                quads.append(_Quad(c, np.append(out, 0.0), 2, Pyramid.build(
                    tex, np.eye(3), 2), name=f"{side}_boards"))
        _, _, wall, depth, rise = v.stands
        seat = tuple(int(c) for c in np.array(self.team_colours[0]) * 0.55 + 25)
        roof_colour = (52, 54, 58) if v.kind == "stadium" else (40, 38, 36)
        wall_colour = (70, 72, 76) if v.kind == "stadium" else (48, 50, 58)
        for side in STAND_SIDES:
            start, d, out, length = stand_frame(court, v, side)
            slope = depth * math.hypot(1.0, rise)
            tex = crowd_texture(length, slope, v.crowd_texel_m, rng, seat, self.team_colours)
            o3 = np.append(out, 0.0)
            p0, p1 = np.append(start, 0.0), np.append(start + d * length, 0.0)
            up = np.array([0, 0, 1.0])
            top = wall + rise * depth
            seats_up = up - rise * o3  # the seating's normal: up, and towards the court
            seats_up /= np.linalg.norm(seats_up)
            quads.append(_Quad(np.array([p0, p1, p1 + wall * up, p0 + wall * up]), o3, 1,
                               colour=wall_colour, name=f"{side}_stand", front=-o3))
            back = o3 * depth
            quads.append(_Quad(np.array([p0 + wall * up, p1 + wall * up, p1 + back + top * up,
                                         p0 + back + top * up]), o3, 0,
                               Pyramid.build(tex, np.eye(3), 2), name=f"{side}_stand",
                               front=seats_up))
            quads.append(_Quad(np.array([p0 + back + top * up, p1 + back + top * up,
                                         p1 + back + (top + v.roof) * up,
                                         p0 + back + (top + v.roof) * up]), o3, 0,
                               colour=roof_colour, name=f"{side}_stand", front=-o3))
        return quads

    def _extras(self, rng: np.random.Generator) -> list[dict[str, Any]]:
        """Things the court model does not hold but broadcasts show: goal nets, corner flags,
        basketball stanchions, umpire chairs, referee stands, scorer's tables, pads."""
        out: list[dict[str, Any]] = []
        for obj in self.court.objects:
            if obj.kind == "goal" and obj.cylinders:
                out += _goal_nets(obj, rng)
        sport_extras = _SPORT_EXTRAS.get(self.sport)
        if sport_extras is not None:
            out += sport_extras(self.court, self.team_colours)
        return out

    def _lights(self, rng: np.random.Generator) -> list[tuple[np.ndarray, float, float]]:
        """Light directions (travel direction, z < 0), shadow strength and blur (px)."""
        if self.venue.kind == "stadium":
            az, el = rng.uniform(0, 2 * math.pi), math.radians(rng.uniform(30, 60))
            d = np.array([math.cos(az) * math.cos(el), math.sin(az) * math.cos(el), -math.sin(el)])
            return [(d, float(rng.uniform(0.35, 0.55)), 0.8)]
        out = []
        for k in range(3):
            az, el = 2 * math.pi * k / 3 + rng.uniform(-0.4, 0.4), math.radians(rng.uniform(55, 72))
            d = np.array([math.cos(az) * math.cos(el), math.sin(az) * math.cos(el), -math.sin(el)])
            out.append((d, float(rng.uniform(0.12, 0.2)), 2.0))
        return out

    def _background(self, rng: np.random.Generator) -> np.ndarray:
        """What shows above the stands: sky for stadiums, a dark roof for arenas (a vertical
        gradient in screen space)."""
        w, h = self.size
        t = np.linspace(0, 1, h, dtype=np.float32)[:, None]
        if self.venue.kind == "stadium":
            top, bottom = np.array([200, 150, 90], np.float32), np.array([235, 215, 190],
                                                                          np.float32)
        else:
            top, bottom = np.array([30, 26, 24], np.float32), np.array([60, 56, 52], np.float32)
        col = top + (bottom - top) * t
        return np.ascontiguousarray(np.broadcast_to(col[:, None, :], (h, w, 3)).astype(np.uint8))

    def look(self, key: str) -> _Look:
        """The image character of a camera (by rig name): vignetting, a brightness gradient and
        a white balance, fixed per camera and clip."""
        if key not in self.looks:
            rng = np.random.default_rng([self.seed, 11, *key.encode()])
            w, h = self.size
            yy, xx = np.mgrid[0:h:8, 0:w:8].astype(np.float32)
            r2 = ((xx - w / 2) ** 2 + (yy - h / 2) ** 2) / ((w / 2) ** 2 + (h / 2) ** 2)
            vig = 1.0 - rng.uniform(0.12, 0.28) * r2 ** 1.3
            ang = rng.uniform(0, 2 * math.pi)
            grad = 1.0 - rng.uniform(0.0, 0.1) * (0.5 + 0.5 * (
                math.cos(ang) * (xx / w - 0.5) * 2 + math.sin(ang) * (yy / h - 0.5) * 2) / 1.5)
            g = cv2.resize((vig * grad).astype(np.float32), (w, h), interpolation=cv2.INTER_LINEAR)
            wb = rng.uniform(0.93, 1.0, 3)
            gain = np.clip(g[..., None] * wb * 255.0, 0, 255).astype(np.uint8)
            self.looks[key] = _Look(gain)
        return self.looks[key]

    def _mesh(self, cells_u: int, cells_v: int, diamond: bool) -> Pyramid:
        key = (cells_u, cells_v, diamond)
        if key not in self.mesh_cache:
            cu, cv_ = min(cells_u, 600), min(cells_v, 200)
            self.mesh_cache[key] = Pyramid.build(mesh_texture(cu, cv_, 6, 1, diamond), np.eye(3), 2)
        return self.mesh_cache[key]

    # -- one frame ---------------------------------------------------------------------------
    def render(self, camera: Camera, people: People | None = None, time_s: float = 0.0,
               blur_px: tuple[float, float] = (0.0, 0.0), frame_index: int = 0,
               look: str = "main", effects: bool = True, overlay: bool = True
               ) -> tuple[np.ndarray, FrameTruth]:
        """Draw one frame; returns the BGR uint8 image and its :class:`FrameTruth`.

        ``people`` None draws nobody; ``blur_px`` is the image motion (px) during the exposure
        (motion blur); ``look`` names the camera's image character; ``effects`` False skips
        blur, lighting, noise and sharpening (a clean render); ``overlay`` False skips the
        scoreboard and the channel logo.
        """
        w, h = self.size
        if camera.k1 < 0 or camera.k2 < 0:
            raise ValueError("the renderer draws pincushion lenses only (k1, k2 >= 0): a "
                             "barrel lens would see past the pinhole frame it warps")
        cam = camera.with_lens(0.0, 0.0)  # the scene is drawn by the pinhole, then bent
        frame = self.background.copy()
        self._draw_ground(frame, cam)
        if self.hard:
            self._reflections(frame, cam)
        people = people if people is not None else People.none()
        self._draw_shadows(frame, cam, people)
        prims = self._venue_prims(cam) + self._object_prims(cam) + self._people_prims(cam, people)
        prims.sort(key=lambda p: (p.layer, -p.depth))
        for p in prims:
            p.draw(frame)
        if not camera.is_pinhole:
            frame = through_lens(frame, camera)
        if effects:
            frame = self._effects(frame, blur_px, frame_index, look)
        shown = self.overlay.draw(frame, time_s) if overlay else []
        truth = _visibility(self.court, cam, self.size, prims + shown if camera.is_pinhole
                            else prims, self.owners)  # the scene's occluders: the pinhole's
        if not camera.is_pinhole:  # the points where the lens puts them; the graphics on top
            truth = _through_lens_truth(truth, camera, _visibility(
                self.court, camera, self.size, shown, self.owners))
        return frame, truth

    def _draw_ground(self, frame: np.ndarray, cam: Camera) -> None:
        """Warp the ground texture in bands of rows, each at the mip level of its footprint."""
        w, h = self.size
        Hinv = np.linalg.inv(cam.homography)  # pixels -> court (w > 0 on visible ground)
        pyr = self.ground.pyramid
        to_tex = np.linalg.inv(pyr.T0)
        band = 48
        us = np.array([0.1, 0.5, 0.9]) * (w - 1)
        any_sky = False
        for r0 in range(0, h, band):
            r1 = min(h, r0 + band)
            corners = np.array([[0, r0], [w - 1, r0], [0, r1 - 1], [w - 1, r1 - 1]], float)
            wv = np.column_stack([corners, np.ones(4)]) @ Hinv[2]
            if (wv <= 0).all():
                any_sky = True
                continue
            any_sky |= bool((wv <= 0).any())
            vm = (r0 + r1 - 1) / 2
            fp = texel_footprint(to_tex @ Hinv, np.column_stack([us, np.full(3, vm)]))
            fin = fp[np.isfinite(fp)]
            if len(fin) == 0:
                fp_b = texel_footprint(to_tex @ Hinv, np.column_stack([us, np.full(3, r1 - 1.0)]))
                fin = fp_b[np.isfinite(fp_b)]
            level = pyr.level_for(float(np.median(fin))) if len(fin) else len(pyr.levels) - 1
            M = np.linalg.inv(pyr.T(level)) @ Hinv @ np.array([[1, 0, 0], [0, 1, r0], [0, 0, 1.0]])
            cv2.warpPerspective(pyr.levels[level], M, (w, r1 - r0), dst=frame[r0:r1],
                                flags=cv2.INTER_LINEAR | cv2.WARP_INVERSE_MAP,
                                borderMode=cv2.BORDER_CONSTANT, borderValue=self.floor_colour)
        if any_sky:  # above the horizon the inverse map folds over: restore the background
            rect = np.array([[0, 0], [w - 1, 0], [w - 1, h - 1], [0, h - 1]], float)
            a = Hinv[2]
            sky = clip_halfplane(rect, -a[:2], -a[2] + 1e-9)
            if len(sky) >= 3:
                mask = np.zeros((h, w), np.uint8)
                fill_polygon(mask, clip_box(sky, w, h, 2), 255, aa=False)
                cv2.copyTo(self.background, mask, frame)

    def _reflections(self, frame: np.ndarray, cam: Camera) -> None:
        """A glossy floor mirrors the hall's lights: soft bright streaks running down the image
        below each light's mirror point (the court's far side, up the frame), on the ground."""
        w, h = self.size
        rng = np.random.default_rng([self.seed, 11])
        far = cam.project(np.array([[x, self.court.half_width + 1.0, 0.0]
                                    for x in np.linspace(-0.4, 0.4, 5) * self.court.length]))
        ys, xs = np.mgrid[0:h, 0:w].astype(np.float32)
        glow = np.zeros((h, w), np.float32)
        for (u, v), strength in zip(far, rng.uniform(25, 45, len(far))):
            if not (np.isfinite(u) and np.isfinite(v) and -0.2 * w < u < 1.2 * w and v < h):
                continue
            spread = float(rng.uniform(0.02, 0.04)) * w
            down = np.clip((ys - v) / (0.5 * h), 0.0, None)
            glow += strength * np.exp(-0.5 * ((xs - u) / spread) ** 2) * np.exp(-down) * (ys > v)
        Hinv = np.linalg.inv(cam.homography)
        on_ground = (np.stack([xs, ys, np.ones_like(xs)], -1) @ Hinv[2]) > 0
        glow *= on_ground
        frame[:] = np.clip(frame.astype(np.float32) + glow[..., None], 0, 255).astype(np.uint8)

    def _draw_shadows(self, frame: np.ndarray, cam: Camera, people: People) -> None:
        """Darken the ground under the people's and posts' shadows (their capsules projected
        along each light onto Z = 0), softened, within the shadows' bounding box."""
        w, h = self.size
        c0, c1, rad = [], [], []
        if len(people):
            fig = figures(people, cam)
            c0 += [fig.cap0.reshape(-1, 3), fig.torso[:, :2].mean(1), fig.waist[:, :2].mean(1)]
            c1 += [fig.cap1.reshape(-1, 3), fig.torso[:, 2:4].mean(1), fig.waist[:, 2:].mean(1)]
            rad += [fig.radius.reshape(-1),
                    0.5 * np.linalg.norm(fig.torso[:, 1] - fig.torso[:, 0], axis=1),
                    0.5 * np.linalg.norm(fig.waist[:, 1] - fig.waist[:, 0], axis=1)]
        cyls = [(b, t, r) for obj in self.court.objects for b, t, r in obj.cylinders]
        cyls += [(e["base"], e["top"], e["radius"]) for e in self.extras
                 if e["kind"] == "cylinder"]
        if cyls:
            c0.append(np.array([np.asarray(b, float) for b, _, _ in cyls]))
            c1.append(np.array([np.asarray(t, float) for _, t, _ in cyls]))
            rad.append(np.array([float(r) for _, _, r in cyls]))
        if not c0:
            return
        P0, P1, R_ = np.concatenate(c0), np.concatenate(c1), np.concatenate(rad)
        layers = []
        for d, strength, blur in self.sun:
            g0 = P0 - (P0[:, 2:3] / d[2]) * d[None]
            g1 = P1 - (P1[:, 2:3] / d[2]) * d[None]
            z0, z1 = cam.to_camera(g0)[:, 2], cam.to_camera(g1)[:, 2]
            ok = (z0 > NEAR_M) & (z1 > NEAR_M)
            if not ok.any():
                continue
            uv0, uv1 = cam.project(g0[ok]), cam.project(g1[ok])
            polys = stadiums(uv0, uv1, R_[ok] * cam.focal_px / z0[ok],
                              R_[ok] * cam.focal_px / z1[ok], 3)
            lo, hi = polys.min(1), polys.max(1)
            keep = (hi[:, 0] > 0) & (hi[:, 1] > 0) & (lo[:, 0] < w) & (lo[:, 1] < h)
            if keep.any():
                layers.append((polys[keep], int(255 * strength), blur))
        if not layers:
            return
        allp = np.concatenate([p for p, _, _ in layers])
        pad = 8
        x0, y0 = np.maximum(np.floor(allp.reshape(-1, 2).min(0)).astype(int) - pad, 0)
        x1, y1 = np.minimum(np.ceil(allp.reshape(-1, 2).max(0)).astype(int) + pad, [w, h])
        if x1 <= x0 or y1 <= y0:
            return
        total = np.zeros((y1 - y0, x1 - x0), np.uint8)
        for polys, val, blur in layers:
            mask = np.zeros_like(total)
            for poly in fixed_point(polys - [x0, y0]):
                cv2.fillPoly(mask, [poly], val, cv2.LINE_8, 4)
            if blur > 0:
                mask = cv2.GaussianBlur(mask, (0, 0), blur)
            cv2.add(total, mask, dst=total)
        roi = frame[y0:y1, x0:x1]
        cv2.multiply(roi, cv2.merge([255 - total] * 3), dst=roi, scale=1 / 255.0)

    # -- primitives ---------------------------------------------------------------------------
    def _warp_quad(self, cam: Camera, q: _Quad) -> _Prim | None:
        """A venue quad as a primitive: textured (warped into its bounding box) or flat."""
        w, h = self.size
        if q.front is not None and float(q.front @ (cam.centre - q.corners[0])) <= 0:
            return None  # seen from behind: the camera is inside or behind this stand
        Xc = cam.to_camera(q.corners)
        if (Xc[:, 2] <= NEAR_M).all():
            return None
        clipped = (Xc[:, 2] <= NEAR_M).any()
        poly3 = clip_near(Xc) if clipped else Xc
        uv = cam.focal_px * poly3[:, :2] / poly3[:, 2:3] + cam.principal_point
        uv = clip_box(uv, w, h, 2.0)
        if len(uv) < 3:
            return None
        x0, y0 = np.floor(uv.min(0)).astype(int)
        x1, y1 = np.ceil(uv.max(0)).astype(int) + 1
        x0, y0, x1, y1 = max(x0, 0), max(y0, 0), min(x1, w), min(y1, h)
        if x1 <= x0 or y1 <= y0:
            return None
        plane = plane_through(q.corners)
        depth = float(cam.to_camera(q.corners.mean(0)[None])[0, 2])
        near = float(np.dot(q.outward, cam.centre - q.corners[0])) > 0
        layer = (3.0 if near else 1.0) + 0.1 * (q.order if not near else 2 - q.order)

        if q.texture is None or (near and q.order == 2):  # a board's back is plain
            colour = q.colour if q.texture is None else (46, 46, 50)

            def draw(frame: np.ndarray, uv: np.ndarray = uv, colour: BGR = colour) -> None:
                fill_polygon(frame, uv, colour)
            return _Prim(layer, depth, q.name, draw, [uv], plane)

        pyr = q.texture
        th, tw = pyr.levels[0].shape[:2]
        e1, e2 = q.corners[1] - q.corners[0], q.corners[3] - q.corners[0]
        P = cam.P
        # texel (i, j) -> quad (a, b) = ((i + 0.5) / tw, 1 - (j + 0.5) / th) -> pixels
        A = np.array([[1 / tw, 0, 0.5 / tw], [0, -1 / th, 1 - 0.5 / th], [0, 0, 1.0]])
        B = np.column_stack([P[:, :3] @ e1, P[:, :3] @ e2, P[:, :3] @ q.corners[0] + P[:, 3]])
        H0 = B @ A  # level-0 texels -> pixels
        centre = uv.mean(0)
        fp = texel_footprint(np.linalg.inv(H0), centre[None])[0]
        level = pyr.level_for(fp)
        Hl = H0 @ np.diag([2.0**level, 2.0**level, 1.0])
        M = np.linalg.inv(Hl) @ np.array([[1, 0, x0], [0, 1, y0], [0, 0, 1.0]])
        bw, bh = x1 - x0, y1 - y0
        src = pyr.levels[level]
        mean_col = pyr.mean_colour

        def draw_tex(frame: np.ndarray) -> None:
            roi = frame[y0:y1, x0:x1]
            if clipped:
                tmp = cv2.warpPerspective(src, M, (bw, bh), flags=cv2.INTER_LINEAR
                                          | cv2.WARP_INVERSE_MAP, borderMode=cv2.BORDER_REPLICATE)
                mask = np.zeros((bh, bw), np.uint8)
                fill_polygon(mask, uv - [x0, y0], 255, aa=False)
                cv2.copyTo(tmp, mask, roi)
            else:
                cv2.warpPerspective(src, M, (bw, bh), dst=roi, flags=cv2.INTER_LINEAR
                                    | cv2.WARP_INVERSE_MAP, borderMode=cv2.BORDER_TRANSPARENT)
                cv2.polylines(frame, [fixed_point(uv)], True, mean_col, 1, cv2.LINE_AA, 4)
        return _Prim(layer, depth, q.name, draw_tex, [uv], plane)

    def _venue_prims(self, cam: Camera) -> list[_Prim]:
        out = []
        for q in self.quads:
            p = self._warp_quad(cam, q)
            if p is not None:
                out.append(p)
        return out

    def _layer_for(self, cam: Camera, X: np.ndarray) -> float:
        """Drawing layer of court content at X (3,): where a net splits the court, the half away
        from the camera (2.0), the net's plane (2.1), the camera's half (2.2)."""
        if not self.venue.net_plane:
            return 2.0
        if abs(X[0]) < 0.35:
            return 2.1
        return 2.2 if X[0] * cam.centre[0] > 0 else 2.0

    def _poly_prim(self, cam: Camera, X: np.ndarray, colour: BGR, owner: str,
                   alpha: float = 1.0, layer: float | None = None, occludes: bool = True
                   ) -> _Prim | None:
        """A flat-coloured planar 3-D polygon (M, 3)."""
        w, h = self.size
        Xc = cam.to_camera(X)
        if (Xc[:, 2] <= NEAR_M).all():
            return None
        if (Xc[:, 2] <= NEAR_M).any():
            Xc = clip_near(Xc)
        uv = cam.focal_px * Xc[:, :2] / Xc[:, 2:3] + cam.principal_point
        lo, hi = uv.min(0), uv.max(0)
        if (hi < -2).any() or lo[0] > w + 1 or lo[1] > h + 1:
            return None
        if np.abs(uv).max() > 4 * (w + h):
            uv = clip_box(uv, w, h, 2.0)
            if len(uv) < 3:
                return None
        depth = float(Xc[:, 2].mean())
        lay = self._layer_for(cam, X.mean(0)) if layer is None else layer
        if alpha >= 1.0:
            def draw(frame: np.ndarray) -> None:
                fill_polygon(frame, uv, colour)
        else:
            def draw(frame: np.ndarray) -> None:
                x0, y0 = np.maximum(np.floor(uv.min(0)).astype(int), 0)
                x1, y1 = np.minimum(np.ceil(uv.max(0)).astype(int) + 1, [w, h])
                if x1 <= x0 or y1 <= y0:
                    return
                roi = frame[y0:y1, x0:x1]
                layer_img = roi.copy()
                fill_polygon(layer_img, uv - [x0, y0], colour)
                cv2.addWeighted(layer_img, alpha, roi, 1 - alpha, 0, dst=roi)
        return _Prim(lay, depth, owner, draw, [uv] if occludes else [], plane_through(X))

    def _cylinder_prims(self, cam: Camera, base: np.ndarray, top: np.ndarray, radius: float,
                        colour: BGR, owner: str, stripes: tuple[BGR, float] | None = None,
                        layer: float | None = None) -> list[_Prim]:
        """A cylinder as its silhouette quad (axis +- radius across the view), shaded; striped
        in bands of (colour, length) when ``stripes`` is given."""
        base, top = np.asarray(base, float), np.asarray(top, float)
        mid = (base + top) / 2
        axis = top - base
        view = mid - cam.centre
        side = np.cross(axis, view)
        if np.linalg.norm(side) < 1e-9:
            return []
        side = side / np.linalg.norm(side) * radius
        segments = [(base, top, colour)]
        if stripes is not None:
            other, length = stripes
            n = max(1, round(float(np.linalg.norm(axis)) / length))
            ts = np.linspace(0, 1, n + 1)
            segments = [(base + axis * a, base + axis * b, colour if k % 2 else other)
                        for k, (a, b) in enumerate(zip(ts[:-1], ts[1:]))]
        out = []
        for a, b, col in segments:
            quad = np.array([a - side, a + side, b + side, b - side])
            p = self._poly_prim(cam, quad, col, owner, layer=layer)
            if p is None:
                continue
            uv = p.polys[0]
            width = float(np.linalg.norm(uv[1] - uv[0]))
            if width < 1.5:  # thinner than the fill's reach: an anti-aliased line instead
                ends = cam.project(np.array([a, b]))
                if not np.isfinite(ends).all():
                    continue
                strength = max(0.35, width / 1.5)

                def draw(frame: np.ndarray, ends: np.ndarray = ends, col: BGR = col,
                         s: float = strength) -> None:
                    x0, y0 = np.maximum(np.floor(ends.min(0)).astype(int) - 2, 0)
                    x1, y1 = np.minimum(np.ceil(ends.max(0)).astype(int) + 3, [self.size[0],
                                                                              self.size[1]])
                    if x1 <= x0 or y1 <= y0:
                        return
                    roi = frame[y0:y1, x0:x1]
                    over = roi.copy()
                    e = fixed_point(ends - [x0, y0])
                    cv2.line(over, tuple(int(v) for v in e[0]), tuple(int(v) for v in e[1]), col,
                             1, cv2.LINE_AA, 4)
                    cv2.addWeighted(over, s, roi, 1 - s, 0, dst=roi)
                p.draw = draw
            elif width > 5:
                shade = tuple(int(c * 0.7) for c in col)
                light = tuple(int(min(255, c * 1.15 + 20)) for c in col)
                inner = np.array([a - 0.15 * side, a + 0.45 * side, b + 0.45 * side,
                                  b - 0.15 * side])
                edge = np.array([a + 0.6 * side, a + side, b + side, b + 0.6 * side])
                uv_in = cam.project(inner)
                uv_ed = cam.project(edge)
                base_draw = p.draw

                def draw(frame: np.ndarray, base_draw: Callable[[np.ndarray], None] = base_draw,
                         uv_in: np.ndarray = uv_in, uv_ed: np.ndarray = uv_ed,
                         shade: BGR = shade, light: BGR = light) -> None:
                    base_draw(frame)
                    if np.isfinite(uv_in).all() and np.isfinite(uv_ed).all():
                        fill_polygon(frame, uv_ed, shade)
                        fill_polygon(frame, uv_in, light)
                p.draw = draw
            out.append(p)
        return out

    def _mesh_prim(self, cam: Camera, quad: np.ndarray, colour: BGR, owner: str, cell: float,
                   alpha: float, diamond: bool = False) -> _Prim | None:
        """A net's mesh: a translucent alpha texture warped onto the quad (c0 c1 bottom, c2 c3
        top), perspective-mapped."""
        w, h = self.size
        Xc = cam.to_camera(quad)
        if (Xc[:, 2] <= NEAR_M).any():
            return self._poly_prim(cam, quad, colour, owner, alpha=0.3 * alpha)
        uv = cam.project(quad)
        x0, y0 = np.maximum(np.floor(uv.min(0)).astype(int), 0)
        x1, y1 = np.minimum(np.ceil(uv.max(0)).astype(int) + 1, [w, h])
        if x1 <= x0 or y1 <= y0:
            return None
        cu = max(2, round(float(np.linalg.norm(quad[1] - quad[0])) / cell))
        cv_ = max(2, round(float(np.linalg.norm(quad[3] - quad[0])) / cell))
        pyr = self._mesh(cu, cv_, diamond)
        th, tw = pyr.levels[0].shape
        src0 = np.float32([[0, th - 1], [tw - 1, th - 1], [tw - 1, 0], [0, 0]])
        H0 = cv2.getPerspectiveTransform(src0, np.float32(uv))
        fp = texel_footprint(np.linalg.inv(H0), uv.mean(0)[None])[0]
        level = pyr.level_for(fp)
        Hl = H0 @ np.diag([2.0**level, 2.0**level, 1.0])
        M = np.linalg.inv(Hl) @ np.array([[1, 0, x0], [0, 1, y0], [0, 0, 1.0]])
        src = pyr.levels[level]
        bw, bh = int(x1 - x0), int(y1 - y0)
        col = np.array(colour, np.float32)
        # ``alpha`` is the mesh's mean opacity: close up the cords are opaque and the holes
        # clear; far away (coarse levels average the texture) it reads as a veil of ``alpha``
        gain = alpha / max(float(pyr.levels[0].mean()), 1e-3)

        def draw(frame: np.ndarray) -> None:
            a = cv2.warpPerspective(src, M, (bw, bh), flags=cv2.INTER_LINEAR
                                    | cv2.WARP_INVERSE_MAP, borderMode=cv2.BORDER_CONSTANT,
                                    borderValue=0)
            a = np.minimum(a * gain, 1.0)[..., None]
            roi = frame[y0:y1, x0:x1]
            roi[:] = (roi + (col - roi) * a).astype(np.uint8)
        depth = float(Xc[:, 2].mean())
        return _Prim(self._layer_for(cam, quad.mean(0)), depth, owner, draw, [uv],
                     plane_through(quad))

    def _object_prims(self, cam: Camera) -> list[_Prim]:
        """The court model's objects (and the extras) as primitives."""
        out: list[_Prim] = []
        for obj in self.court.objects:
            out.extend(self._one_object(cam, obj))
        for e in self.extras:
            k = e["kind"]
            layer = 3.3 if e.get("venue") else None
            if k == "mesh":
                p = self._mesh_prim(cam, e["quad"], e["colour"], e["owner"], e["cell"],
                                    e["alpha"], e["diamond"])
                out += [p] if p else []
            elif k == "cylinder":
                out += self._cylinder_prims(cam, e["base"], e["top"], e["radius"], e["colour"],
                                            e["owner"], e["stripes"], layer)
            elif k == "box":
                out += self._box_prims(cam, e["centre"], e["size"], e["colour"], e["owner"],
                                       layer)
            elif k == "flag":
                at = e["at"]
                q = np.array([at - [0, 0, 0.35], at - [0, 0, 0.35] + [0.0, 0.4, 0.05],
                              at + [0.0, 0.4, 0.05], at])
                p = self._poly_prim(cam, q, e["colour"], e["owner"])
                out += [p] if p else []
            elif k == "strap":
                net_top = [p for n, p in self.court.keypoints.items() if n == "net_centre_top"]
                if net_top:
                    z = net_top[0][2]
                    q = np.array([[0, -0.025, 0], [0, 0.025, 0], [0, 0.025, z], [0, -0.025, z]])
                    p = self._poly_prim(cam, q, (245, 245, 245), "net")
                    if p:
                        p.depth -= 0.01
                        out.append(p)
        return out

    def _box_prims(self, cam: Camera, centre: np.ndarray, size: tuple[float, float, float],
                   colour: BGR, owner: str, layer: float | None) -> list[_Prim]:
        """The faces of an axis-aligned box that face the camera, shaded by their normal."""
        c = np.asarray(centre, float)
        hx, hy, hz = (s / 2 for s in size)
        out = []
        for axis, sgn in ((0, 1), (0, -1), (1, 1), (1, -1), (2, 1)):
            n = np.zeros(3)
            n[axis] = sgn
            fc = c + n * np.array([hx, hy, hz])
            if np.dot(n, cam.centre - fc) <= 0:
                continue
            u_ax, v_ax = [a for a in range(3) if a != axis]
            du, dv = np.zeros(3), np.zeros(3)
            du[u_ax], dv[v_ax] = (hx, hy, hz)[u_ax], (hx, hy, hz)[v_ax]
            quad = np.array([fc - du - dv, fc + du - dv, fc + du + dv, fc - du + dv])
            shade = 1.0 if axis == 2 else (0.8 if axis == 0 else 0.65)
            col = tuple(int(v * shade) for v in colour)
            p = self._poly_prim(cam, quad, col, owner, layer=layer)
            if p is not None:
                p.depth = float(cam.to_camera(c[None])[0, 2])
                out.append(p)
        return out

    def _one_object(self, cam: Camera, obj: ReferenceObject) -> list[_Prim]:
        out: list[_Prim] = []
        colour = bgr(obj.colour)
        sport = self.sport
        for base, top, radius in obj.cylinders:
            stripes = ((245, 245, 245), 0.10) if obj.kind == "antenna" else None
            out += self._cylinder_prims(cam, base, top, radius, colour, obj.name, stripes)
        for quad in obj.quads:
            dims = (np.linalg.norm(quad[1] - quad[0]), np.linalg.norm(quad[3] - quad[0]))
            if obj.kind == "backboard":
                out += self._backboard(cam, quad, colour, obj.name)
            elif obj.kind == "net" and min(dims) > 0.2:
                lum = 0.3 * obj.colour[0] + 0.6 * obj.colour[1] + 0.1 * obj.colour[2]
                mesh_col = colour if lum < 128 else (30, 32, 30)
                cell, alpha, band = {"tennis": (0.045, 0.55, 0.06),
                                     "volleyball": (0.10, 0.35, 0.07),
                                     "badminton": (0.02, 0.45, 0.038)}.get(sport,
                                                                          (0.05, 0.45, 0.05))
                p = self._mesh_prim(cam, quad, mesh_col, obj.name, cell, alpha)
                out += [p] if p else []
                top = quad[[3, 2]]
                drop = np.array([0, 0, band])
                bq = np.array([top[0] - drop, top[1] - drop, top[1], top[0]])
                p = self._poly_prim(cam, bq, (245, 245, 245), obj.name)
                if p:
                    p.depth -= 0.01
                    out.append(p)
                if sport == "volleyball":
                    bot = quad[[0, 1]]
                    lift = np.array([0, 0, 0.05])
                    p = self._poly_prim(cam, np.array([bot[0], bot[1], bot[1] + lift,
                                                       bot[0] + lift]), (245, 245, 245), obj.name)
                    if p:
                        p.depth -= 0.01
                        out.append(p)
            else:
                p = self._poly_prim(cam, quad, colour, obj.name)
                out += [p] if p else []
        for centre, radius in obj.rings:
            out += self._rim(cam, np.asarray(centre, float), radius, colour, obj.name)
        return out

    def _backboard(self, cam: Camera, quad: np.ndarray, colour: BGR, owner: str) -> list[_Prim]:
        """Glass backboard: translucent pane, white border and shooter's square."""
        out = []
        p = self._poly_prim(cam, quad, colour, owner, alpha=0.45)
        if p is None:
            return out
        out.append(p)
        x = float(quad[:, 0].mean())
        rim = [v for n, v in self.court.keypoints.items() if n.endswith("rim_centre")
               and math.copysign(1, v[0]) == math.copysign(1, x)]
        rim_z = rim[0][2] if rim else float(quad[:, 2].min()) + 0.15
        sq = np.array([[x, -0.295, rim_z], [x, 0.295, rim_z], [x, 0.295, rim_z + 0.45],
                       [x, -0.295, rim_z + 0.45]])
        dist = float(np.linalg.norm(quad.mean(0) - cam.centre))
        thick = max(1, round(0.05 * cam.focal_px / dist))
        ends = [cam.project(quad), cam.project(sq)]

        def draw(frame: np.ndarray) -> None:
            for e in ends:
                if np.isfinite(e).all():
                    cv2.polylines(frame, [fixed_point(e)], True, (245, 245, 245), thick,
                                  cv2.LINE_AA, 4)
        out.append(_Prim(p.layer, p.depth - 0.01, owner, draw, [], None))
        return out

    def _rim(self, cam: Camera, centre: np.ndarray, radius: float, colour: BGR,
             owner: str) -> list[_Prim]:
        """A basketball ring (orange tube) and its net (white cords hanging 0.4 m)."""
        a = np.linspace(0, 2 * math.pi, 25)
        ring = centre + radius * np.stack([np.cos(a), np.sin(a), np.zeros_like(a)], 1)
        low = centre + [0, 0, -0.42] + 0.6 * radius * np.stack([np.cos(a), np.sin(a),
                                                                 np.zeros_like(a)], 1)
        uv_r, uv_l = cam.project(ring), cam.project(low)
        if not (np.isfinite(uv_r).all() and np.isfinite(uv_l).all()):
            return []
        dist = float(np.linalg.norm(centre - cam.centre))
        thick = max(1, round(0.02 * cam.focal_px / dist))
        depth = float(cam.to_camera(centre[None])[0, 2])

        def draw(frame: np.ndarray) -> None:
            for k in range(0, 24, 2):
                cv2.line(frame, tuple(int(v) for v in fixed_point(uv_r[k:k + 1])[0]),
                         tuple(int(v) for v in fixed_point(uv_l[k + 1:k + 2])[0]),
                         (235, 235, 235), 1, cv2.LINE_AA, 4)
            cv2.polylines(frame, [fixed_point(uv_l)], False, (235, 235, 235), 1, cv2.LINE_AA, 4)
            cv2.polylines(frame, [fixed_point(uv_r)], False, colour, thick, cv2.LINE_AA, 4)
        return [_Prim(self._layer_for(cam, centre), depth, owner, draw, [], None)]

    def _people_prims(self, cam: Camera, people: People) -> list[_Prim]:
        """Each person as one primitive: anti-aliased body parts, drawn back to front."""
        P = len(people)
        if P == 0:
            return []
        w, h = self.size
        fig = figures(people, cam)
        f = cam.focal_px
        nc = fig.cap0.shape[1]
        pts = np.concatenate([fig.cap0, fig.cap1, fig.waist, fig.torso], axis=1)  # (P, K, 3)
        Xc = cam.to_camera(pts.reshape(-1, 3)).reshape(P, -1, 3)
        ok = (Xc[..., 2] > 0.3).all(axis=1)
        with np.errstate(divide="ignore", invalid="ignore"):
            uv = f * Xc[..., :2] / Xc[..., 2:3] + cam.principal_point
            r_px = fig.radius * f / Xc[:, :nc, 2], fig.radius * f / Xc[:, nc:2 * nc, 2]
        lo, hi = np.nanmin(uv, axis=1), np.nanmax(uv, axis=1)
        ok &= (hi[:, 0] > -5) & (hi[:, 1] > -5) & (lo[:, 0] < w + 5) & (lo[:, 1] < h + 5)
        idx = np.flatnonzero(ok)
        if len(idx) == 0:
            return []
        caps = stadiums(uv[idx, :nc].reshape(-1, 2), uv[idx, nc:2 * nc].reshape(-1, 2),
                         r_px[0][idx].reshape(-1), r_px[1][idx].reshape(-1), 5)
        caps = caps.reshape(len(idx), nc, -1, 2)
        waist, torso = uv[idx, 2 * nc:2 * nc + 4], uv[idx, 2 * nc + 4:]
        out = []
        for j, i in enumerate(idx):
            kit = people.kits[int(people.kit[i])]
            skin = tuple(int(c) for c in people.skin[i])
            slot = {"shirt": kit.shirt, "shorts": kit.shorts,
                    "socks": kit.socks if self.sport == "soccer" else skin,
                    "shoes": kit.shoes, "skin": skin,
                    "hair": (25, 30, 40) if i % 3 else (40, 70, 110)}
            polys: list[tuple[np.ndarray, BGR]] = []
            for kind, k in fig.draw_order(i):
                if kind == "cap":
                    polys.append((caps[j, k], slot[CAP_SLOTS[k]]))
                else:
                    polys.append(((waist, torso)[k][j], slot[POLY_SLOTS[k]]))
            view = people.xy[i] - cam.centre[:2]
            view = view / max(float(np.linalg.norm(view)), 1e-9)
            n3 = np.array([view[0], view[1], 0.0])
            front = np.array([*people.xy[i], people.base_z[i]]) - BODY_HALF_DEPTH_M * n3
            plane = np.append(n3, n3 @ front)

            def draw(frame: np.ndarray, polys: list[tuple[np.ndarray, BGR]] = polys) -> None:
                for poly, col in polys:
                    fill_polygon(frame, poly, col)
            base = np.array([*people.xy[i], people.base_z[i]])
            out.append(_Prim(self._layer_for(cam, base), float(Xc[i, 0, 2]), people.names[i],
                             draw, [p for p, _ in polys], plane))
        return out

    # -- camera effects -----------------------------------------------------------------------
    def _effects(self, frame: np.ndarray, blur_px: tuple[float, float], frame_index: int,
                 look: str) -> np.ndarray:
        """Motion blur, vignetting and lighting gain, sensor noise, edge enhancement."""
        w, h = self.size
        bx, by = abs(blur_px[0]), abs(blur_px[1])
        if bx > 1.5:
            k = 2 * round(bx / 2) + 1
            frame = cv2.blur(frame, (k, 1))
        if by > 1.5:
            k = 2 * round(by / 2) + 1
            frame = cv2.blur(frame, (1, k))
        cv2.multiply(frame, self.look(look).gain, dst=frame, scale=1 / 255.0)
        rng = np.random.default_rng([self.seed, 9, frame_index])
        ox, oy = rng.integers(0, 32, 2)
        noise = self.noise[frame_index % 2][oy:oy + h, ox:ox + w]
        frame = cv2.add(frame, noise, dtype=cv2.CV_8U)
        if self.sharpen > 0:
            soft = cv2.GaussianBlur(frame, (0, 0), 1.3)
            frame = cv2.addWeighted(frame, 1 + self.sharpen, soft, -self.sharpen, 0)
        return frame


class _Scoreboard:
    """The broadcaster's graphics: a score bug in the top-left corner (its clock ticking) and a
    channel logo top right; both hide what is under them."""

    def __init__(self, sport: str, size: tuple[int, int], rng: np.random.Generator) -> None:
        self.sport, self.size = sport, size
        w, _ = size
        self.scale = w / 1280.0
        teams = rng.choice(["NOR", "EST", "VAL", "KOR", "BRA", "ITA", "FRA", "POL", "USA", "ARG",
                            "JPN", "SRB", "NED", "ESP", "CAN", "GER"], 2, replace=False)
        self.teams = [str(t) for t in teams]
        self.score = [int(rng.integers(0, 4)), int(rng.integers(0, 4))]
        self.clock0 = float(rng.uniform(60, 4000))
        self.colour = AD_COLOURS[int(rng.integers(0, len(AD_COLOURS)))]
        self.cache: tuple[str, np.ndarray] | None = None

    def _text(self, time_s: float) -> list[str]:
        t = self.clock0 + time_s
        clock = f"{int(t // 60):02d}:{int(t % 60):02d}"
        a, b = self.teams
        if self.sport in ("tennis", "badminton"):
            return [f"{a}  6 3 {self.score[0] * 15 if self.sport == 'tennis' else 11}",
                    f"{b}  4 5 {self.score[1] * 15 if self.sport == 'tennis' else 9}"]
        if self.sport == "volleyball":
            return [f"{a} 2  {18 + self.score[0]}", f"{b} 1  {16 + self.score[1]}"]
        return [f"{a} {self.score[0]}-{self.score[1]} {b}  {clock}"]

    def draw(self, frame: np.ndarray, time_s: float) -> list[_Prim]:
        s = self.scale
        lines = self._text(time_s)
        key = "|".join(lines)
        font = cv2.FONT_HERSHEY_DUPLEX
        fs = 0.62 * s
        th = max(1, round(1.2 * s))
        if self.cache is None or self.cache[0] != key:
            sizes = [cv2.getTextSize(t, font, fs, th)[0] for t in lines]
            bw = max(sz[0] for sz in sizes) + round(24 * s)
            lh = round(26 * s)
            bh = lh * len(lines) + round(8 * s)
            img = np.empty((bh, bw, 3), np.uint8)
            img[:] = (32, 28, 26)
            img[:, :round(6 * s)] = self.colour
            for k, t in enumerate(lines):
                cv2.putText(img, t, (round(14 * s), round(4 * s) + lh * (k + 1) - round(7 * s)),
                            font, fs, (245, 245, 245), th, cv2.LINE_AA)
            self.cache = (key, img)
        img = self.cache[1]
        x0, y0 = round(36 * s), round(26 * s)
        bh, bw = img.shape[:2]
        h, w = frame.shape[:2]
        roi = frame[y0:y0 + bh, x0:x0 + bw]
        cv2.addWeighted(img[:roi.shape[0], :roi.shape[1]], 0.9, roi, 0.1, 0, dst=roi)
        box = np.array([[x0 - 0.5, y0 - 0.5], [x0 + bw - 0.5, y0 - 0.5],
                        [x0 + bw - 0.5, y0 + bh - 0.5], [x0 - 0.5, y0 + bh - 0.5]])
        # channel logo
        lw, lh_ = round(70 * s), round(30 * s)
        lx, ly = w - lw - round(30 * s), round(26 * s)
        logo = frame[ly:ly + lh_, lx:lx + lw]
        over = logo.copy()
        cv2.rectangle(over, (0, 0), (lw - 1, lh_ - 1), (230, 230, 230), -1)
        cv2.putText(over, "FP5", (round(8 * s), lh_ - round(8 * s)), font, 0.7 * s, (40, 40, 180),
                    max(1, round(2 * s)), cv2.LINE_AA)
        cv2.addWeighted(over, 0.75, logo, 0.25, 0, dst=logo)
        lbox = np.array([[lx - 0.5, ly - 0.5], [lx + lw - 0.5, ly - 0.5],
                         [lx + lw - 0.5, ly + lh_ - 0.5], [lx - 0.5, ly + lh_ - 0.5]])
        noop: Callable[[np.ndarray], None] = lambda fr: None  # noqa: E731
        return [_Prim(9.0, 0.0, "scoreboard", noop, [box], None),
                _Prim(9.0, 0.0, "channel_logo", noop, [lbox], None)]


def check_size(size: Any) -> tuple[int, int]:
    try:
        w, h = size
    except (TypeError, ValueError):
        raise ValueError(f"`size` must be (width, height) in pixels, got {size!r}") from None
    for name, v in (("width", w), ("height", h)):
        if isinstance(v, bool) or not isinstance(v, (int, np.integer)):
            raise ValueError(f"`size` {name} must be an integer number of pixels, got {v!r}")
        if not MIN_SIZE <= v <= MAX_SIZE:
            raise ValueError(f"`size` {name} must be between {MIN_SIZE} and {MAX_SIZE} px, "
                             f"got {v}")
        if v % 2:
            raise ValueError(f"`size` {name} must be even (video codecs need it), got {v}")
    return int(w), int(h)


_RENDERERS: OrderedDict[tuple[Any, ...], Renderer] = OrderedDict()


def get_renderer(court: Court, size: tuple[int, int], seed: int = 0,
                 surface: str | None = None, hard: bool = False) -> Renderer:
    """A :class:`Renderer`, reused from a small cache (building one paints the textures)."""
    key = (court.name, str(court.source), tuple(sorted(court.parameters.items())),
           tuple(court.line_colour), repr(court.surfaces), tuple(size), int(seed), surface,
           bool(hard))
    if key in _RENDERERS:
        _RENDERERS.move_to_end(key)
        return _RENDERERS[key]
    r = Renderer(court, size, seed, surface, hard)
    _RENDERERS[key] = r
    while len(_RENDERERS) > 2:
        _RENDERERS.popitem(last=False)
    return r


def clear_renderers() -> None:
    """Forget the cached renderers: the next frame builds its textures afresh."""
    _RENDERERS.clear()


def render_frame(court: Court | str, camera: Camera, size: tuple[int, int] | None = None,
                 seed: int = 0, people: People | None | str = "auto", time_s: float = 0.0,
                 blur_px: tuple[float, float] = (0.0, 0.0), effects: bool = True,
                 overlay: bool = True, jpeg_quality: int | None = None,
                 surface: str | None = None, hard: bool = False
                 ) -> tuple[np.ndarray, FrameTruth]:
    """Render one still of ``camera``: the BGR uint8 image and its truth.

    Parameters
    ----------
    court : Court or str
        Court model or name.
    camera : Camera
        The camera (court metres, CONVENTIONS.md).
    size : (2,) tuple of int, optional
        (width, height) px; default twice the principal point.
    seed : int
        Seed of textures, venue, people and noise: same seed, same image.
    people : People, None or "auto"
        Who stands on the court: "auto" the sport's players and officials (a still moment,
        by ``seed``), None nobody, or a :class:`.People`.
    time_s : float
        Clock shown on the scoreboard.
    blur_px : (2,) tuple
        Image motion during the exposure (px, x and y): motion blur.
    effects : bool
        False for a clean render (no blur, vignetting, noise or sharpening).
    overlay : bool
        Draw the scoreboard and channel logo (which hide what is under them).
    jpeg_quality : int, optional
        Round-trip the image through JPEG at this quality (1-100), as stills are shipped.
    surface : str, optional
        One of ``court.surfaces``.
    hard : bool
        Paint an indoor floor's hard cases (see :class:`Renderer`).
    """
    if isinstance(court, str):
        court = load_court(court)
    if size is None:
        cx, cy = camera.principal_point
        size = (int(round(2 * cx)), int(round(2 * cy)))
    size = check_size(size)
    if jpeg_quality is not None and not 1 <= int(jpeg_quality) <= 100:
        raise ValueError(f"`jpeg_quality` must be between 1 and 100, got {jpeg_quality}")
    renderer = get_renderer(court, size, seed, surface, hard)
    if isinstance(people, str):
        if people != "auto":
            raise ValueError(f"`people` must be a People, None or 'auto', got {people!r}")
        people = sport_people(court, seed)
    img, truth = renderer.render(camera, people, time_s, blur_px, 0, "still", effects, overlay)
    if jpeg_quality is not None:
        ok, buf = cv2.imencode(".jpg", img, [cv2.IMWRITE_JPEG_QUALITY, int(jpeg_quality)])
        img = cv2.imdecode(buf, cv2.IMREAD_COLOR)
    return img, truth
