r"""Implicit generalised-alpha step with Newton on the small dense system, with sub-stepping.

The scheme is the generalised-alpha method of Chung and Hulbert (1993) in the form of
Arnold and Bruls (2007), which is also the form Exudyn integrates (the reference engine):
the equation of motion holds at the end of the step, and an algorithmic acceleration
:math:`a` carries the numerical damping,

.. math::

    (1-\alpha_m)\,a_{n+1} + \alpha_m a_n = (1-\alpha_f)\,\ddot q_{n+1} + \alpha_f \ddot q_n

    q_{n+1} = q_n + h\,\dot q_n + h^2 (\tfrac12 - \beta)\,a_n + h^2 \beta\, a_{n+1}

    \dot q_{n+1} = \dot q_n + h (1-\gamma)\,a_n + h \gamma\, a_{n+1}

with, for the spectral radius :math:`\rho_\infty` at infinite frequency,
:math:`\alpha_m = (2\rho_\infty-1)/(\rho_\infty+1)`,
:math:`\alpha_f = \rho_\infty/(\rho_\infty+1)`,
:math:`\gamma = \tfrac12 + \alpha_f - \alpha_m`,
:math:`\beta = \tfrac14 (\gamma + \tfrac12)^2` (second order, unconditionally stable for
linear systems).

Newton's unknown is :math:`x = \ddot q_{n+1}`; the residual is
:math:`r(x) = M(q_{n+1})\,x + c(q_{n+1}, \dot q_{n+1}) - Q(q_{n+1}, \dot q_{n+1}, t_{n+1})`
with :math:`\partial q_{n+1}/\partial x = h^2\beta (1-\alpha_f)/(1-\alpha_m)` and
:math:`\partial \dot q_{n+1}/\partial x = h\gamma (1-\alpha_f)/(1-\alpha_m)`. The
iteration matrix :math:`\partial r/\partial x` is formed by forward differences of
:math:`r` (it contains :math:`M`, the stiffness and the damping of every law) and kept
from step to step (modified Newton) until an iteration fails to contract; then it is
rebuilt. Every step takes at least one correction, as Exudyn's does: a predictor whose
residual sits just under the tolerance step after step biases light, slow modes (the
onshore case's arms drifted 0.8 % of their joint force in 20 s that way). A step whose
Newton does not converge is never accepted: it is split in two
halves, recursively (:data:`MAXIMUM_HALVINGS`), and the run fails with a message if even
the smallest sub-step does not converge.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

#: Newton iterations a step may take before it is split.
MAXIMUM_ITERATIONS = 12
#: How often a step may be halved before the run is declared failed (2**-6 of the step).
MAXIMUM_HALVINGS = 6
#: Size of the coordinate change of one forward difference of the iteration matrix [m, rad].
DIFFERENCE_STEP = 1e-7


@dataclass(frozen=True)
class AlphaCoefficients:
    """Generalised-alpha parameters for a spectral radius rho_inf in [0, 1]."""

    alpha_m: float
    alpha_f: float
    gamma: float
    beta: float

    @classmethod
    def of(cls, spectral_radius: float) -> AlphaCoefficients:
        rho = float(spectral_radius)
        alpha_m = (2.0 * rho - 1.0) / (rho + 1.0)
        alpha_f = rho / (rho + 1.0)
        gamma = 0.5 + alpha_f - alpha_m
        return cls(alpha_m, alpha_f, gamma, 0.25 * (gamma + 0.5) ** 2)


@dataclass
class StepState:
    """Coordinates, rates, accelerations and algorithmic accelerations (free coordinates)."""

    q: np.ndarray
    rates: np.ndarray
    accelerations: np.ndarray
    algorithmic: np.ndarray


@dataclass
class NewtonStatistics:
    """Work counters of a run: steps, sub-steps, iterations, matrix builds, evaluations."""

    steps: int = 0
    substeps: int = 0
    iterations: int = 0
    matrices: int = 0
    evaluations: int = 0


class GeneralisedAlpha:
    """Steps ``M(q) q'' + c(q, q') = Q(q, q', t)`` given ``residual(q, rates, x, t)``.

    Parameters
    ----------
    residual
        ``residual(q, rates, accelerations, time) -> r`` [N, N m]; it may keep what it
        evaluated (the last call of an accepted step is at the accepted state).
    coefficients
        :class:`AlphaCoefficients`.
    tolerance
        Newton converges when max |r| is below it [N or N m].
    """

    def __init__(
        self, residual: Callable, coefficients: AlphaCoefficients, tolerance: float
    ) -> None:
        self.residual = residual
        self.coefficients = coefficients
        self.tolerance = float(tolerance)
        self.matrix: np.ndarray | None = None
        self.matrix_step: float | None = None
        self.statistics = NewtonStatistics()

    def _predict(self, state: StepState, x: np.ndarray, step: float):
        k = self.coefficients
        algorithmic = (
            k.alpha_f * state.accelerations - k.alpha_m * state.algorithmic + (1.0 - k.alpha_f) * x
        ) / (1.0 - k.alpha_m)
        q = state.q + step * state.rates + step**2 * ((0.5 - k.beta) * state.algorithmic)
        q = q + step**2 * k.beta * algorithmic
        rates = state.rates + step * ((1.0 - k.gamma) * state.algorithmic)
        rates = rates + step * k.gamma * algorithmic
        return q, rates, algorithmic

    def _build_matrix(self, state: StepState, x: np.ndarray, step: float, time: float, base):
        k = self.coefficients
        position_gain = step**2 * k.beta * (1.0 - k.alpha_f) / (1.0 - k.alpha_m)
        increment = DIFFERENCE_STEP / position_gain
        matrix = np.empty((x.size, x.size))
        for column in range(x.size):
            shifted = x.copy()
            shifted[column] += increment
            q, rates, _ = self._predict(state, shifted, step)
            matrix[:, column] = (self.residual(q, rates, shifted, time) - base) / increment
            self.statistics.evaluations += 1
        self.matrix, self.matrix_step = matrix, step
        self.statistics.matrices += 1

    def _newton(self, state: StepState, time: float, step: float) -> StepState | None:
        """One step of size ``step`` from ``time``; None if Newton does not converge."""
        x = state.accelerations.copy()
        end = time + step
        rebuilt = False
        previous = np.inf
        for iteration in range(MAXIMUM_ITERATIONS):
            q, rates, algorithmic = self._predict(state, x, step)
            r = self.residual(q, rates, x, end)
            self.statistics.evaluations += 1
            size = float(np.max(np.abs(r)))
            if not np.isfinite(size):
                return None
            if size <= self.tolerance and iteration > 0:  # at least one correction
                return StepState(q, rates, x, algorithmic)
            if (
                self.matrix is None
                or self.matrix_step != step
                or (size > 0.5 * previous and not rebuilt)
            ):
                # a stale matrix that no longer contracts the residual: rebuild it here
                self._build_matrix(state, x, step, end, r)
                rebuilt = True
            previous = size
            self.statistics.iterations += 1
            x = x - np.linalg.solve(self.matrix, r)
        return None

    def advance(self, state: StepState, time: float, step: float, halvings: int = 0):
        """The state after ``step`` from ``time``, sub-stepping where Newton fails; or None."""
        result = self._newton(state, time, step)
        if result is not None:
            self.statistics.steps += 1
            return result
        if halvings >= MAXIMUM_HALVINGS:
            return None
        self.statistics.substeps += 2
        half = 0.5 * step
        middle = self.advance(state, time, half, halvings + 1)
        if middle is None:
            return None
        return self.advance(middle, time + half, half, halvings + 1)
