"""Design loads are properties of the plough, not of the contact discretisation.

Independent references: the one-point closed-form statics of ``test_statics.py`` (a shoe
on its pin passes the bed's resultant through the pin, so any number of points on a
pivoting shoe has the statics of one point at the pin), and Gazetas' footing formula
against the circular footing of equal area.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import ploughsim
from ploughsim.model.contact import rectangular_footing_stiffness

#: Depths over the pipeline plough's reachable range on the flat-sand deck [m] (below
#: about 1.15 m the shoes cannot reach the bed; the share is 2.6 m high).
DEPTHS = [1.2, 1.6, 2.0, 2.3, 2.5]


def design_loads(scenario) -> np.ndarray:
    """Tow force, port skid normal force, joint force (x, z) and cylinder thrust [N]."""
    steady = ploughsim.steady_state(scenario)
    joint = steady.skid_arm_joint_force[0]
    return np.array(
        [
            steady.tow_force,
            steady.skid_normal_force[0],
            joint[0],
            joint[2],
            steady.depth_cylinder_force[0],
        ]
    )


@pytest.fixture(scope="module")
def flat_sand():
    return ploughsim.load_scenario("examples/flat_sand.toml")


@pytest.mark.parametrize("depth", DEPTHS)
def test_loads_do_not_depend_on_the_number_of_shoe_contact_points(flat_sand, depth):
    """1, 3 and 5 points per pivoting shoe give the same loads.

    Measured: the same to 1e-9 of the skid load at every depth (the shoe settles flat and
    each point carries its share). The tolerance, 1 % of the skid load (the issue's
    limit), still catches the rigid shoe, which rocks onto one corner: 3 points against
    1 moved the cylinder thrust by 760 kN at 1.2 m and 325 kN at 2.0 m.
    """
    loads = [
        design_loads(
            flat_sand.with_changes(
                {"control.target_depth": depth, "plough.skids.shoe_contact_points": points}
            )
        )
        for points in (1, 3, 5)
    ]
    scale = loads[0][1]  # the skid normal force: the load the shoe puts through the arm
    for other in loads[1:]:
        assert np.max(np.abs(other - loads[0])) < 0.01 * scale


def test_the_rigid_shoe_still_rocks_onto_a_corner(flat_sand):
    """The rigid mount stays available, and is what the pivot fixes."""
    rigid = {"plough.skids.shoe_mount": "rigid", "control.target_depth": 2.0}
    one = design_loads(flat_sand.with_changes({**rigid, "plough.skids.shoe_contact_points": 1}))
    three = design_loads(flat_sand.with_changes({**rigid, "plough.skids.shoe_contact_points": 3}))
    assert abs(three[4] - one[4]) > 0.5 * one[1]


@pytest.mark.parametrize("element", ["plough.skids", "plough.heel"])
@pytest.mark.parametrize("depth", [1.6, 2.0, 2.3])
def test_the_stiffness_effect_is_the_sinkage_and_vanishes_as_the_contact_stiffens(
    flat_sand, element, depth
):
    """Loads move with contact stiffness only through the sinkage, first order in 1/k.

    The sinkage is real geometry (a shoe 40 mm into the bed sets the arm at another
    angle for the same share depth), so the loads do depend on the bearing stiffness;
    the README's table gives how much. What must hold is that the dependence is the
    sinkage's: from x4 to x16 the loads change by a quarter (within 10 %) of their change
    from x1 to x4. A law whose forces depended on the penalty itself would not scale so.
    Also the tow force (set by soil and friction, not geometry) stays within 2 %.
    """
    key = f"{element}.contact_stiffness"
    base = flat_sand.with_changes({"control.target_depth": depth})
    stiffness = getattr(base.deck.plough, element.split(".")[1]).contact_stiffness
    loads = {
        factor: design_loads(base.with_changes({key: stiffness * factor}))
        for factor in (0.25, 1.0, 4.0, 16.0)
    }
    scale = loads[1.0][1]
    change_first = loads[4.0] - loads[1.0]
    change_second = loads[16.0] - loads[4.0]
    assert (
        np.max(np.abs(change_second - 0.25 * change_first))
        < 0.1 * np.max(np.abs(change_first)) + 1e-4 * scale
    )
    assert loads[0.25][0] == pytest.approx(loads[4.0][0], rel=0.02)


def test_gazetas_footing_matches_the_circular_footing_of_equal_area():
    """A square footing is close to the circle of equal area, K = 4 G R / (1 - nu).

    Gazetas' fit for the square (chi = 1) gives 4.54 G L / (1 - nu), the circle
    4.51 G L / (1 - nu): within 1 %.
    """
    shear_modulus, poisson, side = 15e6, 0.3, 2.0
    circle = 4.0 * shear_modulus * side / math.sqrt(math.pi) / (1.0 - poisson)
    square = rectangular_footing_stiffness(shear_modulus, poisson, side, side)
    assert square == pytest.approx(circle, rel=0.01)


@pytest.mark.parametrize(
    ("preset", "length", "width", "shear_modulus"),
    [
        ("pipeline-plough-180t", 2.5, 1.0, 15e6),
        ("cable-plough-18t", 1.0, 0.3, 15e6),
        ("onshore-prototype", 1.0, 0.4, 10e6),
    ],
)
def test_preset_heel_stiffness_is_the_documented_footing(preset, length, width, shear_modulus):
    """The presets' heel stiffness is Gazetas' footing for the values their comments state."""
    from ploughsim.deck.presets import load_preset

    heel = load_preset("ploughs", preset)["heel"]
    assert heel["width"] == width
    expected = rectangular_footing_stiffness(shear_modulus, 0.3, length, width)
    assert heel["contact_stiffness"] == pytest.approx(expected, rel=0.005)
