"""The paper's simulation (Chen 2016, Sec. VII-A) runs and reproduces its accuracy."""

from __future__ import annotations

import pytest

from fivepoint_sports.lab.paper_simulation import PAPER_SIGMA3, compare_with_paper, run_noise_study


def test_zero_noise_is_exact_for_every_method() -> None:
    rows = run_noise_study(trials=5, seed=0, sigmas=(0.0,))
    for row in rows:
        assert row.failures == 0
        assert max(row.errors.values()) < 1e-6, row.method


def test_at_three_pixels_we_match_the_paper() -> None:
    rows = run_noise_study(trials=400, seed=1, sigmas=(3.0,))
    by_method = {r.method: r for r in rows}
    # the closed form and the refinement against the paper's focal figures
    assert by_method["5P-calib"].errors["df_px"] <= PAPER_SIGMA3["5P-calib"]["df_px"]
    assert by_method["5P-calib+BA"].errors["df_px"] <= PAPER_SIGMA3["5P-calib+BA"]["df_px"] * 1.05
    for method, quantity, ours, paper, _ in compare_with_paper(rows):
        if quantity.startswith("max rotation"):
            assert ours <= paper, method
    # bundle adjustment helps every error
    for key, value in by_method["5P-calib+BA"].errors.items():
        assert value < by_method["5P-calib"].errors[key], key


def test_one_noisy_point() -> None:
    rows = run_noise_study(trials=50, seed=2, sigmas=(2.0,), noisy_points=(4,))
    five = {r.method: r for r in rows}["5P-calib"]
    assert five.errors["df_px"] > 0 and five.failures == 0


@pytest.mark.parametrize("sigma", [0.5])
def test_errors_grow_with_noise(sigma: float) -> None:
    low = {r.method: r for r in run_noise_study(trials=100, seed=3, sigmas=(sigma,))}
    high = {r.method: r for r in run_noise_study(trials=100, seed=3, sigmas=(4 * sigma,))}
    for method in low:
        assert high[method].errors["df_px"] > low[method].errors["df_px"]
