"""The full car's builder: plant, road, drives, fault supervision and logs, around any scheme.

.. pydrake_system::

    name: FullCar
    input_ports:
    - (road="exported" only) road_height_m (4: FL, FR, RL, RR)
    - (road="exported" only) road_height_rate_m_per_s (4)
    output_ports: (logged) per corner sprung acceleration, tyre and suspension deflection, link
                  angle; heave, pitch and roll accelerations; for SAVGS schemes each actuator's
                  torque, speed and electrical power

The scheme is looked up by name in the registry (:mod:`savgs_drake.diagrams.schemes`, one module
per scheme): passive, Q1-, Q2-, F-, FE-, PID- and FE-PID-SAVGS ship with the package. The builder
adds the car (:func:`make_full_car_plant`: link velocity drives for a scheme that holds its links,
torque inputs for one that drives them), the road, and for an actuated scheme the four PMSM
actuators and inner position loops (one :class:`LinkDrives`) and, with faults, the
:class:`FaultSupervisor` between the scheme's references and the drives; the scheme adds its
controllers. Roads: ISO 8608 classes A..H (independent left and right tracks, the rear wheels see
the front profile delayed by wheelbase / V), ``bump-left``, the smoothed bump under the left wheels
only, or ``flat``, as one 4-wheel ``TrajectorySource``; or the caller's own System (``road=``), or
the road ports exported. A manoeuvre (``FullCarConfig.manoeuvre``, on the flat road) drives the
car's longitudinal and lateral acceleration inputs (:mod:`savgs_drake.systems.manoeuvre_sources`).
The builder only builds: the parameters, the trim and the design come from the caller
(:func:`savgs_drake.studies.designs.prepare_full_car`). """

import dataclasses as dc
import math
import typing

import numpy as np
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import ConstantVectorSource, Demultiplexer, Multiplexer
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
from savgs_drake.systems.corner_plant import DEFAULT_LOOP_CLOSURE, DEFAULT_TIME_STEP_S, LOOP_CLOSURES
from savgs_drake.systems.fault_supervisor import FaultSupervisor
from savgs_drake.systems.full_car_plant import CORNERS, make_full_car_plant
from savgs_drake.systems.link_drives import LinkDrives, split_drive_signals
from savgs_drake.systems.manoeuvre_sources import (
    MANOEUVRES,
    check_lateral_acceleration,
    manoeuvre_profile,
    manoeuvre_source,
)
from savgs_drake.systems.road_sources import (
    delayed,
    iso8608_tracks,
    knots,
    road_source,
    smoothed_bump,
)
from savgs_drake.systems.sensor_loss import SensorLoss
from savgs_drake.systems.single_track import SingleTrackModel
from savgs_drake.systems.suspension_forces import DAMPER_MODELS

from savgs_drake import validate as check
from savgs_drake.analysis.monitor import LogBook
from savgs_drake.faults import Fault, check_fault_times, link_lock_samples
from savgs_drake.params import (
    Actuator,
    Corner,
    InnerLoop,
    ParameterError,
    Vehicle,
    check_variation,
    load_actuator,
    load_corner,
    load_inner_loop,
    load_road_sensor,
    load_single_track,
    load_vehicle,
    varied_corner,
)

ISO_CLASSES = tuple("ABCDEFGH")
FULL_ROADS = ISO_CLASSES + ("bump-left", "flat")
"""ISO 8608 classes, the left bump, or ``flat`` (the trim held; closed-loop linearisation)."""
MIN_ISO_RECORD_S = 1.0
"""The shortest ISO road record scored: the 1.5-2.5 Hz PSD band needs bins 1 Hz apart or closer."""
CORNER_SIGNALS = ("sprung_acceleration_m_per_s2", "tyre_deflection_m", "suspension_deflection_m",
                  "link_angle_rad", "strut_rate_m_per_s", "damper_force_N")
DRIVE_SIGNALS = ("link_torque_Nm", "electrical_power_W", "phase_current_A", "q_current_A",
                 "voltage_V")
BODY_SIGNALS = ("heave_acceleration_m_per_s2", "pitch_acceleration_rad_per_s2",
                "roll_acceleration_rad_per_s2")
POSE_SIGNALS = ("heave_m", "pitch_angle_rad", "roll_angle_rad")
"""The logged body pose (absolute; the trim's is in ``Trim.outputs``)."""
RATE_SIGNALS = ("heave_rate_m_per_s", "pitch_rate_rad_per_s", "roll_rate_rad_per_s")
ROAD_SENSOR_PORTS = ("road_height_ahead_left_m", "road_height_ahead_right_m")
"""The look-ahead road sensor's readings (``road_sensor.yaml``), one per side: not car outputs,
a source the builder adds when a scheme reads them (:func:`road_ahead_profiles`)."""
PORT_ENTRIES = {
    **{f"{c}_{s}": [f"{c}_{s}"] for c in CORNERS
       for s in ("sprung_acceleration_m_per_s2", "suspension_deflection_m")},
    **{s: [s] for s in BODY_SIGNALS},
    "body_acceleration": list(BODY_SIGNALS), "body_pose": list(POSE_SIGNALS),
    "body_rate": list(RATE_SIGNALS),
    "suspension_deflection_rate_m_per_s": [f"{c}_suspension_deflection_rate_m_per_s" for c in CORNERS],
    **{p: [p] for p in ROAD_SENSOR_PORTS},
}
"""The measurements (car output ports and the road sensor) the controllers read, and the
signal of each entry."""


def measured_signals(scheme: str) -> list:
    """The signals ``scheme``'s controllers read (the targets a ``sensor-loss`` fault may name)."""
    ports = schemes.get(scheme, "full").measurements
    return list(dict.fromkeys(n for port in ports for n in PORT_ENTRIES[port]))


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

    def __post_init__(self):
        self.validate()

    def validate(self):
        check.choice("road", self.kind, FULL_ROADS)
        check.seed("seed", self.seed)
        check.number("speed_kmh", self.speed_kmh, 1.0, 300.0)
        check.number("length_m", self.length_m, 10.0, 1e5)
        check.number("bump_height_m", self.bump_height_m)
        check.positive("bump_width_m", self.bump_width_m)
        check.positive("bump_speed_kmh", self.bump_speed_kmh, 300.0)
        check.positive("bump_duration_s", self.bump_duration_s)
        check.non_negative("start_s", self.start_s)
        return self

    def check_scored(self):
        """ParameterError unless the record is long enough for every metric (the CLI's check; a
        shorter road still simulates, its PSD figure is then None)."""
        if self.kind in ISO_CLASSES and self.duration_s < MIN_ISO_RECORD_S:
            raise ParameterError(
                f"length_m = {self.length_m:g} at speed_kmh = {self.speed_kmh:g} is "
                f"{self.duration_s:.3g} s of road; the metrics need at least {MIN_ISO_RECORD_S:g} s "
                f"(length_m >= {MIN_ISO_RECORD_S * self.speed_kmh / 3.6:.4g} at this speed)")
        return self

    @property
    def duration_s(self):
        if self.kind == "bump-left":
            return self.bump_duration_s
        return self.length_m / (self.speed_kmh / 3.6)

    @property
    def forward_speed_kmh(self) -> float:
        """The car's speed over this road (the bump's own speed on ``bump-left``)."""
        return self.bump_speed_kmh if self.kind == "bump-left" else self.speed_kmh


@dc.dataclass
class FullCarConfig:
    scheme: str = "passive"
    road: FullCarRoadConfig = dc.field(default_factory=FullCarRoadConfig)
    damper_model: str = "nonlinear"
    inner_profile: str = "full_car"
    hinf_weights: str = ""
    """A weights YAML for the scheme's design ('' = its packaged one: hinf_full_car.yaml for
    F-SAVGS, hinf_fe_savgs.yaml for FE-SAVGS, hinf_fe_pid_savgs.yaml for FE-PID-SAVGS)."""
    manoeuvre: str = ""
    """'' (a road case) or one of ``MANOEUVRES``, on the flat road."""
    lateral_acceleration_m_per_s2: float = 5.0
    """The target of ``steady-cornering`` and ``step-steer``."""
    payload_kg: float = 0.0
    """Extra sprung mass at the sprung centre of mass of the simulated car (the designs stay the
    nominal car's)."""
    damper_scale: float = 1.0
    """x every damper coefficient of the simulated car."""
    faults: tuple = ()
    """:class:`savgs_drake.faults.Fault` s injected in the run (SAVGS schemes)."""
    supervise: bool = False
    """Build the fault supervisor (:mod:`savgs_drake.systems.fault_supervisor`) even without
    faults; it always is with them."""

    MANOEUVRES: typing.ClassVar[tuple] = MANOEUVRES
    """The manoeuvres this car runs."""

    def __post_init__(self):
        self._check_fields()

    def _check_fields(self):
        """Each field's type and own range (cheap: no registry, no file, no manoeuvre)."""
        check.instance("scheme", self.scheme, str, "a scheme name (str)")
        check.instance("road", self.road, FullCarRoadConfig, "a FullCarRoadConfig")
        check.choice("damper_model", self.damper_model, DAMPER_MODELS)
        check.instance("inner_profile", self.inner_profile, str, "a profile name or YAML path (str)")
        check.instance("hinf_weights", self.hinf_weights, str, "a weights YAML path (str) or ''")
        if self.manoeuvre != "":
            check.choice("manoeuvre", self.manoeuvre, self.MANOEUVRES)
        check.number("lateral_acceleration_m_per_s2", self.lateral_acceleration_m_per_s2)
        check.number("payload_kg", self.payload_kg)
        check.number("damper_scale", self.damper_scale)
        check.items("faults", self.faults, nonempty=False)
        check.boolean("supervise", self.supervise)

    @property
    def supervised(self) -> bool:
        return schemes.get(self.scheme, "full").actuated and bool(self.faults or self.supervise)

    def validate(self):
        self._check_fields()
        schemes.get(self.scheme, "full")
        self.road.validate()
        check_variation(self.payload_kg, self.damper_scale)
        self._validate_faults()
        if self.manoeuvre:  # its name is checked with the fields
            if self.road.kind != "flat":
                raise ParameterError(f"road = {self.road.kind!r} with manoeuvre = {self.manoeuvre!r}: "
                                 "manoeuvres run on the flat road")
            check_lateral_acceleration(self.manoeuvre, self.lateral_acceleration_m_per_s2)
        return self

    def _validate_faults(self):
        if not self.faults:
            return
        if not schemes.get(self.scheme, "full").actuated:
            raise ParameterError(f"fault = {str(self.faults[0])!r}: faults are injected into the "
                                 f"actuators and sensors of a SAVGS scheme, not the {self.scheme} car")
        duration = (self.manoeuvre_profile().duration_s if self.manoeuvre
                    else self.road.duration_s)
        for f in self.faults:
            if not isinstance(f, Fault):
                raise ParameterError(f"fault = {f!r} is not a savgs_drake.faults.Fault "
                                     "(parse_fault('KIND:TARGET:TIME') makes one)")
            f.validate(measured_signals(self.scheme))
        # on the plant's grid (the default step; simulate_full_car checks the plant's own)
        check_fault_times(self.faults, DEFAULT_TIME_STEP_S, duration)

    def car_params(self, front=None, rear=None) -> dict:
        """The simulated car as ``make_full_car_plant`` keywords: the payload (at the sprung
        centre of mass, springs set for the nominal car) and the corners (``front``, ``rear`` or
        the packaged ones) with the damper scale."""
        return {"payload_kg": self.payload_kg,
                "front": varied_corner(front or load_corner("front"), damper_scale=self.damper_scale),
                "rear": varied_corner(rear or load_corner("rear"), damper_scale=self.damper_scale)}

    def manoeuvre_profile(self):
        """The :class:`ManoeuvreProfile` of ``manoeuvre`` (None for a road case)."""
        if not self.manoeuvre:
            return None
        model = SingleTrackModel.of(load_vehicle(), load_single_track())
        return manoeuvre_profile(self.manoeuvre, model,
                                 lateral_acceleration_m_per_s2=self.lateral_acceleration_m_per_s2)


@dc.dataclass
class FullCarParams:
    """The loaded parameters a full-car diagram is built from (the builder reads no file):
    :meth:`load` gives the simulated car of a config (the packaged corners, or ``front``/``rear``,
    with the config's damper scale; its payload), the actuator, the inner loop of the config's
    profile and the manoeuvre's profile (None on a road)."""

    front: Corner
    rear: Corner
    vehicle: Vehicle
    actuator: Actuator
    inner: InnerLoop
    payload_kg: float = 0.0
    manoeuvre: object = None
    """The :class:`ManoeuvreProfile` of the config's manoeuvre (None for a road case)."""
    loop_closure: str = DEFAULT_LOOP_CLOSURE
    """How each corner's wishbone loop is closed (:data:`LOOP_CLOSURES`)."""

    @classmethod
    def load(cls, config: "FullCarConfig", *, front: Corner | None = None,
             rear: Corner | None = None,
             loop_closure: str = DEFAULT_LOOP_CLOSURE) -> "FullCarParams":
        check.instance("config", config, FullCarConfig)
        check.optional_instance("front", front, Corner, "a Corner (load_corner('front')) or None")
        check.optional_instance("rear", rear, Corner, "a Corner (load_corner('rear')) or None")
        check.choice("loop_closure", loop_closure, LOOP_CLOSURES)
        config.validate()
        car = config.car_params(front, rear)
        return cls(front=car["front"], rear=car["rear"], vehicle=load_vehicle(),
                   actuator=load_actuator(), inner=load_inner_loop(config.inner_profile),
                   payload_kg=car["payload_kg"], manoeuvre=config.manoeuvre_profile(),
                   loop_closure=loop_closure)

    def plant_kwargs(self) -> dict:
        """The car as :func:`make_full_car_plant` (and :func:`trim_full_car`) keywords."""
        return {"vehicle": self.vehicle, "front": self.front, "rear": self.rear,
                "payload_kg": self.payload_kg, "loop_closure": self.loop_closure}


@dc.dataclass
class FullCarDiagramHandles:
    config: FullCarConfig
    car: object
    car_handles: object
    loggers: dict
    trim: object
    """The full car's :class:`savgs_drake.analysis.trim.Trim` the diagram starts from."""
    drives: object = None
    """The :class:`LinkDrives` of the SAVGS schemes (None when passive)."""
    design: object = None
    parts: dict = dc.field(default_factory=dict)
    """Named Systems the scheme kept (e.g. FE-SAVGS's ``z_lin_reference``)."""
    manoeuvre: object = None
    """The :class:`ManoeuvreProfile` driving the car (None on a road)."""
    sensors: object = None
    """The measurements as the controllers read them (:class:`Sensors`)."""
    supervisor: object = None
    """The :class:`FaultSupervisor` (None unless ``config.supervised``)."""
    link_references: object = None
    """The output port of the scheme's four link references (actuated schemes)."""

    @property
    def duration_s(self) -> float:
        """How long the case runs: the manoeuvre's, else the road's."""
        return self.manoeuvre.duration_s if self.manoeuvre is not None else self.config.road.duration_s

    def advance(self, simulator, t_end_s: float):
        """``simulator.AdvanceTo(t_end_s)``, locking each faulted link (Drake's ``Joint.Lock``:
        exact in the SAP solver, velocity set to zero) at its fault's first plant sample
        (:func:`savgs_drake.faults.link_lock_samples`), so the simulator stops only on the plant's
        grid and the logs keep one sample per step (issue 25: a stop between samples logged an
        extra one, and the PSD of the whole run moved by 10x). The locks of one sample are made at
        one stop (a second ``AdvanceTo`` to the same time would take a step of zero length: a
        repeated sample, and the second lock after that sample's update); a lock at sample 0 is
        made before the first step, so the link is held from the trim."""
        car = self.car_handles
        plant = car.plant
        for k, corners in link_lock_samples(self.config.faults, car.time_step_s):
            t = k * car.time_step_s
            if t >= t_end_s:
                break
            if k > 0:
                simulator.AdvanceTo(t)
            plant_context = plant.GetMyMutableContextFromRoot(simulator.get_mutable_context())
            for corner in corners:
                plant.GetJointByName("single_link_pivot", car.instances[corner]).Lock(plant_context)
        simulator.AdvanceTo(t_end_s)

    def start(self, context):
        """Put ``context`` at the trim the diagram was built with."""
        tr = self.trim
        plant = self.car_handles.plant
        plant.SetPositionsAndVelocities(plant.GetMyMutableContextFromRoot(context), tr.state)
        if self.drives is None:
            for c in CORNERS:
                src = self.car_handles.holding_torque_sources[c]
                src.get_mutable_source_value(src.GetMyMutableContextFromRoot(context)).SetAtIndex(
                    0, tr.link_torque_Nm[c])
        else:
            self.drives.set_holding_torques(self.drives.GetMyMutableContextFromRoot(context),
                                            [tr.link_torque_Nm[c] for c in CORNERS])
        return tr


def road_profiles(road: FullCarRoadConfig, wheelbase_m: float):
    """Sample times and the four wheels' road heights (rows in ``CORNERS`` order), and their exact
    rates for the analytic bump (None for sampled roads)."""
    t = knots(road.duration_s)
    if road.kind == "flat":
        return t[[0, -1]], np.zeros((len(CORNERS), 2)), None
    if road.kind == "bump-left":
        v = road.bump_speed_kmh / 3.6
        z, zd = np.zeros((len(CORNERS), len(t))), np.zeros((len(CORNERS), len(t)))
        for k, c in enumerate(CORNERS):
            if c.endswith("left"):
                start = road.start_s + (wheelbase_m / v if c.startswith("rear") else 0.0)
                z[k], zd[k] = smoothed_bump(t, road.bump_height_m, road.bump_width_m, v, start)
        return t, z, zd
    v = road.speed_kmh / 3.6
    x, left, right = iso8608_tracks(road.kind, road.length_m + 1.0, road.seed)
    z = []
    for c in CORNERS:
        track = np.interp(v * t, x, left if c.endswith("left") else right)
        # Both tracks start at zero height under the front wheels; the rear wheels reach them a
        # wheelbase later and stand on the flat road (zero, the trim's) until then.
        if c.startswith("rear"):
            track = delayed(t, track, wheelbase_m / v)
        z.append(track)
    return t, np.array(z), None


def road_ahead_profiles(road: FullCarRoadConfig, sensor):
    """Sample times and what the look-ahead sensor (a :class:`savgs_drake.params.RoadSensor`)
    reports on each side (rows left, right): the road ``look_ahead_m`` ahead of the front wheels,
    ``latency_s`` late (zero until the first reading arrives), plus its noise, seeded by the road's
    seed and the sensor's ``noise_seed`` (the same bytes on every machine). On the ``flat`` road
    (the trim held, for the closed-loop linearisation) it reads zero, noise and all: the noise is
    a disturbance, not part of the equilibrium."""
    t = knots(road.duration_s)
    z = np.zeros((2, len(t)))
    if road.kind == "flat":
        return t[[0, -1]], z[:, [0, -1]]
    if road.kind == "bump-left":
        v = road.bump_speed_kmh / 3.6
        start = road.start_s - sensor.look_ahead_m / v + sensor.latency_s
        z[0] = smoothed_bump(t, road.bump_height_m, road.bump_width_m, v, start)[0]
    elif road.kind != "flat":
        v = road.speed_kmh / 3.6
        # The same tracks as the wheels' (a longer record keeps its first metres bit for bit),
        # long enough for the sensor's last reading.
        x, left, right = iso8608_tracks(road.kind, road.length_m + 1.0 + sensor.look_ahead_m,
                                        road.seed)
        at = v * (t - sensor.latency_s) + sensor.look_ahead_m
        z = np.array([np.interp(at, x, track) for track in (left, right)])
    z[:, t < sensor.latency_s] = 0.0
    rng = np.random.default_rng(road.seed + sensor.noise_seed)
    return t, z + rng.normal(0.0, sensor.noise_rms_m, size=z.shape)


def _add_road_sensor(builder, road: FullCarRoadConfig, sensor, book: LogBook) -> dict:
    """The look-ahead sensor's two readings as output ports, by :data:`ROAD_SENSOR_PORTS` name."""
    source = builder.AddNamedSystem("road_sensor", road_source(*road_ahead_profiles(road, sensor)))
    port = source.GetOutputPort("road_height_m")
    book.add("road_height_ahead_m", port, list(ROAD_SENSOR_PORTS))
    split = builder.AddNamedSystem("road_sensor_sides", Demultiplexer(2, 1))
    builder.Connect(port, split.get_input_port())
    return {name: split.get_output_port(k) for k, name in enumerate(ROAD_SENSOR_PORTS)}


class Sensors:
    """The car's measurements as the controllers read them: a port named in ``PORT_ENTRIES``
    passes through a :class:`SensorLoss` for each ``sensor-loss`` fault on one of its entries
    (the controllers read its held value, the supervisor its report). Records the ports read, in
    order, for the supervisor."""

    def __init__(self, builder, car, faults, time_step_s):
        self.builder, self.car, self.h = builder, car, time_step_s
        self.losses = [f for f in faults if f.kind == "sensor-loss"]
        self.read, self.reported = {}, {}
        self.sources = {}
        """Measurements that are not car outputs (the road sensor's), by name."""

    def port(self, name):
        if name not in self.read:
            held = reported = self.sources.get(name) or self.car.GetOutputPort(name)
            for k, f in enumerate(self.losses):
                if f.target in PORT_ENTRIES[name]:
                    loss = self.builder.AddNamedSystem(f"sensor_loss_{k}_{name}", SensorLoss(
                        held.size(), PORT_ENTRIES[name].index(f.target), f.time_s, self.h))
                    self.builder.Connect(held, loss.get_input_port())
                    held, reported = loss.GetOutputPort("held"), loss.GetOutputPort("reported")
            self.read[name], self.reported[name] = held, reported
        return self.read[name]

    def signals(self) -> list:
        """The signal of every entry read, in the order :meth:`connect` multiplexes them."""
        return [n for name in self.read for n in PORT_ENTRIES[name]]

    def connect(self, input_port):
        """Every port read, as the sensors report it, multiplexed into ``input_port``."""
        ports = list(self.reported.values())
        mux = self.builder.AddNamedSystem("supervised_measurements", Multiplexer(
            [p.size() for p in ports]))
        for k, p in enumerate(ports):
            self.builder.Connect(p, mux.get_input_port(k))
        self.builder.Connect(mux.get_output_port(), input_port)


def _add_road(builder, car, road_config: FullCarRoadConfig, wheelbase_m: float, book: LogBook,
              road):
    """The road into the car's eight road inputs: the config's (``road`` None), the System
    ``road`` (its ``road_height_m`` and ``road_height_rate_m_per_s`` outputs, else its first two,
    one row per corner), or (``road="exported"``) the diagram's own input ports."""
    n = len(CORNERS)
    if road is None:
        road = road_source(*road_profiles(road_config, wheelbase_m))
    if isinstance(road, str):
        if road != "exported":
            raise ParameterError(f"road = {road!r}: give a Drake System, None or 'exported'")
        ports = export_inputs(builder, ("road_height_m", "road_height_rate_m_per_s"), n)
    else:
        ports = road_output_ports(builder.AddNamedSystem("road", road), n)
    for name, port in zip(("road_height_m", "road_height_rate_m_per_s"), ports, strict=True):
        split = builder.AddNamedSystem(f"{name}_by_corner", Demultiplexer(n, 1))
        builder.Connect(port, split.get_input_port())
        for k, c in enumerate(CORNERS):
            builder.Connect(split.get_output_port(k), car.GetInputPort(f"{c}_{name}"))
    book.add("road_height_m", ports[0], [f"{c}_road_height_m" for c in CORNERS])


def _add_manoeuvre_loads(builder, car, handles, params, book):
    """The full car's load inputs: the manoeuvre's D'Alembert accelerations (zero on a road) and
    zero pitch and roll torques."""
    loads = ["pitch_torque_Nm", "roll_torque_Nm"]
    handles.manoeuvre = params.manoeuvre
    if handles.manoeuvre is None:
        loads += ["longitudinal_acceleration_m_per_s2", "lateral_acceleration_m_per_s2"]
    else:
        src = builder.AddNamedSystem("manoeuvre", manoeuvre_source(handles.manoeuvre))
        for name in ("longitudinal_acceleration_m_per_s2", "lateral_acceleration_m_per_s2"):
            builder.Connect(src.GetOutputPort(name), car.GetInputPort(name))
    for name in loads:
        zero = builder.AddNamedSystem(f"{name}_source", ConstantVectorSource([0.0]))
        builder.Connect(zero.get_output_port(), car.GetInputPort(name))


@dc.dataclass(frozen=True)
class CarBuild:
    """What differs between the cars :func:`make_full_car_diagram` builds: the trim's model name,
    the plant's builder, the handles' class and what loads the plant besides the road and the
    scheme (``add_loads(builder, car, handles, params, book)``)."""

    model: str
    make_plant: object
    handles: type
    add_loads: object


FULL_CAR = CarBuild("full_car", make_full_car_plant, FullCarDiagramHandles, _add_manoeuvre_loads)


def make_full_car_diagram(config: FullCarConfig, prepared: Prepared, *, road=None, meshcat=None,
                          open_loop: bool = False, build: CarBuild = FULL_CAR):
    """Build ``config``'s scheme on the full car and nothing else, from ``prepared``
    (:class:`Prepared`: the :class:`FullCarParams`, the car's trim at 90 deg with the config's
    damper model, and the scheme's design; :func:`savgs_drake.studies.designs.prepare_full_car`
    makes it). ``road``: None (the config's road), any Drake System with the four wheels' road
    heights and rates as its ``road_height_m`` and ``road_height_rate_m_per_s`` outputs (or its
    first two), or ``"exported"`` (those two become the diagram's input ports). ``meshcat``: a
    ``pydrake.geometry.Meshcat`` to draw the car on (a ``MeshcatVisualizer``, off by default).
    ``open_loop``: an actuated scheme's references and the drives' are exported instead of
    connected (:func:`savgs_drake.diagrams.rig.connect_references`; not with faults).
    ``build``: the car (:data:`FULL_CAR`, or the vehicle's,
    :data:`savgs_drake.diagrams.vehicle.VEHICLE`). Returns ``(diagram, handles)``; call
    ``handles.start(context)`` before simulating."""
    check.instance("config", config, FullCarConfig)
    config.validate()
    check.instance("prepared", prepared, Prepared, "a Prepared (prepare_full_car(config) makes one)")
    check_road_system("road", road, exported=True)
    check.boolean("open_loop", open_loop)
    check.instance("build", build, CarBuild, "a CarBuild (FULL_CAR or diagrams.vehicle.VEHICLE)")
    if open_loop and config.supervised:
        raise ValueError("open_loop = True breaks the loop the fault supervisor sits in: build "
                         "it without faults")
    scheme = schemes.get(config.scheme, "full")
    params, trim, design = prepared.params, prepared.trim, prepared.design
    if not isinstance(params, FullCarParams):
        raise TypeError(f"prepared.params = {type(params).__name__}: a FullCarParams "
                        "(FullCarParams.load(config)) is needed")
    trim.check_matches(build.model, config.damper_model, 90.0, params.loop_closure)
    scheme.check_design(design)
    builder = DiagramBuilder()
    car, ch = build.make_plant(link_drive="torque" if scheme.actuated else "velocity",
                               damper_model=config.damper_model, **params.plant_kwargs())
    builder.AddSystem(car)
    handles = build.handles(config, car, ch, {}, trim=trim, design=design)
    book = LogBook(builder)
    handles.sensors = Sensors(builder, car, config.faults, ch.time_step_s)
    _add_road(builder, car, config.road, ch.vehicle.wheelbase_m, book, road)
    if set(ROAD_SENSOR_PORTS) & set(scheme.measurements):
        if road is not None:
            raise ValueError(f"road = {road!r}: scheme {scheme.name!r} reads the look-ahead road "
                             "sensor, which reads the config's road; give road = None")
        handles.sensors.sources = _add_road_sensor(builder, config.road, load_road_sensor(), book)
    build.add_loads(builder, car, handles, params, book)
    if scheme.actuated:
        _add_drives(builder, car, ch, config, params, handles, book)
    lo, hi = map(math.radians, params.inner.reference_range_deg())
    rig = Rig("full", builder, car, CORNERS, {c: ch.corner_params[c.split("_")[0]] for c in CORNERS},
              trim, ch.time_step_s, (lo, hi), params.inner.limits.link_speed_rad_per_s, book,
              handles.parts, handles.sensors.port,
              link_rate_inputs=None if scheme.actuated else lambda port: _connect_link_rates(
                  builder, car, port))
    references = scheme.wire(rig, design)
    if scheme.actuated:
        handles.link_references = references
        _add_supervision(builder, car, ch, config, rig.reference_range_rad, handles, book, open_loop)
    for s in CORNER_SIGNALS:
        book.add(s, car.GetOutputPort(s), [f"{c}_{s}" for c in CORNERS])
    book.add("body_acceleration", car.GetOutputPort("body_acceleration"), BODY_SIGNALS)
    book.add("body_pose", car.GetOutputPort("body_pose"), POSE_SIGNALS)
    handles.loggers = book.build()
    if meshcat is not None:
        add_visualizer(builder, car.GetOutputPort("geometry_query"), meshcat)
    diagram = builder.Build()
    diagram.set_name(f"full_car_{config.scheme}")
    return diagram, handles


def _connect_link_rates(builder, car, port):
    rates = builder.AddNamedSystem("link_lock_by_corner", Demultiplexer(len(CORNERS), 1))
    builder.Connect(port, rates.get_input_port())
    for k, c in enumerate(CORNERS):
        builder.Connect(rates.get_output_port(k), car.GetInputPort(f"{c}_link_rate_rad_per_s"))


def _add_drives(builder, car, ch, config, params, handles, book):
    """The four PMSM actuators and inner position loops as one :class:`LinkDrives`, their torques
    into the car and their signals logged."""
    n = len(CORNERS)
    inertias = [ch.corner_params[c.split("_")[0]].link.inertia_kg_m2 for c in CORNERS]
    power_loss_s = None
    if config.supervised:
        power_loss_s = [min([f.time_s for f in config.faults if (f.kind, f.target) == ("power-loss", c)],
                            default=math.inf) for c in CORNERS]
    drives = builder.AddNamedSystem("link_drives", LinkDrives(params.inner, params.actuator, inertias,
                                                              ch.time_step_s, power_loss_s))
    for name in ("link_angle_rad", "link_speed_rad_per_s"):
        builder.Connect(car.GetOutputPort(name), drives.GetInputPort(name))
    signals = split_drive_signals(builder, drives)  # one Python callback for all of them
    torque = builder.AddNamedSystem("link_torque_by_corner", Demultiplexer(n, 1))
    builder.Connect(signals["link_torque_Nm"], torque.get_input_port())
    for k, c in enumerate(CORNERS):
        builder.Connect(torque.get_output_port(k), car.GetInputPort(f"{c}_link_torque_Nm"))
    handles.drives = drives
    for name in DRIVE_SIGNALS:
        book.add(name, signals[name], [f"{c}_{name}" for c in CORNERS])
    book.add("link_speed_rad_per_s", car.GetOutputPort("link_speed_rad_per_s"),
             [f"{c}_link_speed_rad_per_s" for c in CORNERS])


def _add_supervision(builder, car, ch, config, reference_range_rad, handles, book, open_loop):
    """The scheme's references into the drives: directly, or (``config.supervised``) through the
    :class:`FaultSupervisor`, fed the link encoders and every measurement the controllers read."""
    refs, drives = handles.link_references, handles.drives
    if not config.supervised:
        connect_references(builder, refs, drives.GetInputPort("link_angle_reference_rad"),
                           open_loop=open_loop)
        return
    lo, hi = reference_range_rad
    sup = builder.AddNamedSystem("fault_supervisor", FaultSupervisor(
        len(CORNERS), len(handles.sensors.signals()), time_step_s=ch.time_step_s,
        angle_min_rad=lo, angle_max_rad=hi, safe_angle_rad=math.radians(90.0),
        initial_angles_rad=[math.radians(90.0)] * len(CORNERS)))
    builder.Connect(refs, sup.GetInputPort("link_angle_reference_rad"))
    for name in ("link_angle_rad", "link_speed_rad_per_s"):
        builder.Connect(car.GetOutputPort(name), sup.GetInputPort(name))
    handles.sensors.connect(sup.GetInputPort("measurements"))
    builder.Connect(sup.GetOutputPort("supervised_link_angle_reference_rad"),
                    drives.GetInputPort("link_angle_reference_rad"))
    builder.Connect(sup.GetOutputPort("drive_enabled"), drives.GetInputPort("drive_enabled"))
    handles.supervisor = sup
    book.add("fault_detected", sup.GetOutputPort("fault_detected"), ["fault_detected"])
