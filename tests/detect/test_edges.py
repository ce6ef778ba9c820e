"""Court lines seen as the colour edges of the painted areas they bound (detect.edges)."""

from __future__ import annotations

import math

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from fivepoint_sports import load_court
from fivepoint_sports.detect.edges import colour_gradient, edge_evidence
from fivepoint_sports.detect.lines import detect_lines, painted_lines
from fivepoint_sports.detect.pixels import BRIGHT_LINES, EDGE_LINES
from fivepoint_sports.detect.ridge import line_evidence


def _painted_floor(angle_deg: float, shift: float) -> tuple[np.ndarray, np.ndarray, float]:
    """A 640 x 360 wood floor with a key painted another colour of the same lightness up to a
    straight edge (at ``angle_deg``, through the centre moved by ``shift`` px), no line
    painted on it: the frame, the edge's unit normal and its offset (n . x = c)."""
    h, w = 360, 640
    n = np.array([math.cos(math.radians(angle_deg)), math.sin(math.radians(angle_deg))])
    c = float(n @ [w / 2, h / 2]) + shift
    ys, xs = np.mgrid[0:h, 0:w]
    side = (xs * n[0] + ys * n[1] - c) > 0
    image = np.empty((h, w, 3), np.uint8)
    image[:] = (122, 172, 212)   # maple (BGR)
    image[side] = (60, 150, 225)  # an orange key of about the same grey level
    noise = np.random.default_rng(1).normal(0, 2.0, image.shape)
    return np.clip(image + noise, 0, 255).astype(np.uint8), n, c


def test_a_flat_frame_has_no_gradient() -> None:
    strength, normal = colour_gradient(np.full((40, 60, 3), 128, np.uint8))
    assert float(strength.max()) == 0.0
    assert normal.shape == (40, 60, 2)


@settings(max_examples=15, deadline=None)
@given(st.floats(0.0, 180.0), st.floats(-60.0, 60.0))
def test_edge_pixels_lie_on_the_painted_edge(angle_deg: float, shift: float) -> None:
    image, n, c = _painted_floor(angle_deg, shift)
    court = load_court("basketball")
    evidence = edge_evidence(image, court)
    assert evidence.polarity == EDGE_LINES
    ys, xs = np.nonzero(evidence.pixels & evidence.field)
    on = np.abs(xs * n[0] + ys * n[1] - c)
    assert len(xs) >= 200  # the edge, hundreds of pixels long, is found ...
    assert np.mean(on <= 1.0) >= 0.95  # ... on the edge, thinned to it
    normals = evidence.normal[ys, xs]
    assert np.median(np.abs(normals @ n)) > 0.99  # and across it
    # the ridges see the step's bright shoulder, but no painted line: it is brighter than
    # one side only
    ridges = line_evidence(image, court, polarity=BRIGHT_LINES)
    lines = detect_lines(ridges)
    assert lines and not painted_lines(lines, image, smoothed=ridges.gray)
    # the edge's own line is kept
    edge_lines = detect_lines(evidence)
    assert painted_lines(edge_lines, image, polarity=EDGE_LINES) == edge_lines
    assert abs(abs(edge_lines[0].normal @ n) - 1) < 1e-3
