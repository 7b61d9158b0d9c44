"""Layered soil profiles: property functions, slicing, route blending and the deck section."""

from __future__ import annotations

import math
import tomllib

import numpy as np
import pytest
from pydantic import ValidationError

from ploughsim.build.soil_profile import build_profile
from ploughsim.deck.soil_profile_schema import SoilProfileSection
from ploughsim.soil.profile import (
    PROPERTY_NAMES,
    BlendedProperty,
    ConstantProperty,
    LinearProperty,
    RouteSoilProfile,
    ScaledProperty,
    SoilLayer,
    SoilProfile,
    TabulatedProperty,
)

DEGREE = math.pi / 180.0


def _numeric_mean(function, top, bottom, points=200_001):
    depths = np.linspace(top, bottom, points)
    return np.trapezoid(function.value(depths), depths) / (bottom - top)


def _sand_over_clay(friction_gradient=-2.0 * DEGREE):
    sand = SoilLayer(
        0.0,
        0.5,
        "sand",
        9.5e3,
        friction_angle=LinearProperty(36.0 * DEGREE, friction_gradient, 0.0),
        permeability=1e-4,
    )
    clay = SoilLayer(
        0.5,
        math.inf,
        "clay",
        7.0e3,
        undrained_shear_strength=TabulatedProperty((0.5, 3.0), (5e3, 20e3)),
    )
    return SoilProfile((sand, clay))


# --- property functions -------------------------------------------------------------


def test_linear_mean_is_the_value_at_mid_depth():
    linear = LinearProperty(reference_value=10.0, gradient=4.0, reference_depth=0.5)
    # p(z) = 10 + 4 (z - 0.5); mid-depth of [0.7, 1.9] is 1.3 -> 10 + 4 * 0.8 = 13.2
    assert linear.mean(0.7, 1.9) == pytest.approx(13.2)
    assert linear.mean(0.7, 1.9) == pytest.approx(float(linear.value(1.3)))
    assert linear.mean(0.7, 1.9) == pytest.approx(_numeric_mean(linear, 0.7, 1.9), rel=1e-9)


@pytest.mark.parametrize("interval", [(0.0, 4.0), (0.6, 0.9), (1.2, 2.7), (2.9, 3.4), (3.5, 6.0)])
def test_tabulated_mean_matches_fine_numerical_integration(interval):
    table = TabulatedProperty((0.5, 1.0, 2.5, 3.0), (5.0, 9.0, 4.0, 12.0))
    top, bottom = interval
    assert table.mean(top, bottom) == pytest.approx(_numeric_mean(table, top, bottom), rel=1e-8)


def test_tabulated_is_clamped_and_vectorised():
    table = TabulatedProperty((1.0, 2.0), (10.0, 20.0))
    np.testing.assert_allclose(table.value(np.array([0.0, 1.5, 5.0])), [10.0, 15.0, 20.0])
    # Below the table the value is held at 10: mean over [0, 1] is 10.
    assert table.mean(0.0, 1.0) == pytest.approx(10.0)
    assert table.mean(1.0, 1.0) == pytest.approx(10.0)  # zero thickness: value at the depth


def test_scaled_and_blended_means():
    base = LinearProperty(30.0, 2.0)
    scaled = ScaledProperty(base, 2.0 / 3.0)
    # mean of 30 + 2 z over [0, 3] is 33; 2/3 of it is 22
    assert scaled.mean(0.0, 3.0) == pytest.approx(22.0)
    blended = BlendedProperty(ConstantProperty(10.0), base, 0.25)
    # 0.75 * 10 + 0.25 * 33 = 15.75
    assert blended.mean(0.0, 3.0) == pytest.approx(15.75)


def test_tabulated_refuses_unsorted_depths():
    with pytest.raises(ValueError, match="increase"):
        TabulatedProperty((1.0, 0.5), (1.0, 2.0))


# --- layers and profiles ------------------------------------------------------------


def test_layer_defaults_by_kind():
    profile = _sand_over_clay()
    sand, clay = profile.layers
    assert sand.undrained_shear_strength.mean(0.0, 0.5) == 0.0
    assert sand.adhesion.mean(0.0, 0.5) == 0.0
    # delta = 2/3 phi by default
    assert sand.interface_friction_angle.mean(0.0, 0.5) == pytest.approx(
        2.0 / 3.0 * sand.friction_angle.mean(0.0, 0.5)
    )
    assert clay.friction_angle.mean(1.0, 2.0) == 0.0
    assert clay.interface_friction_angle.mean(1.0, 2.0) == 0.0
    # adhesion = 0.5 s_u by default
    assert clay.adhesion.mean(1.0, 2.0) == pytest.approx(0.5 * 11e3)


def test_sand_layer_needs_a_friction_angle_and_clay_a_strength():
    with pytest.raises(ValueError, match="friction_angle"):
        SoilLayer(0.0, 1.0, "sand", 9e3, permeability=1e-4)
    with pytest.raises(ValueError, match="undrained_shear_strength"):
        SoilLayer(0.0, 1.0, "clay", 7e3)


def test_profile_refuses_gaps_overlaps_and_a_non_zero_first_top():
    sand = SoilLayer(0.0, 0.5, "sand", 9e3, friction_angle=0.6, permeability=1e-4)
    gap = SoilLayer(0.6, math.inf, "clay", 7e3, undrained_shear_strength=10e3)
    overlap = SoilLayer(0.4, math.inf, "clay", 7e3, undrained_shear_strength=10e3)
    with pytest.raises(ValueError, match="layer 1.*gap"):
        SoilProfile((sand, gap))
    with pytest.raises(ValueError, match="layer 1.*overlap"):
        SoilProfile((sand, overlap))
    with pytest.raises(ValueError, match="layer 0"):
        SoilProfile((gap,))


@pytest.mark.parametrize("cut_depth", [0.05, 0.5, 0.83, 1.0, 2.37, 4.0])
def test_slices_cover_the_cut_exactly_and_split_at_boundaries(cut_depth):
    profile = _sand_over_clay()
    slices = profile.slices(cut_depth, maximum_thickness=0.1)
    assert slices[0].top == 0.0
    assert slices[-1].bottom == cut_depth
    for upper, lower in zip(slices[:-1], slices[1:], strict=True):
        assert upper.bottom == lower.top
    assert all(piece.thickness <= 0.1 + 1e-12 for piece in slices)
    if cut_depth > 0.5:
        assert any(piece.bottom == 0.5 for piece in slices)  # the boundary is a slice edge
    assert all((piece.kind == "sand") == (piece.bottom <= 0.5) for piece in slices)
    # The thickness-weighted mean of the slices is the profile average.
    average = profile.average(cut_depth)
    for name in PROPERTY_NAMES:
        weighted = sum(getattr(piece, name) * piece.thickness for piece in slices) / cut_depth
        assert weighted == pytest.approx(average[name], rel=1e-12, abs=1e-15)


def test_slice_properties_are_exact_means():
    profile = _sand_over_clay()
    slices = profile.slices(1.0, maximum_thickness=0.25)
    clay_slices = [piece for piece in slices if piece.kind == "clay"]
    # The clay from 0.5 to 1.0 m is cut in two 0.25 m slices; s_u rises 6 kPa per metre
    # from 5 kPa at 0.5 m, so the first slice has s_u at 0.625 m = 5 + 6 * 0.125 = 5.75 kPa.
    assert [(piece.top, piece.bottom) for piece in clay_slices] == [(0.5, 0.75), (0.75, 1.0)]
    assert clay_slices[0].undrained_shear_strength == pytest.approx(5.75e3)
    assert clay_slices[0].adhesion == pytest.approx(0.5 * 5.75e3)
    sand_slice = slices[0]
    # phi = 36 - 2 z deg, slice [0, 0.25]: 36 - 2 * 0.125 = 35.75 deg
    assert sand_slice.friction_angle == pytest.approx(35.75 * DEGREE)


def test_constant_layer_gives_one_slice_and_shallow_cut_none():
    uniform = SoilProfile(
        (SoilLayer(0.0, math.inf, "sand", 9e3, friction_angle=0.6, permeability=1e-4),)
    )
    assert len(uniform.slices(2.5)) == 1
    assert uniform.slices(0.0) == []
    assert uniform.slices(-0.1) == []
    assert uniform.average(0.0)["friction_angle"] == pytest.approx(0.6)


def test_average_and_vertical_effective_stress():
    profile = _sand_over_clay()
    average = profile.average(1.5)
    # unit weight: (9.5 * 0.5 + 7 * 1.0) / 1.5 kN/m3
    assert average["unit_weight"] == pytest.approx((9.5e3 * 0.5 + 7e3 * 1.0) / 1.5)
    assert profile.vertical_effective_stress(1.5) == pytest.approx(9.5e3 * 0.5 + 7e3 * 1.0)
    # s_u only in the clay: mean over [0.5, 1.5] is s_u(1.0) = 8 kPa, weight 1/1.5
    assert average["undrained_shear_strength"] == pytest.approx(8e3 / 1.5)


def test_negative_extrapolated_property_is_refused():
    # phi falls 40 deg per metre: negative below 0.9 m in the open last layer.
    sand = SoilLayer(
        0.0,
        math.inf,
        "sand",
        9e3,
        friction_angle=LinearProperty(36 * DEGREE, -40 * DEGREE),
        permeability=1e-4,
    )
    with pytest.raises(ValueError, match="friction_angle"):
        SoilProfile((sand,)).slices(2.0)


# --- along the route ----------------------------------------------------------------


def _uniform_sand(friction_degrees, bottom=0.8):
    top_layer = SoilLayer(
        0.0, bottom, "sand", 9e3, friction_angle=friction_degrees * DEGREE, permeability=1e-4
    )
    clay = SoilLayer(bottom, math.inf, "clay", 7e3, undrained_shear_strength=20e3)
    return SoilProfile((top_layer, clay))


def test_route_interpolates_halfway_between_stations_of_the_same_structure():
    route = RouteSoilProfile((100.0, 300.0), (_uniform_sand(30.0), _uniform_sand(40.0)))
    halfway = route.slices(1.2, distance=200.0)
    first = route.profiles[0].slices(1.2)
    second = route.profiles[1].slices(1.2)
    assert [(p.top, p.bottom) for p in halfway] == [(p.top, p.bottom) for p in first]
    for blended, one, two in zip(halfway, first, second, strict=True):
        for name in PROPERTY_NAMES:
            expected = 0.5 * (getattr(one, name) + getattr(two, name))
            assert getattr(blended, name) == pytest.approx(expected)
    assert halfway[0].friction_angle == pytest.approx(35.0 * DEGREE)
    # A quarter of the way: 30 + 0.25 * 10 = 32.5 deg.
    assert route.slices(1.2, 150.0)[0].friction_angle == pytest.approx(32.5 * DEGREE)
    # Beyond the end stations the end profiles apply.
    assert route.slices(1.2, 0.0)[0].friction_angle == pytest.approx(30.0 * DEGREE)
    assert route.slices(1.2, 900.0)[0].friction_angle == pytest.approx(40.0 * DEGREE)


def test_route_takes_the_nearer_station_when_structures_differ():
    route = RouteSoilProfile((0.0, 100.0), (_uniform_sand(30.0, 0.8), _uniform_sand(40.0, 0.6)))
    assert route.profile_at(49.0) is route.profiles[0]
    assert route.profile_at(51.0) is route.profiles[1]
    # Averages are still linear: at 25 m, 0.75 * first + 0.25 * second.
    average = route.average(1.0, 25.0)
    first, second = route.profiles[0].average(1.0), route.profiles[1].average(1.0)
    assert average["friction_angle"] == pytest.approx(
        0.75 * first["friction_angle"] + 0.25 * second["friction_angle"]
    )


def test_single_station_route_is_uniform():
    route = RouteSoilProfile((0.0,), (_uniform_sand(33.0),))
    assert route.slices(1.0, -50.0) == route.slices(1.0, 5e3)
    with pytest.raises(ValueError, match="station 1"):
        RouteSoilProfile((10.0, 10.0), (_uniform_sand(30.0), _uniform_sand(31.0)))


# --- deck section -------------------------------------------------------------------

VALID = """
maximum_slice_thickness = 0.1

[[layers]]
top = 0.0
bottom = 0.5
kind = "sand"
submerged_unit_weight = "9.5 kN/m^3"
dry_unit_weight = "16 kN/m^3"
friction_angle = { top = "36 deg", gradient = "-2 deg/m" }
interface_friction_angle = "24 deg"
permeability = "1e-4 m/s"

[[layers]]
top = 0.5
kind = "clay"
submerged_unit_weight = "7 kN/m^3"
undrained_shear_strength = { depth = [0.5, 3.0], value = ["5 kPa", "20 kPa"] }
adhesion_factor = 0.5
"""


def _refusal(text: str) -> str:
    with pytest.raises(ValidationError) as error:
        SoilProfileSection.model_validate(tomllib.loads(text))
    return str(error.value)


def test_valid_deck_section_parses_and_builds(tmp_path):
    section = SoilProfileSection.model_validate(tomllib.loads(VALID))
    sand, clay = section.layers
    assert sand.friction_angle.top == pytest.approx(36 * DEGREE)
    assert sand.friction_angle.gradient == pytest.approx(-2 * DEGREE)
    profile = build_profile(section, tmp_path, submerged=True)
    assert isinstance(profile, SoilProfile)
    slices = profile.slices(1.0)
    assert slices[0].unit_weight == pytest.approx(9.5e3)
    assert slices[0].friction_angle == pytest.approx(35.9 * DEGREE)  # 36 - 2 * 0.05
    assert slices[-1].undrained_shear_strength == pytest.approx(5e3 + 6e3 * 0.45)  # at 0.95 m
    assert slices[-1].adhesion == pytest.approx(0.5 * slices[-1].undrained_shear_strength)
    # The dumped section validates again to the same section (used by with_changes).
    assert SoilProfileSection.model_validate(section.model_dump()) == section
    # Onshore the clay layer needs its dry unit weight.
    with pytest.raises(ValueError, match=r"layers\[1\]\.dry_unit_weight"):
        build_profile(section, tmp_path, submerged=False)


def test_gradient_written_in_the_value_unit_is_per_metre():
    text = VALID.replace('gradient = "-2 deg/m"', 'gradient = "-2 deg"')
    section = SoilProfileSection.model_validate(tomllib.loads(text))
    assert section.layers[0].friction_angle.gradient == pytest.approx(-2 * DEGREE)


def test_gap_between_layers_is_refused_with_the_key():
    message = _refusal(VALID.replace("top = 0.5", "top = 0.6"))
    assert "layers[1].top" in message and "gap" in message


def test_friction_angle_out_of_range_is_refused_with_the_key_and_range():
    message = _refusal(VALID.replace('top = "36 deg"', 'top = "55 deg"'))
    assert "layers[0].friction_angle" in message
    assert "between 0 deg and 50 deg" in message


def test_interface_friction_above_friction_angle_is_refused():
    message = _refusal(
        VALID.replace(
            'interface_friction_angle = "24 deg"', 'interface_friction_angle = "35.5 deg"'
        )
    )
    # phi = 36 - 2 z: 35 deg at the layer bottom (0.5 m), below delta = 35.5 deg
    assert "layers[0].interface_friction_angle" in message
    assert "friction_angle (35 deg)" in message


@pytest.mark.parametrize(
    ("change", "key"),
    [
        (("adhesion_factor = 0.5", 'friction_angle = "20 deg"'), "layers[1].friction_angle"),
        (("top = 0.5\n", "top = 0.5\nbottom = 3.0\n"), "layers[1].bottom"),
        (
            ('value = ["5 kPa", "20 kPa"]', 'value = ["5 kPa", "700 kPa"]'),
            "layers[1].undrained_shear_strength",
        ),
        (('"9.5 kN/m^3"', '"35 kN/m^3"'), "layers[0].submerged_unit_weight"),
        (('"1e-4 m/s"', '"2 m/s"'), "layers[0].permeability"),
        (('kind = "clay"', 'kind = "gravel"'), "kind"),
        (('permeability = "1e-4 m/s"', 'permeability = "1e-4 m/s"\ncolour = "red"'), "colour"),
    ],
)
def test_other_invalid_sections_name_the_key(change, key):
    message = _refusal(VALID.replace(*change))
    assert key in message


def test_cpt_and_station_sections_build(tmp_path):
    depth = np.arange(0.05, 2.0, 0.05)
    rows = ["depth [m],qc [MPa],fs [kPa],u2 [kPa]"]
    rows += [f"{z:.2f},{6.0 + z:.3f},45,0" for z in depth]
    (tmp_path / "cpt.csv").write_text("\n".join(rows) + "\n")
    text = """
    [[stations]]
    distance = 0.0
    [[stations.layers]]
    top = 0.0
    kind = "sand"
    submerged_unit_weight = "9 kN/m^3"
    friction_angle = "30 deg"
    permeability = "1e-4 m/s"

    [[stations]]
    distance = "1 km"
    [stations.cpt]
    file = "cpt.csv"
    submerged_unit_weight = "9 kN/m^3"
    [stations.cpt.overrides]
    permeability = "3e-4 m/s"
    """
    section = SoilProfileSection.model_validate(tomllib.loads(text))
    route = build_profile(section, tmp_path, submerged=True)
    assert isinstance(route, RouteSoilProfile)
    assert route.distances == (0.0, 1000.0)
    far = route.slices(1.0, 1000.0)
    assert {piece.kind for piece in far} == {"sand"}
    assert all(piece.permeability == pytest.approx(3e-4) for piece in far)


def test_cpt_section_refuses_a_bad_cone_factor_and_file_kind():
    base = '[cpt]\nfile = "site.ags"\nsubmerged_unit_weight = "9 kN/m^3"\n'
    assert "cpt.cone_factor" in _refusal(base + "cone_factor = 25\n")
    assert "cpt.file" in _refusal(base.replace("site.ags", "site.xlsx"))
    message = _refusal(base + '[cpt.overrides]\nfriction_angle = "60 deg"\n')
    assert "overrides.friction_angle" in message
    assert "exactly one" in _refusal(base + VALID.split("maximum_slice_thickness = 0.1")[1])


def test_module_docstring_examples_are_valid():
    import textwrap

    from ploughsim.deck import soil_profile_schema

    blocks = soil_profile_schema.__doc__.split("::\n")[1:]
    assert len(blocks) == 3
    for block in blocks:
        lines = []
        for line in block.splitlines()[1:]:
            if line.strip() and not line.startswith("    "):
                break  # end of the indented example
            lines.append(line)
        raw = tomllib.loads(textwrap.dedent("\n".join(lines)))
        SoilProfileSection.model_validate(raw["soil"]["profile"])
