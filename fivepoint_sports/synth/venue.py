"""Venue profiles of the renderer: what surrounds each sport's court (boards, stands, the
camera platforms), and where a camera may stand.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from ..courts.model import Court


@dataclass(frozen=True)
class Venue:
    """What surrounds a sport's court, in metres beyond its ends (x) and sides (y).

    ``texel_m`` is the ground texture's resolution; ``boards`` the advertising boards' distance
    (x, y) and height; ``stands`` the stands' front distance (x, y), front wall height, depth and
    rise (m up per m back); ``roof`` the height of the wall or roof edge above the last row;
    ``net_plane`` says the court has a net at x = 0 (drawing order splits there).
    """

    kind: str  # "stadium" (outdoor) or "arena" (indoor)
    texel_m: float
    ground_margin: tuple[float, float]
    boards: tuple[float, float, float]
    stands: tuple[float, float, float, float, float]
    roof: float
    crowd_texel_m: float
    net_plane: bool
    line_alpha: float = 0.92
    board_sides: tuple[str, ...] = ("near", "far", "left", "right")
    #: the near (y < 0) stand's front distance where the main camera stands on that side: the
    #: stand starts behind the camera's platform rather than around it
    near_stand: float | None = None


VENUES: dict[str, Venue] = {
    "soccer": Venue("stadium", 0.03, (11.0, 10.0), (4.5, 5.0, 0.9), (10.0, 9.0, 1.8, 28.0, 0.6),
                    9.0, 0.05, False, near_stand=41.0),
    "tennis": Venue("stadium", 0.01, (8.6, 5.9), (6.4, 3.9, 1.1), (7.6, 5.0, 1.3, 14.0, 0.65),
                    6.0, 0.03, True, near_stand=17.0),
    "volleyball": Venue("arena", 0.01, (9.5, 8.0), (6.5, 5.0, 0.9), (8.5, 6.8, 1.5, 14.0, 0.6),
                        8.0, 0.03, True, near_stand=21.0),
    "badminton": Venue("arena", 0.01, (6.0, 6.0), (2.2, 1.8, 0.75), (5.0, 4.6, 1.2, 12.0, 0.6),
                       8.0, 0.03, True, near_stand=13.0),
    "basketball": Venue("arena", 0.0125, (6.5, 6.0), (3.5, 3.2, 0.9), (5.5, 5.0, 1.2, 16.0, 0.55),
                        9.0, 0.03, False, board_sides=("far", "left", "right"),
                        near_stand=17.0),
}


def venue_for(court: Court) -> Venue:
    """The venue profile of a court (by its name's first word; generic for unknown courts)."""
    key = court.name.split("_")[0]
    if key in VENUES:
        return VENUES[key]
    margin = 0.25 * court.width + 2.0
    texel = float(np.clip(max(court.length, court.width) / 3500.0, 0.008, 0.04))
    return Venue("arena", texel, (margin, margin), (0.6 * margin, 0.6 * margin, 0.9),
                 (0.8 * margin, 0.8 * margin, 1.2, 14.0, 0.6), 8.0, 0.03, False)


#: a camera standing in a stand does so on a platform: its centre is at least this high (m)
#: above the seating under it (over the heads of the rows in front); one behind a stand is at
#: least this high above the stand's roof edge
CAMERA_CLEARANCE_M = 1.5
STAND_SIDES = ("near", "far", "left", "right")
#: how far (m) each stand runs on past the court's corners (the stands overlap there)
STAND_OVERLAP_M = 8.0


def side_frame(court: Court, side: str, off_x: float, off_y: float
                ) -> tuple[np.ndarray, np.ndarray, np.ndarray, float]:
    """A side's line ``off_x`` beyond the ends and ``off_y`` beyond the sides: start, unit
    direction (left to right as seen from the court, so that textures read the right way),
    outward normal and length."""
    hl, hw = court.half_length, court.half_width
    if side == "near":
        return (np.array([hl + off_x, -(hw + off_y)]), np.array([-1.0, 0.0]),
                np.array([0.0, -1.0]), 2 * (hl + off_x))
    if side == "far":
        return (np.array([-(hl + off_x), hw + off_y]), np.array([1.0, 0.0]),
                np.array([0.0, 1.0]), 2 * (hl + off_x))
    if side == "left":
        return (np.array([-(hl + off_x), -(hw + off_y)]), np.array([0.0, 1.0]),
                np.array([-1.0, 0.0]), 2 * (hw + off_y))
    return (np.array([hl + off_x, hw + off_y]), np.array([0.0, -1.0]),
            np.array([1.0, 0.0]), 2 * (hw + off_y))


def stand_frame(court: Court, venue: Venue, side: str
                ) -> tuple[np.ndarray, np.ndarray, np.ndarray, float]:
    """A stand's footprint: the start (2,) of its front line, the line's unit direction, the
    outward normal (away from the court) and the line's length; it runs on
    :data:`STAND_OVERLAP_M` past both corners and ``venue.stands[3]`` (its depth) outwards."""
    sx, sy = venue.stands[:2]
    front_y = venue.near_stand if side == "near" and venue.near_stand is not None else sy
    start, d, out, length = side_frame(court, side, sx, front_y)
    return start - d * STAND_OVERLAP_M, d, out, length + 2 * STAND_OVERLAP_M


def stand_floor(court: Court, venue: Venue, xy: Sequence[float]) -> float:
    """Height (m) of the venue's stand structure at ground point ``xy``: the seating surface
    (or the front wall's top) where a stand's footprint covers it, the roof edge behind a stand
    (the back wall hides everything beyond), 0 where no stand is (the highest where stands
    overlap).  A camera must stand above it (:func:`camera_clearance`)."""
    _, _, wall, depth, rise = venue.stands
    top = wall + rise * depth
    p = np.asarray(xy, float)[:2]
    height = 0.0
    for side in STAND_SIDES:
        start, d, out, length = stand_frame(court, venue, side)
        along, beyond = float((p - start) @ d), float((p - start) @ out)
        if beyond < 0 or not 0 <= along <= length:
            continue
        height = max(height, wall + rise * beyond if beyond <= depth else top + venue.roof)
    return height


def camera_clearance(court: Court, centre: Sequence[float]) -> float:
    """How high (m) a camera centre is above the venue's stands under it (:func:`stand_floor`);
    negative inside a stand or behind one, below its roof edge."""
    c = np.asarray(centre, float)
    return float(c[2] - stand_floor(court, venue_for(court), c[:2]))


def surface_style(court: Court, surface: str) -> str:
    """Texture style of a surface: grass, grass_court, hard, clay, wood, painted_wood or mat."""
    sport = court.name.split("_")[0]
    if sport == "soccer":
        return "grass"
    if sport == "tennis":
        return {"clay": "clay", "grass": "grass_court"}.get(surface, "hard")
    if sport in ("volleyball", "basketball"):
        return "wood" if surface in ("wood", "maple") else "painted_wood"
    if sport == "badminton":
        return "wood" if surface == "wood" else "mat"
    return "hard"
