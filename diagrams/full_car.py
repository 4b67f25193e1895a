"""Full-car schemes: passive, Q1-SAVGS (seed 4.4.2 method 1) and F-SAVGS (seed 5.2-5.3).

.. pydrake_system::

    name: FullCar
    input_ports: (none: the road is inside)
    output_ports: (logged) per corner sprung acceleration, tyre and suspension deflection, link
                  angle; heave, pitch and roll accelerations; for SAVGS schemes each actuator's
                  torque, speed and electrical power

``passive``: every link held at 90 deg by the ideal velocity drive (:func:`link_lock`).
``q1-savgs``: each corner driven through its PMSM actuator and inner position loop, whose reference
is the integrated output of that axle's quarter-car H-infinity controller (the chapter-4 design
repeated on our front and rear corner linearisations), fed by that corner's sprung acceleration and
suspension deflection. ``f-savgs``: one full-car H-infinity controller (our FCL, seed 5.3.2
weights) from the four suspension deflections and the heave, pitch and roll accelerations to the
four link rates, integrated into the four references. ``q2-savgs`` and ``fe-savgs``: the designs on
the hand-derived QECL / FECL, applied through the alpha/beta conversion (seed 6.3). ``pid-savgs``:
the attitude PID (seed 7.1.2) on the body pose, rates and accelerations, its increments added to 90
deg as the four link references. ``fe-pid-savgs`` (seed Fig 7.1): the same PID's references through
beta into the FE-SAVGS controller's z_lin references. Roads: ISO 8608 classes A..H (independent
left and right tracks, the rear wheels see the front profile delayed by wheelbase / V),
``bump-left``, the smoothed bump under the left wheels only, or ``flat``; one 4-wheel
``TrajectorySource``. A manoeuvre (``FullCarConfig.manoeuvre``, on the flat road) drives the car's
longitudinal and lateral acceleration inputs (:mod:`savgs_drake.systems.manoeuvre_sources`). The
four inner loops and actuators are one ``LinkDrives``; the logs are a few row loggers on the car's
multiplexed signals. The builder only builds: the trim and the design come from the caller
(:func:`savgs_drake.studies.designs.prepare_full_car`). """

import dataclasses as dc
import math

import numpy as np
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import (
    Adder,
    ConstantVectorSource,
    Demultiplexer,
    Gain,
    MatrixGain,
    Multiplexer,
)
from savgs_drake.diagrams._viewer import add_visualizer
from savgs_drake.systems.attitude_pid import AttitudePid
from savgs_drake.systems.corner_plant import link_lock
from savgs_drake.systems.fault_supervisor import FaultSupervisor
from savgs_drake.systems.full_car_plant import CORNERS, make_full_car_plant
from savgs_drake.systems.hinf_controller import (
    discrete_controller,
    link_angle_integrator,
    make_hinf_link_reference,
)
from savgs_drake.systems.link_conversion import LinkConversion
from savgs_drake.systems.link_drives import LinkDrives
from savgs_drake.systems.manoeuvre_sources import MANOEUVRES, manoeuvre_profile, manoeuvre_source
from savgs_drake.systems.road_sources import (
    delayed,
    iso8608_tracks,
    knots,
    road_source,
    smoothed_bump,
)
from savgs_drake.systems.sensor_loss import SensorLoss
from savgs_drake.systems.single_track import SingleTrackModel

from savgs_drake.analysis.monitor import log_rows
from savgs_drake.faults import Fault
from savgs_drake.params import AttitudePid as AttitudePidParams
from savgs_drake.params import (
    ParameterError,
    check_variation,
    load_actuator,
    load_corner,
    load_inner_loop,
    load_single_track,
    load_vehicle,
    varied_corner,
)

FULL_SCHEMES = ("passive", "q1-savgs", "q2-savgs", "f-savgs", "fe-savgs", "pid-savgs",
                "fe-pid-savgs")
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
F_MEASUREMENTS = [f"{c}_suspension_deflection_m" for c in CORNERS] + list(BODY_SIGNALS)
PORT_ENTRIES = {
    **{f"{c}_{s}": [f"{c}_{s}"] for c in CORNERS
       for s in ("sprung_acceleration_m_per_s2", "suspension_deflection_m")},
    **{s: [s] for s in BODY_SIGNALS},
    "body_acceleration": list(BODY_SIGNALS), "body_pose": list(POSE_SIGNALS),
    "body_rate": list(RATE_SIGNALS),
    "suspension_deflection_rate_m_per_s": [f"{c}_suspension_deflection_rate_m_per_s" for c in CORNERS],
}
"""The measurements (car output ports) the controllers read, and the signal of each entry."""
_FE_PORTS = ["suspension_deflection_rate_m_per_s", "body_rate", "body_acceleration"]
_PID_PORTS = ["body_pose", "body_rate", "body_acceleration"]
_CORNER_PORTS = [f"{c}_{s}" for c in CORNERS
                 for s in ("sprung_acceleration_m_per_s2", "suspension_deflection_m")]
SCHEME_PORTS = {"passive": [], "q1-savgs": _CORNER_PORTS, "q2-savgs": _CORNER_PORTS,
                "f-savgs": F_MEASUREMENTS, "fe-savgs": _FE_PORTS, "pid-savgs": _PID_PORTS,
                "fe-pid-savgs": _FE_PORTS + ["body_pose"]}
"""The measurement ports each scheme's controllers read (the link encoders are the drives' own)."""


def measured_signals(scheme: str) -> list:
    """The signals ``scheme``'s controllers read (the targets a ``sensor-loss`` fault may name)."""
    return list(dict.fromkeys(n for port in SCHEME_PORTS[scheme] for n in PORT_ENTRIES[port]))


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
            raise ParameterError(f"road = {self.kind!r} is not one of {list(FULL_ROADS)}")
        if not 1.0 <= self.speed_kmh <= 300.0:
            raise ParameterError(f"speed_kmh = {self.speed_kmh!r} is outside the allowed range [1, 300]")
        if not 10.0 <= self.length_m <= 1e5:
            raise ParameterError(f"length_m = {self.length_m!r} is outside the allowed range [10, 100000]")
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


@dc.dataclass
class FullCarConfig:
    scheme: str = "passive"
    road: FullCarRoadConfig = dc.field(default_factory=FullCarRoadConfig)
    damper_model: str = "nonlinear"
    inner_profile: str = "full_car"
    hinf_weights: str = ""
    """F-SAVGS weights YAML ('' = systems/models/hinf_full_car.yaml)."""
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

    @property
    def supervised(self) -> bool:
        return self.scheme != "passive" and bool(self.faults or self.supervise)

    def validate(self):
        if self.scheme not in FULL_SCHEMES:
            raise ParameterError(f"scheme = {self.scheme!r} is not one of {list(FULL_SCHEMES)}")
        self.road.validate()
        check_variation(self.payload_kg, self.damper_scale)
        self._validate_faults()
        if self.manoeuvre:
            if self.manoeuvre not in MANOEUVRES:
                raise ParameterError(f"manoeuvre = {self.manoeuvre!r} is not one of {list(MANOEUVRES)}")
            if self.road.kind != "flat":
                raise ParameterError(f"road = {self.road.kind!r} with manoeuvre = {self.manoeuvre!r}: "
                                 "manoeuvres run on the flat road")
        return self

    def _validate_faults(self):
        if not self.faults:
            return
        if self.scheme == "passive":
            raise ParameterError(f"fault = {str(self.faults[0])!r}: faults are injected into the "
                                 "SAVGS schemes' actuators and sensors, not the passive car")
        duration = (self.manoeuvre_profile().duration_s if self.manoeuvre
                    else self.road.duration_s)
        for f in self.faults:
            if not isinstance(f, Fault):
                raise ParameterError(f"fault = {f!r} is not a savgs_drake.faults.Fault "
                                     "(parse_fault('KIND:TARGET:TIME') makes one)")
            f.validate(measured_signals(self.scheme))
            if f.time_s >= duration:
                raise ParameterError(f"fault = {str(f)!r}: time {f.time_s:g} s is not inside the "
                                     f"run (0 to {duration:g} s)")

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
    z_lin_reference: object = None
    """FE-SAVGS: the source of the four z_lin references (zero; FE-PID-SAVGS: the PID's)."""
    manoeuvre: object = None
    """The :class:`ManoeuvreProfile` driving the car (None on a road)."""
    sensors: object = None
    """The measurements as the controllers read them (:class:`Sensors`)."""
    supervisor: object = None
    """The :class:`FaultSupervisor` (None unless ``config.supervised``)."""
    link_references: object = None
    """The multiplexer of the scheme's four link references."""

    @property
    def duration_s(self) -> float:
        """How long the case runs: the manoeuvre's, else the road's."""
        return self.manoeuvre.duration_s if self.manoeuvre is not None else self.config.road.duration_s

    @property
    def link_locks(self) -> list:
        """``(time_s, corner)`` at which a link is locked in the plant, in time order: a jam (the
        gearbox seizes) or a lost bus (the spring-applied holding brake engages at once)."""
        return sorted((f.time_s, f.target) for f in self.config.faults
                      if f.kind in ("link-jam", "power-loss"))

    def advance(self, simulator, t_end_s: float):
        """``simulator.AdvanceTo(t_end_s)``, locking each faulted link (Drake's ``Joint.Lock``:
        exact in the SAP solver, velocity set to zero) when its time comes."""
        plant = self.car_handles.plant
        for t, corner in self.link_locks:
            if t >= t_end_s:
                break
            simulator.AdvanceTo(t)
            joint = plant.GetJointByName("single_link_pivot", self.car_handles.instances[corner])
            joint.Lock(plant.GetMyMutableContextFromRoot(simulator.get_mutable_context()))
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


def _add_road(builder, car, road: FullCarRoadConfig, wheelbase_m: float, loggers: dict):
    src = builder.AddNamedSystem("road", road_source(*road_profiles(road, wheelbase_m)))
    n = len(CORNERS)
    for port in ("road_height_m", "road_height_rate_m_per_s"):
        split = builder.AddNamedSystem(f"{port}_by_corner", Demultiplexer(n, 1))
        builder.Connect(src.GetOutputPort(port), split.get_input_port())
        for k, c in enumerate(CORNERS):
            builder.Connect(split.get_output_port(k), car.GetInputPort(f"{c}_{port}"))
    loggers["road_height_m"] = log_rows(builder, src.GetOutputPort("road_height_m"),
                                        [f"{c}_road_height_m" for c in CORNERS])


class Sensors:
    """The car's measurements as the controllers read them: a port named in ``PORT_ENTRIES``
    passes through a :class:`SensorLoss` for each ``sensor-loss`` fault on one of its entries
    (the controllers read its held value, the supervisor its report). Records the ports read, in
    order, for the supervisor."""

    def __init__(self, builder, car, faults, time_step_s):
        self.builder, self.car, self.h = builder, car, time_step_s
        self.losses = [f for f in faults if f.kind == "sensor-loss"]
        self.read, self.reported = {}, {}

    def port(self, name):
        if name not in self.read:
            held = reported = self.car.GetOutputPort(name)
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


def make_full_car_diagram(config: FullCarConfig, *, trim, design=None, front=None, rear=None,
                          meshcat=None):
    """Build the scheme of ``config`` and nothing else. ``trim``: the full car's
    :class:`savgs_drake.analysis.trim.Trim` at 90 deg with the config's damper model (and the same
    ``front``, ``rear`` corner parameters, when given instead of the packaged ones); ``design``:
    for ``q1-savgs`` the two axles' quarter-car designs ``{"front": ..., "rear": ...}``
    (:func:`savgs_drake.studies.designs.quarter_car_design`), for ``f-savgs`` the full-car design
    (:func:`savgs_drake.studies.designs.full_car_design`). The caller computes both
    (:func:`savgs_drake.studies.designs.prepare_full_car`). ``meshcat``: a
    ``pydrake.geometry.Meshcat`` to draw the car on (a ``MeshcatVisualizer``, off by default).
    Returns ``(diagram, handles)``; call ``handles.start(context)`` before simulating."""
    config.validate()
    trim.check_matches("full_car", config.damper_model, 90.0)
    if config.scheme == "q1-savgs" and not (isinstance(design, dict)
                                           and set(design) == {"front", "rear"}):
        raise ValueError("scheme = 'q1-savgs' needs design = {'front': ..., 'rear': ...} "
                         "(savgs_drake.studies.designs.quarter_car_design per axle)")
    if config.scheme == "f-savgs" and design is None:
        raise ValueError("scheme = 'f-savgs' needs design = a full-car design "
                         "(savgs_drake.studies.designs.full_car_design)")
    if config.scheme == "q2-savgs" and not hasattr(design, "alpha_trim"):
        raise ValueError("scheme = 'q2-savgs' needs design = a Q2-SAVGS design "
                         "(savgs_drake.studies.designs.q2_savgs_design)")
    if config.scheme == "fe-savgs" and not (hasattr(design, "hinf") and hasattr(design, "tables")):
        raise ValueError("scheme = 'fe-savgs' needs design = an FE-SAVGS design with its conversion "
                         "tables (savgs_drake.studies.designs.fe_savgs_design)")
    if config.scheme == "pid-savgs" and not isinstance(design, AttitudePidParams):
        raise ValueError("scheme = 'pid-savgs' needs design = attitude PID gains "
                         "(savgs_drake.params.load_attitude_pid)")
    if config.scheme == "fe-pid-savgs" and not (hasattr(design, "fe") and hasattr(design, "pid")):
        raise ValueError("scheme = 'fe-pid-savgs' needs design = an FE-PID-SAVGS design "
                         "(savgs_drake.studies.designs.fe_pid_savgs_design)")
    builder = DiagramBuilder()
    drive = "velocity" if config.scheme == "passive" else "torque"
    car, ch = make_full_car_plant(link_drive=drive, damper_model=config.damper_model,
                                  **config.car_params(front, rear))
    builder.AddSystem(car)
    handles = FullCarDiagramHandles(config, car, ch, {}, trim=trim, design=design)
    handles.sensors = Sensors(builder, car, config.faults, ch.time_step_s)
    _add_road(builder, car, config.road, ch.vehicle.wheelbase_m, handles.loggers)
    loads = ["pitch_torque_Nm", "roll_torque_Nm"]
    handles.manoeuvre = config.manoeuvre_profile()
    if handles.manoeuvre is None:
        loads += ["longitudinal_acceleration_m_per_s2", "lateral_acceleration_m_per_s2"]
    else:
        src = builder.AddNamedSystem("manoeuvre", manoeuvre_source(handles.manoeuvre))
        for name in ("longitudinal_acceleration_m_per_s2", "lateral_acceleration_m_per_s2"):
            builder.Connect(src.GetOutputPort(name), car.GetInputPort(name))
    for name in loads:
        zero = builder.AddNamedSystem(f"{name}_source", ConstantVectorSource([0.0]))
        builder.Connect(zero.get_output_port(), car.GetInputPort(name))
    if config.scheme == "passive":
        lock = builder.AddSystem(link_lock([ch.corner_params[c.split("_")[0]].link for c in CORNERS]))
        builder.Connect(car.GetOutputPort("link_angle_rad"), lock.get_input_port())
        rates = builder.AddNamedSystem("link_lock_by_corner", Demultiplexer(len(CORNERS), 1))
        builder.Connect(lock.get_output_port(), rates.get_input_port())
        for k, c in enumerate(CORNERS):
            builder.Connect(rates.get_output_port(k), car.GetInputPort(f"{c}_link_rate_rad_per_s"))
    elif config.scheme == "q1-savgs":
        _add_q1_savgs(builder, car, ch, config, handles)
    elif config.scheme == "q2-savgs":
        _add_q2_savgs(builder, car, ch, config, handles)
    elif config.scheme == "f-savgs":
        _add_f_savgs(builder, car, ch, config, handles)
    elif config.scheme == "fe-savgs":
        _add_fe_savgs(builder, car, ch, config, handles, design)
    elif config.scheme == "pid-savgs":
        _add_pid_savgs(builder, car, ch, config, handles)
    else:
        _add_fe_savgs(builder, car, ch, config, handles, design.fe, pid_gains=design.pid)
    if config.scheme != "passive":
        _add_supervision(builder, car, ch, config, handles)
    for s in CORNER_SIGNALS:
        handles.loggers[s] = log_rows(builder, car.GetOutputPort(s), [f"{c}_{s}" for c in CORNERS])
    handles.loggers["body_acceleration"] = log_rows(builder, car.GetOutputPort("body_acceleration"),
                                                    BODY_SIGNALS)
    handles.loggers["body_pose"] = log_rows(builder, car.GetOutputPort("body_pose"), POSE_SIGNALS)
    if meshcat is not None:
        add_visualizer(builder, car.GetOutputPort("geometry_query"), meshcat)
    diagram = builder.Build()
    diagram.set_name(f"full_car_{config.scheme}")
    return diagram, handles


def _add_inner_loops(builder, car, ch, config, handles):
    """The four PMSM actuators and inner position loops as one :class:`LinkDrives`; returns the
    inner-loop parameters and the reference multiplexer (one input per corner)."""
    inner = load_inner_loop(config.inner_profile)
    n = len(CORNERS)
    inertias = [ch.corner_params[c.split("_")[0]].link.inertia_kg_m2 for c in CORNERS]
    power_loss_s = None
    if config.supervised:
        power_loss_s = [min([f.time_s for f in config.faults if (f.kind, f.target) == ("power-loss", c)],
                            default=math.inf) for c in CORNERS]
    drives = builder.AddNamedSystem("link_drives", LinkDrives(inner, load_actuator(), inertias,
                                                              ch.time_step_s, power_loss_s))
    for name in ("link_angle_rad", "link_speed_rad_per_s"):
        builder.Connect(car.GetOutputPort(name), drives.GetInputPort(name))
    torque = builder.AddNamedSystem("link_torque_by_corner", Demultiplexer(n, 1))
    builder.Connect(drives.GetOutputPort("link_torque_Nm"), torque.get_input_port())
    for k, c in enumerate(CORNERS):
        builder.Connect(torque.get_output_port(k), car.GetInputPort(f"{c}_link_torque_Nm"))
    refs = builder.AddNamedSystem("link_angle_references", Multiplexer(n))
    handles.drives, handles.link_references = drives, refs
    for name in DRIVE_SIGNALS:
        handles.loggers[name] = log_rows(builder, drives.GetOutputPort(name),
                                         [f"{c}_{name}" for c in CORNERS])
    handles.loggers["link_speed_rad_per_s"] = log_rows(
        builder, car.GetOutputPort("link_speed_rad_per_s"),
        [f"{c}_link_speed_rad_per_s" for c in CORNERS])
    return inner, refs


def _add_supervision(builder, car, ch, config, handles):
    """The scheme's references into the drives: directly, or (``config.supervised``) through the
    :class:`FaultSupervisor`, fed the link encoders and every measurement the controllers read."""
    refs, drives = handles.link_references.get_output_port(), handles.drives
    if not config.supervised:
        builder.Connect(refs, drives.GetInputPort("link_angle_reference_rad"))
        return
    inner = load_inner_loop(config.inner_profile)
    lo, hi = map(math.radians, inner.reference_range_deg())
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
    handles.loggers["fault_detected"] = log_rows(builder, sup.GetOutputPort("fault_detected"),
                                                 ["fault_detected"])


def _add_q1_savgs(builder, car, ch, config, handles):
    inner, refs = _add_inner_loops(builder, car, ch, config, handles)
    tr = handles.trim
    for k, c in enumerate(CORNERS):
        design = handles.design[c.split("_")[0]]
        susp0 = tr.outputs[f"{c}_suspension_deflection_m"]
        ref = builder.AddNamedSystem(f"{c}_hinf", make_hinf_link_reference(
            design.K, time_step_s=ch.time_step_s, trim_outputs=[0.0, susp0],
            trim_angle_rad=math.radians(90.0), angle_min_rad=math.radians(inner.reference_range_deg()[0]),
            angle_max_rad=math.radians(inner.reference_range_deg()[1]),
            washout_hz=design.weights.link_washout_hz))
        for name in ("sprung_acceleration_m_per_s2", "suspension_deflection_m"):
            builder.Connect(handles.sensors.port(f"{c}_{name}"), ref.GetInputPort(name))
        builder.Connect(ref.GetOutputPort("link_angle_reference_rad"), refs.get_input_port(k))


def _add_f_savgs(builder, car, ch, config, handles):
    inner, refs = _add_inner_loops(builder, car, ch, config, handles)
    tr = handles.trim
    trim = [tr.outputs[n] if "suspension" in n else 0.0 for n in F_MEASUREMENTS]
    design = handles.design
    ref = builder.AddNamedSystem("f_savgs_hinf", make_hinf_link_reference(
        design.K, time_step_s=ch.time_step_s, trim_outputs=trim, trim_angle_rad=math.radians(90.0),
        angle_min_rad=math.radians(inner.reference_range_deg()[0]),
        angle_max_rad=math.radians(inner.reference_range_deg()[1]),
        washout_hz=design.weights.link_washout_hz, input_names=F_MEASUREMENTS,
        output_names=[f"{c}_link_angle_reference_rad" for c in CORNERS]))
    for name in F_MEASUREMENTS:
        builder.Connect(handles.sensors.port(name), ref.GetInputPort(name))
    for k, c in enumerate(CORNERS):
        builder.Connect(ref.GetOutputPort(f"{c}_link_angle_reference_rad"), refs.get_input_port(k))


FE_MEASUREMENTS = ("tracking_error_m", "suspension_deflection_rate_m_per_s", "body_acceleration")


def _add_conversion_and_references(builder, car, ch, tables, refs, lo, hi, *, washout_hz):
    """The alpha/beta :class:`LinkConversion` of the four links (fed their angles) and, from its
    link rates, the integrated and saturated references into ``refs``; returns the conversion,
    whose ``z_lin_rate_m_per_s`` input the scheme's controller drives."""
    n = len(CORNERS)
    conv = builder.AddNamedSystem("link_conversion", LinkConversion(
        [tables[c.split("_")[0]] for c in CORNERS], lo, hi))
    builder.Connect(car.GetOutputPort("link_angle_rad"), conv.GetInputPort("link_angle_rad"))
    integ = builder.AddNamedSystem("link_angle_integrator", link_angle_integrator(
        n, time_step_s=ch.time_step_s, trim_angle_rad=math.radians(90.0), angle_min_rad=lo,
        angle_max_rad=hi, washout_hz=washout_hz))
    builder.Connect(conv.GetOutputPort("link_rate_rad_per_s"),
                    integ.GetInputPort("link_rate_reference_rad_per_s"))
    split = builder.AddNamedSystem("link_angle_references_by_corner", Demultiplexer(n, 1))
    builder.Connect(integ.GetOutputPort("link_angle_reference_rad"), split.get_input_port())
    for k in range(n):
        builder.Connect(split.get_output_port(k), refs.get_input_port(k))
    return conv


def _add_attitude_pid(builder, car, ch, inner, handles, gains):
    """The attitude PID on the car's body pose, rates and accelerations; returns its System, whose
    ``link_angle_reference_increment_rad`` are increments from 90 deg, held so that 90 deg plus
    them stays in the inner loop's reference range."""
    tr, trim_rad = handles.trim, math.radians(90.0)
    lo, hi = map(math.radians, inner.reference_range_deg())
    pid = builder.AddNamedSystem("attitude_pid", AttitudePid(
        gains, time_step_s=ch.time_step_s,
        trim_pose=[tr.outputs["heave_m"], tr.outputs["pitch_rad"], tr.outputs["roll_rad"]],
        increment_min_rad=lo - trim_rad, increment_max_rad=hi - trim_rad))
    for name in ("body_pose", "body_rate", "body_acceleration"):
        builder.Connect(handles.sensors.port(name), pid.GetInputPort(name))
    handles.loggers["link_angle_reference_increment_rad"] = log_rows(
        builder, pid.GetOutputPort("link_angle_reference_increment_rad"),
        [f"{c}_link_angle_reference_increment_rad" for c in CORNERS])
    return pid


def _pid_link_references(builder, pid):
    """90 deg + the PID's increments (one vector)."""
    n = len(CORNERS)
    mid = builder.AddNamedSystem("trim_link_angles", ConstantVectorSource(np.full(n, math.radians(90.0))))
    total = builder.AddNamedSystem("pid_link_angle_references", Adder(2, n))
    builder.Connect(mid.get_output_port(), total.get_input_port(0))
    builder.Connect(pid.GetOutputPort("link_angle_reference_increment_rad"), total.get_input_port(1))
    return total.get_output_port()


def _add_pid_savgs(builder, car, ch, config, handles):
    """PID-SAVGS (seed [10], 7.2): the attitude PID's references drive the inner loops directly."""
    inner, refs = _add_inner_loops(builder, car, ch, config, handles)
    pid = _add_attitude_pid(builder, car, ch, inner, handles, handles.design)
    split = builder.AddNamedSystem("link_angle_references_by_corner", Demultiplexer(len(CORNERS), 1))
    builder.Connect(_pid_link_references(builder, pid), split.get_input_port())
    for k in range(len(CORNERS)):
        builder.Connect(split.get_output_port(k), refs.get_input_port(k))


def _add_fe_savgs(builder, car, ch, config, handles, design, pid_gains=None):
    """FE-SAVGS (seed 6.3, Fig 6.8): the FECL controller from [z_lin tracking errors, suspension
    extension rates, heave/pitch/roll accelerations] to z_lin rate commands, alpha^-1 at each link
    (:class:`LinkConversion`), integrated and saturated into the link references. The z_lin
    references are a zero source (``handles.z_lin_reference``), or with ``pid_gains`` the
    attitude PID's link references through beta (FE-PID-SAVGS, seed Fig 7.1)."""
    inner, refs = _add_inner_loops(builder, car, ch, config, handles)
    n = len(CORNERS)
    lo, hi = map(math.radians, inner.reference_range_deg())
    conv = _add_conversion_and_references(builder, car, ch, design.tables, refs, lo, hi,
                                          washout_hz=0.0)
    if pid_gains is None:
        ref = builder.AddNamedSystem("z_lin_reference", ConstantVectorSource(np.zeros(n)))
        handles.z_lin_reference = ref
        ref_port = ref.get_output_port()
    else:
        pid = _add_attitude_pid(builder, car, ch, inner, handles, pid_gains)
        beta = builder.AddNamedSystem("z_lin_reference", LinkConversion(
            [design.tables[c.split("_")[0]] for c in CORNERS], lo, hi))
        builder.Connect(_pid_link_references(builder, pid), beta.GetInputPort("link_angle_rad"))
        still = builder.AddNamedSystem("z_lin_reference_rate_unused", ConstantVectorSource(np.zeros(n)))
        builder.Connect(still.get_output_port(), beta.GetInputPort("z_lin_rate_m_per_s"))
        handles.z_lin_reference = beta
        ref_port = beta.GetOutputPort("z_lin_m")
    both = builder.AddNamedSystem("z_lin_and_reference", Multiplexer([n, n]))
    builder.Connect(ref_port, both.get_input_port(0))
    builder.Connect(conv.GetOutputPort("z_lin_m"), both.get_input_port(1))
    err = builder.AddNamedSystem("tracking_error", MatrixGain(np.hstack([np.eye(n), -np.eye(n)])))
    builder.Connect(both.get_output_port(), err.get_input_port())
    # The FECL's dl_s' is between the body point above each wheel and the wheel; the plant's
    # sensor sits at the corner's sprung reference point S, laterally offset: remove S's roll part.
    offsets = []
    for c in CORNERS:
        p = ch.corner_params[c.split("_")[0]]
        mirror = 1.0 if c.endswith("left") else -1.0
        offsets.append(mirror * (p.sprung_cm_m[0] - p.hardpoints_m.H[0]))
    rates = builder.AddNamedSystem("suspension_and_body_rates", Multiplexer([n, 3]))
    builder.Connect(handles.sensors.port("suspension_deflection_rate_m_per_s"), rates.get_input_port(0))
    builder.Connect(handles.sensors.port("body_rate"), rates.get_input_port(1))
    at_wheel = np.hstack([np.eye(n), np.zeros((n, 3))])
    at_wheel[:, n + 2] = -np.array(offsets)
    wheel = builder.AddNamedSystem("suspension_rate_at_wheels", MatrixGain(at_wheel))
    builder.Connect(rates.get_output_port(), wheel.get_input_port())
    meas = builder.AddNamedSystem("fe_measurements", Multiplexer([n, n, 3]))
    builder.Connect(err.get_output_port(), meas.get_input_port(0))
    builder.Connect(wheel.get_output_port(), meas.get_input_port(1))
    builder.Connect(handles.sensors.port("body_acceleration"), meas.get_input_port(2))
    K = builder.AddNamedSystem("fe_savgs_hinf", discrete_controller(
        design.hinf.K, time_step_s=ch.time_step_s, input_offsets=np.zeros(2 * n + 3)))
    builder.Connect(meas.get_output_port(), K.get_input_port())
    builder.Connect(K.get_output_port(), conv.GetInputPort("z_lin_rate_m_per_s"))
    handles.loggers["z_lin_m"] = log_rows(builder, conv.GetOutputPort("z_lin_m"),
                                          [f"{c}_z_lin_m" for c in CORNERS])


def _add_q2_savgs(builder, car, ch, config, handles):
    """Q2-SAVGS (seed Table 3.7): per corner, its axle's QECL design from [sprung acceleration,
    suspension deflection] to the equivalent link rate v (z_lin rate = -alpha_trim v), through
    alpha^-1 at the present angle (:class:`LinkConversion`), integrated (with the design's
    washout) and saturated into the link reference."""
    inner, refs = _add_inner_loops(builder, car, ch, config, handles)
    design, n, tr = handles.design, len(CORNERS), handles.trim
    lo, hi = map(math.radians, inner.reference_range_deg())
    conv = _add_conversion_and_references(builder, car, ch, design.tables, refs, lo, hi,
                                          washout_hz=design.hinf["rear"].weights.link_washout_hz)
    zlin_rates = builder.AddNamedSystem("z_lin_rate_commands", Multiplexer(n))
    for k, c in enumerate(CORNERS):
        axle = c.split("_")[0]
        K = builder.AddNamedSystem(f"{c}_q2_hinf", discrete_controller(
            design.hinf[axle].K, time_step_s=ch.time_step_s,
            input_offsets=[0.0, tr.outputs[f"{c}_suspension_deflection_m"]]))
        meas = builder.AddNamedSystem(f"{c}_q2_measurements", Multiplexer(2))
        builder.Connect(handles.sensors.port(f"{c}_sprung_acceleration_m_per_s2"), meas.get_input_port(0))
        builder.Connect(handles.sensors.port(f"{c}_suspension_deflection_m"), meas.get_input_port(1))
        builder.Connect(meas.get_output_port(), K.get_input_port())
        to_zlin = builder.AddNamedSystem(f"{c}_equivalent_rate", Gain(-design.alpha_trim[axle], 1))
        builder.Connect(K.get_output_port(), to_zlin.get_input_port())
        builder.Connect(to_zlin.get_output_port(), zlin_rates.get_input_port(k))
    builder.Connect(zlin_rates.get_output_port(), conv.GetInputPort("z_lin_rate_m_per_s"))
