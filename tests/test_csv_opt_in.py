"""timeseries.csv is written only when the deck asks (output.csv = true), one row a record."""

from __future__ import annotations

import csv

import xarray as xr

from ploughsim.cli import main
from ploughsim.deck.loader import load_scenario


def test_csv_on_request_has_one_row_per_record_period(tmp_path, capsys):
    deck = tmp_path / "trial.toml"
    arguments = ["--plough", "onshore-prototype", "--soil", "dry-field-soil", "--duration", "2 s"]
    assert main(["new", str(deck), *arguments]) == 0
    text = deck.read_text()
    assert "csv = false" in text
    deck.write_text(text.replace("csv = false", "csv = true\nrecord_period = 0.25"))
    assert main(["run", str(deck), "--quiet", "--out", str(tmp_path / "out")]) == 0
    with open(tmp_path / "out" / "timeseries.csv", newline="") as stream:
        rows = list(csv.reader(stream))[1:]
    times = [float(row[0]) for row in rows]
    # 2 s at 0.25 s: t = 0, 0.25, ..., 2.0 -- nine rows, not the 201 steps of 10 ms
    assert len(times) == 9 and times[1] - times[0] == 0.25 and times[-1] == 2.0
    assert len(times) == xr.open_dataset(tmp_path / "out" / "results.nc").sizes["time"]
    capsys.readouterr()


def test_the_older_key_still_asks_for_the_csv(tmp_path):
    deck = tmp_path / "old.toml"
    assert (
        main(["new", str(deck), "--plough", "onshore-prototype", "--soil", "dry-field-soil"]) == 0
    )
    deck.write_text(deck.read_text().replace("csv = false", "timeseries_csv = true"))
    assert load_scenario(deck).deck.output.csv is True
