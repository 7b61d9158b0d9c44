"""Tests of the output layer: results.nc, summary.json, timeseries.csv and PNG plots."""

from __future__ import annotations

import csv
import json
from pathlib import Path

import numpy as np
import pytest
import xarray as xr
from matplotlib.figure import Figure

from ploughsim.output import plots, writers

PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"
PLOT_NAMES = {
    "tow_force",
    "trench_depth",
    "attitude",
    "skid_arm_joint_forces",
    "cylinder_forces",
    "soil_forces",
    "plan_view",
    "energy",
}
SUMMARY = {"max_tow_force": np.float64(6.1e5), "steps": np.int64(200), "note": "ok"}


def read_csv(path: Path) -> tuple[list[str], list[list[str]]]:
    with path.open(newline="", encoding="utf-8") as stream:
        header, *rows = list(csv.reader(stream))
    return header, rows


def leftovers(parent: Path, name: str) -> list[Path]:
    """Staging folders left beside or inside the result folder ``parent / name``."""
    inside = parent / name
    places = [parent, *([inside] if inside.is_dir() else [])]
    return [path for place in places for path in place.iterdir() if ".partial" in path.name]


def test_netcdf_round_trip(synthetic_results, tmp_path):
    paths = writers.write_results(synthetic_results, tmp_path / "out", SUMMARY, make_plots=False)
    assert paths["netcdf"] == tmp_path / "out" / "results.nc"
    with xr.open_dataset(paths["netcdf"]) as loaded:
        assert set(loaded.data_vars) == set(synthetic_results.data_vars)
        assert set(loaded.coords) == set(synthetic_results.coords)
        for name, variable in synthetic_results.variables.items():
            assert loaded[name].attrs.get("units") == variable.attrs.get("units"), name
            assert loaded[name].attrs["long_name"] == variable.attrs["long_name"], name
            np.testing.assert_array_equal(loaded[name].values, variable.values)
        assert loaded["time"].dtype == np.float64  # "s" must not be decoded as timedelta
        assert loaded.attrs == synthetic_results.attrs


def test_netcdf_attributes_are_made_legal(synthetic_results, tmp_path):
    synthetic_results.attrs.update(
        {
            "converged": True,
            "seed": None,
            "settings": {"tolerance": 1e-6, "bad": float("nan")},
            "gains": [1.0, 2.5],
            "names": ["a", "b"],
        }
    )
    synthetic_results["tow_force"].attrs["measured"] = np.bool_(False)
    path = writers.write_netcdf(synthetic_results, tmp_path / "results.nc")
    with xr.open_dataset(path) as loaded:
        assert loaded.attrs["converged"] == "true"
        assert loaded.attrs["seed"] == "null"
        assert json.loads(loaded.attrs["settings"]) == {"bad": None, "tolerance": 1e-6}
        np.testing.assert_array_equal(loaded.attrs["gains"], [1.0, 2.5])
        assert json.loads(loaded.attrs["names"]) == ["a", "b"]
        assert loaded["tow_force"].attrs["measured"] == "false"
    # The caller's Dataset keeps its original attribute values.
    assert synthetic_results.attrs["converged"] is True
    assert synthetic_results["tow_force"].attrs["measured"] == np.bool_(False)


def test_csv_columns_rows_and_values(synthetic_results, tmp_path):
    paths = writers.write_results(synthetic_results, tmp_path / "out", SUMMARY, make_plots=False)
    header, rows = read_csv(paths["timeseries"])
    assert header[:2] == ["time [s]", "distance [m]"]
    for column in (
        "tow_force [N]",
        "speed [m s-1]",
        "energy_balance_error [1]",
        "skid_normal_force_port [N]",
        "skid_normal_force_starboard [N]",
        "steering_cylinder_force_starboard [N]",
        "skid_arm_joint_force_port_x [N]",
        "skid_arm_joint_force_starboard_z [N]",
        "position_y [m]",
    ):
        assert column in header, column
    assert not any(column.startswith("trench_") for column in header)
    expected_count = 2 + sum(
        variable.size // synthetic_results.sizes["time"]
        for variable in synthetic_results.data_vars.values()
        if "time" in variable.dims
    )
    assert len(header) == len(set(header)) == expected_count
    assert len(rows) == synthetic_results.sizes["time"] == 200
    assert all(len(row) == len(header) for row in rows)

    def column(name: str) -> np.ndarray:
        index = header.index(name)
        return np.array([float(row[index]) for row in rows])

    np.testing.assert_array_equal(column("time [s]"), synthetic_results["time"].values)
    np.testing.assert_array_equal(column("tow_force [N]"), synthetic_results["tow_force"].values)
    np.testing.assert_array_equal(
        column("skid_arm_joint_force_starboard_y [N]"),
        synthetic_results["skid_arm_joint_force"].sel(skid="starboard", component="y").values,
    )


def test_csv_writes_nan_as_empty_field(synthetic_results, tmp_path):
    synthetic_results["tow_force"][150:] = np.nan
    path = writers.write_timeseries_csv(synthetic_results, tmp_path / "timeseries.csv")
    header, rows = read_csv(path)
    index = header.index("tow_force [N]")
    assert [row[index] for row in rows[150:]] == [""] * 50
    assert all(row[index] for row in rows[:150])


def test_csv_rejects_duplicate_column_names(synthetic_results):
    clashing = synthetic_results.assign(
        skid_normal_force_port=synthetic_results["skid_normal_force"].sel(skid="port", drop=True)
    )
    with pytest.raises(ValueError, match="same CSV column"):
        writers.timeseries_columns(clashing)


def test_summary_json(synthetic_results, tmp_path):
    summary = {**SUMMARY, "worst": float("inf"), "per_skid": np.array([1.0, np.nan])}
    paths = writers.write_results(synthetic_results, tmp_path / "out", summary, make_plots=False)

    def reject_constant(text: str) -> None:
        raise AssertionError(f"non-standard JSON constant {text}")

    document = json.loads(paths["summary"].read_text(), parse_constant=reject_constant)
    assert document["max_tow_force"] == 6.1e5
    assert document["steps"] == 200
    assert document["worst"] is None
    assert document["per_skid"] == [1.0, None]
    provenance = document["provenance"]
    assert provenance["deck_sha256"] == synthetic_results.attrs["deck_sha256"]
    assert provenance["termination"] == "completed"
    assert provenance["events"][1]["kind"] == "info"
    assert provenance["deck"] == json.loads(synthetic_results.attrs["deck"])
    assert provenance["engine_settings"]["solver"] == "generalized-alpha"


def test_summary_rejects_reserved_key_and_unknown_types(synthetic_results, tmp_path):
    path = tmp_path / "summary.json"
    with pytest.raises(ValueError, match="provenance"):
        writers.write_summary(synthetic_results, {"provenance": {}}, path)
    with pytest.raises(TypeError):
        writers.write_summary(synthetic_results, {"value": object()}, path)


def test_write_results_writes_valid_pngs(synthetic_results, tmp_path):
    paths = writers.write_results(synthetic_results, tmp_path / "out", SUMMARY)
    plot_paths = {kind: path for kind, path in paths.items() if kind.startswith("plot_")}
    assert {kind.removeprefix("plot_") for kind in plot_paths} == PLOT_NAMES
    for kind, path in plot_paths.items():
        assert path == tmp_path / "out" / f"{kind.removeprefix('plot_')}.png"
        assert path.read_bytes()[:8] == PNG_SIGNATURE
    assert sorted(path.name for path in (tmp_path / "out").iterdir()) == sorted(
        path.name for path in paths.values()
    )
    assert leftovers(tmp_path, "out") == []


def test_plots_tolerate_missing_variables_and_nan(synthetic_results, tmp_path):
    degraded = synthetic_results.drop_vars(
        ["tow_force_vessel", "skid_arm_joint_force", "soil_force_rate", "trench_depth"]
        + [name for name in synthetic_results.data_vars if name.startswith("energy_")]
    )
    degraded = degraded.where(degraded["time"] < 60.0)  # a diverged run's NaN tail
    degraded.attrs["termination"] = "diverged: Newton iterations did not converge"
    for make_figure in plots.FIGURES.values():
        assert isinstance(make_figure(degraded), Figure)
    saved = plots.save_all(degraded, tmp_path / "plots")
    assert {path.stem for path in saved} == PLOT_NAMES
    assert all(path.read_bytes()[:8] == PNG_SIGNATURE for path in saved)


def test_plot_failure_leaves_no_output_directory(synthetic_results, tmp_path, monkeypatch):
    def broken_figure(dataset: xr.Dataset) -> Figure:
        raise RuntimeError("injected plot failure")

    # The last figure fails, so every other file has already been staged.
    monkeypatch.setitem(plots.FIGURES, "energy", broken_figure)
    out_dir = tmp_path / "out"
    with pytest.raises(RuntimeError, match="injected"):
        writers.write_results(synthetic_results, out_dir, SUMMARY)
    assert not out_dir.exists()
    assert leftovers(tmp_path, "out") == []


def test_failure_keeps_existing_directory_untouched(synthetic_results, tmp_path, monkeypatch):
    out_dir = tmp_path / "out"
    out_dir.mkdir()
    (out_dir / "results.nc").write_text("previous run")
    (out_dir / "notes.txt").write_text("keep me")

    def broken_writer(dataset: xr.Dataset, path: Path) -> Path:
        Path(path).write_text("half a csv")
        raise OSError("injected disk failure")

    monkeypatch.setattr(writers, "write_timeseries_csv", broken_writer)
    with pytest.raises(OSError, match="injected"):
        writers.write_results(synthetic_results, out_dir, SUMMARY, make_plots=False)
    assert sorted(path.name for path in out_dir.iterdir()) == ["notes.txt", "results.nc"]
    assert (out_dir / "results.nc").read_text() == "previous run"
    assert leftovers(tmp_path, "out") == []


def test_rewrite_into_existing_directory_replaces_only_our_files(synthetic_results, tmp_path):
    out_dir = tmp_path / "out"
    out_dir.mkdir()
    (out_dir / "summary.json").write_text("{}")
    (out_dir / "notes.txt").write_text("keep me")
    paths = writers.write_results(synthetic_results, out_dir, SUMMARY, make_plots=False)
    assert set(paths) == {"netcdf", "summary", "timeseries"}
    assert (out_dir / "notes.txt").read_text() == "keep me"
    assert json.loads((out_dir / "summary.json").read_text())["steps"] == 200
    assert leftovers(tmp_path, "out") == []


def test_write_results_refuses_a_file_as_output_directory(synthetic_results, tmp_path):
    target = tmp_path / "out"
    target.write_text("not a directory")
    with pytest.raises(NotADirectoryError):
        writers.write_results(synthetic_results, target, SUMMARY, make_plots=False)


def test_plot_skips_variable_with_unconvertible_units(synthetic_results):
    synthetic_results["soil_force_rate"].attrs["units"] = "furlong"
    with pytest.warns(UserWarning, match="soil_force_rate"):
        figure = plots.plot_soil_forces(synthetic_results)
    labels = [line.get_label() for line in figure.axes[0].get_lines()]
    assert labels == ["friction", "static", "total"]


def test_loaded_results_can_be_rewritten_in_place(synthetic_results, tmp_path):
    out_dir = tmp_path / "out"
    writers.write_results(synthetic_results, out_dir, SUMMARY, make_plots=False)
    with xr.open_dataset(out_dir / "results.nc") as loaded:
        writers.write_results(loaded, out_dir, SUMMARY, make_plots=False)
    with xr.open_dataset(out_dir / "results.nc") as reloaded:
        xr.testing.assert_identical(reloaded, synthetic_results)


def test_the_plan_view_draws_route_plough_and_vessel_to_scale(synthetic_results):
    # A dog-leg route; the vessel 30 m ahead of the plough, 1 m to port of its track.
    dataset = synthetic_results.copy()
    deck = json.loads(dataset.attrs["deck"])
    deck["route"] = {"waypoints": [[0.0, 0.0], [12.0, 0.0], [32.0, 2.0], [200.0, 2.0]]}
    dataset.attrs["deck"] = json.dumps(deck)
    plough = dataset["position"].values
    vessel = plough + np.array([30.0, 1.0, 0.0])
    dataset["vessel_position"] = (("time", "component"), vessel, {"units": "m"})
    figure = plots.plot_plan_view(dataset)
    plan, offsets = figure.axes[:2]
    lines = {line.get_label(): line for line in plan.get_lines()}
    assert {"route", "plough (share tip)", "vessel tow point"} <= set(lines)
    assert plan.get_aspect() == 1.0  # equal axes
    np.testing.assert_allclose(lines["vessel tow point"].get_xdata(), vessel[:, 0])
    route_x, route_y = lines["route"].get_xdata(), lines["route"].get_ydata()
    assert {12.0, 32.0} <= set(route_x) and 2.0 in route_y  # through the deck's waypoints
    # Offsets against the closed form: on the first leg (x < 12) the plough's offset is
    # its y, the synthetic 0.2 sin(x / 4) (port positive).
    offset_lines = {line.get_label(): line for line in offsets.get_lines()}
    station = offset_lines["plough (share tip)"].get_xdata()
    offset = offset_lines["plough (share tip)"].get_ydata()
    first_leg = (station > 1.0) & (station < 11.0)
    np.testing.assert_allclose(offset[first_leg], 0.2 * np.sin(station[first_leg] / 4.0), atol=1e-9)
