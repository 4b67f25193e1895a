"""Actuator operating points, limit checks and the torque-speed envelope (seed Figs 4.16, 5.14).

:func:`add_actuator_logging` attaches Drake ``LogVectorOutput`` sinks to a diagram's actuator ports;
:func:`operating_points` reads them back; :func:`check_limits` flags every breach of the limits;
:func:`plot_envelope` draws torque against link speed with the envelope (torque, speed and the two
electrical-power curves computed from the actuator's own loss model).
"""

import dataclasses as dc

import numpy as np
from pydrake.systems.primitives import LogVectorOutput, Multiplexer

from savgs_drake.params import Actuator, ActuatorLimits
from savgs_drake.systems.pmsm_actuator import PmsmModel

LOGGED = ("link_torque_Nm", "link_speed_rad_per_s", "electrical_power_W", "q_current_A",
          "phase_current_A",
          "voltage_V", "link_angle_rad", "angle_reference_clamped_rad", "mechanical_power_W",
          "losses_W")
TOLERANCE = 1e-6
"""Relative slack of the limit checks (the saturations land on the limits to rounding error)."""
ANGLE_TOLERANCE_DEG = 1e-3
"""Slack of the link-angle check: the inner loop holds its references 0.1 deg inside the range
(``InnerLoop.angle_guard_deg``), so a link past an end by more than this is a breach."""


@dc.dataclass
class OperatingPoints:
    """Logged actuator signals of one run, SI (``losses_W`` has one row per loss term)."""

    time_s: np.ndarray
    signals: dict

    def __getitem__(self, name):
        return self.signals[name]


@dc.dataclass
class LimitReport:
    max_abs_torque_Nm: float
    max_abs_link_speed_rad_per_s: float
    max_power_W: float
    min_power_W: float
    max_phase_current_A: float
    rms_phase_current_A: float
    max_voltage_V: float
    link_angle_min_deg: float
    link_angle_max_deg: float
    violations: list

    @property
    def limits_violated(self) -> bool:
        return bool(self.violations)

    def as_json(self):
        d = dc.asdict(self)
        d["limits_violated"] = self.limits_violated
        return d


def add_actuator_logging(builder, system, publish_period_s=0.0, names=LOGGED):
    """Log the named output ports of ``system`` (every simulator step when ``publish_period_s`` is 0)."""
    return {n: LogVectorOutput(system.GetOutputPort(n), builder, publish_period_s) for n in names}


@dc.dataclass(frozen=True)
class RowsLog:
    """Rows ``first_row`` .. ``first_row + size - 1`` of one logger's vector: the row signals
    ``names``, or (``names`` None) one signal, a row or a block of rows."""

    logger: object
    names: tuple | None
    first_row: int = 0
    size: int | None = None
    """(read back with :func:`operating_points`: ``logger.FindLog(context).data()`` holds the rows
    of every key of its LogBook, not only these)"""


class LogBook:
    """Every signal a diagram logs, in one Drake ``VectorLogSink`` fed by one ``Multiplexer``.

    A logger is an event per simulator step, and a diagram logs a dozen ports: ``add`` them here
    while building, then ``build()`` adds the one multiplexer and logger and returns the
    ``RowsLog`` of each key (what :func:`operating_points` reads). The samples are those of one
    logger per port: the same times and values."""

    def __init__(self, builder):
        self.builder = builder
        self._entries = {}
        self.logs = None

    def __contains__(self, key):
        return key in self._entries

    def add(self, key: str, port, names=None):
        """Log ``port`` under ``key``: as the row signals ``names``, or as one signal (``names``
        None: a row, or a block of rows)."""
        if self.logs is not None:
            raise RuntimeError(f"log {key!r}: this LogBook is already built")
        if names is not None and port.size() != len(names):
            raise ValueError(f"port {port.get_name()!r} has {port.size()} rows, names has {len(names)}")
        self._entries[key] = (port, None if names is None else tuple(names))

    def build(self) -> dict:
        """Add the multiplexer and the logger; key -> :class:`RowsLog`."""
        ports = [port for port, _ in self._entries.values()]
        if not ports:
            self.logs = {}
            return self.logs
        mux = self.builder.AddNamedSystem("logged_signals", Multiplexer([p.size() for p in ports]))
        for k, port in enumerate(ports):
            self.builder.Connect(port, mux.get_input_port(k))
        logger = LogVectorOutput(mux.get_output_port(), self.builder)
        logger.set_name("signal_log")
        self.logs, row = {}, 0
        for key, (port, names) in self._entries.items():
            self.logs[key] = RowsLog(logger, names, row, port.size())
            row += port.size()
        return self.logs


def operating_points(loggers, context) -> OperatingPoints:
    """Read back ``loggers`` (name -> logger, or any key -> :class:`RowsLog`) after a run."""
    signals = {}
    time_s = None
    data_of = {}  # one read per logger (a LogBook's keys share one)
    for name, logger in loggers.items():
        sink = logger.logger if isinstance(logger, RowsLog) else logger
        if id(sink) not in data_of:
            log = sink.FindLog(context)
            data_of[id(sink)] = log.data()
            time_s = log.sample_times()
        data = data_of[id(sink)]
        if isinstance(logger, RowsLog):
            size = data.shape[0] - logger.first_row if logger.size is None else logger.size
            data = data[logger.first_row:logger.first_row + size]
            if logger.names is not None:
                signals.update(zip(logger.names, data, strict=True))
                continue
        signals[name] = data[0] if data.shape[0] == 1 else data
    return OperatingPoints(np.asarray(time_s), signals)


def check_limits(points: OperatingPoints, limits: ActuatorLimits, actuator: Actuator) -> LimitReport:
    """Compare every logged sample with the limits; each breach is one line in ``violations``."""
    T = np.abs(points["link_torque_Nm"])
    w = np.abs(points["link_speed_rad_per_s"])
    # The current is held over each step while the speed moves on: check the bus power at both
    # ends of every step.
    P = np.concatenate([points["electrical_power_W"], end_of_step_power(points, actuator)])
    i = points["phase_current_A"]
    v = points["voltage_V"]
    theta = np.degrees(points["link_angle_rad"])
    v_max = actuator.dc_voltage_V / np.sqrt(3.0)
    checks = [
        ("link torque", T, limits.torque_Nm, "N m"),
        ("link speed", w, limits.link_speed_rad_per_s, "rad/s"),
        ("electrical power (driving)", P, limits.power_max_W, "W"),
        ("electrical power (regenerating)", -P, -limits.power_min_W, "W"),
        ("phase current (peak)", i, limits.current_A, "A"),
        ("phase voltage", v, v_max, "V"),
    ]
    violations = []
    for name, values, bound, unit in checks:
        over = values > bound * (1 + TOLERANCE)
        if over.any():
            k = int(np.argmax(over)) % len(points.time_s)
            violations.append(f"{name} {values.max():.6g} {unit} exceeds {bound:.6g} {unit} "
                              f"(first at t = {points.time_s[k]:.4f} s)")
    lo, hi = limits.angle_min_deg, limits.angle_max_deg
    for word, beyond, worst, bound in (("below", theta < lo - ANGLE_TOLERANCE_DEG, theta.min(), lo),
                                       ("exceeds", theta > hi + ANGLE_TOLERANCE_DEG, theta.max(), hi)):
        if beyond.any():
            violations.append(f"link angle {worst:.6g} deg {word} {bound:.6g} deg "
                              f"(first at t = {points.time_s[int(np.argmax(beyond))]:.4f} s)")
    rms = float(np.sqrt(np.mean(i**2)))
    window_rms = windowed_rms(points.time_s, i, actuator.thermal_window_s)
    if window_rms is not None and window_rms > actuator.current_continuous_A * (1 + TOLERANCE):
        violations.append(f"phase current (rms over {actuator.thermal_window_s:g} s) "
                          f"{window_rms:.4g} A exceeds the continuous rating "
                          f"{actuator.current_continuous_A:.4g} A")
    return LimitReport(
        max_abs_torque_Nm=float(T.max()), max_abs_link_speed_rad_per_s=float(w.max()),
        max_power_W=float(P.max()), min_power_W=float(P.min()), max_phase_current_A=float(i.max()),
        rms_phase_current_A=rms, max_voltage_V=float(v.max()),
        link_angle_min_deg=float(theta.min()), link_angle_max_deg=float(theta.max()),
        violations=violations)


def windowed_rms(t, x, window_s):
    """Largest RMS of ``x`` over any window of ``window_s`` seconds; None for shorter runs."""
    if t[-1] - t[0] < window_s:
        return None
    c = np.concatenate([[0.0], np.cumsum(x[:-1] ** 2 * np.diff(t))])
    tt = t
    j = np.searchsorted(tt, tt + window_s)
    ok = j < len(tt)
    mean_sq = (c[j[ok]] - c[ok]) / (tt[j[ok]] - tt[ok])
    return float(np.sqrt(mean_sq.max()))


def end_of_step_power(points: OperatingPoints, actuator: Actuator) -> np.ndarray:
    """Bus power of each step's held current at the speed reached at the end of that step."""
    model = PmsmModel(actuator)
    i = points["q_current_A"][:-1]
    w = points["link_speed_rad_per_s"][1:]
    return np.array([model.evaluate(a, b).electrical_power_W for a, b in zip(i, w, strict=True)])


def envelope(limits: ActuatorLimits, actuator: Actuator, n=201):
    """The torque-speed envelope: for link speeds in +-w_max, the largest driving and braking link
    torques inside the torque, current and electrical-power limits (from the loss model)."""
    model = PmsmModel(actuator)
    w = np.linspace(-limits.link_speed_rad_per_s, limits.link_speed_rad_per_s, n)
    t_hi, t_lo = [], []
    for wk in w:
        lo, hi = model.current_limits(wk)
        lo, hi = max(lo, -limits.current_A), min(hi, limits.current_A)
        # Torque is monotonic in current; scan the admissible band finely at this speed.
        i = np.linspace(lo, hi, 801)
        p = np.array([model.evaluate(x, wk).electrical_power_W for x in i])
        ok = (p <= limits.power_max_W) & (p >= limits.power_min_W)
        t = np.array([model.evaluate(x, wk).link_torque_Nm for x in i[ok]])
        t = np.clip(t, -limits.torque_Nm, limits.torque_Nm)
        t_hi.append(t.max())
        t_lo.append(t.min())
    return w, np.array(t_lo), np.array(t_hi)


def plot_envelope(points_list, limits: ActuatorLimits, actuator: Actuator, labels=None, ax=None):
    """Torque against link speed for one or more runs, with the envelope (seed Fig 4.16)."""
    import matplotlib.pyplot as plt  # the backend is the caller's (the CLI selects Agg)

    if ax is None:
        _, ax = plt.subplots(figsize=(6, 4.5))
    for k, pts in enumerate(points_list):
        label = labels[k] if labels else None
        ax.plot(pts["link_speed_rad_per_s"], pts["link_torque_Nm"], ".", ms=1.5, label=label)
    w, lo, hi = envelope(limits, actuator)
    ax.plot(w, hi, "k-", lw=1.2, label="envelope")
    ax.plot(w, lo, "k-", lw=1.2)
    ax.axvline(limits.link_speed_rad_per_s, color="k", ls="--", lw=0.8)
    ax.axvline(-limits.link_speed_rad_per_s, color="k", ls="--", lw=0.8)
    ax.set_xlabel("link speed (rad/s)")
    ax.set_ylabel("link torque (N m)")
    ax.set_title(f"torque-speed envelope: +-{limits.torque_Nm:.0f} N m, "
                 f"{limits.power_max_W:.0f} / {limits.power_min_W:.0f} W")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=7, markerscale=6)
    return ax


def suspension_travel_m(corner, deflection_m, pitch_rad=None, roll_rad=None, mirror: float = 1.0):
    """``(travel_m, height_m)``: the wheel centre H's travel relative to the chassis from the design
    pose (jounce, positive in bump: what the stops limit) and the height of the sprung reference
    point ``sprung_cm_m`` over H in the chassis frame S, from the logged ``suspension_deflection_m``
    (the vertical z_cm - z_H).

    On a slider (the quarter car: ``pitch_rad`` None) the two are the same vertical. On the full
    car's body the logged deflection is in the world's vertical; with the body pitched by theta and
    rolled by phi it is cos(theta) (sin(phi) m (y_cm - y_H) + cos(phi) (z_cm - z_H)) in S
    (:mod:`savgs_drake.systems.suspension_forces`, ``mirror`` m = -1 on the right), solved for
    z_cm - z_H with H's lateral place at the design pose (its scrub over the travel moves the
    result by less than 0.1 mm at 3 deg of roll)."""
    d = np.asarray(deflection_m, dtype=float)
    (cm_y, cm_z), (h_y, h_z) = corner.sprung_cm_m, corner.hardpoints_m.H
    if pitch_rad is None:
        height = d
    else:
        height = ((d / np.cos(pitch_rad) - np.sin(roll_rad) * mirror * (cm_y - h_y))
                  / np.cos(roll_rad))
    return (cm_z - h_z) - height, height


def check_travel(name: str, time_s, travel_m, height_m, corner) -> list:
    """One line per breach in ``travel_m`` of ``corner``'s bump or rebound stop, and one if the
    body's reference point goes below the wheel centre (``height_m`` < 0), each naming the corner
    ``name``, the worst value, the stop and the first time."""
    t = np.asarray(time_s)
    out = []
    for what, beyond, worst, stop in (
            ("bump", travel_m > corner.bump_stop_m, float(np.max(travel_m)), corner.bump_stop_m),
            ("rebound", -travel_m > corner.rebound_stop_m, float(-np.min(travel_m)),
             corner.rebound_stop_m)):
        if beyond.any():
            out.append(f"{name}: suspension travel {worst:.4g} m in {what} passes the {what} stop "
                       f"at {stop:.4g} m (first at t = {t[int(np.argmax(beyond))]:.4f} s)")
    below = height_m < 0
    if below.any():
        out.append(f"{name}: the body's reference point is {-float(np.min(height_m)):.4g} m below "
                   f"the wheel centre (first at t = {t[int(np.argmax(below))]:.4f} s)")
    return out
