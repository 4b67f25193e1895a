"""The damper calibrated as the thesis defines it (Table 3.4, Fig 3.6 caption), the ISO road band,
the road start and a stationary 2-mass check of the passive corner."""

import math

import numpy as np
import pytest
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import ConstantVectorSource, LogVectorOutput
from savgs_drake.diagrams.full_car import FullCarConfig, FullCarRoadConfig
from savgs_drake.systems.corner_plant import make_corner_plant
from savgs_drake.systems.full_car_plant import CORNERS
from savgs_drake.systems.road_sources import (
    RandomRoadApproach1,
    iso8608_profile,
    iso8608_tracks,
    random_road_profile,
    road_source,
)
from scipy import integrate, signal

from savgs_drake.analysis.kinematics import equivalent_properties
from savgs_drake.analysis.trim import trim
from savgs_drake.params import load_corner
from savgs_drake.studies import damper_calibration as dcal
from savgs_drake.studies.designs import prepare_full_car
from savgs_drake.studies.full_car import simulate_full_car


def test_curve_is_stiffer_than_c_on_smooth_roads_and_softer_on_rough_ones(corner_params):
    d = corner_params["rear"].damper
    ratios = [dcal.gaussian_equivalent(d, s) / d.linear_Ns_per_m for s in (0.02, 0.07, 0.15, 0.3)]
    assert all(np.diff(ratios) < 0)
    # Gaussian strut rates of rms ~ v_k / 0.408 make the digressive curve equivalent to c exactly.
    assert dcal.gaussian_equivalent(d, d.knee_speed_m_per_s / 0.4079) == pytest.approx(
        d.linear_Ns_per_m, rel=2e-3)
    assert ratios[0] < 1 / d.linear_fraction  # never above the maximum slope


def test_knee_for_rates_inverts_the_equivalent(corner_params):
    d = corner_params["front"].damper
    rates = np.random.default_rng(0).laplace(0.0, 0.1, 20_000)  # not Gaussian on purpose
    vk = dcal.knee_for_rates(d, rates)
    import dataclasses as dc

    assert dcal.curve_equivalent(dc.replace(d, knee_speed_m_per_s=vk), rates) == pytest.approx(
        d.linear_Ns_per_m, rel=1e-8)


@pytest.fixture(scope="module")
def road_c_check():
    """The packaged (calibrated) knees scored on ISO C at 100 km/h, on a seed the calibration did
    not see (calibration: seed 0, 1 km; here seed 1, 600 m)."""
    return dcal.check_damper(road_class="C", speed_kmh=100.0, length_m=600.0, seed=1)


def test_calibrated_damper_is_equivalent_to_c_on_road_c(road_c_check):
    for c in CORNERS:
        assert road_c_check.equivalent_ratio[c] == pytest.approx(1.0, abs=dcal.TOLERANCE_EQUIVALENT), c


def test_nonlinear_body_psds_match_the_linear_fcl_on_road_c(road_c_check):
    """Heave, pitch and roll acceleration PSDs within 2 dB of the linear FCL (damper c) in every
    third-octave band 1-10 Hz, but one: the roll acceleration's 5 Hz band, the valley between the
    roll mode (2.8 Hz) and wheel hop (11 Hz), 12-15 dB below its neighbours, which the damper's
    harmonics fill by ~3 dB. No knee can remove that (the equivalence fixes the knee; with the
    linear damper the Drake car matches the FCL within 0.15 dB in every band)."""
    centres = np.array(road_c_check.band_centres_hz)
    assert centres[0] == pytest.approx(1.0) and centres[-1] == pytest.approx(10.0)
    for name, errs in road_c_check.psd_error_db.items():
        errs = np.array(errs)
        if name == "roll_acceleration_rad_per_s2":
            valley = np.isclose(centres, 5.0119, rtol=1e-3)
            assert np.all(np.abs(errs[~valley]) <= dcal.TOLERANCE_PSD_DB), (name, errs)
            assert abs(errs[valley][0]) <= 4.0, errs
        else:
            assert np.all(np.abs(errs) <= dcal.TOLERANCE_PSD_DB), (name, errs)


def test_iso_profile_starts_at_zero_and_holds_the_iso_band_below_0_1_cycles_per_m():
    dx = 0.01
    x, h = iso8608_profile("A", 2000.0, 5, dx_m=dx)
    assert h[0] == 0.0
    f, pxx = signal.welch(h, fs=1 / dx, nperseg=int(1000 / dx), window="boxcar")
    from savgs_drake.systems.road_sources import iso8608_gd_n0

    band = (f >= 0.012) & (f < 0.09)
    line = iso8608_gd_n0("A") * (f[band] / 0.1) ** -2.0
    err = 10 * np.log10(np.trapezoid(pxx[band], f[band]) / np.trapezoid(line, f[band]))
    assert abs(err) < 1.0


def test_random_road_profiles_start_at_zero():
    _, z = random_road_profile(1, 2.0)
    assert z[0] == 0.0
    _, left, right = iso8608_tracks("C", 50.0, 3)
    assert left[0] == 0.0 and right[0] == 0.0


def test_full_car_road_starts_flat_and_rear_follows_front():
    cfg = FullCarConfig("passive", FullCarRoadConfig("C", 2, 100.0, 15.0))
    run = simulate_full_car(cfg, prepare_full_car(cfg))
    t, s = run.time_s, run.signals
    delay = 2.6 / (100 / 3.6)
    for side in ("left", "right"):
        front, rear = s[f"front_{side}_road_height_m"], s[f"rear_{side}_road_height_m"]
        assert front[0] == 0.0 and np.all(rear[t < delay - 1e-3] == 0.0)
        later = t > delay + 0.01
        np.testing.assert_allclose(rear[later], np.interp(t[later] - delay, t, front), atol=2e-5)
    # Starting on the trim's flat road: the tyres start at their static deflection and, over the
    # first 2 ms (too short for the wheel to move), deflect only by what the road rose.
    for c in CORNERS:
        tyre, road = s[f"{c}_tyre_deflection_m"], s[f"{c}_road_height_m"]
        assert abs((tyre[2] - tyre[0]) - (road[2] - road[0])) < 2e-5


def test_passive_heave_psd_on_road_a_peaks_at_the_body_modes():
    cfg = FullCarConfig("passive", FullCarRoadConfig("A", 0, 100.0, 300.0))
    run = simulate_full_car(cfg, prepare_full_car(cfg))
    acc = run.signals["heave_acceleration_m_per_s2"]
    f, pxx = signal.welch(acc, fs=1e3, nperseg=4000)
    keep = (f >= 0.3) & (f <= 20.0)
    peak = f[keep][np.argmax(pxx[keep])]
    assert 1.0 <= peak <= 3.0, peak


def _two_mass_rms(params, eq, road: RandomRoadApproach1):
    """Stationary rms sprung acceleration and tyre deflection of the 2-mass corner (k_eq, c_eq, k_t,
    c_t) on the eq. 3.6-3.7 road, by integrating |H|^2 times the road PSD over frequency."""
    ms = params.sprung_mass_kg
    mu = params.supported_mass_kg - ms
    k, c = eq.k_eq_N_per_m, eq.c_eq_Ns_per_m
    kt, ct = params.tyre.stiffness_N_per_m, params.tyre.damping_Ns_per_m
    a = road.alpha_rad_s_per_m2 * road.speed_m_per_s

    def responses(w):
        s = 1j * w
        M = np.array([[ms * s**2 + c * s + k, -(c * s + k)],
                      [-(c * s + k), mu * s**2 + (c + ct) * s + k + kt]])
        zs, zu = np.linalg.solve(M, np.array([0.0, kt + ct * s]))
        return s**2 * zs, 1.0 - zu  # per unit road height: body acc., tyre compression

    def road_psd(w):  # two-sided in rad/s of the OU height: 2 sigma^2 a / (w^2 + a^2) / (2 pi)
        return road.sigma_m**2 * a / math.pi / (w**2 + a**2)

    out = []
    for k_out in (0, 1):
        val, _ = integrate.quad(lambda w, k=k_out: abs(responses(w)[k]) ** 2 * road_psd(w), 0, 2000,
                                limit=400, points=[12.0, 75.0])
        out.append(math.sqrt(2 * val))
    return out


def test_passive_corner_with_linear_damper_matches_the_stationary_two_mass_model(corner_params):
    params = corner_params["rear"]
    road = RandomRoadApproach1()
    duration = 60.0
    t, z = random_road_profile(4, duration, road, geometric_filter=False)
    builder = DiagramBuilder()
    corner, ch = make_corner_plant(params, link_drive="velocity", damper_model="linear")
    builder.AddSystem(corner)
    src = builder.AddSystem(road_source(t, z))
    builder.Connect(src.GetOutputPort("road_height_m"), corner.GetInputPort("road_height_m"))
    builder.Connect(src.GetOutputPort("road_height_rate_m_per_s"),
                    corner.GetInputPort("road_height_rate_m_per_s"))
    for name in ("external_force_N", "link_rate_rad_per_s"):
        zero = builder.AddSystem(ConstantVectorSource([0.0]))
        builder.Connect(zero.get_output_port(), corner.GetInputPort(name))
    logs = {n: LogVectorOutput(corner.GetOutputPort(n), builder)
            for n in ("sprung_acceleration_m_per_s2", "tyre_deflection_m")}
    diagram = builder.Build()
    context = diagram.CreateDefaultContext()
    res = trim(params, 90.0, link_drive="velocity", damper_model="linear")
    plant = ch.plant
    plant.SetPositionsAndVelocities(plant.GetMyMutableContextFromRoot(context), res.state)
    hold = ch.holding_torque_source
    hold.get_mutable_source_value(hold.GetMyMutableContextFromRoot(context)).SetAtIndex(
        0, res.link_torque_Nm[params.name])
    Simulator(diagram, context).AdvanceTo(duration)
    acc = logs["sprung_acceleration_m_per_s2"].FindLog(context).data()[0]
    tyre = logs["tyre_deflection_m"].FindLog(context).data()[0]
    skip = 2000  # the first 2 s
    sim_acc = float(np.std(acc[skip:]))
    sim_tyre = float(np.std(tyre[skip:]))
    eq = equivalent_properties(ch, 90.0)
    ref_acc, ref_tyre = _two_mass_rms(load_corner("rear"), eq, road)
    assert sim_acc == pytest.approx(ref_acc, rel=0.10)
    assert sim_tyre == pytest.approx(ref_tyre, rel=0.10)


def test_calibration_fixed_point_settles_and_meets_its_own_target():
    """The calibration procedure itself, on a short road (150 m of ISO C): the knees settle within
    the pass limit, and on that road the calibrated dampers are equivalent to c within 5 %."""
    cal = dcal.calibrate_damper(road_class="C", length_m=150.0, seed=2, tol=0.01, max_passes=5)
    assert len(cal.history) - 1 <= 5
    last, before = cal.history[-1], cal.history[-2]
    assert all(abs(last[a] / before[a] - 1) < 0.01 for a in ("front", "rear"))
    for c in CORNERS:
        assert cal.check.equivalent_ratio[c] == pytest.approx(1.0, abs=dcal.TOLERANCE_EQUIVALENT), c


def test_the_stored_road_equivalents_are_current(corner_params):
    """The chapter-4 designs' damper is data (``damper.road_equivalent_Ns_per_m``): measured
    again on the same road it must be what the packaged corners store (same machine: bit for bit;
    1e-9 allows another processor's last bits)."""
    from savgs_drake.studies.damper_calibration import quarter_car_road_equivalent

    for corner in ("front", "rear"):
        stored = corner_params[corner].damper.road_equivalent_Ns_per_m
        assert quarter_car_road_equivalent(corner) == pytest.approx(stored, rel=1e-9), (
            f"{corner}: stale; run savgs-drake calibrate-damper --road-equivalent --write")


def test_writing_a_road_equivalent_changes_that_line_only(tmp_path):
    from savgs_drake.params import load_corner, models_dir
    from savgs_drake.studies.damper_calibration import write_road_equivalent

    path = tmp_path / "corner.yaml"
    path.write_text((models_dir() / "corner_front.yaml").read_text())
    write_road_equivalent(path, 7000.123456789)
    before = (models_dir() / "corner_front.yaml").read_text().splitlines()
    after = path.read_text().splitlines()
    changed = [(a, b) for a, b in zip(before, after, strict=True) if a != b]
    assert len(changed) == 1 and "# measured" in changed[0][1]
    assert load_corner(path).damper.road_equivalent_Ns_per_m == 7000.123456789
