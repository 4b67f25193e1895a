"""Road and load sources (seed 3.3, 4.4.1), each a Drake System with named outputs.

.. pydrake_system::

    name: (every road source)
    output_ports:
    - road_height_m
    - road_height_rate_m_per_s

.. pydrake_system::

    name: (every force source)
    output_ports:
    - external_force_N

Every source is a Drake ``TrajectorySource`` (native, converts to AutoDiffXd) built by
:func:`road_source` or :func:`force_source` from samples; the profile functions below give the
samples.

* :func:`sine` - amplitude, frequency (seed 3.3.1).
* :func:`smoothed_bump` - eq. 3.5: h_b/2 (1 - cos(2 pi V t / w_b)) for 0 <= t - t0 <= w_b / V.
* :func:`random_road_profile` - approach 1 (eq. 3.6-3.7): the
  Ornstein-Uhlenbeck process dz/dt + alpha V z = w, w white of intensity 2 sigma^2 alpha V, drawn
  exactly on a fine grid from ``numpy.random.default_rng(seed)`` (the same profile on every
  machine), then passed through the rigid-ring geometric filter of the tyre (radius 0.341 m).
* :func:`iso8608_profile` - approach 2 (eq. 3.8-3.9), harmonic sum for classes A..H, used by the
  full car. The sum starts at ISO 8608's 0.011 cycles/m, not the
  text's 0.1 (a text defect: at 100 km/h 0.1 cycles/m is 2.78 Hz, above the body modes, while the
  thesis's own PSDs peak near 2 Hz, seed 6.4.1 and 7.2.1).
* :func:`sine_force` - one cycle of F0 sin(2 pi f t) (seed 4.4.1: 2132 N at 2.8 Hz; the text's
  "t in [0, 1.8] s" would be five cycles and contradicts "one cycle": one cycle is used).
* :func:`random_force_profile` - a seeded random force (ours: Gaussian
  white noise through a 2nd-order 10 Hz low-pass, 400 N rms; the thesis gives no numbers).

Random sources take an explicit ``seed``; sampled profiles are linearly interpolated in time, the
analytic ones (sine, bump, sine force) are cubic Hermite through their exact heights and rates at
1 ms knots (the plant step, so the plant sees the exact values).
Every road profile starts at zero height, where the car is trimmed (flat road), so no step at
t = 0 is counted as tyre or suspension deflection.
"""

import dataclasses as dc
import math

import numpy as np
from pydrake.systems.framework import Diagram, DiagramBuilder
from pydrake.systems.primitives import Demultiplexer, TrajectorySource
from pydrake.trajectories import PiecewisePolynomial, Trajectory
from scipy.signal import butter, lfilter

from savgs_drake import validate as check

SOURCE_STEP_S = 1e-3
"""Knot spacing of the analytic sources (the plant step): the plant samples its inputs at the
knots, where the cubic Hermite interpolant holds the exact height and rate."""


def trajectory_source(trajectory: PiecewisePolynomial, value_name: str,
                      rate_name: str | None = None) -> Diagram:
    """A Drake ``TrajectorySource`` of ``trajectory`` (held at its end values beyond its span, rates
    zero there) with its value exported as ``value_name`` and, if given, its time derivative as
    ``rate_name``. Native and scalar-convertible (AutoDiffXd)."""
    check.instance("trajectory", trajectory, Trajectory, "a pydrake Trajectory")
    check.instance("value_name", value_name, str, "a port name (str)")
    check.optional_instance("rate_name", rate_name, str, "a port name (str) or None")
    rows = trajectory.rows()
    builder = DiagramBuilder()
    order = 0 if rate_name is None else 1
    src = builder.AddNamedSystem("trajectory", TrajectorySource(
        trajectory, output_derivative_order=order, zero_derivatives_beyond_limits=True))
    if rate_name is None:
        builder.ExportOutput(src.get_output_port(), value_name)
    else:
        split = builder.AddNamedSystem("value_and_rate", Demultiplexer([rows, rows]))
        builder.Connect(src.get_output_port(), split.get_input_port())
        builder.ExportOutput(split.get_output_port(0), value_name)
        builder.ExportOutput(split.get_output_port(1), rate_name)
    diagram = builder.Build()
    diagram.set_name(value_name.removesuffix("_m").removesuffix("_N") + "_source")
    return diagram


def _trajectory(t_s, values, rates=None) -> PiecewisePolynomial:
    t_s = np.asarray(t_s, float)
    values = np.atleast_2d(np.asarray(values, float))
    if t_s.ndim != 1 or len(t_s) < 2 or values.shape[1] != len(t_s):
        raise ValueError("t_s must be 1-D (length >= 2) and the profiles must have one sample per "
                         f"time; got t_s {t_s.shape}, profiles {values.shape}")
    if not np.all(np.diff(t_s) > 0):
        raise ValueError("t_s must be strictly increasing")
    if rates is None:
        return PiecewisePolynomial.FirstOrderHold(t_s, values)
    return PiecewisePolynomial.CubicHermite(t_s, values, np.atleast_2d(np.asarray(rates, float)))


def _check_samples(t_s, name, values, rate_name, rates):
    check.finite_array("t_s", t_s)
    check.finite_array(name, values)
    if rates is not None:
        check.finite_array(rate_name, rates)


def road_source(t_s, z_m, rate_m_per_s=None) -> Diagram:
    """Road heights ``z_m`` (one row per wheel, or 1-D) sampled at ``t_s``: outputs
    ``road_height_m`` and ``road_height_rate_m_per_s``. Without ``rate_m_per_s`` the profile is
    linearly interpolated and the rate is the slope of the current interval (height and rate
    consistent); with it, cubic Hermite through the exact heights and rates at the samples."""
    _check_samples(t_s, "z_m", z_m, "rate_m_per_s", rate_m_per_s)
    return trajectory_source(_trajectory(t_s, z_m, rate_m_per_s), "road_height_m",
                             "road_height_rate_m_per_s")


def force_source(t_s, force_N, rate_N_per_s=None) -> Diagram:
    """A sampled force: output ``external_force_N`` (interpolated as in :func:`road_source`)."""
    _check_samples(t_s, "force_N", force_N, "rate_N_per_s", rate_N_per_s)
    return trajectory_source(_trajectory(t_s, force_N, rate_N_per_s), "external_force_N")


def knots(duration_s: float, step_s: float = SOURCE_STEP_S) -> np.ndarray:
    """Sample times 0, step, ..., covering ``duration_s``."""
    check.positive("duration_s", duration_s)
    check.positive("step_s", step_s)
    return np.arange(int(math.ceil(duration_s / step_s - 1e-9)) + 1) * step_s


def sine(t_s, amplitude: float, frequency_hz: float):
    """A sin(2 pi f t) and its rate at ``t_s`` (seed 3.3.1)."""
    check.number("amplitude", amplitude)
    check.positive("frequency_hz", frequency_hz)
    w = 2 * math.pi * frequency_hz
    return amplitude * np.sin(w * t_s), amplitude * w * np.cos(w * t_s)


def smoothed_bump(t_s, height_m: float, width_m: float, speed_m_per_s: float,
                  start_s: float = 0.0):
    """Seed eq. 3.5 at ``t_s``: h_b/2 (1 - cos(2 pi V (t - t0) / w_b)) for 0 <= t - t0 <= w_b / V,
    zero elsewhere; returns (height, rate)."""
    check.number("height_m", height_m)
    check.positive("width_m", width_m)
    check.positive("speed_m_per_s", speed_m_per_s)
    check.number("start_s", start_s)
    tau = np.asarray(t_s, float) - start_s
    on = (tau >= 0.0) & (tau <= width_m / speed_m_per_s)
    k = 2 * math.pi * speed_m_per_s / width_m
    return (np.where(on, height_m / 2 * (1 - np.cos(k * tau)), 0.0),
            np.where(on, height_m / 2 * k * np.sin(k * tau), 0.0))


def bump_duration_s(width_m: float, speed_m_per_s: float) -> float:
    check.positive("width_m", width_m)
    check.positive("speed_m_per_s", speed_m_per_s)
    return width_m / speed_m_per_s


def sine_force(t_s, amplitude_N: float = 2132.0, frequency_hz: float = 2.8, start_s: float = 0.0,
               cycles: float = 1.0):
    """``cycles`` cycles of F0 sin(2 pi f (t - t0)) from ``start_s``, zero elsewhere; returns
    (force, rate)."""
    check.number("amplitude_N", amplitude_N)
    check.positive("frequency_hz", frequency_hz)
    check.number("start_s", start_s)
    check.positive("cycles", cycles)
    tau = np.asarray(t_s, float) - start_s
    on = (tau >= 0.0) & (tau <= cycles / frequency_hz)
    f, fd = sine(tau, amplitude_N, frequency_hz)
    return np.where(on, f, 0.0), np.where(on, fd, 0.0)


@dc.dataclass
class RandomRoadApproach1:
    """Parameters of approach 1 (seed 3.3.3, chapter 4 values)."""

    speed_m_per_s: float = 30.6
    alpha_rad_s_per_m2: float = 0.127
    sigma_m: float = 7.5e-3
    tyre_radius_m: float = 0.341
    sample_s: float = 2.5e-4

    def __post_init__(self):
        check.positive("speed_m_per_s", self.speed_m_per_s)
        check.positive("alpha_rad_s_per_m2", self.alpha_rad_s_per_m2)
        check.non_negative("sigma_m", self.sigma_m)
        check.positive("tyre_radius_m", self.tyre_radius_m)
        check.positive("sample_s", self.sample_s)


def _check_random(seed, duration_s, sample_s):
    check.seed("seed", seed)
    check.positive("duration_s", duration_s)
    if round(duration_s / sample_s) < 1:
        raise check.ParameterError(f"duration_s = {duration_s!r} is shorter than one sample "
                                   f"(sample_s = {sample_s!r})")


def ou_profile(seed: int, duration_s: float, p: RandomRoadApproach1):
    """Unfiltered approach-1 road z(t): exact discretisation of dz/dt = -alpha V z + w."""
    check.instance("p", p, RandomRoadApproach1)
    _check_random(seed, duration_s, p.sample_s)
    a = p.alpha_rad_s_per_m2 * p.speed_m_per_s
    n = int(round(duration_s / p.sample_s)) + 1
    t = np.arange(n) * p.sample_s
    rng = np.random.default_rng(seed)
    phi = math.exp(-a * p.sample_s)
    z0 = rng.standard_normal() * p.sigma_m  # stationary start
    noise = rng.standard_normal(n) * p.sigma_m * math.sqrt(1 - phi**2)
    noise[0] = 0.0
    z, _ = lfilter([1.0], [1.0, -phi], noise, zi=[phi * z0])
    return t, z


def rigid_ring_filter(x_m: np.ndarray, z_m: np.ndarray, radius_m: float) -> np.ndarray:
    """Height of the centre of a rigid ring rolling over the profile, minus its radius: the envelope
    max over the ring's footprint of z(xi) - (R - sqrt(R^2 - (xi - x)^2))."""
    check.finite_array("x_m", x_m, min_length=2)
    check.finite_array("z_m", z_m)
    check.positive("radius_m", radius_m)
    dx = x_m[1] - x_m[0]
    # The ring touches within sqrt(2 R dz) of the centre line; 0.15 m covers 3 cm of relief.
    half = int(min(radius_m, 0.15) / dx)
    out = z_m.copy()
    for k in range(1, half + 1):
        drop = radius_m - math.sqrt(radius_m**2 - (k * dx) ** 2)
        ahead = np.concatenate([z_m[k:], np.full(k, z_m[-1])]) - drop
        behind = np.concatenate([np.full(k, z_m[0]), z_m[:-k]]) - drop
        out = np.maximum(out, np.maximum(ahead, behind))
    return out


def random_road_profile(seed: int, duration_s: float, p: RandomRoadApproach1 = None,
                        *, geometric_filter: bool = True):
    """Approach-1 road (t, z) for ``seed``, through the rigid-ring filter unless disabled, shifted
    to start at zero height (the stationary process keeps its statistics; only its mean moves)."""
    check.optional_instance("p", p, RandomRoadApproach1, "a RandomRoadApproach1 or None")
    check.boolean("geometric_filter", geometric_filter)
    p = p or RandomRoadApproach1()
    t, z = ou_profile(seed, duration_s, p)
    if geometric_filter:
        z = rigid_ring_filter(t * p.speed_m_per_s, z, p.tyre_radius_m)
    return t, z - z[0]


def random_force_profile(seed: int, duration_s: float, *, rms_N: float = 400.0,
                         cutoff_hz: float = 10.0, sample_s: float = 1e-3):
    """A seeded random force: white noise through a 2nd-order Butterworth low-pass, scaled to
    ``rms_N``."""
    check.positive("sample_s", sample_s)
    _check_random(seed, duration_s, sample_s)
    check.non_negative("rms_N", rms_N)
    nyquist = 0.5 / sample_s
    check.number("cutoff_hz", cutoff_hz, 0.0, nyquist, low_open=True, high_open=True,
                 allowed=f"(0, {nyquist:g}), below the Nyquist frequency 1 / (2 sample_s)")
    n = int(round(duration_s / sample_s)) + 1
    rng = np.random.default_rng(seed)
    b, a = butter(2, cutoff_hz * 2 * sample_s)
    f = lfilter(b, a, rng.standard_normal(n))
    f *= rms_N / np.sqrt(np.mean(f**2))
    return np.arange(n) * sample_s, f


ISO8608_CLASSES = "ABCDEFGH"


def iso8608_gd_n0(road_class: str) -> float:
    """G_d(n0 = 0.1 cycles/m) = 1e-6 * 2^(2k), k = 2 (A) .. 9 (H) (seed 3.3.3), m^3."""
    check.choice("road_class", road_class, ISO8608_CLASSES)
    k = ISO8608_CLASSES.index(road_class) + 2
    return 1e-6 * 2.0 ** (2 * k)


ISO8608_N_MIN_PER_M = 0.011
"""Lower end of the harmonic sum, cycles/m: ISO 8608's, not seed 3.3.3's 0.1 (a text defect)."""


def iso8608_profile(road_class: str, length_m: float, seed, *, dx_m: float = 0.01,
                    n_min=ISO8608_N_MIN_PER_M, n_max=10.0, dn=0.005, waviness=2.0, n0=0.1):
    """Approach 2 (eq. 3.8-3.9): h(x) = sum A_i cos(2 pi n_i x + phi_i) - h(0),
    A_i = sqrt(2 G_d(n_i) dn), G_d(n) = G_d(n0) (n / n0)^-waviness, random phases from ``seed`` (an
    int or a numpy SeedSequence), n_i from ``n_min`` to ``n_max`` in steps ``dn`` (seed 3.3.3:
    dn 0.005, n0 0.1, waviness 2; the sum starts at ISO 8608's 0.011 cycles/m). The profile starts
    at zero height. Returns (x, h)."""
    check.choice("road_class", road_class, ISO8608_CLASSES)
    check.positive("length_m", length_m)
    check.seed("seed", seed, sequence_ok=True)
    check.positive("dx_m", dx_m)
    check.positive("n_min", n_min)
    check.number("n_max", n_max, n_min, math.inf, low_open=True)
    check.positive("dn", dn)
    check.number("waviness", waviness)
    check.positive("n0", n0)
    n = np.arange(n_min, n_max + 1e-12, dn)
    amp = np.sqrt(2 * iso8608_gd_n0(road_class) * (n / n0) ** (-waviness) * dn)
    phase = np.random.default_rng(seed).uniform(0, 2 * np.pi, len(n))
    x = np.arange(0.0, length_m + 1e-12, dx_m)
    h = np.zeros_like(x)
    for a_i, n_i, p_i in zip(amp, n, phase, strict=True):
        h += a_i * np.cos(2 * np.pi * n_i * x + p_i)
    return x, h - h[0]


def iso8608_tracks(road_class: str, length_m: float, seed: int, *, dx_m: float = 0.01):
    """Independent left and right ISO 8608 tracks (phases from two children of ``seed``'s
    SeedSequence). Returns (x, left, right)."""
    check.choice("road_class", road_class, ISO8608_CLASSES)
    check.positive("length_m", length_m)
    check.seed("seed", seed)
    check.positive("dx_m", dx_m)
    left_seq, right_seq = np.random.SeedSequence(seed).spawn(2)
    x, left = iso8608_profile(road_class, length_m, left_seq, dx_m=dx_m)
    _, right = iso8608_profile(road_class, length_m, right_seq, dx_m=dx_m)
    return x, left, right


def delayed(t_s: np.ndarray, z_m: np.ndarray, delay_s: float) -> np.ndarray:
    """``z`` delayed by ``delay_s`` (rear wheels: wheelbase / V), zero before it arrives."""
    check.non_negative("delay_s", delay_s)
    return np.interp(t_s - delay_s, t_s, z_m, left=0.0)
