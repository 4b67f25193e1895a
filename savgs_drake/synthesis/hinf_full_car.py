"""F-SAVGS: full-car H-infinity synthesis on our FCL (seed 5.3.2, Fig 5.4).

d = [four road heights, T_p, T_r] (scaled), z = [four corner accelerations, four tyre deflections,
heave, pitch and roll accelerations, four link rates] (weighted), y = [four suspension deflections,
heave, pitch and roll accelerations] (pre-weighted, absorbed into the controller), u = four link
rates. The synthesis plant carries, per corner, the inner-loop lag, the sampling delay and the
washout of the integrated link reference, as the quarter-car design does.
"""

import dataclasses as dc
from pathlib import Path

import control
import numpy as np

from savgs_drake.params import _check, _positive, load_model_yaml
from savgs_drake.synthesis.hinf import (
    PeakGain,
    Zpk,
    actuation_model,
    solve_hinf,
    verification_json,
    with_link_washout,
)

N_CORNERS = 4
N_CAR_MEASUREMENTS = 7
"""F-SAVGS's measurements: four suspension deflections, heave, pitch and roll accelerations."""


@dc.dataclass
class FullCarWeights:
    """F-SAVGS weights (seed 5.3.2); the values live in ``hinf_full_car.yaml`` (the seed set,
    :func:`load_full_car_weights`'s default) and ``hinf_full_car_road_holding.yaml``."""

    w_t: Zpk
    w_za: Zpk
    w_rot: Zpk
    w_vsl: Zpk
    w_sd: Zpk
    w_rot_meas: Zpk
    w_heave_meas: Zpk
    road_rate_scale_m_per_s: float
    road_corner_hz: float
    """Road disturbances enter as rates: z_r = scale / (s + 2 pi corner) d, the ISO 8608 shape
    (height ~ 1/frequency) with a leak instead of the pure integrator no controller could stabilise."""
    torque_scale_Nm: float
    measurement_noise: float
    inner_loop_lag_hz: float
    loop_delay_s: float
    link_washout_hz: float
    gamma_max: float

    def validate(self):
        for key in ("w_t", "w_za", "w_rot", "w_vsl", "w_sd", "w_rot_meas", "w_heave_meas"):
            getattr(self, key).validate(key)
        _positive("road_rate_scale_m_per_s", self.road_rate_scale_m_per_s, 10.0)
        _positive("road_corner_hz", self.road_corner_hz, 10.0)
        _positive("torque_scale_Nm", self.torque_scale_Nm, 1e5)
        _positive("measurement_noise", self.measurement_noise, 1.0)
        _check("inner_loop_lag_hz", self.inner_loop_lag_hz, 0.0, 1e3)
        _check("loop_delay_s", self.loop_delay_s, 0.0, 0.05)
        _check("link_washout_hz", self.link_washout_hz, 0.0, 5.0)
        _check("gamma_max", self.gamma_max, 1.0, 1e8)
        return self


def load_full_car_weights(path: str | Path | None = None) -> FullCarWeights:
    return load_model_yaml(FullCarWeights, path or None, "hinf_full_car")


@dc.dataclass
class FullCarDesign:
    gamma: float
    """Design gamma (1.1 x optimum), verified as for the quarter car (:func:`hinf.solve_hinf`)."""
    gamma_opt: float
    """Smallest verified gamma."""
    K_inf: control.StateSpace
    """hinfsyn's controller, input the pre-weighted measurements (the K of F_l(P, K))."""
    K: control.StateSpace
    """Implemented controller, SI: inputs [4 suspension deflections (m), heave (m/s^2), pitch and
    roll (rad/s^2) accelerations] (deviations from trim), outputs 4 link rates (rad/s)."""
    P: control.StateSpace
    weights: FullCarWeights
    closed_loop: PeakGain
    """The measured norm of F_l(P, K_inf) that verified ``gamma``."""
    iterations: int
    unstable_poles_dropped: int = 0
    """Right-half-plane poles of the central controller left out (:func:`hinf.solve_hinf`)."""
    n_measurements = N_CAR_MEASUREMENTS
    n_controls = N_CORNERS

    def as_json(self):
        return {"gamma": self.gamma, "gamma_opt": self.gamma_opt, "controller_order": self.K.nstates,
                "hinfsyn_order": self.K_inf.nstates, "generalised_plant_order": self.P.nstates,
                **verification_json(self)}


def _named(zpk: Zpk, inp, out):
    s = zpk.ss()
    return control.ss(s.A, s.B, s.C, s.D, inputs=[inp], outputs=[out])


def road_shaping(w: FullCarWeights) -> control.StateSpace:
    """One road height from its unit white rate: scale / (s + 2 pi corner)."""
    return control.ss(control.tf([w.road_rate_scale_m_per_s], [1.0, 2 * np.pi * w.road_corner_hz]))


def independent_roads(w: FullCarWeights) -> control.StateSpace:
    """The F-SAVGS road model: four independent shaped heights, one per corner."""
    return control.append(*([road_shaping(w)] * N_CORNERS))


def _passed(n):
    """n channels straight through (a static identity)."""
    return control.ss(np.zeros((0, 0)), np.zeros((0, n)), np.zeros((n, 0)), np.eye(n))


def generalised_plant(fcl_height, w: FullCarWeights, road: control.StateSpace | None = None,
                      road_measurement_noise: float = 0.0):
    """P with inputs [d (road), d (torques), e1..e7 (e8.. with road measurements), u1..u4] and
    outputs [z1..z15, y1..y7 (y8..)]; ``fcl_height`` is
    :func:`savgs_drake.linear.full_car.linearise_full_car` with ``road_input="height"``. ``road``
    maps the road disturbances (unit, white) to the four corner heights in :data:`CORNERS` order
    and, in further outputs, what a road sensor measures (each one more measurement, with white
    noise of intensity ``road_measurement_noise`` ^ 2); default :func:`independent_roads`
    (d1..d4), so d5, d6 are the torques. A preview design's road model ties the rear heights to
    the front ones, or all four to a sensor's (:mod:`savgs_drake.synthesis.h2_preview`)."""
    road = independent_roads(w) if road is None else road
    n_sensed = road.noutputs - N_CORNERS
    if n_sensed < 0:
        raise ValueError(f"road: {road.noutputs} outputs; the road model must give {N_CORNERS} heights")
    if n_sensed and not road_measurement_noise > 0:
        raise ValueError(f"road_measurement_noise = {road_measurement_noise!r}: a road model with "
                         "measured outputs needs their noise (> 0)")
    G = control.ss(fcl_height.A, fcl_height.B, fcl_height.C, fcl_height.D)
    if w.link_washout_hz > 0:
        G = with_link_washout(G, w.link_washout_hz, count=N_CORNERS)
    for k in range(6, 6 + N_CORNERS):
        G = actuation_model(G, w.inner_loop_lag_hz, w.loop_delay_s, k=k)
    one = control.ss(np.zeros((0, 0)), np.zeros((0, 1)), np.zeros((1, 0)), [[1.0]])
    rest = G.ninputs - N_CORNERS  # the torques and the link rates
    if n_sensed:
        # The sensed outputs pass G by: its inputs become [heights, torques, u, sensed], which
        # the road block's [heights, sensed, torques, u] are reordered into.
        G = control.append(G, _passed(n_sensed))
        order = (list(range(N_CORNERS)) + list(range(N_CORNERS + n_sensed, G.ninputs))
                 + list(range(N_CORNERS, N_CORNERS + n_sensed)))
        G = control.series(control.ss(np.zeros((0, 0)), np.zeros((0, G.ninputs)),
                                      np.zeros((G.ninputs, 0)), np.eye(G.ninputs)[order]), G)
    G = control.series(control.append(*([road] + [one] * rest)), G)
    n_d = road.ninputs + 2
    scale = np.diag([1.0] * road.ninputs + [w.torque_scale_Nm] * 2 + [1.0] * N_CORNERS)
    outs = ([f"a{i}" for i in range(4)] + [f"t{i}" for i in range(4)] + [f"s{i}" for i in range(4)]
            + ["az", "ath", "aph"] + [f"p{i}" for i in range(n_sensed)])
    ins = [f"d{i}" for i in range(n_d)] + [f"u{i}" for i in range(N_CORNERS)]
    Gn = control.ss(G.A, G.B @ scale, G.C, G.D @ scale, inputs=ins, outputs=outs)
    blocks = [Gn]
    z = []
    for i in range(4):
        blocks.append(_named(w.w_za, f"a{i}", f"za{i}"))
        blocks.append(_named(w.w_t, f"t{i}", f"zt{i}"))
        blocks.append(_named(w.w_vsl, f"u{i}", f"zu{i}"))
        blocks.append(_named(w.w_sd, f"s{i}", f"ys{i}"))
    blocks += [_named(w.w_za, "az", "zaz"), _named(w.w_rot, "ath", "zth"),
               _named(w.w_rot, "aph", "zph"), _named(w.w_heave_meas, "az", "yaz"),
               _named(w.w_rot_meas, "ath", "yth"), _named(w.w_rot_meas, "aph", "yph")]
    z = ([f"za{i}" for i in range(4)] + [f"zt{i}" for i in range(4)] + ["zaz", "zth", "zph"]
         + [f"zu{i}" for i in range(4)])
    shaped = [f"ys{i}" for i in range(4)] + ["yaz", "yth", "yph"] + [f"p{i}" for i in range(n_sensed)]
    ny = len(shaped)
    eps = np.diag([w.measurement_noise] * N_CAR_MEASUREMENTS + [road_measurement_noise] * n_sensed)
    noise = control.ss(np.zeros((0, 0)), np.zeros((0, ny)), np.zeros((ny, 0)), eps,
                       inputs=[f"e{i}" for i in range(ny)], outputs=[f"n{i}" for i in range(ny)])
    sums = [control.summing_junction([shaped[i], f"n{i}"], f"y{i}") for i in range(ny)]
    P = control.interconnect(blocks + [noise] + sums,
                             inplist=[f"d{i}" for i in range(n_d)] + [f"e{i}" for i in range(ny)]
                             + [f"u{i}" for i in range(N_CORNERS)],
                             outlist=z + [f"y{i}" for i in range(ny)], check_unused=False)
    return control.ss(P.A, P.B, P.C, P.D)


def implemented_controller(K_inf: control.StateSpace, w: FullCarWeights) -> control.StateSpace:
    """The SI controller of a synthesis on :func:`generalised_plant`: ``K_inf`` after the
    measurement pre-weights (w_sd on the four deflections, w_heave_meas and w_rot_meas; a road
    sensor's measurements, after them, enter as they are)."""
    pre = control.append(*([w.w_sd.ss()] * 4 + [w.w_heave_meas.ss(), w.w_rot_meas.ss(),
                                                w.w_rot_meas.ss()]
                           + ([_passed(K_inf.ninputs - N_CAR_MEASUREMENTS)]
                              if K_inf.ninputs > N_CAR_MEASUREMENTS else [])))
    K = control.series(pre, K_inf)
    return control.ss(K.A, K.B, K.C, K.D)


def design_full_car(fcl_height, weights: FullCarWeights | None = None) -> FullCarDesign:
    w = (weights or load_full_car_weights()).validate()
    P = generalised_plant(fcl_height, w)
    sol = solve_hinf(P, nmeas=7, ncon=N_CORNERS, gamma_max=w.gamma_max, label="the full car (FCL)")
    return FullCarDesign(float(sol.gamma), float(sol.gamma_opt), sol.K, implemented_controller(sol.K, w),
                         P, w, sol.closed_loop, sol.iterations,
                         sol.unstable_poles_dropped)
