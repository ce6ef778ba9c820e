"""Players and officials of the renderer: who is on court for each sport, how they move with the
play, and their figures as projected capsules and polygons.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..camera import Camera
from ..courts.model import BGR, Court

#: people are drawn as flat figures; for occlusion their plane stands this far (m) in front of
#: their axis, the half depth of a body
BODY_HALF_DEPTH_M = 0.12


@dataclass(frozen=True)
class Kit:
    """A person's colours (BGR): shirt, shorts, socks, shoes."""

    shirt: BGR
    shorts: BGR
    socks: BGR
    shoes: BGR = (35, 35, 35)


@dataclass(frozen=True)
class People:
    """Everyone on and around the court in one frame (P people).

    ``xy`` (P, 2) feet on the ground (m); ``velocity`` (P, 2) m/s (gait and facing);
    ``phase`` (P,) gait phase (rad); ``height`` (P,) m; ``crouch`` (P,) 0 standing .. 1 squat;
    ``base_z`` (P,) height of the feet (a referee on a stand); ``kit`` (P,) index into ``kits``;
    ``skin`` (P, 3) BGR; ``names`` person ids (used in the truth's ``occluded_by``).
    """

    xy: np.ndarray
    velocity: np.ndarray
    phase: np.ndarray
    height: np.ndarray
    crouch: np.ndarray
    base_z: np.ndarray
    kit: np.ndarray
    skin: np.ndarray
    names: tuple[str, ...]
    kits: tuple[Kit, ...]

    def __len__(self) -> int:
        return len(self.names)

    @classmethod
    def none(cls) -> People:
        """Nobody (an empty court)."""
        z = np.zeros(0)
        return cls(np.zeros((0, 2)), np.zeros((0, 2)), z, z, z, z, z.astype(int),
                   np.zeros((0, 3)), (), ())

    @classmethod
    def standing(cls, xy: Any, height: float = 1.85, kit: Kit | None = None,
                 names: Sequence[str] | None = None) -> People:
        """People standing still at ``xy`` (P, 2): handy to build occlusion cases."""
        xy = np.asarray(xy, dtype=float).reshape(-1, 2)
        n = len(xy)
        kit = kit or Kit((40, 40, 200), (240, 240, 240), (40, 40, 200))
        return cls(xy, np.zeros((n, 2)), np.zeros(n), np.full(n, float(height)), np.zeros(n),
                   np.zeros(n), np.zeros(n, dtype=int), np.tile([110.0, 140.0, 190.0], (n, 1)),
                   tuple(names or [f"person_{i}" for i in range(n)]), (kit,))


_SKINS = np.array([(170, 195, 235), (140, 170, 220), (110, 140, 190), (80, 110, 160),
                   (55, 75, 115), (45, 60, 90)], float)
KIT_SHIRTS: tuple[BGR, ...] = ((40, 40, 200), (170, 70, 20), (240, 240, 240), (30, 30, 30),
                                (40, 210, 240), (230, 170, 90), (30, 120, 245), (140, 40, 110),
                                (50, 30, 120), (90, 30, 20))


@dataclass(frozen=True)
class _Role:
    """How one person moves: ``home`` a target (m) or a function of the play centre."""

    name: str
    kit: int
    height: float
    target: Callable[[np.ndarray], np.ndarray]
    max_speed: float
    crouch: float = 0.0
    base_z: float = 0.0
    wander: float = 1.0


def _kits(sport: str, rng: np.random.Generator) -> tuple[Kit, ...]:
    """The kits, indexed by :attr:`_Role.kit`: the two teams' (random, distinct shirts), their
    goalkeepers', the officials', the staff's (ball kids, line judges, photographers)."""
    shirts = list(KIT_SHIRTS)
    if sport == "soccer":
        shirts = [c for c in shirts if c != (60, 140, 30)]
    i_a, i_b = rng.choice(len(shirts), 2, replace=False)
    a, b = shirts[i_a], shirts[i_b]
    light = lambda c: sum(c) > 450  # noqa: E731
    kit_a = Kit(a, (30, 30, 30) if light(a) else (240, 240, 240), a)
    kit_b = Kit(b, b if not light(b) else (40, 40, 40), (240, 240, 240))
    gk_a, gk_b = Kit((40, 230, 180), (30, 30, 30), (40, 230, 180)), Kit(
        (200, 80, 230), (30, 30, 30), (200, 80, 230))
    official = Kit((30, 30, 30), (30, 30, 30), (30, 30, 30), (20, 20, 20))
    staff = Kit((160, 110, 40), (50, 50, 50), (40, 40, 40))
    return (kit_a, kit_b, gk_a, gk_b, official, staff)


def _height(rng: np.random.Generator, lo: float, hi: float) -> float:
    """A person's height (m), uniform in [lo, hi)."""
    return float(rng.uniform(lo, hi))


def _player(team: int, k: int) -> str:
    """Player k's (from 0) id in team 0 (home) or 1 (away)."""
    return f"{'home' if team == 0 else 'away'}_{k + 1}"


def _chase(home: np.ndarray, pull: float, lo: np.ndarray, hi: np.ndarray
           ) -> Callable[[np.ndarray], np.ndarray]:
    """A target ``pull`` of the way from ``home`` (2,) to the play, kept in the box lo..hi."""
    return lambda p: np.clip(home + pull * (p - home), lo, hi)


def _fixed(x: float, y: float) -> Callable[[np.ndarray], np.ndarray]:
    """A target that stays at (x, y) wherever the play is."""
    return lambda p: np.array([x, y])


def _soccer_cast(court: Court, rng: np.random.Generator) -> list[_Role]:
    """Two elevens in a 4-4-2 chasing the play, the referee, the assistant referees running
    along their touchlines' halves, photographers crouching behind the goal lines."""
    hl, hw = court.half_length, court.half_width
    form = [(-46, 0)] + [(-33, y) for y in (-24, -8, 8, 24)] + \
           [(-15, y) for y in (-22, -7, 7, 22)] + [(-3, -8), (-3, 8)]
    lo, hi = np.array([-hl, -hw]) + 1, np.array([hl, hw]) - 1
    roles: list[_Role] = []
    for team, sgn in ((0, 1.0), (1, -1.0)):
        for k, (fx, fy) in enumerate(form):
            home = np.array([sgn * fx * hl / 52.5, sgn * fy * hw / 34.0])
            pull = 0.25 if k == 0 else 0.6
            gk = k == 0
            roles.append(_Role(_player(team, k), (2 + team) if gk else team,
                               _height(rng, 1.70, 1.93), _chase(home, pull, lo, hi), 7.5,
                               wander=0.5 if gk else 2.5))
    roles.append(_Role("referee", 4, _height(rng, 1.72, 1.88), _chase(np.zeros(2), 0.85, lo, hi),
                       7.0, wander=3.0))
    for k, (sy, xr) in enumerate(((-1, (-hl, 0.0)), (1, (0.0, hl)))):
        y = sy * (hw + 1.2)
        roles.append(_Role(f"assistant_referee_{k + 1}", 4, _height(rng, 1.70, 1.86),
                           lambda p, y=y, xr=xr: np.array([np.clip(p[0], *xr), y]), 6.0,
                           wander=0.0))
    for k in range(4):
        x = (1 if k % 2 else -1) * (hl + 2.5)
        y = (k // 2 * 2 - 1) * rng.uniform(5, 12)
        roles.append(_Role(f"photographer_{k + 1}", 5, _height(rng, 1.65, 1.85), _fixed(x, y),
                           0.0, crouch=0.8, wander=0))
    return roles


def _tennis_cast(court: Court, rng: np.random.Generator) -> list[_Role]:
    """Two players behind their baselines following the play across, ball kids at the net
    posts and in the corners, line judges, the umpire in the chair."""
    hl, hw = court.half_length, court.half_width
    post_y = max((abs(p[1]) for n, p in court.keypoints.items() if "net_post" in n),
                 default=hw + 0.9)
    roles: list[_Role] = []
    for k, sx in enumerate((-1.0, 1.0)):
        base = sx * (hl + float(rng.uniform(0.3, 2.0)))
        roles.append(_Role(f"player_{k + 1}", k, _height(rng, 1.78, 1.98),
                           lambda p, base=base: np.array([base, np.clip(0.7 * p[1], -hw, hw)]),
                           6.0, wander=1.5))
    spots = [(0.0, -(post_y + 0.7)), (0.0, post_y + 0.7)] + [
        (sx * (hl + 5.2), sy * (hw + 2.6)) for sx in (-1, 1) for sy in (-1, 1)]
    for k, (x, y) in enumerate(spots):
        roles.append(_Role(f"ball_kid_{k + 1}", 5, _height(rng, 1.35, 1.55), _fixed(x, y), 0.0,
                           crouch=0.7, wander=0))
    for k, (x, y) in enumerate(((hl + 5.8, 0.0), (-(hl + 5.8), 0.0), (6.4, hw + 3.2),
                                (-6.4, -(hw + 3.2)), (hl + 5.8, hw - 1.4),
                                (-(hl + 5.8), -(hw - 1.4)))):
        roles.append(_Role(f"line_judge_{k + 1}", 5, _height(rng, 1.65, 1.85), _fixed(x, y),
                           0.0, wander=0))
    roles.append(_Role("umpire", 4, 1.8, _fixed(0.0, -(post_y + 1.45)), 0.0, crouch=0.55,
                       base_z=1.85, wander=0))
    return roles


def _volleyball_cast(court: Court, rng: np.random.Generator) -> list[_Role]:
    """Two sixes in their halves (front and back row), the first referee on the stand, the
    second referee, four line judges at the corners."""
    hl, hw = court.half_length, court.half_width
    roles: list[_Role] = []
    for team, sx in ((0, -1.0), (1, 1.0)):
        for k, (fx, fy) in enumerate(((1.5, -3), (1.5, 0), (1.5, 3), (6.5, -3), (6.5, 0),
                                      (6.5, 3))):
            home = np.array([sx * fx, fy])
            lo = np.array([min(sx * 0.4, sx * (hl + 2)), -hw - 1])
            hi = np.array([max(sx * 0.4, sx * (hl + 2)), hw + 1])
            roles.append(_Role(_player(team, k), team, _height(rng, 1.85, 2.08),
                               _chase(home, 0.25, lo, hi), 4.5, wander=1.2))
    roles.append(_Role("first_referee", 4, 1.8, _fixed(0.0, hw + 1.8), 0.0, base_z=1.45,
                       wander=0))
    roles.append(_Role("second_referee", 4, _height(rng, 1.7, 1.85), _fixed(0.3, -(hw + 1.5)),
                       0.0, wander=0))
    for k, (sx, sy) in enumerate(((-1, -1), (1, -1), (-1, 1), (1, 1))):
        x, y = sx * (hl + 1.8), sy * (hw + 1.8)
        roles.append(_Role(f"line_judge_{k + 1}", 5, _height(rng, 1.65, 1.85), _fixed(x, y),
                           0.0, wander=0))
    return roles


def _basketball_cast(court: Court, rng: np.random.Generator) -> list[_Role]:
    """Two fives gathering near the basket of the half where the ball is, three referees
    along the sidelines."""
    hl, hw = court.half_length, court.half_width
    lo, hi = np.array([-hl, -hw]) + 0.3, np.array([hl, hw]) - 0.3
    roles: list[_Role] = []
    for team in (0, 1):
        for k in range(5):
            off = np.array([rng.uniform(-7, 0.5), rng.uniform(-6, 6)])

            def near_basket(p: np.ndarray, off: np.ndarray = off) -> np.ndarray:
                side = 1.0 if p[0] >= 0 else -1.0  # the half where the ball is
                spot = np.array([side * (hl - 5.0 - off[0]), off[1]])
                return np.clip(0.75 * spot + 0.25 * p, lo, hi)

            roles.append(_Role(_player(team, k), team, _height(rng, 1.85, 2.15), near_basket,
                               7.0, wander=2.0))
    for k in range(3):
        off = rng.uniform(-1, 1) * np.array([6.0, 0.0])
        y = (1 if k == 1 else -1) * (hw + 0.5)
        roles.append(_Role(f"referee_{k + 1}", 4, _height(rng, 1.72, 1.9),
                           lambda p, off=off, y=y: np.array([np.clip(p[0] + off[0], -hl, hl),
                                                             y]), 6.0, wander=1.0))
    return roles


def _badminton_cast(court: Court, rng: np.random.Generator) -> list[_Role]:
    """Singles or doubles (even odds), the umpire in the chair, the service judge, four line
    judges, all seated."""
    hl, hw = court.half_length, court.half_width
    doubles = rng.random() < 0.5
    roles: list[_Role] = []
    for team, sx in ((0, -1.0), (1, 1.0)):
        for k in range(2 if doubles else 1):
            home = np.array([sx * (3.2 + 1.2 * k), (k - 0.5) * 1.6 if doubles else 0.0])
            lo = np.array([min(sx * 0.8, sx * (hl + 0.5)), -hw - 0.3])
            hi = np.array([max(sx * 0.8, sx * (hl + 0.5)), hw + 0.3])
            roles.append(_Role(_player(team, k), team, _height(rng, 1.68, 1.92),
                               _chase(home, 0.3, lo, hi), 4.0, wander=1.3))
    roles.append(_Role("umpire", 4, 1.8, _fixed(0.0, -(hw + 1.6)), 0.0, crouch=0.55, base_z=1.2,
                       wander=0))
    roles.append(_Role("service_judge", 4, _height(rng, 1.65, 1.85), _fixed(0.0, hw + 1.2), 0.0,
                       crouch=0.5, wander=0))
    for k, (x, y) in enumerate(((-(hl + 1.5), 0.0), (hl + 1.5, 0.0), (-3.3, hw + 1.4),
                                (3.3, -(hw + 1.4)))):
        roles.append(_Role(f"line_judge_{k + 1}", 5, _height(rng, 1.65, 1.85), _fixed(x, y),
                           0.0, crouch=0.5, wander=0))
    return roles


def _generic_cast(court: Court, rng: np.random.Generator) -> list[_Role]:
    """Any other court: two teams of five scattered over it, chasing the play."""
    hl, hw = court.half_length, court.half_width
    roles: list[_Role] = []
    for team in (0, 1):
        for k in range(5):
            home = np.array([(team * 2 - 1) * rng.uniform(0.1, 0.8) * hl,
                             rng.uniform(-0.8, 0.8) * hw])
            roles.append(_Role(_player(team, k), team, _height(rng, 1.7, 1.95),
                               _chase(home, 0.3, -np.array([hl, hw]), np.array([hl, hw])), 5.0))
    return roles


#: who is on and around the court, per sport (others: :func:`_generic_cast`)
_CASTS: dict[str, Callable[[Court, np.random.Generator], list[_Role]]] = {
    "soccer": _soccer_cast,
    "tennis": _tennis_cast,
    "volleyball": _volleyball_cast,
    "basketball": _basketball_cast,
    "badminton": _badminton_cast,
}


def _cast(court: Court, rng: np.random.Generator) -> tuple[list[_Role], tuple[Kit, ...]]:
    """The people of a sport (players, officials, ball kids, ...) with their kits and moves."""
    sport = court.name.split("_")[0]
    kits = _kits(sport, rng)
    return _CASTS.get(sport, _generic_cast)(court, rng), kits


def simulate_people(court: Court, play: np.ndarray, fps: float, seed: int = 0) -> list[People]:
    """People for every frame of a clip: each follows their role's target (a function of the
    play centre ``play`` (n, 2)), smoothed and speed-limited, with a random wander; the gait
    phase advances with the distance covered."""
    rng = np.random.default_rng([seed, 505])
    roles, kits = _cast(court, rng)
    n, P = len(play), len(roles)
    dt = 1.0 / fps
    pos = np.array([r.target(play[0]) for r in roles], float).reshape(P, 2)
    vel = np.zeros((P, 2))
    phase = rng.uniform(0, 2 * math.pi, P)
    wander = np.zeros((P, 2))
    amp = np.array([r.wander for r in roles])
    vmax = np.array([r.max_speed for r in roles])
    heights = np.array([r.height for r in roles])
    skin = _SKINS[rng.integers(0, len(_SKINS), P)]
    static = dict(height=heights, crouch=np.array([r.crouch for r in roles]),
                  base_z=np.array([r.base_z for r in roles]), kit=np.array([r.kit for r in roles]),
                  skin=skin, names=tuple(r.name for r in roles), kits=kits)
    out: list[People] = []
    a = math.exp(-dt / 2.0)
    for i in range(n):
        out.append(People(pos.copy(), vel.copy(), phase.copy(), **static))
        wander = a * wander + math.sqrt(1 - a * a) * rng.standard_normal((P, 2))
        target = np.array([r.target(play[i]) for r in roles], float).reshape(P, 2)
        target = target + amp[:, None] * wander
        want = (target - pos) / 0.8
        speed = np.linalg.norm(want, axis=1, keepdims=True)
        want = np.where(speed > vmax[:, None], want * vmax[:, None] / np.maximum(speed, 1e-9),
                        want)
        vel += (want - vel) * min(1.0, dt / 0.35)  # acceleration-limited
        pos = pos + vel * dt
        stride = 1.2 + 0.18 * np.linalg.norm(vel, axis=1)
        phase = (phase + 2 * math.pi * np.linalg.norm(vel, axis=1) * dt / stride) % (2 * math.pi)
    return out


def sport_people(court: Court, seed: int = 0) -> People:
    """One still moment of the sport's people (play at the court's centre)."""
    return simulate_people(court, np.zeros((1, 2)), 25.0, seed)[0]


#: a figure's capsules, in this order: per leg thigh, shin, shoe, shorts leg; per arm upper arm,
#: sleeve, forearm; neck, head, hair; and their colour slots
CAP_SLOTS = ("skin", "socks", "shoes", "shorts") * 2 + ("skin", "shirt", "skin") * 2 + (
    "skin", "skin", "hair")
#: a figure's polygons: waist (4 points), torso (6 points)
POLY_SLOTS = ("shorts", "shirt")


@dataclass(frozen=True)
class Figures:
    """Body parts of P people in 3-D, as flat figures facing the camera (court metres).

    ``cap0``, ``cap1`` (P, 17, 3) capsule ends and ``radius`` (P, 17) m, in the order of
    :data:`CAP_SLOTS`; ``waist`` (P, 4, 3) and ``torso`` (P, 6, 3) polygons; ``arm_a_back``
    (P,) the first arm is behind the torso (drawn before it).
    """

    cap0: np.ndarray
    cap1: np.ndarray
    radius: np.ndarray
    waist: np.ndarray
    torso: np.ndarray
    arm_a_back: np.ndarray

    def draw_order(self, i: int) -> list[tuple[str, int]]:
        """Person i's parts back to front: ("cap", k) or ("poly", k)."""
        legs = [("cap", k) for k in range(8)]
        arm_a, arm_b = [("cap", k) for k in (8, 9, 10)], [("cap", k) for k in (11, 12, 13)]
        back, front = (arm_a, arm_b) if self.arm_a_back[i] else (arm_b, arm_a)
        return legs + [("poly", 0)] + back + [("poly", 1)] + front + [("cap", k)
                                                                       for k in (14, 15, 16)]


def _billboards(people: People, cam: Camera) -> tuple[np.ndarray, np.ndarray]:
    """Each person's billboard: ``base`` (P, 3) the feet's point and ``right`` (P, 3) the
    horizontal unit vector across the camera's view of them."""
    base = np.column_stack([people.xy, people.base_z])
    view = base[:, :2] - cam.centre[:2]
    view /= np.maximum(np.linalg.norm(view, axis=1, keepdims=True), 1e-9)
    right = np.column_stack([view[:, 1], -view[:, 0], np.zeros(len(people))])
    return base, right


def _swing(people: People, right: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(P,) each: ``fwd`` the billboard's side (+-1) the person runs towards, ``cross`` how
    much of the run crosses the view (0-1), ``A`` the limbs' swing (rad), which grows with
    speed and shows as much as the run crosses the view; ``right`` (P, 3) from
    :func:`_billboards`."""
    speed = np.linalg.norm(people.velocity, axis=1)
    along = (people.velocity * right[:, :2]).sum(1)
    fwd = np.where(np.abs(along) > 0.05, np.sign(along), 1.0)
    cross = np.where(speed > 0.2, np.abs(along) / np.maximum(speed, 1e-9), 0.0)
    A = np.clip(speed / 7.0, 0, 1) * 0.65 * (0.35 + 0.65 * cross)
    return fwd, cross, A


def _leg_joints(people: People, fwd: np.ndarray, A: np.ndarray
                ) -> tuple[list[np.ndarray], list[np.ndarray]]:
    """Knees and ankles (P, 2) of both legs, billboard (across, up) offsets from the hip: the
    legs half a gait cycle apart, knees bent by the swing ``A`` (P,) and the crouch; ``fwd``
    (P,) from :func:`_swing`."""
    H, c, phi = people.height, people.crouch, people.phase
    thigh, shin = 0.245 * H, 0.235 * H
    knees, ankles = [], []
    for k in (0.0, math.pi):
        th = fwd * (A * np.sin(phi + k) + c * 1.25)
        flex = 0.12 + A * 1.3 * np.maximum(0, np.sin(phi + k + 1.9)) + c * 1.9
        sh = th - fwd * flex
        knees.append(np.stack([thigh * np.sin(th), -thigh * np.cos(th)], -1))
        ankles.append(knees[-1] + np.stack([shin * np.sin(sh), -shin * np.cos(sh)], -1))
    return knees, ankles


def figures(people: People, cam: Camera) -> Figures:
    """Pose every person for this camera: a billboard in the vertical plane across the view,
    legs and arms swinging with the gait phase (the swing shows as much as the run crosses the
    view), knees bent by speed and crouch, feet on the ground (or on ``base_z``)."""
    P = len(people)
    H = people.height
    base, right = _billboards(people, cam)
    fwd, cross, A = _swing(people, right)
    c, phi = people.crouch, people.phase
    # 2-D joints (s across, z up) relative to the feet's base point
    knees, ankles = _leg_joints(people, fwd, A)
    hip_z = -np.minimum(ankles[0][:, 1], ankles[1][:, 1]) + 0.04 * H  # lowest ankle 4 % up
    lean = fwd * (0.03 * A + 0.12 * c) * H
    sh_w = 0.115 * H * (1 - 0.45 * cross)
    sz = hip_z + 0.30 * H * (1 - 0.25 * c)
    zero = np.zeros(P)
    pt = lambda s_, z_: np.stack([s_, z_], -1)  # noqa: E731
    caps0, caps1, rads = [], [], []

    def cap(a: np.ndarray, b: np.ndarray, r: float) -> None:
        caps0.append(a)
        caps1.append(b)
        rads.append(r * H)

    for leg, sgn in enumerate((-1.0, 1.0)):
        hip = pt(sgn * 0.04 * H * (1 - 0.5 * cross), hip_z)
        knee, ankle = hip + knees[leg], hip + ankles[leg]
        toe = ankle + pt(fwd * 0.07 * H, -0.015 * H)
        cap(hip, knee, 0.046)
        cap(knee, ankle, 0.034)
        cap(ankle, toe, 0.024)
        cap(hip, hip + 0.45 * (knee - hip), 0.054)
    for k, side in ((0.0, -1.0), (math.pi, 1.0)):
        sw = -fwd * 0.9 * A * np.sin(phi + k) + side * 0.10
        shoulder = pt(side * 0.9 * sh_w + lean, sz - 0.035 * H)
        elbow = shoulder + 0.17 * H[:, None] * np.stack([np.sin(sw), -np.cos(sw)], -1)
        fl = sw + fwd * (0.25 + 0.9 * A + 0.6 * c)
        wrist = elbow + 0.16 * H[:, None] * np.stack([np.sin(fl), -np.cos(fl)], -1)
        cap(shoulder, elbow, 0.028)
        cap(shoulder, shoulder + 0.5 * (elbow - shoulder), 0.034)
        cap(elbow, wrist, 0.023)
    neck = pt(lean, sz + 0.01 * H)
    head = neck + pt(zero, 0.075 * H)
    cap(neck, head, 0.028)
    cap(head, head, 0.062)
    cap(head + pt(zero, 0.025 * H), head + pt(zero, 0.028 * H), 0.056)
    narrow = (1 - 0.4 * cross)[:, None]
    waist = np.stack([pt(-0.105 * H, hip_z + 0.07 * H), pt(0.105 * H, hip_z + 0.07 * H),
                      pt(0.11 * H, hip_z - 0.05 * H), pt(-0.11 * H, hip_z - 0.05 * H)], 1)
    waist[..., 0] *= narrow
    torso = np.stack([pt(-0.10 * H * narrow[:, 0], hip_z + 0.05 * H),
                      pt(0.10 * H * narrow[:, 0], hip_z + 0.05 * H),
                      pt(sh_w + lean, sz - 0.03 * H), pt(0.7 * sh_w + lean, sz + 0.02 * H),
                      pt(-0.7 * sh_w + lean, sz + 0.02 * H), pt(-sh_w + lean, sz - 0.03 * H)], 1)

    def to3(q: np.ndarray) -> np.ndarray:
        """(P, K, 2) billboard coordinates -> (P, K, 3) court metres."""
        return (base[:, None, :] + q[..., :1] * right[:, None, :]
                + q[..., 1:2] * np.array([0.0, 0.0, 1.0]))

    return Figures(to3(np.stack(caps0, 1)), to3(np.stack(caps1, 1)), np.stack(rads, 1),
                   to3(waist), to3(torso), np.sin(phi) > 0)


def stadiums(uv0: np.ndarray, uv1: np.ndarray, r0: np.ndarray, r1: np.ndarray,
              n: int = 5) -> np.ndarray:
    """(K, 2n, 2) outlines of tapered capsules from uv0 to uv1 (K, 2) with radii r0, r1 (K,) px."""
    d = uv1 - uv0
    theta = np.arctan2(d[:, 1], d[:, 0])
    a = np.linspace(-math.pi / 2, math.pi / 2, n)
    ang1 = theta[:, None] + a[None]
    ang0 = theta[:, None] + a[None] + math.pi
    p1 = uv1[:, None] + r1[:, None, None] * np.stack([np.cos(ang1), np.sin(ang1)], -1)
    p0 = uv0[:, None] + r0[:, None, None] * np.stack([np.cos(ang0), np.sin(ang0)], -1)
    return np.concatenate([p1, p0], axis=1)
