"""Quarter-car schemes of chapter 4: passive and QA-SAVGS (seed Fig 4.1), any road or load source.

.. pydrake_system::

    name: QuarterCar
    input_ports: (none: the road or force source is inside)
    output_ports:
    - (logged: sprung acceleration, tyre and suspension deflection, link angle, road height,
       external force, and for QA-SAVGS every actuator signal)

``passive``: the corner with its link held at the trim angle by the ideal velocity drive (a 2000 N
m s/rad implicit servo holding the trim torque, commanded back to the trim angle at 5 Hz,
:func:`link_lock`): the conventional suspension with the link as a rigid bracket. ``qa-savgs``: the
same corner driven by the PMSM actuator and the inner position loop, whose reference is the
integrated, saturated output of the H-infinity controller (sprung acceleration and suspension
deflection fed back). Both share the plant, the damper model, the road and the logging; only the
link drive differs. """

import dataclasses as dc
import math

from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import LogVectorOutput
from savgs_drake.diagrams._viewer import add_visualizer
from savgs_drake.systems.actuated_corner import make_actuated_corner, start_at_trim
from savgs_drake.systems.corner_plant import link_lock, make_corner_plant
from savgs_drake.systems.hinf_controller import make_hinf_link_reference
from savgs_drake.systems.road_sources import (
    force_source,
    knots,
    random_force_profile,
    random_road_profile,
    road_source,
    sine,
    sine_force,
    smoothed_bump,
)

from savgs_drake.analysis.monitor import add_actuator_logging
from savgs_drake.params import (
    ParameterError,
    check_variation,
    load_actuator,
    load_corner,
    load_inner_loop,
    varied_corner,
)

SCHEMES = ("passive", "qa-savgs")
ROADS = ("sine", "bump", "random", "force-sine", "force-random", "flat")
"""``flat``: no road and no force (the trim held; closed-loop linearisation)."""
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
            raise ParameterError(f"road = {self.kind!r} is not one of {list(ROADS)}")
        if not 0.5 <= self.duration_s <= 600.0:
            raise ParameterError(f"duration_s = {self.duration_s!r} is outside the allowed range [0.5, 600]")
        if not 0 <= self.seed < 2**32:
            raise ParameterError(f"seed = {self.seed!r} is outside the allowed range [0, 2^32)")
        return self

    @property
    def min_duration_s(self) -> float:
        """The shortest record this road's metrics can be computed on: the sine's amplitudes fit
        whole periods over the second half (two at least); the bump must have passed under the
        wheel with 0.5 s of response; the force sine needs two periods after its start; random
        roads one second."""
        if self.kind == "sine":
            return 4.0 / self.sine_frequency_hz
        if self.kind == "bump":
            return self.start_s + self.bump_width_m / self.bump_speed_m_per_s + 0.5
        if self.kind == "force-sine":
            return self.start_s + 2.0 / self.force_frequency_hz
        return 1.0 if self.kind in ("random", "force-random") else 0.5

    def check_scored(self):
        """ParameterError unless the record is long enough for this road's metrics (the CLI's
        check; a shorter record still simulates, the figures it cannot give are then None)."""
        if self.duration_s < self.min_duration_s:
            raise ParameterError(f"duration_s = {self.duration_s:g} is too short for the {self.kind} "
                                 f"case: its metrics need at least {self.min_duration_s:.3g} s")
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
    damper_scale: float = 1.0
    """x the simulated corner's damper coefficient (the designs stay the nominal corner's)."""
    payload_kg: float = 0.0
    """Extra sprung mass on the simulated corner, its spring set for the nominal one."""

    def validate(self):
        if self.scheme not in SCHEMES:
            raise ParameterError(f"scheme = {self.scheme!r} is not one of {list(SCHEMES)}")
        self.road.validate()
        check_variation(self.payload_kg, self.damper_scale)
        return self

    def corner_params(self):
        """The simulated corner: the packaged one with the damper scale and the payload."""
        return varied_corner(load_corner(self.corner), damper_scale=self.damper_scale,
                             payload_kg=self.payload_kg)


@dc.dataclass
class QuarterCarHandles:
    config: QuarterCarConfig
    loggers: dict
    corner: object
    trim: object
    """The :class:`savgs_drake.analysis.trim.Trim` the diagram starts from."""
    actuated: object = None
    design: object = None
    holding: object = None

    def start(self, context):
        """Put ``context`` at the trim the diagram was built with (both schemes)."""
        if self.actuated is not None:
            return start_at_trim(self.actuated, context, self.trim)
        plant = self.corner.plant
        plant.SetPositionsAndVelocities(plant.GetMyMutableContextFromRoot(context), self.trim.state)
        src = self.holding
        src.get_mutable_source_value(src.GetMyMutableContextFromRoot(context)).SetAtIndex(
            0, self.trim.link_torque_Nm[self.trim.model])
        return self.trim


def _add_sources(builder, road: RoadConfig):
    """Road height/rate and force sources for the case; returns the three output ports."""
    t = knots(road.duration_s)
    if road.kind == "sine":
        src = road_source(t, *sine(t, road.sine_amplitude_m, road.sine_frequency_hz))
    elif road.kind == "bump":
        src = road_source(t, *smoothed_bump(t, road.bump_height_m, road.bump_width_m,
                                            road.bump_speed_m_per_s, road.start_s))
    elif road.kind == "random":
        src = road_source(*random_road_profile(road.seed, road.duration_s))
    else:
        src = road_source(t[[0, -1]], [0.0, 0.0])
    if road.kind == "force-sine":
        force = force_source(t, *sine_force(t, road.force_amplitude_N, road.force_frequency_hz,
                                            road.start_s))
    elif road.kind == "force-random":
        force = force_source(*random_force_profile(road.seed, road.duration_s))
    else:
        force = force_source(t[[0, -1]], [0.0, 0.0])
    src = builder.AddNamedSystem("road", src)
    force = builder.AddNamedSystem("force", force)
    return (src.GetOutputPort("road_height_m"), src.GetOutputPort("road_height_rate_m_per_s"),
            force.GetOutputPort("external_force_N"))


def make_quarter_car_diagram(config: QuarterCarConfig, *, trim, design=None, meshcat=None):
    """Build the scheme of ``config`` and nothing else. ``trim``: the corner's
    :class:`savgs_drake.analysis.trim.Trim` at the trim angle with the config's damper model; ``design``: the
    H-infinity design (:func:`savgs_drake.studies.designs.quarter_car_design`), required for QA-SAVGS. The
    caller computes both (:func:`savgs_drake.studies.designs.prepare_quarter_car`). ``meshcat``: a
    ``pydrake.geometry.Meshcat`` to draw the corner on (a ``MeshcatVisualizer``, off by default).
    Returns ``(diagram, handles)``; call ``handles.start(context)`` before simulating."""
    config.validate()
    params = config.corner_params()
    trim.check_matches(params.name, config.damper_model, params.link.trim_angle_deg)
    builder = DiagramBuilder()
    height, rate, force = _add_sources(builder, config.road)
    if config.scheme == "passive":
        corner, ch = make_corner_plant(params, link_drive="velocity",
                                       damper_model=config.damper_model)
        builder.AddSystem(corner)
        lock = builder.AddSystem(link_lock([params.link]))
        builder.Connect(corner.GetOutputPort("link_angle_rad"), lock.get_input_port())
        builder.Connect(lock.get_output_port(), corner.GetInputPort("link_rate_rad_per_s"))
        handles = QuarterCarHandles(config, {}, ch, trim, holding=ch.holding_torque_source)
    else:
        if design is None:
            raise ValueError(f"scheme = {config.scheme!r} needs design = an H-infinity design "
                             "(savgs_drake.studies.designs.quarter_car_design)")
        inner = load_inner_loop(config.inner_profile)
        corner, ah = make_actuated_corner(params, load_actuator(), inner,
                                          damper_model=config.damper_model)
        builder.AddSystem(corner)
        ref = builder.AddSystem(make_hinf_link_reference(
            design.K, time_step_s=ah.corner.time_step_s,
            trim_outputs=[0.0, trim.outputs["suspension_deflection_m"]],
            trim_angle_rad=math.radians(params.link.trim_angle_deg),
            angle_min_rad=math.radians(inner.reference_range_deg()[0]),
            angle_max_rad=math.radians(inner.reference_range_deg()[1]),
            washout_hz=design.weights.link_washout_hz))
        for name in ("sprung_acceleration_m_per_s2", "suspension_deflection_m"):
            builder.Connect(corner.GetOutputPort(name), ref.GetInputPort(name))
        builder.Connect(ref.GetOutputPort("link_angle_reference_rad"),
                        corner.GetInputPort("link_angle_reference_rad"))
        handles = QuarterCarHandles(config, {}, ah.corner, trim, actuated=ah, design=design)
        handles.loggers.update(add_actuator_logging(builder, corner))
    builder.Connect(height, corner.GetInputPort("road_height_m"))
    builder.Connect(rate, corner.GetInputPort("road_height_rate_m_per_s"))
    builder.Connect(force, corner.GetInputPort("external_force_N"))
    for name in PLANT_SIGNALS:
        if name not in handles.loggers:
            handles.loggers[name] = LogVectorOutput(corner.GetOutputPort(name), builder)
    handles.loggers["road_height_m"] = LogVectorOutput(height, builder)
    handles.loggers["external_force_N"] = LogVectorOutput(force, builder)
    if meshcat is not None:
        add_visualizer(builder, corner.GetOutputPort("geometry_query"), meshcat)
    diagram = builder.Build()
    diagram.set_name(f"quarter_car_{config.scheme}")
    return diagram, handles
