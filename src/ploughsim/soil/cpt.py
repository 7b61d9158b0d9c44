r"""Cone penetration test (CPT) data: reading CSV and AGS4 files, and soil profiles from them.

A :class:`CPTProfile` holds the measured cone resistance :math:`q_c`, sleeve friction
:math:`f_s` and shoulder pore pressure :math:`u_2` against depth below the seabed, in SI.
Readings are taken as referenced to the seabed (the cone zeroed there, as offshore CPT
systems are), so the hydrostatic pressure is :math:`u_0 = \gamma_w z` from the seabed and
the total vertical stress :math:`\sigma_{v0} = \sigma'_{v0} + u_0`.

:func:`read_cpt_csv` and :func:`read_cpt_ags4` read files; :func:`interpret_cpt` derives
per-depth parameters with :mod:`ploughsim.soil.correlations`; :func:`profile_from_cpt`
turns them into a layered :class:`~ploughsim.soil.profile.SoilProfile`.
"""

from __future__ import annotations

import csv
import math
import re
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Literal

import numpy as np

from ploughsim.quantity_text import check_quantity_text
from ploughsim.soil import correlations
from ploughsim.soil.profile import (
    DEFAULT_ADHESION_FACTOR,
    DEFAULT_INTERFACE_FRICTION_RATIO,
    PropertyFunction,
    ScaledProperty,
    SoilLayer,
    SoilProfile,
    TabulatedProperty,
    as_property,
)
from ploughsim.unit_table import excerpt
from ploughsim.units import registry

#: Unit weight of sea water used for the hydrostatic pore pressure [N/m3] (1025 kg/m3 g).
SEA_WATER_UNIT_WEIGHT = 1025.0 * 9.80665

#: Smallest vertical effective stress used in the stress-normalised correlations [Pa]:
#: they are singular at the seabed and uncalibrated in the top decimetres.
MINIMUM_EFFECTIVE_STRESS = 1e3

#: Largest reading accepted in each column [SI]: qc 200 MPa (above the hardest cemented
#: sands a cone meets), fs and u2 100 MPa (generous: a few MPa is already high), depth
#: 200 m; beyond these a reading is a unit or data error, and the correlations would give
#: strengths the share laws cannot balance.
MAXIMUM_READING: dict[str, float] = {"depth": 200.0, "qc": 200e6, "fs": 100e6, "u2": 100e6}

#: Units assumed for CSV columns whose header carries none.
CSV_DEFAULT_UNITS: dict[str, str] = {"depth": "m", "qc": "MPa", "fs": "kPa", "u2": "kPa"}

_SI = {"depth": "m", "qc": "Pa", "fs": "Pa", "u2": "Pa"}
_MEANING = {
    "depth": "depth below the seabed",
    "qc": "cone resistance",
    "fs": "sleeve friction",
    "u2": "shoulder pore pressure",
}
_HEADER = re.compile(r"^\s*(depth|qc|fs|u2)\s*(?:\[(.*)\]|\((.*)\)|_(.*))?\s*$", re.IGNORECASE)


class CPTError(ValueError):
    """CPT data were refused; the message names the column (or AGS4 field) and the range."""


@dataclass(frozen=True, eq=False)
class CPTProfile:
    """One CPT sounding, in SI units.

    Attributes
    ----------
    depth
        Depth below the seabed [m], >= 0, strictly increasing.
    qc
        Measured cone resistance :math:`q_c` [Pa], >= 0.
    fs
        Sleeve friction :math:`f_s` [Pa], finite.
    u2
        Shoulder pore pressure :math:`u_2` [Pa]; ``nan`` where not measured (treated as
        zero in :math:`q_t`). Defaults to all ``nan``.
    location
        Location identifier (AGS4 ``LOCA_ID``, or the CSV file name).
    """

    depth: np.ndarray
    qc: np.ndarray
    fs: np.ndarray
    u2: np.ndarray | None = None
    location: str = ""

    def __post_init__(self) -> None:
        depth = np.array(self.depth, dtype=float).ravel()
        arrays = {"depth": depth}
        for name in ("qc", "fs", "u2"):
            raw = getattr(self, name)
            array = np.full(depth.shape, np.nan) if raw is None else np.array(raw, dtype=float)
            arrays[name] = array.ravel()
        for name, array in arrays.items():
            if array.shape != depth.shape:
                raise CPTError(f"{name}: has {array.size} values but depth has {depth.size}")
            if name != "u2" and not np.all(np.isfinite(array)):
                row = int(np.flatnonzero(~np.isfinite(array))[0])
                raise CPTError(f"{name}: must be a finite number at every depth (row {row})")
            if name == "u2" and np.any(np.isinf(array)):
                raise CPTError("u2: must be finite or nan (not measured)")
            array.setflags(write=False)
            object.__setattr__(self, name, array)
        if depth.size == 0:
            raise CPTError("depth: the CPT has no readings")
        if depth[0] < 0.0:
            raise CPTError(f"depth: must be >= 0 m below the seabed, got {depth[0]:g} m")
        steps = np.diff(depth)
        if np.any(steps <= 0.0):
            row = int(np.flatnonzero(steps <= 0.0)[0]) + 1
            raise CPTError(
                f"depth: must increase strictly down the sounding; row {row} is "
                f"{depth[row]:g} m after {depth[row - 1]:g} m"
            )
        if np.any(self.qc < 0.0):
            row = int(np.flatnonzero(self.qc < 0.0)[0])
            raise CPTError(
                f"qc: must be >= 0 Pa (cone resistance), got {self.qc[row]:g} Pa at row {row}"
            )

    def corrected_cone_resistance(self, net_area_ratio: float = 0.8) -> np.ndarray:
        r"""Cone resistance corrected for pore pressure: :math:`q_t = q_c + (1 - a)\,u_2` [Pa].

        Parameters
        ----------
        net_area_ratio
            :math:`a` [-], in (0, 1]; 0.8 is typical (the cone's calibration gives it).
            Where :math:`u_2` is ``nan`` the correction is zero.
        """
        if not 0.0 < net_area_ratio <= 1.0:
            raise CPTError(f"net_area_ratio: must be in (0, 1], got {net_area_ratio:g}")
        return self.qc + (1.0 - net_area_ratio) * np.nan_to_num(self.u2, nan=0.0)

    def net_cone_resistance(self, vertical_total_stress, net_area_ratio: float = 0.8):
        r"""Net cone resistance :math:`q_{net} = q_t - \sigma_{v0}` [Pa].

        Parameters
        ----------
        vertical_total_stress
            :math:`\sigma_{v0}` [Pa] at each depth (or one number).
        net_area_ratio
            :math:`a` [-] of :meth:`corrected_cone_resistance`.
        """
        return self.corrected_cone_resistance(net_area_ratio) - np.asarray(
            vertical_total_stress, dtype=float
        )


def _unit_factor(unit: str, column: str, where: str) -> float:
    """Factor converting a value in ``unit`` to the SI unit of ``column``."""
    target = _SI[column]
    try:
        check_quantity_text(unit)  # before pint: a power such as 9**9**9 never finishes
    except ValueError as problem:
        raise CPTError(f"{column}: the unit of {where[:80]} {problem}") from None
    # AGS and spreadsheets write m2 for m**2, which pint needs spelt out; the raw text is
    # tried first so that a number such as 1e3 in the unit is left alone.
    for text in (unit.strip(), re.sub(r"([A-Za-z])(\d)", r"\1**\2", unit.strip())):
        try:
            return float(registry().Quantity(1.0, text).to(target).magnitude)
        except Exception:  # pint raises several unrelated types for bad or mismatched units
            continue
    raise CPTError(
        f"{column}: unit {excerpt(unit)} of {where} is not a unit of {_MEANING[column]} "
        f"(convertible to {target})"
    )


def read_cpt_csv(path: str | Path) -> CPTProfile:
    """Read a CPT from a comma-separated file with a header row.

    Columns ``depth``, ``qc``, ``fs`` and optionally ``u2`` (any case, any order; other
    columns are ignored). A header may carry its unit as ``qc [MPa]``, ``qc (MPa)`` or
    ``qc_MPa``; without one the units are depth m, qc MPa, fs kPa, u2 kPa
    (:data:`CSV_DEFAULT_UNITS`). Empty lines and lines starting with ``#`` are skipped;
    an empty u2 cell means not measured.

    Raises
    ------
    CPTError
        For a missing or repeated column, an unknown unit, a non-numeric cell, negative
        qc, or depths not strictly increasing; the message names the column and row.
    """
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8-sig")
    except OSError as error:
        raise CPTError(f"cannot read CPT file {path}: {error.strerror}") from None
    except UnicodeDecodeError:
        raise CPTError(f"CPT file {path} is not UTF-8 text") from None
    lines = [line for line in text.splitlines() if line.strip() and not line.startswith("#")]
    rows = list(csv.reader(lines))
    if not rows:
        raise CPTError(f"{path.name}: empty CPT file; expected a header depth, qc, fs[, u2]")
    columns: dict[str, tuple[int, float]] = {}
    for position, header in enumerate(rows[0]):
        match = _HEADER.match(header)
        if not match:
            continue
        name = match.group(1).lower()
        unit = next((group for group in match.groups()[1:] if group), CSV_DEFAULT_UNITS[name])
        if name in columns:
            raise CPTError(f"{name}: column given twice in the header of {path.name}")
        columns[name] = (position, _unit_factor(unit, name, f"column header {excerpt(header)}"))
    for name in ("depth", "qc", "fs"):
        if name not in columns:
            raise CPTError(
                f"{name}: missing column ({_MEANING[name]}) in {path.name}; the header needs "
                f"depth, qc, fs and optionally u2, e.g. 'qc [MPa]'"
            )
    data: dict[str, list[float]] = {name: [] for name in columns}
    for row_number, row in enumerate(rows[1:], start=1):
        for name, (position, factor) in columns.items():
            cell = row[position].strip() if position < len(row) else ""
            if name == "u2" and cell == "":
                data[name].append(math.nan)
                continue
            try:
                number = float(cell)
            except ValueError:
                number = math.nan
            if not math.isfinite(number):
                raise CPTError(
                    f"{name}: data row {row_number} of {path.name} holds {excerpt(cell)}, "
                    "not a number; "
                    f"expected {_MEANING[name]} as a finite number"
                    + (" >= 0" if name in ("depth", "qc") else "")
                )
            data[name].append(number * factor)
    if not data["depth"]:
        raise CPTError(f"depth: {path.name} has a header but no readings")
    _check_readings(data, lambda name: f"column {name!r} of {path.name}")
    return CPTProfile(
        depth=np.array(data["depth"]),
        qc=np.array(data["qc"]),
        fs=np.array(data["fs"]),
        u2=np.array(data["u2"]) if "u2" in data else None,
        location=path.stem,
    )


def _check_readings(data: Mapping[str, list[float] | np.ndarray], label) -> None:
    """Range checks with file-specific wording (the CPTProfile checks are generic)."""
    depth, qc = np.asarray(data["depth"]), np.asarray(data["qc"])
    if np.any(depth < 0.0):
        row = int(np.flatnonzero(depth < 0.0)[0]) + 1
        raise CPTError(
            f"depth: {label('depth')} must be >= 0 m, got {depth[row - 1]:g} m at row {row}"
        )
    steps = np.diff(depth)
    if np.any(steps <= 0.0):
        row = int(np.flatnonzero(steps <= 0.0)[0]) + 2
        raise CPTError(
            f"depth: {label('depth')} must increase strictly; row {row} is "
            f"{depth[row - 1]:g} m after {depth[row - 2]:g} m"
        )
    if np.any(qc < 0.0):
        row = int(np.flatnonzero(qc < 0.0)[0]) + 1
        raise CPTError(
            f"qc: {label('qc')} must be >= 0 (cone resistance), got {qc[row - 1] / 1e6:g} MPa "
            f"at row {row}"
        )
    for name, largest in MAXIMUM_READING.items():
        values = np.abs(np.asarray(data.get(name, []), float))
        with np.errstate(invalid="ignore"):  # u2 may hold nan (not measured)
            above = np.flatnonzero(values > largest)
        if above.size:
            row = int(above[0]) + 1
            scale, unit = (1.0, "m") if name == "depth" else (1e6, "MPa")
            raise CPTError(
                f"{name}: {label(name)} must be at most {largest / scale:g} {unit} "
                f"({_MEANING[name]}), got {values[row - 1] / scale:g} {unit} at row {row}"
            )


def read_cpt_ags4(
    path: str | Path, location: str | None = None, test: str | None = None
) -> CPTProfile:
    """Read a CPT from the ``SCPT`` group of an AGS4 file.

    Fields ``SCPT_DPTH`` (depth), ``SCPT_RES`` (qc), ``SCPT_FRES`` (fs) and, if present,
    ``SCPT_PWP2`` (u2). Units are read from the group's ``UNIT`` row and converted with
    pint (AGS4 dictionary units are m and MPa, but files differ), never assumed.

    Parameters
    ----------
    path
        The ``.ags`` file.
    location
        ``LOCA_ID`` to read; required when the group holds several locations.
    test
        ``SCPG_TESN`` (push number) to read; required when the location has several.

    Raises
    ------
    CPTError
        If the file cannot be read, the SCPT group or a field is missing, a unit is blank
        or not a unit of the field, the location or test is ambiguous or absent, or a
        reading is out of range.
    """
    try:
        from python_ags4 import AGS4
    except ImportError:  # optional dependency, only needed for AGS4 files
        raise CPTError("reading AGS4 files needs the python-ags4 package") from None
    path = Path(path)
    try:
        tables, _ = AGS4.AGS4_to_dataframe(str(path))
    except Exception as error:  # python_ags4 raises its own and OS errors
        raise CPTError(f"cannot read AGS4 file {path.name}: {excerpt(str(error))}") from None
    if "SCPT" not in tables:
        raise CPTError(f"SCPT: {path.name} has no SCPT group (static cone penetration data)")
    raw = tables["SCPT"]
    fields = {"depth": "SCPT_DPTH", "qc": "SCPT_RES", "fs": "SCPT_FRES", "u2": "SCPT_PWP2"}
    for name, heading in fields.items():
        if name != "u2" and heading not in raw.columns:
            raise CPTError(f"{heading}: field missing from the SCPT group ({_MEANING[name]})")
    unit_rows = raw[raw["HEADING"] == "UNIT"]
    if unit_rows.empty:
        raise CPTError("SCPT: the group has no UNIT row; units cannot be read")
    factors = {}
    for name, heading in fields.items():
        if heading in raw.columns:
            unit = str(unit_rows.iloc[0][heading]).strip()
            if not unit:
                raise CPTError(f"{heading}: no unit in the UNIT row (expected e.g. m or MPa)")
            factors[name] = _unit_factor(unit, name, f"AGS4 field {heading}")
    table = AGS4.convert_to_numeric(raw)
    table = table[table["HEADING"] == "DATA"]
    table = _select(table, "LOCA_ID", location, "location", path.name)
    table = _select(table, "SCPG_TESN", test, "test", path.name)
    if table.empty:
        raise CPTError(f"SCPT: no readings in {path.name}")
    data: dict[str, np.ndarray] = {}
    for name, factor in factors.items():
        heading = fields[name]
        values = np.asarray(_numeric(table[heading]), dtype=float)
        if name != "u2" and not np.all(np.isfinite(values)):
            row = int(np.flatnonzero(~np.isfinite(values))[0]) + 1
            raise CPTError(f"{heading}: reading {row} is blank or not a number")
        data[name] = values * factor
    _check_readings(data, lambda name: f"AGS4 field {fields[name]}")
    identifier = table["LOCA_ID"].iloc[0] if "LOCA_ID" in table.columns else path.stem
    return CPTProfile(data["depth"], data["qc"], data["fs"], data.get("u2"), str(identifier))


def _numeric(column):
    import pandas

    return pandas.to_numeric(column, errors="coerce")


def _select(table, heading: str, wanted: str | None, argument: str, file_name: str):
    """Keep the rows of one LOCA_ID (or SCPG_TESN); refuse an ambiguous choice."""
    if heading not in table.columns:
        return table
    available = list(dict.fromkeys(str(value) for value in table[heading]))
    if wanted is None:
        if len(available) > 1:
            raise CPTError(
                f"{heading}: {file_name} holds several ({', '.join(available)}); "
                f"give {argument} = one of them"
            )
        return table
    if wanted not in available:
        raise CPTError(
            f"{heading}: {wanted!r} is not in {file_name}; allowed: {', '.join(available)}"
        )
    return table[table[heading].astype(str) == wanted]


@dataclass(frozen=True, eq=False)
class CPTInterpretation:
    """Per-depth stresses and derived parameters of a CPT, SI units (arrays over depth).

    Attributes
    ----------
    depth
        [m].
    vertical_effective_stress, pore_pressure, vertical_total_stress
        :math:`\\sigma'_{v0}`, :math:`u_0` and :math:`\\sigma_{v0}` [Pa].
    corrected_cone_resistance, net_cone_resistance
        :math:`q_t` and :math:`q_{net}` [Pa].
    behaviour_type_index
        :math:`I_c` [-] (Robertson 2009), ``nan`` where undefined.
    sand_like
        :math:`I_c < 2.6`, with ``nan`` samples given the class of the nearest defined one.
    undrained_shear_strength, relative_density, friction_angle, permeability
        :math:`s_u` [Pa], :math:`D_r` [-], :math:`\\phi'` [rad], :math:`k` [m/s], derived at
        every depth whatever the class (use them where they apply); :math:`k` uses
        :math:`I_c` held within the correlation's range 1 to 4.
    """

    depth: np.ndarray
    vertical_effective_stress: np.ndarray
    pore_pressure: np.ndarray
    vertical_total_stress: np.ndarray
    corrected_cone_resistance: np.ndarray
    net_cone_resistance: np.ndarray
    behaviour_type_index: np.ndarray
    sand_like: np.ndarray
    undrained_shear_strength: np.ndarray
    relative_density: np.ndarray
    friction_angle: np.ndarray
    permeability: np.ndarray


def interpret_cpt(
    cpt: CPTProfile,
    unit_weight: float | PropertyFunction,
    water_table_at_seabed: bool = True,
    cone_factor: float = 15.0,
    net_area_ratio: float = 0.8,
    friction_angle_correlation: Literal["kulhawy_mayne", "robertson_campanella"] = (
        "kulhawy_mayne"
    ),
    water_unit_weight: float = SEA_WATER_UNIT_WEIGHT,
) -> CPTInterpretation:
    r"""Stresses and soil parameters at every depth of a CPT.

    :math:`\sigma'_{v0}(z) = \int_0^z \gamma\,dz` with the given effective unit weight;
    under water :math:`u_0 = \gamma_w z` and :math:`\sigma_{v0} = \sigma'_{v0} + u_0`,
    onshore (``water_table_at_seabed=False``, dry soil) :math:`u_0 = 0`. The correlations
    that normalise by :math:`\sigma'_{v0}` use it floored at
    :data:`MINIMUM_EFFECTIVE_STRESS` (1 kPa) because they are singular at the seabed.

    Parameters
    ----------
    cpt
        The sounding.
    unit_weight
        Effective unit weight [N/m3]: buoyant under water, bulk onshore; a number or a
        property function of depth.
    water_table_at_seabed
        ``True`` for a submerged seabed (hydrostatic pore pressure from the seabed).
    cone_factor
        :math:`N_{kt}` for :func:`~ploughsim.soil.correlations.undrained_shear_strength`.
    net_area_ratio
        Cone net area ratio :math:`a` [-].
    friction_angle_correlation
        ``"kulhawy_mayne"`` (Kulhawy & Mayne 1990, default) or ``"robertson_campanella"``.
    water_unit_weight
        :math:`\gamma_w` [N/m3], sea water by default.
    """
    weight = as_property(unit_weight)
    depth = cpt.depth
    effective = np.array([weight.integral(0.0, z) for z in depth])
    if np.any(effective < 0.0) or np.any(weight.value(depth) <= 0.0):
        raise ValueError("unit_weight: must be > 0 N/m3 at every CPT depth")
    pore = water_unit_weight * depth if water_table_at_seabed else np.zeros_like(depth)
    total = effective + pore
    floored = np.maximum(effective, MINIMUM_EFFECTIVE_STRESS)
    # Keep sigma_v0 - sigma'_v0 = u0 when the effective stress is floored.
    floored_total = floored + pore
    corrected = cpt.corrected_cone_resistance(net_area_ratio)
    net = corrected - total
    index = correlations.soil_behaviour_type_index(
        corrected, cpt.fs, floored_total, floored, iterate=True
    )
    if friction_angle_correlation == "kulhawy_mayne":
        friction = correlations.friction_angle_kulhawy_mayne(corrected, floored)
    elif friction_angle_correlation == "robertson_campanella":
        friction = correlations.friction_angle_robertson_campanella(cpt.qc, floored)
    else:
        raise ValueError(
            "friction_angle_correlation: allowed 'kulhawy_mayne' or 'robertson_campanella', "
            f"got {friction_angle_correlation!r}"
        )
    return CPTInterpretation(
        depth=depth,
        vertical_effective_stress=effective,
        pore_pressure=pore,
        vertical_total_stress=total,
        corrected_cone_resistance=corrected,
        net_cone_resistance=net,
        behaviour_type_index=np.atleast_1d(index),
        sand_like=_classes(np.atleast_1d(index), depth),
        undrained_shear_strength=np.atleast_1d(
            correlations.undrained_shear_strength(net, cone_factor)
        ),
        relative_density=np.atleast_1d(correlations.relative_density(cpt.qc, floored)),
        friction_angle=np.atleast_1d(friction),
        permeability=np.atleast_1d(
            # Held at the ends of the correlation's range (1 < Ic < 4) so that very clean,
            # dense sand (Ic <= 1) gets the gravelly-sand value instead of none.
            correlations.permeability_from_behaviour_index(np.clip(index, 1.0 + 1e-9, 4.0 - 1e-9))
        ),
    )


def _classes(index: np.ndarray, depth: np.ndarray) -> np.ndarray:
    defined = np.isfinite(index)
    if not defined.any():
        raise CPTError(
            "qc: no depth of the CPT can be classified (Ic undefined everywhere: qt must "
            "exceed the total vertical stress and fs must be > 0)"
        )
    sand = correlations.is_sand_like(index)
    # Undefined readings take the class of the nearest defined reading (above on a tie).
    known = depth[defined]
    position = np.searchsorted(known, depth)
    above = (position - 1).clip(0, known.size - 1)
    below = position.clip(0, known.size - 1)
    nearest = np.where(np.abs(depth - known[above]) <= np.abs(known[below] - depth), above, below)
    filled = sand[defined][nearest]
    return np.where(defined, sand, filled)


#: Override keys accepted by :func:`profile_from_cpt` and the layer kinds they apply to.
OVERRIDE_KINDS: dict[str, tuple[str, ...]] = {
    "friction_angle": ("sand",),
    "interface_friction_angle": ("sand",),
    "undrained_shear_strength": ("clay",),
    "adhesion": ("clay",),
    "permeability": ("sand", "clay"),
}


def profile_from_cpt(
    cpt: CPTProfile,
    unit_weight: float | PropertyFunction,
    water_table_at_seabed: bool = True,
    overrides: Mapping[str, object] | None = None,
    layer_boundaries: list[float] | tuple[float, ...] | None = None,
    *,
    cone_factor: float = 15.0,
    net_area_ratio: float = 0.8,
    adhesion_factor: float = DEFAULT_ADHESION_FACTOR,
    friction_angle_correlation: Literal["kulhawy_mayne", "robertson_campanella"] = (
        "kulhawy_mayne"
    ),
    minimum_layer_thickness: float = 0.2,
    maximum_slice_thickness: float = 0.1,
) -> SoilProfile:
    r"""A layered soil profile derived from a CPT.

    Layers are sand where the soil is sand-like (:math:`I_c < 2.6`) and clay otherwise.
    Their boundaries are ``layer_boundaries`` if given (each layer then takes the class
    of the majority of its readings, clay on a tie), else the depths where the class
    changes, midway between the two readings; runs thinner than
    ``minimum_layer_thickness`` are merged into the thicker neighbour so that isolated
    readings do not make layers. The first layer starts at the seabed and the last
    extends to infinity, the tabulated values being held beyond the last reading.

    Per layer, from the readings inside it (tabulated property functions):

    * sand: :math:`\phi'` from the chosen correlation; :math:`\delta = \tfrac23\phi'`
      (:data:`~ploughsim.soil.profile.DEFAULT_INTERFACE_FRICTION_RATIO`); :math:`s_u =
      c_a = 0`;
    * clay: :math:`s_u = q_{net}/N_{kt}`; :math:`c_a = \alpha s_u` with ``adhesion_factor``
      :math:`\alpha` (default 0.5, the API RP 2GEO alpha for normally consolidated clay);
      :math:`\phi' = \delta = 0`;
    * both: :math:`k` from :math:`I_c` (Robertson 2010); the unit weight as given.

    Parameters
    ----------
    cpt
        The sounding.
    unit_weight
        Effective unit weight [N/m3] (buoyant under water, bulk onshore), number or
        property function; it is also the profile's unit weight.
    water_table_at_seabed
        Submerged seabed: hydrostatic pore pressure from the seabed.
    overrides
        ``{property: value}`` replacing the derived values, where a value is a number
        (constant), a ``(depths, values)`` pair (tabulated, clamped outside) or a
        property function. Keys and the layer kinds they apply to are in
        :data:`OVERRIDE_KINDS` (e.g. ``friction_angle`` only in sand layers). An
        overridden :math:`\phi'` also sets the default :math:`\delta`, an overridden
        :math:`s_u` the default adhesion.
    layer_boundaries
        Depths [m] of the boundaries between layers, strictly increasing, > 0.
    cone_factor, net_area_ratio, friction_angle_correlation
        As in :func:`interpret_cpt`.
    adhesion_factor
        :math:`\alpha` [-] in [0, 1].
    minimum_layer_thickness
        [m]; only used when the boundaries come from :math:`I_c`.
    maximum_slice_thickness
        Passed to the :class:`~ploughsim.soil.profile.SoilProfile`.

    Raises
    ------
    CPTError
        If a layer holds no reading or a derived property is undefined throughout it.
    ValueError
        For an unknown override key, a bad override value or bad boundaries.
    """
    overrides = dict(overrides or {})
    for key in overrides:
        if key not in OVERRIDE_KINDS:
            raise ValueError(
                f"overrides: unknown property {key!r}; allowed: {', '.join(OVERRIDE_KINDS)}"
            )
    if not 0.0 <= adhesion_factor <= 1.0:
        raise ValueError(f"adhesion_factor: must be between 0 and 1, got {adhesion_factor:g}")
    override_functions = {key: _override(key, value) for key, value in overrides.items()}
    result = interpret_cpt(
        cpt,
        unit_weight,
        water_table_at_seabed,
        cone_factor,
        net_area_ratio,
        friction_angle_correlation,
    )
    if layer_boundaries is not None:
        bounds = _given_bounds(layer_boundaries)
        kinds = []
        for top, bottom in zip(bounds[:-1], bounds[1:], strict=True):
            inside = (result.depth >= top) & (result.depth < bottom)
            sand = int(np.count_nonzero(result.sand_like[inside]))
            kinds.append("sand" if sand > np.count_nonzero(inside) - sand else "clay")
    else:
        bounds, kinds = _bounds_from_classes(result, minimum_layer_thickness)
    weight = as_property(unit_weight)
    layers = []
    for number, kind in enumerate(kinds):
        top, bottom = bounds[number], bounds[number + 1]
        inside = (result.depth >= top) & (result.depth < bottom)
        if not inside.any():
            raise CPTError(
                f"depth: layer {number} ({top:g} m to {bottom:g} m) holds no CPT reading "
                f"(readings from {result.depth[0]:g} m to {result.depth[-1]:g} m)"
            )

        def derived(name: str, values: np.ndarray, kind=kind, inside=inside, number=number):
            if name in override_functions and kind in OVERRIDE_KINDS[name]:
                return override_functions[name]
            keep = inside & np.isfinite(values)
            if not keep.any():
                raise CPTError(f"{name}: undefined at every reading of layer {number}")
            return TabulatedProperty(tuple(result.depth[keep]), tuple(values[keep]))

        permeability = derived("permeability", result.permeability)
        if kind == "sand":
            friction = derived("friction_angle", result.friction_angle)
            layer = SoilLayer(
                top,
                bottom,
                "sand",
                weight,
                friction_angle=friction,
                interface_friction_angle=override_functions.get(
                    "interface_friction_angle",
                    ScaledProperty(friction, DEFAULT_INTERFACE_FRICTION_RATIO),
                ),
                permeability=permeability,
            )
        else:
            strength = derived("undrained_shear_strength", result.undrained_shear_strength)
            layer = SoilLayer(
                top,
                bottom,
                "clay",
                weight,
                undrained_shear_strength=strength,
                adhesion=override_functions.get(
                    "adhesion", ScaledProperty(strength, adhesion_factor)
                ),
                permeability=permeability,
            )
        layers.append(layer)
    return SoilProfile(tuple(layers), maximum_slice_thickness=maximum_slice_thickness)


def _override(key: str, value: object) -> PropertyFunction:
    if isinstance(value, PropertyFunction):
        return value
    if isinstance(value, tuple | list) and len(value) == 2:
        try:
            return TabulatedProperty(tuple(value[0]), tuple(value[1]))
        except (TypeError, ValueError) as error:
            raise ValueError(f"overrides.{key}: bad (depths, values) table: {error}") from None
    try:
        return as_property(value)  # type: ignore[arg-type]
    except TypeError:
        raise ValueError(
            f"overrides.{key}: expected a number, a (depths, values) pair or a property "
            f"function, got {type(value).__name__}"
        ) from None


def _given_bounds(layer_boundaries) -> list[float]:
    boundaries = [float(z) for z in layer_boundaries]
    previous = 0.0
    for position, depth in enumerate(boundaries):
        if not (math.isfinite(depth) and depth > previous):
            raise ValueError(
                f"layer_boundaries[{position}]: must be finite and greater than "
                f"{previous:g} m (strictly increasing, below the seabed), got {depth:g} m"
            )
        previous = depth
    return [0.0, *boundaries, math.inf]


def _bounds_from_classes(
    result: CPTInterpretation, minimum_thickness: float
) -> tuple[list[float], list[str]]:
    """Layer boundaries where the Ic class changes, thin runs merged into neighbours."""
    depth, sand = result.depth, result.sand_like.copy()
    while True:
        starts = [0, *(np.flatnonzero(sand[1:] != sand[:-1]) + 1).tolist()]
        ends = [*starts[1:], depth.size]
        boundaries = [0.5 * (depth[start - 1] + depth[start]) for start in starts[1:]]
        tops = [0.0, *boundaries]
        bottoms = [*boundaries, float(depth[-1])]
        thickness = [bottom - top for top, bottom in zip(tops, bottoms, strict=True)]
        if len(starts) == 1 or min(thickness) >= minimum_thickness:
            break
        thinnest = int(np.argmin(thickness))
        neighbours = [run for run in (thinnest - 1, thinnest + 1) if 0 <= run < len(starts)]
        into = max(neighbours, key=lambda run: thickness[run])
        sand[starts[thinnest] : ends[thinnest]] = sand[starts[into]]
    kinds = ["sand" if sand[start] else "clay" for start in starts]
    return [0.0, *boundaries, math.inf], kinds
