"""The one Levenberg-Marquardt loop, on a problem of its own: y = a exp(b t)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from fivepoint_sports import DegenerateConfigurationError
from fivepoint_sports.solve.lm import Damping, levenberg_marquardt

DAMPING = Damping(1e-3, 1e12, 1e-9)


@dataclass
class Exponential:
    """Least squares of y = a exp(b t) over (t, y); states with b above ``max_b`` are not
    allowed, nor (to test the start) any state while ``forbid`` is set."""

    t: np.ndarray
    y: np.ndarray
    max_b: float = np.inf
    forbid: bool = False

    def start(self, state: np.ndarray) -> tuple[float, np.ndarray, np.ndarray] | None:
        cost = self.cost(state)
        return None if cost is None else (cost, *self.normal_equations(state))

    def cost(self, state: np.ndarray) -> float | None:
        a, b = state
        if self.forbid or b > self.max_b:
            return None
        r = a * np.exp(b * self.t) - self.y
        return float(r @ r)

    def normal_equations(self, state: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        a, b = state
        e = np.exp(b * self.t)
        r = a * e - self.y
        J = np.stack([e, a * self.t * e], axis=1)
        return J.T @ J, J.T @ r

    def step(self, state: np.ndarray, delta: np.ndarray) -> np.ndarray | None:
        moved = state + delta
        return None if moved[1] > self.max_b else moved


T = np.linspace(0.0, 2.0, 12)


@settings(max_examples=40, deadline=None)
@given(st.floats(0.5, 3.0), st.floats(-1.5, 1.5))
def test_exact_data_is_fitted_exactly(a: float, b: float) -> None:
    problem = Exponential(T, a * np.exp(b * T))
    fit = levenberg_marquardt(problem, np.array([1.0, 0.0]), damping=DAMPING,
                              max_iterations=200, min_relative_drop=1e-14)
    assert fit.converged and fit.cost < 1e-16 * max(1.0, fit.initial_cost)
    assert np.allclose(fit.state, [a, b], rtol=1e-6, atol=1e-8)
    assert fit.JtJ.shape == (2, 2)


def test_noisy_data_never_ends_worse_than_it_starts() -> None:
    rng = np.random.default_rng(3)
    y = 2.0 * np.exp(0.7 * T) + rng.normal(0, 0.05, T.size)
    for start in ([1.0, 0.0], [5.0, -1.0], [0.1, 2.0]):
        problem = Exponential(T, y)
        fit = levenberg_marquardt(problem, np.array(start), damping=DAMPING, max_iterations=100)
        assert fit.cost <= fit.initial_cost
        assert abs(fit.state[1] - 0.7) < 0.05  # within the noise of the least-squares answer


def test_a_step_out_of_the_allowed_states_is_never_taken() -> None:
    # the answer (b = 0.7) lies beyond the allowed b <= 0.5: the loop stops at the boundary's
    # side, every state it took allowed
    problem = Exponential(T, 2.0 * np.exp(0.7 * T), max_b=0.5)
    fit = levenberg_marquardt(problem, np.array([1.0, 0.0]), damping=DAMPING, max_iterations=100)
    assert fit.state[1] <= 0.5 and fit.cost < fit.initial_cost


def test_the_start_must_be_allowed_and_no_iteration_returns_it() -> None:
    with pytest.raises(DegenerateConfigurationError, match="starting camera"):
        levenberg_marquardt(Exponential(T, T, forbid=True), np.array([1.0, 0.0]),
                            damping=DAMPING, max_iterations=10)
    start = np.array([1.0, 0.0])
    fit = levenberg_marquardt(Exponential(T, 2.0 * np.exp(T)), start, damping=DAMPING,
                              max_iterations=0)
    assert fit.state is start and fit.iterations == 0 and not fit.converged
    assert fit.cost == fit.initial_cost


@pytest.mark.parametrize("criterion", [
    {"min_relative_drop": 0.5},  # stop once a step gains less than half the cost
    {"min_step_ratio": 1e3},     # stop once a step is small against the residual
])
def test_the_stopping_rules_end_early(criterion: dict[str, float]) -> None:
    full = levenberg_marquardt(Exponential(T, 2.0 * np.exp(0.7 * T)), np.array([1.0, 0.0]),
                               damping=DAMPING, max_iterations=200)
    early = levenberg_marquardt(Exponential(T, 2.0 * np.exp(0.7 * T)), np.array([1.0, 0.0]),
                                damping=DAMPING, max_iterations=200, **criterion)
    assert early.converged and early.iterations < full.iterations
    assert early.cost < early.initial_cost
