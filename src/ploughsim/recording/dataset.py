"""The results Dataset assembled from recorded rows: variables, coordinates, attributes.

Pure functions from the output table's rows to the xarray Dataset that
:class:`ploughsim.results.Results` wraps and :mod:`ploughsim.output.stream` streams to
disk in chunks; they write no file. Dimensions: ``time`` [s]; ``skid`` and
``steering_cylinder`` (port, starboard); ``component`` (x, y, z; body frame for joint
forces, world for positions); ``trench_station`` for the cut trench profile;
``towline_node`` (node 0 at the bridle) for the dynamic towline's shape. Units and long
names come from the output table (:mod:`ploughsim.recording.variables`).
"""

from __future__ import annotations

import json
from datetime import UTC, datetime

import numpy as np
import xarray as xr

from ploughsim.build.terrain import build_seabed
from ploughsim.recording import variables as output_table
from ploughsim.references import references_text
from ploughsim.version import __version__

SIDES = ["port", "starboard"]
COMPONENTS = ["x", "y", "z"]

#: name -> (units, long name, extra dims) of every time series, from the output table.
VARIABLES: dict[str, tuple[str, str, tuple[str, ...]]] = {
    variable.name: (variable.units, variable.long_name, variable.dimensions)
    for variable in output_table.TIME_SERIES
}


#: Sizes of the fixed dimensions of the time-series variables.
DIMENSION_SIZES = {"component": 3, "skid": 2, "steering_cylinder": 2}
#: Channels whose sum is the mechanical energy of the energy audit.
MECHANICAL_ENERGY = ("energy_potential", "energy_kinetic", "energy_elastic")
#: Energy the plough loses, in the energy audit.
DISSIPATION = (
    "energy_soil_dissipation",
    "energy_friction_dissipation",
    "energy_damping_dissipation",
)


def mechanical_energy(row: dict) -> float:
    """Potential plus kinetic plus elastic energy of one recorded row [J]."""
    return sum(row[name] for name in MECHANICAL_ENERGY)


def time_variables(rows: list[dict], reference_mechanical: float) -> dict[str, tuple]:
    """The time-series variables of consecutive recorded rows, as (dims, values, attrs).

    Parameters
    ----------
    rows
        Recorded rows, in time order.
    reference_mechanical
        Mechanical energy of the run's first recorded row [J]: the energy balance error
        of every row is taken against it, so chunks of one run share it.

    Returns
    -------
    dict[str, tuple]
        ``time`` and ``distance`` first, then every variable of `VARIABLES`, the energy
        balance error and, when the rows carry them, the share force terms and the dynamic
        towline's node positions.
    """
    return column_variables(row_columns(rows), reference_mechanical)


def row_columns(rows: list[dict]) -> dict[str, np.ndarray]:
    """The recorded rows as one array per variable (rows first), in table order; the
    share force terms and the dynamic line's nodes only when the rows carry them."""
    count = len(rows)
    columns = {
        variable.name: np.array([row[variable.name] for row in rows], float)
        for variable in output_table.COORDINATES
    }
    for variable in output_table.TIME_SERIES:
        name, dims = variable.name, variable.dimensions
        columns[name] = np.array([np.asarray(row[name], float) for row in rows]).reshape(
            (count, *[DIMENSION_SIZES[d] for d in dims])
        )
    terms, nodes = output_table.OPTIONAL_SERIES
    term_names = share_term_names(rows[0]) if rows else []
    if term_names:  # the wedge model reports its terms; the calibrated lumps have none
        columns[terms.name] = np.array([[row[terms.name][n] for n in term_names] for row in rows])
    if rows and rows[0][nodes.name] is not None:  # the dynamic line's shape
        columns[nodes.name] = np.array([row[nodes.name] for row in rows])
    return columns


def block_columns(block: np.ndarray) -> dict[str, np.ndarray]:
    """Rows written by the compiled engine (k, ``ROW_WIDTH``) as :func:`row_columns` gives
    them (:data:`ploughsim.engine.reduced.row_channels.ROW_LAYOUT`: every coordinate and
    time series, none of the optional ones)."""
    from ploughsim.engine.reduced.row_channels import ROW_LAYOUT, ROW_OFFSETS

    count = block.shape[0]
    columns = {}
    for variable in (*output_table.COORDINATES, *output_table.TIME_SERIES):
        at, shape = ROW_OFFSETS[variable.name], [DIMENSION_SIZES[d] for d in variable.dimensions]
        width = dict(ROW_LAYOUT)[variable.name]
        columns[variable.name] = block[:, at : at + width].reshape((count, *shape))
    return columns


def column_mechanical_energy(columns: dict[str, np.ndarray]) -> np.ndarray:
    """Potential plus kinetic plus elastic energy of every row of ``columns`` [J]."""
    return sum(columns[name] for name in MECHANICAL_ENERGY)


def column_variables(columns: dict[str, np.ndarray], reference_mechanical: float):
    """The time-series variables (dims, values, attrs) of rows given as columns
    (:func:`row_columns`, :func:`block_columns`), the energy balance error included
    (see :func:`time_variables`)."""
    variables = {
        variable.name: (("time",), columns[variable.name], variable.attributes)
        for variable in output_table.COORDINATES
    }
    for variable in output_table.TIME_SERIES:
        variables[variable.name] = (
            ("time", *variable.dimensions),
            columns[variable.name],
            variable.attributes,
        )
    mechanical = column_mechanical_energy(columns)
    work = variables["energy_towline_work"][1] + variables["energy_actuator_work"][1]
    dissipated = sum(variables[name][1] for name in DISSIPATION)
    with np.errstate(divide="ignore", invalid="ignore"):
        error = np.where(
            work > 0, (work - dissipated - (mechanical - reference_mechanical)) / work, 0.0
        )
    balance = output_table.ENERGY_BALANCE_ERROR
    variables[balance.name] = (("time",), error, balance.attributes)
    for variable in output_table.OPTIONAL_SERIES:
        if variable.name in columns:
            variables[variable.name] = (
                ("time", *variable.dimensions),
                columns[variable.name],
                variable.attributes,
            )
    return variables


def share_term_names(row: dict) -> list[str]:
    """Names of the share force terms in a recorded row (none for the calibrated lumps)."""
    return list(row["share_force_terms"])


TIME_ATTRIBUTES = output_table.BY_NAME["time"].attributes
DISTANCE_ATTRIBUTES = output_table.BY_NAME["distance"].attributes
TRENCH_DISTANCE_ATTRIBUTES = output_table.TRENCH_DISTANCE.attributes


def trench_variables(stations: np.ndarray, floor: np.ndarray, seabed: np.ndarray, start: float):
    """The cut trench's variables at some of its stations, as (dims, values, attrs).

    Parameters
    ----------
    stations, floor, seabed
        World x, floor elevation and seabed elevation at the stations [m].
    start
        World x of the trench's first station [m].
    """
    return {
        "trench_distance": (("trench_station",), stations - start, TRENCH_DISTANCE_ATTRIBUTES),
        "trench_floor_elevation": (
            ("trench_station",),
            floor,
            output_table.TRENCH_FLOOR_ELEVATION.attributes,
        ),
        "trench_depth": (
            ("trench_station",),
            seabed - floor,
            output_table.TRENCH_DEPTH.attributes,
        ),
    }


#: Variables of the Dataset that are coordinates, not data.
COORDINATE_VARIABLES = ("time", "distance", "trench_distance")


def label_coordinates(term_names: list[str]) -> dict[str, list[str]]:
    """The labelled dimensions: sides, components and (wedge model) share terms."""
    return {
        "skid": SIDES,
        "steering_cylinder": SIDES,
        "component": COMPONENTS,
        **({"share_term": term_names} if term_names else {}),
    }


def dataset_attributes(scenario, events, termination, settings) -> dict:
    """The Dataset attributes: provenance, events and how the run ended."""
    deck = scenario.deck
    return {
        "title": deck.title or "ploughsim run",
        "ploughsim_version": __version__,
        "engine": json.loads(settings.as_json())["engine"],
        "engine_settings": settings.as_json(),
        "deck": scenario.canonical_json,
        "deck_sha256": scenario.sha256,
        "deck_source": str(scenario.source or ""),
        "deck_as_written": scenario.as_written,
        "created": datetime.now(UTC).isoformat(timespec="seconds"),
        "events": json.dumps(events),
        "termination": termination,
        # the laws this run used, not every law the code has
        "references": references_text(deck.soil.model, deck.towline.kind),
        "Conventions": "CF-1.8",
    }


def assemble_dataset(variables: dict[str, tuple], term_names: list[str], attrs: dict):
    """The results Dataset from its variables (`time_variables`, `trench_variables`)."""
    coords = {
        name: variables[name] for name in COORDINATE_VARIABLES if name in variables
    } | label_coordinates(term_names)
    data_vars = {
        name: value for name, value in variables.items() if name not in COORDINATE_VARIABLES
    }
    return xr.Dataset(data_vars, coords, attrs)


def scenario_seabed_heights(scenario, x: np.ndarray) -> np.ndarray:
    """Seabed elevation on the route centre line at the stations x [m]."""
    base_directory = None if scenario.source is None else scenario.source.parent
    seabed = build_seabed(scenario.deck.seabed, base_directory)
    return np.array([float(seabed.height(float(value), 0.0)) for value in x])
