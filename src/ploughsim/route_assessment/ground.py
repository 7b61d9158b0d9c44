r"""The ground model along the route: units by KP, their estimates, CPTs and data cover.

Each unit has a soil section (the deck's ``[soil]`` unless it gives its own) and
optionally one varied key, its ``parameter``, with low / best / high estimates. A
station's value of that key is the best estimate times a *strength multiplier*
:math:`m`; the low and high cases use :math:`m = \text{low}/\text{best}` and
:math:`\text{high}/\text{best}`.

CPTs inside a unit whose parameter is the undrained shear strength set its best
estimate locally: :math:`s_u` from the CPT (:func:`ploughsim.soil.cpt.interpret_cpt`,
:math:`s_u = q_{net}/N_{kt}`, :math:`N_{kt} = 15`) averaged over the cut,
0 to the deepest target DoL, divided by the unit's best estimate, interpolated linearly
in KP between the unit's CPTs and held beyond its outermost ones (a CPT never reaches
across a unit boundary). For other parameters a CPT is data cover and its qc is drawn
on the alignment chart, but it does not change the estimate: no correlation from a cone
to, say, a calibrated static coefficient is general enough to apply silently.

Data cover: the distance from each station to the nearest CPT or listed sample of its
own unit. Beyond ``route.max_data_spacing`` the station is flagged "insufficient
information"; within half of it the confidence is "high", otherwise "medium".
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from ploughsim.deck.errors import DeckError
from ploughsim.route_assessment.geometry import RouteLine
from ploughsim.soil.cpt import CPTError, CPTProfile, interpret_cpt, read_cpt_ags4, read_cpt_csv

#: Cone factor N_kt for s_u from a CPT [-] (Lunne, Robertson & Powell 1997: 10-20).
CONE_FACTOR = 15.0
CONFIDENCE_LEVELS = ("high", "medium", "insufficient")


@dataclass(frozen=True)
class LocatedCPT:
    """A CPT with its KP [m], its offset from the route [m] and the unit it lies in."""

    profile: CPTProfile
    kp: float
    offset: float
    unit: int


@dataclass(frozen=True)
class GroundModel:
    """Units at the stations and the deterministic strength multipliers.

    ``unit`` is the unit index of each station; ``cpt_multiplier`` the multiplier of
    the unit's best estimate from its CPTs (1 where none applies); ``data_distance``
    the distance to the nearest data of the station's unit [m] (inf where none).
    """

    soils: tuple[dict[str, Any], ...]
    names: tuple[str, ...]
    parameters: tuple[str | None, ...]
    best: tuple[float | None, ...]
    estimate_ratios: tuple[tuple[float, float], ...]  # (low/best, high/best)
    unit: np.ndarray
    cpt_multiplier: np.ndarray
    data_distance: np.ndarray
    cpts: tuple[LocatedCPT, ...]

    def confidence(self, max_data_spacing: float) -> np.ndarray:
        """'high', 'medium' or 'insufficient' at each station."""
        levels = np.full(self.unit.shape, "medium", dtype=object)
        levels[self.data_distance <= 0.5 * max_data_spacing] = "high"
        levels[self.data_distance > max_data_spacing] = "insufficient"
        return levels


def _unit_soils(deck, scenario) -> list[dict[str, Any]]:
    """Each unit's soil section as a raw table, its own or the deck's, validated."""
    base = deck.soil.model_dump(mode="python")
    base.pop("preset", None)
    soils = []
    for index, unit in enumerate(deck.route.units):
        soil = dict(unit.soil) if unit.soil is not None else dict(base)
        try:
            scenario.with_changes({"soil": soil})
        except DeckError as error:
            raise DeckError(
                [(f"route.units[{index}].{key}", message) for key, message in error.problems]
            ) from None
        soils.append(soil)
    return soils


def _resolved_value(scenario, soil: dict[str, Any], parameter: str, index: int) -> float:
    value = getattr(scenario.with_changes({"soil": soil}).deck.soil, parameter, None)
    if value is None:
        raise DeckError(
            [
                (
                    f"route.units[{index}].parameter",
                    f"{parameter!r} is not a key of this unit's soil model; give a key of "
                    f"its model or leave parameter out",
                )
            ]
        )
    return float(value)


def _read_cpt(entry, folder: Path, index: int) -> CPTProfile:
    path = Path(entry.file) if Path(entry.file).is_absolute() else folder / entry.file
    try:
        if path.suffix.lower() == ".ags":
            return read_cpt_ags4(path, entry.location)
        return read_cpt_csv(path)
    except CPTError as error:
        raise DeckError([(f"route.cpts[{index}].file", str(error))]) from None


def ags4_position(path: Path, location: str | None) -> tuple[float, float]:
    """LOCA_NATE, LOCA_NATN of a location in an AGS4 file [m]."""
    from python_ags4 import AGS4

    tables, _ = AGS4.AGS4_to_dataframe(str(path))
    table = tables.get("LOCA")
    if table is None or "LOCA_NATE" not in table.columns or "LOCA_NATN" not in table.columns:
        raise ValueError("the file has no LOCA group with LOCA_NATE and LOCA_NATN")
    table = AGS4.convert_to_numeric(table)
    table = table[table["HEADING"] == "DATA"]
    if location is not None:
        table = table[table["LOCA_ID"].astype(str) == location]
    if len(table) != 1:
        raise ValueError("give route.cpts[].location (one LOCA_ID) or its kp")
    return float(table["LOCA_NATE"].iloc[0]), float(table["LOCA_NATN"].iloc[0])


def _locate_cpts(deck, folder: Path, route: RouteLine) -> list[tuple[CPTProfile, float, float]]:
    located = []
    for index, entry in enumerate(deck.route.cpts):
        profile = _read_cpt(entry, folder, index)
        if entry.kp is not None:
            kp, offset = float(entry.kp), 0.0
        else:
            try:
                easting, northing = ags4_position(folder / entry.file, entry.location)
            except ValueError as error:
                raise DeckError([(f"route.cpts[{index}].kp", str(error))]) from None
            kp, offset = route.project(easting, northing)
            if offset > deck.route.maximum_cpt_offset:
                raise DeckError(
                    [
                        (
                            f"route.cpts[{index}].file",
                            f"the CPT lies {offset:.0f} m off the route, more than "
                            f"route.maximum_cpt_offset ({deck.route.maximum_cpt_offset:g} m)",
                        )
                    ]
                )
        if not route.kp[0] <= kp <= route.kp[-1]:
            raise DeckError(
                [
                    (
                        f"route.cpts[{index}].kp",
                        f"must lie on the route, KP {route.kp[0]:g} m to {route.kp[-1]:g} m; "
                        f"got {kp:g} m",
                    )
                ]
            )
        located.append((profile, kp, offset))
    return located


def unit_index(units, kp: np.ndarray) -> np.ndarray:
    """Index of the unit each KP lies in (the later one at a shared boundary)."""
    starts = np.array([unit.start_kp for unit in units])
    return np.clip(np.searchsorted(starts, kp, side="right") - 1, 0, len(units) - 1)


def _check_units_cover(units, route: RouteLine) -> None:
    if not units:
        raise DeckError([("route.units", "give at least one ground unit")])
    for name, kp, edge in (
        ("units[0].start_kp", units[0].start_kp, route.kp[0]),
        (f"units[{len(units) - 1}].end_kp", units[-1].end_kp, route.kp[-1]),
    ):
        if abs(kp - edge) > 1e-3:
            raise DeckError(
                [
                    (
                        f"route.{name}",
                        f"the units must cover the route from KP {route.kp[0]:g} m to "
                        f"{route.kp[-1]:g} m; got {kp:g} m",
                    )
                ]
            )


def _cpt_strength(cpt: CPTProfile, soil: dict[str, Any], depth: float) -> float:
    """Mean s_u of a CPT over 0 to ``depth`` [Pa]."""
    weight = float(soil.get("submerged_unit_weight", 7000.0))
    interpretation = interpret_cpt(cpt, weight, cone_factor=CONE_FACTOR)
    inside = interpretation.depth <= max(depth, float(interpretation.depth[0]))
    return float(np.mean(interpretation.undrained_shear_strength[inside]))


def build_ground_model(deck, scenario, folder: Path, route: RouteLine, kp: np.ndarray, depth):
    """The ground model at the station KPs; ``depth`` is the deepest target DoL [m].

    Raises
    ------
    DeckError
        Naming the key: units that do not cover the route, a unit soil that does not
        validate or lacks its parameter, a CPT that cannot be read, lies off the route or
        outside the route's KP range.
    """
    units = deck.route.units
    _check_units_cover(units, route)
    soils = _unit_soils(deck, scenario)
    best, ratios = [], []
    for index, (unit, soil) in enumerate(zip(units, soils, strict=True)):
        if unit.parameter is None:
            best.append(None)
            ratios.append((1.0, 1.0))
            continue
        value = (
            unit.best
            if unit.best is not None
            else _resolved_value(scenario, soil, unit.parameter, index)
        )
        if unit.best is not None:
            soil[unit.parameter] = value
        best.append(value)
        ratios.append(
            (
                (unit.low if unit.low is not None else value) / value,
                (unit.high if unit.high is not None else value) / value,
            )
        )
    station_unit = unit_index(units, kp)
    located = []
    for profile, cpt_kp, offset in _locate_cpts(deck, folder, route):
        located.append(
            LocatedCPT(profile, cpt_kp, offset, int(unit_index(units, np.array([cpt_kp]))[0]))
        )
    multiplier = np.ones(kp.shape)
    distance = np.full(kp.shape, np.inf)
    for index, unit in enumerate(units):
        here = station_unit == index
        data = [c.kp for c in located if c.unit == index] + list(unit.sample_kps)
        if data:
            distance[here] = np.min(np.abs(kp[here, None] - np.array(data)[None, :]), axis=1)
        cpts = sorted((c for c in located if c.unit == index), key=lambda c: c.kp)
        if unit.parameter == "undrained_shear_strength" and cpts:
            ratio = [_cpt_strength(c.profile, soils[index], depth) / best[index] for c in cpts]
            multiplier[here] = np.exp(
                np.interp(kp[here], [c.kp for c in cpts], np.log(np.maximum(ratio, 1e-6)))
            )
    return GroundModel(
        tuple(soils),
        tuple(unit.name for unit in units),
        tuple(unit.parameter for unit in units),
        tuple(best),
        tuple(ratios),
        station_unit,
        multiplier,
        distance,
        tuple(located),
    )
