"""Textures of the renderer: the ground painted once per clip as a top-down texture with a mip
pyramid (grass with mowing stripes, hardwood, hard court, clay, and the court's lines at rulebook
width), advertising boards, the crowd, net meshes.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import cv2
import numpy as np

from ..courts.model import BGR, Court, bgr, paint_outlines
from .raster import fill_polygon, low_frequency_field, smoothstep
from .venue import Venue, surface_style


@dataclass
class Pyramid:
    """A texture and its mip levels (``cv2.pyrDown``: level-L texel i is centred on level-0
    texel 2^L i), with ``T0`` mapping level-0 texel coordinates (homogeneous) to the texture's
    own frame (court metres for the ground)."""

    levels: list[np.ndarray]
    T0: np.ndarray

    @property
    def mean_colour(self) -> tuple[float, ...]:
        """The texture's mean value per channel (computed once, from the coarsest level)."""
        if not hasattr(self, "_mean"):
            top = self.levels[-1]
            self._mean = tuple(float(c) for c in top.reshape(-1, top.shape[2] if top.ndim == 3
                                                             else 1).mean(0))
        return self._mean

    @classmethod
    def build(cls, image: np.ndarray, T0: np.ndarray, min_size: int = 8) -> Pyramid:
        levels = [np.ascontiguousarray(image)]
        while min(levels[-1].shape[:2]) >= 2 * min_size and len(levels) < 9:
            levels.append(cv2.pyrDown(levels[-1]))
        return cls(levels, T0)

    def T(self, level: int) -> np.ndarray:
        """Level-L texel coordinates -> the texture's frame."""
        return self.T0 @ np.diag([2.0**level, 2.0**level, 1.0])

    def level_for(self, texels_per_px: float) -> int:
        """The level whose texels are about one pixel apart (a little blurrier, no aliasing)."""
        if not np.isfinite(texels_per_px) or texels_per_px <= 1.25:
            return 0
        return int(min(len(self.levels) - 1, math.floor(math.log2(texels_per_px / 1.25) + 1.0)))


def texel_footprint(Hinv: np.ndarray, uv: np.ndarray) -> np.ndarray:
    """(N,) geometric-mean footprint (source units per pixel) of the map ``Hinv`` (3, 3) from
    pixels to source at pixels (N, 2); inf where the pixel maps behind (w <= 0)."""
    g = np.column_stack([uv, np.ones(len(uv))]) @ Hinv.T
    wv = g[:, 2]
    with np.errstate(divide="ignore", invalid="ignore"):
        p = g[:, :2] / wv[:, None]
        ju = (Hinv[:2, 0][None] - p * Hinv[2, 0]) / wv[:, None]
        jv = (Hinv[:2, 1][None] - p * Hinv[2, 1]) / wv[:, None]
        det = np.abs(ju[:, 0] * jv[:, 1] - ju[:, 1] * jv[:, 0])
        out = np.sqrt(det)
    out[~(wv > 0)] = np.inf
    return out


_BRANDS = ("NOVA", "ZENTRO", "KAIROS", "FLUXA", "ORBIS", "VELTA", "QUANTA", "MIRA AIR", "TORRO",
           "SOLENZ", "PIXELA", "ALTUS BANK", "HELIX", "BRAVO", "LUMEN", "ARCA", "TEMPO", "VIRTA",
           "OMNIA", "RAPIDO")
AD_COLOURS: tuple[BGR, ...] = ((30, 30, 200), (170, 70, 20), (240, 240, 240), (25, 25, 25),
                                (40, 200, 240), (60, 140, 30), (30, 120, 245), (140, 40, 110),
                                (200, 160, 40), (90, 30, 20))


def _text_block(img: np.ndarray, text: str, box: tuple[int, int, int, int], colour: BGR,
                thickness_frac: float = 0.12) -> None:
    """Write ``text`` as large as fits, centred, in box (x0, y0, x1, y1) of ``img``."""
    x0, y0, x1, y1 = box
    bw, bh = x1 - x0, y1 - y0
    if bw < 4 or bh < 4:
        return
    font = cv2.FONT_HERSHEY_DUPLEX
    (tw, th), _ = cv2.getTextSize(text, font, 1.0, 1)
    scale = min(0.9 * bw / tw, 0.7 * bh / th)
    thick = max(1, round(scale * th * thickness_frac))
    (tw, th), base = cv2.getTextSize(text, font, scale, thick)
    org = (x0 + (bw - tw) // 2, y0 + (bh + th) // 2)
    cv2.putText(img, text, org, font, scale, colour, thick, cv2.LINE_AA)


def _contrast(colour: BGR) -> BGR:
    lum = 0.114 * colour[0] + 0.587 * colour[1] + 0.299 * colour[2]
    return (20, 20, 20) if lum > 140 else (245, 245, 245)


def board_texture(length_m: float, height_m: float, texel_m: float,
                  rng: np.random.Generator) -> np.ndarray:
    """A strip of advertising panels (BGR), ``length_m`` x ``height_m`` at ``texel_m``."""
    w, h = max(8, round(length_m / texel_m)), max(4, round(height_m / texel_m))
    img = np.empty((h, w, 3), np.uint8)
    x = 0
    while x < w:
        pw = int(rng.uniform(5.0, 11.0) / texel_m)
        bg = AD_COLOURS[rng.integers(len(AD_COLOURS))]
        img[:, x:x + pw] = bg
        if rng.random() < 0.3:  # a gradient panel
            ramp = np.linspace(0.7, 1.1, h, dtype=np.float32)[:, None, None]
            img[:, x:x + pw] = np.clip(img[:, x:x + pw] * ramp, 0, 255).astype(np.uint8)
        _text_block(img, str(rng.choice(_BRANDS)), (x + 4, 0, min(w, x + pw) - 4, h),
                    _contrast(bg))
        x += pw
    img[:max(1, h // 14)] = (40, 40, 40)  # the board's top edge
    return img


def crowd_texture(length_m: float, slope_m: float, texel_m: float, rng: np.random.Generator,
                  seat: BGR, team_colours: Sequence[BGR], occupancy: float = 0.88) -> np.ndarray:
    """A stand's seating seen straight on (BGR): rows of seated spectators (torso and head
    blobs in random clothes colours), empty seats, aisles; darker towards the back rows, which
    are the texture's top."""
    sp, rp = 0.5, 0.85  # seat pitch, row pitch (m)
    cw, ch = max(3, round(sp / texel_m)), max(5, round(rp / texel_m))
    ns, nr = max(1, math.ceil(length_m / sp)), max(1, math.ceil(slope_m / rp))
    # sprites: 0 seat background, 1 clothes, 2 head, 3 seat back (darker)
    sprites = np.zeros((3, ch, cw), np.uint8)
    yy, xx = np.mgrid[0:ch, 0:cw]
    for v, (top, width) in enumerate(((0.30, 0.70), (0.38, 0.62), (0.22, 0.74))):
        torso = (np.abs(xx + 0.5 - cw / 2) < width * cw / 2) & (yy > top * ch) & (yy < 0.86 * ch)
        head_c = (cw / 2 + (v - 1) * 0.06 * cw, (top - 0.11) * ch)
        head = ((xx + 0.5 - head_c[0]) ** 2 / (0.17 * cw) ** 2
                + (yy + 0.5 - head_c[1]) ** 2 / (0.12 * ch) ** 2) < 1
        back = yy > 0.86 * ch
        sprites[v][back] = 3
        sprites[v][torso] = 1
        sprites[v][head] = 2
    variant = rng.integers(0, 3, (nr, ns))
    occupied = rng.random((nr, ns)) < occupancy
    palette = np.array(list(team_colours) * 3 + [(235, 235, 235), (30, 30, 30), (60, 60, 140),
                                                (120, 120, 120), (40, 90, 160), (160, 140, 90),
                                                (80, 160, 200), (50, 50, 50)], np.uint8)
    clothes = palette[rng.integers(0, len(palette), (nr, ns))]
    clothes = np.clip(clothes * rng.uniform(0.75, 1.1, (nr, ns, 1)), 0, 255).astype(np.uint8)
    skins = np.array([(150, 180, 225), (110, 140, 190), (70, 95, 140), (45, 60, 90),
                      (40, 40, 40), (60, 100, 150)], np.uint8)
    heads = skins[rng.integers(0, len(skins), (nr, ns))]
    aisle_every = int(rng.integers(24, 40))
    aisle = (np.arange(ns) % aisle_every) < 2
    occupied[:, aisle] = False
    lab = sprites[np.repeat(np.repeat(variant, ch, 0), cw, 1), np.tile(np.arange(ch), nr)[:, None],
                  np.tile(np.arange(cw), ns)[None, :]]
    occ = np.repeat(np.repeat(occupied, ch, 0), cw, 1)
    lab = np.where(occ | (lab == 3), lab, 0)
    H, W = nr * ch, ns * cw
    img = np.empty((H, W, 3), np.uint8)
    img[:] = seat
    seat_back = tuple(int(c * 0.6) for c in seat)
    img[lab == 3] = seat_back
    up = lambda a: np.repeat(np.repeat(a, ch, 0), cw, 1)  # noqa: E731
    m1, m2 = lab == 1, lab == 2
    img[m1] = up(clothes)[m1]
    img[m2] = up(heads)[m2]
    stairs = np.repeat(aisle, cw)
    img[:, stairs] = (105, 110, 112)
    img[np.ix_(np.arange(0, H, max(1, ch // 2)), np.flatnonzero(stairs))] = (70, 70, 72)
    # odd rows shifted by half a seat; the back rows (the texture's top) darker, under the roof
    for r in range(1, nr, 2):
        img[r * ch:(r + 1) * ch] = np.roll(img[r * ch:(r + 1) * ch], cw // 2, axis=1)
    shade = np.linspace(0.55, 0.95, H, dtype=np.float32)[:, None, None]
    img = np.clip(img * shade, 0, 255).astype(np.uint8)
    return np.ascontiguousarray(img[:, :max(1, round(length_m / texel_m))])


def mesh_texture(cells_u: int, cells_v: int, cell_px: int = 8, thickness: int = 1,
                 diamond: bool = False) -> np.ndarray:
    """Alpha (float32, 0-1) of a net mesh: ``cells_u`` x ``cells_v`` square (or diamond) cells."""
    w, h = max(2, cells_u) * cell_px, max(2, cells_v) * cell_px
    a = np.zeros((h, w), np.float32)
    if diamond:  # as goal nets are often knotted
        yy, xx = np.mgrid[0:h, 0:w]
        d1 = (xx + yy) % cell_px < thickness
        d2 = (xx - yy) % cell_px < thickness
        a[d1 | d2] = 1.0
    else:
        a[:, ::cell_px] = 1.0
        a[::cell_px, :] = 1.0
        for k in range(1, thickness):
            a[:, k::cell_px] = 1.0
            a[k::cell_px, :] = 1.0
    return cv2.GaussianBlur(a, (3, 3), 0.6)


@dataclass
class GroundPaint:
    """The ground texture and the extent it covers (court metres)."""

    pyramid: Pyramid
    extent: tuple[float, float, float, float]  # x0, x1, y0, y1


def ground_texture(court: Court, venue: Venue, surface: str, rng: np.random.Generator,
                   team_colours: Sequence[BGR], hard: bool = False) -> GroundPaint:
    """Paint the ground top-down: surface colours and texture, floor graphics, lines (anti-
    aliased, at rulebook width, slightly worn), baked lighting; then the mip pyramid. ``hard``
    paints an indoor floor's hard cases too (:func:`_hard_floor`).

    Texel (i, j) (level 0) is centred on court point (x0 + i s, y1 - j s): +X right, +Y up.
    """
    g = _ground_grid(court, venue)
    style = surface_style(court, surface)
    look = _LOOKS[style]
    img = _surface_colours(court, surface, style, g)
    _floor_graphics(img, court, style, g.tex, rng, team_colours, g.s)
    if hard:
        _hard_floor(img, court, g.tex, rng, g.s)
    fields = _GroundFields(smooth=np.zeros((g.Hl, g.Wl), np.float32),
                           shade=np.ones((g.Hl, g.Wl), np.float32),
                           wear=np.zeros((g.Hl, g.Wl), np.float32),
                           sharp=np.zeros((1, g.W), np.float32))
    look.shading(fields, court, style, g, rng)
    _bake_lighting(fields.shade, court, venue, g, rng)
    lines = _court_lines(court, venue, style, g, rng)
    fields.smooth += 1.0
    planks = _plank_layout(look.planks, g, rng) if look.planks else None
    _shade_strips(img, g, fields, lines, look, planks, rng)
    return GroundPaint(Pyramid.build(img, g.T0), (-g.X, g.X, -g.Y, g.Y))


@dataclass(frozen=True)
class _GroundGrid:
    """Where the ground texture's texels lie.  Level 0 is ``H`` x ``W`` texels ``s`` m apart,
    texel (i, j) on court point (i s - X, Y - j s); ``T0`` maps texels to court metres.

    Smooth fields are evaluated on a coarse grid (``Hl``, ``Wl``) of every ``k``-th texel and
    upsampled (far cheaper than per texel): ``xl`` (1, Wl) and ``yl`` (Hl, 1) are its court
    coordinates, ``xs`` (1, W) and ``ys`` (H, 1) those of the full-resolution texels.
    """

    s: float
    X: float
    Y: float
    W: int
    H: int
    T0: np.ndarray
    to_tex: np.ndarray
    k: int
    Hl: int
    Wl: int
    xl: np.ndarray
    yl: np.ndarray
    xs: np.ndarray
    ys: np.ndarray

    def tex(self, P: Any) -> np.ndarray:
        """Court points (any shape holding (x, y) pairs) -> (N, 2) level-0 texel coordinates."""
        P = np.asarray(P, dtype=float).reshape(-1, 2)
        return P @ self.to_tex[:2, :2].T + self.to_tex[:2, 2]

    def noise(self, rng: np.random.Generator, m: float) -> np.ndarray:
        """(Hl, Wl) smooth noise on the coarse grid with features about ``m`` metres across."""
        return low_frequency_field(rng, (self.Hl, self.Wl),
                                   (int(2 * self.Y / m) + 2, int(2 * self.X / m) + 2))


def _ground_grid(court: Court, venue: Venue, k: int = 8) -> _GroundGrid:
    """The texel grid covering the court and the venue's ground margin, ``venue.texel_m`` apart,
    with its coarse grid ``k`` texels apart."""
    s = venue.texel_m
    mx, my = venue.ground_margin
    X, Y = court.half_length + mx, court.half_width + my
    W, H = int(math.ceil(2 * X / s)) + 1, int(math.ceil(2 * Y / s)) + 1
    T0 = np.array([[s, 0.0, -X], [0.0, -s, Y], [0.0, 0.0, 1.0]])
    Hl, Wl = (H + k - 1) // k + 1, (W + k - 1) // k + 1
    xl = (np.arange(Wl, dtype=np.float32) * k * s - X)[None, :]
    yl = (Y - np.arange(Hl, dtype=np.float32) * k * s)[:, None]
    xs = (np.arange(W, dtype=np.float32) * s - X)[None, :]
    ys = (Y - np.arange(H, dtype=np.float32) * s)[:, None]
    return _GroundGrid(s, X, Y, W, H, T0, np.linalg.inv(T0), k, Hl, Wl, xl, yl, xs, ys)


def _surface_colours(court: Court, surface: str, style: str, g: _GroundGrid) -> np.ndarray:
    """(H, W, 3) BGR flat colours of the ground: the surround and the playing area (for a mat,
    a mat reaching 2 m beyond the lines on a wooden floor)."""
    surf = court.surfaces.get(surface, court.surface)
    hl, hw = court.half_length, court.half_width
    img = np.empty((g.H, g.W, 3), np.uint8)
    img[:] = bgr(surf.surround)
    playing = np.array([[-hl, -hw], [hl, -hw], [hl, hw], [-hl, hw]])
    if style == "mat":
        img[:] = (96, 148, 196)
        fill_polygon(img, g.tex(playing * [1 + 2.0 / hl, 1 + 2.0 / hw]), bgr(surf.surround))
    fill_polygon(img, g.tex(playing), bgr(surf.playing))
    return img


@dataclass
class _GroundFields:
    """The ground's shading.  On the coarse grid (Hl, Wl): ``smooth`` an additive gain,
    ``shade`` a multiplicative light, ``wear`` the tint towards worn grass (0-1); ``sharp``
    (1, W) a full-resolution gain profile along x (mowing stripes).  Sharp terms that are not
    profiles (planks, grain) are made strip by strip (:func:`_strip_gain`)."""

    smooth: np.ndarray
    shade: np.ndarray
    wear: np.ndarray
    sharp: np.ndarray


def _shade_grass(f: _GroundFields, court: Court, style: str, g: _GroundGrid,
                 rng: np.random.Generator) -> None:
    """Grass: mowing stripes across the length (now and then a cross pattern too), uneven
    growth, worn patches (goal mouths and midfield; on a grass court behind the baselines)."""
    hl, hw = court.half_length, court.half_width
    stripe = court.length / (18 if style == "grass" else 10)
    band = np.floor((g.xs + hl) / stripe) % 2
    sign = 1.0 if rng.random() < 0.5 else -1.0
    f.sharp = f.sharp + sign * 0.06 * (band * 2 - 1)
    if style == "grass" and rng.random() < 0.35:  # a cross pattern
        f.smooth += 0.03 * ((np.floor((g.yl + hw) / (court.width / 10)) % 2) * 2 - 1)
    f.smooth += 0.045 * g.noise(rng, 6.0) + 0.03 * g.noise(rng, 1.5)
    patches = g.noise(rng, 3.0)
    for cx, cy, rx, ry in ((hl - 4.0, 0.0, 6.0, 5.0), (-hl + 4.0, 0.0, 6.0, 5.0),
                           (0.0, 0.0, 5.0, 7.0), (hl - 11.0, 0.0, 3.0, 3.0),
                           (-hl + 11.0, 0.0, 3.0, 3.0)):
        if style == "grass_court":
            cx, rx, ry = math.copysign(hl + 0.5, cx) if cx else 0.0, 2.0, hw * 0.6
        d = ((g.xl - cx) / rx) ** 2 + ((g.yl - cy) / ry) ** 2
        f.wear += np.exp(-d) * float(rng.uniform(0.3, 0.7))
    f.wear = np.clip(f.wear * (0.6 + 0.5 * patches), 0, 0.8)


def _shade_hard(f: _GroundFields, court: Court, style: str, g: _GroundGrid,
                rng: np.random.Generator) -> None:
    """Hard court: faint unevenness, scuffed areas behind the baselines."""
    hl, hw = court.half_length, court.half_width
    f.smooth += 0.03 * g.noise(rng, 4.0) + 0.02 * g.noise(rng, 0.8)
    for sx in (-1, 1):
        d = ((g.xl - sx * hl) / 2.5) ** 2 + (g.yl / (hw * 0.7)) ** 2
        f.smooth -= 0.05 * np.exp(-d) * (0.5 + 0.5 * g.noise(rng, 0.5))


def _shade_clay(f: _GroundFields, court: Court, style: str, g: _GroundGrid,
                rng: np.random.Generator) -> None:
    """Clay: uneven colour, darker trodden areas behind the baselines (the brush streaks are
    made strip by strip)."""
    hl, hw = court.half_length, court.half_width
    f.smooth += 0.05 * g.noise(rng, 3.0)
    for sx in (-1, 1):
        d = ((g.xl - sx * hl) / 3.0) ** 2 + (g.yl / (hw * 0.8)) ** 2
        f.smooth -= 0.08 * np.exp(-d) * (0.6 + 0.4 * g.noise(rng, 0.6))


def _shade_wood(f: _GroundFields, court: Court, style: str, g: _GroundGrid,
                rng: np.random.Generator) -> None:
    """Wooden floors and mats: the varnish's sheen (reflections of the arena lights, a grid of
    soft bright spots), faint unevenness (the planks are made strip by strip)."""
    hl, hw = court.half_length, court.half_width
    for lx in np.arange(-hl, hl + 0.1, court.length / 4):
        for ly in (-hw * 0.6, hw * 0.6):
            f.smooth += 0.07 * np.exp(-(((g.xl - lx) / 3.0) ** 2 + ((g.yl - ly) / 2.0) ** 2))
    f.smooth += 0.02 * g.noise(rng, 3.0)


@dataclass(frozen=True)
class _SurfaceLook:
    """How a surface style is shaded: ``grain`` the amplitude of per-texel noise, ``shading``
    its smooth fields, ``planks`` the strength of a wooden floor's planks (0: none),
    ``streaks`` brushed (clay)."""

    grain: float
    shading: Callable[[_GroundFields, Court, str, _GroundGrid, np.random.Generator], None]
    planks: float = 0.0
    streaks: bool = False


_LOOKS: dict[str, _SurfaceLook] = {
    "grass": _SurfaceLook(0.10, _shade_grass),
    "grass_court": _SurfaceLook(0.08, _shade_grass),
    "hard": _SurfaceLook(0.05, _shade_hard),
    "clay": _SurfaceLook(0.06, _shade_clay, streaks=True),
    "wood": _SurfaceLook(0.04, _shade_wood, planks=1.0),
    "painted_wood": _SurfaceLook(0.03, _shade_wood, planks=0.35),
    "mat": _SurfaceLook(0.03, _shade_wood, planks=0.2),
}


def _bake_lighting(shade: np.ndarray, court: Court, venue: Venue, g: _GroundGrid,
                   rng: np.random.Generator) -> None:
    """Multiply ``shade`` (Hl, Wl) by the baked lighting: the shadow of a stand or a roof
    across part of an outdoor court, or the arena's lights pooling on the court and falling
    off beyond it."""
    hl, hw = court.half_length, court.half_width
    if venue.kind == "stadium" and rng.random() < 0.6:
        ang = rng.uniform(-0.5, 0.5)
        off = rng.uniform(0.1, 0.7) * hw
        d = (g.xl * math.sin(ang) + g.yl * math.cos(ang) - off) / 1.5
        shade *= 1.0 - 0.38 * smoothstep(d + 0.5)
    elif venue.kind == "arena":
        r = np.sqrt((g.xl / (hl + 4)) ** 2 + (g.yl / (hw + 4)) ** 2)
        shade *= 1.0 - 0.18 * smoothstep(r - 0.8)


@dataclass(frozen=True)
class _Lines:
    """The court's lines on the ground texture: ``mask`` (H, W) anti-aliased coverage (0-255),
    ``paint`` (Hl, Wl) their opacity (0-1, worn in places), ``colour`` (3,) BGR."""

    mask: np.ndarray
    paint: np.ndarray
    colour: np.ndarray


def _court_lines(court: Court, venue: Venue, style: str, g: _GroundGrid,
                 rng: np.random.Generator) -> _Lines:
    """The lines' coverage, their paint (worn on grass and clay, dusted on clay) and colour."""
    mask = np.zeros((g.H, g.W), np.uint8)
    for line in court.lines:
        for poly in paint_outlines(line, max_sector_deg=90.0):
            fill_polygon(mask, g.tex(poly), 255)
    paint = 0.9 + 0.08 * g.noise(rng, 0.7)
    if style in ("grass", "grass_court", "clay"):
        paint -= 0.25 * np.clip(g.noise(rng, 0.25) - 1.0, 0, 1.5)
        if style == "clay":  # clay dust over the lines
            paint -= 0.25 * np.clip(g.noise(rng, 1.0), 0, 1)
    paint = np.clip(paint, 0.2, 1.0) * (venue.line_alpha / 255.0)
    colour = np.array(bgr(court.line_colour), np.float32) * rng.uniform(0.92, 1.0)
    return _Lines(mask, paint, colour)


@dataclass(frozen=True)
class _Planks:
    """A wooden floor's maple strips, laid along x: ``width`` and ``length`` (m) of a plank,
    ``offsets`` (rows,) where each strip's joints fall (m), ``strength`` of their look (1: bare
    wood; less under paint or a mat)."""

    strength: float
    width: float
    length: float
    offsets: np.ndarray


def _plank_layout(strength: float, g: _GroundGrid, rng: np.random.Generator) -> _Planks:
    """Planks 57 mm wide (as maple strips are), of a random length, joints staggered."""
    width = 0.0571
    length = float(rng.uniform(1.2, 2.4))
    offsets = rng.uniform(0, length, int(2 * g.Y / width) + 3).astype(np.float32)
    return _Planks(strength, width, length, offsets)


#: dry, yellowed grass (BGR), the colour worn areas tend to
_WORN_GRASS = np.array([90, 140, 150], np.float32)


def _upsample(a: np.ndarray, g: _GroundGrid, r0: int, hh: int) -> np.ndarray:
    """Coarse field ``a`` (Hl, Wl) -> (hh, W) full-resolution rows from texel row ``r0`` on
    (coarse grid point i sits on texel k i)."""
    M = np.array([[1.0 / g.k, 0, 0], [0, 1.0 / g.k, r0 / g.k]])
    return cv2.warpAffine(np.ascontiguousarray(a, np.float32), M, (g.W, hh),
                          flags=cv2.INTER_LINEAR | cv2.WARP_INVERSE_MAP,
                          borderMode=cv2.BORDER_REPLICATE)


def _shade_strips(img: np.ndarray, g: _GroundGrid, f: _GroundFields, lines: _Lines,
                  look: _SurfaceLook, planks: _Planks | None, rng: np.random.Generator) -> None:
    """Shade ``img`` (H, W, 3) in place and paint its lines, at full resolution, strip by strip
    (buffers of about 2 MB: small ones are reused, huge ones are slow to get)."""
    step = max(16, (1 << 21) // (4 * g.W))
    for r0 in range(0, g.H, step):
        r1 = min(g.H, r0 + step)
        gain = _strip_gain(g, f, look, planks, r0, r1, rng)
        out = img[r0:r1].astype(np.float32)
        out *= gain[..., None]
        if f.wear.any():
            wear = _upsample(f.wear, g, r0, r1 - r0)
            wear *= 0.6 + 0.4 * np.clip(gain, 0.0, 1.2) / 1.2
            out += (_WORN_GRASS - out) * wear[..., None]
        alpha = lines.mask[r0:r1].astype(np.float32)
        alpha *= _upsample(lines.paint, g, r0, r1 - r0)
        out += (lines.colour - out) * alpha[..., None]
        np.clip(out, 0, 255, out=out)
        img[r0:r1] = out


def _strip_gain(g: _GroundGrid, f: _GroundFields, look: _SurfaceLook, planks: _Planks | None,
                r0: int, r1: int, rng: np.random.Generator) -> np.ndarray:
    """(r1 - r0, W) gain of texel rows r0..r1: the smooth gain and the stripes, clay's brush
    streaks along y, the planks, per-texel grain; all times the light."""
    hh = r1 - r0
    gain = _upsample(f.smooth, g, r0, hh)
    gain += f.sharp
    if look.streaks:
        streak = rng.standard_normal((hh, max(2, g.W // 40))).astype(np.float32)
        gain += 0.05 * cv2.resize(streak, (g.W, hh), interpolation=cv2.INTER_LINEAR)
    if planks is not None:
        _add_planks(gain, planks, g, r0, r1, rng)
    gain += look.grain * 0.5 * rng.standard_normal((hh, g.W), dtype=np.float32)
    gain *= _upsample(f.shade, g, r0, hh)
    return gain


def _add_planks(gain: np.ndarray, p: _Planks, g: _GroundGrid, r0: int, r1: int,
                rng: np.random.Generator) -> None:
    """Add the planks to ``gain`` (r1 - r0, W) of texel rows r0..r1: a tone per plank, dark
    gaps between planks, wood grain along them."""
    hh = r1 - r0
    ys_s = g.ys[r0:r1]
    rows = np.floor((ys_s + g.Y) / p.width)
    pos = (g.xs + g.X + p.offsets[rows[:, 0].astype(np.int64)][:, None]) / p.length
    seg = np.floor(pos)
    tone = np.sin(rows * 12.9898 + seg * 78.233) * 43758.547
    tone -= np.floor(tone)
    gain += p.strength * 0.10 * (tone - 0.5)
    gap = ((ys_s + g.Y) % p.width < 0.5 * g.s) | ((pos - seg) * p.length < 0.5 * g.s)
    gain -= p.strength * 0.12 * gap
    grain = rng.standard_normal((hh, max(2, g.W // 24))).astype(np.float32)
    gain += p.strength * 0.04 * cv2.resize(grain, (g.W, hh), interpolation=cv2.INTER_LINEAR)


#: saturated colours (BGR) of the hard cases' out-of-bounds bands, logos and other sports' lines
_HARD_PAINTS = ((40, 40, 190), (150, 70, 30), (120, 40, 110), (30, 170, 220), (40, 120, 40),
                (30, 30, 30))


def _hard_floor(img: np.ndarray, court: Court, tex: Callable[[Any], np.ndarray],
                rng: np.random.Generator, s: float) -> None:
    """What real indoor floors have and plain renders do not: a second tone of the playing
    colour over both ends and the centre (two woods, the same hue and light, less chroma), a
    saturated out-of-bounds band, a large logo across the centre line, and the lines of another
    sport's smaller court in another colour (a multi-sport hall)."""
    hl, hw = court.half_length, court.half_width
    playing = np.array([[-hl, -hw], [hl, -hw], [hl, hw], [-hl, hw]])
    colours = [np.array(_HARD_PAINTS[i], np.float32)
               for i in rng.choice(len(_HARD_PAINTS), 3, replace=False)]
    # the band: 1.5 m of saturated paint around the lines, then the surround as it was
    band = np.zeros(img.shape[:2], np.uint8)
    fill_polygon(band, tex(playing * [1 + 1.5 / hl, 1 + 1.5 / hw]), 255)
    fill_polygon(band, tex(playing), 0)
    img[band > 0] = colours[0].astype(np.uint8)
    # the second tone: lighter (or darker) over the ends' thirds and a centre disc
    inside = np.zeros(img.shape[:2], np.uint8)
    for sx in (-1.0, 1.0):
        x0, x1 = sx * 0.55 * hl, sx * hl
        fill_polygon(inside, tex(np.array([[x0, -0.8 * hw], [x1, -0.8 * hw], [x1, 0.8 * hw],
                                           [x0, 0.8 * hw]])), 255)
    ang = np.radians(np.linspace(0, 360, 73))
    disc = 0.18 * court.width * np.stack([np.cos(ang), np.sin(ang)], 1)
    fill_polygon(inside, tex(disc * 1.6), 255)
    # bleached (as the two woods of a real floor: the same hue and light, a third of the chroma)
    sel = inside > 0
    part = img[sel].astype(np.float32)
    grey = part @ np.array([0.114, 0.587, 0.299], np.float32)
    part = (grey[:, None] + 0.35 * (part - grey[:, None])) * float(rng.uniform(0.95, 1.08))
    img[sel] = np.clip(part, 0, 255).astype(np.uint8)
    # the logo: a dark or saturated ellipse across the centre line, lettering on it
    logo = tex(disc * [1.0, 0.55])
    fill_polygon(img, logo, tuple(int(c) for c in colours[1]))
    word = str(rng.choice(_BRANDS))
    box = np.round(np.concatenate([logo.min(axis=0), logo.max(axis=0)])).astype(int)
    x0, y0, x1, y1 = box[0] + (box[2] - box[0]) // 6, box[1] + (box[3] - box[1]) // 3, \
        box[2] - (box[2] - box[0]) // 6, box[3] - (box[3] - box[1]) // 3
    if x1 - x0 > 8 and y1 - y0 > 4:
        _text_block(img, word, (x0, y0, x1, y1), (235, 235, 235))
    # another sport's court: a rectangle of 0.65 x 0.6 of this one, its centre line, 5 cm lines
    other = playing * [0.65, 0.6]
    width = max(1, int(round(0.05 / s)))
    colour = tuple(int(c) for c in colours[2])
    ends = tex(other)
    cv2.polylines(img, [np.round(ends * 16).astype(np.int32)], True, colour, width,
                  cv2.LINE_AA, 4)
    mid = tex(np.array([[0.0, -0.6 * hw], [0.0, 0.6 * hw]]) + [[0.35 * hl, 0], [0.35 * hl, 0]])
    cv2.line(img, tuple(np.round(mid[0] * 16).astype(int)), tuple(np.round(mid[1] * 16).astype(
        int)), colour, width, cv2.LINE_AA, 4)


def _floor_graphics(img: np.ndarray, court: Court, style: str, tex: Callable[[Any], np.ndarray],
                    rng: np.random.Generator, team_colours: Sequence[BGR], s: float) -> None:
    """Paint what courts carry besides lines: painted keys and centre circle (basketball),
    sponsor names on the surround, a centre logo."""
    hl, hw = court.half_length, court.half_width
    sport = court.name.split("_")[0]
    kp = court.keypoints
    if sport == "basketball" and "right_far_lane_corner" in kp:
        paints = ((120, 50, 20), (40, 40, 170), (40, 110, 40), (110, 40, 100), (30, 110, 220))
        key = paints[int(rng.integers(len(paints)))]
        for side in ("left", "right"):
            a, b = np.array(kp[f"{side}_near_lane_corner"][:2]), np.array(
                kp[f"{side}_far_lane_endline"][:2])
            fill_polygon(img, tex(np.array([[a[0], a[1]], [b[0], a[1]], [b[0], b[1]],
                                            [a[0], b[1]]])), key)
        ang = np.radians(np.linspace(0, 360, 73))
        fill_polygon(img, tex(1.75 * np.stack([np.cos(ang), np.sin(ang)], 1)), key)
    words = [str(rng.choice(_BRANDS)) for _ in range(4)]
    if sport == "soccer":
        return
    colour = np.array((235, 235, 235) if style != "wood" else (60, 40, 30), np.float32)
    end_on = sport in ("tennis", "badminton")  # their main camera stands behind the x < 0 end

    def text_at(word: str, cx: float, cy: float, along: float, across: float, quarter: int
                ) -> None:
        """Paint ``word`` centred at (cx, cy), ``along`` x ``across`` m before turning it by
        ``quarter`` quarter turns (0: reads along +x from the near side; -1: reads along -y
        from behind the x < 0 end)."""
        canvas = np.zeros((max(4, round(across / s)), max(8, round(along / s))), np.uint8)
        _text_block(canvas, word, (0, 0, canvas.shape[1], canvas.shape[0]), (255, 255, 255))
        rot = np.rot90(canvas, quarter)
        c = tex(np.array([[cx, cy]]))[0]
        r0, c0 = int(round(c[1] - rot.shape[0] / 2)), int(round(c[0] - rot.shape[1] / 2))
        r1, c1 = r0 + rot.shape[0], c0 + rot.shape[1]
        if r0 < 0 or c0 < 0 or r1 > img.shape[0] or c1 > img.shape[1]:
            return
        a = (rot.astype(np.float32) / 255.0)[..., None]
        roi = img[r0:r1, c0:c1]
        roi[:] = (roi + (colour - roi) * a).astype(np.uint8)

    # sponsor names in the surround: behind each end and along each side
    gap_x = 0.35 * (img.shape[1] * s / 2 - hl)
    gap_y = 0.35 * (img.shape[0] * s / 2 - hw)
    for k, sx in enumerate((-1, 1)):
        cx = sx * (hl + gap_x + 0.6)
        if end_on:
            text_at(words[k], cx, 0.0, 0.7 * court.width, min(1.4, gap_x), -1)
        else:
            text_at(words[k], cx, 0.0, min(1.4, gap_x) * 4, min(1.4, gap_x), 0)
    text_at(words[2], 0.0, hw + gap_y + 0.5, 0.45 * court.length, min(1.2, gap_y), 0)
    text_at(words[3], 0.0, -(hw + gap_y + 0.5), 0.45 * court.length, min(1.2, gap_y),
            2 if end_on else 0)
