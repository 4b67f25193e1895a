"""Bad arguments to the library's public entry points (issue 25, class 4): each is refused before
any work with a ParameterError (a ValueError; a ParameterTypeError, also a TypeError, for a wrong
type) whose one line names the parameter, its value and what is allowed, never a raw
AttributeError, ZeroDivisionError, OverflowError, numpy TypeError or a Drake assertion. The
full-car plant refuses what the corner plant refuses, with the same message (one check). No test
here simulates: every refusal comes before the work."""

import math

import numpy as np
import pytest
from savgs_drake.diagrams import full_car as dfc
from savgs_drake.diagrams import inner_loop_rig as dil
from savgs_drake.diagrams import quarter_car as dqc
from savgs_drake.diagrams import rig as drig
from savgs_drake.diagrams import vehicle as dveh
from savgs_drake.systems import corner_plant as cp
from savgs_drake.systems import full_car_plant as fcp
from savgs_drake.systems import manoeuvre_sources as ms
from savgs_drake.systems import road_sources as rs
from savgs_drake.systems import vehicle_manoeuvres as vm
from savgs_drake.systems import vehicle_plant as vp
from savgs_drake.systems.single_track import SingleTrackModel

from savgs_drake.faults import Fault
from savgs_drake.params import (
    ParameterError,
    load_actuator,
    load_corner,
    load_inner_loop,
    load_single_track,
    load_vehicle,
    load_vehicle_dynamics,
)
from savgs_drake.studies import full_car as sfc
from savgs_drake.studies import quarter_car as sqc
from savgs_drake.studies import sweep as ssw
from savgs_drake.validate import ParameterTypeError

T = np.arange(11) * 1e-3
VEHICLE = load_vehicle()
DYNAMICS = load_vehicle_dynamics()
MODEL = SingleTrackModel.of(VEHICLE, load_single_track())
REAR = load_corner("rear")
JAM = Fault("link-jam", "rear_left", 1.0)


def _call(f, *args, **kwargs):
    return lambda: f(*args, **kwargs)


BAD = [  # (what is called, the call, text the one-line message must name)
    # roads
    ("knots inf", _call(rs.knots, math.inf), "duration_s = inf is outside the allowed range (0, inf)"),
    ("knots str", _call(rs.knots, "1"), "duration_s = '1' is not a number"),
    ("knots None", _call(rs.knots, None), "duration_s = None is not a number"),
    ("knots step 0", _call(rs.knots, 1.0, step_s=0), "step_s = 0 is outside the allowed range (0, inf)"),
    ("knots step <0", _call(rs.knots, 1.0, step_s=-1e-3), "step_s = -0.001"),
    ("knots step nan", _call(rs.knots, 1.0, step_s=math.nan), "step_s = nan"),
    ("road_source nan", _call(rs.road_source, T, np.full(11, np.nan)), "z_m = "),
    ("road_source inf t", _call(rs.road_source, [0.0, math.inf], [0.0, 0.0]), "t_s = [0.0, inf]"),
    ("road_source str", _call(rs.road_source, "ab", [0.0, 0.0]), "t_s = 'ab' is not an array"),
    ("road_source None", _call(rs.road_source, None, None), "t_s = None is not an array"),
    ("force_source nan", _call(rs.force_source, T, np.full(11, np.nan)), "force_N = "),
    ("trajectory_source None", _call(rs.trajectory_source, None, "x"), "trajectory = None"),
    ("sine inf", _call(rs.sine, T, 0.01, math.inf), "frequency_hz = inf"),
    ("sine nan", _call(rs.sine, T, math.nan, 1.0), "amplitude = nan is not a finite number"),
    ("sine str amplitude", _call(rs.sine, T, "0.01", 1.0), "amplitude = '0.01' is not a number"),
    ("sine str frequency", _call(rs.sine, T, 0.01, "1"), "frequency_hz = '1' is not a number"),
    ("bump nan height", _call(rs.smoothed_bump, T, math.nan, 2.0, 5.0), "height_m = nan"),
    ("bump inf speed", _call(rs.smoothed_bump, T, 0.05, 2.0, math.inf), "speed_m_per_s = inf"),
    ("bump str speed", _call(rs.smoothed_bump, T, 0.05, 2.0, "5"), "speed_m_per_s = '5' is not a number"),
    ("bump nan start", _call(rs.smoothed_bump, T, 0.05, 2.0, 5.0, math.nan), "start_s = nan"),
    ("bump_duration 0", _call(rs.bump_duration_s, 2.0, 0), "speed_m_per_s = 0"),
    ("bump_duration <0", _call(rs.bump_duration_s, -2.0, 5.0), "width_m = -2.0"),
    ("sine_force 0 Hz", _call(rs.sine_force, T, frequency_hz=0), "frequency_hz = 0"),
    ("sine_force cycles", _call(rs.sine_force, T, cycles=-1), "cycles = -1"),
    ("approach1 sample 0", _call(rs.RandomRoadApproach1, sample_s=0), "sample_s = 0"),
    ("approach1 speed", _call(rs.RandomRoadApproach1, speed_m_per_s=-1.0), "speed_m_per_s = -1.0"),
    ("approach1 str", _call(rs.RandomRoadApproach1, sigma_m="x"), "sigma_m = 'x' is not a number"),
    ("random seed <0", _call(rs.random_road_profile, -1, 1.0),
     "seed = -1 is outside the allowed range [0, 2^32)"),
    ("random seed float", _call(rs.random_road_profile, 1.5, 1.0), "seed = 1.5 is not a whole number"),
    ("random seed bool", _call(rs.random_road_profile, True, 1.0), "seed = True is not a whole number"),
    ("random seed huge", _call(rs.random_road_profile, 2**64, 1.0), "seed = 18446744073709551616"),
    ("random seed None", _call(rs.random_road_profile, None, 1.0), "seed = None"),
    ("random duration 0", _call(rs.random_road_profile, 0, 0), "duration_s = 0"),
    ("random duration <0", _call(rs.random_road_profile, 0, -1.0), "duration_s = -1.0"),
    ("random duration inf", _call(rs.random_road_profile, 0, math.inf), "duration_s = inf"),
    ("random duration tiny", _call(rs.random_road_profile, 0, 1e-5), "shorter than one sample"),
    ("random p", _call(rs.random_road_profile, 0, 1.0, "x"), "p = 'x' is not a RandomRoadApproach1"),
    ("ou p None", _call(rs.ou_profile, 0, 1.0, None), "p = None"),
    ("force seed <0", _call(rs.random_force_profile, -1, 1.0), "seed = -1"),
    ("force duration <0", _call(rs.random_force_profile, 0, -1.0), "duration_s = -1.0"),
    ("force cutoff", _call(rs.random_force_profile, 0, 1.0, cutoff_hz=600.0), "cutoff_hz = 600.0"),
    ("force sample 0", _call(rs.random_force_profile, 0, 1.0, sample_s=0), "sample_s = 0"),
    ("force rms <0", _call(rs.random_force_profile, 0, 1.0, rms_N=-1.0), "rms_N = -1.0"),
    ("ring radius", _call(rs.rigid_ring_filter, np.arange(5.0), np.zeros(5), -1.0), "radius_m = -1.0"),
    ("iso class ''", _call(rs.iso8608_gd_n0, ""), "road_class = '' is not one of"),
    ("iso class 'AB'", _call(rs.iso8608_gd_n0, "AB"), "road_class = 'AB' is not one of"),
    ("iso class int", _call(rs.iso8608_gd_n0, 1), "road_class = 1 is not one of"),
    ("iso length inf", _call(rs.iso8608_profile, "A", math.inf, 0), "length_m = inf"),
    ("iso length str", _call(rs.iso8608_profile, "A", "10", 0), "length_m = '10' is not a number"),
    ("iso seed <0", _call(rs.iso8608_profile, "A", 10.0, -1), "seed = -1"),
    ("iso seed float", _call(rs.iso8608_profile, "A", 10.0, 1.5), "seed = 1.5"),
    ("iso seed None", _call(rs.iso8608_profile, "A", 10.0, None), "seed = None"),
    ("iso dx 0", _call(rs.iso8608_profile, "A", 10.0, 0, dx_m=0), "dx_m = 0"),
    ("iso dx <0", _call(rs.iso8608_profile, "A", 10.0, 0, dx_m=-0.01), "dx_m = -0.01"),
    ("iso dn 0", _call(rs.iso8608_profile, "A", 10.0, 0, dn=0), "dn = 0"),
    ("iso n_min 0", _call(rs.iso8608_profile, "A", 10.0, 0, n_min=0), "n_min = 0"),
    ("iso n_max", _call(rs.iso8608_profile, "A", 10.0, 0, n_max=0.001), "n_max = 0.001"),
    ("tracks seed <0", _call(rs.iso8608_tracks, "A", 10.0, -1), "seed = -1"),
    ("tracks seed bool", _call(rs.iso8608_tracks, "A", 10.0, True), "seed = True"),
    ("tracks length inf", _call(rs.iso8608_tracks, "A", math.inf, 0), "length_m = inf"),
    ("tracks dx 0", _call(rs.iso8608_tracks, "A", 10.0, 0, dx_m=0), "dx_m = 0"),
    ("tracks class ''", _call(rs.iso8608_tracks, "", 10.0, 0), "road_class = ''"),
    ("delayed nan", _call(rs.delayed, T, T, math.nan), "delay_s = nan"),
    ("delayed <0", _call(rs.delayed, T, T, -1.0), "delay_s = -1.0"),
    # manoeuvres
    ("manoeuvre model", _call(ms.manoeuvre_profile, "step-steer", None),
     "model = None is not a SingleTrackModel"),
    ("manoeuvre a_y str", _call(ms.manoeuvre_profile, "step-steer", MODEL,
                                lateral_acceleration_m_per_s2="x"), "lateral_acceleration_m_per_s2 = 'x'"),
    ("manoeuvre a_y None", _call(ms.manoeuvre_profile, "accel-brake", MODEL,
                                 lateral_acceleration_m_per_s2=None), "lateral_acceleration_m_per_s2 = None"),
    ("manoeuvre brake str", _call(ms.manoeuvre_profile, "brake-in-turn", MODEL,
                                  brake_in_turn_lateral_m_per_s2="x"),
                                   "brake_in_turn_lateral_m_per_s2 = 'x'"),
    ("manoeuvre step nan", _call(ms.manoeuvre_profile, "step-steer", MODEL,
                                 step_steer_road_wheel_rad=math.nan), "step_steer_road_wheel_rad = nan"),
    ("manoeuvre step inf", _call(ms.manoeuvre_profile, "step-steer", MODEL,
                                 step_steer_road_wheel_rad=math.inf), "step_steer_road_wheel_rad = inf"),
    ("manoeuvre_source None", _call(ms.manoeuvre_source, None), "profile = None"),
    ("vehicle manoeuvre vehicle", _call(vm.vehicle_manoeuvre, "straight", None, DYNAMICS), "vehicle = None"),
    ("vehicle manoeuvre dynamics", _call(vm.vehicle_manoeuvre, "straight", VEHICLE, None), "dynamics = None"),
    ("straight speed 0", _call(vm.vehicle_manoeuvre, "straight", VEHICLE, DYNAMICS, speed_kmh=0),
     "speed_kmh = 0 is outside the allowed range [1, 300]"),
    ("straight speed <0", _call(vm.vehicle_manoeuvre, "straight", VEHICLE, DYNAMICS, speed_kmh=-50.0),
     "speed_kmh = -50.0"),
    ("straight duration 0", _call(vm.vehicle_manoeuvre, "straight", VEHICLE, DYNAMICS, duration_s=0),
     "duration_s = 0"),
    ("straight duration <0", _call(vm.vehicle_manoeuvre, "straight", VEHICLE, DYNAMICS, duration_s=-1.0),
     "duration_s = -1.0"),
    ("straight duration inf", _call(vm.vehicle_manoeuvre, "straight", VEHICLE, DYNAMICS,
                                    duration_s=math.inf), "duration_s = inf"),
    ("lane change speed 0", _call(vm.vehicle_manoeuvre, "lane-change", VEHICLE, DYNAMICS, speed_kmh=0),
     "speed_kmh = 0"),
    ("lane change speed nan", _call(vm.vehicle_manoeuvre, "lane-change", VEHICLE, DYNAMICS,
                                    speed_kmh=math.nan), "speed_kmh = nan"),
    ("wheel radius 0", _call(vm.vehicle_manoeuvre, "straight", VEHICLE, DYNAMICS, wheel_radius_m=0),
     "wheel_radius_m = 0"),
    ("wheel radius <0", _call(vm.vehicle_manoeuvre, "straight", VEHICLE, DYNAMICS, wheel_radius_m=-0.3),
     "wheel_radius_m = -0.3"),
    ("lane_change_path speed 0", _call(vm.lane_change_path, VEHICLE, DYNAMICS, 0), "speed_m_per_s = 0"),
    ("linear_single_track", _call(vm.linear_single_track, None, DYNAMICS), "vehicle = None"),
    ("static_tyre_loads", _call(vm.static_tyre_loads_N, "gt"), "vehicle = 'gt'"),
    # plants
    ("corner params None", _call(cp.make_corner_plant, None), "params = None is not a Corner"),
    ("corner params str", _call(cp.make_corner_plant, "rear"), "params = 'rear' is not a Corner"),
    ("corner step str", _call(cp.make_corner_plant, REAR, time_step_s="1e-3"), "time_step_s = '1e-3'"),
    ("corner step None", _call(cp.make_corner_plant, REAR, time_step_s=None), "time_step_s = None"),
    ("render_sdf drive", _call(cp.render_sdf, REAR, link_drive="servo"), "link_drive = 'servo'"),
    ("full car step 0", _call(fcp.make_full_car_plant, time_step_s=0), "time_step_s = 0"),
    ("full car step <0", _call(fcp.make_full_car_plant, time_step_s=-1e-3), "time_step_s = -0.001"),
    ("full car step big", _call(fcp.make_full_car_plant, time_step_s=0.1),
     "time_step_s = 0.1 is outside the allowed range (0, 0.005]"),
    ("full car step nan", _call(fcp.make_full_car_plant, time_step_s=math.nan), "time_step_s = nan"),
    ("full car step str", _call(fcp.make_full_car_plant, time_step_s="1e-3"), "time_step_s = '1e-3'"),
    ("full car vehicle", _call(fcp.make_full_car_plant, "gt"), "vehicle = 'gt' is not a Vehicle"),
    ("full car front", _call(fcp.make_full_car_plant, front="front"), "front = 'front' is not a Corner"),
    ("full car payload str", _call(fcp.make_full_car_plant, payload_kg="5"), "payload_kg = '5'"),
    ("vehicle plant step 0", _call(vp.make_vehicle_plant, time_step_s=0), "time_step_s = 0"),
    # configs (checked when made, in __post_init__, and again by validate())
    ("RoadConfig seed float", _call(dqc.RoadConfig, seed=1.5), "seed = 1.5"),
    ("RoadConfig seed bool", _call(dqc.RoadConfig, seed=True), "seed = True"),
    ("RoadConfig duration str", _call(dqc.RoadConfig, duration_s="5"), "duration_s = '5'"),
    ("RoadConfig duration None", _call(dqc.RoadConfig, duration_s=None), "duration_s = None"),
    ("RoadConfig sine 0 Hz", _call(dqc.RoadConfig, kind="sine", sine_frequency_hz=0),
     "sine_frequency_hz = 0"),
    ("RoadConfig bump speed 0", _call(dqc.RoadConfig, kind="bump", bump_speed_m_per_s=0),
     "bump_speed_m_per_s = 0"),
    ("QuarterCarConfig road", _call(dqc.QuarterCarConfig, road="sine"), "road = 'sine' is not a RoadConfig"),
    ("QuarterCarConfig damper", _call(dqc.QuarterCarConfig, damper_model="magic"), "damper_model = 'magic'"),
    ("QuarterCarConfig corner", _call(dqc.QuarterCarConfig, corner="middle"), "corner = 'middle'"),
    ("QuarterCarConfig payload", _call(dqc.QuarterCarConfig, payload_kg="5"), "payload_kg = '5'"),
    ("QuarterCarParams.load", _call(dqc.QuarterCarParams.load, None), "config = None"),
    ("FullCarRoadConfig seed <0", _call(dfc.FullCarRoadConfig, seed=-1), "seed = -1"),
    ("FullCarRoadConfig seed float", _call(dfc.FullCarRoadConfig, seed=1.5), "seed = 1.5"),
    ("FullCarRoadConfig speed str", _call(dfc.FullCarRoadConfig, speed_kmh="100"), "speed_kmh = '100'"),
    ("FullCarRoadConfig bump speed 0", _call(dfc.FullCarRoadConfig, kind="bump-left", bump_speed_kmh=0),
     "bump_speed_kmh = 0"),
    ("FullCarRoadConfig bump 0 s", _call(dfc.FullCarRoadConfig, kind="bump-left", bump_duration_s=0),
     "bump_duration_s = 0"),
    ("FullCarRoadConfig bump inf s", _call(dfc.FullCarRoadConfig, kind="bump-left",
                                           bump_duration_s=math.inf), "bump_duration_s = inf"),
    ("FullCarRoadConfig bump width 0", _call(dfc.FullCarRoadConfig, kind="bump-left", bump_width_m=0),
     "bump_width_m = 0"),
    ("FullCarConfig road", _call(dfc.FullCarConfig, road="A"), "road = 'A' is not a FullCarRoadConfig"),
    ("FullCarConfig damper", _call(dfc.FullCarConfig, damper_model="magic"), "damper_model = 'magic'"),
    ("FullCarConfig faults", _call(dfc.FullCarConfig, scheme="f-savgs", faults=JAM), "faults = Fault("),
    ("FullCarConfig a_y str", _call(dfc.FullCarConfig, road=dfc.FullCarRoadConfig(kind="flat"),
                                    manoeuvre="step-steer", lateral_acceleration_m_per_s2="x"),
     "lateral_acceleration_m_per_s2 = 'x'"),
    ("FullCarConfig supervise", _call(dfc.FullCarConfig, supervise="yes"), "supervise = 'yes'"),
    ("VehicleConfig lane speed 0", _call(dveh.VehicleConfig, road=dfc.FullCarRoadConfig(kind="flat"),
                                         manoeuvre="lane-change", lane_change_speed_kmh=0),
     "lane_change_speed_kmh = 0"),
    ("FullCarParams.load None", _call(dfc.FullCarParams.load, None), "config = None"),
    ("FullCarParams.load loop", _call(dfc.FullCarParams.load, dfc.FullCarConfig(), loop_closure="rope"),
     "loop_closure = 'rope'"),
    # builders
    ("quarter car config None", _call(dqc.make_quarter_car_diagram, None, None), "config = None"),
    ("quarter car prepared None", _call(dqc.make_quarter_car_diagram, dqc.QuarterCarConfig(), None),
     "prepared = None is not a Prepared"),
    ("quarter car prepared str", _call(dqc.make_quarter_car_diagram, dqc.QuarterCarConfig(), "x"),
     "prepared = 'x'"),
    ("full car config None", _call(dfc.make_full_car_diagram, None, None), "config = None"),
    ("full car prepared None", _call(dfc.make_full_car_diagram, dfc.FullCarConfig(), None),
     "prepared = None is not a Prepared"),
    ("full car quarter config", _call(dfc.make_full_car_diagram, dqc.QuarterCarConfig(), None),
     "is not a FullCarConfig"),
    ("vehicle prepared None", _call(dveh.make_vehicle_diagram, dveh.VehicleConfig(), None),
     "prepared = None is not a Prepared"),
    ("inner rig lengths", _call(dil.make_inner_loop_rig, REAR, load_actuator(), load_inner_loop("chapter4"),
                                [0.0, 1.0, 2.0], [0.0, 1.0]), "reference_rad has 2 samples"),
    ("inner rig order", _call(dil.make_inner_loop_rig, REAR, load_actuator(), load_inner_loop("chapter4"),
                              [1.0, 0.0], [1.5, 1.5]), "reference_time_s must be strictly increasing"),
    ("inner rig params", _call(dil.make_inner_loop_rig, "rear", load_actuator(), load_inner_loop("chapter4"),
                               [0.0, 1.0], [1.5, 1.5]), "params = 'rear'"),
    ("road_output_ports", _call(drig.road_output_ports, None, 1), "system = None is not a Drake System"),
    # studies
    ("case_config duration 0", _call(sqc.case_config, "passive", "sine", duration_s=0),
     "duration_s = 0 is outside the allowed range [0.5, 600]"),
    ("simulate_quarter_car None", _call(sqc.simulate_quarter_car, None, None), "config = None"),
    ("simulate_full_car None", _call(sfc.simulate_full_car, None, None), "config = None"),
    ("simulate_full_car prepared", _call(sfc.simulate_full_car, dfc.FullCarConfig(), None),
     "prepared = None"),
    ("sweep schemes str", _call(ssw.sweep_configs, "f-savgs", "A", [0], [100.0], 200.0),
     "schemes = 'f-savgs' is not a list"),
    ("sweep seeds int", _call(ssw.sweep_configs, ["f-savgs"], "A", 0, [100.0], 200.0),
     "seeds = 0 is not a list"),
    ("sweep seeds <0", _call(ssw.sweep_configs, ["f-savgs"], "A", [-1], [100.0], 200.0), "seed = -1"),
    ("sweep seeds empty", _call(ssw.sweep_configs, ["f-savgs"], "A", [], [100.0], 200.0),
     "seeds = [] is empty"),
    ("sweep configs None", _call(ssw.sweep, None), "configs = None is not a list"),
    ("sweep configs int", _call(ssw.sweep, [1]), "configs = 1"),
]


@pytest.mark.parametrize("call, needle", [b[1:] for b in BAD], ids=[b[0] for b in BAD])
def test_a_bad_argument_is_refused_in_one_line_naming_it(call, needle):
    with pytest.raises(ParameterError) as err:
        call()
    message = str(err.value)
    assert needle in message
    assert "\n" not in message
    assert isinstance(err.value, ValueError)


def test_a_wrong_type_is_a_type_error_too():
    with pytest.raises(TypeError, match="time_step_s = '1e-3' is not a number"):
        cp.make_corner_plant(REAR, time_step_s="1e-3")
    with pytest.raises(ParameterTypeError):
        rs.knots(None)


PLANT_OPTIONS = [dict(time_step_s=0), dict(time_step_s=-1e-3), dict(time_step_s=math.nan),
                 dict(time_step_s=math.inf), dict(time_step_s=0.1), dict(time_step_s="1e-3"),
                 dict(time_step_s=None), dict(link_drive="servo"), dict(damper_model="magic"),
                 dict(loop_closure="rope")]


@pytest.mark.parametrize("options", PLANT_OPTIONS, ids=[repr(o) for o in PLANT_OPTIONS])
def test_the_full_car_plant_refuses_what_the_corner_plant_refuses(options):
    with pytest.raises(ParameterError) as corner:
        cp.make_corner_plant(REAR, **options)
    with pytest.raises(ParameterError) as car:
        fcp.make_full_car_plant(**options)
    assert type(car.value) is type(corner.value)
    assert str(car.value) == str(corner.value)
    if "loop_closure" not in options:  # the vehicle's plant starts as the full car's
        with pytest.raises(ParameterError) as vehicle:
            vp.make_vehicle_plant(**options)
        assert str(vehicle.value) == str(corner.value)
