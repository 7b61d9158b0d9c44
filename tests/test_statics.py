"""Hand statics, the seed's eq. (1) and the lumped tow-force form, against closed forms.

The closed forms are written here from first principles (planar force and moment
balance of the plough and of one skid arm) and take from the model only the solved
geometry (point positions) - never its forces.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from towing import steady_with_horizontal_towline

import ploughsim
from ploughsim.build import build_plough_model
from ploughsim.model.geometry import configuration

G = 9.80665
WATER_UNIT_WEIGHT = 1025.0 * G


def point_contact_scenario(**changes):
    base = ploughsim.load_scenario("examples/flat_sand.toml")
    settings = {
        "plough.skids.shoe_contact_points": 1,
        "plough.heel.contact_points": 1,
        "towline.kind": "rigid",
        "solver.duration": 20.0,
    }
    settings.update(changes)
    return base.with_changes(settings)


def sand_share_resistance(deck, depth, speed):
    """Cathie & Wintgens form with the cavitation-capped rate term, written independently."""
    soil = deck.soil
    static = soil.static_coefficient * soil.submerged_unit_weight * depth**3
    darcy = soil.rate_coefficient * WATER_UNIT_WEIGHT * speed / soil.permeability * depth**3
    cap = (
        soil.cavitation_coefficient
        * WATER_UNIT_WEIGHT
        * (deck.seabed.water_depth + 10.3)
        * depth**2
    )
    return static + 1.0 / (1.0 / darcy + 1.0 / cap)


def closed_form(scenario, steady):
    """Planar statics of the plough and of the port skid arm.

    Returns tow tension, skid normal force per skid, cylinder thrust and the arm's hinge
    force on the frame in body axes (x, z).
    """
    deck = scenario.deck
    model = build_plough_model(scenario)
    geometry = model.geometry
    config = configuration(geometry, steady.coordinates)
    depth = steady.share_depth
    speed = deck.vessel.speed
    # Friction and share resistance are regularised below 5 mm/s; at the tow speed the
    # laws give mu * speed / sqrt(speed^2 + eps^2) of full Coulomb.
    sliding = speed / math.hypot(speed, 0.005)
    mu_skid = deck.plough.skids.friction_coefficient * sliding
    mu_heel = deck.plough.heel.friction_coefficient * sliding
    horizontal = sand_share_resistance(deck, depth, speed) * sliding
    vertical = deck.soil.vertical_force_ratio * horizontal / sliding

    tip = config.body.position
    shoe = config.arms[0].point(geometry.shoe_centres[0])
    heel = config.body.point(geometry.heel_points[0])
    bridle = config.body.point(geometry.tow_point)
    lever = depth / 3.0
    forward = config.body.rotation[:, 0] / np.linalg.norm(config.body.rotation[:2, 0])
    share_point = tip + np.array(
        [-lever / math.tan(deck.plough.share.penetration_angle) * forward[0], 0, lever]
    )
    towline = steady.vessel_position - bridle
    psi = math.atan2(towline[2], towline[0])
    weights = [
        (data.submerged_weight, pose.point(data.centre_of_gravity))
        for data, pose in zip(geometry.bodies, config.poses, strict=True)
    ]

    def moment(point, fx, fz):  # about the share tip, y component: r_z F_x - r_x F_z
        r = point - tip
        return r[2] * fx - r[0] * fz

    # Unknowns [N_skids_total, N_heel, T]: x-force, z-force, moment about the tip.
    matrix = np.array(
        [
            [-mu_skid, -mu_heel, math.cos(psi)],
            [1.0, 1.0, math.sin(psi)],
            [
                moment(shoe, -mu_skid, 1.0),
                moment(heel, -mu_heel, 1.0),
                moment(bridle, math.cos(psi), math.sin(psi)),
            ],
        ]
    )
    weight_total = sum(w for w, _ in weights)
    rhs = np.array(
        [
            horizontal,
            weight_total + vertical,
            -moment(share_point, -horizontal, -vertical)
            - sum(moment(p, 0.0, -w) for w, p in weights),
        ]
    )
    skids_total, heel_force, tension = np.linalg.solve(matrix, rhs)

    # Port arm: moments about its hinge give the cylinder thrust, the sum the hinge force.
    normal = skids_total / 2.0
    hinge = config.arms[0].position
    # the port arm with its shoe (on its pin, which the contact resultant passes through)
    arm_weight, arm_cg = skid_assembly_weight(weights[2], weights[4])
    frame_pin = config.frame.point(geometry.depth_cylinder_frame_pins[0])
    arm_pin = config.arms[0].point(geometry.depth_cylinder_arm_pins[0])
    unit = (arm_pin - frame_pin) / np.linalg.norm(arm_pin - frame_pin)  # thrust on the arm

    def hinge_moment(point, fx, fz):
        r = point - hinge
        return r[2] * fx - r[0] * fz

    applied = hinge_moment(shoe, -mu_skid * normal, normal) + hinge_moment(arm_cg, 0.0, -arm_weight)
    thrust = -applied / hinge_moment(arm_pin, unit[0], unit[2])
    on_arm = np.array([-mu_skid * normal, normal - arm_weight]) + thrust * unit[[0, 2]]
    return tension, normal, thrust, on_arm, psi


def skid_assembly_weight(arm, shoe):
    """Submerged weight [N] and centre of gravity [m] of an arm and its shoe together."""
    (arm_weight, arm_cg), (shoe_weight, shoe_cg) = arm, shoe
    total = arm_weight + shoe_weight
    return total, (arm_weight * arm_cg + shoe_weight * shoe_cg) / total


@pytest.fixture(scope="module", params=[1, 3], ids=["one-point shoes", "three-point shoes"])
def statics(request):
    # A shoe on its pin passes its contact resultant through the pin, so the statics of
    # three points on a pivoting shoe are those of one point at the shoe centre.
    scenario = point_contact_scenario(**{"plough.skids.shoe_contact_points": request.param})
    steady = ploughsim.steady_state(scenario)
    expected = closed_form(scenario, steady)
    return scenario, steady, expected


def test_steady_state_matches_hand_statics(statics):
    _, steady, (tension, normal, thrust, on_arm, _) = statics
    assert steady.tow_force == pytest.approx(tension, rel=0.01)
    assert steady.skid_normal_force[0] == pytest.approx(normal, rel=0.01)
    assert steady.depth_cylinder_force[0] == pytest.approx(thrust, rel=0.01)
    # The arm's force on the frame is the sum of the other loads on the arm.
    joint = steady.skid_arm_joint_force[0]
    pitch = steady.pitch
    joint_world = np.array(
        [
            joint[0] * math.cos(pitch) - joint[2] * math.sin(pitch),
            joint[0] * math.sin(pitch) + joint[2] * math.cos(pitch),
        ]
    )
    assert joint_world == pytest.approx(on_arm, rel=0.01)


def test_settled_time_domain_matches_hand_statics(statics, engine):
    scenario, steady, (tension, normal, thrust, on_arm, _) = statics
    results = ploughsim.simulate(scenario.with_changes({"solver.engine": engine}))
    assert results.completed
    settled = results.data.isel(time=slice(-200, None)).mean("time")
    assert_settled_matches_hand_statics(settled, tension, normal, thrust, on_arm)


def assert_settled_matches_hand_statics(settled, tension, normal, thrust, on_arm):
    """Settled mean loads against the closed form within 1 % (tow, skid, cylinder, joint)."""
    assert float(settled.tow_force) == pytest.approx(tension, rel=0.01)
    assert float(settled.skid_normal_force.sel(skid="port")) == pytest.approx(normal, rel=0.01)
    assert float(settled.depth_cylinder_force.sel(skid="port")) == pytest.approx(thrust, rel=0.01)
    joint = settled.skid_arm_joint_force.sel(skid="port").values
    assert np.hypot(joint[0], joint[2]) == pytest.approx(np.hypot(*on_arm), rel=0.01)


def test_the_cable_plough_matches_hand_statics(tmp_path):
    """The cable-plough preset at a cable depth (1.0 m) in dense sand, three-point shoes.

    Before its skid geometry was revised the model matched these statics too, but the
    cylinder carried -29 kN under a 27 kN skid load: a geometry, not a model, problem (the
    preset's sources say what changed). Now it pushes, as a depth cylinder should.
    """
    text = (Path(__file__).parent.parent / "examples" / "flat_sand.toml").read_text()
    text = text.replace("pipeline-plough-180t", "cable-plough-18t")
    deck = tmp_path / "cable.toml"
    deck.write_text(text.replace('target_depth = "2.0 m"', 'target_depth = "1.0 m"'))
    scenario = ploughsim.load_scenario(deck).with_changes(
        {"plough.heel.contact_points": 1, "towline.kind": "rigid"}
    )
    steady = ploughsim.steady_state(scenario)
    tension, normal, thrust, on_arm, _ = closed_form(scenario, steady)
    assert steady.tow_force == pytest.approx(tension, rel=0.01)
    assert steady.skid_normal_force[0] == pytest.approx(normal, rel=0.01)
    assert steady.depth_cylinder_force[0] == pytest.approx(thrust, rel=0.01)
    assert thrust > 0.5 * normal  # the cylinder holds the skid down, not up


def seed_equation_1(steady, scenario):
    """Eq. (1) of the seed paper, with its symbols mapped onto the solved geometry.

    F_y: skid normal force; l_a, beta0+theta0: hinge-to-shoe length and its angle from the
    downward vertical (forward positive); mu_s: skid friction; G, l_cm, alpha_cm0+theta0:
    arm submerged weight, hinge-to-CG length and angle; l_c, l_d: hinge to the arm pin and
    to the frame pin; gamma0-theta0: the angle between those two.
    """
    model = build_plough_model(scenario)
    geometry = model.geometry
    config = configuration(geometry, steady.coordinates)
    hinge = config.arms[0].position

    def planar(point):
        return (point - hinge)[[0, 2]]

    def from_down_vertical(vector):
        return math.atan2(vector[0], -vector[1])

    shoe = planar(config.arms[0].point(geometry.shoe_centres[0]))
    weight, cg_world = skid_assembly_weight(
        (
            geometry.arms[0].submerged_weight,
            config.arms[0].point(geometry.arms[0].centre_of_gravity),
        ),
        (geometry.shoes[0].submerged_weight, config.shoes[0].position),
    )
    cg = planar(cg_world)
    arm_pin = planar(config.arms[0].point(geometry.depth_cylinder_arm_pins[0]))
    frame_pin = planar(config.frame.point(geometry.depth_cylinder_frame_pins[0]))
    f_y = steady.skid_normal_force[0]
    l_a, beta = np.linalg.norm(shoe), from_down_vertical(shoe)
    mu_s = scenario.deck.plough.skids.friction_coefficient * (
        scenario.deck.vessel.speed / math.hypot(scenario.deck.vessel.speed, 0.005)
    )
    l_cm, alpha = np.linalg.norm(cg), from_down_vertical(cg)
    l_c, l_d = np.linalg.norm(arm_pin), np.linalg.norm(frame_pin)
    gamma = math.acos(arm_pin @ frame_pin / (l_c * l_d))
    numerator = f_y * l_a * (math.sin(beta) - mu_s * math.cos(beta)) - weight * l_cm * math.sin(
        alpha
    )
    return numerator / (l_c * math.sin(math.atan(math.sin(gamma) / (l_c / l_d - math.cos(gamma)))))


@pytest.mark.parametrize("depth", [1.3, 1.7, 2.0, 2.3])
def test_depth_cylinder_thrust_equals_seed_equation_1(depth):
    scenario = point_contact_scenario(**{"control.target_depth": depth})
    steady = ploughsim.steady_state(scenario)
    assert steady.depth_cylinder_force[0] == pytest.approx(
        seed_equation_1(steady, scenario), rel=0.01
    )


def test_lumped_form_with_horizontal_towline():
    """mu W + share terms, for one mu at skids and heel and no vertical share force."""
    scenario = point_contact_scenario(**{"soil.vertical_force_ratio": 0.0})
    scenario, steady = steady_with_horizontal_towline(scenario)
    assert abs(steady.tow_angle) < 1e-4
    deck = scenario.deck
    weight = build_plough_model(scenario).geometry.total_submerged_weight
    mu = deck.plough.skids.friction_coefficient
    assert deck.plough.heel.friction_coefficient == mu
    lumped = mu * weight + sand_share_resistance(deck, deck.control.target_depth, deck.vessel.speed)
    # Regularised friction and share laws give 0.18 % less than Coulomb at 300 m/h.
    assert steady.tow_force == pytest.approx(lumped, rel=0.005)
    assert steady.soil_force_friction == pytest.approx(mu * weight, rel=0.005)


def test_steady_solve_survives_a_newton_step_into_an_impossible_line_geometry():
    """On the sandwave deck a catenary of 229 N/m once sent Newton kilometres away (the
    catenary then cannot be solved); capped and backtracked, it converges, between the
    neighbouring weights' tow forces, as the weight's small effect should put it."""
    deck = Path(__file__).parent.parent / "examples" / "sandwaves.toml"
    base = ploughsim.load_scenario(deck)

    def tow(weight):
        line = {"kind": "catenary", "length": 250.0, "axial_stiffness": 250e6,
                "submerged_weight_per_length": weight}  # fmt: skip
        return ploughsim.steady_state(base.with_changes({"towline": line})).tow_force

    low, middle, high = tow(200.0), tow(229.0), tow(260.0)
    assert low < middle < high
    assert middle == pytest.approx(low + (high - low) * 29.0 / 60.0, rel=1e-3)
