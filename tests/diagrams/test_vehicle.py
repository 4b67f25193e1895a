"""The vehicle (6-DOF body on Magic Formula tyres, driven by its virtual driver) against the
physics it must keep: rest, the full car's static loads, the linear single-track model in the
linear range, the force balance in a turn, and the full car's ride."""


import numpy as np
import pytest
from savgs_drake.diagrams.full_car import FullCarConfig, FullCarRoadConfig
from savgs_drake.diagrams.vehicle import VehicleConfig
from savgs_drake.systems.full_car_plant import CORNERS
from savgs_drake.systems.vehicle_manoeuvres import linear_single_track
from savgs_drake.systems.vehicle_plant import make_vehicle_plant

from savgs_drake.analysis.trim import trim_full_car
from savgs_drake.params import load_vehicle, load_vehicle_dynamics
from savgs_drake.studies.designs import prepare_full_car, prepare_vehicle
from savgs_drake.studies.full_car import simulate_full_car
from savgs_drake.studies.vehicle import simulate_vehicle


def test_vehicle_rests_on_the_full_cars_tyre_loads():
    """At rest the vehicle's trim is the full car's: the same heave, pitch and tyre loads (the
    wheels' mass moved off the hubs, not lost), and every generalised acceleration zero."""
    vehicle = trim_full_car(make_plant=make_vehicle_plant, model="vehicle")
    car = trim_full_car()
    for c in CORNERS:
        assert vehicle.tyre_force_N[c] == pytest.approx(car.tyre_force_N[c], rel=1e-9)
    assert vehicle.outputs["heave_m"] == pytest.approx(car.outputs["heave_m"], abs=1e-9)
    assert vehicle.outputs["pitch_rad"] == pytest.approx(car.outputs["pitch_rad"], abs=1e-9)
    assert vehicle.acceleration_residual < 1e-6


@pytest.fixture(scope="module")
def step_steer_2():
    cfg = VehicleConfig(scheme="passive", manoeuvre="step-steer",
                        road=FullCarRoadConfig(kind="flat"), lateral_acceleration_m_per_s2=2.0)
    return simulate_vehicle(cfg, prepare_vehicle(cfg))


def test_linear_range_agrees_with_the_single_track_model(step_steer_2):
    """In the linear range (a_y = 2 m/s^2 at 100 km/h) the steady a_y and yaw rate for the
    steering held are within 10 % of the single-track model built from the vehicle (axle
    cornering stiffnesses from the Magic Formula's slope at the static loads); the lateral tyre
    forces carry m a_y within 1 %."""
    s, t = step_steer_2.signals, step_steer_2.time_s
    last = t > t[-1] - 1.0
    model = linear_single_track(load_vehicle(), load_vehicle_dynamics())
    u = float(np.mean(s["forward_speed_m_per_s"][last]))
    delta = float(np.mean(s["steering_wheel_angle_rad"][last])) / model.steering_ratio
    # The model's steady state: delta = (L / u^2 + K) a_y.
    ay_linear = delta / ((model.a_m + model.b_m) / u**2 + model.understeer_gradient_rad_per_m_per_s2())
    ay = float(np.mean(s["lateral_acceleration_m_per_s2"][last]))
    r = float(np.mean(s["yaw_rate_rad_per_s"][last]))
    assert ay == pytest.approx(ay_linear, rel=0.10)
    assert r == pytest.approx(ay_linear / u, rel=0.10)
    lateral = sum(s[f"{c}_tyre_lateral_force_N"][last] for c in CORNERS)
    assert float(np.mean(lateral)) == pytest.approx(model.mass_kg * ay, rel=0.01)


def test_step_steer_figures(step_steer_2):
    """Left turn: the body rolls left side up, the yaw rate answers within a second (ISO 7401's
    90 % time), the car slips outwards at the centre of mass (negative sideslip)."""
    m = step_steer_2.metrics
    assert m["roll_angle_steady_deg"] > 0
    assert 0.05 < m["yaw_rate_response_time_s"] < 1.0
    assert m["sideslip_peak_deg"] < 0
    assert m["yaw_rate_peak_rad_per_s"] > 0


def test_ride_on_road_a_is_the_full_cars():
    """Straight on ISO road A at 100 km/h (the same corners, the same seed), the passive vehicle's
    heave, pitch and roll (angles and accelerations, rms) are within 5 % of the full car's."""
    runs = {}
    for car, config, prepare, simulate in (
            ("full", FullCarConfig, prepare_full_car, simulate_full_car),
            ("vehicle", VehicleConfig, prepare_vehicle, simulate_vehicle)):
        cfg = config(scheme="passive", road=FullCarRoadConfig(kind="A", seed=0, length_m=150.0))
        runs[car] = simulate(cfg, prepare(cfg))
    for key in ("heave_m", "pitch_angle_rad", "roll_angle_rad", "heave_acceleration_m_per_s2",
                "pitch_acceleration_rad_per_s2", "roll_acceleration_rad_per_s2"):
        a, b = (np.std(runs[c].signals[key][runs[c].time_s > 0.5]) for c in ("full", "vehicle"))
        assert b == pytest.approx(a, rel=0.05), key


@pytest.fixture(scope="module")
def circle_5():
    cfg = VehicleConfig(scheme="passive", manoeuvre="steady-cornering",
                        road=FullCarRoadConfig(kind="flat"), lateral_acceleration_m_per_s2=5.0)
    return simulate_vehicle(cfg, prepare_vehicle(cfg)).metrics


def test_a_left_turn_on_the_circle_holds_its_radius(circle_5):
    """ISO 4138 constant radius at 5 m/s^2: the driver holds the 100 m circle (within 2 %), the
    steady a_y is the target's within 5 %, and the car understeers (positive gradient)."""
    m = circle_5
    assert m["radius_driven_m"] == pytest.approx(100.0, rel=0.02)
    assert m["lateral_acceleration_steady_m_per_s2"] == pytest.approx(5.0, rel=0.05)
    assert m["understeer_gradient_deg_per_g"] > 0
    assert not m["spun"]


def test_the_roll_gradients_are_the_hardpoints_and_today_s_cars(circle_5):
    """The vehicle's steady roll per a_y on the circle is the roll-centre prediction from the
    hardpoints' kinematics and K_phi with the corner terms within 5 % (the issue asks 10 %), and
    today's car's its own (arm h_CM, no roll centre) within 5 %: the two cars differ as the
    prediction says they do."""
    from savgs_drake.analysis.roll_centre import roll_prediction

    pred = roll_prediction()
    vehicle = circle_5["roll_angle_steady_deg"] / circle_5["lateral_acceleration_steady_m_per_s2"]
    assert vehicle == pytest.approx(pred.roll_gradient_deg_per_m_per_s2, rel=0.05)
    cfg = FullCarConfig(scheme="passive", manoeuvre="steady-cornering",
                        road=FullCarRoadConfig(kind="flat"), lateral_acceleration_m_per_s2=5.0)
    m = simulate_full_car(cfg, prepare_full_car(cfg)).metrics
    car = m["roll_angle_steady_deg"] / 5.0
    assert car == pytest.approx(pred.full_car_roll_gradient_deg_per_m_per_s2, rel=0.05)
    assert vehicle / car == pytest.approx(
        pred.roll_gradient_deg_per_m_per_s2 / pred.full_car_roll_gradient_deg_per_m_per_s2, rel=0.05)


def test_the_vehicle_and_its_driver_convert_to_autodiff():
    """Every System of the vehicle converts to AutoDiffXd: one step's update of the tyres'
    relaxed slip angles, differentiated with respect to the body's lateral speed at 100 km/h, is
    dtan(alpha') / dv = h / sigma_alpha x its low-speed weight > 0 on each tyre (the slip grows
    with the speed it relaxes towards), and the driver's commands evaluate."""
    from pydrake.autodiffutils import AutoDiffXd
    from savgs_drake.systems.virtual_driver import DriverPlan, VirtualDriver

    diagram, h = make_vehicle_plant(link_drive="velocity")
    tr = trim_full_car(make_plant=make_vehicle_plant, model="vehicle")
    ad = diagram.ToAutoDiffXd()
    context = ad.CreateDefaultContext()
    for i in range(ad.num_input_ports()):
        ad.get_input_port(i).FixValue(context, np.zeros(ad.get_input_port(i).size()))
    nq = h.plant.num_positions()
    x = tr.state.copy()
    x[nq + h.v_index["x"]] = 100 / 3.6
    for c in CORNERS:
        x[nq + h.v_index[f"{c}/wheel_spin"]] = 100 / 3.6 / 0.341
    lateral = nq + h.v_index["y"]
    plant = ad.GetSubsystemByName(h.plant.get_name())
    seeded = np.array([AutoDiffXd(v, [1.0 if i == lateral else 0.0]) for i, v in enumerate(x)])
    plant.SetPositionsAndVelocities(plant.GetMyMutableContextFromRoot(context), seeded)
    tyres = ad.GetSubsystemByName("tyres")
    update = tyres.EvalUniquePeriodicDiscreteUpdate(tyres.GetMyContextFromRoot(context))
    slip = update.get_vector(0).CopyToVector()[4:]
    assert all(a.derivatives()[0] > 0 for a in slip)
    driver = VirtualDriver(DriverPlan(np.array([0.0, 1.0]), np.full(2, 10.0), np.zeros(2),
                                      path_xy=np.column_stack([np.arange(0, 50, 0.5),
                                                               np.zeros(100)])), 1e-3).ToAutoDiffXd()
    dc = driver.CreateDefaultContext()
    driver.get_input_port(0).FixValue(dc, np.zeros(6))
    assert driver.GetOutputPort("drive_torque_Nm").Eval(dc)[0].value() > 0  # at rest, 10 m/s asked


def test_the_lane_change_path_keeps_the_body_inside_its_lanes():
    """The planned path, driven exactly (yaw along it), keeps the body's rectangle at least most
    of the planner's margin inside every lane by the exact footprint check; the same path shifted
    sideways by more than the lane's slack leaves them (the check can fail)."""
    import dataclasses as dc

    from savgs_drake.systems.vehicle_manoeuvres import LANE_MARGIN_M, lane_change_path, vehicle_manoeuvre

    from savgs_drake.studies.vehicle import lane_excursion_m

    vehicle, dynamics = load_vehicle(), load_vehicle_dynamics()
    path, kappa = lane_change_path(vehicle, dynamics, 50 / 3.6)
    yaw = np.arctan(np.gradient(path[:, 1], path[:, 0]))
    man = vehicle_manoeuvre("lane-change", vehicle, dynamics, speed_kmh=50)
    driven = {"x_m": path[:, 0], "y_m": path[:, 1], "yaw_rad": yaw}
    assert lane_excursion_m(man, driven) < -0.8 * LANE_MARGIN_M
    lane1 = man.lanes[0]
    slack = (lane1[3] - man.footprint.width_m) / 2
    shifted = dict(driven, y_m=path[:, 1] - (slack + 0.05))
    assert lane_excursion_m(dc.replace(man, lanes=(lane1,)), shifted) > 0.0
    # The bound the path sits on: the peak curvature times U^2 is the peak a_y it asks for.
    assert 0.02 < kappa < 0.035


def test_the_driver_passes_the_lane_change_at_50_kmh():
    """ISO 3888-2 at 50 km/h, passive: every lane passed by the body's footprint, the speed held
    within 3 %, and no actuator limit broken."""
    cfg = VehicleConfig(scheme="passive", manoeuvre="lane-change",
                        road=FullCarRoadConfig(kind="flat"), lane_change_speed_kmh=50.0)
    run = simulate_vehicle(cfg, prepare_vehicle(cfg))
    assert run.metrics["gates_passed"], run.metrics["lane_excursion_m"]
    u = run.signals["forward_speed_m_per_s"]
    assert np.max(np.abs(u / (50 / 3.6) - 1)) < 0.03
    assert not run.metrics["limits_violated"]


def test_the_step_steer_sized_on_the_vehicle_reaches_its_target():
    """Secant iterations find the road-wheel step that gives the passive vehicle 2 m/s^2 within
    2 %; the vehicle's gain is above the linear model's (the linear-range check's +5 %), so the
    step is smaller than the model's."""
    from savgs_drake.studies.vehicle import size_step_steer

    size = size_step_steer(2.0)
    assert size["lateral_acceleration_steady_m_per_s2"] == pytest.approx(2.0, rel=0.02)
    first = size["runs"][0][0]
    assert size["road_wheel_rad"] < first
    assert 2 <= len(size["runs"]) <= 3


def test_the_lane_change_limit_bisects_between_a_pass_and_a_fail(monkeypatch):
    """The bisection on a stand-in whose lanes are passed below 53.1 km/h: four runs bracket it
    to 1.5 km/h, the last speed passed below it and the last failed above it."""
    import savgs_drake.studies.vehicle as sv

    class Run:
        def __init__(self, kmh):
            self.metrics = {"gates_passed": kmh < 53.1, "lane_excursion_m": (kmh - 53.1) / 100,
                            "spun": kmh > 60}

    monkeypatch.setattr(sv, "vehicle_manoeuvre_case",
                        lambda kind, ay, scheme, design=None, lane_change_speed_kmh=None:
                        Run(lane_change_speed_kmh))
    r = sv.lane_change_limit_kmh("passive")
    assert [k for k, _, _ in r["runs"]] == [52.0, 58.0, 55.0, 53.5]
    assert r["passed_kmh"] == 52.0 and r["failed_kmh"] == 53.5
