"""Full-car analysis on the Drake plant: trim with all links held at an angle (seed 3.1.6)."""

import dataclasses as dc
import math

import numpy as np

from savgs_drake.params import GRAVITY_M_PER_S2
from savgs_drake.systems.full_car_plant import CORNERS, make_full_car_plant
from savgs_drake.trim import Trim, force_outputs, newton_fixed_point, zero_inputs


def supported_weight_N(handles) -> float:
    """Total weight on the four tyres: body plus every corner's unsprung mass, linkage and mount."""
    plant = handles.plant
    ctx = plant.CreateDefaultContext()
    return float(plant.CalcTotalMass(ctx) * GRAVITY_M_PER_S2)


def trim_full_car(link_angle_deg: float = 90.0, *, link_drive: str = "velocity",
                  damper_model: str = "linear", tol: float = 1e-8, max_iter: int = 25,
                  **plant_kwargs) -> Trim:
    """Static equilibrium of the full car with every link at ``link_angle_deg`` (0..180): the fixed
    point of Drake's discrete update, by Newton on body heave/pitch/roll, the corners' wishbone and
    hub angles and the four link holding torques."""
    if not 0.0 <= link_angle_deg <= 180.0:
        raise ValueError(f"link_angle_deg = {link_angle_deg!r} is outside the allowed range [0, 180]")
    diagram, h = make_full_car_plant(link_drive=link_drive, damper_model=damper_model, **plant_kwargs)
    context = diagram.CreateDefaultContext()
    zero_inputs(diagram, context)
    plant = h.plant
    pc = plant.GetMyMutableContextFromRoot(context)
    nq, nv = plant.num_positions(), plant.num_velocities()
    q0 = np.zeros(nq)
    theta = math.radians(link_angle_deg)
    for c in CORNERS:
        q0[h.q_index[f"{c}/single_link_pivot"]] = theta
    weight = supported_weight_N(h)
    q0[h.q_index["heave"]] = -weight / (4 * h.corner_params["front"].tyre.stiffness_N_per_m)
    unknown = [h.q_index[j] for j in ("heave", "pitch", "roll")] + [
        h.q_index[f"{c}/{j}"] for c in CORNERS
        for j in ("lower_wishbone_pivot", "lower_ball_joint", "upper_wishbone_pivot")
        if f"{c}/{j}" in h.q_index]
    n = len(unknown)

    def set_torques(torques):
        for c, t in zip(CORNERS, torques, strict=True):
            if link_drive == "velocity":
                src = h.holding_torque_sources[c]
                src.get_mutable_source_value(src.GetMyMutableContextFromRoot(context)).SetAtIndex(0, t)
            else:
                diagram.GetInputPort(f"{c}_link_torque_Nm").FixValue(context, [t])

    def residual(x):
        q = q0.copy()
        q[unknown] = x[:n]
        plant.SetPositions(pc, q)
        plant.SetVelocities(pc, np.zeros(nv))
        set_torques(x[n:])
        return plant.EvalUniquePeriodicDiscreteUpdate(pc).value()[nq:] / h.time_step_s

    x0 = np.concatenate([q0[unknown], np.zeros(len(CORNERS))])
    step = np.array([1e-6] * n + [1e-3] * len(CORNERS))
    x, r, iterations = newton_fixed_point(
        residual, x0, step, tol, max_iter,
        f"no full-car static equilibrium found at link_angle_deg = {link_angle_deg}")
    residual(x)
    outputs = force_outputs(h.forces, context, CORNERS)
    return Trim(model="full_car", angle_deg=float(link_angle_deg), link_drive=h.link_drive,
                damper_model=h.damper_model, loop_closure=h.loop_closure,
                state=plant.GetPositionsAndVelocities(pc).copy(),
                link_torque_Nm={c: float(t) for c, t in zip(CORNERS, x[n:], strict=True)},
                tyre_force_N={c: outputs[f"{c}_tyre_force_N"] for c in CORNERS},
                supported_weight_N=weight, residual=float(np.max(np.abs(r))),
                iterations=iterations, outputs=outputs, diagram=diagram, handles=h,
                context=context)


FCL_ROAD_RATES = [f"{c}_road_height_rate_m_per_s" for c in CORNERS]
FCL_INPUTS = FCL_ROAD_RATES + ["pitch_torque_Nm", "roll_torque_Nm"] + [
    f"{c}_link_rate_rad_per_s" for c in CORNERS]
FCL_OUTPUTS = ([f"{c}_sprung_acceleration_m_per_s2" for c in CORNERS]
               + [f"{c}_tyre_deflection_m" for c in CORNERS]
               + [f"{c}_suspension_deflection_m" for c in CORNERS]
               + ["heave_acceleration_m_per_s2", "pitch_acceleration_rad_per_s2",
                  "roll_acceleration_rad_per_s2"])


def linearise_full_car(angle_deg: float = 90.0, *, cutoff_hz: float = 100.0,
                       time_step_s: float = None, road_input: str = "rate",
                       rate_filter_hz: float = 100.0, front=None, rear=None,
                       loop_closure: str = "ball"):
    """FCL: Drake's linearisation of the velocity-driven full car at the trim, reduced to a
    continuous model as the corner's (:mod:`savgs_drake.linearise`): inputs ``FCL_INPUTS``, outputs
    ``FCL_OUTPUTS``; the four road heights become (integrator) states.

    ``road_input="height"`` instead takes the four road heights as inputs (the thesis's F-SAVGS
    disturbances, seed 5.3.2) and feeds the tyre-damping road-rate path through a filtered
    derivative s / (s / (2 pi rate_filter_hz) + 1): no integrator the controller cannot reach.
    ``front``, ``rear``: corner parameters instead of the packaged ones (e.g. a damper coefficient
    equivalent on a given road)."""
    if road_input not in ("rate", "height"):
        raise ValueError(f"road_input = {road_input!r} is not one of ['rate', 'height']")
    from pydrake.systems.primitives import Linearize

    from savgs_drake.linearise import (
        LINEARISATION_TIME_STEP_S,
        LinearCorner,
        augment_road_integrators,
        linearisation_harness,
        reduce_discrete,
    )

    h = time_step_s or LINEARISATION_TIME_STEP_S
    tr = trim_full_car(angle_deg, link_drive="velocity", time_step_s=h, front=front, rear=rear,
                       loop_closure=loop_closure)
    harness, context = linearisation_harness(
        tr.diagram, [f"{c}_road_height_m" for c in CORNERS] + FCL_INPUTS, FCL_OUTPUTS,
        zero_inputs=("longitudinal_acceleration_m_per_s2", "lateral_acceleration_m_per_s2"))
    hh = tr.handles
    hh.plant.SetPositionsAndVelocities(hh.plant.GetMyMutableContextFromRoot(context), tr.state)
    for c, src in hh.holding_torque_sources.items():
        src.get_mutable_source_value(src.GetMyMutableContextFromRoot(context)).SetAtIndex(
            0, tr.link_torque_Nm[c])
    lin = Linearize(harness, context, equilibrium_check_tolerance=1e-6)
    Ad, Bd, Cd, Dd = lin.A(), lin.B(), lin.C(), lin.D()
    A, B, C, D, _ = reduce_discrete(Ad, Bd, Cd, Dd, h, cutoff_hz)
    # The four road heights stay states: the car tilted rigidly with its road is seen (weakly,
    # ||C v|| / ||C|| ~ 1e-4) through gravity, and a warped road really loads the springs, so no
    # integrator is unobservable here (unlike the corner's common heave).
    k = len(CORNERS)
    if road_input == "height":
        A, B, C, D = _filtered_road_rate(A, B, C, D, k, 2 * np.pi * rate_filter_hz)
        inputs = [f"{c}_road_height_m" for c in CORNERS] + FCL_INPUTS[k:]
    else:
        A, B, C, D = augment_road_integrators(A, B, C, D, n_roads=k)
        inputs = list(FCL_INPUTS)
    return LinearCorner(corner="full_car", angle_deg=float(angle_deg), A=A, B=B, C=C, D=D,
                        inputs=inputs, outputs=list(FCL_OUTPUTS),
                        discrete=(Ad, Bd, Cd, Dd, h), cutoff_hz=cutoff_hz, n_roads=len(CORNERS))


def _filtered_road_rate(A, B, C, D, k, wf):
    """Inputs [z (k), zdot (k), others] -> [z (k), others], zdot = wf (z - x_f), x_f' = wf (z - x_f)."""
    n = A.shape[0]
    Bz, Bzd, Bo = B[:, :k], B[:, k:2 * k], B[:, 2 * k:]
    Dz, Dzd, Do = D[:, :k], D[:, k:2 * k], D[:, 2 * k:]
    Aa = np.block([[A, -wf * Bzd], [np.zeros((k, n)), -wf * np.eye(k)]])
    Ba = np.block([[Bz + wf * Bzd, Bo], [wf * np.eye(k), np.zeros((k, Bo.shape[1]))]])
    Ca = np.hstack([C, -wf * Dzd])
    Da = np.hstack([Dz + wf * Dzd, Do])
    return Aa, Ba, Ca, Da


@dc.dataclass
class FullCarRun:
    config: object
    time_s: np.ndarray
    signals: dict
    metrics: dict


def prepare_full_car(config, *, front=None, rear=None, design=None):
    """What the builder needs for ``config``: ``(trim, design)``: the car's trim at 90 deg and the
    scheme's design (Q1-SAVGS: both axles' quarter-car designs; F-SAVGS: the full-car design of
    ``config.hinf_weights``), unless ``design`` is given."""
    from savgs_drake.design import full_car_design, quarter_car_design

    config.validate()
    tr = trim_full_car(90.0, link_drive="velocity", damper_model=config.damper_model,
                       front=front, rear=rear)
    if design is None and config.scheme == "q1-savgs":
        design = {axle: quarter_car_design(axle) for axle in ("front", "rear")}
    elif design is None and config.scheme == "f-savgs":
        design = full_car_design(config.hinf_weights or None)
    return tr, design


def simulate_full_car(config, *, front=None, rear=None, trim=None, design=None) -> FullCarRun:
    """Simulate a full-car scheme from the trim and compute the chapter-5 metrics (``front``,
    ``rear``: corner parameters instead of the packaged ones; ``trim``, ``design``: computed by
    :func:`prepare_full_car` when not given)."""
    from pydrake.systems.analysis import Simulator

    from savgs_drake import metrics as mt
    from savgs_drake.diagrams.full_car import make_full_car_diagram
    from savgs_drake.inner_loop import SimulationDiverged
    from savgs_drake.monitor import OperatingPoints, check_limits, operating_points
    from savgs_drake.params import load_actuator, load_inner_loop

    if trim is None or (design is None and config.scheme != "passive"):
        computed, design = prepare_full_car(config, front=front, rear=rear, design=design)
        trim = trim or computed
    diagram, handles = make_full_car_diagram(config, trim=trim, design=design, front=front,
                                             rear=rear)
    context = diagram.CreateDefaultContext()
    handles.start(context)
    Simulator(diagram, context).AdvanceTo(config.road.duration_s)
    pts = operating_points(handles.loggers, context)
    sig, t = pts.signals, pts.time_s
    for name, values in sig.items():
        if not np.all(np.isfinite(values)):
            raise SimulationDiverged(f"{config.scheme} on {config.road.kind}: {name} is not finite")
    dt = float(t[1] - t[0])
    road = config.road
    m = {"scheme": config.scheme, "road": road.kind, "seed": road.seed,
         "speed_kmh": road.bump_speed_kmh if road.kind == "bump-left" else road.speed_kmh,
         "duration_s": road.duration_s}
    m["rci_m_per_s2"] = [mt.rms(sig[f"{c}_sprung_acceleration_m_per_s2"]) for c in CORNERS]
    m["tyre_deflection_peak_m"] = [
        float(np.max(np.abs(sig[f"{c}_tyre_deflection_m"] - sig[f"{c}_tyre_deflection_m"][0])))
        for c in CORNERS]
    m["rhi_m"] = [mt.rms(sig[f"{c}_tyre_deflection_m"] - sig[f"{c}_tyre_deflection_m"][0])
                  for c in CORNERS]
    m["suspension_travel_range_m"] = [float(np.ptp(sig[f"{c}_suspension_deflection_m"]))
                                      for c in CORNERS]
    for key in ("heave_acceleration_m_per_s2", "pitch_acceleration_rad_per_s2",
                "roll_acceleration_rad_per_s2"):
        m[f"rms_{key}"] = mt.rms(sig[key])
    # MCI, seed eq. 5.2-5.3: rms of the root-sum-square of pitch and roll accelerations.
    m["mci_rad_per_s2"] = mt.rms(np.hypot(sig["pitch_acceleration_rad_per_s2"],
                                          sig["roll_acceleration_rad_per_s2"]))
    psd_2hz = []
    for c in CORNERS:
        f, pxx = mt.psd(sig[f"{c}_sprung_acceleration_m_per_s2"], dt, 4.0)
        band = (f >= 1.5) & (f <= 2.5)
        psd_2hz.append(float(np.mean(pxx[band])))
    m["acc_psd_2hz_m2_per_s4_per_hz"] = psd_2hz
    m["link_angle_range_deg"] = [[float(np.degrees(sig[f"{c}_link_angle_rad"].min())),
                                  float(np.degrees(sig[f"{c}_link_angle_rad"].max()))]
                                 for c in CORNERS]
    if config.scheme == "passive":
        m.update(power_mean_W=[0.0] * 4, power_peak_W=[0.0] * 4, limits_violated=False,
                 violations=[])
    else:
        actuator, inner = load_actuator(), load_inner_loop(config.inner_profile)
        violations, means, peaks = [], [], []
        for c in CORNERS:
            sub = OperatingPoints(t, {k.removeprefix(f"{c}_"): v for k, v in sig.items()
                                      if k.startswith(f"{c}_")})
            rep = check_limits(sub, inner.limits, actuator)
            violations += [f"{c}: {v}" for v in rep.violations]
            means.append(float(np.mean(sub["electrical_power_W"])))
            peaks.append(float(np.max(sub["electrical_power_W"])))
        m.update(power_mean_W=means, power_peak_W=peaks, limits_violated=bool(violations),
                 violations=violations)
    return FullCarRun(config, t, sig, m)
