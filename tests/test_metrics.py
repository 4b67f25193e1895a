"""Metrics: ISO 2631-1 Wk weighting, RMS indices, amplitudes, settling."""

import math

import numpy as np
import pytest
from scipy import signal

from savgs_drake.analysis.metrics import (
    fundamental_amplitude,
    improvement_pct,
    ride_metrics,
    settling_time,
    wk_transfer_function,
    wk_weighted,
)


@pytest.mark.parametrize("f_hz, wk", [(1.0, 0.482), (2.0, 0.531), (6.3, 1.054), (16.0, 0.768)])
def test_wk_matches_iso_2631_table(f_hz, wk):
    num, den = wk_transfer_function()
    _, h = signal.freqs(num, den, [2 * math.pi * f_hz])
    assert abs(h[0]) == pytest.approx(wk, rel=0.01)


def test_wk_weighted_sine_rms():
    dt = 1e-3
    t = np.arange(0, 20, dt)
    a = np.sin(2 * np.pi * 6.3 * t)
    assert np.sqrt(np.mean(wk_weighted(a, dt)[5000:] ** 2)) == pytest.approx(1.054 / math.sqrt(2),
                                                                            rel=0.02)


def test_ride_metrics_and_helpers():
    t = np.arange(0, 4, 1e-3)
    acc = 2.0 * np.sin(2 * np.pi * 2 * t)
    tyre = 0.01 + 0.002 * np.sin(2 * np.pi * 2 * t)
    m = ride_metrics(t, acc, tyre, np.zeros_like(t), np.full_like(t, math.pi / 2))
    assert m["rci_m_per_s2"] == pytest.approx(2 / math.sqrt(2), rel=1e-3)
    assert m["rhi_m"] == pytest.approx(0.002 / math.sqrt(2), rel=1e-2)
    assert m["tyre_deflection_p2p_m"] == pytest.approx(0.004, rel=1e-3)
    assert m["link_angle_min_deg"] == pytest.approx(90.0)
    assert fundamental_amplitude(t, acc, 2.0, 1.0) == pytest.approx(2.0, rel=1e-6)
    assert improvement_pct(2.0, 1.0) == 50.0
    x = np.where(t < 1.0, 0.0, np.exp(-(t - 1.0) * 3) * np.sin(20 * t))
    ts = settling_time(t, x, 1.0)
    assert 0.8 < ts < 1.1
