"""Broadcast camera paths: where each sport's cameras stand and how their operators frame play.

A broadcast clip is a sequence of shots.  Most come from the sport's main camera, a fixed head
high beside or behind the court that pans, tilts and zooms to follow the play; now and then the
director cuts to another camera (a tighter head beside the main one, a camera behind an end, ...)
and back.  This module simulates that: a smooth random "play centre" (where the ball is), one
operator per camera following it with lag, zooming slowly, and a shot schedule with cuts.

Positions follow CONVENTIONS.md: side cameras stand on the near side (``cam_y < 0``); cameras
standing end-on (``|cam_y|`` within the court's half width) behind the ``x < 0`` end, so every
truth pose is already the reported one of its two half-turn equivalents.

Everything is deterministic by seed; each random process draws from its own stream, so a longer
clip starts with the frames of a shorter one of the same seed.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from ..camera import Camera
from ..courts.model import Court
from .venue import CAMERA_CLEARANCE_M, camera_clearance

#: focal length bounds (px per 1280 px of image width) any rig may use
MIN_FOCAL_PX_1280, MAX_FOCAL_PX_1280 = 350.0, 9000.0


@dataclass(frozen=True)
class CameraRig:
    """One broadcast camera: a fixed centre and how its operator frames the play.

    Parameters
    ----------
    name : str
        Camera id (``main``, ``tight``, ``behind_left``, ...), written to the truth CSV.
    centre : (3,) tuple
        Camera centre C in court metres.
    aim_mid, aim_half : (2,) tuples
        The operator's aim point (where the optical axis meets the ground) stays within
        ``aim_mid +- aim_half`` (m), so that the court stays mostly in view.
    follow : (2,) tuple
        How much of the play's excursion from ``aim_mid`` the aim follows, along x and y
        (0: fixed aim, 1: centred on the play).
    view_m : (2,) tuple
        Range (tight, wide) of the ground span (m) the image width covers at the aim point's
        distance; the zoom wanders smoothly in it.
    lag_s : float
        Time constant (s) of the operator's critically damped follow.
    roll_deg : float
        The head's fixed roll (a camera head is never perfectly level).
    main : bool
        The director's main camera (long shots); the others get short shots.
    """

    name: str
    centre: tuple[float, float, float]
    aim_mid: tuple[float, float]
    aim_half: tuple[float, float]
    follow: tuple[float, float]
    view_m: tuple[float, float]
    lag_s: float
    roll_deg: float
    main: bool = False


@dataclass(frozen=True)
class CameraPath:
    """Per-frame cameras of a broadcast clip.

    ``cameras[i]`` is the truth camera of frame ``i`` (at mid-exposure), ``shot[i]`` the shot
    index (it increments at each cut), ``rig[i]`` the camera id, ``play[i]`` (2,) the play
    centre on the ground (m) that players gather around.
    """

    cameras: list[Camera]
    shot: np.ndarray
    rig: list[str]
    play: np.ndarray
    fps: float
    size: tuple[int, int]

    def __len__(self) -> int:
        return len(self.cameras)

    def cut_before(self, i: int) -> bool:
        """True where frame ``i`` starts a new shot (frame 0 included)."""
        return i == 0 or bool(self.shot[i] != self.shot[i - 1])


def _u(rng: np.random.Generator, lo: float, hi: float) -> float:
    return float(rng.uniform(lo, hi))


def fit_view(centre: np.ndarray, points: np.ndarray, size: tuple[int, int],
             margin: float = 0.06) -> tuple[np.ndarray, float]:
    """Aim point (2,) on the ground and the ground span (m) at the aim's distance that frame the
    ``points`` (N, 3) from ``centre``, centred, with ``margin`` (fraction of the image) free on
    the tighter side.  Iterates look-at and focal scaling (a few steps converge)."""
    w, h = size
    pp = np.array([w / 2, h / 2])
    aim = np.append(points[:, :2].mean(axis=0), 0.0)
    focal = 1000.0 * w / 1280.0
    for _ in range(8):
        cam = Camera.look_at(centre, aim, focal, pp)
        uv = cam.project(points)
        lo, hi = uv.min(axis=0), uv.max(axis=0)
        mid = cam.backproject_to_ground(((lo + hi) / 2)[None])[0]
        if np.isfinite(mid).all():
            aim = np.append(mid, 0.0)
        scale = min(w * (1 - 2 * margin) / (hi[0] - lo[0]), h * (1 - 2 * margin) / (hi[1] - lo[1]))
        focal *= float(scale)
    dist = float(np.linalg.norm(aim - centre))
    return aim[:2], w * dist / focal


def on_platform(court: Court, centre: tuple[float, float, float]
                ) -> tuple[float, float, float]:
    """``centre`` lifted, where it stands in (or behind) one of the venue's stands, onto a
    platform :data:`~fivepoint_sports.synth.venue.CAMERA_CLEARANCE_M` above the seating (or the
    roof edge) under it, so that no camera is ever inside the stands' geometry; unchanged
    elsewhere."""

    x, y, z = (float(v) for v in centre)
    short = CAMERA_CLEARANCE_M - camera_clearance(court, (x, y, z))
    return (x, y, z + short) if short > 0 else (x, y, z)


class _RigMaker:
    """Makes one court's rigs, drawing their random positions and head rolls from ``rng`` in
    the order the rigs are made (which fixes every rig of a seed)."""

    def __init__(self, court: Court, rng: np.random.Generator, size: tuple[int, int]) -> None:
        self.court, self.rng, self.size = court, rng, size
        self.hl, self.hw = court.half_length, court.half_width
        self.corners = np.array([[sx * self.hl, sy * self.hw, 0.0] for sx in (-1, 1)
                                 for sy in (-1, 1)])

    def u(self, lo: float, hi: float) -> float:
        """A uniform draw in [lo, hi)."""
        return _u(self.rng, lo, hi)

    def fit(self, name: str, centre: tuple[float, float, float], wobble: tuple[float, float],
            follow: tuple[float, float], zoom: tuple[float, float], lag: float,
            main: bool = False, points: np.ndarray | None = None) -> CameraRig:
        """A rig whose nominal view frames ``points`` (N, 3) (the court's corners by default):
        its aim stays within ``wobble`` (m) of that view's, its view spans ``zoom`` (tight,
        wide) times that view's span."""
        centre = on_platform(self.court, centre)
        aim, span = fit_view(np.array(centre), self.corners if points is None else points,
                             self.size)
        return CameraRig(name, centre, (float(aim[0]), float(aim[1])), wobble, follow,
                         (span * zoom[0], span * zoom[1]), lag, self.u(-0.6, 0.6), main)

    def follow(self, name: str, centre: tuple[float, float, float],
               aim_mid: tuple[float, float], aim_half: tuple[float, float],
               follow: tuple[float, float], view: tuple[float, float], lag: float,
               main: bool = False) -> CameraRig:
        """A rig with its aim range and view spans given in metres."""
        return CameraRig(name, on_platform(self.court, centre), aim_mid, aim_half, follow, view,
                         lag, self.u(-0.6, 0.6), main)


def _soccer_rigs(m: _RigMaker) -> list[CameraRig]:
    """High in the main stand at midfield (30-40 m outside the near touchline, 15-25 m up), a
    tight head beside it, one high behind the left goal, one level with the right 18-yard
    line."""
    u, hl, hw = m.u, m.hl, m.hw
    main = (u(-4, 4), -(hw + u(30, 40)), u(15, 25))
    return [
        m.follow("main", main, (0.0, -2.0), (hl - 13, hw - 20), (1.0, 0.5), (32, 68), 0.6,
                 main=True),
        m.follow("tight", (main[0] + 3.0, main[1] - 0.5, main[2] - 1.0), (0.0, -2.0),
                 (hl - 8, hw - 12), (1.0, 0.8), (14, 26), 0.35),
        m.follow("high_behind_left", (-(hl + u(25, 35)), u(-8, 8), u(18, 28)),
                 (-hl / 2, 0.0), (hl / 2 - 5, hw - 12), (0.6, 0.8), (30, 55), 0.6),
        m.follow("eighteen_yard_right", (hl - 16.5 + u(-3, 3), -(hw + u(12, 18)), u(8, 12)),
                 (hl / 2, 0.0), (hl / 2 - 6, hw - 14), (0.8, 0.6), (22, 45), 0.45),
    ]


def _tennis_rigs(m: _RigMaker) -> list[CameraRig]:
    """Behind and above the x < 0 baseline (15-20 m behind it, 8-12 m up), a low one behind
    the same end, a high one beside the court."""
    u, hl, hw = m.u, m.hl, m.hw
    main = (-(hl + u(15, 20)), u(-0.5, 0.5), u(8, 12))
    return [
        m.fit("main", main, (0.8, 0.6), (0.15, 0.25), (0.96, 1.1), 1.0, main=True),
        m.fit("low_end", (-(hl + u(7, 10)), u(-1, 1), u(3.5, 5)), (1.0, 1.0), (0.3, 0.4),
              (0.55, 0.75), 0.5),
        m.fit("side_high", (u(-4, 4), -(hw + u(12, 16)), u(8, 11)), (2.0, 0.8), (0.4, 0.2),
              (0.8, 1.0), 0.6),
    ]


def _volleyball_rigs(m: _RigMaker) -> list[CameraRig]:
    """A side camera 12-20 m from the near sideline, 6-10 m up, somewhat off the net's plane;
    one high behind the x < 0 end; a tight head beside the main one."""
    u, hl, hw = m.u, m.hl, m.hw
    side = 1.0 if m.rng.random() < 0.5 else -1.0
    main = (side * u(1.5, 5.0), -(hw + u(12, 20)), u(6, 10))
    return [
        m.fit("main", main, (2.5, 0.6), (0.35, 0.1), (0.9, 1.12), 0.7, main=True),
        m.fit("end_high", (-(hl + u(9, 13)), u(-1, 1), u(7, 10)), (1.0, 0.8), (0.2, 0.3),
              (0.95, 1.1), 0.8),
        m.fit("side_tight", (main[0] + 2.0, main[1] - 0.3, main[2] - 0.8), (4.5, 1.5),
              (0.8, 0.5), (0.45, 0.6), 0.35),
    ]


def _badminton_rigs(m: _RigMaker) -> list[CameraRig]:
    """Behind and above the x < 0 end, one beside the court, a low one behind the same end."""
    u, hl, hw = m.u, m.hl, m.hw
    main = (-(hl + u(7, 11)), u(-0.3, 0.3), u(5, 8))
    return [
        m.fit("main", main, (0.4, 0.3), (0.1, 0.15), (0.96, 1.1), 1.0, main=True),
        m.fit("side", (u(-3, 3), -(hw + u(8, 12)), u(5, 7)), (1.5, 0.5), (0.4, 0.2),
              (0.85, 1.05), 0.6),
        m.fit("end_low", (-(hl + u(4, 6)), u(-0.8, 0.8), u(2.5, 3.5)), (0.8, 0.5), (0.3, 0.3),
              (0.6, 0.8), 0.5),
    ]


def _basketball_rigs(m: _RigMaker) -> list[CameraRig]:
    """Side, high (10-16 m outside the near sideline, 8-12 m up), following play end to end;
    one behind the left baseline framing its half; a tight head beside the main one."""
    u, hl, hw = m.u, m.hl, m.hw
    main = (u(-2, 2), -(hw + u(10, 16)), u(8, 12))
    return [
        m.follow("main", main, (0.0, 0.0), (hl - 5.5, 1.5), (0.9, 0.3), (15, 24), 0.7,
                 main=True),
        m.fit("baseline_left", (-(hl + u(8, 12)), u(-2, 2), u(6, 9)), (1.5, 1.0), (0.2, 0.4),
              (0.55, 0.7), 0.5,
              points=np.array([[-hl, -hw, 0], [-hl, hw, 0], [0, -hw, 0], [0, hw, 0]])),
        m.follow("tight", (main[0] + 2.5, main[1] - 0.5, main[2] - 1.5), (0.0, 0.0),
                 (hl - 3.0, 2.5), (1.0, 0.6), (8, 13), 0.4),
    ]


def _generic_rigs(m: _RigMaker) -> list[CameraRig]:
    """Any other court: a side camera scaled to the court and a tight one beside it."""
    hl, hw = m.hl, m.hw
    main = (0.0, -(hw + 1.2 * hw + 5), 0.5 * hw + 4)
    return [
        m.fit("main", main, (0.1 * hl, 0.05 * hw), (0.3, 0.1), (0.95, 1.1), 0.8, main=True),
        m.fit("tight", (main[0] + 2, main[1], main[2] - 1), (0.4 * hl, 0.2 * hw), (0.8, 0.5),
              (0.45, 0.6), 0.4),
    ]


#: each sport's cameras, main one first (others: :func:`_generic_rigs`)
_SPORT_RIGS: dict[str, Callable[[_RigMaker], list[CameraRig]]] = {
    "soccer": _soccer_rigs,
    "tennis": _tennis_rigs,
    "volleyball": _volleyball_rigs,
    "badminton": _badminton_rigs,
    "basketball": _basketball_rigs,
}


def broadcast_rigs(court: Court, seed: int = 0,
                   size: tuple[int, int] = (1280, 720)) -> list[CameraRig]:
    """The sport's cameras, main one first, with positions drawn (by seed) from the ranges
    typical of its broadcasts.  Unknown courts get a generic side camera and a tight one.
    A camera whose drawn position falls inside a stand of the venue stands on a platform above
    its seats (:func:`on_platform`)."""
    rng = np.random.default_rng([seed, 101, *court.name.encode()])  # per seed and sport
    rigs = _SPORT_RIGS.get(court.name.split("_")[0], _generic_rigs)
    return rigs(_RigMaker(court, rng, size))


def play_path(court: Court, frames: int, fps: float, seed: int = 0) -> np.ndarray:
    """(frames, 2) smooth random play centre on the ground (m): a damped random walk of the
    velocity (an integrated Ornstein-Uhlenbeck process) pulled towards the middle and kept
    inside the court, with occasional bursts (counter-attacks) that make the camera pan fast."""
    rng = np.random.default_rng([seed, 202])
    hl, hw = court.half_length, court.half_width
    dt = 1.0 / fps
    speed = 0.22 * court.length  # typical speed scale of the ball's drift (m/s)
    p = np.array([rng.uniform(-0.6, 0.6) * hl, rng.uniform(-0.5, 0.5) * hw])
    v = rng.normal(0.0, 0.3 * speed, 2)
    out = np.empty((frames, 2))
    tau = 1.2  # s, velocity correlation time
    burst = 0.0
    for i in range(frames):
        out[i] = p
        if burst <= 0 and rng.random() < dt / 6.0:  # a burst every ~6 s
            burst = rng.uniform(0.6, 1.5)
            v[0] += np.sign(rng.normal()) * speed * rng.uniform(0.8, 1.4)
        burst -= dt
        pull = -np.array([p[0] / hl, p[1] / hw]) * speed * 0.35
        v += (-v / tau + pull) * dt + rng.normal(0.0, speed * 0.9, 2) * math.sqrt(dt)
        v[1] *= 0.97  # play drifts less across the court than along it
        p = p + v * dt
        for k, half in enumerate((0.92 * hl, 0.85 * hw)):  # reflect at the court's edges
            if abs(p[k]) > half:
                p[k] = math.copysign(2 * half - abs(p[k]), p[k])
                v[k] = -0.5 * v[k]
    return out


def _ou(rng: np.random.Generator, n: int, dt: float, tau: float, start: float) -> np.ndarray:
    """(n,) Ornstein-Uhlenbeck process of unit stationary variance, correlation time ``tau``."""
    a = math.exp(-dt / tau)
    s = math.sqrt(1 - a * a)
    x = np.empty(n)
    x[0] = start
    noise = rng.normal(size=n)
    for i in range(1, n):
        x[i] = a * x[i - 1] + s * noise[i]
    return x


def _smooth(x: np.ndarray, tau: float, dt: float) -> np.ndarray:
    """Two cascaded first-order low-passes (time constant ``tau`` each), starting on x[0]: an
    OU process made smooth (differentiable), as a zoom rocker is moved."""
    a = math.exp(-dt / tau)
    out = np.empty_like(x)
    s1 = s2 = x[0]
    for i, v in enumerate(x):
        s1 = a * s1 + (1 - a) * v
        s2 = a * s2 + (1 - a) * s1
        out[i] = s2
    return out


def _follow(target: np.ndarray, lag_s: float, dt: float) -> np.ndarray:
    """(n, 2) critically damped follow of ``target`` (n, 2), starting on it at rest."""
    w = 1.0 / lag_s
    pos, vel = target[0].copy(), np.zeros(2)
    out = np.empty_like(target)
    for i, t in enumerate(target):
        out[i] = pos
        for _ in range(2):  # two half steps: stable for lag >= dt
            acc = w * w * (t - pos) - 2 * w * vel
            vel = vel + acc * dt / 2
            pos = pos + vel * dt / 2
    return out


def shot_schedule(rigs: list[CameraRig], frames: int, fps: float, seed: int = 0,
                  cuts: bool = True) -> np.ndarray:
    """(frames,) rig index per frame: main shots of 2-6 s, other shots of 1.2-3 s, never two
    shots of the same camera in a row."""
    rng = np.random.default_rng([seed, 303])
    out = np.zeros(frames, dtype=int)
    if not cuts or len(rigs) < 2:
        return out
    i, rig = 0, 0
    while i < frames:
        length = rng.uniform(2.0, 6.0) if rigs[rig].main else rng.uniform(1.2, 3.0)
        n = max(1, round(length * fps))
        out[i:i + n] = rig
        i += n
        rig = 0 if rig != 0 else int(rng.integers(1, len(rigs)))
    return out


def broadcast_camera_path(court: Court, frames: int, fps: float = 25.0,
                          size: tuple[int, int] = (1280, 720), seed: int = 0,
                          cuts: bool = True) -> CameraPath:
    """The sport's broadcast camera, frame by frame: the main camera following the play with
    smooth pan, tilt and zoom, and (``cuts``) occasional shots from other cameras.

    Parameters
    ----------
    court : Court
        The court model (its name picks the sport's rigs, see :func:`broadcast_rigs`).
    frames : int
        Number of frames (>= 1).
    fps : float
        Frame rate (> 0).
    size : (2,) tuple of int
        Image (width, height) in pixels; focal lengths scale with the width and the principal
        point is the image centre.
    seed : int
        Seed of every random choice.
    cuts : bool
        Cut to other cameras now and then (else the main camera throughout).
    """
    if frames < 1:
        raise ValueError(f"`frames` must be at least 1, got {frames}")
    if not fps > 0:
        raise ValueError(f"`fps` must be positive, got {fps}")
    w, h = size
    dt = 1.0 / fps
    rigs = broadcast_rigs(court, seed, size)
    play = play_path(court, frames, fps, seed)
    schedule = shot_schedule(rigs, frames, fps, seed, cuts)
    pp = np.array([w / 2, h / 2])
    f_lo, f_hi = MIN_FOCAL_PX_1280 * w / 1280, MAX_FOCAL_PX_1280 * w / 1280

    # every rig's operator runs all the time, so a cut back finds the camera where it would be
    views = []
    for k, rig in enumerate(rigs):
        rng = np.random.default_rng([seed, 404, k])
        mid, half = np.array(rig.aim_mid), np.array(rig.aim_half)
        target = mid + np.array(rig.follow) * (play - mid)
        target = np.clip(target, mid - half, mid + half)
        aim = _follow(target, rig.lag_s, dt)
        # zoom: a slow, smoothed OU in log view span; small pan/tilt jitter of the hand
        wander = _smooth(_ou(rng, frames, dt, 3.0, rng.normal()), 0.8, dt)
        zoom = 0.5 + 0.5 * np.tanh(0.8 * wander)
        lo, hi = np.log(rig.view_m[0]), np.log(rig.view_m[1])
        span = np.exp(lo + zoom * (hi - lo))
        jitter = 0.015 * np.stack([_ou(rng, frames, dt, 0.25, rng.normal()) for _ in range(3)], 1)
        views.append((aim, span, jitter))

    cameras, shot, names = [], np.zeros(frames, dtype=int), []
    for i in range(frames):
        k = int(schedule[i])
        if i > 0:
            shot[i] = shot[i - 1] + (schedule[i] != schedule[i - 1])
        rig = rigs[k]
        aim, span, jitter = views[k]
        C = np.array(rig.centre, dtype=float)
        target = np.array([aim[i, 0], aim[i, 1], 0.0])
        d = target - C
        pan = math.degrees(math.atan2(d[1], d[0])) + jitter[i, 0]
        tilt = math.degrees(math.atan2(math.hypot(d[0], d[1]), -d[2])) + jitter[i, 1]
        focal = float(np.clip(w * float(np.linalg.norm(d)) / span[i], f_lo, f_hi))
        cameras.append(Camera.from_angles(pan, tilt, rig.roll_deg + 2 * jitter[i, 2], C, focal,
                                          pp))
        names.append(rig.name)
    return CameraPath(cameras, shot, names, play, float(fps), (int(w), int(h)))
