"""Full-car schemes: passive, Q1-SAVGS (seed 4.4.2 method 1) and F-SAVGS (seed 5.2-5.3).

.. pydrake_system::

    name: FullCar
    input_ports: (none: the road is inside)
    output_ports: (logged) per corner sprung acceleration, tyre and suspension deflection, link
                  angle; heave, pitch and roll accelerations; for SAVGS schemes each actuator's
                  torque, speed and electrical power

``passive``: every link locked at 90 deg by the ideal velocity drive. ``q1-savgs``: each corner
driven through its PMSM actuator and inner position loop, whose reference is the integrated output
of that axle's quarter-car H-infinity controller (the chapter-4 design repeated on our front and
rear corner linearisations), fed by that corner's sprung acceleration and suspension deflection.
``f-savgs``: one full-car H-infinity controller (our FCL, seed 5.3.2 weights) from the four
suspension deflections and the heave, pitch and roll accelerations to the four link rates,
integrated into the four references.
Roads: ISO 8608 classes A..H (independent left and right tracks, the rear wheels see the front
profile delayed by wheelbase / V) or ``bump-left``, the smoothed bump under the left wheels only.
"""

import dataclasses as dc
import functools
import math

import numpy as np
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import ConstantVectorSource, LogVectorOutput
from savgs_drake.diagrams.quarter_car import quarter_car_design
from savgs_drake.systems.full_car_plant import CORNERS, make_full_car_plant
from savgs_drake.systems.hinf_controller import make_hinf_link_reference
from savgs_drake.systems.link_position_controller import LinkPositionController
from savgs_drake.systems.pmsm_actuator import PmsmActuator
from savgs_drake.systems.road_sources import ProfileRoad, SmoothedBump, delayed, iso8608_tracks

from savgs_drake.params import load_actuator, load_inner_loop

FULL_SCHEMES = ("passive", "q1-savgs", "f-savgs")
FULL_ROADS = tuple("ABCDEFGH") + ("bump-left",)
CORNER_SIGNALS = ("sprung_acceleration_m_per_s2", "tyre_deflection_m", "suspension_deflection_m",
                  "link_angle_rad", "strut_rate_m_per_s", "damper_force_N")
BODY_SIGNALS = ("heave_acceleration_m_per_s2", "pitch_acceleration_rad_per_s2",
                "roll_acceleration_rad_per_s2")


@dc.dataclass
class FullCarRoadConfig:
    kind: str = "A"
    seed: int = 0
    speed_kmh: float = 100.0
    length_m: float = 1000.0
    bump_height_m: float = 0.05
    bump_width_m: float = 2.0
    bump_speed_kmh: float = 20.0
    bump_duration_s: float = 4.0
    start_s: float = 0.5

    def validate(self):
        if self.kind not in FULL_ROADS:
            raise ValueError(f"road = {self.kind!r} is not one of {list(FULL_ROADS)}")
        if not 1.0 <= self.speed_kmh <= 300.0:
            raise ValueError(f"speed_kmh = {self.speed_kmh!r} is outside the allowed range [1, 300]")
        if not 10.0 <= self.length_m <= 1e5:
            raise ValueError(f"length_m = {self.length_m!r} is outside the allowed range [10, 100000]")
        return self

    @property
    def duration_s(self):
        if self.kind == "bump-left":
            return self.bump_duration_s
        return self.length_m / (self.speed_kmh / 3.6)


@dc.dataclass
class FullCarConfig:
    scheme: str = "passive"
    road: FullCarRoadConfig = dc.field(default_factory=FullCarRoadConfig)
    damper_model: str = "nonlinear"
    inner_profile: str = "full_car"
    hinf_weights: str = ""
    """F-SAVGS weights YAML ('' = systems/models/hinf_full_car.yaml)."""

    def validate(self):
        if self.scheme not in FULL_SCHEMES:
            raise ValueError(f"scheme = {self.scheme!r} is not one of {list(FULL_SCHEMES)}")
        self.road.validate()
        return self


@dc.dataclass
class FullCarDiagramHandles:
    config: FullCarConfig
    car: object
    car_handles: object
    loggers: dict
    controllers: dict = dc.field(default_factory=dict)
    design: object = None
    trim: object = None
    """The 90 deg trim (a FullCarTrim) computed when the diagram was built."""

    def start(self, context):
        """Put ``context`` at the 90 deg trim of the full car."""
        drive = "velocity" if self.config.scheme == "passive" else "torque"
        tr = self.trim
        plant = self.car_handles.plant
        plant.SetPositionsAndVelocities(plant.GetMyMutableContextFromRoot(context), tr.state)
        for c in CORNERS:
            if drive == "velocity":
                src = self.car_handles.holding_torque_sources[c]
                src.get_mutable_source_value(src.GetMyMutableContextFromRoot(context)).SetAtIndex(
                    0, tr.link_torque_Nm[c])
            else:
                ctrl = self.controllers[c]
                ctrl.set_holding_torque(ctrl.GetMyMutableContextFromRoot(context),
                                        tr.link_torque_Nm[c])
        return tr


def _add_road(builder, car, road: FullCarRoadConfig, wheelbase_m: float, loggers: dict):
    if road.kind == "bump-left":
        v = road.bump_speed_kmh / 3.6
        sources = {"front_left": SmoothedBump(road.bump_height_m, road.bump_width_m, v, road.start_s),
                   "rear_left": SmoothedBump(road.bump_height_m, road.bump_width_m, v,
                                             road.start_s + wheelbase_m / v)}
    else:
        v = road.speed_kmh / 3.6
        x, left, right = iso8608_tracks(road.kind, road.length_m + 1.0, road.seed)
        t = np.arange(0.0, road.duration_s + 1e-9, 1e-3)
        sources = {}
        for c in CORNERS:
            track = np.interp(v * t, x, left if c.endswith("left") else right)
            # Both tracks start at zero height under the front wheels; the rear wheels reach them a
            # wheelbase later and stand on the flat road (zero, the trim's) until then.
            if c.startswith("rear"):
                track = delayed(t, track, wheelbase_m / v)
            sources[c] = ProfileRoad(t, track)
    for c in CORNERS:
        if c in sources:
            src = builder.AddNamedSystem(f"{c}_road", sources[c])
            h, r = src.GetOutputPort("road_height_m"), src.GetOutputPort("road_height_rate_m_per_s")
        else:
            h = builder.AddNamedSystem(f"{c}_flat", ConstantVectorSource([0.0])).get_output_port()
            r = builder.AddNamedSystem(f"{c}_still", ConstantVectorSource([0.0])).get_output_port()
        builder.Connect(h, car.GetInputPort(f"{c}_road_height_m"))
        builder.Connect(r, car.GetInputPort(f"{c}_road_height_rate_m_per_s"))
        loggers[f"{c}_road_height_m"] = LogVectorOutput(h, builder)


def make_full_car_diagram(config: FullCarConfig, *, front=None, rear=None):
    """Build the scheme of ``config``. Returns ``(diagram, handles)``; call
    ``handles.start(context)`` before simulating (trim at 90 deg). ``front``, ``rear``: corner
    parameters (:class:`savgs_drake.params.Corner`) instead of the packaged ones."""
    config.validate()
    builder = DiagramBuilder()
    drive = "velocity" if config.scheme == "passive" else "torque"
    car, ch = make_full_car_plant(link_drive=drive, damper_model=config.damper_model,
                                  front=front, rear=rear)
    builder.AddSystem(car)
    from savgs_drake.full_car import trim_full_car

    handles = FullCarDiagramHandles(config, car, ch, {}, trim=trim_full_car(
        90.0, link_drive=drive, damper_model=config.damper_model, front=front, rear=rear))
    _add_road(builder, car, config.road, ch.vehicle.wheelbase_m, handles.loggers)
    for name in ("pitch_torque_Nm", "roll_torque_Nm", "longitudinal_acceleration_m_per_s2",
                 "lateral_acceleration_m_per_s2"):
        zero = builder.AddNamedSystem(f"{name}_source", ConstantVectorSource([0.0]))
        builder.Connect(zero.get_output_port(), car.GetInputPort(name))
    if config.scheme == "passive":
        for c in CORNERS:
            lock = builder.AddNamedSystem(f"{c}_link_lock", ConstantVectorSource([0.0]))
            builder.Connect(lock.get_output_port(), car.GetInputPort(f"{c}_link_rate_rad_per_s"))
    elif config.scheme == "q1-savgs":
        _add_q1_savgs(builder, car, ch, config, handles)
    else:
        _add_f_savgs(builder, car, ch, config, handles)
    for c in CORNERS:
        for s in CORNER_SIGNALS:
            handles.loggers[f"{c}_{s}"] = LogVectorOutput(car.GetOutputPort(f"{c}_{s}"), builder)
    for s in BODY_SIGNALS:
        handles.loggers[s] = LogVectorOutput(car.GetOutputPort(s), builder)
    diagram = builder.Build()
    diagram.set_name(f"full_car_{config.scheme}")
    return diagram, handles


@functools.cache
def full_car_design(weights: str = ""):
    """The F-SAVGS design on our FCL (road-height form) at 90 deg, cached per process."""
    from savgs_drake.full_car import linearise_full_car
    from savgs_drake.hinf_full_car import design_full_car, load_full_car_weights

    return design_full_car(linearise_full_car(90.0, road_input="height"),
                           load_full_car_weights(weights or None))


def _add_inner_loops(builder, car, ch, config, handles):
    """Per corner: PMSM actuator and inner position loop; returns the controllers by corner."""
    actuator = load_actuator()
    inner = load_inner_loop(config.inner_profile)
    for c in CORNERS:
        params = ch.corner_params[c.split("_")[0]]
        ctrl = builder.AddNamedSystem(f"{c}_link_position_controller", LinkPositionController(
            inner, actuator, params.link.inertia_kg_m2, ch.time_step_s))
        act = builder.AddNamedSystem(f"{c}_pmsm_actuator", PmsmActuator(actuator))
        builder.Connect(car.GetOutputPort(f"{c}_link_angle_rad"), ctrl.GetInputPort("link_angle_rad"))
        builder.Connect(car.GetOutputPort(f"{c}_link_speed_rad_per_s"),
                        ctrl.GetInputPort("link_speed_rad_per_s"))
        builder.Connect(car.GetOutputPort(f"{c}_link_speed_rad_per_s"),
                        act.GetInputPort("link_speed_rad_per_s"))
        builder.Connect(ctrl.GetOutputPort("current_command_A"), act.GetInputPort("current_command_A"))
        builder.Connect(act.GetOutputPort("link_torque_Nm"), car.GetInputPort(f"{c}_link_torque_Nm"))
        handles.controllers[c] = ctrl
        for name in ("link_torque_Nm", "electrical_power_W", "phase_current_A", "q_current_A",
                     "voltage_V"):
            handles.loggers[f"{c}_{name}"] = LogVectorOutput(act.GetOutputPort(name), builder)
        handles.loggers[f"{c}_link_speed_rad_per_s"] = LogVectorOutput(
            car.GetOutputPort(f"{c}_link_speed_rad_per_s"), builder)
    return inner


def _add_q1_savgs(builder, car, ch, config, handles):
    inner = _add_inner_loops(builder, car, ch, config, handles)
    tr = handles.trim
    for c in CORNERS:
        design = quarter_car_design(c.split("_")[0])
        susp0 = float(tr.diagram.GetOutputPort(f"{c}_suspension_deflection_m").Eval(tr.context)[0])
        ref = builder.AddNamedSystem(f"{c}_hinf", make_hinf_link_reference(
            design.K, time_step_s=ch.time_step_s, trim_outputs=[0.0, susp0],
            trim_angle_rad=math.radians(90.0), angle_min_rad=math.radians(inner.limits.angle_min_deg),
            angle_max_rad=math.radians(inner.limits.angle_max_deg),
            washout_hz=design.weights.link_washout_hz))
        for name in ("sprung_acceleration_m_per_s2", "suspension_deflection_m"):
            builder.Connect(car.GetOutputPort(f"{c}_{name}"), ref.GetInputPort(name))
        builder.Connect(ref.GetOutputPort("link_angle_reference_rad"),
                        handles.controllers[c].GetInputPort("link_angle_reference_rad"))


F_MEASUREMENTS = [f"{c}_suspension_deflection_m" for c in CORNERS] + [
    "heave_acceleration_m_per_s2", "pitch_acceleration_rad_per_s2", "roll_acceleration_rad_per_s2"]


def _add_f_savgs(builder, car, ch, config, handles):
    inner = _add_inner_loops(builder, car, ch, config, handles)
    tr = handles.trim
    trim = [float(tr.diagram.GetOutputPort(n).Eval(tr.context)[0]) if "suspension" in n else 0.0
            for n in F_MEASUREMENTS]
    design = full_car_design(config.hinf_weights)
    handles.design = design
    ref = builder.AddNamedSystem("f_savgs_hinf", make_hinf_link_reference(
        design.K, time_step_s=ch.time_step_s, trim_outputs=trim, trim_angle_rad=math.radians(90.0),
        angle_min_rad=math.radians(inner.limits.angle_min_deg),
        angle_max_rad=math.radians(inner.limits.angle_max_deg),
        washout_hz=design.weights.link_washout_hz, input_names=F_MEASUREMENTS,
        output_names=[f"{c}_link_angle_reference_rad" for c in CORNERS]))
    for name in F_MEASUREMENTS:
        builder.Connect(car.GetOutputPort(name), ref.GetInputPort(name))
    for c in CORNERS:
        builder.Connect(ref.GetOutputPort(f"{c}_link_angle_reference_rad"),
                        handles.controllers[c].GetInputPort("link_angle_reference_rad"))
