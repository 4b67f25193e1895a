"""The uncertain models: the LFT's nominal is today's linear model, its extremes are the varied
models (exactly for the hand-derived ones, within stated tolerances for the Drake car's
linearisation), a non-affine parameter is refused, and the actuators' cover covers."""

import dataclasses as dc

import control
import numpy as np
import pytest

from savgs_drake.linear import lti
from savgs_drake.linear.fecl import fecl, fecl_parameters
from savgs_drake.linear.qecl import corner_qecl, qecl
from savgs_drake.linear.uncertainty import (
    Parameter,
    RadiusOfGyration,
    actuator_relative_error,
    actuator_weight,
    fecl_parameters_lft,
    load_uncertainty,
    parametric_lft,
    qecl_lft,
    with_input_uncertainty,
)
from savgs_drake.params import ParameterError, load_corner, models_dir, varied_corner
from savgs_drake.synthesis.recipes import design_corner


@pytest.fixture(scope="module")
def ranges():
    return load_uncertainty()


@pytest.fixture(scope="module")
def rear():
    base = design_corner("rear")
    return base, corner_qecl(base).parameters


def _same(got, want, rtol=1e-12):
    for g, w in zip(got, want, strict=True):
        assert np.allclose(g, w, rtol=rtol, atol=rtol * max(np.abs(w).max(), 1.0))


def test_the_nominal_lft_is_todays_model(ranges, rear):
    p = fecl_parameters(90.0)
    m = fecl(p)
    _same(fecl_parameters_lft(p, ranges).at(), (m.A, m.B, m.C, m.D))
    q = rear[1]
    _same(qecl_lft(q, ranges).at(), qecl(q["ms"], q["mu"], q["k_eq"], q["c_eq"], q["kt"], q["ct"]))


def test_each_extreme_is_the_varied_hand_derived_model(ranges):
    p = fecl_parameters(90.0)
    U = fecl_parameters_lft(p, ranges)
    pay, rg = 0.2 * p.ms, ranges.payload_radius_of_gyration_m
    heavy = dc.replace(p, ms=p.ms + pay, Iyy=p.Iyy + pay * rg.pitch**2, Ixx=p.Ixx + pay * rg.roll**2)
    m = fecl(heavy)
    _same(U.at({"sprung_mass_kg": heavy.ms, "Iyy_kg_m2": heavy.Iyy, "Ixx_kg_m2": heavy.Ixx}),
          (m.A, m.B, m.C, m.D), rtol=1e-10)
    soft = {"front_left": 0.8 * p.c_f, "front_right": p.c_f, "rear_left": p.c_r,
            "rear_right": 1.2 * p.c_r}
    m = fecl(dc.replace(p, kt_r=1.1 * p.kt_r), dampers=soft)
    _same(U.at({"front_left_damper_Ns_per_m": 0.8 * p.c_f, "rear_right_damper_Ns_per_m": 1.2 * p.c_r,
                "rear_tyre_stiffness_N_per_m": 1.1 * p.kt_r}), (m.A, m.B, m.C, m.D), rtol=1e-10)


def _body_modes(A, below_hz):
    return sorted((m["frequency_hz"], m["damping_ratio"]) for m in lti.modes(A, drop_zero=True)
                  if 0.3 < m["frequency_hz"] < below_hz)


def test_the_quarter_car_extremes_match_the_varied_drake_corner(ranges, rear):
    """Each block at its extreme against Drake's linearisation of the corner varied the same way:
    body and wheel-hop frequencies within 2 % and damping ratios within 3 % (measured 1.2 % and
    2.2 % at +20 % payload: the Drake corner sinks, its spring not re-set, which the QECL's
    fixed k_eq does not see; under 0.3 % for the damper and tyre)."""
    from savgs_drake.linear.corner import linearise

    base, q = rear
    U = qecl_lft(q, ranges)
    tyre = dc.replace(base.tyre, stiffness_N_per_m=1.1 * base.tyre.stiffness_N_per_m)
    cases = [(base, {}),
             (varied_corner(base, payload_kg=0.2 * q["ms"]), {"m_s": 1.2 * q["ms"]}),
             (varied_corner(base, damper_scale=0.8), {"c_eq": 0.8 * q["c_eq"]}),
             (varied_corner(base, damper_scale=1.2), {"c_eq": 1.2 * q["c_eq"]}),
             (dc.replace(base, tyre=tyre), {"k_t": 1.1 * q["kt"]})]
    for corner, values in cases:
        drake = _body_modes(linearise(corner, 90.0).A, 30.0)
        ours = _body_modes(U.at(values)[0], 30.0)
        assert len(drake) == len(ours) == 2, (values, drake, ours)
        for (fd, zd), (fo, zo) in zip(drake, ours, strict=True):
            assert fo == pytest.approx(fd, rel=0.02), values
            assert zo == pytest.approx(zd, rel=0.03), values


def test_the_full_car_payload_moves_the_body_modes_as_the_drake_cars(ranges):
    """The payload's block at +20 % (a point mass at the centre of mass, as the Drake car takes
    it: radii of gyration 0) lowers the FECL's heave, pitch and roll frequencies by the ratios
    Drake's linearisation of the loaded car shows, within 2.5 % (measured 1.9 % for the first
    mode: the loaded Drake car sinks and its geometry moves; the FECL keeps its kinematics)."""
    from savgs_drake.linear.full_car import linearise_full_car

    point = dc.replace(ranges, payload_radius_of_gyration_m=RadiusOfGyration(0.0, 0.0))
    p = fecl_parameters(90.0)
    U = fecl_parameters_lft(p, point)
    assert U.names()[0] == "sprung_mass_kg" and "Iyy_kg_m2" not in U.names()
    pay = 0.2 * p.ms
    drake = [_body_modes(linearise_full_car(90.0, payload_kg=kg).A, 4.0) for kg in (0.0, pay)]
    ours = [_body_modes(U.at({"sprung_mass_kg": p.ms + kg})[0], 4.0) for kg in (0.0, pay)]
    assert len(drake[0]) == len(ours[0]) == 3
    for (d0, _), (d1, _), (o0, _), (o1, _) in zip(*drake, *ours, strict=True):
        assert o1 / o0 == pytest.approx(d1 / d0, rel=0.025)
    assert ours[1][0][0] < ours[0][0][0] and drake[1][0][0] < drake[0][0][0]


def test_a_parameter_the_model_is_not_affine_in_is_refused():
    """The equations of motion divide by a mass: as a value (not its reciprocal) it is no
    affine block, and the procedure says so instead of returning a wrong LFT."""
    def build(m, k=1000.0):
        return (np.array([[0.0, 1.0], [-k / m, 0.0]]), np.array([[0.0], [1.0 / m]]),
                np.eye(2), np.zeros((2, 1)))

    with pytest.raises(ValueError, match="not affine in m"):
        parametric_lft(build, [Parameter("m", 1.0, 2.0, 1.0, "value", "kg")])
    U = parametric_lft(build, [Parameter("m", 1.0, 2.0, 1.0, "reciprocal", "kg")])
    _same(U.at({"m": 1.7}), build(1.7), rtol=1e-12)
    assert U.n_channels == 1  # 1/m enters one row: [-k/m, 0 | 1/m]


def test_the_actuator_weight_covers_the_lag_and_delay_box(ranges):
    """|W(j w)| >= the relative error of every lag and delay of the box, on a grid finer than and
    offset from the fit's, and within 1.35 x of it where the error matters (> 5 % of its
    largest)."""
    W = actuator_weight(17.8, 0.0015, ranges)
    w = np.geomspace(2 * np.pi * 0.013, 2 * np.pi * 9e3, 1777)
    err = actuator_relative_error(17.8, 0.0015, ranges, w)
    mag = np.abs(W.ss()(1j * w)).ravel()
    assert np.all(mag >= err)
    band = err > 0.05 * err.max()
    assert mag[band].max() / err[band].min() > 1.0
    assert np.max(mag[band] / err[band]) < 1.35
    assert W.worst_error == pytest.approx(err.max(), rel=0.01)


def test_the_input_uncertainty_multiplies_the_control(ranges):
    """Closing w_a = delta z_a (a real delta) gives P with its control multiplied by
    1 + delta W(s), and P itself at delta = 0."""
    P = control.ss(control.tf([1.0], [1.0, 2.0, 5.0]))
    P = control.ss(P.A, np.hstack([P.B, 2 * P.B]), np.vstack([P.C, 3 * P.C]), np.zeros((2, 2)))
    W = actuator_weight(17.8, 0.0015, ranges).ss()
    Pa = with_input_uncertainty(P, W, 1)
    s = 1j * 2 * np.pi * 7.0
    for delta in (0.0, 0.7):
        got = _close(Pa, delta)(s)
        want = P(s) @ np.diag([1.0, 1.0 + delta * complex(W(s))])
        assert np.allclose(got, want, rtol=1e-9)


def _close(Pa, delta):
    """Upper LFT with the scalar delta on the first channel (inputs/outputs 1.. remain)."""
    A, B, C, D = Pa.A, Pa.B, Pa.C, Pa.D
    x = delta / (1 - delta * D[0, 0])
    return control.ss(A + x * np.outer(B[:, 0], C[0]), B[:, 1:] + x * np.outer(B[:, 0], D[0, 1:]),
                      C[1:] + x * np.outer(D[1:, 0], C[0]), D[1:, 1:] + x * np.outer(D[1:, 0], D[0, 1:]))


def test_bad_ranges_are_refused_naming_the_key(tmp_path, ranges):
    bad = tmp_path / "u.yaml"
    text = (models_dir() / "uncertainty.yaml").read_text()
    bad.write_text(text.replace("damper_scale: [0.8, 1.2]", "damper_scale: [1.2, 0.8]"))
    with pytest.raises(ParameterError, match=r"damper_scale\[1\]"):
        load_uncertainty(bad)


def test_the_full_car_dampers_move_the_body_modes_as_the_drake_cars(ranges):
    """Every damper at x1.2 (its blocks at their high ends) raises the FECL's heave, pitch and
    roll damping ratios by the ratios Drake's linearisation of the car with those dampers shows,
    within 3 %, and leaves their frequencies within 1 % of the same shift."""
    from savgs_drake.linear.full_car import linearise_full_car

    p = fecl_parameters(90.0)
    U = fecl_parameters_lft(p, ranges)
    stiff = {f"{c}_damper_Ns_per_m": 1.2 * (p.c_f if c.startswith("front") else p.c_r)
             for c in ("front_left", "front_right", "rear_left", "rear_right")}
    drake = [_body_modes(linearise_full_car(90.0, front=varied_corner(load_corner("front"), damper_scale=s),
                                            rear=varied_corner(load_corner("rear"), damper_scale=s)).A, 4.0)
             for s in (1.0, 1.2)]
    ours = [_body_modes(U.at(v)[0], 4.0) for v in ({}, stiff)]
    for (fd0, zd0), (fd1, zd1), (fo0, zo0), (fo1, zo1) in zip(*drake, *ours, strict=True):
        assert zo1 / zo0 == pytest.approx(zd1 / zd0, rel=0.03)
        assert fo1 / fo0 == pytest.approx(fd1 / fd0, rel=0.01)
