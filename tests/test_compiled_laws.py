"""The compiled force laws (ploughsim.laws) against closed forms and hand calculations.

Each law is checked against an independent expression written here (the equations of its
docstring), not against its own output. Tolerances are rounding-level (1e-12 relative)
where the closed form is the same arithmetic in another order; they would catch any
change of a coefficient, a sign or a branch.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.interpolate import PchipInterpolator

from ploughsim.laws.contact import (
    FRICTION_REGULARISATION_SPEED,
    body_points_contact,
    point_contact_law,
)
from ploughsim.laws.share import share_force_law
from ploughsim.laws.soil import (
    ATMOSPHERIC_HEAD,
    WATER_UNIT_WEIGHT,
    clay_share_law,
    dilatancy_rate_law,
    geometric_depth_table_row,
    sand_share_law,
)
from ploughsim.laws.stops import pitch_stop_law
from ploughsim.laws.terrain import plane_row, terrain_point
from ploughsim.laws.towline import elastic_tension_law, piecewise_cubic
from ploughsim.terrain import CompositeTerrain
from ploughsim.terrain.sandwaves import SandwaveTrain

RELATIVE = 1e-12


def test_point_contact_sliding_on_a_level_bed():
    # level bed, shoe along x sliding at 0.2 m/s (40 x the regularisation speed), 10 mm deep
    k, c, mu = 1e7, 1e5, 0.5
    result = point_contact_law(0.01, 0.2, 0.0, 0.0, 0, 0, 1.0, 1.0, 0, 0, k, c, mu, 0.8)
    normal, fx, fy, fz = result[:4]
    assert normal == pytest.approx(k * 0.01, rel=RELATIVE)  # no normal speed: no damping
    expected_friction = -mu * normal * 0.2 / math.hypot(0.2, FRICTION_REGULARISATION_SPEED)
    assert fx == pytest.approx(expected_friction, rel=RELATIVE)
    assert fy == 0.0 and fz == pytest.approx(normal, rel=RELATIVE)
    assert abs(fx) == pytest.approx(mu * normal, rel=4e-4)  # within 0.04 % of mu N
    assert result[7] == pytest.approx(fx * 0.2, rel=RELATIVE)  # friction power F.v
    assert result[9] == pytest.approx(0.5 * k * 0.01**2, rel=RELATIVE)


def test_point_contact_damping_ramp_and_no_pull():
    k, c = 1e7, 1e6
    # 0.5 mm deep, approaching at 0.01 m/s: half the damping (ramp over 1 mm)
    normal = point_contact_law(5e-4, 0.0, 0.0, -0.01, 0, 0, 1.0, 1.0, 0, 0, k, c, 0.5, 0.5)[0]
    assert normal == pytest.approx(k * 5e-4 + 0.5 * c * 0.01, rel=RELATIVE)
    # leaving fast: the bed never pulls
    assert point_contact_law(5e-4, 0, 0, 1.0, 0, 0, 1.0, 1.0, 0, 0, k, c, 0.5, 0.5)[0] == 0.0
    assert point_contact_law(-1e-3, 0, 0, -1.0, 0, 0, 1.0, 1.0, 0, 0, k, c, 0.5, 0.5) == (0.0,) * 10


def test_body_points_contact_sums_points_and_torques():
    # two points 1 m fore and aft of a level body 10 mm into a level plane: equal normal
    # forces, no net pitch torque; the friction torque about the reference point comes
    # from the points being 0.5 m below it
    points = np.array([[1.0, 0.0, -0.5], [-1.0, 0.0, -0.5]])
    terrain = plane_row(0.0, 0.0)[None, :]
    k = 1e6
    out = body_points_contact(
        points,
        np.array([0.0, 0.0, 0.49]),
        np.eye(3),
        np.array([0.1, 0.0, 0.0]),
        np.zeros(3),
        terrain,
        np.zeros(0),
        np.zeros((0, 3)),
        k,
        0.0,
        0.4,
        0.4,
    )
    friction = -0.4 * k * 0.01 * 0.1 / math.hypot(0.1, FRICTION_REGULARISATION_SPEED)
    assert out[6] == pytest.approx(2 * k * 0.01, rel=1e-9)  # total normal force
    assert out[0] == pytest.approx(2 * friction, rel=1e-9)
    assert out[2] == pytest.approx(2 * k * 0.01, rel=1e-9)
    assert out[4] == pytest.approx(-0.5 * 2 * friction, rel=1e-9)  # (r x F)_y = z F_x
    assert out[7] == pytest.approx(0.01, rel=1e-9)  # deepest penetration
    # a trench floor 5 mm lower under both points halves the penetration
    out = body_points_contact(
        points,
        np.array([0.0, 0.0, 0.49]),
        np.eye(3),
        np.zeros(3),
        np.zeros(3),
        terrain,
        np.array([-0.005, -0.005]),
        np.zeros((0, 3)),
        k,
        0.0,
        0.4,
        0.4,
    )
    assert out[6] == pytest.approx(2 * k * 0.005, rel=1e-9)


def test_terrain_plane_and_sandwave_against_closed_forms():
    tan_x, tan_y = math.tan(0.05), math.tan(-0.02)
    table = plane_row(tan_x, tan_y)[None, :]
    assert terrain_point(table, 3.0, -2.0) == pytest.approx((3 * tan_x - 2 * tan_y, tan_x, tan_y))
    # a symmetric train is the cosine (H/2) cos(2 pi s / lambda + phase)
    wave = SandwaveTrain(wavelength=40.0, wave_height=2.0, phase=0.3, crest_heading=0.2)
    table = wave.encoded()[None, :]
    for x, y in ((0.0, 0.0), (-57.3, 4.2), (1234.5, -88.0)):
        s = x * math.cos(0.2) + y * math.sin(0.2)
        height = math.cos(2 * math.pi * s / 40.0 + 0.3)
        slope = -math.sin(2 * math.pi * s / 40.0 + 0.3) * 2 * math.pi / 40.0
        h, hx, hy = terrain_point(table, x, y)
        assert h == pytest.approx(height, abs=1e-12)
        assert hx == pytest.approx(slope * math.cos(0.2), abs=1e-12)
        assert hy == pytest.approx(slope * math.sin(0.2), abs=1e-12)
    # the composite terrain's Python path uses the same table
    terrain = CompositeTerrain((wave,), water_depth=30.0)
    assert terrain.height(10.0, 1.0) == terrain_point(terrain.table, 10.0, 1.0)[0]


def test_bounded_sandwave_window_by_finite_differences():
    wave = SandwaveTrain(wavelength=30.0, wave_height=3.0, asymmetry=0.7, start=10.0, end=200.0)
    table = wave.encoded()[None, :]
    assert terrain_point(table, 5.0, 0.0) == (0.0, 0.0, 0.0)
    step = 1e-6
    for x in (12.0, 25.0, 80.0, 190.0):
        h_plus = terrain_point(table, x + step, 0.0)[0]
        h_minus = terrain_point(table, x - step, 0.0)[0]
        assert terrain_point(table, x, 0.0)[1] == pytest.approx(
            (h_plus - h_minus) / (2 * step), abs=1e-7
        )


def test_sand_law_closed_form_and_cavitation_cap():
    depth, speed, gamma, k, water = 1.2, 0.1, 9000.0, 1e-4, 40.0
    static, rate, vertical, lateral = sand_share_law(
        depth, speed, gamma, 2.0, 3.0, 0.5, k, water, 0.2, 0.3
    )
    darcy = 3.0 * WATER_UNIT_WEIGHT * speed / k * depth**3
    cap = 0.5 * WATER_UNIT_WEIGHT * (water + ATMOSPHERIC_HEAD) * depth**2
    assert static == pytest.approx(2.0 * gamma * depth**3, rel=RELATIVE)
    assert rate == pytest.approx(1.0 / (1.0 / darcy + 1.0 / cap), rel=1e-12)
    assert vertical == pytest.approx(0.2 * (static + rate), rel=RELATIVE)
    assert lateral == pytest.approx(0.3 * static, rel=RELATIVE)
    # very fast: the rate term tends to the cap
    assert dilatancy_rate_law(depth, 1e3, k, water, 3.0, 0.5) == pytest.approx(cap, rel=1e-4)
    assert dilatancy_rate_law(depth, speed, k, 0.0, 3.0, 0.5) == 0.0  # onshore
    assert sand_share_law(-0.1, speed, gamma, 2.0, 3.0, 0.5, k, water, 0.2, 0.3) == (0.0,) * 4


def test_clay_law_closed_form():
    static, rate, vertical, lateral = clay_share_law(0.8, 1.0, 20e3, 7.0, 0.1, 0.01, 0.1, 0.2)
    assert static == pytest.approx(7.0 * 20e3 * 0.8**2, rel=RELATIVE)
    assert rate == pytest.approx(static * 0.1 * 2.0, rel=RELATIVE)  # two log cycles
    assert clay_share_law(0.8, 0.001, 20e3, 7.0, 0.1, 0.01, 0.1, 0.2)[1] == 0.0


def test_geometric_depth_table_is_exact_for_square_law_forces():
    # forces growing as D^2 tabulate to constants: the interpolation returns them exactly
    depths = np.geomspace(0.01, 2.0, 16)
    values = np.column_stack([np.full(16, 5.0), np.full(16, 7.0), 0.1 * depths, -0.3 * depths])
    out = np.empty(4)
    log_first, log_step = math.log(0.01), math.log(200.0) / 15
    geometric_depth_table_row(values, 0.01, log_first, log_step, 2.0, 0.77, out)
    assert out[:2] == pytest.approx([5.0 * 0.77**2, 7.0 * 0.77**2], rel=1e-12)
    # centre of pressure linear in D interpolated linearly in ln D: within the bracket
    assert 0.1 * 0.7 < out[2] < 0.1 * 0.85
    # below the first depth the power law D^p of the first interval (p = 3 here)
    geometric_depth_table_row(values, 0.01, log_first, log_step, 3.0, 0.005, out)
    assert out[0] == pytest.approx(5.0 * 0.01**2 * (0.005 / 0.01) ** 3, rel=1e-12)


def test_pitch_stop_law():
    assert pitch_stop_law(0.1, 1.0, -0.2, 0.2, 1e5, 1e3) == (0.0, 0.0, 0.0)
    torque, stored, power = pitch_stop_law(0.25, 0.0, -0.2, 0.2, 1e5, 1e3)
    assert torque == pytest.approx(-1e5 * 0.05, rel=RELATIVE)
    assert stored == pytest.approx(0.5 * 1e5 * 0.05**2, rel=RELATIVE)
    # leaving the stop fast: the damping would pull, so the stop carries nothing
    assert pitch_stop_law(0.25, -10.0, -0.2, 0.2, 1e5, 1e3)[0] == 0.0
    torque, _, power = pitch_stop_law(-0.3, -1.0, -0.2, 0.2, 1e5, 1e3)
    assert torque == pytest.approx(1e5 * 0.1 + 1e3, rel=RELATIVE)
    assert power == pytest.approx(1e3 * 1.0, rel=RELATIVE)  # c rate^2, dissipated


def test_elastic_tension_law():
    # 100 m line stretched 0.5 m along a 3-4-0 chord, closing at 0.1 m/s
    tension, distance, rate = elastic_tension_law(
        60.3, 80.4, 0.0, 0.06, 0.08, 0.0, 1e6, 100.0, 2e4, 0.02
    )
    assert distance == pytest.approx(100.5, rel=RELATIVE)
    assert rate == pytest.approx(0.1 - 0.02, rel=1e-12)
    assert tension == pytest.approx(1e6 * 0.5 + 2e4 * 0.08, rel=1e-12)
    assert elastic_tension_law(60.0, 79.0, 0.0, 1, 1, 0, 1e6, 100.0, 2e4, 0.0)[0] == 0.0


def test_piecewise_cubic_matches_scipy_pchip():
    x = np.linspace(0.0, 10.0, 11)
    y = np.column_stack([x**2, np.sin(x)])
    pchip = PchipInterpolator(x, y, axis=0)
    out = np.empty(2)
    for query in (0.0, 0.37, 5.0, 9.99, 10.0):
        piecewise_cubic(pchip.x, np.ascontiguousarray(pchip.c), query, out)
        assert out == pytest.approx(pchip(query), rel=1e-13, abs=1e-13)


def test_share_force_default_line_of_action():
    # level heading along x, moving at 0.2 m/s: force against the motion at D/3 above the
    # tip on a 30 deg face
    out = share_force_law(
        np.eye(3), np.array([0.2, 0, 0]), np.zeros(3), 0.9, 1e5, 0.0, 2e4, False, 0, 0, 0.5236
    )
    fx, fy, fz, tx, ty, tz, along, height, horizontal, power = out
    regularised = math.hypot(0.2, 0.005)
    assert fx == pytest.approx(-1e5 * 0.2 / regularised, rel=RELATIVE)
    assert fz == -2e4 and fy == 0.0
    assert height == pytest.approx(0.3) and along == pytest.approx(-0.3 / math.tan(0.5236))
    assert ty == pytest.approx(height * fx - along * fz, rel=1e-12)
    assert power == pytest.approx(fx * 0.2, rel=RELATIVE)


def test_rotation_from_xyz_angles_is_the_product_of_elementary_rotations():
    from ploughsim.laws.kinematics import rotation_from_xyz_angles_law
    from ploughsim.model.rotations import rotation_x, rotation_y, rotation_z

    angles = (0.3, -1.1, 2.5)
    expected = rotation_x(angles[0]) @ rotation_y(angles[1]) @ rotation_z(angles[2])
    assert rotation_from_xyz_angles_law(*angles) == pytest.approx(expected, abs=1e-15)


def test_two_pin_cylinder_pushes_the_pins_apart_along_the_chord():
    from ploughsim.laws.mechanism import two_pin_cylinder

    # body 0 at the origin, body 1 at (3, 0, 4) turned 90 deg about z; pins at the
    # reference points: chord 5 m along (0.6, 0, 0.8), closing at 0.1 m/s
    positions = np.array([[0.0, 0, 0], [3.0, 0, 4]])
    rotations = np.array([np.eye(3), [[0.0, -1, 0], [1, 0, 0], [0, 0, 1]]])
    velocities = np.array([[0.0, 0, 0], [-0.06, 0, -0.08]])
    force, torque = np.zeros((2, 3)), np.zeros((2, 3))
    thrust, length, rate = two_pin_cylinder(
        positions,
        rotations,
        velocities,
        np.zeros((2, 3)),
        0,
        np.zeros(3),
        1,
        np.zeros(3),
        1e6,
        1e5,
        4.9,
        force,
        torque,
    )
    assert length == pytest.approx(5.0, rel=RELATIVE)
    assert rate == pytest.approx(-0.1, rel=1e-12)
    assert thrust == pytest.approx(-1e6 * 0.1 + 1e5 * 0.1, rel=1e-12)
    assert force[1] == pytest.approx(thrust * np.array([0.6, 0, 0.8]), rel=1e-12)
    assert force[0] == pytest.approx(-force[1], rel=RELATIVE)
    assert np.abs(torque).max() == 0.0  # the pins are the reference points


def test_mechanical_energy_of_a_spinning_offset_body():
    from ploughsim.laws.mechanism import mechanical_energy_law

    # CG 1 m along local x, body turned 90 deg about z (CG at world +y), spinning at
    # 2 rad/s about z with its reference point at rest: v_G = 2 m/s
    rotation = np.array([[[0.0, -1, 0], [1, 0, 0], [0, 0, 1]]])
    inertia = np.array([np.diag([10.0, 20.0, 30.0])])
    potential, kinetic = mechanical_energy_law(
        np.array([[0.0, 0, 5]]),
        rotation,
        np.zeros((1, 3)),
        np.array([[0.0, 0, 2]]),
        np.array([[1.0, 0, 0]]),
        np.array([100.0]),
        np.array([50.0]),
        inertia,
    )
    assert potential == pytest.approx(100.0 * 5.0, rel=RELATIVE)
    assert kinetic == pytest.approx(0.5 * 50.0 * 4.0 + 0.5 * 30.0 * 4.0, rel=RELATIVE)


def test_trench_floor_interpolates_the_cut_and_tilts_across():
    from ploughsim.laws.trench import trench_floor_law

    xs = np.array([0.0, 1.0, 3.0, 0.0])  # the last entry is unused capacity
    zs = np.array([-2.0, -2.2, -1.8, 0.0])
    ys = np.array([0.0, 0.1, 0.3, 0.0])
    cross = np.array([0.0, 0.02, 0.04, 0.0])
    # 1.5 m: a quarter of the way from the second to the third station
    height = -2.2 + 0.25 * 0.4
    centre, tilt = 0.1 + 0.25 * 0.2, 0.02 + 0.25 * 0.02
    assert trench_floor_law(xs, zs, ys, cross, 3, 0.1, 1.5, 0.0, False) == pytest.approx(height)
    assert trench_floor_law(xs, zs, ys, cross, 3, 0.1, 1.5, 2.0, True) == pytest.approx(
        height + tilt * (2.0 - centre)
    )
    # behind the start at the steady slope, ahead of the last station held level
    assert trench_floor_law(xs, zs, ys, cross, 3, 0.1, -2.0, 0.0, False) == pytest.approx(-2.2)
    assert trench_floor_law(xs, zs, ys, cross, 3, 0.1, 7.0, 0.3, True) == pytest.approx(-1.8)


def test_step_ridge_and_trough_against_closed_forms():
    from ploughsim.terrain.features import Ridge, Step, Trough

    step = Step(position=10.0, step_height=0.8, width=4.0)
    ridge = Ridge(position=0.0, ridge_height=0.5, width=2.0, heading=0.3)
    trough = Trough(position=-5.0, trough_depth=0.4, width=3.0)
    # quarter-way up the step ramp: (H/2)(1 + sin(pi (s - p)/w)) at s - p = -1 m
    assert terrain_point(step.encoded()[None, :], 9.0, 7.0)[0] == pytest.approx(
        0.4 * (1.0 + math.sin(-math.pi / 4.0))
    )
    assert terrain_point(step.encoded()[None, :], 20.0, 0.0) == (0.8, 0.0, 0.0)
    s = 0.4 * math.cos(0.3) + 0.2 * math.sin(0.3)
    h, hx, hy = terrain_point(ridge.encoded()[None, :], 0.4, 0.2)
    assert h == pytest.approx(0.25 * (1.0 + math.cos(2 * math.pi * s / 2.0)), abs=1e-14)
    slope = -math.pi * 0.5 / 2.0 * math.sin(2 * math.pi * s / 2.0)
    assert (hx, hy) == pytest.approx((slope * math.cos(0.3), slope * math.sin(0.3)), abs=1e-14)
    assert terrain_point(trough.encoded()[None, :], -5.0, 0.0)[0] == pytest.approx(-0.4)
    # the three summed, as a composite seabed encodes them
    terrain = CompositeTerrain((step, ridge, trough))
    assert terrain.height(9.0, 0.1) == pytest.approx(
        sum(terrain_point(c.encoded()[None, :], 9.0, 0.1)[0] for c in (step, ridge, trough))
    )
