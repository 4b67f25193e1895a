"""Measurements of the actuator + inner position loop on a loaded corner.

* :func:`run_reference`: simulate the rig from the trim for a sampled link-angle reference;
* :func:`measure_bandwidth`: sine dwells of the reference around the trim; the link-velocity
  response |w / w_ref| (= |theta / theta_ref|) is read by a least-squares fit of the fundamental
  over whole periods, and the -3 dB frequency interpolated;
* :func:`energy_balance`: bus energy against the plant's link work plus every loss;
* :func:`aggressive_reference`: the standard aggressive test (steps of +-90 deg, a 30 Hz chirp and
  a random walk), seeded.
"""

import dataclasses as dc
import math

import numpy as np
from pydrake.systems.analysis import Simulator

from savgs_drake.analysis.monitor import (
    LimitReport,
    OperatingPoints,
    check_limits,
    operating_points,
    plot_envelope,
)
from savgs_drake.analysis.trim import trim
from savgs_drake.diagrams.inner_loop_rig import make_inner_loop_rig
from savgs_drake.params import Actuator, Corner, InnerLoop, load_actuator, load_corner, load_inner_loop
from savgs_drake.reporting.atomic import atomic_savefig
from savgs_drake.systems.actuated_corner import start_at_trim
from savgs_drake.systems.pmsm_actuator import PmsmModel

TRIM_ANGLE_DEG = 90.0


class SimulationDiverged(RuntimeError):
    """A simulated signal became non-finite or left the physically possible range."""


@dc.dataclass
class RigRun:
    points: OperatingPoints
    limits: LimitReport
    trim_torque_Nm: float


def _setup(corner, actuator, inner):
    params = load_corner(corner) if isinstance(corner, str) else corner
    actuator = actuator or load_actuator()
    inner = inner or load_inner_loop("full_car")
    return params, actuator, inner


def run_reference(t_s, theta_ref_rad, *, corner: str | Corner = "rear",
                  actuator: Actuator = None, inner: InnerLoop = None,
                  damper_model: str = "nonlinear") -> RigRun:
    """Simulate the loaded corner following ``theta_ref_rad`` sampled at ``t_s`` (from the trim)."""
    params, actuator, inner = _setup(corner, actuator, inner)
    diagram, handles = make_inner_loop_rig(params, actuator, inner, t_s, theta_ref_rad,
                                           damper_model=damper_model)
    context = diagram.CreateDefaultContext()
    tr = start_at_trim(handles.actuated, context, trim(params, TRIM_ANGLE_DEG, link_drive="torque",
                                                      damper_model=damper_model))
    Simulator(diagram, context).AdvanceTo(float(t_s[-1]))
    points = operating_points(handles.loggers, context)
    for name, values in points.signals.items():
        if not np.all(np.isfinite(values)):
            raise SimulationDiverged(f"{name} became non-finite")
    return RigRun(points, check_limits(points, inner.limits, actuator),
                  tr.link_torque_Nm[params.name])


def sine_response(points: OperatingPoints, f_hz, t_start_s):
    """Complex amplitude ratio of the fundamental at ``f_hz``: link angle over reference."""
    t = points.time_s
    keep = t >= t_start_s
    n_periods = math.floor((t[keep][-1] - t_start_s) * f_hz)
    keep &= t < t_start_s + n_periods / f_hz
    basis = np.column_stack([np.sin(2 * np.pi * f_hz * t[keep]), np.cos(2 * np.pi * f_hz * t[keep]),
                             np.ones(keep.sum())])

    def phasor(y):
        a, b, _ = np.linalg.lstsq(basis, y[keep], rcond=None)[0]
        return complex(a, b)

    return phasor(points["link_angle_rad"]) / phasor(points["angle_reference_clamped_rad"])


def measure_bandwidth(corner: str | Corner = "rear", *, amplitude_deg=1.0,
                      frequencies_hz=(1.0, 4.0, 8.0, 12.0, 15.0, 18.0, 21.0, 25.0, 30.0, 40.0),
                      actuator=None, inner=None):
    """Small-signal link-velocity bandwidth (Hz) of the loaded corner, and the measured response.

    Returns ``(bandwidth_hz, frequencies_hz, gains)``; gains are complex |theta/theta_ref|."""
    gains = []
    for f in frequencies_hz:
        settle = max(0.2, 3.0 / f)
        duration = settle + max(0.2, 6.0 / f)
        t = np.arange(0.0, duration + 1e-9, 5e-4)
        ref = math.radians(TRIM_ANGLE_DEG) + math.radians(amplitude_deg) * np.sin(2 * np.pi * f * t)
        run = run_reference(t, ref, corner=corner, actuator=actuator, inner=inner)
        if run.limits.limits_violated:
            raise RuntimeError(f"bandwidth test at {f} Hz broke a limit: {run.limits.violations}")
        gains.append(sine_response(run.points, f, settle))
    gains = np.array(gains)
    mag_db = 20 * np.log10(np.abs(gains))
    below = np.nonzero(mag_db < -3.0)[0]
    if len(below) == 0:
        raise RuntimeError("the response never fell 3 dB below the reference: extend the sweep")
    k = below[0]
    if k == 0:
        raise RuntimeError("already 3 dB down at the lowest test frequency")
    f0, f1 = frequencies_hz[k - 1], frequencies_hz[k]
    m0, m1 = mag_db[k - 1], mag_db[k]
    bw = math.exp(math.log(f0) + (math.log(f1) - math.log(f0)) * (-3.0 - m0) / (m1 - m0))
    return bw, np.array(frequencies_hz), gains


def energy_balance(points: OperatingPoints, actuator: Actuator = None):
    """Energy balance of a run: electrical energy in = work done on the link + all losses.

    The drive holds its current over each plant step while the link moves by the plant's angle
    increment; over step k the link turns at the mean speed w_k = (theta_k+1 - theta_k) / h. The
    bus energy and the losses of the step are the actuator model's at (i_k, w_k); the link work is
    what the plant received, torque_k x (theta_k+1 - theta_k). Their mismatch, normalised by the
    energy throughput (integral of |P_bus|), is ``relative_error``. The left-point sums of the
    sampled port values are returned too (``sampled_*``): at 1 ms they differ from the above by
    about J h integral(alpha^2), the price of sampling a fast-moving link.
    """
    model = PmsmModel(actuator or load_actuator())
    t = points.time_s
    dt = np.diff(t)
    dtheta = np.diff(points["link_angle_rad"])
    i = points["q_current_A"][:-1]
    ops = [model.evaluate(a, b) for a, b in zip(i, dtheta / dt, strict=True)]
    p_bus = np.array([op.electrical_power_W for op in ops])
    losses = np.array([op.loss_power_W for op in ops])
    work = float(np.sum(points["link_torque_Nm"][:-1] * dtheta))
    e_bus = float(np.sum(p_bus * dt))
    e_loss = float(np.sum(losses * dt))
    scale = float(np.sum(np.abs(p_bus) * dt))
    return {"electrical_energy_J": e_bus, "link_work_J": work, "losses_J": e_loss,
            "relative_error": abs(e_bus - work - e_loss) / scale,
            "sampled_electrical_energy_J": float(np.sum(points["electrical_power_W"][:-1] * dt)),
            "sampled_losses_J": float(np.sum(points["losses_W"][:, :-1].sum(axis=0) * dt))}


def aggressive_reference(seed: int = 0, *, duration_s: float = 6.0, dt_s: float = 1e-3):
    """Steps of +-90 deg, a 0.5-30 Hz chirp of +-40 deg and a random walk, about 90 deg (rad).

    The random walk is the only random part; it is drawn from ``numpy.random.default_rng(seed)``,
    which gives the same numbers on every machine."""
    t = np.arange(0.0, duration_s + 1e-12, dt_s)
    mid = math.pi / 2
    ref = np.full_like(t, mid)
    third = duration_s / 3
    steps = t < third
    k = np.floor(t[steps] / (third / 4)).astype(int)
    ref[steps] = mid + np.array([0.0, math.pi / 2, -math.pi / 2, 0.0])[np.clip(k, 0, 3)]
    chirp = (t >= third) & (t < 2 * third)
    tc = t[chirp] - third
    f0, f1 = 0.5, 30.0
    phase = 2 * np.pi * (f0 * tc + (f1 - f0) * tc**2 / (2 * third))
    ref[chirp] = mid + math.radians(40.0) * np.sin(phase)
    walk = t >= 2 * third
    rng = np.random.default_rng(seed)
    steps_rw = rng.normal(0.0, math.radians(2.0), walk.sum())
    ref[walk] = mid + np.clip(np.cumsum(steps_rw), -math.pi / 2, math.pi / 2)
    return t, ref


def actuator_report(corner: str = "rear", profile: str = "full_car", *, seed: int = 0,
                    plot=None) -> dict:
    """The ``savgs-drake actuator`` numbers: measured bandwidth and the standard aggressive run."""
    actuator = load_actuator()
    inner = load_inner_loop(profile)
    bw, _, _ = measure_bandwidth(corner, actuator=actuator, inner=inner)
    t, ref = aggressive_reference(seed)
    run = run_reference(t, ref, corner=corner, actuator=actuator, inner=inner)
    balance = energy_balance(run.points, actuator)
    if plot is not None:
        _write_envelope_plot(plot, run, inner, actuator, corner)
    lim = run.limits
    return {"corner": corner, "profile": profile, "seed": seed, "bandwidth_hz": bw,
            "max_abs_torque_Nm": lim.max_abs_torque_Nm,
            "max_abs_link_speed_rad_per_s": lim.max_abs_link_speed_rad_per_s,
            "max_power_W": lim.max_power_W, "min_power_W": lim.min_power_W,
            "max_phase_current_A": lim.max_phase_current_A,
            "link_angle_min_deg": lim.link_angle_min_deg,
            "link_angle_max_deg": lim.link_angle_max_deg,
            "energy_balance_error": balance["relative_error"],
            "limits_violated": lim.limits_violated, "violations": lim.violations}


def _write_envelope_plot(path, run, inner, actuator, corner):
    import matplotlib.pyplot as plt  # the backend is the caller's (the CLI selects Agg)


    fig, ax = plt.subplots(figsize=(6, 4.5))
    plot_envelope([run.points], inner.limits, actuator, labels=[f"{corner}: aggressive run"], ax=ax)
    atomic_savefig(fig, path)
