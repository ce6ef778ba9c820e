"""The simulation of Chen (2016), Sec. VII-A: accuracy of 5P-calib and 3D-calib under noise.

The paper's Table II camera stands at T = (200, 300, 180) cm with omega = 45, phi = 65,
theta = -5 deg, images 1600 x 900 at f = 1200 px, and looks at a 100 cm square ABCD with E 100 cm
above A; 3D-calib uses the eight corners of the 100 cm cube on ABCD. The paper's omega measures
L2 from P0 back towards the camera; in our convention (the azimuth of the optical axis' ground
trace) the same camera has pan = 45 - 180 = -135 deg, so that it sees the square.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..camera import Camera, angle_difference_deg
from ..errors import DegenerateConfigurationError
from ..solve.five_point import solve_five_point_batch
from ..solve.from_points import camera_from_dlt3d
from ..solve.refine import refine

IMAGE_SIZE = (1600, 900)
SIGMAS = (0.0, 0.5, 1.0, 1.5, 2.0, 2.5, 3.0)
METHODS = ("5P-calib", "5P-calib+BA", "5P-calib L2∩L3", "3D-calib", "3D-calib+BA")
COLUMNS = ("dTx_cm", "dTy_cm", "dTz_cm", "dpan_deg", "dtilt_deg", "droll_deg", "df_px")
#: the paper's figures at sigma = 3 px (Sec. VII-A): rotation errors below 2 deg without BA and
#: below 1 deg with it, position within 6 % of the distance, focal 160.49 / 64.34 px.
PAPER_SIGMA3 = {
    "5P-calib": {"rotation_deg": 2.0, "position_frac": 0.06, "df_px": 160.49},
    "5P-calib L2∩L3": {"rotation_deg": 2.0, "position_frac": 0.06, "df_px": 160.49},
    "5P-calib+BA": {"rotation_deg": 1.0, "position_frac": 0.06, "df_px": 64.34},
}


def paper_camera() -> Camera:
    """Table II camera, in court metres."""
    return Camera.from_angles(-135.0, 65.0, -5.0, [2.0, 3.0, 1.8], 1200.0,
                              [IMAGE_SIZE[0] / 2, IMAGE_SIZE[1] / 2])


def paper_points() -> tuple[np.ndarray, np.ndarray]:
    """(5, 3) A, B, C, D, E and (8, 3) cube corners, metres."""
    square = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]], dtype=float)
    five = np.vstack([square, [0.0, 0.0, 1.0]])
    cube = np.vstack([square, square + [0, 0, 1.0]])
    return five, cube


@dataclass(frozen=True)
class ErrorRow:
    """Mean absolute errors of one method at one noise level over the trials that succeeded."""

    method: str
    sigma: float
    errors: dict[str, float]
    failures: int
    trials: int


def camera_errors(est: Camera, truth: Camera) -> np.ndarray:
    """|dTx|, |dTy|, |dTz| (cm), |dpan|, |dtilt|, |droll| (deg), |df| (px)."""
    dT = np.abs(est.centre - truth.centre) * 100.0
    da = np.abs(angle_difference_deg(est.angles_deg, truth.angles_deg))
    return np.concatenate([dT, da, [abs(est.focal_px - truth.focal_px)]])


def _mean_row(method: str, sigma: float, errs: list[np.ndarray], failures: int,
              trials: int) -> ErrorRow:
    mean = np.mean(errs, axis=0) if errs else np.full(len(COLUMNS), np.nan)
    return ErrorRow(method, sigma, dict(zip(COLUMNS, mean.tolist())), failures, trials)


def run_noise_study(trials: int = 1000, seed: int = 0, sigmas: tuple[float, ...] = SIGMAS,
                    noisy_points: tuple[int, ...] | None = None) -> list[ErrorRow]:
    """Fig. 17: Gaussian noise of each sigma on every image point; mean absolute errors.

    ``noisy_points`` restricts the noise to those of A-E (Fig. 18 uses one at a time); 3D-calib
    then adds the noise to the same cube corners.
    """
    rng = np.random.default_rng(seed)
    truth = paper_camera()
    five, cube = paper_points()
    x5, x8 = truth.project(five), truth.project(cube)
    mask5 = np.ones(5, bool) if noisy_points is None else np.isin(np.arange(5), noisy_points)
    mask8 = np.ones(8, bool) if noisy_points is None else np.isin(np.arange(8), noisy_points)
    rows: list[ErrorRow] = []
    for sigma in sigmas:
        n5 = x5 + rng.normal(0.0, sigma, (trials, 5, 2)) * mask5[None, :, None]
        n8 = x8 + rng.normal(0.0, sigma, (trials, 8, 2)) * mask8[None, :, None]
        batch = solve_five_point_batch(n5, five, truth.principal_point)
        # the paper's own route, G' = L2 ∩ L3 alone, for comparison with its figures
        paper_route = solve_five_point_batch(n5, five, truth.principal_point,
                                             route="intersection")
        errs: dict[str, list[np.ndarray]] = {m: [] for m in METHODS}
        fails = dict.fromkeys(METHODS, 0)
        for i in range(trials):
            if batch.ok[i]:
                cam5 = batch[i]
                errs["5P-calib"].append(camera_errors(cam5, truth))
                errs["5P-calib+BA"].append(camera_errors(refine(cam5, n5[i], five), truth))
            else:
                fails["5P-calib"] += 1
                fails["5P-calib+BA"] += 1
            if paper_route.ok[i]:
                errs["5P-calib L2∩L3"].append(camera_errors(paper_route[i], truth))
            else:
                fails["5P-calib L2∩L3"] += 1
            try:
                cam3 = camera_from_dlt3d(n8[i], cube, truth.principal_point)[0]
                errs["3D-calib"].append(camera_errors(cam3, truth))
                errs["3D-calib+BA"].append(camera_errors(refine(cam3, n8[i], cube), truth))
            except (DegenerateConfigurationError, ValueError, np.linalg.LinAlgError):
                fails["3D-calib"] += 1
                fails["3D-calib+BA"] += 1
        rows.extend(_mean_row(m, sigma, errs[m], fails[m], trials) for m in METHODS)
    return rows


def compare_with_paper(rows: list[ErrorRow]) -> list[tuple[str, str, float, float, bool]]:
    """(method, quantity, ours, paper's bound, ours <= paper) at sigma = 3 px."""
    distance = float(np.linalg.norm(paper_camera().centre - [0.5, 0.5, 0.0])) * 100.0  # cm
    out = []
    for row in rows:
        if row.sigma != 3.0 or row.method not in PAPER_SIGMA3:
            continue
        ref = PAPER_SIGMA3[row.method]
        e = row.errors
        rot = max(e["dpan_deg"], e["dtilt_deg"], e["droll_deg"])
        pos = float(np.linalg.norm([e["dTx_cm"], e["dTy_cm"], e["dTz_cm"]])) / distance
        out.append((row.method, "max rotation error (deg)", rot, ref["rotation_deg"],
                    rot <= ref["rotation_deg"]))
        out.append((row.method, "position error / distance", pos, ref["position_frac"],
                    pos <= ref["position_frac"]))
        out.append((row.method, "focal error (px)", e["df_px"], ref["df_px"],
                    e["df_px"] <= ref["df_px"]))
    return out


def plot_curves(rows: list[ErrorRow], path: str, title: str = "Chen 2016, Fig. 17") -> None:
    """Fig. 17-style curves: one panel per error, one line per method (needs matplotlib)."""
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError as exc:  # pragma: no cover - optional extra
        raise RuntimeError("plotting needs matplotlib: pip install -e '.[plot]'") from exc
    fig, axes = plt.subplots(2, 4, figsize=(16, 7))
    for ax, col in zip(axes.flat, COLUMNS):
        for method in dict.fromkeys(r.method for r in rows):
            pts = [(r.sigma, r.errors[col]) for r in rows if r.method == method]
            ax.plot(*zip(*pts), marker="o", label=method)
        ax.set_title(col)
        ax.set_xlabel("noise sigma (px)")
        ax.grid(alpha=0.3)
    axes.flat[-1].axis("off")
    axes.flat[0].legend()
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)
