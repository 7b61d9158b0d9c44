"""Wedge-mechanics share resistance against independent closed forms.

Strips are built by hand here (not from the share geometry module), so that these tests
check the soil mechanics alone.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from ploughsim.model.soil import dilatancy_rate_force
from ploughsim.share.strips import CuttingStrips, MouldboardFlow
from ploughsim.soil.layers import SoilSlice
from ploughsim.soil.wedge import (
    GRAVITY,
    layered_strip_force,
    minimise_over_rupture_angle,
    passive_force_terms,
    rupture_angle_upper_bound,
    wedge_factors,
)
from ploughsim.soil.wedge_model import (
    FORCE_TERMS,
    STATIC_TERMS,
    DilatancyParameters,
    WedgeMechanicsModel,
    centre_of_pressure_in_mid_plane,
    share_wedge_force,
)

radians = np.radians


def sand(top, bottom, unit_weight=9000.0, phi=35.0, delta=20.0, cohesion=0.0):
    return SoilSlice(
        top=top,
        bottom=bottom,
        kind="sand",
        unit_weight=unit_weight,
        friction_angle=radians(phi),
        interface_friction_angle=radians(delta),
        undrained_shear_strength=cohesion,
        adhesion=0.0,
        permeability=1e-4,
    )


def clay(top, bottom, unit_weight=7000.0, strength=10e3, adhesion=0.0):
    return SoilSlice(
        top=top,
        bottom=bottom,
        kind="clay",
        unit_weight=unit_weight,
        friction_angle=0.0,
        interface_friction_angle=0.0,
        undrained_shear_strength=strength,
        adhesion=adhesion,
        permeability=1e-9,
    )


def profile(*slices):
    """A slices provider: the slices clipped to the asked depth."""

    def slices_for_depth(depth):
        kept = []
        for s in slices:
            if s.top < depth:
                kept.append(
                    SoilSlice(
                        s.top,
                        min(s.bottom, depth),
                        s.kind,
                        s.unit_weight,
                        s.friction_angle,
                        s.interface_friction_angle,
                        s.undrained_shear_strength,
                        s.adhesion,
                        s.permeability,
                    )
                )
        return kept

    return slices_for_depth


def flat_blade_strips(depth, width, rake, count=8, edges=None):
    """A flat rectangular blade of rake ``rake`` cutting to ``depth`` over ``width``."""
    edges_ = (depth, depth) if edges is None else edges
    strip_width = width / count
    y = -0.5 * width + strip_width * (np.arange(count) + 0.5)
    up = np.array([-math.cos(rake), 0.0, math.sin(rake)])
    normal = np.array([math.sin(rake), 0.0, math.cos(rake)])
    return CuttingStrips(
        depth=depth,
        lateral_position=y,
        width=np.full(count, strip_width),
        cut_depth=np.full(count, depth),
        rake_angle=np.full(count, rake),
        floor_point=np.column_stack([np.zeros(count), y, np.zeros(count)]),
        face_up=np.tile(up, (count, 1)),
        normal=np.tile(normal, (count, 1)),
        soil_flow=np.tile(up, (count, 1)),
        lateral_edges=edges_,
    )


def v_share_strips(
    depth,
    base_width=0.6,
    side_slope=math.pi / 6,
    rake=math.pi / 4,
    count_half=12,
    tilt=0.44,
    vertical_sides=False,
):
    """A trapezoidal share, built on the port side and mirrored to starboard.

    Port wing strips have normals tilted outward (to port) by ``tilt``; the soil flow is
    the face-up direction made tangent to the face.
    """
    half_top = 0.5 * base_width + depth / math.tan(side_slope)
    edges_y = np.linspace(0.0, half_top, count_half + 1)
    y = 0.5 * (edges_y[1:] + edges_y[:-1])
    width = np.diff(edges_y)
    beyond = np.clip(y - 0.5 * base_width, 0.0, None)
    cut = np.clip(depth - beyond * math.tan(side_slope), 0.0, None)
    wing = y > 0.5 * base_width
    lift = depth - cut
    floor = np.column_stack([-lift / math.tan(rake), y, lift])
    up = np.tile([-math.cos(rake), 0.0, math.sin(rake)], (count_half, 1))
    normal = np.tile([math.sin(rake), 0.0, math.cos(rake)], (count_half, 1))
    normal[wing, 1] = math.sin(tilt)
    normal /= np.linalg.norm(normal, axis=1)[:, None]
    flow = up + np.array([0.0, 0.15, 0.0]) * wing[:, None]
    flow -= (flow * normal).sum(axis=1)[:, None] * normal
    flow /= np.linalg.norm(flow, axis=1)[:, None]
    mirror = np.array([1.0, -1.0, 1.0])

    def both(port, vector=False):
        starboard = port[::-1] * mirror if vector else port[::-1]
        return np.concatenate([starboard, port])

    edge = depth if vertical_sides else 0.0
    return CuttingStrips(
        depth=depth,
        lateral_position=np.concatenate([-y[::-1], y]),
        width=both(width),
        cut_depth=both(cut),
        rake_angle=np.full(2 * count_half, rake),
        floor_point=both(floor, vector=True),
        face_up=both(up, vector=True),
        normal=both(normal, vector=True),
        soil_flow=both(flow, vector=True),
        lateral_edges=(edge, edge),
    )


def mouldboard_flow(depth, base_width=0.6, side_slope=math.pi / 6):
    area = base_width * depth + depth**2 / math.tan(side_slope)
    return MouldboardFlow(
        trench_area=area,
        lift_height=0.4 + 0.3 * depth,
        ribbon_length=2.0 + depth,
        exit_direction_port=np.array([-0.6, 0.7, 0.2]),
        wetted_area=3.0 * depth,
    )


def passive_coefficient(phi):
    return math.tan(math.pi / 4 + phi / 2) ** 2


# --- 2-D law -------------------------------------------------------------------------


@pytest.mark.parametrize("phi_degrees", [20.0, 30.0, 40.0])
def test_smooth_vertical_wall_is_rankine(phi_degrees):
    phi = radians(phi_degrees)
    unit_weight, depth = 9500.0, 1.7
    solution = minimise_over_rupture_angle(radians(90.0), phi, 0.0, depth, unit_weight)
    expected = 0.5 * unit_weight * depth**2 * passive_coefficient(phi)
    assert solution.passive_force == pytest.approx(expected, rel=1e-9)
    assert solution.rupture_angle == pytest.approx(math.pi / 4 - phi / 2, abs=1e-6)
    assert solution.horizontal_force == pytest.approx(expected, rel=1e-9)
    assert solution.vertical_force == pytest.approx(0.0, abs=1e-6 * expected)


def test_smooth_vertical_wall_in_clay():
    unit_weight, depth, strength = 7000.0, 1.2, 8e3
    solution = minimise_over_rupture_angle(radians(90.0), 0.0, 0.0, depth, unit_weight, strength)
    expected = 0.5 * unit_weight * depth**2 + 2.0 * strength * depth
    assert solution.passive_force == pytest.approx(expected, rel=1e-9)
    assert solution.rupture_angle == pytest.approx(math.pi / 4, abs=1e-5)


@pytest.mark.parametrize(("phi_degrees", "delta_degrees"), [(30, 10), (35, 20), (40, 26.67)])
def test_rough_vertical_wall_is_coulomb(phi_degrees, delta_degrees):
    phi, delta = radians(phi_degrees), radians(delta_degrees)
    unit_weight, depth = 9000.0, 1.5
    coefficient = math.cos(phi) ** 2 / (
        math.cos(delta)
        * (1.0 - math.sqrt(math.sin(phi + delta) * math.sin(phi) / math.cos(delta))) ** 2
    )
    solution = minimise_over_rupture_angle(radians(90.0), phi, delta, depth, unit_weight)
    horizontal = 0.5 * unit_weight * depth**2 * coefficient * math.cos(delta)
    assert solution.horizontal_force == pytest.approx(horizontal, rel=1e-8)
    # The wall is dragged up by the soil rising along it (alpha + delta > 90 deg).
    assert solution.vertical_force == pytest.approx(horizontal * math.tan(delta), rel=1e-8)


# alpha, phi, beta*, N_gamma, N_gamma sin(alpha + delta): docs/references.md#wedge-theory,
# delta = 2/3 phi
NOTES_TABLE = [
    (30, 30, 36.0, 1.58, 1.21),
    (30, 35, 33.5, 1.78, 1.42),
    (30, 40, 30.9, 2.03, 1.70),
    (45, 30, 33.8, 1.44, 1.30),
    (45, 35, 30.9, 1.70, 1.58),
    (45, 40, 27.9, 2.06, 1.96),
    (60, 35, 26.3, 1.97, 1.96),
    (60, 40, 23.1, 2.59, 2.58),
]


def test_minimised_weight_factor_matches_notes_table():
    table = np.array(NOTES_TABLE)
    rake, phi = radians(table[:, 0]), radians(table[:, 1])
    delta = 2.0 / 3.0 * phi
    solution = minimise_over_rupture_angle(rake, phi, delta, 1.0, 1.0)  # P = N_gamma
    np.testing.assert_allclose(solution.passive_force, table[:, 3], atol=0.02)
    np.testing.assert_allclose(
        solution.passive_force * np.sin(rake + delta), table[:, 4], atol=0.02
    )
    np.testing.assert_allclose(np.degrees(solution.rupture_angle), table[:, 2], atol=0.1)


def test_minimisation_equals_brute_force_scan():
    random = np.random.default_rng(7)
    for _ in range(12):
        rake = random.uniform(radians(25), radians(100))
        phi = random.uniform(0.0, radians(42))
        delta = random.uniform(0.0, phi)
        arguments = dict(
            rake=rake,
            friction_angle=phi,
            interface_friction_angle=delta,
            depth=random.uniform(0.2, 2.0),
            unit_weight=random.uniform(6e3, 11e3),
            cohesion=random.choice([0.0, random.uniform(0, 20e3)]),
            adhesion=random.choice([0.0, random.uniform(0, 5e3)]),
            surcharge=random.uniform(0, 10e3),
            speed=random.uniform(0, 3.0),
        )
        solution = minimise_over_rupture_angle(**arguments)
        upper = float(rupture_angle_upper_bound(rake, phi, delta))
        betas = np.linspace(0.0, upper, 20001)[1:-1]
        brute = sum(passive_force_terms(rupture_angle=betas, **arguments).values()).min()
        assert solution.passive_force == pytest.approx(brute, rel=1e-6)
        assert solution.passive_force <= brute * (1 + 1e-12)


def test_factors_satisfy_the_wedge_force_balance():
    """Solve the wedge's two equilibrium equations for (P, R) and compare (N_ca check)."""
    random = np.random.default_rng(3)
    for _ in range(20):
        alpha = random.uniform(radians(20), radians(110))
        phi = random.uniform(0.0, radians(40))
        delta = random.uniform(0.0, phi)
        beta = random.uniform(0.05, float(rupture_angle_upper_bound(alpha, phi, delta)) - 0.05)
        d, gamma, c, ca, q, v = 1.3, 9e3, 6e3, 3e3, 4e3, 2.0
        surface = d * (1 / math.tan(alpha) + 1 / math.tan(beta))
        weight = 0.5 * gamma * d * surface + q * surface
        cohesion_force = c * d / math.sin(beta)
        adhesion_force = ca * d / math.sin(alpha)
        inertia_force = gamma / GRAVITY * v**2 * d * math.sin(alpha) / math.sin(alpha + beta)
        along_plane = cohesion_force + inertia_force
        # unknowns P, R:  x: P sin(a+d) - R sin(b+f) = C cos b - Ca cos a
        #                 z: P cos(a+d) + R cos(b+f) = W + C sin b + Ca sin a
        matrix = np.array(
            [
                [math.sin(alpha + delta), -math.sin(beta + phi)],
                [math.cos(alpha + delta), math.cos(beta + phi)],
            ]
        )
        rhs = np.array(
            [
                along_plane * math.cos(beta) - adhesion_force * math.cos(alpha),
                weight + along_plane * math.sin(beta) + adhesion_force * math.sin(alpha),
            ]
        )
        force, reaction = np.linalg.solve(matrix, rhs)
        terms = passive_force_terms(alpha, beta, phi, delta, d, gamma, c, ca, q, v)
        assert sum(terms.values()) == pytest.approx(force, rel=1e-10)
        factors = wedge_factors(alpha, beta, phi, delta)
        assert terms["adhesion"] == pytest.approx(ca * d * factors.adhesion, rel=1e-12)


def test_adhesion_acts_on_the_blade_along_the_face():
    rake, depth, strength, adhesion = radians(60.0), 1.0, 10e3, 4e3
    solution = minimise_over_rupture_angle(rake, 0.0, 0.0, depth, 7e3, strength, adhesion)
    assert solution.horizontal_force == pytest.approx(
        solution.passive_force * math.sin(rake) + adhesion * depth / math.tan(rake), rel=1e-12
    )
    assert solution.vertical_force == pytest.approx(
        -solution.passive_force * math.cos(rake) + adhesion * depth, rel=1e-12
    )


def test_vertical_force_sign():
    down = minimise_over_rupture_angle(radians(45.0), radians(35.0), radians(20.0), 1.0, 9e3)
    up = minimise_over_rupture_angle(radians(80.0), radians(35.0), radians(25.0), 1.0, 9e3)
    assert down.vertical_force < 0.0  # upward-positive: pulled down
    assert up.vertical_force > 0.0
    for rake, delta, sign in ((45.0, 20.0, 1.0), (80.0, 25.0, -1.0)):
        strips = flat_blade_strips(1.0, 2.0, radians(rake))
        soil = profile(sand(0.0, 5.0, delta=delta))
        result = share_wedge_force(
            strips,
            soil,
            0.2,
            side_crescents=False,
            mouldboard=None,
            dilatancy=None,
            water_depth=0.0,
        )
        assert sign * result.vertical_downward > 0.0
        assert result.horizontal > 0.0


# --- layered soil ----------------------------------------------------------------------


def test_layered_rankine_two_sands():
    upper, lower = sand(0.0, 0.7, 9500.0, 30.0, 0.0), sand(0.7, 2.0, 10500.0, 38.0, 0.0)
    depth, load = 1.6, 2e3
    result = layered_strip_force([upper, lower], radians(90.0), 0.0, load, depth=depth)
    k1, k2 = passive_coefficient(upper.friction_angle), passive_coefficient(lower.friction_angle)
    t1, t2 = 0.7, depth - 0.7
    # integral of K_p sigma_v over each layer
    first = k1 * (load * t1 + 0.5 * upper.unit_weight * t1**2)
    sigma = load + upper.unit_weight * t1
    second = k2 * (sigma * t2 + 0.5 * lower.unit_weight * t2**2)
    assert float(result.passive_force) == pytest.approx(first + second, rel=1e-9)
    assert float(result.horizontal_force) == pytest.approx(first + second, rel=1e-9)
    # moment about the tip of the trapezoidal pressure
    moment = k1 * (
        load * t1 * (t2 + t1 / 2) + 0.5 * upper.unit_weight * t1**2 * (t2 + t1 / 3)
    ) + k2 * (sigma * t2 * t2 / 2 + 0.5 * lower.unit_weight * t2**2 * t2 / 3)
    heights = result.term_heights
    computed = sum(float(result.terms[n]) * float(heights[n]) for n in result.terms)
    assert computed == pytest.approx(moment, rel=1e-8)
    assert float(result.terms["surcharge"]) == pytest.approx(load * (k1 * t1 + k2 * t2), rel=1e-9)


def test_layered_rankine_sand_over_clay():
    top = sand(0.0, 0.5, 9000.0, 32.0, 0.0, cohesion=1e3)
    bottom = clay(0.5, 3.0, 7500.0, 12e3)
    depth = 1.4
    result = layered_strip_force([top, bottom], radians(90.0), 0.0, 0.0, depth=depth)
    k = passive_coefficient(top.friction_angle)
    t1, t2 = 0.5, depth - 0.5
    # sigma_h = K_p sigma_v + 2 c sqrt(K_p), integrated
    sand_part = k * 0.5 * top.unit_weight * t1**2 + 2.0 * 1e3 * math.sqrt(k) * t1
    sigma = top.unit_weight * t1
    clay_part = sigma * t2 + 0.5 * bottom.unit_weight * t2**2 + 2.0 * 12e3 * t2
    assert float(result.passive_force) == pytest.approx(sand_part + clay_part, rel=1e-8)


def test_slicing_a_uniform_sand_does_not_change_a_raked_blade():
    rake, depth = radians(45.0), 1.5
    one = layered_strip_force([sand(0.0, 3.0)], rake, 0.0, 1e3, depth=depth)
    cuts = [0.0, 0.2, 0.5, 0.9, 1.2, 3.0]
    many = layered_strip_force(
        [sand(a, b) for a, b in zip(cuts[:-1], cuts[1:], strict=True)],
        rake,
        0.0,
        1e3,
        depth=depth,
    )
    assert float(many.horizontal_force) == pytest.approx(float(one.horizontal_force), rel=1e-9)
    assert float(many.vertical_force) == pytest.approx(float(one.vertical_force), rel=1e-9)


# --- 3-D share force --------------------------------------------------------------------


def test_flat_blade_equals_two_dimensional_formula():
    rake, depth, width = radians(50.0), 1.2, 2.5
    soil = sand(0.0, 4.0, 9000.0, 36.0, 22.0, cohesion=2e3)
    strips = flat_blade_strips(depth, width, rake, count=10)
    result = share_wedge_force(
        strips,
        profile(soil),
        0.8,
        side_crescents=False,
        mouldboard=None,
        surcharge=1.5e3,
        dilatancy=None,
        water_depth=0.0,
    )
    two_d = minimise_over_rupture_angle(
        rake,
        soil.friction_angle,
        soil.interface_friction_angle,
        depth,
        soil.unit_weight,
        2e3,
        0.0,
        1.5e3,
        0.8,
    )
    angle = rake + soil.interface_friction_angle
    assert result.horizontal == pytest.approx(two_d.passive_force * math.sin(angle) * width, 1e-10)
    assert result.vertical_downward == pytest.approx(
        two_d.passive_force * math.cos(angle) * width, rel=1e-10
    )
    assert abs(result.lateral) < 1e-9 * result.horizontal
    assert sum(result.terms.values()) == pytest.approx(result.horizontal, rel=1e-12)
    # The line of action passes through the face at the height of the resultant.
    height = (
        two_d.weight * depth / 3 + (two_d.passive_force - two_d.weight) * depth / 2
    ) / two_d.passive_force
    x_cp, z_cp = result.centre_of_pressure
    assert z_cp == pytest.approx(height, rel=1e-6)
    assert x_cp == pytest.approx(-height / math.tan(rake), rel=1e-6)


def test_flat_blade_with_crescents_equals_godwin_spoor_bracket():
    rake, depth, width, speed, load = radians(70.0), 0.8, 0.3, 1.5, 1e3
    soil = sand(0.0, 2.0, 9500.0, 38.0, 25.0, cohesion=1.5e3)
    strips = flat_blade_strips(depth, width, rake, count=4)
    result = share_wedge_force(
        strips,
        profile(soil),
        speed,
        side_crescents=True,
        mouldboard=None,
        surcharge=load,
        dilatancy=None,
        water_depth=0.0,
    )
    s = minimise_over_rupture_angle(
        rake,
        soil.friction_angle,
        soil.interface_friction_angle,
        depth,
        soil.unit_weight,
        1.5e3,
        0.0,
        load,
        speed,
    )
    m = s.rupture_distance_ratio
    bracket = width + depth * (m - (m - 1.0) / 3.0)
    angle = rake + soil.interface_friction_angle
    expected = (
        (s.weight + s.cohesion + s.surcharge) * bracket + s.inertia * (width + 0.6 * depth)
    ) * math.sin(angle)
    assert result.horizontal == pytest.approx(expected, rel=1e-10)
    crescent = (s.weight + s.cohesion + s.surcharge) * (bracket - width) * math.sin(angle)
    assert result.terms["side_crescents"] == pytest.approx(crescent, rel=1e-10)
    assert abs(result.lateral) < 1e-9 * result.horizontal


def test_flat_blade_with_adhesion_in_clay():
    rake, depth, width = radians(60.0), 1.0, 1.0
    soil = clay(0.0, 2.0, 7000.0, 10e3, adhesion=4e3)
    result = share_wedge_force(
        flat_blade_strips(depth, width, rake),
        profile(soil),
        0.0,
        side_crescents=False,
        mouldboard=None,
        dilatancy=None,
        water_depth=0.0,
    )
    two_d = minimise_over_rupture_angle(rake, 0.0, 0.0, depth, 7000.0, 10e3, 4e3)
    assert result.horizontal == pytest.approx(two_d.horizontal_force * width, rel=1e-10)
    assert -result.vertical_downward == pytest.approx(two_d.vertical_force * width, rel=1e-10)


@pytest.mark.parametrize("vertical_sides", [False, True])
def test_mirror_symmetric_share_has_no_lateral_force_or_yaw_or_roll(vertical_sides):
    strips = v_share_strips(1.2, vertical_sides=vertical_sides)
    soil = profile(sand(0.0, 0.5, 9000.0, 33.0, 20.0), clay(0.5, 5.0, 7500.0, 8e3, 2e3))
    result = share_wedge_force(
        strips,
        soil,
        0.5,
        side_crescents=True,
        mouldboard=mouldboard_flow(1.2),
        surcharge=500.0,
        dilatancy=None,
        water_depth=0.0,
    )
    magnitude = np.linalg.norm(result.force)
    assert abs(result.force[1]) < 1e-9 * magnitude
    assert abs(result.moment[0]) < 1e-9 * magnitude * strips.depth  # roll
    assert abs(result.moment[2]) < 1e-9 * magnitude * strips.depth  # yaw
    assert result.horizontal > 0.0
    assert (result.terms["side_crescents"] > 0.0) == vertical_sides
    # The centre of pressure reproduces the pitch moment.
    x_cp, z_cp = result.centre_of_pressure
    moment = np.cross([x_cp, 0.0, z_cp], result.force)
    np.testing.assert_allclose(moment, result.moment, atol=1e-9 * magnitude * strips.depth)


def test_mouldboard_terms():
    depth, speed = 1.0, 0.6
    soil = sand(0.0, 3.0, 9000.0, 35.0, 25.0)
    flow = mouldboard_flow(depth)
    strips = v_share_strips(depth)
    with_board = share_wedge_force(
        strips,
        profile(soil),
        speed,
        side_crescents=False,
        mouldboard=flow,
        dilatancy=None,
        water_depth=10.0,
    )
    without = share_wedge_force(
        strips,
        profile(soil),
        speed,
        side_crescents=False,
        mouldboard=None,
        dilatancy=None,
        water_depth=10.0,
    )
    area, lift, length = flow.trench_area, flow.lift_height, flow.ribbon_length
    exit_port = flow.exit_direction_port / np.linalg.norm(flow.exit_direction_port)
    mass_flow = soil.unit_weight / GRAVITY * area * speed
    terms = with_board.terms
    assert terms["mouldboard_momentum"] == pytest.approx(mass_flow * speed * (1 + exit_port[0]))
    assert terms["mouldboard_lift"] == pytest.approx(soil.unit_weight * area * lift)
    weight = soil.unit_weight * area * length
    friction = (
        math.tan(soil.interface_friction_angle) * weight * math.sqrt(1 - (lift / length) ** 2)
    )
    assert terms["mouldboard_weight"] == pytest.approx(friction)
    vertical = with_board.vertical_downward - without.vertical_downward
    assert vertical == pytest.approx(weight + mass_flow * speed * exit_port[2])
    assert abs(with_board.lateral) < 1e-9 * with_board.horizontal


def test_rate_add_on():
    depth, speed = 1.1, 0.3
    strips = v_share_strips(depth)
    soil = profile(sand(0.0, 3.0))
    parameters = DilatancyParameters(0.02, 0.5, 1e-4)

    def compute(water_depth):
        return share_wedge_force(
            strips,
            soil,
            speed,
            side_crescents=True,
            mouldboard=None,
            dilatancy=parameters,
            water_depth=water_depth,
        )

    onshore, offshore = compute(0.0), compute(40.0)
    assert onshore.terms["rate"] == 0.0
    expected = dilatancy_rate_force(depth, speed, 1e-4, 40.0, 0.02, 0.5)
    assert expected > 0.0
    assert offshore.terms["rate"] == pytest.approx(expected, rel=1e-12)
    assert offshore.horizontal == pytest.approx(onshore.horizontal + expected, rel=1e-12)
    assert offshore.vertical_downward == pytest.approx(onshore.vertical_downward, rel=1e-12)
    # acting at the static centre of pressure
    x_cp, z_cp = onshore.group_centre_of_pressure(STATIC_TERMS)
    np.testing.assert_allclose(
        offshore.term_moments["rate"], np.cross([x_cp, 0, z_cp], [-expected, 0, 0]), rtol=1e-9
    )


def test_centre_of_pressure_with_lateral_force_is_the_crossing_point():
    force = np.array([-3.0, 1.5, -1.0])
    point = np.array([-0.4, 0.0, 0.3])
    x, z = centre_of_pressure_in_mid_plane(force, np.cross(point, force), np.array([5.0, 0, 5.0]))
    assert (x, z) == pytest.approx((-0.4, 0.3), abs=1e-9)


# --- tabulated model --------------------------------------------------------------------


@pytest.fixture(scope="module")
def tabulated():
    design_depth = 1.5
    soil = profile(sand(0.0, 0.6, 9000.0, 34.0, 22.0), sand(0.6, 4.0, 10000.0, 38.0, 25.0))
    parameters = DilatancyParameters(0.02, 0.5, 1e-4)
    model = WedgeMechanicsModel(
        lambda depth: v_share_strips(depth, vertical_sides=True),
        mouldboard_flow,
        soil,
        design_depth,
        water_depth=30.0,
        side_crescents=True,
        surcharge=300.0,
        dilatancy=parameters,
        lateral_resistance_ratio=0.8,
    )
    return model


def test_table_matches_direct_integration(tabulated):
    grid = tabulated.table_depths
    depths = [0.5 * (grid[i] + grid[i + 1]) for i in (3, 20, 41, 50, 62)] + [0.3, 0.77, 1.41]
    for depth in depths:
        for speed in (0.0, 0.4, 1.0):
            table = tabulated.resistance(depth, speed)
            direct = tabulated.direct(depth, speed)
            assert table.forward == pytest.approx(direct.horizontal, rel=5e-3)
            assert table.vertical == pytest.approx(direct.vertical_downward, rel=5e-3)
            x_cp, z_cp = direct.group_centre_of_pressure(STATIC_TERMS)
            lever = max(depth, math.hypot(x_cp, z_cp))
            assert table.centre_of_pressure[0] == pytest.approx(x_cp, abs=5e-3 * lever)
            assert table.centre_of_pressure[1] == pytest.approx(z_cp, abs=5e-3 * lever)
            if speed > 0.0:
                # The split between terms moves with the rupture angle, which moves with
                # speed (the crescent width follows m); only the total is stationary.
                continue
            for name in FORCE_TERMS:
                assert table.terms[name] == pytest.approx(
                    direct.terms[name], rel=5e-3, abs=1e-6 * direct.horizontal
                )
            assert table.lateral_coefficient == pytest.approx(0.8 * table.static)


def test_table_limits(tabulated):
    zero = tabulated.resistance(0.0, 0.5)
    assert (zero.static, zero.rate, zero.vertical, zero.lateral_coefficient) == (0, 0, 0, 0)
    assert tabulated.resistance(-0.1, 0.5).forward == 0.0
    deep, design = tabulated.resistance(2.5, 0.5), tabulated.resistance(1.5, 0.5)
    assert deep.forward == design.forward
    assert deep.centre_of_pressure == design.centre_of_pressure
    shallow = tabulated.resistance(1e-4, 0.5)
    assert 0.0 < shallow.static < tabulated.resistance(2e-3, 0.5).static
