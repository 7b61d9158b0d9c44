"""Soil along the track (``[[soil.along_track]]``): the deck's form and refusals, the law
at each side of a boundary, and runs across a boundary on both engines against
``steady_state`` in each soil (an independent solve) and against each other.

The runs: the flat soft-clay example at 1800 m/h (0.5 m/s), the soil firmer (8 kPa for
5 kPa, 13 % more tow force) from 12 m of travel on; 50 s, 25 m of travel.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from ploughsim.build import build_plough_model
from ploughsim.deck.errors import DeckError
from ploughsim.deck.loader import load_scenario
from ploughsim.engine.reduced.plough_loads import compiled_case
from ploughsim.model.soil import ClayUndrainedModel, SandCathieWintgensModel
from ploughsim.simulation import simulate
from ploughsim.soil.along_track import AlongTrackShareModel
from ploughsim.steady import steady_state

EXAMPLE = Path(__file__).parents[1] / "examples" / "flat_clay.toml"
FIRM = {"preset": "soft-clay", "undrained_shear_strength": "8 kPa"}
#: Distance of travel at which the firmer soil starts [m].
BOUNDARY = 12.0


def _scenario():
    return load_scenario(EXAMPLE).with_changes({"vessel.speed": "1800 m/h"})


def test_the_deck_takes_soils_along_the_track_with_presets_in_order():
    scenario = _scenario().with_changes(
        {
            "soil.along_track": [
                {"start": "10 m", "soil": FIRM},
                {"start": 20.0, "soil": {"preset": "dense-sand"}},
            ]
        }
    )
    first, second = scenario.deck.soil.along_track
    assert first.start == 10.0 and first.soil.undrained_shear_strength == 8000.0
    assert second.soil.model == "sand_cathie_wintgens" and second.soil.static_coefficient > 0
    # a changed deck keeps them (the merged preset is not merged again)
    again = scenario.with_changes({"vessel.speed": "300 m/h"})
    assert again.deck.soil.along_track == scenario.deck.soil.along_track
    soil = build_plough_model(scenario).heel_and_share.soil
    assert isinstance(soil, AlongTrackShareModel) and soil.starts == (10.0, 20.0)
    assert [type(law) for law in soil.models] == [
        ClayUndrainedModel,
        ClayUndrainedModel,
        SandCathieWintgensModel,
    ]
    assert compiled_case(build_plough_model(scenario))  # every stretch has a compiled law


@pytest.mark.parametrize(
    "entries, key",
    [
        ([{"start": 10.0, "soil": FIRM}, {"start": 5.0, "soil": FIRM}], "along_track[1].start"),
        ([{"start": 10.0, "soil": {"preset": "nope"}}], "along_track[0].soil.preset"),
        (
            [{"start": 10.0, "soil": {**FIRM, "along_track": [{"start": 20.0, "soil": FIRM}]}}],
            "along_track[0].soil.along_track",
        ),
        ([{"start": "10 kg", "soil": FIRM}], "along_track[0].start"),
    ],
)
def test_bad_along_track_soils_are_refused_by_key(entries, key):
    with pytest.raises(DeckError) as error:
        _scenario().with_changes({"soil.along_track": entries})
    assert f"soil.{key}" in str(error.value)


def test_the_law_at_the_tip_holds_from_its_start_in_steps():
    soft = ClayUndrainedModel(5000.0, 8.0, 0.1, 0.03, 0.1, 1.0)
    firm = ClayUndrainedModel(8000.0, 8.0, 0.1, 0.03, 0.1, 1.0)
    sand = SandCathieWintgensModel(10000.0, 3.0, 0.005, 0.5, 1e-4, 60.0, 0.2, 1.0)
    track = AlongTrackShareModel((0.0, 10.0), (soft, firm, sand))
    for x, law in ((-50.0, soft), (-1e-9, soft), (0.0, firm), (9.99, firm), (10.0, sand)):
        assert track.resistance(1.5, 0.3, distance=x) == law.resistance(1.5, 0.3)
    with pytest.raises(ValueError, match=r"along_track\[1\]\.start"):
        AlongTrackShareModel((10.0, 10.0), (soft, firm, sand))


@pytest.fixture(scope="module")
def runs():
    """The run across the boundary on each engine, and the steady tow force each side."""
    scenario = _scenario().with_changes({"solver.duration": "50 s"})
    steady = steady_state(scenario)
    start_x = float(steady.coordinates[0])  # the tip's x at the start (the towline's layback)
    across = scenario.with_changes(
        {"soil.along_track": [{"start": start_x + BOUNDARY, "soil": FIRM}]}
    )
    firm = scenario.with_changes({"soil": FIRM})
    histories = {}
    for engine in ("exudyn", "compiled"):
        results = simulate(across.with_changes({"solver.engine": engine}))
        assert results.termination == "completed"
        data = results.data
        histories[engine] = (data["distance"].values, data["tow_force"].values)
    return histories, steady.tow_force, steady_state(firm).tow_force


@pytest.mark.parametrize("engine", ["exudyn", "compiled"])
def test_a_run_across_a_boundary_changes_its_force_there_and_settles_each_side(runs, engine):
    histories, soft, firm = runs
    distance, force = histories[engine]
    # far from the boundary each side is the steady state in its soil: measured 3e-11
    # before it (the run starts steady), at most 2.7e-3 5-10 m after it on either engine
    # (the settling transient, 1e-4 on average; 1.8e-2 at 2-5 m); 0.5 % (the brief's)
    # still catches the soil read anywhere else (13 % between the soils)
    before = (distance > 2.0) & (distance < BOUNDARY - 2.0)
    after = (distance > BOUNDARY + 5.0) & (distance < BOUNDARY + 10.0)
    np.testing.assert_allclose(force[before], soft, rtol=5e-3)
    np.testing.assert_allclose(force[after], firm, rtol=5e-3)
    # the change is at the boundary: the first row more than 1 % off the soft steady
    # state lies within the share's first 0.25 m into the firmer soil (measured 0.05 m)
    first = distance[np.argmax(np.abs(force / soft - 1.0) > 0.01)]
    assert BOUNDARY <= first <= BOUNDARY + 0.25
    assert force.max() > firm  # the share bites into the firmer soil: an overshoot


def test_the_compiled_engine_crosses_the_boundary_as_exudyn_does(runs):
    histories, soft, _ = runs
    (distance, exudyn), (compiled_distance, compiled) = histories["exudyn"], histories["compiled"]
    # measured: the peak 1.2e-4 apart, the rows 2.6e-3 of the soft tow force and 2.1 mm
    # in distance apart
    # (the compiled engine reads the law at each step's start, Exudyn at each Newton
    # iterate: the step is crossed a millimetre apart); a kernel that kept its first law
    # would be 13 % off after the boundary
    np.testing.assert_allclose(compiled_distance, distance, atol=5e-3)
    assert np.max(np.abs(compiled - exudyn)) / soft < 1e-2
    assert abs(compiled.max() / exudyn.max() - 1.0) < 1e-3


def test_a_wedge_mechanics_stretch_is_the_wedge_law_there():
    # every law may hold a stretch: a wedge-mechanics soil (from the dense-sand preset)
    # after the calibrated clay; each side the law built from that soil alone
    wedge = {"preset": "dense-sand", "model": "wedge_mechanics", "strip_count": 8}
    scenario = _scenario()
    across = scenario.with_changes({"soil.along_track": [{"start": 5.0, "soil": wedge}]})
    track = build_plough_model(across).heel_and_share.soil
    alone = build_plough_model(scenario.with_changes({"soil": wedge})).heel_and_share.soil
    clay = build_plough_model(scenario).heel_and_share.soil
    assert track.resistance(1.5, 0.2, distance=4.0) == clay.resistance(1.5, 0.2)
    assert track.resistance(1.5, 0.2, distance=6.0) == alone.resistance(1.5, 0.2, 6.0)
    assert not compiled_case(build_plough_model(across))  # the Python load path
