r"""The towline study: one tow with rigid, elastic, catenary and dynamic lines.

The example deck (250 m of 76 mm wire, 229 N/m submerged, EA 250 MN, 60 m of water, the
180 t pipeline plough at 2 m in dense sand, 1.16 MN of tow force) is shortened to 8 s of
towing at 20 ms steps with a 4 s heave period, so the window is the last 4 s (one heave
period). The 20 ms step gives the same metrics as the deck's 10 ms within 0.2 %. One local
cluster of two workers is shared by the module.
"""

from __future__ import annotations

import argparse
import math
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

import ploughsim
from ploughsim.studies import add_study_commands, towline_study
from ploughsim.studies.case import termination_reason
from ploughsim.studies.towline import KINDS, default_window, towline_changes

EXAMPLE = Path(__file__).parent.parent / "examples" / "towline_comparison.toml"
SHORT = {"solver.duration": 8.0, "solver.time_step": 0.02, "vessel.heave_period": 4.0}
#: Skid and heel friction coefficient of the pipeline-plough-180t preset [-].
PLOUGH_FRICTION = 0.45


@pytest.fixture(scope="module")
def scenario():
    return ploughsim.load_scenario(EXAMPLE).with_changes(SHORT)


@pytest.fixture(scope="module")
def calm(scenario, scheduler, tmp_path_factory):
    store = tmp_path_factory.mktemp("calm")
    dataset = towline_study(
        scenario, heave_amplitudes=[0.0], store=store, scheduler=scheduler, progress=False
    )
    return dataset, store


@pytest.fixture(scope="module")
def heaving(scenario, scheduler, tmp_path_factory):
    dataset = towline_study(
        scenario,
        kinds=["elastic", "dynamic"],
        heave_amplitudes=[1.0],
        store=tmp_path_factory.mktemp("heave"),
        scheduler=scheduler,
        progress=False,
    )
    return dataset


def test_the_study_gives_a_dataset_over_all_four_kinds_and_its_files(calm, scenario):
    dataset, store = calm
    assert list(dataset["towline_kind"].values) == list(KINDS)
    assert dataset["status"].dims == ("towline_kind", "heave_amplitude")
    assert set(dataset["status"].values.ravel()) == {"ok"}, dataset["failure_reason"].values
    assert dataset.attrs["window"] == 4.0
    for name, unit in {
        "tow_force_mean": "N",
        "tow_force_std": "N",
        "tow_force_vessel_peak": "N",
        "share_depth_range": "m",
        "pitch_range": "degree",
        "tow_force_mean_difference_from_rigid": "N",
        "tow_force_mean_relative_difference_from_rigid": "1",
        "submerged_weight_per_length": "N m-1",
    }.items():
        assert dataset[name].attrs["units"] == unit, name
    rigid = dataset.sel(towline_kind="rigid", heave_amplitude=0.0)
    assert float(rigid["tow_force_mean_difference_from_rigid"]) == 0.0
    dynamic = dataset.sel(towline_kind="dynamic", heave_amplitude=0.0)
    assert float(dynamic["tow_force_mean_difference_from_rigid"]) == pytest.approx(
        float(dynamic["tow_force_mean"] - rigid["tow_force_mean"])
    )
    # Weightless lines pull equally at both ends. Along a catenary the tension grows with
    # height by the weight per length, T_vessel - T_bridle = w (z_vessel - z_bridle)
    # (Irvine 1981, §1.3): 229 N/m over the 57.3 m rise, 13 kN.
    assert float(rigid["tow_force_vessel_mean"]) == pytest.approx(float(rigid["tow_force_mean"]))
    steady = ploughsim.steady_state(scenario)
    rise = steady.vessel_position[2] - steady.loads.parts["bridle_position"][2]
    for kind in ("catenary", "dynamic"):
        line = dataset.sel(towline_kind=kind, heave_amplitude=0.0)
        assert float(line["tow_force_vessel_mean"] - line["tow_force_mean"]) == pytest.approx(
            float(line["submerged_weight_per_length"]) * rise, rel=0.02
        ), kind
    for name in ("sweep.nc", "towline.png", "towline.csv", "towline.txt"):
        assert (store / name).stat().st_size > 0, name
    csv = (store / "towline.csv").read_text().splitlines()
    assert len(csv) == 1 + 4 and csv[0].startswith("towline_kind,heave_amplitude [m],status")
    assert "dynamic" in (store / "towline.txt").read_text()
    with xr.open_dataset(store / "sweep.nc") as stored:
        assert stored["tow_force_mean"].equals(dataset["tow_force_mean"])


def test_calm_water_mean_tow_forces_agree_within_the_stated_tolerances(calm, scenario):
    r"""Catenary and dynamic: the same wire, and the dynamic line settles to the catenary;
    20 MoorDyn segments against MoorPy's continuous line leave well under 0.1 %
    (tests/test_towline_closed_form.py: 0.05 % on a far saggier line), so 0.2 %.

    Rigid against the heavy lines: the rigid line pulls along the chord, the catenary
    along its tangent at the bridle, which the sag turns down by
    :math:`\Delta\theta \approx w L \cos\theta / (2T)` (parabolic sag, Irvine 1981 §1.3)
    = 0.024 rad here. The plough then carries :math:`T\Delta\theta` more of the pull as
    vertical load on its skids and heel, whose friction adds at most
    :math:`\mu T \Delta\theta` to the pull: the tolerance is :math:`\mu\Delta\theta`
    = 1.1 % with the preset's friction coefficient 0.45."""
    dataset, _ = calm
    mean = dataset["tow_force_mean"].sel(heave_amplitude=0.0)
    rigid, dynamic = float(mean.sel(towline_kind="rigid")), float(mean.sel(towline_kind="dynamic"))
    catenary = float(mean.sel(towline_kind="catenary"))
    assert dynamic == pytest.approx(catenary, rel=0.002)
    steady = ploughsim.steady_state(scenario)
    rise = steady.vessel_position[2] - steady.loads.parts["bridle_position"][2]
    cosine = math.sqrt(1.0 - (rise / 250.0) ** 2)
    weight = float(dataset["submerged_weight_per_length"].sel(towline_kind="dynamic").item())
    turn = weight * 250.0 * cosine / (2.0 * dynamic)
    assert 0.02 < turn < 0.03
    assert dynamic == pytest.approx(rigid, rel=PLOUGH_FRICTION * turn)
    assert catenary == pytest.approx(rigid, rel=PLOUGH_FRICTION * turn)
    assert dynamic > rigid  # the flatter pull loads the skids: more friction, not less
    # calm: the tow force hardly varies, the share holds its depth
    assert float(dataset["tow_force_std"].max()) < 1e-3 * rigid
    assert float(dataset["share_depth_mean"].sel(towline_kind="dynamic").item()) == (
        pytest.approx(2.0, abs=0.01)
    )


def test_heave_raises_the_dynamic_line_tow_force_spread(calm, heaving, scenario):
    r"""A 1 m heave stretches the nearly straight line by :math:`A\sin\theta` (the rise
    over the length: 0.23 m); with the line's spring rate :math:`EA/L` = 1 MN/m (the
    catenary's geometric stiffness, :math:`12T^3/(w^2L^3)` = 23 MN/m, is far stiffer), the
    quasi-static tension swing has a standard deviation of :math:`(EA/L) A \sin\theta/\sqrt 2`
    = 162 kN. The plough giving way a little and the line's catenary compliance only lower
    it; drag and inertia of the line at a 4 s period do not raise it by more than 5 %."""
    calm_dataset, _ = calm
    assert set(heaving["status"].values.ravel()) == {"ok"}, heaving["failure_reason"].values
    calm_spread = float(calm_dataset["tow_force_std"].sel(towline_kind="dynamic").item())
    heave_spread = float(heaving["tow_force_std"].sel(towline_kind="dynamic").item())
    assert heave_spread > 100.0 * max(calm_spread, 1.0)
    steady = ploughsim.steady_state(scenario)
    rise = steady.vessel_position[2] - steady.loads.parts["bridle_position"][2]
    quasi_static = 250e6 / 250.0 * 1.0 * (rise / 250.0) / math.sqrt(2.0)
    assert 0.8 * quasi_static < heave_spread < 1.05 * quasi_static
    elastic_spread = float(heaving["tow_force_std"].sel(towline_kind="elastic").item())
    assert heave_spread == pytest.approx(elastic_spread, rel=0.05)
    assert "tow_force_mean_difference_from_rigid" not in heaving  # no rigid line in this one


def test_a_line_the_deck_cannot_give_fails_with_its_reason_and_the_others_complete(
    scheduler, tmp_path
):
    """No wire data (an elastic-only towline): the catenary has no weight to derive and
    the dynamic line no diameter; the rigid and elastic lines run."""
    scenario = ploughsim.load_scenario(EXAMPLE).with_changes(
        {
            **SHORT,
            "towline": {
                "kind": "elastic",
                "length": 250.0,
                "axial_stiffness": 250e6,
                "damping": 1e5,
            },
        }
    )
    dataset = towline_study(scenario, store=tmp_path, scheduler=scheduler, progress=False)
    status = dataset["status"].sel(heave_amplitude=0.0)
    assert list(status.values) == ["ok", "ok", "failed", "failed"]
    reason = dataset["failure_reason"].sel(heave_amplitude=0.0)
    assert "submerged_weight_per_length" in str(reason.sel(towline_kind="catenary").values)
    assert "towline.diameter" in str(reason.sel(towline_kind="dynamic").values)
    assert np.isnan(float(dataset["tow_force_mean"].sel(towline_kind="dynamic").item()))
    assert np.isnan(
        float(dataset["tow_force_mean_difference_from_rigid"].sel(towline_kind="dynamic").item())
    )
    elastic = float(dataset["tow_force_mean"].sel(towline_kind="elastic").item())
    rigid = float(dataset["tow_force_mean"].sel(towline_kind="rigid").item())
    # both straight and weightless; the elastic line's 1.2 m stretch flattens it a little
    assert elastic == pytest.approx(rigid, rel=2e-3)
    assert "failed" in (tmp_path / "towline.txt").read_text()


# ----------------------------------------------------------------- line data per kind
def test_missing_line_data_is_derived_by_archimedes(scenario):
    deck = scenario.deck
    line = deck.towline.model_copy(update={"submerged_weight_per_length": 0.0})
    changes, derived = towline_changes(line, deck.seabed.water_density, "catenary")
    # (28 - 1025 pi 0.076^2 / 4) kg/m x 9.80665 m/s^2
    expected = (28.0 - 1025.0 * math.pi * 0.076**2 / 4.0) * 9.80665
    assert changes["towline.submerged_weight_per_length"] == pytest.approx(expected, rel=1e-12)
    assert "from mass_per_length and diameter" in derived
    line = deck.towline.model_copy(update={"mass_per_length": None})
    changes, derived = towline_changes(line, deck.seabed.water_density, "dynamic")
    assert changes["towline.mass_per_length"] == pytest.approx(
        229.0 / 9.80665 + 1025.0 * math.pi * 0.076**2 / 4.0, rel=1e-12
    )
    assert towline_changes(deck.towline, deck.seabed.water_density, "dynamic") == (
        {"towline.kind": "dynamic"},
        "",
    )


@pytest.mark.parametrize(
    ("update", "kind", "message"),
    [
        ({"axial_stiffness": None}, "elastic", "axial_stiffness"),
        ({"mass_per_length": 4.0, "submerged_weight_per_length": 0.0}, "catenary", "floats"),
        ({"mass_per_length": 4.0, "submerged_weight_per_length": 0.0}, "dynamic", "floats"),
        ({"submerged_weight_per_length": 300.0}, "catenary", "not be the same wire"),
        ({"diameter": None}, "dynamic", "towline.diameter"),
    ],
)
def test_line_data_that_cannot_make_the_line_is_refused(scenario, update, kind, message):
    line = scenario.deck.towline.model_copy(update=update)
    with pytest.raises(ValueError, match=message):
        towline_changes(line, scenario.deck.seabed.water_density, kind)


def test_the_default_window_is_whole_heave_periods_in_the_last_half():
    assert default_window(24.0, 6.0) == 12.0
    assert default_window(25.0, 6.0) == 12.0
    assert default_window(8.0, 6.0) == 6.0  # at least one period
    with pytest.raises(ValueError, match="shorter than one heave period"):
        default_window(5.0, 6.0)


def test_the_termination_reason_puts_the_exception_line_first():
    termination = "diverged: engine stopped: Error in USER FUNCTION:\nValueError: span\n\nAt:"
    assert termination_reason(termination).splitlines()[0] == "ValueError: span"
    assert termination_reason("diverged: runaway") == "diverged: runaway"


# ----------------------------------------------------------------- command line
def test_the_command_line_runs_the_study_and_prints_the_table(scheduler, tmp_path, capsys):
    parser = argparse.ArgumentParser(prog="ploughsim")
    add_study_commands(parser.add_subparsers(dest="command", required=True))
    deck = tmp_path / "no_weight.toml"
    deck.write_text(
        EXAMPLE.read_text().replace('submerged_weight_per_length = "229 N/m"', "")
        .replace('mass_per_length = "28 kg/m"', 'mass_per_length = "4 kg/m"')
        .replace('kind = "dynamic"', 'kind = "elastic"')
    )  # fmt: skip
    arguments = parser.parse_args(
        ["study", "towline", str(deck), "--out", str(tmp_path / "out"), "--scheduler", scheduler]
        + ["--kinds", "catenary", "--heave", "0,0.5", "--quiet"]
    )
    assert arguments.handler(arguments) == 0
    printed = capsys.readouterr()
    assert "failed: ValueError: the line floats" in printed.out
    assert "2 of 2 cases failed" in printed.err
    with xr.open_dataset(tmp_path / "out" / "sweep.nc") as stored:
        assert list(stored["heave_amplitude"].values) == [0.0, 0.5]
