"""The alignment chart (one KP axis, six panels) and the plan view, from ``route.nc``.

Top to bottom: seabed and DoL reference; ground units with the varied parameter and
the CPTs' cone resistance; tow force (best, low-high band, P10-P90 band with Monte
Carlo; in the dynamic mode the station means as the best line and a mean-to-peak band)
against bollard pull, render tension and rating; achieved DoL against the target
and the plough's maximum depth; speed and cumulative time; flag bands. The plan view
colours the route by the best estimate's margin to the target DoL.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import xarray as xr

FLAG_COLOURS = {
    "insufficient_information": "tab:gray",
    "speed_limited": "tab:orange",
    "below_target": "tab:red",
    "ride_out": "black",
    "slope": "tab:purple",
    "tipping": "tab:brown",
    "no_steady_state": "tab:pink",
    "not_run": "tab:pink",
}


def cpt_markers(dataset: xr.Dataset) -> tuple[np.ndarray, np.ndarray]:
    """KP [m] and mean qc over the cut [Pa] of the route's CPTs, from route.nc's
    attributes ``cpt_kp`` and ``cpt_mean_qc`` (empty where there are none)."""
    kp = np.atleast_1d(np.asarray(dataset.attrs.get("cpt_kp", []), dtype=float))
    qc = np.atleast_1d(np.asarray(dataset.attrs.get("cpt_mean_qc", []), dtype=float))
    if kp.shape != qc.shape:
        return np.array([]), np.array([])
    return kp, qc


def _band(axis, kp, low, high, colour, label):
    axis.fill_between(kp, low, high, color=colour, alpha=0.25, linewidth=0, label=label)


def _unit_panel(axis, dataset, kp, cpts):
    names = list(dataset.attrs["unit_names"])
    unit = dataset["unit"].values
    colours = ["tab:olive", "tab:cyan", "tab:pink", "tab:green", "tab:blue", "tab:orange"]
    for index, name in enumerate(names):
        here = unit == index
        if not here.any():
            continue
        axis.axvspan(
            kp[here][0] / 1e3, kp[here][-1] / 1e3, color=colours[index % len(colours)], alpha=0.2
        )
        axis.text(
            kp[here].mean() / 1e3,
            1.02,
            name,
            transform=axis.get_xaxis_transform(),
            ha="center",
            va="bottom",
            fontsize=7,
        )
    multiplier = dataset["strength_multiplier"].sel(case="best").values
    axis.plot(kp / 1e3, multiplier, color="k", linewidth=1.0, label="best-estimate multiplier")
    axis.set_ylabel("strength\nmultiplier [-]")
    if cpts:
        twin = axis.twinx()
        for cpt_kp, qc in cpts:
            twin.plot([cpt_kp / 1e3], [qc / 1e6], "v", color="tab:blue")
        twin.set_yscale("log")  # sand and clay cones differ a hundredfold
        twin.set_ylabel("CPT mean qc [MPa]", color="tab:blue")


def alignment_chart(dataset: xr.Dataset, path: Path, cpts=()) -> None:
    """Write the alignment chart PNG; ``cpts`` are (KP [m], mean qc over the cut [Pa])."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    kp = dataset["kp"].values
    km = kp / 1e3
    best = dataset.sel(case="best")
    figure, axes = plt.subplots(6, 1, figsize=(13, 15), sharex=True)
    axes[0].plot(km, dataset["seabed_height"].values, color="tab:brown", label="seabed")
    axes[0].plot(
        km,
        dataset["reference_level"].values,
        "--",
        color="k",
        linewidth=0.8,
        label=f"DoL reference ({dataset.attrs['dol_reference']})",
    )
    axes[0].set_ylabel("bed height [m]")
    axes[0].legend(loc="upper right", fontsize=7)
    _unit_panel(axes[1], dataset, kp, cpts)
    force = axes[2]
    cases = set(dataset["case"].values.tolist())
    dynamic = dataset.attrs.get("mode") == "dynamic"
    if {"low", "high"} <= cases:
        _band(
            force,
            km,
            dataset["tow_force"].sel(case="low").values / 1e3,
            dataset["tow_force"].sel(case="high").values / 1e3,
            "tab:blue",
            "low-high",
        )
    if "tow_force_peak" in best:  # the dynamic mode: station mean to peak over time
        _band(
            force,
            km,
            best["tow_force"].values / 1e3,
            best["tow_force_peak"].values / 1e3,
            "tab:purple",
            "mean-peak (dynamic)",
        )
    if "tow_force_percentiles" in dataset:
        band = dataset["tow_force_percentiles"]
        _band(
            force,
            km,
            band.sel(percentile=10.0).values / 1e3,
            band.sel(percentile=90.0).values / 1e3,
            "tab:red",
            "P10-P90",
        )
    line_label = "best, dynamic (station mean)" if dynamic else "best"
    force.plot(km, best["tow_force"].values / 1e3, color="tab:blue", label=line_label)
    for name, style in (("bollard_pull", "-"), ("render_tension", "--"), ("rated_tow_force", ":")):
        value = float(dataset.attrs[name])
        if np.isfinite(value):
            force.axhline(
                value / 1e3, color="k", linestyle=style, linewidth=0.9, label=name.replace("_", " ")
            )
    force.set_ylabel("tow force [kN]")
    force.legend(loc="upper right", fontsize=7, ncol=3)
    depth = axes[3]
    if {"low", "high"} <= cases:
        _band(
            depth,
            km,
            dataset["depth_of_lowering"].sel(case="low").values,
            dataset["depth_of_lowering"].sel(case="high").values,
            "tab:green",
            "low-high",
        )
    if "depth_of_lowering_percentiles" in dataset:
        p90 = dataset["depth_of_lowering_percentiles"].sel(percentile=10.0).values
        depth.plot(km, p90, color="tab:red", linewidth=0.9, label="P90 (exceeded in 90 %)")
    depth.plot(km, best["depth_of_lowering"].values, color="tab:green", label=line_label)
    depth.plot(km, dataset["target_depth_of_lowering"].values, color="k", label="target")
    depth.axhline(
        dataset.attrs["maximum_share_depth"], color="k", linestyle=":", label="plough maximum depth"
    )
    depth.invert_yaxis()
    depth.set_ylabel("DoL [m]")
    depth.legend(loc="lower right", fontsize=7, ncol=3)
    speed = axes[4]
    speed.plot(km, best["speed"].values * 3600.0, color="tab:orange", label="speed")
    speed.set_ylabel("speed [m/h]", color="tab:orange")
    speed.set_ylim(bottom=0.0)
    hours = speed.twinx()
    hours.plot(km, best["cumulative_time"].values / 3600.0, color="k", linewidth=0.9)
    hours.set_ylabel("cumulative time [h]")
    flags = axes[5]
    names = [n for n in best.data_vars if n.startswith("flag_")]
    for row, name in enumerate(names):
        raised = best[name].values > 0
        flag = name.removeprefix("flag_")
        flags.fill_between(
            km, row, row + 0.8, where=raised, step="mid", color=FLAG_COLOURS.get(flag, "tab:gray")
        )
    flags.set_yticks(np.arange(len(names)) + 0.4)
    flags.set_yticklabels([n.removeprefix("flag_").replace("_", " ") for n in names], fontsize=7)
    flags.set_xlabel("KP [km]")
    figure.suptitle(dataset.attrs["title"], fontsize=10)
    figure.tight_layout()
    figure.savefig(path, dpi=110)
    plt.close(figure)


def plan_view(dataset: xr.Dataset, path: Path) -> None:
    """Write the plan view PNG: the route coloured by the margin to the target DoL."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    margin = dataset["margin"].sel(case="best").values
    easting, northing = dataset["easting"].values, dataset["northing"].values
    figure, axis = plt.subplots(figsize=(9, 7))
    limit = max(float(np.nanmax(np.abs(margin))), 0.05)
    points = axis.scatter(easting, northing, c=margin, cmap="RdYlGn", vmin=-limit, vmax=limit, s=6)
    figure.colorbar(points, ax=axis, label="margin to target DoL, best estimate [m]")
    for kp in np.arange(0.0, dataset["kp"].values[-1] + 1.0, 1000.0):
        index = int(np.argmin(np.abs(dataset["kp"].values - kp)))
        axis.annotate(f"KP {kp / 1e3:.0f}", (easting[index], northing[index]), fontsize=7)
    axis.set_xlabel("easting [m]")
    axis.set_ylabel("northing [m]")
    axis.set_aspect("equal", adjustable="datalim")
    axis.set_title(dataset.attrs["title"], fontsize=9)
    figure.tight_layout()
    figure.savefig(path, dpi=110)
    plt.close(figure)
