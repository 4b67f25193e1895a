"""Road and force sources: spectra against eq. 3.6, bump geometry, seeds."""

import math

import numpy as np
import pytest
from pydrake.autodiffutils import AutoDiffXd
from savgs_drake.systems.road_sources import (
    RandomRoadApproach1,
    bump_duration_s,
    force_source,
    knots,
    ou_profile,
    random_force_profile,
    random_road_profile,
    rigid_ring_filter,
    road_source,
    sine,
    sine_force,
    smoothed_bump,
)
from scipy import signal


def _eval(system, t, port):
    ctx = system.CreateDefaultContext()
    ctx.SetTime(t)
    return system.GetOutputPort(port).Eval(ctx)[0]


def test_approach1_psd_matches_eq_3_6_within_2_db():
    p = RandomRoadApproach1()
    t, z = ou_profile(7, 400.0, p)
    dt = t[1] - t[0]
    f, pxx = signal.welch(z, fs=1 / dt, nperseg=int(20 / dt))
    a = p.alpha_rad_s_per_m2 * p.speed_m_per_s
    w = 2 * np.pi * f
    theory = 4 * p.sigma_m**2 * a / (w**2 + a**2)  # one-sided per Hz of eq. 3.6
    edges = 0.5 * 2.0 ** np.arange(0, 6)  # octave bands 0.5 .. 16 Hz, the last to 20 Hz
    edges = np.append(edges[edges < 20], 20.0)
    for lo, hi in zip(edges[:-1], edges[1:], strict=True):
        band = (f >= lo) & (f < hi)
        err = 10 * np.log10(pxx[band].mean() / theory[band].mean())
        assert abs(err) < 2.0, (lo, hi, err)
    assert np.std(z) == pytest.approx(p.sigma_m, rel=0.1)


def test_same_seed_same_profile_other_seed_differs():
    t1, z1 = random_road_profile(3, 2.0)
    t2, z2 = random_road_profile(3, 2.0)
    _, z3 = random_road_profile(4, 2.0)
    np.testing.assert_array_equal(z1, z2)
    assert not np.allclose(z1, z3)
    # numpy's PCG64 stream is the same on every platform: the first heights are fixed numbers.
    _, raw = ou_profile(0, 0.001, RandomRoadApproach1())
    np.testing.assert_allclose(raw[:2] * 1e3, REFERENCE_FIRST_HEIGHTS_MM, rtol=1e-12)


# Regression reference: seed 0, first two samples, recorded once (numpy PCG64 + our OU recursion).
REFERENCE_FIRST_HEIGHTS_MM = [0.94206095412635, 1.1527699778572558]


def test_geometric_filter_only_lifts_and_smooths():
    p = RandomRoadApproach1()
    t, raw = ou_profile(1, 5.0, p)
    _, road = random_road_profile(1, 5.0)
    filt = rigid_ring_filter(t * p.speed_m_per_s, raw, p.tyre_radius_m)
    np.testing.assert_allclose(road, filt - filt[0])  # the road is the filtered profile from zero
    assert np.all(filt >= raw - 1e-15)  # the ring rides on the peaks
    assert np.std(np.diff(filt)) < np.std(np.diff(raw))


def _bump_source():
    t = knots(1.5)
    return road_source(t, *smoothed_bump(t, 0.05, 2.0, 5.56, start_s=0.5))


def test_smoothed_bump_height_width_duration():
    bump = _bump_source()
    duration = bump_duration_s(2.0, 5.56)
    assert duration == pytest.approx(2.0 / 5.56)
    assert _eval(bump, 0.49, "road_height_m") == 0.0
    assert _eval(bump, 0.5 + duration / 2, "road_height_m") == pytest.approx(0.05, rel=1e-6)
    assert _eval(bump, 0.5 + duration + 0.01, "road_height_m") == 0.0
    assert _eval(bump, 3.0, "road_height_m") == 0.0  # beyond the samples: held at zero
    # At the knots (the plant's samples) height and rate are eq. 3.5's exactly.
    t = 0.5 + 0.2
    k = 2 * math.pi * 5.56 / 2.0
    assert _eval(bump, t, "road_height_m") == pytest.approx(0.025 * (1 - math.cos(k * 0.2)), rel=1e-12)
    assert _eval(bump, t, "road_height_rate_m_per_s") == pytest.approx(0.025 * k * math.sin(k * 0.2),
                                                                       rel=1e-9)


def test_sine_road_and_force_sources():
    t = knots(2.0)
    road = road_source(t, *sine(t, 0.01, 2.0))
    assert _eval(road, 0.125, "road_height_m") == pytest.approx(0.01)
    assert _eval(road, 0.0, "road_height_rate_m_per_s") == pytest.approx(0.01 * 4 * math.pi)
    force = force_source(t, *sine_force(t, 2132.0, 2.8, start_s=0.5))
    assert _eval(force, 0.5 + 0.25 / 2.8, "external_force_N") == pytest.approx(2132.0, rel=1e-6)
    assert _eval(force, 0.5 + 1.01 / 2.8, "external_force_N") == 0.0
    t, f = random_force_profile(2, 30.0)
    assert np.sqrt(np.mean(f**2)) == pytest.approx(400.0)


def test_profile_road_height_and_rate_are_consistent():
    t = np.linspace(0, 1, 11)
    z = t**2
    road = road_source(t, z)
    assert _eval(road, 0.55, "road_height_m") == pytest.approx(0.5**2 + (0.6**2 - 0.5**2) / 2)
    assert _eval(road, 0.55, "road_height_rate_m_per_s") == pytest.approx((0.36 - 0.25) / 0.1)
    assert _eval(road, 2.0, "road_height_rate_m_per_s") == 0.0  # still beyond the profile


def test_sources_convert_to_autodiff_and_serve_several_wheels():
    t = np.linspace(0, 1, 11)
    road = road_source(t, np.vstack([t, 2 * t]))
    ad = road.ToAutoDiffXd()
    ctx = ad.CreateDefaultContext()
    ctx.SetTime(0.5)
    z = ad.GetOutputPort("road_height_m").Eval(ctx)
    assert isinstance(z[0], AutoDiffXd)
    assert [float(v.value()) for v in z] == pytest.approx([0.5, 1.0])
    with pytest.raises(ValueError, match="strictly increasing"):
        road_source([0.0, 0.0], [0.0, 1.0])


@pytest.mark.parametrize("kwargs, match", [
    (dict(height_m=0.05, width_m=0.0, speed_m_per_s=5.0), "width_m = 0.0"),
    (dict(height_m=0.05, width_m=2.0, speed_m_per_s=-1.0), "speed_m_per_s = -1.0"),
])
def test_bad_bump_parameters(kwargs, match):
    with pytest.raises(ValueError, match=match):
        smoothed_bump(knots(1.0), **kwargs)


@pytest.mark.parametrize("road_class", ["A", "C"])
def test_iso8608_psd_matches_the_class_line_within_1_db(road_class):
    from savgs_drake.systems.road_sources import iso8608_gd_n0, iso8608_profile

    dx = 0.01
    x, h = iso8608_profile(road_class, 2000.0, 11, dx_m=dx)
    f, pxx = signal.welch(h, fs=1 / dx, nperseg=int(200 / dx), window="boxcar")
    f, pxx = f[1:], pxx[1:]  # drop DC
    line = iso8608_gd_n0(road_class) * (f / 0.1) ** -2.0
    for lo in 0.1 * 2.0 ** np.arange(0, 7):  # octaves 0.1 .. 6.4 (the last to 10) cycles/m
        hi = min(2 * lo, 10.0)
        band = (f >= lo) & (f < hi)
        err = 10 * np.log10(np.trapezoid(pxx[band], f[band]) / np.trapezoid(line[band], f[band]))
        assert abs(err) < 1.0, (lo, err)


def test_iso8608_class_levels_and_independent_tracks():
    from savgs_drake.systems.road_sources import delayed, iso8608_gd_n0, iso8608_tracks

    assert iso8608_gd_n0("A") == pytest.approx(16e-6) and iso8608_gd_n0("C") == pytest.approx(256e-6)
    x, left, right = iso8608_tracks("C", 200.0, 3)
    # Independent phases: the slopes (white for waviness 2) are uncorrelated.
    assert abs(np.corrcoef(np.diff(left), np.diff(right))[0, 1]) < 0.05
    x2, left2, _ = iso8608_tracks("C", 200.0, 3)
    np.testing.assert_array_equal(left, left2)
    t = x / 27.78
    rear = delayed(t, left, 2.6 / 27.78)
    k = np.searchsorted(t, 2.0)
    assert rear[k] == pytest.approx(np.interp(t[k] - 2.6 / 27.78, t, left))
    with pytest.raises(ValueError, match="road_class = 'Z'"):
        iso8608_gd_n0("Z")
