"""Chen's five-point camera calibration, scalar and vectorised.

H.-T. Chen, "Geometry-Based Camera Calibration Using Five-Point Correspondences From a Single
Image", IEEE Transactions on Circuits and Systems for Video Technology, 2016 (Chen 2016).

Four court points A-D on the ground (Z = 0) and one point E above it give the camera in closed
form: the homography H of A-D gives the horizon and with it the roll (theta); the image line l2
through the principal point, perpendicular to the horizon, maps to the ground line L2 through P0
(the ground point on the optical axis) and P1, which passes under the camera and gives the pan
(omega); E's image mapped to the ground is Pe, and the line L3 from Pe through E's footprint E'
meets L2 at the camera footprint G'; similar triangles give the height, ``Tz = Z_E |PeG'|/|PeE'|``,
then ``tan phi = |G'P0| / Tz`` the tilt and least squares over the five points the focal length.
When E's image lies on l2, L2 and L3 coincide: the special case of Sec. IV uses the auxiliary
line l4, parallel to l2, whose ground line L4 meets L2 at K, the ground point seen along the
image's vertical at infinity; the optical axis is perpendicular to the image plane, so C sees K
and P0 at a right angle and ``|G'P0| |G'K| = Tz^2`` replaces the intersection.

The right-angle construction is exact for every E, not only on l2, and it does not depend on the
angle between L2 and L3, which makes the intersection ill-conditioned as E's image nears l2
(the near-special case). Both routes are therefore taken whenever L2 and L3 meet, and the camera
that reprojects the five points better is kept. On the paper's own simulation (Sec. VII-A) the
intersection alone reproduces the paper's figures (mean focal error 163 px at sigma = 3 px against
its 160.49), the choice of the two 118 px; ``fivepoint simulate`` prints both.

One implementation serves both entry points: every step works on tuples of components that are
Python floats (``solve_five_point``, a few tens of microseconds) or (N,) arrays
(``solve_five_point_batch``, vectorised over frames). The steps run in normalised coordinates
(pixels relative to the principal point over their RMS radius; metres relative to the centroid of
A-D over their RMS radius), which changes no angle.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..camera import Camera
from ..errors import DegenerateConfigurationError

#: |sin| of the angle between L2 and L3 below which they count as one line (the special case):
#: only the right-angle construction of Sec. IV is then tried.
PARALLEL_SIN = 1e-12
#: horizon farther from the principal point than this (in normalised units) counts as at infinity:
#: the camera looks straight down and the horizon gives no roll.
STRAIGHT_DOWN_HORIZON = 1e9
#: residual sum of squares (normalised image units, points at RMS radius 1) within which two
#: routes count as equally good: above the rounding of the closed-form residual (~1e-15), far
#: below any real pixel noise (1e-12 is ~1e-6 of the points' spread)
TIE_SS = 1e-12
#: the validator: a residual sum of squares above this (normalised image units: a tenth of the
#: points' RMS radius per point) means the points are inconsistent, not noisy
MAX_RESIDUAL_SS = 5 * 0.1**2
#: relative tolerances of the input checks
PLANE_RTOL = 1e-6
COLLINEAR_RTOL = 1e-9
COINCIDENT_RTOL = 1e-9

_NAMES = "ABCDE"
_TRIPLES = ((0, 1, 2), (0, 1, 3), (0, 2, 3), (1, 2, 3))


# -- arithmetic backends: Python floats (raise at once) or numpy arrays (flag the frame) ---------
class _ScalarOps:
    sqrt = staticmethod(math.sqrt)
    hypot = staticmethod(math.hypot)

    @staticmethod
    def fail(condition: bool, message: str, *args: Any) -> None:
        if condition:
            raise DegenerateConfigurationError(message.format(*args))

    @staticmethod
    def fail_any(conditions: list, messages: tuple[str, ...]) -> None:
        if any(conditions):
            raise DegenerateConfigurationError(messages[conditions.index(True)])

    @staticmethod
    def select(condition: bool, if_true: Callable[[], Any], if_false: Callable[[], Any]) -> Any:
        return if_true() if condition else if_false()

    smallest = staticmethod(min)

    @staticmethod
    def clamp0(x: float) -> float:
        return x if x > 0.0 else 0.0


class _BatchOps:
    hypot = staticmethod(np.hypot)

    def __init__(self, n: int) -> None:
        self.bad = np.zeros(n, dtype=bool)

    @staticmethod
    def sqrt(x: np.ndarray) -> np.ndarray:
        return np.sqrt(x)

    def fail(self, condition: Any, message: str, *args: Any) -> None:
        self.bad |= condition

    def fail_any(self, conditions: list, messages: tuple[str, ...]) -> None:
        for condition in conditions:
            self.bad |= condition

    @staticmethod
    def select(condition: Any, if_true: Callable[[], Any], if_false: Callable[[], Any]) -> Any:
        return _where(condition, if_true(), if_false())

    @staticmethod
    def smallest(values: list) -> np.ndarray:
        return np.minimum.reduce(values)

    @staticmethod
    def clamp0(x: np.ndarray) -> np.ndarray:
        return np.maximum(x, 0.0)


def _where(condition: Any, a: Any, b: Any) -> Any:
    if isinstance(a, tuple):
        return tuple(_where(condition, ai, bi) for ai, bi in zip(a, b))
    return np.where(condition, a, b)


# -- small vector algebra on component tuples ---------------------------------------------------
def _cross(a: tuple, b: tuple) -> tuple:
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def _dot(a: tuple, b: tuple) -> Any:
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def _matvec(M: tuple, v: tuple) -> tuple:
    return (_dot(M[0], v), _dot(M[1], v), _dot(M[2], v))


def _adjugate(M: tuple) -> tuple:
    """adj(M) = det(M) M^-1, rows from cross products of M's columns."""
    c0 = (M[0][0], M[1][0], M[2][0])
    c1 = (M[0][1], M[1][1], M[2][1])
    c2 = (M[0][2], M[1][2], M[2][2])
    return (_cross(c1, c2), _cross(c2, c0), _cross(c0, c1))


def _dehomogenise(p: tuple) -> tuple:
    return (p[0] / p[2], p[1] / p[2])


def _area2(p: tuple, q: tuple, r: tuple) -> Any:
    """Twice the signed area of the triangle p q r (2-D points)."""
    return (q[0] - p[0]) * (r[1] - p[1]) - (q[1] - p[1]) * (r[0] - p[0])


# -- the paper's steps ---------------------------------------------------------------------------
_CHECK_MESSAGES = (
    *(f"ground point {_NAMES[i]} is not on the court plane (Z = 0); rows 0-3 of `world_points` "
      "must be ground points A-D" for i in range(4)),
    "E (row 4 of `world_points`) lies on the court plane: the fifth point must be off the plane "
    "(Z != 0), e.g. a post top",
    *(f"image points E and {_NAMES[i]} coincide" for i in range(4)),
    *(f"ground points {_NAMES[i]}, {_NAMES[j]}, {_NAMES[k]} are collinear in the {kind}{how}: "
      "no homography; pick four points no three of which are on one line"
      for kind, how in (("court", ""), ("image", " (or two of them coincide)"))
      for i, j, k in _TRIPLES),
)


def barycentric_weights(p: tuple) -> tuple:
    """Twice the signed areas (p1 p2 p3), (p2 p0 p3), (p0 p1 p3) of four 2-D points: the weights
    of p3 in the triangle p0 p1 p2 (up to their sum, twice the area of p0 p1 p2)."""
    return (_area2(p[1], p[2], p[3]), _area2(p[2], p[0], p[3]), _area2(p[0], p[1], p[3]))


def check_configuration(x: tuple, X: tuple, lam: tuple, mu: tuple, ops: Any) -> None:
    """Refuse inputs that determine no camera (Chen 2016, Sec. III assumptions).

    ``x``, ``X``: the five normalised image and world points (RMS radius 1, so the tolerances are
    relative); ``lam``, ``mu``: :func:`barycentric_weights` of A-D in the court and the image.
    The four corner triangles of A-D have the areas |w0|, |w1|, |w2| and |w0 + w1 + w2|.
    """
    bad = [abs(X[0][2]) > PLANE_RTOL, abs(X[1][2]) > PLANE_RTOL, abs(X[2][2]) > PLANE_RTOL,
           abs(X[3][2]) > PLANE_RTOL, abs(X[4][2]) <= PLANE_RTOL]
    e0, e1 = x[4]
    bad.extend((e0 - p[0]) ** 2 + (e1 - p[1]) ** 2 <= COINCIDENT_RTOL**2 for p in x[:4])
    for w in (lam, mu):  # triangles (0 1 2), (0 1 3), (0 2 3), (1 2 3), as in _TRIPLES
        for area2 in (w[0] + w[1] + w[2], w[2], w[1], w[0]):
            bad.append(abs(area2) <= COLLINEAR_RTOL)
    ops.fail_any(bad, _CHECK_MESSAGES)


def homography_from_four(X: tuple, x: tuple, lam: tuple, mu: tuple, ops: Any) -> tuple:
    """H mapping ground points A-D to their images (Chen 2016, Sec. III-A).

    The normalised DLT has a unique exact solution for four points, computed here in closed form
    through the projective basis (H&Z, Sec. 2.3): with lambda_k, mu_k the barycentric weights of
    the fourth point in the world and image triangles, L_k the world line through the other two
    points and x_k the image points, ``H = sum_k mu_k lambda_(k+1) lambda_(k+2) x_k L_k^T``.
    The sign is fixed so that A-D map to w > 0 (in front of the camera).
    """
    P = [(p[0], p[1], 1.0) for p in X]
    p = [(q[0], q[1], 1.0) for q in x]
    rows = [[0.0, 0.0, 0.0], [0.0, 0.0, 0.0], [0.0, 0.0, 0.0]]
    for k in range(3):
        i, j = (k + 1) % 3, (k + 2) % 3
        line = _cross(P[i], P[j])
        alpha = mu[k] * lam[i] * lam[j]
        for r in range(3):
            a = alpha * p[k][r]
            row = rows[r]
            row[0] = row[0] + a * line[0]
            row[1] = row[1] + a * line[1]
            row[2] = row[2] + a * line[2]
    (h00, h01, h02), (h10, h11, h12), (h20, h21, h22) = rows
    norm = ops.sqrt(h00 * h00 + h01 * h01 + h02 * h02 + h10 * h10 + h11 * h11 + h12 * h12
                    + h20 * h20 + h21 * h21 + h22 * h22)
    w = [h20 * q[0] + h21 * q[1] + h22 for q in X]
    for i in range(1, 4):
        ops.fail(w[0] * w[i] <= 0,
                 "the ground points A-D straddle the horizon: some would be behind the camera")
    scale = ((w[0] > 0) * 2.0 - 1.0) / norm
    return ((h00 * scale, h01 * scale, h02 * scale), (h10 * scale, h11 * scale, h12 * scale),
            (h20 * scale, h21 * scale, h22 * scale))


def horizon_line(H: tuple) -> tuple:
    """l1, the vanishing line through H·(1,0,0) and H·(0,1,0) (Chen 2016, Sec. III-B).

    With H signed as above, l1 · x < 0 below the horizon.
    """
    return _cross((H[0][0], H[1][0], H[2][0]), (H[0][1], H[1][1], H[2][1]))


def roll_from_horizon(l1: tuple, ops: Any) -> tuple:
    """(cos theta, sin theta) of the horizon's angle from the image x axis towards y
    (Chen 2016, Sec. III-B). The horizon direction is (cos, sin); the image 'down' is (-sin, cos).
    """
    n = ops.hypot(l1[0], l1[1])
    return -l1[1] / n, l1[0] / n


def principal_axis_trace(H_inv: tuple, cos_t: Any, sin_t: Any, ops: Any) -> tuple:
    """P0, P1 and the unit direction of L2 from P1 to P0 (Chen 2016, Sec. III-C).

    l2 passes through the principal point p0 (the normalised origin), perpendicular to the
    horizon; p1 is one unit below p0 on l2. L2 = H^-1 l2 runs under the camera, so its direction
    away from the camera is the pan omega.
    """
    P0 = _dehomogenise((H_inv[0][2], H_inv[1][2], H_inv[2][2]))
    P1 = _dehomogenise(_matvec(H_inv, (-sin_t, cos_t, 1.0)))
    dx, dy = P0[0] - P1[0], P0[1] - P1[1]
    n = ops.hypot(dx, dy)
    return P0, P1, (dx / n, dy / n)


def parallax_point(H_inv: tuple, e: tuple, ops: Any) -> tuple:
    """Pe, the ground point on E's ray, H^-1 e (Chen 2016, Sec. III-D)."""
    p = _matvec(H_inv, (e[0], e[1], 1.0))
    ops.fail(abs(p[2]) <= 1e-12 * (abs(p[0]) + abs(p[1])),
             "E is imaged on the horizon (at the camera's height): its parallax gives no height")
    return _dehomogenise(p)


def camera_footprint(P0: tuple, d: tuple, Pe: tuple, E_foot: tuple, z_e: Any) -> tuple:
    """G' = L2 ∩ L3 and Tz = Z_E |PeG'| / |PeE'| (Chen 2016, Sec. III-D).

    Returns (g, Tz): G' = P0 + g d (g < 0: the camera is behind P0), Tz signed.
    """
    w = (E_foot[0] - Pe[0], E_foot[1] - Pe[1])
    g = ((Pe[0] - P0[0]) * w[1] - (Pe[1] - P0[1]) * w[0]) / (d[0] * w[1] - d[1] * w[0])
    G = (P0[0] + g * d[0], P0[1] + g * d[1])
    # similar triangles Pe-G'-C and Pe-E'-E, signed along L3
    tz = z_e * ((Pe[0] - G[0]) * -w[0] + (Pe[1] - G[1]) * -w[1]) / (w[0] ** 2 + w[1] ** 2)
    return g, tz


def auxiliary_point_K(H_inv: tuple, cos_t: Any, sin_t: Any, P0: tuple, d: tuple) -> Any:
    """Signed position along L2 (from P0) of K = L2 ∩ L4 (Chen 2016, Sec. IV).

    Every line l4 parallel to l2 (through the paper's P2, P3) meets l2 at the image point at
    infinity (-sin theta, cos theta, 0); its ground image K is where the ray along the image's
    vertical axis meets the ground, so K = H^-1 (-sin theta, cos theta, 0).
    """
    K = _dehomogenise(_matvec(H_inv, (-sin_t, cos_t, 0.0)))
    return (K[0] - P0[0]) * d[0] + (K[1] - P0[1]) * d[1]


def camera_footprint_special(k: Any, P0: tuple, d: tuple, Pe: tuple, E_foot: tuple, z_e: Any,
                             ops: Any) -> tuple:
    """The two candidate (g, Tz) of the special case (Chen 2016, Sec. IV, eqs. (20)-(24)).

    The optical axis is perpendicular to the image plane, so the camera sees K and P0 at a right
    angle and its footprint divides KP0 as ``(p - g)(g - k) = Tz^2`` (p = 0 at P0); similar
    triangles along L2 give ``Tz = rho (e - g)``, rho = Z_E / (e - e'), with e, e' the positions
    of Pe and E' projected on L2 (projection along L2's normal keeps the ratios on L3 as L3 passes
    through G'). Eliminating Tz: ``(1 + rho^2) g^2 - (k + 2 rho^2 e) g + rho^2 e^2 = 0``.
    """
    e = (Pe[0] - P0[0]) * d[0] + (Pe[1] - P0[1]) * d[1]
    e_foot = (E_foot[0] - P0[0]) * d[0] + (E_foot[1] - P0[1]) * d[1]
    rho = z_e / (e - e_foot)
    a = 1.0 + rho * rho
    b = k + 2.0 * rho * rho * e
    c = rho * rho * e * e
    root = ops.sqrt(ops.clamp0(b * b - 4.0 * a * c))
    g_plus, g_minus = (b + root) / (2.0 * a), (b - root) / (2.0 * a)
    return (g_plus, rho * (e - g_plus)), (g_minus, rho * (e - g_minus))


def rotation_from_trace(d: tuple, g: Any, tz: Any, cos_t: Any, sin_t: Any, ops: Any) -> tuple:
    """R = Rz(theta) R0(omega, phi), with tan phi = |G'P0| / Tz (Chen 2016, Sec. III-E).

    ``d`` = (cos omega, sin omega); G' = P0 + g d, so |G'P0| = -g.
    """
    r = ops.hypot(g, tz)
    sin_p, cos_p = -g / r, tz / r
    d0, d1 = d
    # rows of R0: x = (d1, -d0, 0), y = z × x = (-cos_p d0, -cos_p d1, -sin_p), z (the axis)
    y0, y1, y2 = -cos_p * d0, -cos_p * d1, -sin_p
    return (
        (cos_t * d1 - sin_t * y0, -cos_t * d0 - sin_t * y1, -sin_t * y2),
        (sin_t * d1 + cos_t * y0, -sin_t * d0 + cos_t * y1, cos_t * y2),
        (sin_p * d0, sin_p * d1, -cos_p),
    )


def focal_least_squares(R: tuple, C: tuple, X: tuple, x: tuple, ops: Any) -> tuple:
    """f minimising the reprojection error of the five points for fixed R, C (Chen 2016,
    Sec. III-E): f = sum(a·x) / sum(a·a) with a the normalised projections.

    Returns (f, residual sum of squares, smallest depth).
    """
    (r00, r01, r02), (r10, r11, r12), (r20, r21, r22) = R
    c0, c1, c2 = C
    num = den = obs = 0.0
    depths = []
    for (X0, X1, X2), (u, v) in zip(X, x):
        q0, q1, q2 = X0 - c0, X1 - c1, X2 - c2
        zc = r20 * q0 + r21 * q1 + r22 * q2
        a = (r00 * q0 + r01 * q1 + r02 * q2) / zc
        b = (r10 * q0 + r11 * q1 + r12 * q2) / zc
        num = num + a * u + b * v
        den = den + a * a + b * b
        obs = obs + u * u + v * v
        depths.append(zc)
    depth = ops.smallest(depths)
    return num / den, obs - num * num / den, depth


# -- the whole method ------------------------------------------------------------------------------
ROUTES = ("best", "intersection", "right_angle")


def _solve(x: tuple, X: tuple, ops: Any, route: str = "best") -> tuple:
    """Chen's method on normalised components ``x`` (5 of (u, v)) and ``X`` (5 of (X, Y, Z)),
    each a float or an (N,) array. Returns (f, R, C, route code) in normalised units; the code
    is 0.0 for the intersection (Sec. III-D), 1.0 the right angle (Sec. IV), 2.0 a camera
    looking straight down."""
    H_inv, l1, straight, Pe, w = _ground_steps(x, X, ops)
    f, R, C, ss, depth, code = ops.select(
        straight, lambda: _straight_down(H_inv, Pe, w, X, x, ops),
        lambda: _oblique(H_inv, l1, Pe, w, X, x, ops, route))
    _check_solution(f, C, ss, depth, ops)
    return f, R, C, code


def _ground_steps(x: tuple, X: tuple, ops: Any) -> tuple:
    """The steps every route shares (Chen 2016, Sec. III-A, III-B, III-D), after the input
    checks: (H^-1 (3 x 3), the horizon l1, whether it is at infinity, Pe, w = E' - Pe)."""
    lam, mu = barycentric_weights(X), barycentric_weights(x)
    check_configuration(x, X, lam, mu, ops)
    H = homography_from_four(X[:4], x[:4], lam, mu, ops)
    H_inv = _adjugate(H)
    l1 = horizon_line(H)
    ops.fail(l1[2] >= 0, "the principal point is not below the horizon: the camera must look "
                         "down at the court (tilt < 90 deg)")
    straight = ops.hypot(l1[0], l1[1]) * STRAIGHT_DOWN_HORIZON <= abs(l1[2])
    Pe = parallax_point(H_inv, x[4], ops)
    w = (X[4][0] - Pe[0], X[4][1] - Pe[1])
    ops.fail(ops.hypot(w[0], w[1]) <= 1e-12, "E shows no parallax (Pe = E'): the camera "
                                              "is straight above E")
    return H_inv, l1, straight, Pe, w


def _finish(trace: tuple, g: Any, tz: Any, X: tuple, x: tuple, ops: Any) -> tuple:
    """The camera of one footprint G' = P0 + g d at height ``tz`` (Chen 2016, Sec. III-E):
    R from the ``trace`` (cos theta, sin theta, P0, d), C, and f by least squares. Returns
    (f, R, C, residual sum of squares, smallest depth)."""
    cos_t, sin_t, P0, d = trace
    R = rotation_from_trace(d, g, tz, cos_t, sin_t, ops)
    C = (P0[0] + g * d[0], P0[1] + g * d[1], tz)
    f, ss, depth = focal_least_squares(R, C, X, x, ops)
    return f, R, C, ss, depth


def _oblique(H_inv: tuple, l1: tuple, Pe: tuple, w: tuple, X: tuple, x: tuple, ops: Any,
             route: str) -> tuple:
    """A camera that sees the horizon (Chen 2016, Sec. III-B to III-E): roll, the trace L2,
    then G' by the ``route`` asked for; "best" takes both routes where L2 and L3 meet, the
    right angle alone where they do not. Returns (f, R, C, ss, depth, route code)."""
    cos_t, sin_t = roll_from_horizon(l1, ops)
    P0, _, d = principal_axis_trace(H_inv, cos_t, sin_t, ops)
    trace = (cos_t, sin_t, P0, d)
    cross_dw = d[0] * w[1] - d[1] * w[0]
    intersects = abs(cross_dw) > PARALLEL_SIN * ops.hypot(w[0], w[1])
    if route == "intersection":
        ops.fail(_negate(intersects),
                 "L2 and L3 are parallel (E's image is on l2): the intersection route "
                 "cannot place G'; use route='best'")
        return _intersection(trace, Pe, X, x, ops)
    if route == "right_angle":
        return _right_angle(trace, H_inv, Pe, X, x, ops)
    return ops.select(intersects, lambda: _both_routes(trace, H_inv, Pe, X, x, ops),
                      lambda: _right_angle(trace, H_inv, Pe, X, x, ops))


def _intersection(trace: tuple, Pe: tuple, X: tuple, x: tuple, ops: Any) -> tuple:
    """The camera with G' = L2 ∩ L3 (Chen 2016, Sec. III-D): (f, R, C, ss, depth, 0.0)."""
    _, _, P0, d = trace
    g, tz = camera_footprint(P0, d, Pe, (X[4][0], X[4][1]), X[4][2])
    return (*_finish(trace, g, tz, X, x, ops), 0.0)


def _right_angle(trace: tuple, H_inv: tuple, Pe: tuple, X: tuple, x: tuple, ops: Any
                 ) -> tuple:
    """The camera with G' from the right angle at C (Chen 2016, Sec. IV): of the two roots,
    the one admissible (K < G' < P0, the camera above the ground), or the better fit of the
    two when both or neither are. Returns (f, R, C, ss, depth, 1.0)."""
    cos_t, sin_t, P0, d = trace
    k = auxiliary_point_K(H_inv, cos_t, sin_t, P0, d)
    first, second = camera_footprint_special(k, P0, d, Pe, (X[4][0], X[4][1]), X[4][2], ops)
    ok_first = (k < first[0]) & (first[0] < 0.0) & (first[1] > 0.0)
    ok_second = (k < second[0]) & (second[0] < 0.0) & (second[1] > 0.0)
    return (*ops.select(ok_first ^ ok_second,
                        lambda: _finish(trace, *ops.select(ok_first, lambda: first,
                                                           lambda: second), X, x, ops),
                        lambda: _better_root(trace, first, second, X, x, ops)), 1.0)


def _better_root(trace: tuple, first: tuple, second: tuple, X: tuple, x: tuple, ops: Any
                 ) -> tuple:
    """Of the cameras of the two (g, Tz) roots, the one that reprojects the points better
    (:func:`_valid_score`; ties to the first): (f, R, C, ss, depth)."""
    a = _finish(trace, *first, X, x, ops)
    b = _finish(trace, *second, X, x, ops)
    return ops.select(_valid_score(a) <= _valid_score(b), lambda: a, lambda: b)


def _both_routes(trace: tuple, H_inv: tuple, Pe: tuple, X: tuple, x: tuple, ops: Any
                 ) -> tuple:
    """The better of :func:`_intersection` and :func:`_right_angle`: (f, R, C, ss, depth,
    route code). On exact data both residuals are rounding noise: ties (within
    :data:`TIE_SS`) go to the right angle, which does not degrade as L3 turns towards L2."""
    general = _intersection(trace, Pe, X, x, ops)
    special = _right_angle(trace, H_inv, Pe, X, x, ops)
    better = _valid_score(general[:5]) + TIE_SS < _valid_score(special[:5])
    return ops.select(better, lambda: general, lambda: special)


def _straight_down(H_inv: tuple, Pe: tuple, w: tuple, X: tuple, x: tuple, ops: Any) -> tuple:
    """The camera when the horizon is at infinity: G' = P0, the pan from the ground direction
    of the image x axis, roll 0, Tz from the similar triangles along L3. Returns (f, R, C,
    ss, depth, 2.0)."""
    P0 = _dehomogenise((H_inv[0][2], H_inv[1][2], H_inv[2][2]))
    Q = _dehomogenise((H_inv[0][0] + H_inv[0][2], H_inv[1][0] + H_inv[1][2],
                       H_inv[2][0] + H_inv[2][2]))
    qx, qy = Q[0] - P0[0], Q[1] - P0[1]
    n = ops.hypot(qx, qy)
    d = (-qy / n, qx / n)
    g0 = 0.0 * qx
    tz = X[4][2] * ((Pe[0] - P0[0]) * -w[0] + (Pe[1] - P0[1]) * -w[1]) / (w[0] ** 2 + w[1] ** 2)
    return (*_finish((1.0 + g0, g0, P0, d), g0, tz, X, x, ops), 2.0)


def _check_solution(f: Any, C: tuple, ss: Any, depth: Any, ops: Any) -> None:
    """Refuse a solution with the camera below the ground, a point behind it, a non-positive
    focal length or a residual beyond :data:`MAX_RESIDUAL_SS` (the validator)."""
    ops.fail(not_positive(C[2]), "the solution puts the camera below the ground (Tz <= 0): "
                                 "check that E's height and image point belong together")
    ops.fail(not_positive(depth), "the solution puts a point behind the camera: the "
                                  "correspondences are inconsistent")
    ops.fail(not_positive(f), "the focal length came out non-positive: the correspondences "
                              "are inconsistent")
    ops.fail(not_positive(MAX_RESIDUAL_SS - ss),
             "no camera reprojects the five points (residual beyond a tenth of their spread): "
             "the correspondences are inconsistent, e.g. a point matched to the wrong place")


def not_positive(v: Any) -> Any:
    """True where v <= 0 or v is NaN."""
    return ~(np.asarray(v) > 0) if isinstance(v, np.ndarray) else not v > 0


def _negate(condition: Any) -> Any:
    """Logical not of a bool or a boolean array."""
    return ~condition if isinstance(condition, np.ndarray) else not condition


def _valid_score(candidate: tuple) -> Any:
    """Residual of a finished candidate, +inf where it puts the camera under ground or points
    behind it."""
    f, _, C, ss, depth = candidate
    valid = (C[2] > 0) & (depth > 0) & (f > 0)
    if isinstance(valid, np.ndarray):
        return np.where(valid, ss, np.inf)
    return ss if valid else math.inf


# -- public entry points --------------------------------------------------------------------------
def _check_arrays(image_points: Any, world_points: Any, principal_point: Any,
                  batch: bool) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    x = np.asarray(image_points, dtype=float)
    X = np.asarray(world_points, dtype=float)
    pp = np.asarray(principal_point, dtype=float)
    want_x = "(N, 5, 2)" if batch else "(5, 2)"
    if x.shape[-2:] != (5, 2) or x.ndim != (3 if batch else 2):
        raise DegenerateConfigurationError(
            f"`image_points` must have shape {want_x} (A, B, C, D on the ground, then E), got "
            f"{x.shape}")
    if X.shape[-2:] != (5, 3) or X.ndim not in ((2, 3) if batch else (2,)):
        raise DegenerateConfigurationError(
            f"`world_points` must have shape (5, 3){' or (N, 5, 3)' if batch else ''}, got "
            f"{X.shape}")
    if pp.shape[-1:] != (2,) or pp.ndim > (2 if batch else 1):
        raise DegenerateConfigurationError(
            f"`principal_point` must have shape (2,){' or (N, 2)' if batch else ''}, got "
            f"{pp.shape}")
    return x, X, pp


def _normalise_scalar(x: list, X: list, pp: list) -> tuple:
    """Normalised image and world points of one frame (pure Python: this is the hot path)."""
    cx, cy = pp
    xc = [(u - cx, v - cy) for u, v in x]
    s = math.sqrt(math.fsum([a * a + b * b for a, b in xc]) / 5.0)
    (a0, a1, _), (b0, b1, _), (c0, c1, _), (d0, d1, _) = X[:4]
    mx, my = (a0 + b0 + c0 + d0) / 4.0, (a1 + b1 + c1 + d1) / 4.0
    S = math.sqrt(((a0 - mx) ** 2 + (a1 - my) ** 2 + (b0 - mx) ** 2 + (b1 - my) ** 2
                   + (c0 - mx) ** 2 + (c1 - my) ** 2 + (d0 - mx) ** 2 + (d1 - my) ** 2) / 4.0)
    inv_s, inv_S = 1.0 / s, 1.0 / S
    xn = tuple((a * inv_s, b * inv_s) for a, b in xc)
    Xn = tuple(((p[0] - mx) * inv_S, (p[1] - my) * inv_S, p[2] * inv_S) for p in X)
    return xn, Xn, s, S, (mx, my)


def _normalise(x: np.ndarray, X: np.ndarray, pp: np.ndarray) -> tuple:
    """Normalised image and world points of N frames (arrays, last axis components) and their
    scales; the same transform as :func:`_normalise_scalar`."""
    xc = x - pp[..., None, :]
    s = np.sqrt(np.mean(np.sum(xc**2, axis=-1), axis=-1))
    centroid = X[..., :4, :2].mean(axis=-2)
    S = np.sqrt(np.mean(np.sum((X[..., :4, :2] - centroid[..., None, :]) ** 2, axis=-1), axis=-1))
    xn = xc / s[..., None, None]
    shift = np.concatenate([centroid, np.zeros(centroid.shape[:-1] + (1,))], axis=-1)
    Xn = (X - shift[..., None, :]) / S[..., None, None]
    return xn, Xn, s, S, shift


def _check_route(route: str) -> None:
    if route not in ROUTES:
        raise ValueError(f"`route` must be one of {', '.join(ROUTES)}, got {route!r}")


def solve_five_point(image_points: Any, world_points: Any, principal_point: Any,
                     route: str = "best") -> Camera:
    """Camera from four ground points and one off-plane point (Chen 2016).

    Parameters
    ----------
    image_points : (5, 2) array_like
        Pixels of A, B, C, D (ground) and E (off the plane), origin at the image's top-left corner.
    world_points : (5, 3) array_like
        Court metres; rows 0-3 on Z = 0, row 4 with Z != 0.
    principal_point : (2,) array_like
        (cx, cy) in pixels, usually the image centre.
    route : {"best", "intersection", "right_angle"}
        How G' is found: both ways and the better fit (default), or only L2 ∩ L3 (the paper's
        Sec. III), or only the right-angle construction (Sec. IV).

    Returns
    -------
    Camera
        The exact camera for exact data (unique: Chen 2016, Sec. III).

    Raises
    ------
    DegenerateConfigurationError
        With a message saying which condition fails (collinear points, E on the plane, a camera
        that would stand below the ground, ...).
    """
    _check_route(route)
    x, X, pp = _check_arrays(image_points, world_points, principal_point, batch=False)
    xl, Xl, ppl = x.tolist(), X.tolist(), pp.tolist()
    if not math.isfinite(sum(map(sum, xl)) + sum(map(sum, Xl)) + ppl[0] + ppl[1]):
        for name, arr in (("image_points", x), ("world_points", X), ("principal_point", pp)):
            if not np.isfinite(arr).all():  # NaN and inf survive a sum; find which input
                raise DegenerateConfigurationError(f"`{name}` contains NaN or infinite values")
    try:
        xs, Xs, s, S, (mx, my) = _normalise_scalar(xl, Xl, ppl)
        f, R, C, _ = _solve(xs, Xs, _ScalarOps, route)
    except (ZeroDivisionError, ValueError) as exc:
        if isinstance(exc, DegenerateConfigurationError):
            raise
        raise DegenerateConfigurationError(
            f"numerically degenerate configuration ({exc}): the points are (nearly) in a "
            "special position") from None
    return Camera.trusted(f * s, np.array(R), np.array((C[0] * S + mx, C[1] * S + my, C[2] * S)),
                          pp)


@dataclass(frozen=True)
class CameraBatch:
    """Cameras of N frames from :func:`solve_five_point_batch`; rows where ``ok`` is False
    hold NaN."""

    focal_px: np.ndarray  # (N,)
    R: np.ndarray  # (N, 3, 3)
    centre: np.ndarray  # (N, 3)
    principal_point: np.ndarray  # (N, 2)
    ok: np.ndarray  # (N,) bool

    def __len__(self) -> int:
        return len(self.focal_px)

    def __getitem__(self, i: int) -> Camera:
        if not self.ok[i]:
            raise DegenerateConfigurationError(
                f"frame {i} has no solution (batch.ok[{i}] is False)")
        return Camera(self.focal_px[i], self.R[i], self.centre[i], self.principal_point[i])


def solve_five_point_batch(image_points: Any, world_points: Any, principal_point: Any,
                           route: str = "best") -> CameraBatch:
    """:func:`solve_five_point` vectorised over N frames.

    Parameters
    ----------
    image_points : (N, 5, 2) array_like
    world_points : (5, 3) or (N, 5, 3) array_like
    principal_point : (2,) or (N, 2) array_like
    route : as in :func:`solve_five_point`

    Degenerate frames get ``ok = False`` (and NaN) instead of an exception.
    """
    _check_route(route)
    x, X, pp = _check_arrays(image_points, world_points, principal_point, batch=True)
    n = len(x)
    X = np.broadcast_to(X, (n, 5, 3))
    pp = np.broadcast_to(pp, (n, 2))
    finite = (np.isfinite(x).all(axis=(1, 2)) & np.isfinite(X).all(axis=(1, 2))
              & np.isfinite(pp).all(axis=1))
    with np.errstate(all="ignore"):
        xn, Xn, s, S, shift = _normalise(x, X, pp)
        xs = tuple((xn[:, i, 0], xn[:, i, 1]) for i in range(5))
        Xs = tuple((Xn[:, i, 0], Xn[:, i, 1], Xn[:, i, 2]) for i in range(5))
        ops = _BatchOps(n)
        f, R, C, _ = _solve(xs, Xs, ops, route)
        R = np.stack([np.stack(row, axis=-1) for row in R], axis=-2)
        C = np.stack(C, axis=-1) * S[:, None] + shift
        f = f * s
    ok = finite & ~ops.bad & np.isfinite(f) & np.isfinite(C).all(axis=1)
    f = np.where(ok, f, np.nan)
    R = np.where(ok[:, None, None], R, np.nan)
    C = np.where(ok[:, None], C, np.nan)
    return CameraBatch(f, R, C, np.array(pp), ok)
