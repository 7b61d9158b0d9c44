"""The KP-range register and the summary of a route assessment, from ``route.nc``.

A register row is a run of stations over which the ground unit, the target DoL, the data
confidence, whether the best estimate meets the target and its governing limit do not
change. Its predicted DoL is the least over the range (a section is as good as its
worst station); with Monte Carlo, ``dol_p50`` is the least per-station median and
``dol_p90`` the least per-station DoL exceeded in 90 % of the realisations (their 10th
percentile), and ``probability_meeting_target`` the share of realisations in which every
station of the range meets the target.
"""

from __future__ import annotations

import warnings

import numpy as np
import xarray as xr

#: Register columns, in order, with units.
COLUMNS = (
    ("start_kp", "m"),
    ("end_kp", "m"),
    ("ground_unit", ""),
    ("data_confidence", ""),
    ("target_dol", "m"),
    ("dol_low", "m"),
    ("dol_best", "m"),
    ("dol_high", "m"),
    ("dol_p50", "m"),
    ("dol_p90", "m"),
    ("probability_meeting_target", ""),
    ("peak_tow_force", "kN"),
    ("mean_tow_force", "kN"),
    ("peak_utilisation", ""),
    ("mean_speed", "m/h"),
    ("minimum_speed", "m/h"),
    ("duration", "h"),
    ("flags", ""),
    ("governing_limit", ""),
    ("mean_skid_load_port", "kN"),
    ("mean_skid_load_starboard", "kN"),
    ("least_skid_load", "kN"),
    ("peak_roll", "deg"),
)


def _ranges(keys: list[tuple]) -> list[tuple[int, int]]:
    """(first, last) station index of each run of equal keys."""
    ranges, start = [], 0
    for index in range(1, len(keys) + 1):
        if index == len(keys) or keys[index] != keys[start]:
            ranges.append((start, index - 1))
            start = index
    return ranges


def _flags(best: xr.Dataset, part: slice) -> str:
    names = [name for name in best.data_vars if name.startswith("flag_")]
    raised = [name.removeprefix("flag_") for name in names if best[name].values[part].any()]
    return ";".join(raised)


def _side_loads(best: xr.Dataset, part: slice) -> dict:
    """Mean skid normal force per side and the least of either [kN]; the roll of largest
    size, signed (port side up positive, as the across slope rising to port) [deg]."""
    port = best["skid_normal_force_port"].values[part] / 1e3
    starboard = best["skid_normal_force_starboard"].values[part] / 1e3
    roll = np.degrees(best["roll"].values[part])
    peak = np.nan if np.all(np.isnan(roll)) else float(roll[np.nanargmax(np.abs(roll))])
    return {
        "mean_skid_load_port": float(np.nanmean(port)),
        "mean_skid_load_starboard": float(np.nanmean(starboard)),
        "least_skid_load": float(np.nanmin(np.minimum(port, starboard))),
        "peak_roll": peak,
    }


def register_rows(dataset: xr.Dataset) -> list[dict]:
    """One dict per register row (values in the units of :data:`COLUMNS`); NaN where no
    station of the range has a steady state."""
    with warnings.catch_warnings():  # an all-NaN range is a result (no steady state)
        warnings.simplefilter("ignore", RuntimeWarning)
        return _register_rows(dataset)


def _register_rows(dataset: xr.Dataset) -> list[dict]:
    best = dataset.sel(case="best")
    kp = dataset["kp"].values
    names = list(dataset.attrs["unit_names"])
    limits = list(dataset.attrs["governing_limits"])
    unit = dataset["unit"].values
    keys = list(
        zip(
            unit,
            dataset["target_depth_of_lowering"].values,
            dataset["data_confidence"].values,
            best["meets_target"].values,
            best["governing_limit"].values,
            strict=True,
        )
    )
    monte_carlo = "depth_of_lowering_percentiles" in dataset
    cases = set(dataset["case"].values.tolist())
    # the dynamic mode's peaks over time; the quasi-static station values otherwise
    peak_force = best["tow_force_peak"] if "tow_force_peak" in best else best["tow_force"]
    peak_use = best["utilisation_peak"] if "utilisation_peak" in best else best["utilisation"]
    rows = []
    for first, last in _ranges(keys):
        part = slice(first, last + 1)
        end = kp[min(last + 1, kp.size - 1)] if last + 1 < kp.size else kp[-1]
        dol = {
            case: dataset["depth_of_lowering"].sel(case=case).values[part]
            if case in cases
            else np.full(last + 1 - first, np.nan)
            for case in ("low", "best", "high")
        }
        row = {
            "start_kp": float(kp[first]),
            "end_kp": float(end),
            "ground_unit": names[int(unit[first])],
            "data_confidence": str(dataset["data_confidence"].values[first]),
            "target_dol": float(dataset["target_depth_of_lowering"].values[first]),
            "dol_low": float(np.nanmin(dol["low"])),
            "dol_best": float(np.nanmin(dol["best"])),
            "dol_high": float(np.nanmin(dol["high"])),
            "dol_p50": np.nan,
            "dol_p90": np.nan,
            "probability_meeting_target": np.nan,
            "peak_tow_force": float(np.nanmax(peak_force.values[part])) / 1e3,
            "mean_tow_force": float(np.nanmean(best["tow_force"].values[part])) / 1e3,
            "peak_utilisation": float(np.nanmax(peak_use.values[part])),
            "mean_speed": float(np.nanmean(best["speed"].values[part])) * 3600.0,
            "minimum_speed": float(np.nanmin(best["speed"].values[part])) * 3600.0,
            "duration": float(np.nansum(best["duration"].values[part])) / 3600.0,
            "flags": _flags(best, part),
            "governing_limit": limits[int(best["governing_limit"].values[first])],
            **_side_loads(best, part),
        }
        if monte_carlo:
            percentiles = dataset["depth_of_lowering_percentiles"]
            row["dol_p50"] = float(np.nanmin(percentiles.sel(percentile=50.0).values[part]))
            row["dol_p90"] = float(np.nanmin(percentiles.sel(percentile=10.0).values[part]))
            meets = dataset["meets_target_realisations"].values[:, part]
            row["probability_meeting_target"] = float(np.mean(np.all(meets > 0.5, axis=1)))
        rows.append(row)
    return rows


def column_headings() -> list[str]:
    """The register's column names with their units, ``peak_tow_force [kN]``."""
    return [f"{name} [{units}]" if units else name for name, units in COLUMNS]


def row_cells(row: dict, digits: int = 6) -> list[str | None]:
    """A register row's cells in column order: numbers to ``digits`` significant
    digits, None where NaN, text as it is."""
    cells = []
    for name, _ in COLUMNS:
        value = row[name]
        if isinstance(value, float):
            cells.append(None if np.isnan(value) else f"{value:.{digits}g}")
        else:
            cells.append(str(value))
    return cells


def register_csv(rows: list[dict]) -> str:
    """The register as CSV text, units in the header."""
    lines = [",".join(column_headings())]
    for row in rows:
        cells = row_cells(row)
        lines.append(
            ",".join(
                "" if cell is None else (f'"{cell}"' if "," in cell else cell) for cell in cells
            )
        )
    return "\n".join(lines) + "\n"


def summary(dataset: xr.Dataset, rows: list[dict]) -> dict:
    """Route length, durations, share meeting the target, and the failing sections."""
    kp = dataset["kp"].values
    weights = np.diff(
        np.concatenate([[kp[0]], 0.5 * (kp[1:] + kp[:-1]), [kp[-1]]])
    )  # the length each station stands for
    result = {
        "title": dataset.attrs["title"],
        "route_length_m": float(kp[-1] - kp[0]),
        "stations": int(kp.size),
        "solved_nodes": int(dataset.attrs["solved_nodes"]),
        "duration_h": {},
        "share_meeting_target": {},
    }
    result["mode"] = str(dataset.attrs.get("mode", "quasi-static"))
    for case in dataset["case"].values.tolist():
        chosen = dataset.sel(case=case)
        result["duration_h"][case] = float(np.nansum(chosen["duration"].values)) / 3600.0
        meets = chosen["meets_target"].values > 0.5
        result["share_meeting_target"][case] = float(np.sum(weights * meets) / np.sum(weights))
    if "probability_of_meeting_target" in dataset:
        probability = dataset["probability_of_meeting_target"].values
        result["realisations"] = int(dataset.attrs["realisations"])
        result["expected_share_meeting_target"] = float(
            np.sum(weights * probability) / np.sum(weights)
        )
        durations = np.nansum(
            dataset["speed_realisations"].values ** -1.0 * weights[None, :], axis=1
        )
        result["duration_h"]["p50"] = float(np.percentile(durations, 50.0)) / 3600.0
        result["duration_h"]["p90"] = float(np.percentile(durations, 90.0)) / 3600.0
    result["failing_sections"] = [
        {
            "start_kp": row["start_kp"],
            "end_kp": row["end_kp"],
            "ground_unit": row["ground_unit"],
            "target_dol": row["target_dol"],
            "dol_best": row["dol_best"],
            "why": row["governing_limit"] if row["governing_limit"] != "none" else row["flags"],
            "flags": row["flags"],
        }
        for row in rows
        if row["dol_best"] < row["target_dol"] - 1e-3 or "insufficient_information" in row["flags"]
    ]
    return result


def summary_text(result: dict) -> str:
    """The summary as console lines."""
    lines = [
        f"{result['title']} ({result['mode']})",
        f"route length {result['route_length_m'] / 1e3:.3f} km, {result['stations']} stations, "
        + (
            "towed in the time domain, one run per case"
            if result["mode"] == "dynamic"
            else f"{result['solved_nodes']} steady solves"
        ),
        "duration: "
        + ", ".join(f"{case} {hours:.1f} h" for case, hours in result["duration_h"].items()),
        "share of the route meeting the target DoL: "
        + ", ".join(
            f"{case} {share:.1%}" for case, share in result["share_meeting_target"].items()
        ),
    ]
    if "expected_share_meeting_target" in result:
        lines.append(
            f"Monte Carlo ({result['realisations']} realisations): expected share meeting the "
            f"target {result['expected_share_meeting_target']:.1%}"
        )
    failing = result["failing_sections"]
    lines.append(f"sections not meeting the target or short of data: {len(failing)}")
    for section in failing[:20]:
        lines.append(
            f"  KP {section['start_kp']:9.1f} - {section['end_kp']:9.1f} m  "
            f"{section['ground_unit']:<16} target {section['target_dol']:.2f} m, best "
            f"{section['dol_best']:.2f} m: {section['why'] or 'meets'}"
        )
    if len(failing) > 20:
        lines.append(f"  ... and {len(failing) - 20} more (register.csv)")
    return "\n".join(lines)
