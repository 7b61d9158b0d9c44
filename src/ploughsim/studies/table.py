"""The text table of a study's results: one row per case, the study's key metrics.

The command line prints it and the towline study also writes it to a file, so it lives
apart from both.
"""

from __future__ import annotations

import numpy as np

#: Columns of the printed table per study: (variable, heading, scale, unit).
TABLE_COLUMNS = {
    "sandwaves": [
        ("depth_variation_ratio", "dD/H", 1.0, "-"),
        ("kinematic_depth_variation_ratio", "theory", 1.0, "-"),
        ("share_depth_minimum", "D min", 1.0, "m"),
        ("share_depth_maximum", "D max", 1.0, "m"),
        ("tow_force_mean", "F mean", 1e-3, "kN"),
        ("tow_force_peak", "F peak", 1e-3, "kN"),
        ("pitch_range", "pitch rng", 1.0, "deg"),
        ("ride_out", "ride-out", 1.0, "-"),
    ],
    "steering": [
        ("steering_offset", "offset", 1.0, "m"),
        ("lateral_offset", "drift", 1.0, "m"),
        ("final_drift_rate", "dy/dx", 1.0, "-"),
        ("final_heading", "heading", 1.0, "deg"),
        ("settling_distance", "settling", 1.0, "m"),
        ("tow_force_increase", "dF tow", 1e-3, "kN"),
    ],
    "slopes": [
        ("pitch", "pitch", 1.0, "deg"),
        ("roll", "roll", 1.0, "deg"),
        ("tow_force", "F tow", 1e-3, "kN"),
        ("skid_normal_force", "skid N port/stbd", 1e-3, "kN"),
        ("skid_arm_joint_force_magnitude", "arm joint port/stbd", 1e-3, "kN"),
    ],
    "towline": [
        ("tow_force_mean", "F mean", 1e-3, "kN"),
        ("tow_force_peak", "F peak", 1e-3, "kN"),
        ("tow_force_std", "F std", 1e-3, "kN"),
        ("tow_force_vessel_mean", "Fv mean", 1e-3, "kN"),
        ("tow_force_vessel_peak", "Fv peak", 1e-3, "kN"),
        ("tow_force_vessel_std", "Fv std", 1e-3, "kN"),
        ("share_depth_mean", "D mean", 1.0, "m"),
        ("share_depth_range", "D range", 1.0, "m"),
        ("pitch_range", "pitch rng", 1.0, "deg"),
        ("tow_force_mean_relative_difference_from_rigid", "dF/F rigid", 100.0, "%"),
        ("tow_force_peak_relative_difference_from_rigid", "dFpk/rigid", 100.0, "%"),
    ],
}


def results_table(dataset, name: str) -> str:
    """A text table: one row per case (axis values, then the study's key metrics).

    Per-side metrics (dim ``skid``) are shown as ``port/starboard``; a failed case shows
    ``failed`` and the first line of its reason.
    """
    axes = list(dataset["status"].dims)
    columns = [c for c in TABLE_COLUMNS[name] if c[0] in dataset]
    widths = [22 if dataset[var].ndim > len(axes) else 11 for var, *_ in columns]
    heading = "".join(f"{dim:>18}" for dim in axes) + "".join(
        f"{title:>{width}}" for (_, title, _, _), width in zip(columns, widths, strict=True)
    )
    units = "".join(f"{dataset[dim].attrs.get('units', ''):>18}" for dim in axes) + "".join(
        f"{unit:>{width}}" for (*_, unit), width in zip(columns, widths, strict=True)
    )
    lines = [heading, units]
    for index in np.ndindex(*dataset["status"].shape):
        selection = dict(zip(axes, index, strict=True))
        row = "".join(f"{str(dataset[dim].values[i]):>18}" for dim, i in selection.items())
        if str(dataset["status"].isel(selection).values) == "failed":
            reason = str(dataset["failure_reason"].isel(selection).values).splitlines()[0]
            lines.append(f"{row}  failed: {reason}")
            continue
        for var, _, scale, _ in columns:
            values = np.atleast_1d(dataset[var].isel(selection).values)
            if values.size > 1:
                row += f"{'/'.join(f'{v * scale:.4g}' for v in values):>22}"
            else:
                row += f"{float(values[0]) * scale:>11.4g}"
        lines.append(row)
    return "\n".join(lines)
