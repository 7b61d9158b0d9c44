"""Shared pytest fixtures."""

import pytest

#: The engines every physics test of the time domain runs on: Exudyn (the reference) and
#: the compiled reduced-coordinate engine (docs/engine.md), each against the same
#: independent reference (closed forms, kinematics, the energy audit).
ENGINES = ["exudyn", "compiled"]


@pytest.fixture(scope="module", params=ENGINES)
def engine(request):
    """``solver.engine`` of a time-domain physics test: the test runs on both engines."""
    return request.param


@pytest.fixture(scope="module")
def scheduler():
    """Address of a local Dask cluster of 2 single-threaded worker processes, one per test
    module (the sweep and study tests run their cases on it)."""
    from distributed import LocalCluster

    with LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=":0"
    ) as cluster:
        yield cluster.scheduler_address


@pytest.fixture
def synthetic_results():
    """Return a synthetic results Dataset with the full ploughsim output layout.

    200 time steps of 0.5 s of a plough cutting a 1.5 m trench at about 0.25 m/s, with every
    time-history, trench-profile and energy-audit variable, ``units`` and ``long_name``
    attributes, and the provenance attributes. Values are smooth, deterministic and of
    plausible magnitude; they do not come from a simulation. A fresh Dataset is built for
    each test, so tests may modify it.
    """
    # Imports live here so that the fixture stays self-contained within this shared file.
    import hashlib
    import json

    import numpy as np
    import xarray as xr

    random = np.random.default_rng(12345)
    time_steps = 200
    time = np.arange(time_steps) * 0.5
    ramp = np.clip(time / 20.0, 0.0, 1.0)  # start-up over the first 20 s
    speed = 0.25 * ramp + 0.01 * np.sin(time / 3.0)
    distance = np.concatenate([[0.0], np.cumsum(0.5 * (speed[1:] + speed[:-1]) * 0.5)])
    share_depth = 1.5 * ramp + 0.03 * np.sin(distance)
    noise = random.normal(size=time_steps)
    tow_force = 450e3 * ramp + 120e3 * share_depth + 8e3 * noise
    skids = ["port", "starboard"]
    components = ["x", "y", "z"]
    side = np.array([1.0, -1.0])  # port / starboard asymmetry

    skid_normal = 180e3 + 20e3 * np.outer(np.sin(time / 7.0), side)
    joint = np.stack(
        [
            -0.2 * skid_normal,
            15e3 * np.outer(np.cos(time / 5.0), side),
            skid_normal * 0.95,
        ],
        axis=-1,
    )
    steering_angle = 2.0 * np.sin(time / 11.0)
    soil_friction = 0.3 * tow_force
    soil_static = 0.5 * tow_force
    soil_rate = 0.1 * tow_force * speed / 0.25
    soil_total = soil_friction + soil_static + soil_rate

    step_distance = np.diff(distance, prepend=0.0)
    towline_work = np.cumsum(tow_force * step_distance)
    soil_dissipation = np.cumsum(soil_total * step_distance)
    friction_dissipation = np.cumsum(0.4 * skid_normal.sum(axis=1) * step_distance)
    damping_dissipation = 0.01 * towline_work
    potential = -25e3 * 9.81 * 0.05 * share_depth
    kinetic = 0.5 * 25e3 * speed**2
    elastic = 0.5 * tow_force**2 / 5e7
    energy_sum = soil_dissipation + friction_dissipation + damping_dissipation + potential + kinetic
    balance_error = (towline_work - energy_sum - elastic) / np.maximum(towline_work, 1.0)

    trench_distance = np.linspace(0.0, distance[-1], 150)
    trench_depth = np.interp(trench_distance, distance, share_depth)

    def history(values, units, long_name, dims=("time",)):
        return (dims, np.asarray(values, dtype=float), {"units": units, "long_name": long_name})

    data_vars = {
        "position": history(
            np.column_stack([distance, 0.2 * np.sin(distance / 4.0), -share_depth]),
            "m",
            "position of the plough body reference point",
            ("time", "component"),
        ),
        "speed": history(speed, "m s-1", "plough speed over ground"),
        "pitch": history(1.5 * ramp + 0.3 * np.sin(time / 4.0), "degree", "pitch angle"),
        "roll": history(0.4 * np.sin(time / 6.0), "degree", "roll angle"),
        "yaw": history(0.8 * np.sin(time / 13.0), "degree", "yaw angle"),
        "share_depth": history(share_depth, "m", "share depth below seabed"),
        "tow_force": history(tow_force, "N", "tow force at the plough bridle"),
        "tow_force_vessel": history(1.04 * tow_force, "N", "tow force at the vessel"),
        "tow_angle": history(12.0 + 0.5 * noise, "degree", "towline angle below horizontal"),
        "skid_normal_force": history(skid_normal, "N", "skid normal force", ("time", "skid")),
        "skid_friction_force": history(
            0.4 * skid_normal, "N", "skid friction force", ("time", "skid")
        ),
        "skid_arm_joint_force": history(
            joint, "N", "skid-arm joint force in body frame", ("time", "skid", "component")
        ),
        "depth_cylinder_force": history(
            300e3 + 0.5 * skid_normal - 180e3, "N", "depth cylinder force", ("time", "skid")
        ),
        "depth_cylinder_length": history(
            1.2 + 0.02 * np.outer(np.sin(time / 9.0), side),
            "m",
            "depth cylinder length",
            ("time", "skid"),
        ),
        "steering_cylinder_force": history(
            40e3 * np.outer(np.sin(time / 11.0), side),
            "N",
            "steering cylinder force",
            ("time", "steering_cylinder"),
        ),
        "steering_angle": history(steering_angle, "degree", "steering angle"),
        "soil_force_friction": history(soil_friction, "N", "soil force, friction term"),
        "soil_force_static": history(soil_static, "N", "soil force, static term"),
        "soil_force_rate": history(soil_rate, "N", "soil force, rate term"),
        "soil_force_total": history(soil_total, "N", "soil force, total"),
        "heel_normal_force": history(60e3 + 5e3 * noise, "N", "heel normal force"),
        "energy_towline_work": history(towline_work, "J", "cumulative towline work"),
        "energy_soil_dissipation": history(soil_dissipation, "J", "cumulative soil dissipation"),
        "energy_friction_dissipation": history(
            friction_dissipation, "J", "cumulative skid friction dissipation"
        ),
        "energy_damping_dissipation": history(
            damping_dissipation, "J", "cumulative damping dissipation"
        ),
        "energy_potential": history(potential, "J", "gravitational potential energy"),
        "energy_kinetic": history(kinetic, "J", "kinetic energy"),
        "energy_elastic": history(elastic, "J", "elastic energy of the towline"),
        "energy_balance_error": history(balance_error, "1", "relative energy balance error"),
        "trench_floor_elevation": history(
            -trench_depth, "m", "trench floor elevation", ("trench_station",)
        ),
        "trench_depth": history(trench_depth, "m", "cut trench depth", ("trench_station",)),
    }
    coords = {
        "time": ("time", time, {"units": "s", "long_name": "simulation time"}),
        "distance": ("time", distance, {"units": "m", "long_name": "distance along route"}),
        "skid": ("skid", skids, {"long_name": "skid"}),
        "component": ("component", components, {"long_name": "body-frame component"}),
        "steering_cylinder": ("steering_cylinder", skids, {"long_name": "steering cylinder"}),
        "trench_distance": (
            "trench_station",
            trench_distance,
            {"units": "m", "long_name": "distance along route of trench station"},
        ),
    }
    deck = json.dumps(
        {"plough": {"mass": 25000.0, "name": "synthetic"}, "soil": {"kind": "sand"}},
        sort_keys=True,
        separators=(",", ":"),
    )
    attrs = {
        "ploughsim_version": "0.1.0",
        "engine": "exudyn",
        "engine_settings": json.dumps({"step_size": 0.001, "solver": "generalized-alpha"}),
        "deck": deck,
        "deck_sha256": hashlib.sha256(deck.encode("utf-8")).hexdigest(),
        "created": "2026-12-12T15:00:00+00:00",
        "events": json.dumps(
            [
                {"kind": "touchdown", "time": 0.0, "distance": 0.0, "message": "on seabed"},
                {"kind": "info", "time": 20.0, "distance": 2.5, "message": "full depth"},
            ]
        ),
        "termination": "completed",
    }
    return xr.Dataset(data_vars=data_vars, coords=coords, attrs=attrs)
