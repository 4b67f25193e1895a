"""Measurements of the actuator + inner position loop on a loaded corner.

* :func:`run_reference`: simulate the rig from the trim for a sampled link-angle reference;
* :func:`measure_bandwidth`: sine dwells of the reference around the trim; the link-velocity
  response |w / w_ref| (= |theta / theta_ref|) is read by a least-squares fit of the fundamental
  over whole periods, and the -3 dB frequency interpolated;
* :func:`energy_balance`: bus energy from the drive's terminal quantities against the
  plant's link work plus the actuator model's losses;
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
from savgs_drake.atomic import atomic_savefig
from savgs_drake.diagrams.inner_loop_rig import make_inner_loop_rig
from savgs_drake.params import Actuator, Corner, InnerLoop, load_actuator, load_corner, load_inner_loop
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

    The three terms come from three different places, so the balance is a check and not an
    identity of the actuator model:

    * ``electrical_energy_J``, from the drive's terminal quantities, derived here from the
      parameters and not taken from :class:`PmsmModel`: with i_d = 0 and the q-axis current i_k
      (logged ``q_current_A``) held over plant step k, P_ac = 3/2 v_q i_q with
      v_q = R i_q + w_e psi and w_e = p N w_l, so the step's AC energy is exactly
      3/2 R i_k^2 h + 3/2 p psi N i_k (theta_k+1 - theta_k), whatever the speed does inside the
      step (P_ac is linear in it); the bus gives E_ac / (eta_dcac eta_dcdc) when drawing and
      E_ac eta_dcac eta_dcdc when regenerating;
    * ``link_work_J``, from the plant: the torque at the plant's actuation input (the actuated
      corner's ``link_torque_Nm``, which is wired to it and held over the step; the plant does
      not export its applied actuation) times the plant's own link-angle increment
      theta_k+1 - theta_k (Drake's discrete plant moves by h w_k+1, w its logged link speed);
      the actuator's ``mechanical_power_W`` is not used;
    * ``losses_J``: the actuator model's six losses (the only source of the heat) for the held
      current i_k at the step's mean plant speed (theta_k+1 - theta_k) / h.

    Their mismatch, normalised by the energy throughput (sum of |E_bus| over the steps), is
    ``relative_error``. It is not zero by construction: it is the bus power the model gives
    against the terminal-quantity one, plus the torque the model gives at the plant's speed
    against the torque the plant received (computed at the speed sampled at the step's start).
    The left-point sums of the sampled port values are returned too (``sampled_*``): at 1 ms they
    differ from the above by about J h integral(alpha^2), the price of sampling a fast-moving link.
    """
    a = actuator or load_actuator()
    model = PmsmModel(a)
    t = points.time_s
    dt = np.diff(t)
    dtheta = np.diff(points["link_angle_rad"])  # the plant's link motion over each step
    i = points["q_current_A"][:-1]               # the held q-axis current of each step
    # Terminal quantities: 3/2 (v_d i_d + v_q i_q) with i_d = 0, integrated over the step.
    w_e_dt = a.pole_pairs * a.gear_ratio * dtheta  # electrical angle turned, rad
    e_ac = 1.5 * (a.resistance_ohm * i * dt + w_e_dt * a.magnet_flux_Vs_per_rad) * i
    eta = a.dcac_efficiency * a.dcdc_efficiency
    e_bus_steps = np.where(e_ac >= 0, e_ac / eta, e_ac * eta)
    # The plant's work: its actuation torque over its own angle increment.
    work = float(np.sum(points["link_torque_Nm"][:-1] * dtheta))
    # The model's losses for the held current (no re-limiting) at the plant's mean step speed.
    losses = np.array([model.evaluate(x, w, current_limits=(x, x)).loss_power_W
                       for x, w in zip(i, dtheta / dt, strict=True)])
    e_bus = float(np.sum(e_bus_steps))
    e_loss = float(np.sum(losses * dt))
    scale = float(np.sum(np.abs(e_bus_steps)))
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
