"""One Levenberg-Marquardt loop for every camera refinement.

A problem says what its cost and its normal equations are at a state and how a step moves the
state (:class:`LeastSquaresProblem`); the loop owns the damping. It takes only steps that lower the
cost, so the result is never worse than the start. Marquardt's damping scales the normal
equations' diagonal: ``(J^T W J + lam diag(J^T W J)) delta = -J^T W r`` (Marquardt 1963; H&Z,
Sec. A6.2). An iteratively reweighted problem (Huber weights) recomputes its weights each time it
is linearised.

Reference: PoseLib's ``robust/optim/lm_impl.h`` has the same shape, one loop and a residual and
Jacobian accumulator per problem.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Generic, Protocol, TypeVar

import numpy as np

from ..errors import DegenerateConfigurationError

State = TypeVar("State")


class LeastSquaresProblem(Protocol[State]):
    """What the loop needs of a problem."""

    def start(self, state: State) -> tuple[float, np.ndarray, np.ndarray] | None:
        """The cost and the normal equations at the starting ``state`` (from one evaluation of
        the residuals: most calls take a few iterations, so a second would show); None where
        the state is not allowed."""

    def cost(self, state: State) -> float | None:
        """The cost at ``state``; None where the state is not allowed (a point behind the
        camera)."""

    def normal_equations(self, state: State) -> tuple[np.ndarray, np.ndarray]:
        """``J^T W J`` (k, k) and the gradient ``J^T W r`` (k,) at an allowed ``state`` (an
        iteratively reweighted problem takes its weights there)."""

    def step(self, state: State, delta: np.ndarray) -> State | None:
        """``state`` moved by ``delta`` (k,); None where that leaves the allowed states (a focal
        length that is not positive)."""


@dataclass(frozen=True)
class Damping:
    """How the loop damps: the first ``lam``, the largest tried before giving up on a step, the
    smallest it falls back to after a success (divided by 10 after each, multiplied by 10 after
    each failed try)."""

    initial: float
    max: float
    min: float


@dataclass(frozen=True)
class LMResult(Generic[State]):
    """Where the loop ended: the state, its cost and normal equations (for a covariance),
    the iterations taken, whether it converged and the starting cost."""

    state: State
    cost: float
    JtJ: np.ndarray
    iterations: int
    converged: bool
    initial_cost: float


def levenberg_marquardt(problem: LeastSquaresProblem[State], state: State, *,
                        damping: Damping, max_iterations: int, min_relative_drop: float = 0.0,
                        min_step_ratio: float = 0.0) -> LMResult[State]:
    """Minimise ``problem``'s cost from ``state``.

    Stops when no damping up to ``damping.max`` lowers the cost (converged), when an accepted
    step lowers it by less than ``min_relative_drop`` of itself, when the step's size in
    residual units (``sqrt(delta^T diag(JtJ) delta)``) is at most ``min_step_ratio`` times the
    new residual norm (both converged), or after ``max_iterations``. Raises
    :class:`.DegenerateConfigurationError` if the start itself is not allowed.
    """
    first = problem.start(state)
    if first is None:
        raise DegenerateConfigurationError("the starting camera has points behind it")
    cost, JtJ, g = first
    initial_cost = cost
    lam = damping.initial
    converged = False
    iteration = 0
    for iteration in range(1, max_iterations + 1):  # noqa: B007
        diag = np.maximum(JtJ.diagonal(), 1e-12)
        accepted, trial = None, None
        while lam < damping.max:
            A = JtJ.copy()
            A.flat[::len(diag) + 1] += lam * diag
            try:
                delta = np.linalg.solve(A, -g)
            except np.linalg.LinAlgError:
                lam *= 10.0
                continue
            moved = problem.step(state, delta)
            trial = None if moved is None else problem.cost(moved)
            if trial is not None and trial < cost:
                accepted = moved
                break
            lam *= 10.0
        if accepted is None or trial is None:
            converged = True
            break
        lam = max(lam / 10.0, damping.min)
        drop = (cost - trial) / max(cost, 1e-300)
        step_size = float(np.sqrt(diag @ (delta * delta)))
        state, cost = accepted, trial
        JtJ, g = problem.normal_equations(state)
        if drop < min_relative_drop or step_size <= min_step_ratio * (math.sqrt(cost) + 1e-9):
            converged = True
            break
    return LMResult(state, cost, JtJ, iteration, converged, initial_cost)
