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

* :class:`SineRoad` - amplitude, frequency (seed 3.3.1).
* :class:`SmoothedBump` - eq. 3.5: h_b/2 (1 - cos(2 pi V t / w_b)) for 0 <= t - t0 <= w_b / V.
* :func:`random_road_profile` + :class:`ProfileRoad` - approach 1 (eq. 3.6-3.7): the
  Ornstein-Uhlenbeck process dz/dt + alpha V z = w, w white of intensity 2 sigma^2 alpha V, drawn
  exactly on a fine grid from ``numpy.random.default_rng(seed)`` (the same profile on every
  machine), then passed through the rigid-ring geometric filter of the tyre (radius 0.341 m).
* :func:`iso8608_profile` - approach 2 (eq. 3.8-3.9), harmonic sum for classes A..H, used by the
  full car; it shares :class:`ProfileRoad`. The sum starts at ISO 8608's 0.011 cycles/m, not the
  text's 0.1 (a text defect: at 100 km/h 0.1 cycles/m is 2.78 Hz, above the body modes, while the
  thesis's own PSDs peak near 2 Hz, seed 6.4.1 and 7.2.1).
* :class:`SineForce` - one cycle of F0 sin(2 pi f t) (seed 4.4.1: 2132 N at 2.8 Hz; the text's
  "t in [0, 1.8] s" would be five cycles and contradicts "one cycle": one cycle is used).
* :class:`ProfileForce` + :func:`random_force_profile` - a seeded random force (ours: Gaussian
  white noise through a 2nd-order 10 Hz low-pass, 400 N rms; the thesis gives no numbers).

Random sources take an explicit ``seed``; sampled profiles are linearly interpolated in time.
Every road profile starts at zero height, where the car is trimmed (flat road), so no step at
t = 0 is counted as tyre or suspension deflection.
"""

import dataclasses as dc
import math

import numpy as np
from pydrake.systems.framework import LeafSystem
from scipy.signal import lfilter


class SineRoad(LeafSystem):
    """z = A sin(2 pi f t), dz/dt = 2 pi f A cos(2 pi f t)."""

    def __init__(self, amplitude_m: float, frequency_hz: float):
        super().__init__()
        if not frequency_hz > 0:
            raise ValueError(f"frequency_hz = {frequency_hz!r} is outside the allowed range (0, inf)")
        self._a, self._w = amplitude_m, 2 * math.pi * frequency_hz
        self.DeclareVectorOutputPort("road_height_m", 1, self._height)
        self.DeclareVectorOutputPort("road_height_rate_m_per_s", 1, self._rate)

    def _height(self, context, out):
        out.SetAtIndex(0, self._a * math.sin(self._w * context.get_time()))

    def _rate(self, context, out):
        out.SetAtIndex(0, self._a * self._w * math.cos(self._w * context.get_time()))


class SmoothedBump(LeafSystem):
    """Seed eq. 3.5 starting at ``start_s``: height h_b, width w_b, crossed at speed V."""

    def __init__(self, height_m: float, width_m: float, speed_m_per_s: float, start_s: float = 0.0):
        super().__init__()
        if not width_m > 0:
            raise ValueError(f"width_m = {width_m!r} is outside the allowed range (0, inf)")
        if not speed_m_per_s > 0:
            raise ValueError(f"speed_m_per_s = {speed_m_per_s!r} is outside the allowed range (0, inf)")
        self._h, self._w, self._v, self._t0 = height_m, width_m, speed_m_per_s, start_s
        self.duration_s = width_m / speed_m_per_s
        self.DeclareVectorOutputPort("road_height_m", 1, self._height)
        self.DeclareVectorOutputPort("road_height_rate_m_per_s", 1, self._rate)

    def _phase(self, t):
        tau = t - self._t0
        return tau if 0.0 <= tau <= self.duration_s else None

    def _height(self, context, out):
        tau = self._phase(context.get_time())
        out.SetAtIndex(0, 0.0 if tau is None else
                       self._h / 2 * (1 - math.cos(2 * math.pi * self._v / self._w * tau)))

    def _rate(self, context, out):
        tau = self._phase(context.get_time())
        k = 2 * math.pi * self._v / self._w
        out.SetAtIndex(0, 0.0 if tau is None else self._h / 2 * k * math.sin(k * tau))


class ProfileRoad(LeafSystem):
    """A sampled road height z(t) (uniform step), linearly interpolated; the rate is the slope of
    the current interval, so height and rate are consistent."""

    def __init__(self, t_s: np.ndarray, z_m: np.ndarray):
        super().__init__()
        t_s, z_m = np.asarray(t_s, float), np.asarray(z_m, float)
        if t_s.ndim != 1 or t_s.shape != z_m.shape or len(t_s) < 2:
            raise ValueError("t_s and z_m must be 1-D arrays of the same length >= 2")
        self._t, self._z = t_s, z_m
        self._slope = np.diff(z_m) / np.diff(t_s)
        self.DeclareVectorOutputPort("road_height_m", 1, self._height)
        self.DeclareVectorOutputPort("road_height_rate_m_per_s", 1, self._rate)

    def _index(self, t):
        return int(np.clip(np.searchsorted(self._t, t, side="right") - 1, 0, len(self._slope) - 1))

    def _height(self, context, out):
        t = context.get_time()
        k = self._index(t)
        out.SetAtIndex(0, self._z[k] + self._slope[k] * (min(t, self._t[-1]) - self._t[k]))

    def _rate(self, context, out):
        t = context.get_time()
        out.SetAtIndex(0, self._slope[self._index(t)] if t <= self._t[-1] else 0.0)


class SineForce(LeafSystem):
    """One cycle of F0 sin(2 pi f (t - t0)), zero elsewhere."""

    def __init__(self, amplitude_N: float = 2132.0, frequency_hz: float = 2.8, start_s: float = 0.0,
                 cycles: float = 1.0):
        super().__init__()
        self._f0, self._f, self._t0 = amplitude_N, frequency_hz, start_s
        self._end = start_s + cycles / frequency_hz
        self.DeclareVectorOutputPort("external_force_N", 1, self._force)

    def _force(self, context, out):
        t = context.get_time()
        on = self._t0 <= t <= self._end
        out.SetAtIndex(0, self._f0 * math.sin(2 * math.pi * self._f * (t - self._t0)) if on else 0.0)


class ProfileForce(LeafSystem):
    """A sampled force F(t), linearly interpolated (zero after the last sample)."""

    def __init__(self, t_s: np.ndarray, force_N: np.ndarray):
        super().__init__()
        self._t, self._f = np.asarray(t_s, float), np.asarray(force_N, float)
        self.DeclareVectorOutputPort("external_force_N", 1, self._force)

    def _force(self, context, out):
        t = context.get_time()
        out.SetAtIndex(0, float(np.interp(t, self._t, self._f, right=0.0)))


@dc.dataclass
class RandomRoadApproach1:
    """Parameters of approach 1 (seed 3.3.3, chapter 4 values)."""

    speed_m_per_s: float = 30.6
    alpha_rad_s_per_m2: float = 0.127
    sigma_m: float = 7.5e-3
    tyre_radius_m: float = 0.341
    sample_s: float = 2.5e-4


def ou_profile(seed: int, duration_s: float, p: RandomRoadApproach1):
    """Unfiltered approach-1 road z(t): exact discretisation of dz/dt = -alpha V z + w."""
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
    p = p or RandomRoadApproach1()
    t, z = ou_profile(seed, duration_s, p)
    if geometric_filter:
        z = rigid_ring_filter(t * p.speed_m_per_s, z, p.tyre_radius_m)
    return t, z - z[0]


def random_force_profile(seed: int, duration_s: float, *, rms_N: float = 400.0,
                         cutoff_hz: float = 10.0, sample_s: float = 1e-3):
    """A seeded random force: white noise through a 2nd-order Butterworth low-pass, scaled to
    ``rms_N``."""
    from scipy.signal import butter, lfilter

    n = int(round(duration_s / sample_s)) + 1
    rng = np.random.default_rng(seed)
    b, a = butter(2, cutoff_hz * 2 * sample_s)
    f = lfilter(b, a, rng.standard_normal(n))
    f *= rms_N / np.sqrt(np.mean(f**2))
    return np.arange(n) * sample_s, f


ISO8608_CLASSES = "ABCDEFGH"


def iso8608_gd_n0(road_class: str) -> float:
    """G_d(n0 = 0.1 cycles/m) = 1e-6 * 2^(2k), k = 2 (A) .. 9 (H) (seed 3.3.3), m^3."""
    if road_class not in ISO8608_CLASSES:
        raise ValueError(f"road_class = {road_class!r} is not one of {list(ISO8608_CLASSES)}")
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
    if not length_m > 0:
        raise ValueError(f"length_m = {length_m!r} is outside the allowed range (0, inf)")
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
    left_seq, right_seq = np.random.SeedSequence(seed).spawn(2)
    x, left = iso8608_profile(road_class, length_m, left_seq, dx_m=dx_m)
    _, right = iso8608_profile(road_class, length_m, right_seq, dx_m=dx_m)
    return x, left, right


def delayed(t_s: np.ndarray, z_m: np.ndarray, delay_s: float) -> np.ndarray:
    """``z`` delayed by ``delay_s`` (rear wheels: wheelbase / V), zero before it arrives."""
    return np.interp(t_s - delay_s, t_s, z_m, left=0.0)
