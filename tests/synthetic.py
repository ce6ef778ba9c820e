"""Small synthetic broadcast frames for detector tests: a court's lines drawn with a known
camera on a surface colour, with noise and optional occluders. The project's renderer makes
the realistic ones; these isolate one thing at a time."""

from __future__ import annotations

import cv2
import numpy as np

from fivepoint_sports.camera import Camera
from fivepoint_sports.courts.model import Court
from fivepoint_sports.detect.ellipses import detect_ellipses
from fivepoint_sports.detect.lines import detect_lines
from fivepoint_sports.detect.ridge import line_evidence
from fivepoint_sports.detect.vanishing import court_families
from fivepoint_sports.register.model import circle_chords, model_lines
from fivepoint_sports.register.search import Registration, register_court


def draw_frame(court: Court, camera: Camera, size: tuple[int, int] = (1280, 720),
               surface: tuple[int, int, int] = (60, 120, 70), line_px: int = 3,
               noise: float = 4.0, seed: int = 0, occluders: int = 0) -> np.ndarray:
    """BGR frame: surround, playing surface, anti-aliased lines, Gaussian noise, and
    ``occluders`` dark ellipses ('players') at random places."""
    w, h = size
    rng = np.random.default_rng(seed)
    img = np.zeros((h, w, 3), np.float32)
    img[:] = (40, 45, 50)  # stands
    # the ground plane below the horizon, in the surface colour
    ground = np.array([[x, y, 0.0] for x in np.linspace(-3, 3, 61) * court.length
                       for y in np.linspace(-3, 3, 61) * court.width])
    uv = camera.project(ground)
    ok = np.isfinite(uv).all(axis=1)
    if ok.sum() >= 3:
        hull = cv2.convexHull(np.clip(uv[ok], -4 * w, 4 * w).astype(np.float32))
        cv2.fillConvexPoly(img, hull.astype(np.int32), tuple(float(c) for c in surface))
    for poly in court.polylines(0.1):
        p = camera.project(poly)
        good = np.isfinite(p).all(axis=1)
        for a, b, ga, gb in zip(p[:-1], p[1:], good[:-1], good[1:]):
            if ga and gb and np.abs(np.r_[a, b]).max() < 8 * w:
                cv2.line(img, tuple(np.round(a * 8).astype(int)),
                         tuple(np.round(b * 8).astype(int)), (235, 235, 235), line_px,
                         cv2.LINE_AA, shift=3)
    for _ in range(occluders):
        c = (int(rng.uniform(0, w)), int(rng.uniform(0.3 * h, h)))
        ax = (int(rng.uniform(8, 25)), int(rng.uniform(25, 60)))
        cv2.ellipse(img, c, ax, 0, 0, 360, tuple(float(v) for v in rng.uniform(20, 200, 3)), -1)
    img += rng.normal(0, noise, img.shape)
    return np.clip(img, 0, 255).astype(np.uint8)


def court_candidates(image: np.ndarray, court: Court) -> list[Registration]:
    """The candidate cameras ``register_court`` finds in a frame, from its line evidence, lines,
    their families and the court's first ellipse (when it has a circle), as the pipeline's first
    registration makes them."""
    evidence = line_evidence(image, court)
    lines = detect_lines(evidence)
    families = court_families(lines, evidence, image)
    model = model_lines(court)
    ellipses = detect_ellipses(evidence, lines, 1) if circle_chords(court, model) else []
    h, w = image.shape[:2]
    return register_court(evidence, families, court, np.array([w / 2.0, h / 2.0]), model,
                          ellipses=ellipses)
