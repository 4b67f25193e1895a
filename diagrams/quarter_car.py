"""The quarter car's builder (seed Fig 4.1): one corner, its road or load source, its logs, around
any scheme that fits it.

.. pydrake_system::

    name: QuarterCar
    input_ports:
    - (road="exported" only) road_height_m
    - (road="exported" only) road_height_rate_m_per_s
    - (road="exported" only) external_force_N
    output_ports:
    - (logged: sprung acceleration, tyre and suspension deflection, link angle, road height,
       external force, and for an actuated scheme every actuator signal)

The scheme is looked up by name in the registry (:mod:`savgs_drake.diagrams.schemes`): ``passive``
holds the link at its trim angle with the plant's ideal velocity drive; an actuated scheme such as
``qa-savgs`` gets the corner with its PMSM actuator and inner position loop
(:func:`make_actuated_corner`) and returns the inner loop's link-angle reference. Every scheme
shares the plant, the damper model, the road and the logging; only the link drive differs. """

import dataclasses as dc
import math

from pydrake.systems.framework import DiagramBuilder
from savgs_drake.diagrams import schemes
from savgs_drake.diagrams._viewer import add_visualizer
from savgs_drake.diagrams.rig import (
    Prepared,
    Rig,
    check_road_system,
    connect_references,
    export_inputs,
    road_output_ports,
)
from savgs_drake.systems.actuated_corner import make_actuated_corner, start_at_trim
from savgs_drake.systems.corner_plant import make_corner_plant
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
from savgs_drake.systems.suspension_forces import DAMPER_MODELS

from savgs_drake import validate as check
from savgs_drake.analysis.monitor import LOGGED, LogBook
from savgs_drake.params import (
    Actuator,
    Corner,
    InnerLoop,
    ParameterError,
    check_variation,
    load_actuator,
    load_corner,
    load_inner_loop,
    varied_corner,
)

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

    def __post_init__(self):
        self.validate()

    def validate(self):
        check.choice("road", self.kind, ROADS)
        check.number("duration_s", self.duration_s, 0.5, 600.0)
        check.seed("seed", self.seed)
        check.number("sine_amplitude_m", self.sine_amplitude_m)
        check.positive("sine_frequency_hz", self.sine_frequency_hz)
        check.number("bump_height_m", self.bump_height_m)
        check.positive("bump_width_m", self.bump_width_m)
        check.positive("bump_speed_m_per_s", self.bump_speed_m_per_s)
        check.number("force_amplitude_N", self.force_amplitude_N)
        check.positive("force_frequency_hz", self.force_frequency_hz)
        check.non_negative("start_s", self.start_s)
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

    def __post_init__(self):
        self._check_fields()

    def _check_fields(self):
        check.instance("scheme", self.scheme, str, "a scheme name (str)")
        check.instance("road", self.road, RoadConfig, "a RoadConfig")
        check.instance("corner", self.corner, str, "'front', 'rear' or a corner YAML path (str)")
        if self.corner not in ("front", "rear") and not self.corner.lower().endswith((".yaml", ".yml")):
            raise ParameterError(f"corner = {self.corner!r} is not one of ['front', 'rear'] or a "
                                 "corner YAML path")
        check.choice("damper_model", self.damper_model, DAMPER_MODELS)
        check.instance("inner_profile", self.inner_profile, str, "a profile name or YAML path (str)")
        check.instance("hinf_weights", self.hinf_weights, str, "a weights YAML path (str) or ''")
        check.number("damper_scale", self.damper_scale)
        check.number("payload_kg", self.payload_kg)

    def validate(self):
        self._check_fields()
        schemes.get(self.scheme, "quarter")
        self.road.validate()
        check_variation(self.payload_kg, self.damper_scale)
        return self

    def corner_params(self):
        """The simulated corner: the packaged one with the damper scale and the payload."""
        return varied_corner(load_corner(self.corner), damper_scale=self.damper_scale,
                             payload_kg=self.payload_kg)


@dc.dataclass
class QuarterCarParams:
    """The loaded parameters a quarter-car diagram is built from (the builder reads no file):
    :meth:`load` gives the config's corner (damper scale and payload applied), the actuator and the
    inner loop of its profile."""

    corner: Corner
    actuator: Actuator
    inner: InnerLoop

    @classmethod
    def load(cls, config: "QuarterCarConfig") -> "QuarterCarParams":
        check.instance("config", config, QuarterCarConfig)
        config.validate()
        return cls(config.corner_params(), load_actuator(), load_inner_loop(config.inner_profile))


@dc.dataclass
class QuarterCarHandles:
    config: QuarterCarConfig
    loggers: dict
    corner: object
    trim: object
    """The :class:`savgs_drake.analysis.trim.Trim` the diagram starts from."""
    actuated: object = None
    """The actuated corner's handles (an actuated scheme; None when the links are held)."""
    design: object = None
    holding: object = None
    parts: dict = dc.field(default_factory=dict)
    """Named Systems the scheme kept."""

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


def _add_road(builder, config: RoadConfig, road, force):
    """The road height, its rate and the external force: the config's sources, or the caller's
    System ``road`` (height and rate as for :func:`road_output_ports`; its ``external_force_N``
    too if it has one) and ``force`` (its ``external_force_N`` output, or its first), or
    (``road="exported"``) the three as the diagram's input ports."""
    if isinstance(road, str):
        if road != "exported" or force is not None:
            raise ParameterError(f"road = {road!r}: give a Drake System, None or 'exported' (and "
                                 "no force with 'exported')")
        return tuple(export_inputs(builder, ("road_height_m", "road_height_rate_m_per_s",
                                             "external_force_N"), 1))
    if road is None:
        height, rate, own_force = _add_sources(builder, config)
    else:
        src = builder.AddNamedSystem("road", road)
        height, rate = road_output_ports(src, 1)
        own_force = src.GetOutputPort("external_force_N") if src.HasOutputPort("external_force_N") \
            else None
    if force is not None:
        load = builder.AddNamedSystem("load", force)
        own_force = (load.GetOutputPort("external_force_N") if load.HasOutputPort("external_force_N")
                     else load.get_output_port(0))
        if own_force.size() != 1:
            raise ValueError(f"force System output {own_force.get_name()!r} has {own_force.size()} "
                             "rows; the corner takes one external force (N)")
    elif own_force is None:
        t = knots(config.duration_s)
        own_force = builder.AddNamedSystem("force", force_source(t[[0, -1]], [0.0, 0.0])
                                           ).GetOutputPort("external_force_N")
    return height, rate, own_force


def make_quarter_car_diagram(config: QuarterCarConfig, prepared: Prepared, *, road=None, force=None,
                             meshcat=None, open_loop: bool = False):
    """Build ``config``'s scheme on the quarter car and nothing else, from ``prepared``
    (:class:`Prepared`: the :class:`QuarterCarParams`, the corner's trim at its trim angle with the
    config's damper model, the scheme's design;
    :func:`savgs_drake.studies.designs.prepare_quarter_car` makes it). ``road``: None (the config's
    road and force), any Drake System with ``road_height_m`` and ``road_height_rate_m_per_s``
    outputs (or a height and its rate as its first two outputs, e.g. ``Sine``) and optionally
    ``external_force_N``, or ``"exported"`` (the three become the diagram's input ports);
    ``force``: any Drake System whose ``external_force_N`` output (or its first) is the force on
    the sprung mass (N, positive up), in place of the config's.
    ``meshcat``: a ``pydrake.geometry.Meshcat`` to draw the corner on. ``open_loop``: an actuated
    scheme's references and the drive's are exported instead of connected
    (:func:`savgs_drake.diagrams.rig.connect_references`). Returns ``(diagram, handles)``; call
    ``handles.start(context)`` before simulating."""
    check.instance("config", config, QuarterCarConfig)
    config.validate()
    check.instance("prepared", prepared, Prepared, "a Prepared (prepare_quarter_car(config) makes one)")
    check_road_system("road", road, exported=True)
    check_road_system("force", force)
    check.boolean("open_loop", open_loop)
    scheme = schemes.get(config.scheme, "quarter")
    params, trim, design = prepared.params, prepared.trim, prepared.design
    if not isinstance(params, QuarterCarParams):
        raise TypeError(f"prepared.params = {type(params).__name__}: a QuarterCarParams "
                        "(QuarterCarParams.load(config)) is needed")
    corner_params = params.corner
    trim.check_matches(corner_params.name, config.damper_model, corner_params.link.trim_angle_deg)
    scheme.check_design(design)
    builder = DiagramBuilder()
    book = LogBook(builder)
    height, rate, force = _add_road(builder, config.road, road, force)
    if scheme.actuated:
        corner, ah = make_actuated_corner(corner_params, params.actuator, params.inner,
                                          damper_model=config.damper_model)
        builder.AddSystem(corner)
        handles = QuarterCarHandles(config, {}, ah.corner, trim, actuated=ah, design=design)
        rates = None
    else:
        corner, ch = make_corner_plant(corner_params, link_drive="velocity",
                                       damper_model=config.damper_model)
        builder.AddSystem(corner)
        handles = QuarterCarHandles(config, {}, ch, trim, holding=ch.holding_torque_source,
                                    design=design)

        def rates(port):
            builder.Connect(port, corner.GetInputPort("link_rate_rad_per_s"))
    lo, hi = map(math.radians, params.inner.reference_range_deg())
    rig = Rig("quarter", builder, corner, ("corner",), {"corner": corner_params}, trim,
              handles.corner.time_step_s, (lo, hi), params.inner.limits.link_speed_rad_per_s,
              book, handles.parts,
              corner.GetOutputPort, link_rate_inputs=rates,
              trim_angle_deg=corner_params.link.trim_angle_deg)
    references = scheme.wire(rig, design)
    if scheme.actuated:
        connect_references(builder, references, corner.GetInputPort("link_angle_reference_rad"),
                           open_loop=open_loop)
        for name in LOGGED:
            book.add(name, corner.GetOutputPort(name))
    builder.Connect(height, corner.GetInputPort("road_height_m"))
    builder.Connect(rate, corner.GetInputPort("road_height_rate_m_per_s"))
    builder.Connect(force, corner.GetInputPort("external_force_N"))
    for name in PLANT_SIGNALS:
        if name not in book:
            book.add(name, corner.GetOutputPort(name))
    book.add("road_height_m", height)
    book.add("external_force_N", force)
    handles.loggers = book.build()
    if meshcat is not None:
        add_visualizer(builder, corner.GetOutputPort("geometry_query"), meshcat)
    diagram = builder.Build()
    diagram.set_name(f"quarter_car_{config.scheme}")
    return diagram, handles
