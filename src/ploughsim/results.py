"""Results of a run: one xarray Dataset with units and provenance, plus a summary.

Dimensions: ``time`` [s]; ``skid`` and ``steering_cylinder`` (port, starboard);
``component`` (x, y, z; body frame for joint forces, world for positions);
``trench_station`` for the cut trench profile; ``towline_node`` (node 0 at the bridle) for
the dynamic towline's shape at the output period. Every variable carries CF-style
``units`` and a ``long_name``; the Dataset attributes carry the package version, the
engine and its settings, the canonical deck and its SHA-256, the deck as its file wrote
it (``deck_as_written``: presets merged, quantities as their text, for the report), the
events and how the run ended.
"""

from __future__ import annotations

import json
from datetime import UTC, datetime
from pathlib import Path

import numpy as np
import xarray as xr

from ploughsim.references import references_text
from ploughsim.version import __version__

SIDES = ["port", "starboard"]
COMPONENTS = ["x", "y", "z"]

#: name -> (units, long name, extra dims)
VARIABLES: dict[str, tuple[str, str, tuple[str, ...]]] = {
    "position": ("m", "share tip position in the world frame", ("component",)),
    "speed": ("m s-1", "horizontal speed of the share tip", ()),
    "pitch": ("degree", "body pitch, nose up positive", ()),
    "roll": ("degree", "body roll, port side up positive", ()),
    "yaw": ("degree", "body heading, to port positive", ()),
    "share_depth": ("m", "share tip depth below the local seabed", ()),
    "tow_force": ("N", "towline tension at the bridle", ()),
    "tow_force_vessel": ("N", "towline tension at the vessel", ()),
    "tow_angle": ("degree", "towline angle above horizontal at the bridle", ()),
    "skid_normal_force": ("N", "seabed normal force on each skid shoe", ("skid",)),
    "skid_friction_force": ("N", "seabed friction force on each skid shoe", ("skid",)),
    "skid_arm_joint_force": (
        "N",
        "force of each skid arm on the steering frame at its hinge, body frame",
        ("skid", "component"),
    ),
    "shoe_pin_force": (
        "N",
        "force of each skid shoe on its arm at the shoe pin, body frame",
        ("skid", "component"),
    ),
    "shoe_pitch": (
        "degree",
        "skid shoe pitch on its pin relative to the arm, nose down positive",
        ("skid",),
    ),
    "skid_sinkage": ("m", "penetration of each shoe's deepest point into the seabed", ("skid",)),
    "heel_sinkage": ("m", "penetration of the heel's deepest point into the trench floor", ()),
    "depth_cylinder_force": ("N", "depth-cylinder thrust (compression positive)", ("skid",)),
    "depth_cylinder_length": ("m", "depth-cylinder pin-to-pin length", ("skid",)),
    "steering_cylinder_force": (
        "N",
        "steering-cylinder thrust (compression positive)",
        ("steering_cylinder",),
    ),
    "steering_angle": ("degree", "steering frame angle relative to the body, port positive", ()),
    "soil_force_friction": ("N", "friction term: skid and heel friction", ()),
    "soil_force_static": ("N", "static passive share resistance term", ()),
    "soil_force_rate": ("N", "rate-dependent share resistance term", ()),
    "soil_force_total": ("N", "friction plus static plus rate terms", ()),
    "heel_normal_force": ("N", "trench-floor normal force on the share heel", ()),
    "share_vertical_force": ("N", "soil force on the share, downward positive", ()),
    "skid_lateral_force": (
        "N",
        "sideways (across the shoe, port positive) seabed force on each skid shoe",
        ("skid",),
    ),
    "cross_track_error": ("m", "share tip's offset from the route, port positive", ()),
    "heading_error": ("degree", "body heading less the route heading", ()),
    "steering_angle_command": ("degree", "steering angle commanded to the cylinders", ()),
    "depth_cylinder_command": ("m", "commanded depth-cylinder length (servo set point)", ()),
    "estimated_share_depth": ("m", "share depth as the depth controller estimates it", ()),
    "energy_actuator_work": ("J", "work of the servos moving the cylinder set points", ()),
    "share_centre_of_pressure": (
        "m",
        "point of the share force's line of action in the mid-plane, body frame from the tip",
        ("component",),
    ),
    "energy_towline_work": (
        "J",
        "work put in through the towline: by the vessel and winch on a straight elastic "
        "line (its strain energy is in the audit), else by the line on the plough",
        (),
    ),
    "vessel_position": ("m", "vessel tow point position in the world frame", ("component",)),
    "vessel_speed": ("m s-1", "horizontal speed of the vessel tow point", ()),
    "vessel_pull": ("N", "horizontal pull of the towline on the vessel, against its track", ()),
    "tow_angle_vessel": ("degree", "towline elevation toward the vessel at the tow point", ()),
    "towline_layback": ("m", "horizontal distance from the bridle to the vessel tow point", ()),
    "towline_touchdown_distance": (
        "m",
        "horizontal distance from the bridle to where the line leaves the seabed (0: none)",
        (),
    ),
    "towline_length": ("m", "unstretched towline length (changes with winch payout)", ()),
    "winch_payout_rate": ("m s-1", "winch payout rate, hauling in negative", ()),
    "energy_soil_dissipation": ("J", "energy dissipated by the share soil forces", ()),
    "energy_friction_dissipation": ("J", "energy dissipated by skid and heel friction", ()),
    "energy_damping_dissipation": ("J", "energy dissipated by contact and cylinder damping", ()),
    "energy_potential": ("J", "potential energy of the submerged weights", ()),
    "energy_kinetic": ("J", "kinetic energy of the plough bodies", ()),
    "energy_elastic": ("J", "energy stored in contacts, cylinders and towline", ()),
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
    count = len(rows)
    variables = {
        "time": (("time",), np.array([row["time"] for row in rows], float), TIME_ATTRIBUTES),
        "distance": (
            ("time",),
            np.array([row["distance"] for row in rows], float),
            DISTANCE_ATTRIBUTES,
        ),
    }
    for name, (units, long_name, dims) in VARIABLES.items():
        values = np.array([np.asarray(row[name], float) for row in rows]).reshape(
            (count, *[DIMENSION_SIZES[d] for d in dims])
        )
        variables[name] = (("time", *dims), values, {"units": units, "long_name": long_name})
    mechanical = np.array([mechanical_energy(row) for row in rows])
    work = variables["energy_towline_work"][1] + variables["energy_actuator_work"][1]
    dissipated = sum(variables[name][1] for name in DISSIPATION)
    with np.errstate(divide="ignore", invalid="ignore"):
        error = np.where(
            work > 0, (work - dissipated - (mechanical - reference_mechanical)) / work, 0.0
        )
    variables["energy_balance_error"] = (
        ("time",),
        error,
        {
            "units": "1",
            "long_name": "towline work less dissipation less change of energy, over work",
        },
    )
    term_names = share_term_names(rows[0]) if rows else []
    if term_names:  # the wedge model reports its terms; the calibrated lumps have none
        variables["share_force_terms"] = (
            ("time", "share_term"),
            np.array([[row["share_force_terms"][n] for n in term_names] for row in rows]),
            {"units": "N", "long_name": "backward horizontal part of each share force term"},
        )
    if rows and rows[0]["towline_nodes"] is not None:  # the dynamic line's shape
        variables["towline_node_position"] = (
            ("time", "towline_node", "component"),
            np.array([row["towline_nodes"] for row in rows]),
            {"units": "m", "long_name": "towline node positions, node 0 at the bridle"},
        )
    return variables


def share_term_names(row: dict) -> list[str]:
    """Names of the share force terms in a recorded row (none for the calibrated lumps)."""
    return list(row["share_force_terms"])


TIME_ATTRIBUTES = {"units": "s", "long_name": "simulated time"}
DISTANCE_ATTRIBUTES = {"units": "m", "long_name": "distance travelled by the share tip along x"}
TRENCH_DISTANCE_ATTRIBUTES = {"units": "m", "long_name": "distance along the trench from the start"}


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
            {"units": "m", "long_name": "elevation of the cut trench floor"},
        ),
        "trench_depth": (
            ("trench_station",),
            seabed - floor,
            {"units": "m", "long_name": "depth of the cut trench below the seabed"},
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
    from ploughsim.model.seabed import Seabed

    base_directory = None if scenario.source is None else scenario.source.parent
    seabed = Seabed.from_deck(scenario.deck.seabed, base_directory)
    return np.array([float(seabed.height(float(value), 0.0)) for value in x])


#: Channels summarised (mean, minimum, maximum over the steady window).
SUMMARY_CHANNELS = (
    "tow_force",
    "tow_force_vessel",
    "tow_angle",
    "share_depth",
    "pitch",
    "roll",
    "yaw",
    "speed",
    "soil_force_friction",
    "soil_force_static",
    "soil_force_rate",
    "heel_normal_force",
    "vessel_speed",
    "tow_angle_vessel",
    "towline_layback",
    "towline_touchdown_distance",
    "towline_length",
)


def _over_time(values: xr.DataArray, statistic: str) -> list:
    """A statistic over time of a per-side channel; None per side when nothing was
    recorded (a run stopped before its first step)."""
    if values.sizes["time"] == 0:
        return [None] * values.size
    return [float(value) for value in getattr(values, statistic)("time").values]


class Results:
    """Results of one run.

    Attributes
    ----------
    data : xarray.Dataset
        All recorded channels (see module docstring).
    steady : ploughsim.steady.SteadyState or None
        The steady towing solution the run started from.
    source : pathlib.Path or None
        The NetCDF file ``data`` is read from (a streamed run), or None when in memory.
    """

    def __init__(self, data: xr.Dataset, steady=None, source: Path | None = None):
        self.data = data
        self.steady = steady
        self.source = source

    @property
    def termination(self) -> str:
        return str(self.data.attrs["termination"])

    @property
    def completed(self) -> bool:
        return self.termination == "completed"

    def steady_window(self) -> xr.Dataset:
        """The last quarter of the run, where start-up transients have died out."""
        time = self.data["time"]
        if time.size == 0:
            return self.data
        return self.data.sel(time=slice(float(time[-1]) * 0.75, None))

    def summary(self) -> dict:
        """Key figures: means, minima and maxima over the steady window, events, balance."""
        window = self.steady_window()
        channels = {}
        for name in SUMMARY_CHANNELS:
            values = window[name].values
            channels[name] = {
                "units": window[name].attrs["units"],
                "mean": float(np.mean(values)) if values.size else None,
                "minimum": float(np.min(values)) if values.size else None,
                "maximum": float(np.max(values)) if values.size else None,
            }
        for name in ("skid_normal_force", "depth_cylinder_force", "steering_cylinder_force"):
            channels[name] = {
                "units": "N",
                "mean": _over_time(window[name], "mean"),
                "maximum": _over_time(window[name], "max"),
            }
        joint = window["skid_arm_joint_force"]
        channels["skid_arm_joint_force"] = {
            "units": "N",
            "frame": "body (x forward, y port, z up); force of arm on frame",
            "mean": joint.mean("time").values.tolist() if joint.sizes["time"] else None,
            "maximum_magnitude": _over_time(np.sqrt((joint**2).sum("component")), "max"),
        }
        balance = self.data["energy_balance_error"].values
        return {
            "title": self.data.attrs["title"],
            "termination": self.termination,
            "simulated_time_s": float(self.data["time"][-1]) if self.data["time"].size else 0.0,
            "distance_m": float(self.data["distance"][-1]) if self.data["time"].size else 0.0,
            "steady_window_start_s": float(window["time"][0]) if window["time"].size else None,
            "channels": channels,
            "energy_balance_error": float(balance[-1]) if balance.size else None,
            "events": json.loads(self.data.attrs["events"]),
            "steady_state": None
            if self.steady is None
            else {
                "tow_force_N": self.steady.tow_force,
                "share_depth_m": self.steady.share_depth,
                "skid_normal_force_N": self.steady.skid_normal_force.tolist(),
                "depth_cylinder_force_N": self.steady.depth_cylinder_force.tolist(),
            },
        }

    def to_netcdf(self, path: str | Path) -> Path:
        """Write the Dataset alone to a NetCDF file readable by plain xarray."""
        from ploughsim.output.writers import write_netcdf

        return write_netcdf(self.data, Path(path))

    def write(
        self,
        directory: str | Path,
        plots: bool = True,
        documents: dict[str, str] | None = None,
        timeseries_csv: bool = True,
    ) -> dict[str, Path]:
        """Write results.nc, summary.json, timeseries.csv, the plots and ``documents``
        as one set (see :func:`ploughsim.output.writers.write_results`).

        A streamed run's file becomes the folder's results.nc (moved or copied, not
        written again), and `data` is read from there afterwards.
        """
        from ploughsim.output.stream import open_results
        from ploughsim.output.writers import write_results

        files = write_results(
            self.data,
            Path(directory),
            self.summary(),
            make_plots=plots,
            netcdf_file=self.source,
            documents=documents,
            timeseries_csv=timeseries_csv,
        )
        if self.source is not None:
            self.data.close()
            self.source = files["netcdf"]
            self.data = open_results(self.source)
        return files
