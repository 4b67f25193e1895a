"""Ride and handling metrics of a run (seed 4.4.1, eq. 4.8-4.9) and ISO 2631-1 Wk weighting.

All inputs SI; deflections are taken as deviations from their value at the start of the run (the
trim), as the thesis's z_def = z_t - z_r. Reported keys carry units.
"""

import math

import numpy as np
from scipy import signal

# ISO 2631-1:1997 Annex A, Wk (vertical, seated): band limiting, a-v transition, upward step.
WK = {"f1": 0.4, "f2": 100.0, "q1": 1 / math.sqrt(2), "f3": 12.5, "f4": 12.5, "q4": 0.63,
      "f5": 2.37, "q5": 0.91, "f6": 3.35, "q6": 0.91}


def wk_transfer_function():
    """(num, den) in s of the ISO 2631-1 Wk weighting."""
    w = {k: 2 * math.pi * v for k, v in WK.items() if k.startswith("f")}
    q1, q4, q5, q6 = WK["q1"], WK["q4"], WK["q5"], WK["q6"]
    hp = ([1.0, 0.0, 0.0], [1.0, w["f1"] / q1, w["f1"] ** 2])
    lp = ([w["f2"] ** 2], [1.0, w["f2"] / q1, w["f2"] ** 2])
    av = ([1 / w["f3"], 1.0], [1 / w["f4"] ** 2, 1 / (q4 * w["f4"]), 1.0])
    k = (w["f5"] / w["f6"]) ** 2
    step = ([k / w["f5"] ** 2, k / (q5 * w["f5"]), k], [1 / w["f6"] ** 2, 1 / (q6 * w["f6"]), 1.0])
    num, den = np.array([1.0]), np.array([1.0])
    for b, a in (hp, lp, av, step):
        num, den = np.polymul(num, b), np.polymul(den, a)
    return num, den


def wk_weighted(acc, dt):
    """Wk-weighted acceleration (bilinear discretisation of the analogue filter)."""
    num, den = wk_transfer_function()
    b, a = signal.bilinear(num, den, fs=1.0 / dt)
    return signal.lfilter(b, a, acc)


def sample_step_s(t) -> float:
    """The sample step of the record ``t`` (s): ``t[1] - t[0]``, once every step is that one (to
    1e-6 of it; the last may be shorter, where the run ends between two samples). ValueError
    naming ``time_s`` otherwise: a repeated or an extra sample (a simulator stop off the plant's
    grid) would give a zero step or a sampling rate the record does not have, and every spectrum
    and filter of the run with it (issue 25)."""
    t = np.asarray(t, dtype=float)
    if t.ndim != 1 or len(t) < 2:
        raise ValueError(f"time_s has shape {t.shape}: a record needs at least two samples")
    dt = float(t[1] - t[0])
    steps = np.diff(t)
    tol = 1e-6 * abs(dt)
    bad = ~(np.abs(steps - dt) <= tol)
    bad[-1] = not 0.0 < steps[-1] <= dt + tol
    if not dt > 0.0 or bad.any():
        k = int(np.argmax(bad)) if bad.any() else 0
        raise ValueError(f"time_s is not on one sample grid: the step from t = {t[k]:.9g} s is "
                         f"{steps[k]:.6g} s, the record's first is {dt:.6g} s (a repeated or an "
                         "extra sample)")
    return dt


def rms(x):
    return float(np.sqrt(np.mean(np.square(x))))


def psd(x, dt, nperseg_s=4.0):
    """One-sided Welch PSD (Hann, 50 % overlap): (f_hz, Pxx)."""
    n = min(len(x), max(16, int(nperseg_s / dt)))
    return signal.welch(x, fs=1.0 / dt, nperseg=n)


def fundamental_amplitude(t, x, f_hz, t_from):
    """Amplitude of the f_hz component of x over whole periods after ``t_from`` (least squares)."""
    keep = t >= t_from
    n_per = math.floor((t[keep][-1] - t_from) * f_hz)
    keep &= t < t_from + n_per / f_hz
    basis = np.column_stack([np.sin(2 * np.pi * f_hz * t[keep]), np.cos(2 * np.pi * f_hz * t[keep]),
                             np.ones(keep.sum())])
    a, b, _ = np.linalg.lstsq(basis, x[keep], rcond=None)[0]
    return float(math.hypot(a, b))


def settling_time(t, x, t_start, fraction=0.05):
    """Time after ``t_start`` after which |x| stays below ``fraction`` of its peak."""
    after = t >= t_start
    if not after.any() or not np.any(x[after]):
        return 0.0  # nothing happened after t_start: nothing to settle
    peak = np.max(np.abs(x[after]))
    above = np.nonzero(after & (np.abs(x) > fraction * peak))[0]
    return float(t[above[-1]] - t_start) if len(above) else 0.0


def ride_metrics(t, acc, tyre, susp, link_angle_rad):
    """RCI, max |a|, RHI, tyre deflection peak-to-peak, suspension travel range, Wk rms, link
    angle range. Deflections relative to their first sample (the trim). ``t`` on one sample grid
    (:func:`sample_step_s`)."""
    dt = sample_step_s(t)
    tyre_dev = tyre - tyre[0]
    susp_dev = susp - susp[0]
    return {
        "rci_m_per_s2": rms(acc),
        "max_abs_acc_m_per_s2": float(np.max(np.abs(acc))),
        "rhi_m": rms(tyre_dev),
        "tyre_deflection_p2p_m": float(np.ptp(tyre_dev)),
        "tyre_deflection_peak_m": float(np.max(np.abs(tyre_dev))),
        "suspension_travel_range_m": float(np.ptp(susp_dev)),
        "wk_rms_m_per_s2": rms(wk_weighted(acc, dt)),
        "link_angle_min_deg": float(np.degrees(np.min(link_angle_rad))),
        "link_angle_max_deg": float(np.degrees(np.max(link_angle_rad))),
    }


def full_car_ride_metrics(t, signals, corners) -> dict:
    """The full car's ride figures (seed 5.4): per corner (lists in ``corners`` order) the RCI (rms
    sprung acceleration), tyre-deflection peak and rms (RHI) from the trim, suspension travel range,
    mean PSD of the sprung acceleration over 1.5-2.5 Hz (None on a record under 1 s) and link angle
    range (deg); the rms heave, pitch and roll accelerations and the MCI (seed eq. 5.2-5.3: rms of
    the root-sum-square of pitch and roll accelerations). ``t`` on one sample grid
    (:func:`sample_step_s`)."""
    sig, dt = signals, sample_step_s(t)
    m = {"rci_m_per_s2": [rms(sig[f"{c}_sprung_acceleration_m_per_s2"]) for c in corners]}
    m["tyre_deflection_peak_m"] = [
        float(np.max(np.abs(sig[f"{c}_tyre_deflection_m"] - sig[f"{c}_tyre_deflection_m"][0])))
        for c in corners]
    m["rhi_m"] = [rms(sig[f"{c}_tyre_deflection_m"] - sig[f"{c}_tyre_deflection_m"][0])
                  for c in corners]
    m["suspension_travel_range_m"] = [float(np.ptp(sig[f"{c}_suspension_deflection_m"]))
                                      for c in corners]
    for key in ("heave_acceleration_m_per_s2", "pitch_acceleration_rad_per_s2",
                "roll_acceleration_rad_per_s2"):
        m[f"rms_{key}"] = rms(sig[key])
    m["mci_rad_per_s2"] = rms(np.hypot(sig["pitch_acceleration_rad_per_s2"],
                                       sig["roll_acceleration_rad_per_s2"]))
    psd_2hz = []
    for c in corners:
        f, pxx = psd(sig[f"{c}_sprung_acceleration_m_per_s2"], dt, 4.0)
        band = (f >= 1.5) & (f <= 2.5)
        psd_2hz.append(float(np.mean(pxx[band])) if band.any() else None)
    m["acc_psd_2hz_m2_per_s4_per_hz"] = psd_2hz
    m["link_angle_range_deg"] = [[float(np.degrees(sig[f"{c}_link_angle_rad"].min())),
                                  float(np.degrees(sig[f"{c}_link_angle_rad"].max()))]
                                 for c in corners]
    return m


def improvement_pct(passive, active):
    """Reduction of ``active`` relative to ``passive`` in percent (positive = better)."""
    return 100.0 * (1.0 - active / passive)
