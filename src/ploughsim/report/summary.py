"""The numbers of a run's report: header, key results against their limits, events.

Means are taken over the steady window of :meth:`ploughsim.results.Results.steady_window`
(the last quarter of the run, as in ``summary.json``), so that start-up transients do not
bias them; peaks, minima and ranges over the whole run, because a design load or a
shallow spot matters wherever it happens. Every figure keeps its stored SI value: the
HTML shows it in display units and carries the SI value in a ``data-value`` attribute,
which is what the tests compare against values computed independently.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
import xarray as xr

from ploughsim.report.loading import DeckRecord, json_attribute
from ploughsim.results import Results


@dataclass(frozen=True)
class KeyFigure:
    """One key result.

    Attributes
    ----------
    key
        Stable identifier, e.g. ``"tow_force_peak"`` (the ``data-key`` in the HTML).
    label
        What the figure is, in words.
    value
        The value in the stored SI unit.
    units
        CF unit string of ``value``.
    limit
        What to compare it with (bollard pull, target depth), same unit; None if none.
    limit_label
        Name of the limit.
    """

    key: str
    label: str
    value: float
    units: str
    limit: float | None = None
    limit_label: str = ""

    @property
    def ratio(self) -> float | None:
        """``value / limit``, or None without a (non-zero) limit."""
        if self.limit is None or self.limit == 0.0 or not math.isfinite(self.value):
            return None
        return self.value / self.limit


def header_fields(dataset: xr.Dataset) -> list[tuple[str, str]]:
    """Provenance shown at the top: scenario, version, deck hash, date, engine, ending."""
    fields = [
        ("scenario", str(dataset.attrs.get("title") or dataset.attrs.get("deck_title") or "")),
        ("ploughsim version", str(dataset.attrs.get("ploughsim_version", ""))),
        ("deck sha256", str(dataset.attrs.get("deck_sha256", ""))),
        ("created", str(dataset.attrs.get("created", ""))),
        ("deck file", str(dataset.attrs.get("deck_source", ""))),
    ]
    if "engine" in dataset.attrs:
        fields.append(("engine", str(dataset.attrs["engine"])))
    if "termination" in dataset.attrs:
        fields.append(("termination", str(dataset.attrs["termination"])))
    return [(name, value) for name, value in fields if value]


def engine_settings(dataset: xr.Dataset) -> dict[str, Any]:
    """The engine settings (``attrs["engine_settings"]``, JSON text) as a mapping."""
    settings = json_attribute(dataset, "engine_settings", {})
    return settings if isinstance(settings, dict) else {"engine_settings": settings}


def events(dataset: xr.Dataset) -> list[dict[str, Any]]:
    """The run's events: ``{kind, time, distance, message}`` each (ride-out, limits...).

    A run that stopped early (``termination`` other than ``completed``) ends with a
    ``divergence`` event at the last recorded time and distance.
    """
    listed = json_attribute(dataset, "events", [])
    found = (
        [event for event in listed if isinstance(event, dict)] if isinstance(listed, list) else []
    )
    termination = str(dataset.attrs.get("termination", "completed"))
    if termination != "completed" and dataset.sizes.get("time", 0):
        found.append(
            {
                "kind": "divergence",
                "time": float(dataset["time"].values[-1]),
                "distance": float(dataset["distance"].values[-1])
                if "distance" in dataset.coords or "distance" in dataset
                else float("nan"),
                "message": termination,
            }
        )
    return found


def bollard_pull(record: DeckRecord) -> float | None:
    """The vessel's bollard pull [N] from the deck, None when the deck gives none."""
    if record.deck is not None:
        value = getattr(record.deck.vessel, "bollard_pull", None)
    else:
        value = record.raw.get("vessel", {}).get("bollard_pull")
    return None if value is None else float(value)


def rated_tow_force(record: DeckRecord) -> float | None:
    """The plough's rated tow force [N] from the deck, None when the deck gives none."""
    if record.deck is not None:
        value = getattr(record.deck.plough, "rated_tow_force", None)
    else:
        value = record.raw.get("plough", {}).get("rated_tow_force")
    return None if value is None else float(value)


def target_depth(dataset: xr.Dataset, record: DeckRecord) -> float | None:
    """The run's target share depth [m]: the last recorded ``target_depth`` (a schedule's
    final target), else, in results without it, the deck's ``control.target_depth``;
    None when unknown."""
    if "target_depth" in dataset and dataset["target_depth"].size:
        return float(dataset["target_depth"][-1])
    if record.deck is not None:
        return float(record.deck.control.target_depth)
    value = record.raw.get("control", {}).get("target_depth")
    return None if value is None else float(value)


def steady_window(dataset: xr.Dataset) -> xr.Dataset:
    """The steady window of the run (same rule as ``summary.json``)."""
    return Results(dataset).steady_window()


def _finite(values: np.ndarray) -> np.ndarray:
    values = np.asarray(values, float).ravel()
    return values[np.isfinite(values)]


def _mean(values) -> float:
    finite = _finite(values)
    return float(np.mean(finite)) if finite.size else math.nan


def _maximum(values) -> float:
    finite = _finite(values)
    return float(np.max(finite)) if finite.size else math.nan


def _minimum(values) -> float:
    finite = _finite(values)
    return float(np.min(finite)) if finite.size else math.nan


def key_figures(dataset: xr.Dataset, record: DeckRecord) -> list[KeyFigure]:
    """The key results of a run (module docstring for the windows)."""
    window = steady_window(dataset)
    pull = bollard_pull(record)
    target = target_depth(dataset, record)
    figures = [
        KeyFigure(
            "tow_force_mean",
            "tow force at the bridle, mean over the steady window",
            _mean(window["tow_force"].values),
            "N",
            pull,
            "bollard pull",
        ),
        KeyFigure(
            "tow_force_peak",
            "tow force at the bridle, peak",
            _maximum(dataset["tow_force"].values),
            "N",
            pull,
            "bollard pull",
        ),
    ]
    rating = rated_tow_force(record)
    if rating is not None:
        figures.append(
            KeyFigure(
                "tow_force_peak_against_rating",
                "tow force at the bridle, peak, against the plough's rating",
                _maximum(dataset["tow_force"].values),
                "N",
                rating,
                "rated tow force",
            )
        )
    if "tow_force_vessel" in dataset:
        figures.append(
            KeyFigure(
                "tow_force_vessel_peak",
                "tow force at the vessel, peak",
                _maximum(dataset["tow_force_vessel"].values),
                "N",
                pull,
                "bollard pull",
            )
        )
    depth = dataset["share_depth"].values if "share_depth" in dataset else np.array([])
    figures += [
        KeyFigure(
            "share_depth_mean",
            "share depth, mean over the steady window",
            _mean(window["share_depth"].values) if depth.size else math.nan,
            "m",
            target,
            "target depth",
        ),
        KeyFigure(
            "share_depth_min", "share depth, minimum", _minimum(depth), "m", target, "target depth"
        ),
    ]
    for name in ("pitch", "roll"):
        if name in dataset:
            values = dataset[name].values
            figures.append(KeyFigure(f"{name}_min", f"{name}, minimum", _minimum(values), "degree"))
            figures.append(KeyFigure(f"{name}_max", f"{name}, maximum", _maximum(values), "degree"))
            figures.append(
                KeyFigure(
                    f"{name}_range",
                    f"{name} range, maximum less minimum",
                    _maximum(values) - _minimum(values),
                    "degree",
                )
            )
    if "skid_arm_joint_force" in dataset:
        joint = dataset["skid_arm_joint_force"]
        magnitude = np.sqrt((joint**2).sum("component"))
        for skid in joint["skid"].values:
            figures.append(
                KeyFigure(
                    f"skid_arm_joint_force_peak_{skid}",
                    f"skid-arm joint force magnitude, peak, {skid}",
                    _maximum(magnitude.sel(skid=skid).values),
                    "N",
                )
            )
    for name, text, dim in (
        ("depth_cylinder_force", "depth-cylinder force", "skid"),
        ("steering_cylinder_force", "steering-cylinder force", "steering_cylinder"),
    ):
        if name not in dataset:
            continue
        for side in dataset[dim].values:
            values = dataset[name].sel({dim: side}).values
            # The largest magnitude, with its sign: thrust (compression) is positive.
            finite = _finite(values)
            peak = float(finite[np.argmax(np.abs(finite))]) if finite.size else math.nan
            figures.append(
                KeyFigure(
                    f"{name}_peak_{side}", f"{text}, peak magnitude (signed), {side}", peak, "N"
                )
            )
    if dataset["time"].size:
        figures.append(
            KeyFigure("simulated_time", "simulated time", float(dataset["time"][-1]), "s")
        )
        figures.append(KeyFigure("distance", "distance towed", float(dataset["distance"][-1]), "m"))
    if "energy_balance_error" in dataset and dataset["energy_balance_error"].size:
        figures.append(
            KeyFigure(
                "energy_balance_error",
                "energy balance error at the end",
                float(dataset["energy_balance_error"].values[-1]),
                "1",
            )
        )
    return figures
