"""Closed-loop tests of the controllers and sensors against simple independent plants.

No multibody engine is involved: each controller is stepped against a plant written out
in this file (a first-order lag, a kinematic bicycle, a first-order depth response), and
the kinematic depth estimate is checked against the model's own forward kinematics and
the steady-state solution of the pipeline-plough example.
"""

import math
from functools import partial
from pathlib import Path

import numpy as np
import pytest

import ploughsim
from ploughsim.build import build_plough_model
from ploughsim.control import (
    DepthController,
    DepthControllerParameters,
    PIDController,
    PIDParameters,
    Route,
    Sensor,
    SensorParameters,
    SteeringController,
    SteeringParameters,
    VesselTrack,
    arm_angle_from_cylinder_length,
    estimated_share_depth,
    estimated_share_depth_from_cylinder_length,
    reference_length,
    route_errors,
    skid_to_share_distance,
    steering_angle_from_cylinder_length,
    steering_cylinder_lengths,
    wrap_angle,
)
from ploughsim.model.assembly import PloughModel
from ploughsim.model.geometry import configuration, depth_cylinder_length

EXAMPLE = Path(__file__).resolve().parents[1] / "examples" / "flat_sand.toml"


@pytest.fixture(scope="module")
def model() -> PloughModel:
    return build_plough_model(ploughsim.load_scenario(EXAMPLE))


# ------------------------------------------------------------------------------------ PID


def first_order_run(pid, setpoint, steps, time_step, gain=2.0, time_constant=5.0, load=None):
    """Exact zero-order-hold discretisation of tau y' = K (u + d) - y, from y = 0."""
    decay = math.exp(-time_step / time_constant)
    y, outputs, measurements = 0.0, [], []
    for k in range(steps):
        u = pid.step(setpoint(k * time_step), y, time_step)
        d = 0.0 if load is None else load(k * time_step)
        y = decay * y + (1.0 - decay) * gain * (u + d)
        outputs.append(u)
        measurements.append(y)
    return np.array(outputs), np.array(measurements)


def test_pid_step_response_has_zero_steady_error_and_respects_limits() -> None:
    parameters = PIDParameters(
        kp=4.0,
        ki=1.0,
        kd=0.2,
        derivative_filter_time=0.1,
        output_minimum=-1.0,
        output_maximum=3.0,
        rate_limit=2.0,
    )
    pid = PIDController(parameters)
    h = 0.05
    outputs, y = first_order_run(pid, lambda t: 1.0, 1600, h)
    assert abs(y[-1] - 1.0) < 1e-6  # integral action: no steady error
    assert outputs.max() <= 3.0 and outputs.min() >= -1.0
    assert outputs.max() == pytest.approx(3.0)  # the limit was reached, so it was tested
    steps = np.abs(np.diff(outputs))
    assert steps.max() <= 2.0 * h * (1 + 1e-12)
    assert steps.max() == pytest.approx(2.0 * h)  # the rate limit was active


def test_pid_derivative_acts_on_measurement_only_and_is_filtered() -> None:
    pid = PIDController(PIDParameters(kp=0.0, kd=1.0, derivative_filter_time=0.5))
    assert pid.step(5.0, 0.0, 0.1) == 0.0  # a set-point step gives no derivative kick
    # Measurement ramp of slope 1: the filtered derivative tends to -kd * 1.
    outputs = [pid.step(5.0, 0.1 * k, 0.1) for k in range(1, 200)]
    assert outputs[0] == pytest.approx(-0.1 / 0.6)  # (Tf D - kd dy) / (Tf + h)
    assert outputs[-1] == pytest.approx(-1.0, rel=1e-9)


def test_pid_anti_windup_bounds_the_overshoot_after_long_saturation() -> None:
    """A load the output cannot cancel for 100 s, then removed: windup overshoots."""

    def overshoot(scheme: str) -> float:
        pid = PIDController(
            PIDParameters(
                kp=2.0, ki=0.5, output_minimum=0.0, output_maximum=1.5, anti_windup=scheme
            )
        )
        h = 0.05
        outputs, y = first_order_run(
            pid,
            lambda t: 1.0,
            8000,
            h,
            gain=1.0,
            time_constant=10.0,
            load=lambda t: -1.0 if 20.0 <= t < 120.0 else 0.0,
        )
        assert outputs.min() >= 0.0 and outputs.max() <= 1.5
        assert abs(y[-1] - 1.0) < 1e-6
        after = np.arange(y.size) * h >= 120.0
        return float(y[after].max() - 1.0)

    windup = overshoot("none")
    assert windup > 0.4  # the wound-up integral holds the output at its limit
    for scheme in ("back_calculation", "conditional"):
        bounded = overshoot(scheme)
        assert bounded < 0.15
        assert bounded < 0.3 * windup


def test_pid_integral_limit_and_bumpless_reset() -> None:
    pid = PIDController(PIDParameters(kp=1.0, ki=1.0, integral_limit=0.2, anti_windup="none"))
    for _ in range(100):
        pid.step(1.0, 0.0, 0.1)
    assert pid.state.integral == pytest.approx(0.2)
    pid.reset(output=0.7)
    assert pid.step(0.0, 0.0, 0.1) == pytest.approx(0.2)  # integral limit clips the start
    pid = PIDController(PIDParameters(kp=1.0, ki=1.0))
    pid.reset(output=0.7)
    assert pid.step(0.0, 0.0, 0.1) == pytest.approx(0.7)


# ---------------------------------------------------------------------------------- sensor


def test_sensor_noise_statistics_and_bias() -> None:
    sensor = Sensor(SensorParameters(noise_standard_deviation=0.5, bias=0.2, seed=42))
    samples = np.array([sensor.measure(3.0, 0.01) for _ in range(100_000)])
    assert abs(samples.mean() - 3.2) < 0.02 * 0.5
    assert samples.std() == pytest.approx(0.5, rel=0.02)


def test_sensor_same_seed_gives_same_sequence() -> None:
    def sequence(seed):
        sensor = Sensor(SensorParameters(noise_standard_deviation=1.0, delay=0.05, seed=seed))
        return [sensor.measure(math.sin(k), 0.01) for k in range(200)]

    assert sequence(7) == sequence(7)
    assert sequence(7) != sequence(8)
    sensor = Sensor(SensorParameters(noise_standard_deviation=1.0, seed=3))
    first = [sensor.measure(0.0, 0.1) for _ in range(10)]
    sensor.reset()
    assert [sensor.measure(0.0, 0.1) for _ in range(10)] == first


@pytest.mark.parametrize(
    ("delay", "time_step", "steps"),
    [(0.3, 0.1, 3), (0.25, 0.1, 3), (0.24, 0.1, 2), (0.04, 0.1, 0), (1.0, 0.01, 100)],
)
def test_sensor_delay_shifts_the_signal_by_whole_steps(delay, time_step, steps) -> None:
    sensor = Sensor(SensorParameters(delay=delay))
    signal = np.sin(0.37 * np.arange(300)) + 0.01 * np.arange(300)
    measured = np.array([sensor.measure(value, time_step) for value in signal])
    assert sensor.delay_steps == steps
    expected = signal[np.maximum(np.arange(300) - steps, 0)]  # held at the first value
    assert np.array_equal(measured, expected)


def test_sensor_handles_vectors_and_refuses_a_new_step_size() -> None:
    sensor = Sensor(SensorParameters(noise_standard_deviation=0.1, delay=0.2, seed=1))
    out = sensor.measure([1.0, 2.0, 3.0], 0.1)
    assert out.shape == (3,)
    with pytest.raises(ValueError, match="time_step changed"):
        sensor.measure([1.0, 2.0, 3.0], 0.05)


# ----------------------------------------------------------------------------------- route


L_ROUTE = Route(np.array([[0.0, 0.0], [10.0, 0.0], [10.0, 10.0]]))  # a left (port) turn


@pytest.mark.parametrize(
    ("point", "expected"),
    [
        ((5.0, 2.0), (5.0, 2.0, 0.0, 0)),  # port of the first leg
        ((5.0, -1.0), (5.0, -1.0, 0.0, 0)),  # starboard
        ((8.0, 1.0), (8.0, 1.0, 0.0, 0)),  # inside the corner, nearer the first leg
        ((12.0, 5.0), (15.0, -2.0, math.pi / 2, 1)),  # east of a northward leg: starboard
        ((7.0, 5.0), (15.0, 3.0, math.pi / 2, 1)),  # west of it: port
        ((11.0, -1.0), (10.0, -math.sqrt(2.0), 0.0, 0)),  # outside the corner: the vertex
        ((-5.0, 3.0), (-5.0, 3.0, 0.0, 0)),  # before the start: the first leg extends
        ((9.0, 25.0), (35.0, 1.0, math.pi / 2, 1)),  # past the end: the last leg extends
    ],
)
def test_route_closest_point_station_and_signed_offset(point, expected) -> None:
    station, offset, heading, segment = L_ROUTE.station_and_offset(*point)
    assert station == pytest.approx(expected[0], abs=1e-12)
    assert offset == pytest.approx(expected[1], abs=1e-12)
    assert heading == pytest.approx(expected[2], abs=1e-12)
    assert segment == expected[3]


def test_route_points_headings_length_and_shift() -> None:
    assert L_ROUTE.length == 20.0
    assert np.allclose(L_ROUTE.point_at(4.0), [4.0, 0.0])
    assert np.allclose(L_ROUTE.point_at(13.0), [10.0, 3.0])
    assert np.allclose(L_ROUTE.point_at(-2.0), [-2.0, 0.0])
    assert np.allclose(L_ROUTE.point_at(25.0), [10.0, 15.0])
    assert L_ROUTE.heading_at(9.9) == 0.0
    assert L_ROUTE.heading_at(10.0) == pytest.approx(math.pi / 2)  # the next leg's
    shifted = L_ROUTE.shifted(1.0)  # one metre to port: inside the left turn
    assert np.allclose(shifted.waypoints, [[0.0, 1.0], [9.0, 1.0], [9.0, 10.0]])
    straight = Route.straight()
    assert straight.station_and_offset(12.0, -0.4)[:3] == (12.0, -0.4, 0.0)
    with pytest.raises(ValueError):
        Route(np.array([[0.0, 0.0], [0.0, 0.0]]))
    assert wrap_angle(3 * math.pi) == pytest.approx(math.pi)
    assert wrap_angle(-0.5 * math.pi - 2 * math.pi) == pytest.approx(-0.5 * math.pi)


def test_vessel_track_sharp_corner_and_start_offset() -> None:
    track = VesselTrack(L_ROUTE, speed=2.0, start_offset=-4.0, height=5.0)
    assert np.allclose(track.position_at(0.0), [-4.0, 0.0, 5.0])
    assert np.allclose(track.position_at(7.0), [10.0, 0.0, 5.0])  # at the corner
    assert np.allclose(track.position_at(8.0), [10.0, 2.0, 5.0])
    assert track.heading_at(8.0) == pytest.approx(math.pi / 2)
    assert np.allclose(track.velocity_at(8.0), [0.0, 2.0, 0.0])
    assert track.length == pytest.approx(20.0)


def test_vessel_track_rounded_turns_keep_speed_and_heading_continuous() -> None:
    route = Route(np.array([[0.0, 0.0], [100.0, 0.0], [100.0, 100.0], [200.0, 100.0]]))
    radius, speed = 5.0, 2.0
    track = VesselTrack(route, speed=speed, turn_radius=radius)
    # Two 90 deg fillets: each cuts 2 R of straight and adds R pi / 2 of arc.
    assert track.length == pytest.approx(300.0 - 4 * radius + math.pi * radius)
    h = 0.01
    times = np.arange(0.0, track.length / speed, h)
    points = np.array([track.position_at(t)[:2] for t in times])
    speeds = np.hypot(*np.diff(points, axis=0).T) / h
    assert np.allclose(speeds, speed, rtol=1e-5)
    headings = np.unwrap([track.heading_at(t) for t in times])
    assert np.abs(np.diff(headings)).max() < speed * h / radius * (1 + 1e-6)
    # The first fillet is the quarter circle about (95, 5), from (95, 0) to (100, 5).
    on_arc = (points[:, 0] > 95.0) & (points[:, 1] < 5.0)
    assert on_arc.sum() > 100
    assert np.allclose(np.hypot(*(points[on_arc] - [95.0, 5.0]).T), radius)
    second = track.position_at((100.0 - radius + 0.5 * math.pi * radius) / speed)
    assert np.allclose(second[:2], [100.0, 5.0])
    with pytest.raises(ValueError, match="too large"):
        VesselTrack(route, speed=1.0, turn_radius=60.0)


# -------------------------------------------------------------------------------- steering

SPEED = 300.0 / 3600.0  # 300 m/h


def bicycle_run(model, y0, route=None, offset=0.0, duration=1500.0, h=0.5):
    """Kinematic plough: skids steer at the front, share at the rear, wheelbase L.

    psi' = v tan(delta) / L; the share moves along the body heading.
    """
    wheelbase = skid_to_share_distance(model.geometry)
    route = route or Route.straight()
    parameters = SteeringParameters.for_response(
        SPEED,
        wheelbase,
        natural_frequency=2.0 * SPEED / wheelbase,
        maximum_angle=ploughsim.load_scenario(EXAMPLE).deck.plough.steering.maximum_angle,
        rate_limit=math.radians(1.0),
    )
    controller = SteeringController(parameters)
    x, y, psi = 0.0, y0, 0.0
    ys, errors, angles = [], [], []
    for _ in range(int(duration / h)):
        error, heading_error, _, _ = route_errors(route, x, y, psi)
        delta = controller.step(error, heading_error, SPEED, h, lateral_offset=offset)
        psi += h * SPEED * math.tan(delta) / wheelbase
        x += h * SPEED * math.cos(psi)
        y += h * SPEED * math.sin(psi)
        ys.append(y)
        errors.append(error)
        angles.append(delta)
    return np.array(ys), np.array(errors), np.array(angles), parameters


def test_steering_sign_follows_the_model_kinematics(model) -> None:
    geometry = model.geometry
    assert skid_to_share_distance(geometry) == pytest.approx(16.5 + 2.45)  # skids ahead
    q = np.zeros(9)
    q[6] = 0.1  # frame yawed to port
    config = configuration(geometry, q)
    assert config.arms[0].rotation[1, 0] > 0.0  # the shoes now point to port
    front = config.arms[0].point(geometry.shoe_centres[0])
    assert front[1] > geometry.hinges[0][1]  # and the skids have moved to port
    port, starboard = steering_cylinder_lengths(geometry, 0.1)
    neutral = steering_cylinder_lengths(geometry, 0.0)
    assert port < neutral[0] and starboard > neutral[1]
    assert steering_cylinder_lengths(geometry, -0.1) == pytest.approx((starboard, port))
    assert steering_angle_from_cylinder_length(geometry, port) == pytest.approx(0.1, abs=1e-10)


def test_steering_converges_from_an_offset_without_overshoot(model) -> None:
    ys, _, angles, parameters = bicycle_run(model, 2.0)
    assert abs(ys[-1]) < 0.05
    assert np.abs(ys[-200:]).max() < 0.05  # and stays there
    assert -ys.min() < 0.1 * 2.0  # overshoot to starboard below 10 % of the offset
    assert np.abs(angles).max() <= parameters.maximum_angle
    assert np.abs(angles).max() == pytest.approx(parameters.maximum_angle)  # saturated
    assert np.abs(np.diff(angles)).max() <= math.radians(1.0) * 0.5 * (1 + 1e-12)
    assert angles[0] < 0.0  # 2 m to port: steer to starboard


def test_steering_is_mirror_symmetric(model) -> None:
    port, _, port_angles, _ = bicycle_run(model, 2.0, duration=600.0)
    starboard, _, starboard_angles, _ = bicycle_run(model, -2.0, duration=600.0)
    assert np.array_equal(port, -starboard)
    assert np.array_equal(port_angles, -starboard_angles)


def test_steering_reaches_a_commanded_lateral_offset(model) -> None:
    ys, errors, _, _ = bicycle_run(model, 0.0, offset=3.0)
    assert abs(ys[-1] - 3.0) < 0.05
    assert ys.max() < 3.0 + 0.3
    shifted, _, _, _ = bicycle_run(model, 0.0, route=Route.straight().shifted(3.0))
    assert np.array_equal(shifted, ys)  # the same as following the shifted route


def test_steering_follows_a_route_around_a_corner(model) -> None:
    turn = math.radians(30.0)
    route = Route(
        np.array([[0.0, 0.0], [100.0, 0.0], [100.0 + 1e3 * math.cos(turn), 1e3 * math.sin(turn)]])
    )
    _, errors, _, _ = bicycle_run(model, 0.0, route=route, duration=3000.0)
    assert np.abs(errors[-400:]).max() < 0.05


def test_steering_integral_removes_a_steady_side_drift(model) -> None:
    """A constant sideways drift of the share (side load) leaves an offset without k_i."""
    wheelbase = skid_to_share_distance(model.geometry)
    base = SteeringParameters.for_response(
        SPEED, wheelbase, 2.0 * SPEED / wheelbase, math.radians(15.0)
    )

    def final_error(integral_gain):
        parameters = SteeringParameters(
            base.heading_gain,
            base.cross_track_gain,
            base.maximum_angle,
            integral_gain=integral_gain,
        )
        controller = SteeringController(parameters)
        y = psi = 0.0
        h = 0.5
        for _ in range(8000):
            delta = controller.step(y, psi, SPEED, h)
            psi += h * SPEED * math.tan(delta) / wheelbase
            y += h * (SPEED * math.sin(psi) + 0.002)  # 2 mm/s drift to port
        return y

    assert abs(final_error(0.0)) > 0.05
    assert abs(final_error(2e-4)) < 0.01


# ----------------------------------------------------------------------------------- depth


def test_estimated_depth_hand_values(model) -> None:
    geometry = model.geometry
    # Arm at its drawn angle, level body: hinge 4.5 m up, shoe 2.5 m below it.
    assert estimated_share_depth(geometry, 0.0, 0.0) == pytest.approx(2.0, abs=1e-12)
    # Nose up by theta: the pivoting shoe lies level, its sole centre (x = 18.95 m, 2 m
    # up) on the bed.
    theta = 0.05
    expected = 18.95 * math.sin(theta) + 2.0 * math.cos(theta)
    assert estimated_share_depth(geometry, theta, 0.0) == pytest.approx(expected, abs=1e-12)
    # A shoe fixed to its arm tilts with the body: its rear end (x = 18.95 - 1.5 m) bears.
    rigid = build_plough_model(
        ploughsim.load_scenario(EXAMPLE).with_changes({"plough.skids.shoe_mount": "rigid"})
    ).geometry
    expected = (18.95 - 1.5) * math.sin(theta) + 2.0 * math.cos(theta)
    assert estimated_share_depth(rigid, theta, 0.0) == pytest.approx(expected, abs=1e-12)
    # Level body: the arm angle that the model's own level-bed search gives for 2.0 m.
    assert model.arm_angle_for_depth(0, 2.0) == pytest.approx(0.0, abs=1e-12)


@pytest.mark.parametrize("pitch", [-0.04, 0.0, 0.01, 0.06])
@pytest.mark.parametrize("arm", [-0.2, 0.0, 0.15])
def test_estimated_depth_equals_the_true_depth_on_a_flat_bed(model, pitch, arm) -> None:
    """Place the plough anywhere, any heading, shoes on the bed: estimate = true depth."""
    geometry = model.geometry
    # the pivoting shoes lie flat: their pitch on the pin cancels the arm's and the body's
    level = pitch - arm  # body pitch nose up, arm and shoe angles nose down
    q = np.array([37.0, -4.0, 0.0, 0.0, pitch, 0.3, 0.0, arm, arm, level, level])
    lowest = min(
        configuration(geometry, q).shoes[s].point(geometry.shoe_points[s])[:, 2].min()
        for s in range(2)
    )
    q[2] = model.seabed.height(0.0, 0.0) - lowest  # lower the plough onto the bed
    config = configuration(geometry, q)
    for side in range(2):
        points = config.shoes[side].point(geometry.shoe_points[side])
        bed = np.array([model.seabed.height(px, py) for px, py, _ in points])
        assert (points[:, 2] - bed).min() == pytest.approx(0.0, abs=1e-12)  # touching
        assert (points[:, 2] - bed).max() == pytest.approx(0.0, abs=1e-12)  # flat
    true_depth = model.heel_and_share.share_depth(config.body.position)
    assert estimated_share_depth(geometry, pitch, arm) == pytest.approx(true_depth, abs=1e-12)
    length = depth_cylinder_length(geometry, 0, arm)
    assert arm_angle_from_cylinder_length(geometry, length) == pytest.approx(arm, abs=1e-10)
    assert estimated_share_depth_from_cylinder_length(geometry, pitch, length) == pytest.approx(
        true_depth, abs=1e-9
    )


def test_estimate_and_reference_length_match_the_steady_tow(model) -> None:
    steady = ploughsim.steady_state(ploughsim.load_scenario(EXAMPLE), model)
    geometry = model.geometry
    skids = ploughsim.load_scenario(EXAMPLE).deck.plough.skids
    # The pivoting shoe lies flat: it sinks by its normal force over its whole stiffness.
    sinkage = steady.skid_normal_force[0] / skids.contact_stiffness
    assert steady.skid_sinkage[0] == pytest.approx(sinkage, rel=1e-9)
    estimate = estimated_share_depth(
        geometry, steady.pitch, steady.coordinates[7], shoe_sinkage=sinkage
    )
    assert estimate == pytest.approx(steady.share_depth, abs=1e-6)
    compression = steady.depth_cylinder_force[0] / model.depth_cylinder.stiffness
    command = reference_length(
        geometry, 2.0, steady.pitch, shoe_sinkage=sinkage, compression=compression
    )
    assert command == pytest.approx(steady.depth_cylinder_command, abs=1e-6)
    # A pitch given as a function of depth is evaluated at the depth asked for.
    assert reference_length(geometry, 1.8, lambda d: 0.01 * d) == pytest.approx(
        reference_length(geometry, 1.8, 0.018)
    )


class DepthPlant:
    """Share depth as a first-order lag of the flat-bed depth the cylinders set.

    tau D' = D_set(L) + d - D, with D_set the level-bed depth at a fixed pitch for
    cylinder length L (tabulated from the geometry), d a disturbance (soil lifting the
    share, say). Cylinder thrust: a linear model F = F0 + k_F (L - L0).
    """

    def __init__(self, model, pitch, time_constant, initial_length):
        geometry = model.geometry
        angles = np.linspace(-0.4, 0.4, 801)
        self.lengths = np.array([depth_cylinder_length(geometry, 0, a) for a in angles])
        self.depths = np.array([estimated_share_depth(geometry, pitch, a) for a in angles])
        self.time_constant = time_constant
        self.depth = self.set_depth(initial_length)
        self.initial_length = initial_length

    def set_depth(self, length):
        return float(np.interp(length, self.lengths, self.depths))

    def advance(self, length, disturbance, h):
        decay = math.exp(-h / self.time_constant)
        target = self.set_depth(length) + disturbance
        self.depth = decay * self.depth + (1.0 - decay) * target
        return self.depth

    def force(self, length):
        return 5.0e5 + 2.0e7 * (length - self.initial_length)


def depth_run(model, parameters, disturbance, duration=600.0, h=0.1):
    pitch = 0.0077
    reference = partial(reference_length, model.geometry, pitch=pitch)
    start = reference(parameters.target_depth)
    plant = DepthPlant(model, pitch, time_constant=20.0, initial_length=start)
    controller = DepthController(parameters, reference)
    controller.reset(start)
    lengths, depths, forces = [start], [], []
    for k in range(int(duration / h)):
        force = plant.force(lengths[-1])
        length = controller.step(plant.depth, h, cylinder_force=(force, force))
        depths.append(plant.advance(length, disturbance(k * h), h))
        lengths.append(length)
        forces.append(force)
    return np.array(lengths), np.array(depths), np.array(forces)


def depth_parameters(model, **changes):
    skids = ploughsim.load_scenario(EXAMPLE).deck.plough.skids
    time_constant = 20.0
    settings = dict(
        target_depth=2.0,
        minimum_length=skids.cylinder_minimum_length,
        maximum_length=skids.cylinder_maximum_length,
        maximum_rate=0.02,
        pid=PIDParameters(kp=1.0, ki=(1.0 + 1.0) ** 2 / (4.0 * time_constant)),
    )
    settings.update(changes)
    return DepthControllerParameters(**settings)


def test_depth_controller_holds_the_target_under_a_disturbance(model) -> None:
    def lift(t):
        return -0.3 if t >= 50.0 else 0.0  # soil pushes the share 0.3 m up from t = 50 s

    parameters = depth_parameters(model)
    lengths, depths, _ = depth_run(model, parameters, lift)
    assert abs(depths[400] - 2.0) < 1e-6  # steady before the disturbance
    assert abs(depths[-1] - 2.0) < 0.005
    assert np.abs(depths[-500:] - 2.0).max() < 0.01
    assert lengths.min() >= parameters.minimum_length
    assert lengths.max() <= parameters.maximum_length
    assert np.abs(np.diff(lengths)).max() <= 0.02 * 0.1 * (1 + 1e-9)
    assert lengths[-1] < lengths[0]  # deeper setting: shorter cylinder (shoe up)

    open_loop = depth_parameters(model, mode="open_loop")
    lengths, depths, _ = depth_run(model, open_loop, lift)
    assert np.allclose(lengths, lengths[0])
    assert depths[-1] == pytest.approx(2.0 - 0.3, abs=0.01)


def test_depth_controller_force_limit_stops_further_loading(model) -> None:
    def dig_in(t):
        return 0.3  # share pulled deeper: the controller lengthens the cylinders

    limit = 5.5e5  # reached after 25 mm of extra stroke in the plant's force model
    parameters = depth_parameters(model, maximum_force=limit)
    lengths, depths, forces = depth_run(model, parameters, dig_in, duration=300.0)
    over = forces > limit
    assert over.any()
    assert np.all(np.diff(lengths)[over] <= 0.0)  # never lengthened while over the limit
    assert forces.max() < limit + 2.0e7 * 0.02 * 0.1 * 1.001  # at most one step past it
    assert depths[-1] > 2.05  # the limit costs depth control, as it should

    free = depth_parameters(model)
    _, depths, _ = depth_run(model, free, dig_in, duration=300.0)
    assert abs(depths[-1] - 2.0) < 0.01
