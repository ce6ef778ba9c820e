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

from ..courts.model import Court, paint_outlines
from .raster import fill_polygon, low_frequency_field, smoothstep
from .venue import BGR, Venue, bgr, surface_style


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
                   team_colours: Sequence[BGR]) -> GroundPaint:
    """Paint the ground top-down: surface colours and texture, floor graphics, lines (anti-
    aliased, at rulebook width, slightly worn), baked lighting; then the mip pyramid.

    Texel (i, j) (level 0) is centred on court point (x0 + i s, y1 - j s): +X right, +Y up.
    """
    s = venue.texel_m
    mx, my = venue.ground_margin
    X, Y = court.half_length + mx, court.half_width + my
    W, H = int(math.ceil(2 * X / s)) + 1, int(math.ceil(2 * Y / s)) + 1
    T0 = np.array([[s, 0.0, -X], [0.0, -s, Y], [0.0, 0.0, 1.0]])
    to_tex = np.linalg.inv(T0)
    style = surface_style(court, surface)
    surf = court.surfaces.get(surface, court.surface)
    hl, hw = court.half_length, court.half_width

    def tex(P: np.ndarray) -> np.ndarray:
        P = np.asarray(P, dtype=float).reshape(-1, 2)
        return P @ to_tex[:2, :2].T + to_tex[:2, 2]

    img = np.empty((H, W, 3), np.uint8)
    img[:] = bgr(surf.surround)
    playing = np.array([[-hl, -hw], [hl, -hw], [hl, hw], [-hl, hw]])
    if style == "mat":  # a mat reaching 2 m beyond the lines on a wooden floor
        img[:] = (96, 148, 196)
        fill_polygon(img, tex(playing * [1 + 2.0 / hl, 1 + 2.0 / hw]), bgr(surf.surround))
    fill_polygon(img, tex(playing), bgr(surf.playing))
    _floor_graphics(img, court, style, tex, rng, team_colours, s)

    # shading: a multiplicative gain field and a wear tint, per style.  Smooth terms are
    # evaluated on a grid 8 texels apart and upsampled; sharp ones (stripes, planks, grain) at
    # full resolution, as 1-D profiles where they can be.
    k = 8
    Hl, Wl = (H + k - 1) // k + 1, (W + k - 1) // k + 1
    xl = (np.arange(Wl, dtype=np.float32) * k * s - X)[None, :]
    yl = (Y - np.arange(Hl, dtype=np.float32) * k * s)[:, None]
    xs = (np.arange(W, dtype=np.float32) * s - X)[None, :]
    ys = (Y - np.arange(H, dtype=np.float32) * s)[:, None]

    def noise_l(m: float) -> np.ndarray:
        """Low-resolution smooth noise with features about ``m`` metres across."""
        return low_frequency_field(rng, (Hl, Wl), (int(2 * Y / m) + 2, int(2 * X / m) + 2))

    smooth = np.zeros((Hl, Wl), np.float32)  # additive gain
    shade = np.ones((Hl, Wl), np.float32)  # multiplicative light
    wear_l = np.zeros((Hl, Wl), np.float32)
    grain_amp = {"grass": 0.10, "grass_court": 0.08, "hard": 0.05, "clay": 0.06, "wood": 0.04,
                 "painted_wood": 0.03, "mat": 0.03}[style]
    sharp = np.zeros((1, W), np.float32)  # a profile along x
    if style in ("grass", "grass_court"):
        stripe = court.length / (18 if style == "grass" else 10)
        band = np.floor((xs + hl) / stripe) % 2
        sign = 1.0 if rng.random() < 0.5 else -1.0
        sharp = sharp + sign * 0.06 * (band * 2 - 1)
        if style == "grass" and rng.random() < 0.35:  # a cross pattern
            smooth += 0.03 * ((np.floor((yl + hw) / (court.width / 10)) % 2) * 2 - 1)
        smooth += 0.045 * noise_l(6.0) + 0.03 * noise_l(1.5)
        patches = noise_l(3.0)
        for cx, cy, rx, ry in ((hl - 4.0, 0.0, 6.0, 5.0), (-hl + 4.0, 0.0, 6.0, 5.0),
                               (0.0, 0.0, 5.0, 7.0), (hl - 11.0, 0.0, 3.0, 3.0),
                               (-hl + 11.0, 0.0, 3.0, 3.0)):
            if style == "grass_court":
                cx, rx, ry = math.copysign(hl + 0.5, cx) if cx else 0.0, 2.0, hw * 0.6
            d = ((xl - cx) / rx) ** 2 + ((yl - cy) / ry) ** 2
            wear_l += np.exp(-d) * float(rng.uniform(0.3, 0.7))
        wear_l = np.clip(wear_l * (0.6 + 0.5 * patches), 0, 0.8)
    elif style == "hard":
        smooth += 0.03 * noise_l(4.0) + 0.02 * noise_l(0.8)
        for sx in (-1, 1):  # scuffed baseline areas
            d = ((xl - sx * hl) / 2.5) ** 2 + (yl / (hw * 0.7)) ** 2
            smooth -= 0.05 * np.exp(-d) * (0.5 + 0.5 * noise_l(0.5))
    elif style == "clay":
        smooth += 0.05 * noise_l(3.0)
        for sx in (-1, 1):
            d = ((xl - sx * hl) / 3.0) ** 2 + (yl / (hw * 0.8)) ** 2
            smooth -= 0.08 * np.exp(-d) * (0.6 + 0.4 * noise_l(0.6))
    elif style in ("wood", "painted_wood", "mat"):
        # varnish sheen: reflections of the arena lights, a grid of soft bright spots
        for lx in np.arange(-hl, hl + 0.1, court.length / 4):
            for ly in (-hw * 0.6, hw * 0.6):
                smooth += 0.07 * np.exp(-(((xl - lx) / 3.0) ** 2 + ((yl - ly) / 2.0) ** 2))
        smooth += 0.02 * noise_l(3.0)
    # baked lighting: the shadow of a stand or a roof across part of an outdoor court, or the
    # arena's lights pooling on the court and falling off beyond it
    if venue.kind == "stadium" and rng.random() < 0.6:
        ang = rng.uniform(-0.5, 0.5)
        off = rng.uniform(0.1, 0.7) * hw
        d = (xl * math.sin(ang) + yl * math.cos(ang) - off) / 1.5
        shade *= 1.0 - 0.38 * smoothstep(d + 0.5)
    elif venue.kind == "arena":
        r = np.sqrt((xl / (hl + 4)) ** 2 + (yl / (hw + 4)) ** 2)
        shade *= 1.0 - 0.18 * smoothstep(r - 0.8)
    # lines: coverage mask (anti-aliased); their paint worn in places
    mask = np.zeros((H, W), np.uint8)
    for line in court.lines:
        for poly in paint_outlines(line, max_sector_deg=90.0):
            fill_polygon(mask, tex(poly), 255)
    paint = 0.9 + 0.08 * noise_l(0.7)
    if style in ("grass", "grass_court", "clay"):
        paint -= 0.25 * np.clip(noise_l(0.25) - 1.0, 0, 1.5)
        if style == "clay":  # clay dust over the lines
            paint -= 0.25 * np.clip(noise_l(1.0), 0, 1)
    paint = np.clip(paint, 0.2, 1.0) * (venue.line_alpha / 255.0)
    line_col = np.array(bgr(court.line_colour), np.float32) * rng.uniform(0.92, 1.0)
    worn = np.array([90, 140, 150], np.float32)  # dry, yellowed grass (BGR)
    smooth += 1.0
    wood = style in ("wood", "painted_wood", "mat")
    if wood:
        strength = {"wood": 1.0, "painted_wood": 0.35, "mat": 0.2}[style]
        pw = 0.0571  # maple strips 57 mm wide, laid along the court's length
        plank_len = float(rng.uniform(1.2, 2.4))
        offs = rng.uniform(0, plank_len, int(2 * Y / pw) + 3).astype(np.float32)
    # full resolution, strip by strip (small buffers are reused; huge ones are slow to get)
    step = max(16, (1 << 21) // (4 * W))
    for r0 in range(0, H, step):
        r1 = min(H, r0 + step)
        hh = r1 - r0
        M = np.array([[1.0 / k, 0, 0], [0, 1.0 / k, r0 / k]])

        def up(a: np.ndarray, M: np.ndarray = M, hh: int = hh) -> np.ndarray:
            """Low-resolution field -> this strip (grid point i sits on texel k i)."""
            return cv2.warpAffine(np.ascontiguousarray(a, np.float32), M, (W, hh),
                                  flags=cv2.INTER_LINEAR | cv2.WARP_INVERSE_MAP,
                                  borderMode=cv2.BORDER_REPLICATE)

        gain = up(smooth)
        gain += sharp
        if style == "clay":  # brushed: streaks along y
            streak = rng.standard_normal((hh, max(2, W // 40))).astype(np.float32)
            gain += 0.05 * cv2.resize(streak, (W, hh), interpolation=cv2.INTER_LINEAR)
        if wood:
            ys_s = ys[r0:r1]
            rows = np.floor((ys_s + Y) / pw)
            pos = (xs + X + offs[rows[:, 0].astype(np.int64)][:, None]) / plank_len
            seg = np.floor(pos)
            tone = np.sin(rows * 12.9898 + seg * 78.233) * 43758.547
            tone -= np.floor(tone)
            gain += strength * 0.10 * (tone - 0.5)
            gap = ((ys_s + Y) % pw < 0.5 * s) | ((pos - seg) * plank_len < 0.5 * s)
            gain -= strength * 0.12 * gap
            grain = rng.standard_normal((hh, max(2, W // 24))).astype(np.float32)
            gain += strength * 0.04 * cv2.resize(grain, (W, hh), interpolation=cv2.INTER_LINEAR)
        gain += grain_amp * 0.5 * rng.standard_normal((hh, W), dtype=np.float32)
        gain *= up(shade)
        out = img[r0:r1].astype(np.float32)
        out *= gain[..., None]
        if wear_l.any():
            wear = up(wear_l)
            wear *= 0.6 + 0.4 * np.clip(gain, 0.0, 1.2) / 1.2
            out += (worn - out) * wear[..., None]
        alpha = mask[r0:r1].astype(np.float32)
        alpha *= up(paint)
        out += (line_col - out) * alpha[..., None]
        np.clip(out, 0, 255, out=out)
        img[r0:r1] = out
    del mask
    tex_img = img
    return GroundPaint(Pyramid.build(tex_img, T0), (-X, X, -Y, Y))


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
