"""Seabed terrain: height fields, their analytic gradients, readers, and the deck section.

Reference values are independent of the code under test: central finite differences for
gradients, closed-form profiles (a cosine, a plane), hand arithmetic for the slope limits.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
import xarray
from pydantic import ValidationError
from scipy.spatial import Delaunay

from ploughsim.build.terrain import build_terrain
from ploughsim.deck.seabed_schema import SeabedSection
from ploughsim.terrain import (
    CompositeTerrain,
    GriddedBathymetry,
    Plane,
    Ridge,
    SandwaveTrain,
    Step,
    Trough,
    read_bathymetry_netcdf,
    read_bathymetry_xyz,
    slope_limits,
)

RANDOM = np.random.default_rng(20261212)


def _smooth_grid(spacing: float = 0.25) -> tuple[GriddedBathymetry, callable]:
    def surface(x, y):
        return 2.0 * np.sin(x / 10.0) * np.cos(y / 7.0) - 1.0

    x = np.arange(-20.0, 40.0 + 0.5 * spacing, spacing)
    y = np.arange(-10.0, 15.0 + 0.5 * spacing, spacing)
    nodes_x, nodes_y = np.meshgrid(x, y, indexing="ij")
    return GriddedBathymetry(x, y, surface(nodes_x, nodes_y)), surface


COMPONENTS = {
    "plane": Plane(math.radians(3.0), math.radians(-1.5)),
    "sandwave symmetric": SandwaveTrain(40.0, 2.0),
    "sandwave asymmetric, rotated": SandwaveTrain(35.0, 3.0, 0.7, math.radians(25.0), 1.1),
    "sandwave lee-steep": SandwaveTrain(12.0, 1.0, 0.2, math.radians(-60.0), -0.4),
    "sandwave tapered": SandwaveTrain(20.0, 1.5, 0.6, 0.2, 0.3, start=-30.0, end=60.0, taper=15.0),
    "sandwave start only": SandwaveTrain(20.0, 1.5, 0.4, start=10.0),
    "step up": Step(5.0, 0.8, 6.0),
    "step down, oblique": Step(-3.0, -1.2, 10.0, math.radians(40.0)),
    "ridge": Ridge(8.0, 0.6, 12.0, math.radians(-20.0)),
    "trough": Trough(-5.0, 0.7, 9.0, math.radians(70.0)),
    "grid uniform": _smooth_grid(1.0)[0],
    "grid non-uniform": GriddedBathymetry(
        np.array([-30.0, -12.0, -5.0, 0.0, 3.0, 17.0, 45.0]),
        np.array([-20.0, -4.0, 1.0, 9.0, 25.0]),
        RANDOM.normal(0.0, 1.0, (7, 5)),
    ),
}
COMPONENTS["composite"] = CompositeTerrain(
    (COMPONENTS["plane"], COMPONENTS["sandwave asymmetric, rotated"], COMPONENTS["ridge"]), 50.0
)


def _points(count: int = 200) -> tuple[np.ndarray, np.ndarray]:
    # a region that covers the grids' edges and the outside of the grids too
    return RANDOM.uniform(-45.0, 60.0, count), RANDOM.uniform(-30.0, 30.0, count)


# -- every component ------------------------------------------------------------------------
@pytest.mark.parametrize("name", COMPONENTS)
def test_gradient_matches_central_differences(name: str) -> None:
    field = COMPONENTS[name]
    x, y = _points()
    step = 1e-5
    slope_x, slope_y = field.gradient(x, y)
    difference_x = (field.height(x + step, y) - field.height(x - step, y)) / (2.0 * step)
    difference_y = (field.height(x, y + step) - field.height(x, y - step)) / (2.0 * step)
    np.testing.assert_allclose(slope_x, difference_x, rtol=1e-6, atol=1e-8)
    np.testing.assert_allclose(slope_y, difference_y, rtol=1e-6, atol=1e-8)


@pytest.mark.parametrize("name", COMPONENTS)
def test_scalar_path_equals_array_path(name: str) -> None:
    field = COMPONENTS[name]
    x, y = _points(60)
    height = field.height(x, y)
    slope_x, slope_y = field.gradient(x, y)
    normal = field.normal(x, y)
    assert normal.shape == (60, 3)
    for index in range(x.size):
        px, py = float(x[index]), float(y[index])
        value = field.height(px, py)
        assert type(value) is float
        assert value == pytest.approx(height[index], rel=1e-12, abs=1e-12)
        gradient = field.gradient(px, py)
        assert gradient == pytest.approx((slope_x[index], slope_y[index]), rel=1e-12, abs=1e-12)
        np.testing.assert_allclose(field.normal(px, py), normal[index], rtol=1e-12, atol=1e-12)
    # numpy scalars and ints are accepted too
    assert field.height(np.float64(x[0]), np.float32(y[0])) == pytest.approx(height[0], abs=1e-5)
    assert np.isfinite(field.height(1, 2))


# -- sandwaves -------------------------------------------------------------------------------
def test_symmetric_sandwave_is_a_cosine() -> None:
    wavelength, wave_height, phase, heading = 37.0, 2.4, 0.9, math.radians(15.0)
    train = SandwaveTrain(wavelength, wave_height, 0.5, heading, phase)
    x, y = _points(500)
    s = x * math.cos(heading) + y * math.sin(heading)
    expected = 0.5 * wave_height * np.cos(2.0 * math.pi * s / wavelength + phase)
    np.testing.assert_allclose(train.height(x, y), expected, rtol=0.0, atol=1e-12)
    expected_slope = (
        -0.5
        * wave_height
        * 2.0
        * math.pi
        / wavelength
        * np.sin(2.0 * math.pi * s / wavelength + phase)
    )
    np.testing.assert_allclose(
        train.gradient(x, y)[0], expected_slope * math.cos(heading), atol=1e-12
    )


@pytest.mark.parametrize("asymmetry", [0.15, 0.4, 0.5, 0.65, 0.9])
def test_sandwave_height_period_and_extreme_slopes(asymmetry: float) -> None:
    wavelength, wave_height, phase = 40.0, 2.0, 0.7
    train = SandwaveTrain(wavelength, wave_height, asymmetry, 0.0, phase)
    crest = -phase / (2.0 * math.pi) * wavelength
    trough = crest + (1.0 - asymmetry) * wavelength  # after the lee side
    assert train.height(crest, 0.0) == pytest.approx(0.5 * wave_height, abs=1e-12)
    assert train.height(trough, 0.0) == pytest.approx(-0.5 * wave_height, abs=1e-12)
    assert train.height(crest + 3.0 * wavelength, 5.0) == pytest.approx(0.5 * wave_height)
    # fine sampling over one period from the crest: the lee falls, the stoss rises
    s = crest + np.linspace(0.0, wavelength, 400_001)
    height = train.height(s, np.zeros_like(s))
    slope = train.gradient(s, np.zeros_like(s))[0]
    assert height.max() - height.min() == pytest.approx(wave_height, rel=1e-12)
    on_lee = s < trough
    assert np.all(slope[on_lee] <= 1e-12) and np.all(slope[~on_lee] >= -1e-12)
    lee_maximum = math.pi * wave_height / (2.0 * (1.0 - asymmetry) * wavelength)
    stoss_maximum = math.pi * wave_height / (2.0 * asymmetry * wavelength)
    assert -slope[on_lee].min() == pytest.approx(lee_maximum, rel=1e-8)
    assert slope[~on_lee].max() == pytest.approx(stoss_maximum, rel=1e-8)
    assert train.maximum_lee_slope == pytest.approx(lee_maximum, rel=1e-14)
    assert train.maximum_stoss_slope == pytest.approx(stoss_maximum, rel=1e-14)
    # periodic
    x = RANDOM.uniform(-500.0, 500.0, 100)
    np.testing.assert_allclose(
        train.height(x + wavelength, 0.0 * x), train.height(x, 0.0 * x), atol=1e-11
    )


def test_crest_heading_rotates_the_pattern() -> None:
    heading = math.radians(32.0)
    rotated = SandwaveTrain(30.0, 1.8, 0.65, heading, 0.4)
    across = SandwaveTrain(30.0, 1.8, 0.65, 0.0, 0.4)
    x, y = _points(300)
    along = x * math.cos(heading) + y * math.sin(heading)
    sideways = -x * math.sin(heading) + y * math.cos(heading)
    np.testing.assert_allclose(rotated.height(x, y), across.height(along, sideways), atol=1e-12)
    # the crest line through the origin's crest runs along (-sin, cos): constant height
    crest = np.linspace(-50.0, 50.0, 11)
    heights = rotated.height(-crest * math.sin(heading), crest * math.cos(heading))
    np.testing.assert_allclose(heights, heights[0], atol=1e-12)


def test_sandwave_taper_starts_on_a_flat_bed() -> None:
    full = SandwaveTrain(20.0, 1.5, 0.6, 0.0, 0.3)
    tapered = SandwaveTrain(20.0, 1.5, 0.6, 0.0, 0.3, start=10.0, end=200.0, taper=25.0)
    before = np.linspace(-100.0, 10.0, 50)
    assert np.all(tapered.height(before, 0.0 * before) == 0.0)
    assert np.all(tapered.gradient(before, 0.0 * before)[0] == 0.0)
    middle = np.linspace(35.0, 175.0, 50)
    np.testing.assert_allclose(
        tapered.height(middle, 0.0 * middle), full.height(middle, 0.0 * middle)
    )
    halfway = 22.5  # the window is 1/2 halfway through the taper
    assert tapered.height(halfway, 0.0) == pytest.approx(0.5 * full.height(halfway, 0.0))
    assert tapered.height(250.0, 3.0) == 0.0


@pytest.mark.parametrize(
    "arguments",
    [(0.0, 1.0), (-5.0, 1.0), (10.0, -1.0), (10.0, 1.0, 0.0), (10.0, 1.0, 1.0)],
)
def test_sandwave_refuses_bad_parameters(arguments) -> None:
    with pytest.raises(ValueError):
        SandwaveTrain(*arguments)
    with pytest.raises(ValueError, match="end"):
        SandwaveTrain(10.0, 1.0, start=5.0, end=5.0)


# -- features --------------------------------------------------------------------------------
def test_step_ridge_and_trough_shapes() -> None:
    step = Step(position=50.0, step_height=0.8, width=4.0)
    assert step.height(47.9, 0.0) == 0.0 and step.height(52.1, 3.0) == pytest.approx(0.8)
    assert step.height(50.0, -2.0) == pytest.approx(0.4)
    assert step.gradient(50.0, 0.0)[0] == pytest.approx(math.pi * 0.8 / (2.0 * 4.0))
    assert step.maximum_slope == pytest.approx(math.pi * 0.8 / 8.0)
    ridge = Ridge(position=10.0, ridge_height=0.6, width=8.0)
    assert ridge.height(10.0, 0.0) == pytest.approx(0.6)
    assert ridge.height(14.0, 0.0) == pytest.approx(0.0, abs=1e-15)
    assert ridge.height(20.0, 0.0) == 0.0
    assert ridge.height(12.0, 0.0) == pytest.approx(0.3)  # cos^2(pi/4) = 1/2
    assert ridge.gradient(8.0, 0.0)[0] == pytest.approx(math.pi * 0.6 / 8.0)  # steepest
    trough = Trough(position=10.0, trough_depth=0.6, width=8.0)
    x = np.linspace(0.0, 20.0, 101)
    np.testing.assert_array_equal(trough.height(x, 0.0 * x), -ridge.height(x, 0.0 * x))
    # an oblique step rises along its normal only
    oblique = Step(0.0, 1.0, 2.0, math.radians(90.0))
    assert oblique.height(1e3, 5.0) == pytest.approx(1.0)
    assert oblique.height(-1e3, -5.0) == 0.0


# -- gridded bathymetry ---------------------------------------------------------------------
def test_grid_reproduces_a_smooth_surface_within_the_bilinear_bound() -> None:
    spacing = 0.25
    grid, surface = _smooth_grid(spacing)
    x = RANDOM.uniform(-20.0, 40.0, 5000)
    y = RANDOM.uniform(-10.0, 15.0, 5000)
    error = np.abs(grid.height(x, y) - surface(x, y))
    # |f_xx| <= 2/100, |f_yy| <= 2/49 for f = 2 sin(x/10) cos(y/7) - 1
    bound = spacing**2 * (2.0 / 100.0 + 2.0 / 49.0) / 8.0
    assert error.max() <= bound
    assert error.max() < 1e-3
    nodes_x, nodes_y = np.meshgrid(grid.x, grid.y, indexing="ij")
    np.testing.assert_allclose(grid.height(nodes_x, nodes_y), surface(nodes_x, nodes_y), atol=1e-14)


def test_grid_is_clamped_outside_with_zero_normal_gradient() -> None:
    grid, _ = _smooth_grid(1.0)
    for y in (-3.3, 0.0, 7.7):
        assert grid.height(100.0, y) == pytest.approx(grid.height(40.0, y), abs=1e-14)
        slope_x, slope_y = grid.gradient(100.0, y)
        assert slope_x == 0.0
        assert slope_y == pytest.approx(grid.gradient(39.999999, y)[1], rel=1e-5)
    assert grid.height(-50.0, -50.0) == pytest.approx(grid.elevation[0, 0])
    assert grid.gradient(-50.0, -50.0) == (0.0, 0.0)
    assert grid.gradient(np.array([-50.0]), np.array([0.3]))[0][0] == 0.0


def test_netcdf_round_trip(tmp_path) -> None:
    x = np.linspace(0.0, 200.0, 41)
    y = np.linspace(-20.0, 20.0, 9)
    elevation = 0.01 * x[:, None] ** 1.5 - 0.02 * y[None, :] ** 2
    # stored as (y, x) with y decreasing, as rasters often are
    dataset = xarray.Dataset(
        {
            "elevation": (("y", "x"), elevation.T[::-1], {"units": "m"}),
            "depth": (("y", "x"), -elevation.T[::-1], {"units": "m", "positive": "down"}),
        },
        coords={"x": ("x", x, {"units": "m"}), "y": ("y", y[::-1], {"units": "metre"})},
    )
    path = tmp_path / "bathy.nc"
    dataset.to_netcdf(path)
    for variable in (None, "elevation", "depth"):
        grid = read_bathymetry_netcdf(path, variable)
        np.testing.assert_array_equal(grid.x, x)
        np.testing.assert_array_equal(grid.y, y)
        np.testing.assert_allclose(grid.elevation, elevation, atol=1e-12)
    with pytest.raises(ValueError, match="no variable"):
        read_bathymetry_netcdf(path, "height")
    dataset["x"].attrs["units"] = "degrees_east"
    dataset.to_netcdf(tmp_path / "geographic.nc")
    with pytest.raises(ValueError, match="metres"):
        read_bathymetry_netcdf(tmp_path / "geographic.nc")


def _plane(x, y):
    return 0.1 * x - 0.05 * y + 3.0


def test_xyz_scattered_points_of_a_plane_are_exact_inside_the_hull(tmp_path) -> None:
    points = RANDOM.uniform(0.0, 100.0, (400, 2))
    path = tmp_path / "soundings.csv"
    rows = "\n".join(f"{x!r},{y!r},{_plane(x, y)!r}" for x, y in points.tolist())
    path.write_text("x,y,z\n" + rows + "\n")
    grid = read_bathymetry_xyz(path, spacing=4.0)
    hull = Delaunay(points)
    nodes_x, nodes_y = np.meshgrid(grid.x, grid.y, indexing="ij")
    inside = hull.find_simplex(np.column_stack((nodes_x.ravel(), nodes_y.ravel()))) >= 0
    assert inside.mean() > 0.8
    np.testing.assert_allclose(
        grid.elevation.ravel()[inside], _plane(nodes_x.ravel(), nodes_y.ravel())[inside], atol=1e-10
    )
    # points whose whole cell lies inside the hull are interpolated exactly too
    samples = RANDOM.uniform(0.0, 100.0, (500, 2))
    i = np.clip(np.searchsorted(grid.x, samples[:, 0]) - 1, 0, grid.x.size - 2)
    j = np.clip(np.searchsorted(grid.y, samples[:, 1]) - 1, 0, grid.y.size - 2)
    corners = [(grid.x[i + a], grid.y[j + b]) for a in (0, 1) for b in (0, 1)]
    whole_cell = np.all([hull.find_simplex(np.column_stack(c)) >= 0 for c in corners], axis=0)
    assert whole_cell.sum() > 300
    chosen = samples[whole_cell]
    np.testing.assert_allclose(
        grid.height(chosen[:, 0], chosen[:, 1]), _plane(chosen[:, 0], chosen[:, 1]), atol=1e-10
    )
    np.testing.assert_allclose(grid.gradient(chosen[:, 0], chosen[:, 1])[0], 0.1, atol=1e-10)
    # outside the hull the nearest sounding fills the grid: finite everywhere
    assert np.all(np.isfinite(grid.elevation))


def test_xyz_full_grid_and_depth_column(tmp_path) -> None:
    x, y = np.meshgrid([0.0, 5.0, 10.0, 15.0], [-2.0, 0.0, 2.0], indexing="ij")
    order = RANDOM.permutation(x.size)
    path = tmp_path / "grid.xyz"
    path.write_text(
        "\n".join(
            f"{a} {b} {_plane(a, b)}"
            for a, b in zip(x.ravel()[order], y.ravel()[order], strict=True)
        )
    )
    grid = read_bathymetry_xyz(path)
    np.testing.assert_array_equal(grid.x, [0.0, 5.0, 10.0, 15.0])
    np.testing.assert_allclose(grid.elevation, _plane(x, y), atol=1e-14)
    depth = tmp_path / "depth.csv"
    depth.write_text(
        "depth,x,y\n"
        + "\n".join(f"{-_plane(a, b)},{a},{b}" for a, b in zip(x.ravel(), y.ravel(), strict=True))
    )
    np.testing.assert_allclose(read_bathymetry_xyz(depth).elevation, _plane(x, y), atol=1e-14)


# -- composite -------------------------------------------------------------------------------
def test_composite_is_the_sum_of_its_parts_and_its_normal_is_unit_and_perpendicular() -> None:
    parts = (
        COMPONENTS["plane"],
        COMPONENTS["sandwave lee-steep"],
        COMPONENTS["step up"],
        COMPONENTS["grid non-uniform"],
    )
    terrain = CompositeTerrain(parts, water_depth=40.0)
    x, y = _points(300)
    np.testing.assert_allclose(terrain.height(x, y), sum(p.height(x, y) for p in parts), atol=1e-12)
    for axis in (0, 1):
        np.testing.assert_allclose(
            terrain.gradient(x, y)[axis], sum(p.gradient(x, y)[axis] for p in parts), atol=1e-12
        )
    normal = terrain.normal(x, y)
    slope_x, slope_y = terrain.gradient(x, y)
    np.testing.assert_allclose(np.linalg.norm(normal, axis=-1), 1.0, atol=1e-14)
    assert np.all(normal[:, 2] > 0.0)
    tangent_x = np.column_stack((np.ones_like(x), np.zeros_like(x), slope_x))
    tangent_y = np.column_stack((np.zeros_like(x), np.ones_like(x), slope_y))
    np.testing.assert_allclose(np.sum(normal * tangent_x, axis=-1), 0.0, atol=1e-14)
    np.testing.assert_allclose(np.sum(normal * tangent_y, axis=-1), 0.0, atol=1e-14)
    assert terrain.submerged and not CompositeTerrain((), 0.0).submerged
    assert terrain.local_water_depth(1.0, 2.0) == pytest.approx(40.0 - terrain.height(1.0, 2.0))
    assert CompositeTerrain().height(3.0, 4.0) == 0.0
    assert np.array_equal(CompositeTerrain().normal(3.0, 4.0), [0.0, 0.0, 1.0])


def test_composite_scalar_memory_does_not_go_stale() -> None:
    terrain = COMPONENTS["composite"]
    first, second = (1.5, -2.0), (7.25, 3.5)
    expected = [terrain.height(np.array(p[0]), np.array(p[1])) for p in (first, second)]
    for _ in range(3):
        assert terrain.height(*first) == pytest.approx(expected[0], abs=1e-13)
        assert terrain.height(*second) == pytest.approx(expected[1], abs=1e-13)
        assert terrain.normal(*second)[2] == pytest.approx(
            terrain.normal(np.array([7.25]), 3.5)[0, 2]
        )


def test_maximum_slope_of_a_plane_with_sandwaves() -> None:
    along, across = math.radians(2.0), math.radians(-1.0)
    train = SandwaveTrain(40.0, 2.0, 0.5)
    terrain = CompositeTerrain((Plane(along, across), train), 60.0)
    extremes = terrain.maximum_slope((0.0, 200.0), (-5.0, 5.0))
    expected = math.tan(along) + math.pi * 2.0 / 40.0  # plane plus the steepest stoss
    assert math.tan(extremes.longitudinal) == pytest.approx(expected, rel=5e-3)
    assert math.tan(extremes.transverse) == pytest.approx(abs(math.tan(across)), rel=1e-12)
    assert math.tan(extremes.steepest) == pytest.approx(
        math.hypot(expected, math.tan(across)), rel=5e-3
    )
    assert CompositeTerrain((Plane(along, 0.0),)).maximum_slope((0.0, 1e4)).longitudinal == (
        pytest.approx(along)
    )


# -- slope limits ----------------------------------------------------------------------------
def test_slope_limits_against_hand_arithmetic() -> None:
    # no tow force: tan(alpha) = mu = 0.5 -> 26.565 deg; track 4 m, CG 2 m: tan(beta) = 1
    limits = slope_limits(1.0e6, 0.5, 4.0, 2.0)
    assert limits.longitudinal == pytest.approx(math.atan(0.5))
    assert limits.transverse == pytest.approx(math.pi / 4.0)
    # T/W = 0.2: sin(a) - 0.5 cos(a) = 0.2 is met by tan(a) = 3/4 (0.6 - 0.4 = 0.2)
    held = slope_limits(1.0e6, 0.5, 4.0, 2.0, tow_force=2.0e5)
    assert held.longitudinal == pytest.approx(math.atan(0.75), rel=1e-12)
    assert held.transverse == limits.transverse
    # a tow force beyond W sqrt(1 + mu^2) holds the plough on any slope
    assert slope_limits(1.0e6, 0.5, 4.0, 2.0, tow_force=1.2e6).longitudinal == math.pi / 2.0
    assert slope_limits(1.0e6, 0.0, 3.0, 1.5).longitudinal == 0.0
    for bad in (
        (0.0, 0.5, 4.0, 2.0),
        (1e6, -0.1, 4.0, 2.0),
        (1e6, 0.5, 0.0, 2.0),
        (1e6, 0.5, 4.0, -1.0),
    ):
        with pytest.raises(ValueError):
            slope_limits(*bad)


# -- deck -------------------------------------------------------------------------------------
def _refusal(data: dict) -> tuple[tuple, str]:
    with pytest.raises(ValidationError) as error:
        SeabedSection.model_validate(data)
    problems = error.value.errors(include_url=False)
    assert len(problems) == 1, problems
    return tuple(problems[0]["loc"]), problems[0]["msg"]


def test_existing_seabed_decks_still_parse() -> None:
    flat = SeabedSection.model_validate({"kind": "flat", "water_depth": "60 m"})
    assert flat.water_depth == 60.0 and flat.water_density == 1025.0
    assert build_terrain(flat, ".").height(10.0, 3.0) == 0.0
    slope = SeabedSection.model_validate(
        {
            "kind": "slope",
            "water_depth": 0.0,
            "longitudinal_slope": "2 deg",
            "transverse_slope": -0.01,
        }
    )
    assert slope.longitudinal_slope == pytest.approx(math.radians(2.0))
    terrain = build_terrain(slope, ".")
    assert not terrain.submerged
    assert terrain.height(10.0, 3.0) == pytest.approx(
        10.0 * math.tan(math.radians(2.0)) + 3.0 * math.tan(-0.01), rel=1e-12
    )
    assert SeabedSection.model_validate({"water_depth": 5.0}).kind is None


def test_new_seabed_tables_parse_and_build(tmp_path) -> None:
    x = np.linspace(-10.0, 300.0, 32)
    y = np.linspace(-30.0, 30.0, 7)
    xarray.Dataset(
        {"elevation": (("x", "y"), np.add.outer(0.001 * x, 0.0 * y) - 60.0)},
        coords={"x": x + 1000.0, "y": y + 2000.0},
    ).to_netcdf(tmp_path / "bathy.nc")
    section = SeabedSection.model_validate(
        {
            "water_depth": "60 m",
            "longitudinal_slope": "2 deg",
            "sandwaves": [
                {
                    "wavelength": "40 m",
                    "height": "2 m",
                    "asymmetry": 0.4,
                    "crest_heading": "10 deg",
                    "phase": "30 deg",
                    "start": "50 m",
                }
            ],
            "features": [
                {"kind": "step", "position": "120 m", "height": "-0.5 m", "width": "5 m"},
                {"kind": "ridge", "position": 30, "height": 0.4, "width": 6, "heading": "5 deg"},
                {"kind": "trough", "position": 90, "height": 0.3, "width": 4},
            ],
            "bathymetry": {
                "file": "bathy.nc",
                "origin": ["1000 m", "2 km"],
                "elevation_offset": "60 m",
            },
        }
    )
    terrain = build_terrain(section, tmp_path)
    expected = CompositeTerrain(
        (
            Plane(math.radians(2.0), 0.0),
            SandwaveTrain(40.0, 2.0, 0.4, math.radians(10.0), math.radians(30.0), start=50.0),
            Step(120.0, -0.5, 5.0),
            Ridge(30.0, 0.4, 6.0, math.radians(5.0)),
            Trough(90.0, 0.3, 4.0),
        )
    )
    px, py = RANDOM.uniform(-5.0, 290.0, 200), RANDOM.uniform(-25.0, 25.0, 200)
    np.testing.assert_allclose(
        terrain.height(px, py), expected.height(px, py) + 0.001 * px, atol=1e-9
    )
    assert terrain.water_depth == 60.0


@pytest.mark.parametrize(
    ("change", "location", "words"),
    [
        (
            {"sandwaves": [{"wavelength": "-4 m", "height": 0.1}]},
            ("sandwaves", 0, "wavelength"),
            "greater than 0",
        ),
        (
            {"sandwaves": [{"wavelength": 20.0, "height": "5 m"}]},
            ("sandwaves", 0, "height"),
            "0.2 x wavelength",
        ),
        (
            {"sandwaves": [{"wavelength": 20.0, "height": 1.0, "asymmetry": 0.99}]},
            ("sandwaves", 0, "asymmetry"),
            "0.95",
        ),
        (
            {"sandwaves": [{"wavelength": 20.0, "height": 1.0, "start": 9.0, "end": 3.0}]},
            ("sandwaves", 0, "end"),
            "start",
        ),
        (
            {"sandwaves": [{"wavelength": 20.0, "height": 1.0, "crest_heading": "95 deg"}]},
            ("sandwaves", 0, "crest_heading"),
            "90 deg",
        ),
        (
            {"sandwaves": [{"wavelength": 20.0, "height": 1.0, "colour": "red"}]},
            ("sandwaves", 0, "colour"),
            "xtra",
        ),
        ({"kind": "flat", "longitudinal_slope": "1 deg"}, ("longitudinal_slope",), "kind = 'flat'"),
        ({"kind": "flat", "transverse_slope": "-1 deg"}, ("transverse_slope",), "kind = 'flat'"),
        ({"longitudinal_slope": "25 deg"}, ("longitudinal_slope",), "20 deg"),
        (
            {"features": [{"kind": "ridge", "position": 1.0, "height": -0.2, "width": 3.0}]},
            ("features", 0, "height"),
            "greater than 0",
        ),
        (
            {"features": [{"kind": "bump", "position": 1.0, "height": 0.2, "width": 3.0}]},
            ("features", 0, "kind"),
            "step",
        ),
        (
            {"features": [{"kind": "step", "position": 1.0, "height": 0.2, "width": 0.0}]},
            ("features", 0, "width"),
            "greater than 0",
        ),
        ({"bathymetry": {"file": "bathy.tif"}}, ("bathymetry", "file"), ".nc"),
        (
            {"bathymetry": {"file": "points.csv", "variable": "z"}},
            ("bathymetry", "variable"),
            "NetCDF",
        ),
        (
            {"bathymetry": {"file": "grid.nc", "spacing": "2 m"}},
            ("bathymetry", "spacing"),
            "scattered",
        ),
    ],
)
def test_bad_seabed_decks_are_refused_naming_the_key(change, location, words) -> None:
    found, message = _refusal({"water_depth": 30.0} | change)
    assert found == location
    assert words in message


def test_missing_bathymetry_file_names_the_key(tmp_path) -> None:
    section = SeabedSection.model_validate({"water_depth": 30.0, "bathymetry": {"file": "none.nc"}})
    with pytest.raises(ValueError, match=r"^seabed\.bathymetry\.file: no such file"):
        build_terrain(section, tmp_path)
    (tmp_path / "bad.csv").write_text("a,b\n1,2\n")
    section = SeabedSection.model_validate({"water_depth": 30.0, "bathymetry": {"file": "bad.csv"}})
    with pytest.raises(ValueError, match=r"^seabed\.bathymetry\.file: cannot read bad\.csv"):
        build_terrain(section, tmp_path)
