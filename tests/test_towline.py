"""Tests of the towline force laws against values derived independently in this file.

Catenary references are built "forwards" from Irvine's closed-form elastic catenary (choose
the end tensions, compute the spans they produce), so no solver of the code under test is
involved in producing the expected values.
"""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.integrate import quad
from scipy.optimize import fsolve

from ploughsim.model.towline import CatenaryTowline, ElasticTowline, tabulate_catenary_family

ZERO = np.zeros(3)


# ----------------------------------------------------------------------------- elastic line


def test_stretched_line_tension_is_axial_stiffness_times_strain() -> None:
    line = ElasticTowline(unstretched_length=100.0, axial_stiffness=2.0e8)
    direction = np.array([3.0, -4.0, 12.0]) / 13.0
    bridle = np.array([1.0, 2.0, -30.0])
    vessel = bridle + 100.5 * direction  # strain 0.005
    assert line.tension(bridle, ZERO, vessel, ZERO) == pytest.approx(2.0e8 * 0.005, rel=1e-12)


def test_slack_line_carries_no_tension_even_when_opening_fast() -> None:
    line = ElasticTowline(100.0, 2.0e8, damping=1.0e6)
    vessel = np.array([99.0, 0.0, 0.0])
    opening = np.array([5.0, 0.0, 0.0])
    assert line.tension(ZERO, ZERO, vessel, opening) == 0.0
    assert np.array_equal(line.force_on_plough(ZERO, ZERO, vessel, opening), ZERO)


def test_damping_adds_to_tension_but_cannot_push() -> None:
    line = ElasticTowline(100.0, 1.0e8, damping=2.0e5)
    vessel = np.array([100.01, 0.0, 0.0])  # elastic part 1e4 N
    opening = np.array([0.5, 0.0, 0.0])
    assert line.tension(ZERO, ZERO, vessel, opening) == pytest.approx(1.0e4 + 2.0e5 * 0.5)
    closing = -opening
    assert line.tension(ZERO, ZERO, vessel, closing) == 0.0


def test_force_points_from_bridle_to_vessel_and_vessel_gets_reaction() -> None:
    line = ElasticTowline(50.0, 1.0e7)
    bridle = np.array([10.0, 0.0, -20.0])
    vessel = np.array([40.0, 30.0, 10.0])
    chord = vessel - bridle
    expected = 1.0e7 / 50.0 * (np.linalg.norm(chord) - 50.0) * chord / np.linalg.norm(chord)
    on_plough = line.force_on_plough(bridle, ZERO, vessel, ZERO)
    np.testing.assert_allclose(on_plough, expected, rtol=1e-12)
    np.testing.assert_allclose(line.force_on_vessel(bridle, ZERO, vessel, ZERO), -expected)


def test_stored_energy_equals_work_of_tension_over_stretch() -> None:
    line = ElasticTowline(80.0, 3.0e8)
    final_stretch = 0.37

    def tension_at(stretch: float) -> float:
        return line.tension(ZERO, ZERO, np.array([80.0 + stretch, 0.0, 0.0]), ZERO)

    work, _ = quad(tension_at, -1.0, final_stretch, points=[0.0])  # includes a slack stretch
    energy = line.stored_energy(ZERO, np.array([0.0, 80.0 + final_stretch, 0.0]))
    assert energy == pytest.approx(work, rel=1e-9)
    assert line.stored_energy(ZERO, np.array([79.0, 0.0, 0.0])) == 0.0


def test_rigid_line_has_requested_strain_at_reference_force() -> None:
    line = ElasticTowline.rigid(120.0, reference_force=2.0e6, stretch=5.0e-5)
    assert line.axial_stiffness == pytest.approx(4.0e10)
    vessel = np.array([120.0 * (1 + 5.0e-5), 0.0, 0.0])
    assert line.tension(ZERO, ZERO, vessel, ZERO) == pytest.approx(2.0e6, rel=1e-6)


def test_damping_ratio_gives_fraction_of_critical_damping() -> None:
    line = ElasticTowline.from_damping_ratio(100.0, 1.0e9, damping_ratio=0.1, mass=4.0e4)
    assert line.damping == pytest.approx(0.1 * 2.0 * np.sqrt(1.0e7 * 4.0e4))


@settings(max_examples=200, deadline=None)
@given(
    st.lists(st.floats(-200, 200), min_size=12, max_size=12),
    st.floats(0.0, 1.0e7),
)
def test_elastic_line_is_tension_only_and_balanced(values: list[float], damping: float) -> None:
    line = ElasticTowline(100.0, 1.0e9, damping=damping)
    p_bridle, v_bridle, p_vessel, v_vessel = np.reshape(values, (4, 3))
    tension = line.tension(p_bridle, v_bridle, p_vessel, v_vessel)
    on_plough = line.force_on_plough(p_bridle, v_bridle, p_vessel, v_vessel)
    on_vessel = line.force_on_vessel(p_bridle, v_bridle, p_vessel, v_vessel)
    assert tension >= 0.0
    np.testing.assert_allclose(on_plough + on_vessel, ZERO, atol=1e-9)
    assert on_plough @ (p_vessel - p_bridle) >= 0.0


# ----------------------------------------------------------------------------- catenary

LENGTH, WEIGHT = 100.0, 500.0  # [m], [N/m]


def suspended_spans(horizontal: float, vertical_a: float, stiffness: float) -> tuple[float, float]:
    """Irvine (1981) elastic catenary spans for plough-end tensions H, V_A, whole line hung."""
    vertical_b = vertical_a + WEIGHT * LENGTH
    x = horizontal * LENGTH / stiffness + horizontal / WEIGHT * (
        np.arcsinh(vertical_b / horizontal) - np.arcsinh(vertical_a / horizontal)
    )
    z = (vertical_a * LENGTH + 0.5 * WEIGHT * LENGTH**2) / stiffness + horizontal / WEIGHT * (
        np.hypot(1.0, vertical_b / horizontal) - np.hypot(1.0, vertical_a / horizontal)
    )
    return float(x), float(z)


def grounded_spans(horizontal: float, suspended: float, stiffness: float) -> tuple[float, float]:
    """Spans of a frictionless line with LENGTH - suspended lying straight on the seabed."""
    grounded = LENGTH - suspended
    vertical_b = WEIGHT * suspended
    x = (
        grounded
        + horizontal * LENGTH / stiffness
        + horizontal / WEIGHT * np.arcsinh(vertical_b / horizontal)
    )
    z = horizontal / WEIGHT * (np.hypot(1.0, vertical_b / horizontal) - 1.0) + (
        WEIGHT * suspended**2 / (2.0 * stiffness)
    )
    return float(x), float(z)


@pytest.mark.parametrize("stiffness", [5.0e6, 1.0e8, 1.0e13])
@pytest.mark.parametrize("horizontal, vertical_a", [(5.0e4, 1.0e4), (2.0e5, 8.0e4)])
def test_fully_suspended_catenary_matches_irvine(
    stiffness: float, horizontal: float, vertical_a: float
) -> None:
    x, z = suspended_spans(horizontal, vertical_a, stiffness)
    forces = CatenaryTowline(LENGTH, WEIGHT, stiffness).end_forces(x, z)
    assert forces.plough_horizontal == pytest.approx(horizontal, rel=5e-3)
    assert forces.vessel_horizontal == pytest.approx(horizontal, rel=5e-3)
    assert forces.plough_vertical == pytest.approx(vertical_a, rel=5e-3)
    assert forces.vessel_vertical == pytest.approx(vertical_a + WEIGHT * LENGTH, rel=5e-3)
    assert forces.seabed_length == 0.0
    assert forces.vessel_vertical - forces.plough_vertical == pytest.approx(WEIGHT * LENGTH)


def test_fully_suspended_catenary_matches_solved_span_equations() -> None:
    """Same check the other way round: solve Irvine's span equations for given spans."""
    stiffness, x, z = 2.0e7, 85.0, 50.0

    def residual(unknowns: np.ndarray) -> list[float]:
        spans = suspended_spans(unknowns[0] * 1e4, unknowns[1] * 1e4, stiffness)
        return [spans[0] - x, spans[1] - z]

    horizontal, vertical_a = fsolve(residual, [10.0, 1.0], xtol=1e-12) * 1e4
    assert np.allclose(residual(np.array([horizontal, vertical_a]) / 1e4), 0.0, atol=1e-8)
    assert vertical_a > 0.0  # rises from the plough, so no part of it would sag into the seabed
    forces = CatenaryTowline(LENGTH, WEIGHT, stiffness).end_forces(x, z)
    assert forces.plough_horizontal == pytest.approx(horizontal, rel=5e-3)
    assert forces.plough_vertical == pytest.approx(vertical_a, rel=5e-3)
    assert forces.vessel_vertical == pytest.approx(vertical_a + WEIGHT * LENGTH, rel=5e-3)


@pytest.mark.parametrize("horizontal, suspended", [(3.0e3, 40.0), (2.0e4, 75.0)])
def test_partly_grounded_frictionless_catenary(horizontal: float, suspended: float) -> None:
    x, z = grounded_spans(horizontal, suspended, 1.0e8)
    forces = CatenaryTowline(LENGTH, WEIGHT, 1.0e8).end_forces(x, z)
    assert forces.plough_horizontal == pytest.approx(forces.vessel_horizontal, rel=1e-12)
    assert forces.vessel_horizontal == pytest.approx(horizontal, rel=5e-3)
    assert forces.plough_vertical == 0.0
    assert forces.vessel_vertical == pytest.approx(WEIGHT * suspended, rel=5e-3)
    assert forces.seabed_length == pytest.approx(LENGTH - suspended, rel=5e-3)
    assert forces.vessel_vertical - forces.plough_vertical == pytest.approx(
        WEIGHT * (LENGTH - forces.seabed_length), rel=1e-9
    )


@pytest.mark.parametrize("friction", [0.05, 0.5])
def test_seabed_friction_reduces_plough_pull_by_grounded_weight(friction: float) -> None:
    forces = CatenaryTowline(LENGTH, WEIGHT, 1.0e8, friction).end_forces(85.0, 30.0)
    expected = max(0.0, forces.vessel_horizontal - friction * WEIGHT * forces.seabed_length)
    assert forces.seabed_length > 10.0
    assert forces.plough_horizontal == pytest.approx(expected, rel=1e-6, abs=1e-6)
    assert forces.plough_vertical == 0.0


def test_catenary_world_forces_follow_the_horizontal_direction() -> None:
    horizontal, vertical_a = 5.0e4, 1.0e4
    x, z = suspended_spans(horizontal, vertical_a, 1.0e8)
    heading = np.radians(30.0)
    bridle = np.array([10.0, 5.0, -50.0])
    vessel = bridle + np.array([x * np.cos(heading), x * np.sin(heading), z])
    line = CatenaryTowline(LENGTH, WEIGHT, 1.0e8)
    on_plough = [horizontal * np.cos(heading), horizontal * np.sin(heading), vertical_a]
    np.testing.assert_allclose(line.force_on_plough(bridle, vessel), on_plough, rtol=5e-3)
    vertical_b = vertical_a + WEIGHT * LENGTH
    on_vessel = [-horizontal * np.cos(heading), -horizontal * np.sin(heading), -vertical_b]
    np.testing.assert_allclose(line.force_on_vessel(bridle, vessel), on_vessel, rtol=5e-3)


def test_catenary_rejects_vessel_below_bridle() -> None:
    with pytest.raises(ValueError, match="vertical span -1"):
        CatenaryTowline(LENGTH, WEIGHT, 1.0e8).end_forces(80.0, -1.0)


def test_profile_spans_the_ends_and_lies_on_the_seabed_up_to_touchdown() -> None:
    x_span, z_span = grounded_spans(3.0e3, 40.0, 1.0e8)
    x, z = CatenaryTowline(LENGTH, WEIGHT, 1.0e8).profile(x_span, z_span, n=41)
    assert len(x) == len(z) == 41
    assert (x[0], z[0]) == pytest.approx((0.0, 0.0), abs=1e-9)
    assert (x[-1], z[-1]) == pytest.approx((x_span, z_span), abs=1e-3)
    assert np.all(z[x < 55.0] == 0.0) and np.all(np.diff(x) > 0.0)


# ----------------------------------------------------------------------------- tabulated


@pytest.fixture(scope="module")
def towline() -> CatenaryTowline:
    return CatenaryTowline(LENGTH, WEIGHT, 1.0e8, seabed_friction_coefficient=0.1)


def test_tabulated_agrees_with_direct_solve_off_grid(towline: CatenaryTowline) -> None:
    table = towline.tabulate(30.0, (60.0, 96.5))
    nodes = table.horizontal_spans
    fractions = np.random.default_rng(7).uniform(0.1, 0.9, len(nodes) - 1)
    names = ("plough_horizontal", "plough_vertical", "vessel_horizontal", "vessel_vertical")
    for span in nodes[:-1] + fractions * np.diff(nodes):  # one point inside every cell
        direct, interpolated = towline.end_forces(span, 30.0), table.end_forces(span, 30.0)
        tension = np.hypot(direct.vessel_horizontal, direct.vessel_vertical)
        for name in names:
            expected, obtained = getattr(direct, name), getattr(interpolated, name)
            # Plough-end components switch on from zero (friction release, lift-off), where a
            # relative error is meaningless; there the line tension is the yardstick.
            assert abs(obtained - expected) <= 5e-3 * max(abs(expected), 0.1 * tension), (
                f"{name} at span {span}: {obtained} vs {expected}"
            )
    bridle, vessel = np.array([0.0, 0.0, -30.0]), np.array([70.0, -40.0, 0.0])
    np.testing.assert_allclose(
        table.force_on_plough(bridle, vessel), towline.force_on_plough(bridle, vessel), rtol=5e-3
    )


def test_tabulated_switches_plough_forces_on_where_the_direct_solve_does(
    towline: CatenaryTowline,
) -> None:
    table = towline.tabulate(30.0, (60.0, 96.5), n=10)
    for span in (75.0, 93.0, 95.0):  # friction holds the plough end; pulled; lifted off
        direct, interpolated = towline.end_forces(span, 30.0), table.end_forces(span, 30.0)
        assert (interpolated.plough_horizontal > 0.0) == (direct.plough_horizontal > 0.0)
        assert (interpolated.plough_vertical > 0.0) == (direct.plough_vertical > 0.0)


def test_tabulated_refuses_spans_out_of_range(towline: CatenaryTowline) -> None:
    table = towline.tabulate(30.0, (60.0, 96.0), n=20)
    with pytest.raises(ValueError, match=r"horizontal span 59\.9 m .*\[60, 96\]"):
        table.end_forces(59.9)
    with pytest.raises(ValueError, match=r"horizontal span 96\.1 m .*\[60, 96\]"):
        table.force_on_plough([0.0, 0.0, 0.0], [96.1, 0.0, 30.0])
    with pytest.raises(ValueError, match=r"vertical span 35 m"):
        table.force_on_vessel([0.0, 0.0, 0.0], [80.0, 0.0, 35.0])


def test_heave_family_agrees_with_direct_solves_between_levels(towline: CatenaryTowline) -> None:
    """Over a 2 m heave band, between the vertical levels and off the span grid."""
    family = tabulate_catenary_family(towline, (29.0, 31.0), (60.0, 90.0), spacing=0.25)
    assert len(family.levels) == 9
    rng = np.random.default_rng(11)
    for span, rise in zip(rng.uniform(62.0, 88.0, 12), rng.uniform(29.0, 31.0, 12), strict=True):
        direct, interpolated = towline.end_forces(span, rise), family.end_forces(span, rise)
        tension = np.hypot(direct.vessel_horizontal, direct.vessel_vertical)
        for name in (
            "plough_horizontal",
            "plough_vertical",
            "vessel_horizontal",
            "vessel_vertical",
        ):
            expected, obtained = getattr(direct, name), getattr(interpolated, name)
            assert abs(obtained - expected) <= 5e-3 * max(abs(expected), 0.1 * tension), (
                f"{name} at span {span:.3f} m, rise {rise:.3f} m: {obtained} vs {expected}"
            )
    with pytest.raises(ValueError, match=r"vertical span 31\.5 m is outside"):
        family.end_forces(70.0, 31.5)


def test_a_heaving_catenary_run_uses_the_family_and_raises_the_spread(engine) -> None:
    from pathlib import Path

    import ploughsim

    example = Path(__file__).parent.parent / "examples" / "flat_sand.toml"
    line = {"towline.kind": "catenary", "towline.submerged_weight_per_length": 200.0,
            "solver.duration": 6.0, "solver.engine": engine}  # fmt: skip
    scenario = ploughsim.load_scenario(example).with_changes(line)
    calm = ploughsim.simulate(scenario)
    heaving = ploughsim.simulate(
        scenario.with_changes({"vessel.heave_amplitude": "1 m", "vessel.heave_period": "6 s"})
    )
    assert heaving.completed, heaving.termination
    assert float(heaving.data.tow_force.std()) > 100.0 * max(float(calm.data.tow_force.std()), 1.0)
