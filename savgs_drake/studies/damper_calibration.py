"""Calibration of the digressive damper to the thesis's rule (seed Table 3.4, Fig 3.6 caption).

The thesis keeps the linear damper coefficient at c = 0.41 c0, c0 being the maximum slope of the
nonlinear curve, and chooses c0 "such that the frequency responses of the linearised GT model to an
average quality random road match well the PSDs of the nonlinear GT model for the same road" (an
average road is ISO 8608 class C, Fig 3.10). Here c is fixed by c_eq (seed 6.1.2) through the
calibrated geometry, c0 = c / 0.41 follows, and the free parameter of our curve is its knee v_k
(:class:`savgs_drake.params.Damper`). It is chosen so that on ISO class C at 100 km/h the nonlinear
passive full car's dampers are, in the mean, the linear one:

    c_equiv = -E[F v] / E[v^2] = c        (F the damper force, v the strut extension rate),

the equivalent coefficient of statistical linearisation (it minimises E[(F + c v)^2]). Because the
curve is digressive, c_equiv falls as the strut speeds grow: on smoother roads the damper is
stiffer than c, on rougher ones softer (:func:`curve_equivalent`).

Procedure (:func:`calibrate_damper`): simulate the nonlinear passive full car on the road, pool the
logged strut rates of each axle (left and right share a damper), solve for the knee that makes the
curve's equivalent on those rates equal to c, and repeat with the new knees until they move by less
than ``tol`` (the strut speeds depend on the damping, so this is a fixed point; two or three
passes). :func:`check_damper` then scores a set of knees: per corner c_equiv / c from the logged
force and rate, and the heave / pitch / roll acceleration PSDs of the nonlinear car against the
linear FCL (damper c) driven by the same four road profiles, in third-octave bands over 1-10 Hz.
"""

import copy
import dataclasses as dc
import re
from pathlib import Path

import control
import numpy as np
from scipy import optimize, signal

from savgs_drake.analysis.metrics import rms
from savgs_drake.analysis.trim import trim
from savgs_drake.diagrams.full_car import FullCarConfig, FullCarRoadConfig
from savgs_drake.diagrams.quarter_car import QuarterCarConfig, QuarterCarParams, RoadConfig
from savgs_drake.diagrams.rig import Prepared
from savgs_drake.linear import lti
from savgs_drake.linear.full_car import linearise_full_car
from savgs_drake.params import Corner, ParameterError, load_actuator, load_corner, load_inner_loop
from savgs_drake.studies.designs import prepare_full_car
from savgs_drake.studies.full_car import simulate_full_car
from savgs_drake.studies.quarter_car import simulate_quarter_car
from savgs_drake.systems.full_car_plant import CORNERS
from savgs_drake.systems.suspension_forces import damper_force

BODY_ACCELERATIONS = ("heave_acceleration_m_per_s2", "pitch_acceleration_rad_per_s2",
                      "roll_acceleration_rad_per_s2")
PSD_BAND_HZ = (1.0, 10.0)
TOLERANCE_EQUIVALENT = 0.05
"""Calibration target: per corner |c_equiv / c - 1| <= 5 % on the calibration road."""
TOLERANCE_PSD_DB = 2.0
"""Calibration target: body acceleration PSDs within 2 dB of the linear FCL, 1-10 Hz."""


def equivalent_coefficient(rate_m_per_s, force_N) -> float:
    """-sum(F v) / sum(v^2): the linear coefficient equivalent to a logged damper (N s/m)."""
    v, f = np.asarray(rate_m_per_s, float), np.asarray(force_N, float)
    return float(-np.sum(f * v) / np.sum(v * v))


def curve_equivalent(damper, rate_m_per_s) -> float:
    """Equivalent coefficient of the nonlinear curve of ``damper`` on the strut rates given."""
    v = np.asarray(rate_m_per_s, float)
    return equivalent_coefficient(v, damper_force(float, damper, v, "nonlinear"))


def gaussian_equivalent(damper, rms_m_per_s: float, n: int = 80) -> float:
    """Equivalent coefficient of the curve for Gaussian strut rates of the given rms (N s/m)."""
    x, w = np.polynomial.hermite_e.hermegauss(n)
    v = rms_m_per_s * x
    f = damper_force(float, damper, v, "nonlinear")
    return float(-np.sum(w * f * v) / np.sum(w * v * v))


def knee_for_rates(damper, rate_m_per_s) -> float:
    """The knee v_k that makes the curve's equivalent on these rates equal to c (m/s)."""
    v = np.asarray(rate_m_per_s, float)
    target = damper.linear_Ns_per_m

    def miss(log_vk):
        trial = dc.replace(damper, knee_speed_m_per_s=float(np.exp(log_vk)))
        return curve_equivalent(trial, v) - target

    scale = rms(v)
    return float(np.exp(optimize.brentq(miss, np.log(scale * 1e-3), np.log(scale * 1e3), xtol=1e-10)))


def with_knees(knees: dict, front: Corner = None, rear: Corner = None):
    """Copies of the front and rear corners with the given knees (``{"front": vk, "rear": vk}``)."""
    out = {}
    for axle, base in (("front", front or load_corner("front")), ("rear", rear or load_corner("rear"))):
        p = copy.deepcopy(base)
        p.damper.knee_speed_m_per_s = float(knees[axle])
        out[axle] = p.validate()
    return out


@dc.dataclass
class DamperCheck:
    """A nonlinear passive full-car run scored against the linear model (see module docstring)."""
    road: str
    speed_kmh: float
    length_m: float
    seed: int
    knee_m_per_s: dict
    """Per axle."""
    strut_rate_rms_m_per_s: dict
    """Per corner."""
    equivalent_Ns_per_m: dict
    """Per corner, from the logged damper force and strut rate."""
    equivalent_ratio: dict
    """Per corner, equivalent / c."""
    psd_error_db: dict
    """Per body acceleration: the band errors (nonlinear - linear) in dB, third-octave bands."""
    band_centres_hz: list

    @property
    def max_equivalent_error(self) -> float:
        return max(abs(r - 1.0) for r in self.equivalent_ratio.values())

    @property
    def max_psd_error_db(self) -> float:
        return max(max(abs(e) for e in errs) for errs in self.psd_error_db.values())

    @property
    def met(self) -> bool:
        return (self.max_equivalent_error <= TOLERANCE_EQUIVALENT
                and self.max_psd_error_db <= TOLERANCE_PSD_DB)

    def as_json(self):
        d = dc.asdict(self)
        d.update(max_equivalent_error=self.max_equivalent_error,
                 max_psd_error_db=self.max_psd_error_db, met=self.met,
                 tolerance_equivalent=TOLERANCE_EQUIVALENT, tolerance_psd_db=TOLERANCE_PSD_DB)
        return d


def _passive_run(corners, road_class, speed_kmh, length_m, seed):

    config = FullCarConfig("passive", FullCarRoadConfig(road_class, seed, speed_kmh, length_m),
                           damper_model="nonlinear")
    return simulate_full_car(config, prepare_full_car(config, front=corners["front"],
                                                      rear=corners["rear"]))


def third_octave_errors_db(t, nonlinear, linear, band_hz=PSD_BAND_HZ, nperseg_s=4.0):
    """Band-power ratio (dB) of two signals' Welch PSDs in third-octave bands within ``band_hz``."""
    dt = float(t[1] - t[0])
    n = min(len(t), int(nperseg_s / dt))
    f, p_nl = signal.welch(nonlinear, fs=1 / dt, nperseg=n)
    _, p_l = signal.welch(linear, fs=1 / dt, nperseg=n)
    # Base-ten third octaves (IEC 61260): centres 10^(k/10) Hz from band_hz[0] to band_hz[1].
    k = np.arange(round(10 * np.log10(band_hz[0])), round(10 * np.log10(band_hz[1])) + 1)
    centres = 10.0 ** (k / 10)
    errs = []
    for fc in centres:
        band = (f >= fc * 10 ** (-1 / 20)) & (f < fc * 10 ** (1 / 20))
        errs.append(float(10 * np.log10(np.sum(p_nl[band]) / np.sum(p_l[band]))))
    return [float(c) for c in centres], errs


def linear_body_response(run, corners, *, fcl=None):
    """The linear FCL (damper c, links held) driven by the road heights the run saw: heave, pitch
    and roll accelerations on the run's time grid."""


    fcl = fcl or linearise_full_car(90.0, road_input="height", front=corners["front"],
                                    rear=corners["rear"])
    t = run.time_s
    u = np.zeros((len(fcl.inputs), len(t)))
    for c in CORNERS:
        u[fcl.inputs.index(f"{c}_road_height_m")] = run.signals[f"{c}_road_height_m"]
    # First-order hold at the log step: the road profile is linear between its samples.
    y = lti.sampled_response(control.ss(fcl.A, fcl.B, fcl.C, fcl.D), t, u)
    return {name: y[fcl.outputs.index(name)] for name in BODY_ACCELERATIONS}


def check_damper(corners=None, *, road_class="C", speed_kmh=100.0, length_m=1000.0, seed=0,
                 run=None) -> DamperCheck:
    """Score the dampers of ``corners`` (``{"front": Corner, "rear": Corner}``, default the packaged
    ones) on a nonlinear passive full-car run (or the given ``run`` of those corners)."""
    corners = corners or {"front": load_corner("front"), "rear": load_corner("rear")}
    run = run or _passive_run(corners, road_class, speed_kmh, length_m, seed)
    sig = run.signals
    eq, ratio, vrms = {}, {}, {}
    for c in CORNERS:
        v, f = sig[f"{c}_strut_rate_m_per_s"], sig[f"{c}_damper_force_N"]
        eq[c] = equivalent_coefficient(v, f)
        ratio[c] = eq[c] / corners[c.split("_")[0]].damper.linear_Ns_per_m
        vrms[c] = rms(v)
    lin = linear_body_response(run, corners)
    psd_err = {}
    for name in BODY_ACCELERATIONS:
        centres, psd_err[name] = third_octave_errors_db(run.time_s, sig[name], lin[name])
    return DamperCheck(road_class, speed_kmh, length_m, seed,
                       {a: corners[a].damper.knee_speed_m_per_s for a in ("front", "rear")},
                       vrms, eq, ratio, psd_err, centres)


@dc.dataclass
class DamperCalibration:
    knee_m_per_s: dict
    """Calibrated knee per axle."""
    history: list
    """Knees per pass (the first entry is the starting point)."""
    check: DamperCheck
    """The calibrated knees scored on the calibration road."""
    def as_json(self):
        return {"knee_m_per_s": self.knee_m_per_s, "history": self.history,
                "passes": len(self.history) - 1, "check": self.check.as_json()}


def calibrate_damper(*, road_class="C", speed_kmh=100.0, length_m=1000.0, seed=0, tol=0.005,
                     max_passes=6, start=None) -> DamperCalibration:
    """Fixed-point calibration of the knees (module docstring). Raises RuntimeError when the knees
    have not settled within ``max_passes``."""
    corners = {"front": load_corner("front"), "rear": load_corner("rear")}
    knees = dict(start or {a: corners[a].damper.knee_speed_m_per_s for a in corners})
    history = [dict(knees)]
    for _ in range(max_passes):
        trial = with_knees(knees, corners["front"], corners["rear"])
        run = _passive_run(trial, road_class, speed_kmh, length_m, seed)
        new = {}
        for axle in ("front", "rear"):
            rates = np.concatenate([run.signals[f"{axle}_{side}_strut_rate_m_per_s"]
                                    for side in ("left", "right")])
            new[axle] = knee_for_rates(trial[axle].damper, rates)
        moved = max(abs(new[a] / knees[a] - 1.0) for a in knees)
        knees = new
        history.append(dict(knees))
        if moved < tol:
            final = with_knees(knees, corners["front"], corners["rear"])
            return DamperCalibration(knees, history, check_damper(
                final, road_class=road_class, speed_kmh=speed_kmh, length_m=length_m, seed=seed))
    raise RuntimeError(f"damper knees did not settle within max_passes = {max_passes} "
                       f"(history {history})")


CHAPTER4_DESIGN_ROAD_SEED = 1000
"""Seed of the approach-1 record on which the chapter-4 design damper is measured (ours; not one of
the evaluation seeds, and long enough that the equivalent is a property of the road class)."""
CHAPTER4_DESIGN_ROAD_S = 60.0
ROAD_EQUIVALENT_KEY = "road_equivalent_Ns_per_m"


def quarter_car_road_equivalent(corner: str | Path | Corner = "rear", *,
                                seed=CHAPTER4_DESIGN_ROAD_SEED, duration_s=CHAPTER4_DESIGN_ROAD_S) -> float:
    """Measure the equivalent damper coefficient (N s/m) of the nonlinear passive quarter car on
    the chapter-4 random road (approach 1, seed 3.3.3), from its logged damper force and strut
    rate: the value stored as ``damper.road_equivalent_Ns_per_m`` in a corner's YAML, which the
    chapter-4 designs use (``savgs-drake calibrate-damper --road-equivalent`` runs this)."""
    config = QuarterCarConfig("passive", RoadConfig("random", seed, duration_s), damper_model="nonlinear")
    params = corner if isinstance(corner, Corner) else load_corner(corner)
    prepared = Prepared(QuarterCarParams(params, load_actuator(), load_inner_loop(config.inner_profile)),
                        trim(params, params.link.trim_angle_deg, link_drive="velocity",
                             damper_model="nonlinear"))
    run = simulate_quarter_car(config, prepared)
    return equivalent_coefficient(run.signals["strut_rate_m_per_s"], run.signals["damper_force_N"])


def write_road_equivalent(path: str | Path, value_Ns_per_m: float):
    """Set ``damper.road_equivalent_Ns_per_m`` in the corner YAML ``path`` to ``value_Ns_per_m``
    (its full precision), keeping every other line and comment; atomically."""
    from savgs_drake.atomic import atomic_write_text

    path = Path(path)
    text = path.read_text()
    pattern = re.compile(rf"^(\s+{ROAD_EQUIVALENT_KEY}:\s*)([^\s#]+)", re.MULTILINE)
    if len(pattern.findall(text)) != 1:
        raise ParameterError(f"{path}: expected one line '{ROAD_EQUIVALENT_KEY}: ...' under damper")
    atomic_write_text(path, pattern.sub(lambda m: f"{m.group(1)}{float(value_Ns_per_m)!r}", text))
