"""Quarter-car schemes of chapter 4: passive and QA-SAVGS (seed Fig 4.1), any road or load source.

.. pydrake_system::

    name: QuarterCar
    input_ports: (none: the road or force source is inside)
    output_ports:
    - (logged: sprung acceleration, tyre and suspension deflection, link angle, road height,
       external force, and for QA-SAVGS every actuator signal)

``passive``: the corner with its link locked at the trim angle by the ideal velocity drive at zero
rate (a 2000 N m s/rad implicit lock holding the trim torque): the conventional suspension with the
link as a rigid bracket. ``qa-savgs``: the same corner driven by the PMSM actuator and the inner
position loop, whose reference is the integrated, saturated output of the H-infinity controller
(sprung acceleration and suspension deflection fed back). Both share the plant, the damper model,
the road and the logging; only the link drive differs.
"""

import dataclasses as dc
import functools
import math

from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import ConstantVectorSource, LogVectorOutput
from savgs_drake.systems.actuated_corner import make_actuated_corner, start_at_trim
from savgs_drake.systems.corner_plant import make_corner_plant
from savgs_drake.systems.hinf_controller import make_hinf_link_reference
from savgs_drake.systems.road_sources import (
    ProfileForce,
    ProfileRoad,
    SineForce,
    SineRoad,
    SmoothedBump,
    random_force_profile,
    random_road_profile,
)

from savgs_drake.monitor import add_actuator_logging
from savgs_drake.params import load_actuator, load_corner, load_inner_loop

SCHEMES = ("passive", "qa-savgs")
ROADS = ("sine", "bump", "random", "force-sine", "force-random")
PLANT_SIGNALS = ("sprung_acceleration_m_per_s2", "tyre_deflection_m", "suspension_deflection_m",
                 "link_angle_rad", "tyre_force_N", "strut_force_N", "strut_rate_m_per_s",
                 "damper_force_N")


@dc.dataclass
class RoadConfig:
    """A road or load case. Defaults are the chapter-4 cases (seed 4.4.1)."""

    kind: str = "random"
    seed: int = 0
    duration_s: float = 10.0
    sine_amplitude_m: float = 0.01
    sine_frequency_hz: float = 2.0
    bump_height_m: float = 0.05
    bump_width_m: float = 2.0
    bump_speed_m_per_s: float = 5.56
    force_amplitude_N: float = 2132.0
    force_frequency_hz: float = 2.8
    start_s: float = 0.5
    """Bump and force-sine start time (the run begins at the trim)."""

    def validate(self):
        if self.kind not in ROADS:
            raise ValueError(f"road = {self.kind!r} is not one of {list(ROADS)}")
        if not 0.5 <= self.duration_s <= 600.0:
            raise ValueError(f"duration_s = {self.duration_s!r} is outside the allowed range [0.5, 600]")
        if not 0 <= self.seed < 2**32:
            raise ValueError(f"seed = {self.seed!r} is outside the allowed range [0, 2^32)")
        return self


@dc.dataclass
class QuarterCarConfig:
    scheme: str = "qa-savgs"
    road: RoadConfig = dc.field(default_factory=RoadConfig)
    corner: str = "rear"
    damper_model: str = "nonlinear"
    inner_profile: str = "chapter4"
    hinf_weights: str = ""
    """YAML of the H-infinity weights ('' = systems/models/hinf_quarter_car.yaml)."""

    def validate(self):
        if self.scheme not in SCHEMES:
            raise ValueError(f"scheme = {self.scheme!r} is not one of {list(SCHEMES)}")
        self.road.validate()
        return self


@dc.dataclass
class QuarterCarHandles:
    config: QuarterCarConfig
    loggers: dict
    corner: object
    actuated: object = None
    design: object = None
    holding: object = None

    def start(self, context):
        """Put ``context`` at the 90 deg trim (both schemes)."""
        params = self.corner.params
        if self.actuated is not None:
            return start_at_trim(self.actuated, context, params.link.trim_angle_deg)
        from savgs_drake.trim import trim

        res = trim(params, params.link.trim_angle_deg, link_drive="velocity",
                   damper_model=self.corner.damper_model)
        plant = self.corner.plant
        plant.SetPositionsAndVelocities(plant.GetMyMutableContextFromRoot(context), res.state)
        src = self.holding
        src.get_mutable_source_value(src.GetMyMutableContextFromRoot(context)).SetAtIndex(
            0, res.link_torque_Nm)
        return res


@functools.cache
def quarter_car_design(corner: str = "rear", weights: str = ""):
    """The H-infinity design on our linearisation of ``corner`` at 90 deg with the weights file
    ``weights`` ('' = default), cached per process. The linearised damper is the nonlinear
    damper's equivalent on the chapter-4 road (:func:`design_damper_Ns_per_m`)."""
    from savgs_drake.hinf import design_quarter_car, load_weights

    return design_quarter_car(design_linearisation(corner), load_weights(weights or None))


@functools.cache
def design_linearisation(corner: str = "rear"):
    """The chapter-4 synthesis plant: our linearisation of :func:`design_corner` at 90 deg, cached
    per process (the design, the weight sweep and the H2 bound share it)."""
    from savgs_drake.linearise import linearise

    return linearise(design_corner(corner), 90.0)


@functools.cache
def design_damper_Ns_per_m(corner: str = "rear") -> float:
    """The damper coefficient of the chapter-4 synthesis plant: the equivalent coefficient
    -E[F v] / E[v^2] of the nonlinear passive corner on the chapter-4 random road, measured on a
    60 s record of its own seed (:func:`savgs_drake.damper_calibration.quarter_car_road_equivalent`);
    cached per process."""
    from savgs_drake.damper_calibration import quarter_car_road_equivalent

    return quarter_car_road_equivalent(corner)


def design_corner(corner: str = "rear"):
    """The corner parameters linearised for the chapter-4 design (damper: the road equivalent)."""
    from savgs_drake.damper_calibration import with_damper_coefficient

    return with_damper_coefficient(load_corner(corner), design_damper_Ns_per_m(corner))


def _add_sources(builder, road: RoadConfig):
    """Road height/rate and force sources for the case; returns the three output ports."""
    zero = ConstantVectorSource([0.0])
    if road.kind == "sine":
        src = builder.AddNamedSystem("road", SineRoad(road.sine_amplitude_m, road.sine_frequency_hz))
    elif road.kind == "bump":
        src = builder.AddNamedSystem("road", SmoothedBump(road.bump_height_m, road.bump_width_m,
                                                          road.bump_speed_m_per_s, road.start_s))
    elif road.kind == "random":
        t, z = random_road_profile(road.seed, road.duration_s)
        src = builder.AddNamedSystem("road", ProfileRoad(t, z))
    else:
        src = None
    if src is not None:
        height, rate = src.GetOutputPort("road_height_m"), src.GetOutputPort("road_height_rate_m_per_s")
        force = builder.AddNamedSystem("no_force", zero).get_output_port()
    else:
        flat = builder.AddNamedSystem("flat_road", zero)
        still = builder.AddNamedSystem("still_road", ConstantVectorSource([0.0]))
        height, rate = flat.get_output_port(), still.get_output_port()
        if road.kind == "force-sine":
            f = builder.AddNamedSystem("force", SineForce(road.force_amplitude_N,
                                                          road.force_frequency_hz, road.start_s))
        else:
            t, fz = random_force_profile(road.seed, road.duration_s)
            f = builder.AddNamedSystem("force", ProfileForce(t, fz))
        force = f.GetOutputPort("external_force_N")
    return height, rate, force


def make_quarter_car_diagram(config: QuarterCarConfig, *, design=None):
    """Build the scheme of ``config``. Returns ``(diagram, handles)``; call
    ``handles.start(context)`` before simulating (trim at 90 deg)."""
    config.validate()
    params = load_corner(config.corner)
    builder = DiagramBuilder()
    height, rate, force = _add_sources(builder, config.road)
    handles = None
    if config.scheme == "passive":
        corner, ch = make_corner_plant(params, link_drive="velocity",
                                       damper_model=config.damper_model)
        builder.AddSystem(corner)
        lock = builder.AddNamedSystem("link_lock", ConstantVectorSource([0.0]))
        builder.Connect(lock.get_output_port(), corner.GetInputPort("link_rate_rad_per_s"))
        handles = QuarterCarHandles(config, {}, ch, holding=ch.holding_torque_source)
    else:
        inner = load_inner_loop(config.inner_profile)
        corner, ah = make_actuated_corner(params, load_actuator(), inner,
                                          damper_model=config.damper_model)
        builder.AddSystem(corner)
        design = design or quarter_car_design(config.corner, config.hinf_weights)
        trim_outputs = [0.0, trim_suspension_deflection(params, config.damper_model)]
        ref = builder.AddSystem(make_hinf_link_reference(
            design.K, time_step_s=ah.corner.time_step_s, trim_outputs=trim_outputs,
            trim_angle_rad=math.radians(params.link.trim_angle_deg),
            angle_min_rad=math.radians(inner.limits.angle_min_deg),
            angle_max_rad=math.radians(inner.limits.angle_max_deg),
            washout_hz=design.weights.link_washout_hz))
        for name in ("sprung_acceleration_m_per_s2", "suspension_deflection_m"):
            builder.Connect(corner.GetOutputPort(name), ref.GetInputPort(name))
        builder.Connect(ref.GetOutputPort("link_angle_reference_rad"),
                        corner.GetInputPort("link_angle_reference_rad"))
        handles = QuarterCarHandles(config, {}, ah.corner, actuated=ah, design=design)
        handles.loggers.update(add_actuator_logging(builder, corner))
    builder.Connect(height, corner.GetInputPort("road_height_m"))
    builder.Connect(rate, corner.GetInputPort("road_height_rate_m_per_s"))
    builder.Connect(force, corner.GetInputPort("external_force_N"))
    for name in PLANT_SIGNALS:
        if name not in handles.loggers:
            handles.loggers[name] = LogVectorOutput(corner.GetOutputPort(name), builder)
    handles.loggers["road_height_m"] = LogVectorOutput(height, builder)
    handles.loggers["external_force_N"] = LogVectorOutput(force, builder)
    diagram = builder.Build()
    diagram.set_name(f"quarter_car_{config.scheme}")
    return diagram, handles


def trim_suspension_deflection(params, damper_model):
    """Suspension deflection at the 90 deg trim (m)."""
    from savgs_drake.trim import trim

    tr = trim(params, params.link.trim_angle_deg, link_drive="torque", damper_model=damper_model)
    return float(tr.diagram.GetOutputPort("suspension_deflection_m").Eval(tr.context)[0])

