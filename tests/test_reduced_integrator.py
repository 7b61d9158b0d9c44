"""The compiled engine's generalised-alpha step against closed forms, and its step rejection.

An undamped oscillator m x'' + k x = 0 has x = cos(w t): the scheme must converge to it at
second order (Chung & Hulbert 1993), and at h w >> 1 its amplitude must shrink by the
spectral radius rho_inf each step (the scheme's defining property). A step whose Newton
cannot converge must never be accepted: the integrator sub-steps, and a run stops with a
message when even sub-steps fail.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import ploughsim
from ploughsim.engine.reduced.integrator import AlphaCoefficients, GeneralisedAlpha, StepState


def oscillator(stiffness: float, mass: float = 1.0):
    def residual(q, rates, accelerations, time):
        return mass * accelerations + stiffness * q

    return residual


def integrate(stiffness, step, duration, spectral_radius=0.8, tolerance=1e-12):
    integrator = GeneralisedAlpha(
        oscillator(stiffness), AlphaCoefficients.of(spectral_radius), tolerance
    )
    state = StepState(np.ones(1), np.zeros(1), -stiffness * np.ones(1), -stiffness * np.ones(1))
    time = 0.0
    for _ in range(int(round(duration / step))):
        state = integrator.advance(state, time, step)
        time += step
    return state, integrator


def test_the_step_converges_at_second_order_to_the_oscillators_closed_form():
    """Errors at h and h/2 after 2.25 s of a 1 Hz oscillator (a zero crossing, where the
    phase error shows): ratio 4 (measured 3.998; 13.5 at 2 s, a crest, where the error is
    of fourth order in the phase)."""
    omega = 2.0 * math.pi
    errors = []
    for step in (0.01, 0.005):
        state, _ = integrate(omega**2, step, 2.25)
        errors.append(abs(float(state.q[0]) - math.cos(omega * 2.25)))
    assert errors[0] / errors[1] == pytest.approx(4.0, rel=0.05)


@pytest.mark.parametrize("spectral_radius", [0.5, 0.8])
def test_an_unresolved_mode_is_damped_at_the_spectral_radius(spectral_radius):
    """The spectral radius of one step's amplification matrix (q, h q', h^2 a) tends to
    rho_inf as h w grows (Chung & Hulbert 1993). Measured at h w = 1e3: 0.5078 and 0.8077;
    at 1e4: 0.5017 and 0.8002, inside the 1 % bar; the two radii differ by 60 %, so the
    bar tells the schemes apart."""
    step = 0.01
    stiffness = (1e4 / step) ** 2
    integrator = GeneralisedAlpha(
        oscillator(stiffness), AlphaCoefficients.of(spectral_radius), 1e-9 * stiffness
    )
    amplification = np.zeros((3, 3))
    for column, unit in enumerate(np.eye(3)):
        start = StepState(
            np.array([unit[0]]),
            np.array([unit[1] / step]),
            np.array([-stiffness * unit[0]]),
            np.array([unit[2] / step**2]),
        )
        end = integrator.advance(start, 0.0, step)
        amplification[:, column] = (
            end.q[0],
            end.rates[0] * step,
            end.algorithmic[0] * step**2,
        )
    radius = float(np.max(np.abs(np.linalg.eigvals(amplification))))
    assert radius == pytest.approx(spectral_radius, rel=0.01)


def test_a_step_newton_cannot_converge_is_sub_stepped_not_accepted():
    """A residual that is not finite for steps above 4 ms: a 10 ms step is taken as four
    sub-steps of 2.5 ms, and gives exactly what four 2.5 ms steps give."""
    omega = 2.0 * math.pi
    regular = oscillator(omega**2)

    def residual(q, rates, accelerations, time):
        return regular(q, rates, accelerations, time) + (np.inf if steps_taken[-1] > 4e-3 else 0)

    steps_taken = [0.0]
    coefficients = AlphaCoefficients.of(0.8)
    integrator = GeneralisedAlpha(residual, coefficients, 1e-12)
    original = integrator._newton

    def newton(state, time, step):
        steps_taken.append(step)
        return original(state, time, step)

    integrator._newton = newton
    start = StepState(np.ones(1), np.zeros(1), -(omega**2) * np.ones(1), -(omega**2) * np.ones(1))
    result = integrator.advance(start, 0.0, 0.01)
    # each half that fails is halved again: 10 ms, then 5 ms (fails) as 2 x 2.5 ms, twice
    assert steps_taken[1:] == [0.01, 0.005, 0.0025, 0.0025, 0.005, 0.0025, 0.0025]
    assert integrator.statistics.substeps == 2 + 2 + 2
    small = GeneralisedAlpha(regular, coefficients, 1e-12)
    expected = start
    for index in range(4):
        expected = small.advance(expected, index * 0.0025, 0.0025)
    np.testing.assert_array_equal(result.q, expected.q)


def test_a_compiled_run_whose_newton_cannot_converge_stops_with_a_message():
    """A tolerance below the residual's rounding (1e-14 N against forces of 1e6 N): no step
    is accepted, and the run says so instead of going on."""
    scenario = ploughsim.load_scenario("examples/flat_sand.toml").with_changes(
        {
            "solver.duration": 0.05,
            "solver.engine": "compiled",
            "solver.newton_absolute_tolerance": 1e-14,
        }
    )
    results = ploughsim.simulate(scenario)
    assert not results.completed
    assert "Newton did not converge" in results.termination


def test_the_compiled_step_refuses_a_matrix_store_without_room_for_its_factors(monkeypatch):
    """The kept LU factors' row interchanges follow the step size in ``matrix_step``
    (``iteration_storage``); the old one-float store is refused with a message instead
    of being written past its end."""
    import ploughsim.cosimulation.compiled_loop as compiled_loop
    from ploughsim.engine.reduced.compiled_step import advance, iteration_storage
    from ploughsim.engine.reduced.plough import ReducedPlough

    monkeypatch.setattr(compiled_loop, "ENABLED", False)  # the engine's own run loop

    engines = []
    run = ReducedPlough.run

    def kept(engine, on_step):
        engines.append(engine)
        return run(engine, on_step)

    scenario = ploughsim.load_scenario("examples/flat_sand.toml").with_changes(
        {"solver.duration": 0.02, "solver.engine": "compiled"}
    )
    ReducedPlough.run = kept
    try:
        ploughsim.simulate(scenario)
    finally:
        ReducedPlough.run = run
    engine = engines[-1]
    state = np.array([engine._state.q, engine._state.rates, engine._state.accelerations,
                      engine._state.algorithmic])  # fmt: skip
    arguments = (engine._system, engine._step_inputs(0.0, 0.01), state, 0.0, 0.01,
                 engine._coefficients, 100.0)  # fmt: skip
    matrix, _ = iteration_storage()
    with pytest.raises(ValueError, match="iteration_storage"):
        advance(*arguments, matrix, np.zeros(1), np.zeros(5, dtype=np.int64))
    assert advance(*arguments, *iteration_storage(), np.zeros(5, dtype=np.int64))[0]
