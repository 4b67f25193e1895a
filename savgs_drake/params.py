"""Typed, validated model parameters loaded from the YAML files in ``systems/models``.

Every number lives once: in a YAML file (which cites the thesis table it comes from; seed = C. Cheng,
PhD thesis, Imperial College London, 2018) or, for the thesis's reference-only values, in
:mod:`savgs_drake.thesis`. The dataclasses here carry no defaults for what the YAML files provide, so
a file missing a key is an error, never a silent fallback (the few defaults kept are model choices
no file carries, each saying so). All values are SI: lengths in m, masses in kg, stiffness N/m,
damping N s/m.

Loading (:func:`load_typed_yaml`) goes through Drake's :func:`pydrake.common.yaml.yaml_load_typed`,
which rejects unknown keys; missing keys are rejected before it, and :meth:`validate` then checks
every value against its allowed range. Each failure is one :class:`ParameterError` line naming the
file and the key (and the value and the range).

Axis convention (stated once for the whole toolbox): Drake's world, x forward, y left, z up, gravity
along -z. The thesis uses SAE axes (z down); signs are converted only where results are compared with
the thesis or reported.
"""

import dataclasses as dc
import math
import re
import typing
from collections.abc import Mapping
from importlib import resources
from pathlib import Path

import yaml
from pydrake.common.yaml import yaml_load_typed

from savgs_drake.errors import ParameterError  # noqa: F401  (re-exported: users import it from here)

GRAVITY_M_PER_S2 = 9.81

HARDPOINT_NAMES = ("A", "B", "C", "D", "E", "G", "H")
"""Hardpoints of seed Fig 3.3 given as data (F and I are derived, see :class:`Hardpoints`)."""
MEMBERS = (("A", "B", "lower wishbone"), ("C", "D", "upper wishbone"), ("B", "D", "upright"),
           ("A", "E", "lower wishbone (strut eye)"), ("B", "H", "upright (wheel centre)"))
"""Rigid members between hardpoints; none may be shorter than ``MIN_MEMBER_LENGTH_M``."""
MIN_MEMBER_LENGTH_M = 0.01


def _check(key: str, value: float, low: float, high: float, *, low_open=False, high_open=False):
    ok_low = value > low if low_open else value >= low
    ok_high = value < high if high_open else value <= high
    if not (math.isfinite(value) and ok_low and ok_high):
        lo = "(" if low_open else "["
        hi = ")" if high_open else "]"
        raise ParameterError(f"{key} = {value!r} is outside the allowed range {lo}{low}, {high}{hi}")


def _positive(key, value, high=math.inf):
    _check(key, value, 0.0, high, low_open=True, high_open=math.isinf(high))


@dc.dataclass(frozen=True)
class Range:
    """The physical range of one parameter: ``low`` .. ``high`` (inclusive) in ``unit`` (the SI
    unit its name carries), and ``why`` the bounds are what they are."""

    low: float
    high: float
    unit: str
    why: str


PHYSICAL_RANGES = {
    # One corner of a passenger car (city car to a heavy SUV), dotted keys as in the corner files.
    # The bounds are an order of magnitude wider than typical where the models still describe the
    # car, so that every packaged file and every study's variation (damper x0.5..3, the full car's
    # corner shares of its sprung mass) loads; what lies outside is a typing or unit error.
    "corner": {
        "sprung_mass_kg": Range(50.0, 1100.0, "kg",
                                "a quarter of a 400 kg microcar's body to a quarter of a 3000 kg "
                                "SUV's at a 70 % axle share; a payload is payload_kg"),
        "payload_kg": Range(0.0, 1000.0, "kg", "MAX_PAYLOAD_KG: what the variations may add"),
        "unsprung_mass_kg": Range(10.0, 200.0, "kg",
                                  "a small car's wheel, hub and brake (~25 kg) to a solid-axle "
                                  "truck corner (~150 kg)"),
        "wishbone_mass_kg": Range(0.01, 20.0, "kg",
                                  "a numerical stand-in for the massless linkage (>= 0.01 keeps the "
                                  "mass matrix regular) up to a steel arm"),
        "spring_stiffness_N_per_m": Range(1.0e4, 1.0e6, "N/m",
                                          "the strut spring, 10 N/mm (a soft spring on a short "
                                          "lever) to 1000 N/mm (a race spring at a 0.5 strut "
                                          "ratio); 92 and 158 N/mm in Table 3.5"),
        "sprung_cm_m.0": Range(-2.0, 2.0, "m", "within a car's half-width of the wheel centre"),
        "sprung_cm_m.1": Range(-2.0, 2.0, "m", "within a car's height of the ground"),
        "damper.linear_Ns_per_m": Range(300.0, 6.0e4, "N s/m",
                                        "the strut damper's coefficient: 300 N s/m (a worn damper "
                                        "at the wheel) to 60 kN s/m (a stiff damper at a 0.4 strut "
                                        "ratio, x3 for the damper sweeps)"),
        "damper.linear_fraction": Range(0.05, 1.0, "1", "c / c0: 1 is a linear damper; Table 3.4: 0.41"),
        "damper.knee_speed_m_per_s": Range(0.005, 2.0, "m/s",
                                           "a digressive valve opens between a few mm/s and 1 m/s "
                                           "of stroke speed"),
        "damper.high_speed_slope_ratio": Range(0.0, 1.0, "1", "blow-off slope / c0"),
        "damper.road_equivalent_Ns_per_m": Range(100.0, 1.5e5, "N s/m",
                                                 "between the blow-off slope and c0 of a damper in "
                                                 "range"),
        "tyre.stiffness_N_per_m": Range(5.0e4, 1.0e6, "N/m",
                                        "vertical stiffness of a passenger tyre: ~150 kN/m (a "
                                        "high-profile tyre) to ~400 kN/m (run-flat); 275 kN/m in "
                                        "Table 3.5"),
        "tyre.damping_Ns_per_m": Range(0.0, 5000.0, "N s/m",
                                       "a tyre's structural damping is a few hundred N s/m "
                                       "(Table 3.5: 300)"),
        "tyre.radius_m": Range(0.2, 0.6, "m", "13-inch city-car tyres (0.27 m) to SUV tyres (0.4 m)"),
        "link.length_m": Range(0.003, 0.1, "m",
                               "the SAVGS single link: 11 and 15 mm (Table 3.6); beyond 0.1 m it "
                               "is no longer a short link at the strut top"),
        "link.inertia_kg_m2": Range(0.001, 5.0, "kg m^2",
                                    "the link with the reflected rotor and gearbox (Table 3.6: "
                                    "0.16 kg m^2)"),
        "link.mass_kg": Range(0.01, 5.0, "kg", "a small steel link (the 6 kg actuator is sprung)"),
        "link.trim_angle_deg": Range(0.0, 180.0, "deg", "the link's half turn, shortest to longest strut"),
        "link.velocity_servo_damping_Nms_per_rad": Range(1.0, 1.0e7, "N m s/rad",
                                                         "a numerical stiffness of the ideal drive"),
        "link.lock_bandwidth_hz": Range(0.01, 100.0, "Hz", "a numerical hold of the passive link"),
        **{f"hardpoints_m.{p}.{i}": Range(-2.0, 2.0, "m", "within a car's size of frame S's origin")
           for p in HARDPOINT_NAMES for i in (0, 1)},
        "bump_stop_m": Range(0.02, 0.3, "m", "wheel travel of a passenger car in bump"),
        "rebound_stop_m": Range(0.02, 0.3, "m", "wheel travel of a passenger car in rebound"),
    },
    # The car of Table 3.5 and its kind: city car to large SUV.
    "vehicle": {
        "sprung_mass_kg": Range(400.0, 3500.0, "kg",
                                "a microcar's body to a large SUV's with MAX_PAYLOAD_KG on board"),
        "unsprung_mass_front_kg": Range(10.0, 200.0, "kg", "per corner, as a corner's unsprung mass"),
        "unsprung_mass_rear_kg": Range(10.0, 200.0, "kg", "per corner, as a corner's unsprung mass"),
        "wheelbase_m": Range(1.5, 4.5, "m", "a microcar (1.8 m) to a long limousine (3.9 m)"),
        "cm_height_m": Range(0.2, 1.2, "m", "a sports car (0.35 m) to a tall SUV (0.8 m)"),
        "front_weight_fraction": Range(0.25, 0.75, "1",
                                       "rear-engined (0.38) to front-heavy front-drive (0.65) cars"),
        "track_front_m": Range(1.0, 2.2, "m", "a microcar (1.3 m) to a wide supercar (1.7 m)"),
        "track_rear_m": Range(1.0, 2.2, "m", "a microcar (1.3 m) to a wide supercar (1.7 m)"),
        "Ixx_kg_m2": Range(50.0, 3000.0, "kg m^2", "roll: m k^2, k 0.3..1 m over the mass range"),
        "Iyy_kg_m2": Range(200.0, 15000.0, "kg m^2", "pitch: m k^2, k 0.7..2 m"),
        "Izz_kg_m2": Range(200.0, 15000.0, "kg m^2", "yaw: m k^2, k 0.7..2 m"),
    },
}
"""The physical range of every number of a corner file and of the vehicle file, checked at load
(:func:`check_physical`). Dotted keys as in the files; ``.0`` / ``.1`` index a pair [y, z]."""


def check_physical(obj, table: str, keys=None):
    """ParameterError (``key = value unit is outside the allowed range [low, high] unit (why)``) for
    the first number of ``obj`` outside its range in :data:`PHYSICAL_RANGES` ``[table]``."""
    for key, r in PHYSICAL_RANGES[table].items():
        if keys is not None and key not in keys:
            continue
        value = obj
        for part in key.split("."):
            value = value[int(part)] if part.isdigit() else getattr(value, part)
        value = float(value)
        if not (math.isfinite(value) and r.low <= value <= r.high):
            name = re.sub(r"\.(\d)$", r"[\1]", key)
            raise ParameterError(f"{name} = {value!r} {r.unit} is outside the allowed range "
                                 f"[{r.low:g}, {r.high:g}] {r.unit} ({r.why})")


WHEEL_CENTRE_TOLERANCE_M = 0.005
"""How far the wheel centre H may sit from one tyre radius above frame S's origin (on the ground
under the undeflected tyre): rounding of a file's numbers, not a different tyre."""


@dc.dataclass
class Hardpoints:
    """Suspension hardpoints of one left-hand corner, seed Fig 3.3, as [y, z] in metres.

    Frame: the corner design frame S, fixed to the sprung body, x forward, y outward (left), z up,
    origin on the ground directly below the wheel centre with the tyre undeflected and the suspension
    at its design position. The right-hand corner is the mirror image (y -> -y).

    The thesis publishes no coordinates: the corner files' are ours, E and G calibrated
    (``savgs-drake calibrate``) so that the equivalent properties at the 90 deg trim reproduce
    seed 6.1.2 (see docs in README).
    F (strut top eye, the single-link tip) follows from G, the link length and the link angle;
    I (tyre contact point) lies one tyre radius below H.
    """

    A: list[float]
    """Lower wishbone, chassis pivot."""
    B: list[float]
    """Lower wishbone, hub (lower ball joint)."""
    C: list[float]
    """Upper wishbone, chassis pivot."""
    D: list[float]
    """Upper wishbone, hub (upper ball joint)."""
    E: list[float]
    """Strut bottom eye on the lower wishbone."""
    G: list[float]
    """Single-link pivot on the chassis."""
    H: list[float]
    """Wheel centre, centre of the unsprung mass."""

    def validate(self, prefix="hardpoints_m"):
        for name in HARDPOINT_NAMES:
            p = getattr(self, name)
            if len(p) != 2:
                raise ParameterError(f"{prefix}.{name} = {p!r} must be a pair [y, z]")
            for i, c in enumerate(p):
                _check(f"{prefix}.{name}[{i}]", float(c), -2.0, 2.0)
        if self.H[1] <= 0:
            raise ParameterError(f"{prefix}.H[1] = {self.H[1]!r} must be > 0 (wheel centre height)")


@dc.dataclass
class Tyre:
    """Vertical tyre: linear spring and damper between road and contact point (seed Table 3.5)."""

    stiffness_N_per_m: float
    """k_t, Table 3.5 (front and rear alike)."""
    damping_Ns_per_m: float
    """c_t, Table 3.5."""
    radius_m: float
    """Unloaded radius, chapter 4 (rigid-ring geometric filter radius)."""

    def validate(self, prefix="tyre"):
        _positive(f"{prefix}.stiffness_N_per_m", self.stiffness_N_per_m, 1e8)
        _check(f"{prefix}.damping_Ns_per_m", self.damping_Ns_per_m, 0.0, 1e6)
        _positive(f"{prefix}.radius_m", self.radius_m, 2.0)


@dc.dataclass
class Damper:
    """Strut damper.

    ``linear``: F = -c v with ``linear_Ns_per_m`` = c (the thesis's linear analysis, Table 3.4).
    ``nonlinear``: a digressive force-velocity curve with the shape of seed Fig 3.6,

        F = -c0 ((1 - r) v_k tanh(v / v_k) + r v),   c0 = c / linear_fraction,

    so its maximum slope (at v = 0) is c0 and c = 0.41 c0 as in Table 3.4; above the knee v_k the
    slope falls to the blow-off slope r c0. The thesis chooses c0 so that the linear model matches
    the nonlinear one on an average (ISO 8608 class C) road (Fig 3.6 caption); here c is fixed by
    c_eq (seed 6.1.2) and the knee v_k is what is calibrated to that rule
    (:mod:`savgs_drake.studies.damper_calibration`, ``savgs-drake calibrate-damper``).
    """

    linear_Ns_per_m: float
    """c: effective linear coefficient of our geometry, calibrated to c_eq (seed 6.1.2). The thesis's
    own coefficients (Table 3.5 c_s, Fig 3.6 c0) are reference only, in
    :data:`savgs_drake.thesis.TABLE_3_5_DAMPER_NS_PER_M` and ``FIG_3_6_DAMPER_C0_NS_PER_M``."""
    linear_fraction: float
    """c = 0.41 c0, Table 3.4."""
    knee_speed_m_per_s: float
    """Knee v_k of the digressive curve (ours, calibrated on ISO class C at 100 km/h)."""
    high_speed_slope_ratio: float
    """r: blow-off slope / c0 above the knee (ours: Fig 3.6 has no numbers)."""
    road_equivalent_Ns_per_m: float
    """The curve's equivalent linear coefficient -E[F v] / E[v^2] on the chapter-4 random road
    (approach 1, seed 3.3.3; our 60 s record of seed 1000), measured on this corner's nonlinear
    passive quarter car: the damper of the chapter-4 synthesis plants (QA-, Q1-, Q2-SAVGS). A
    calibration result, as the knee is: ``savgs-drake calibrate-damper --road-equivalent --write``
    measures and writes it; a test checks the packaged values are current."""

    @property
    def c0_Ns_per_m(self) -> float:
        """Maximum slope of the nonlinear curve, c / linear_fraction."""
        return self.linear_Ns_per_m / self.linear_fraction

    def validate(self, prefix="damper"):
        _positive(f"{prefix}.linear_Ns_per_m", self.linear_Ns_per_m, 1e6)
        _check(f"{prefix}.linear_fraction", self.linear_fraction, 0.0, 1.0, low_open=True)
        _positive(f"{prefix}.knee_speed_m_per_s", self.knee_speed_m_per_s, 10.0)
        _check(f"{prefix}.high_speed_slope_ratio", self.high_speed_slope_ratio, 0.0,
               self.linear_fraction, high_open=True)
        # Between the blow-off slope (fast strokes) and c0 (the slope at rest).
        _check(f"{prefix}.road_equivalent_Ns_per_m", self.road_equivalent_Ns_per_m,
               self.high_speed_slope_ratio * self.c0_Ns_per_m, self.c0_Ns_per_m)


@dc.dataclass
class SingleLink:
    """The SAVGS single link (seed Table 3.6)."""

    length_m: float
    """G-F length, Table 3.6: 15.0 mm front, 11.0 mm rear (the text's 'cm' in 7.2 is a typo)."""
    inertia_kg_m2: float
    """SL equivalent inertia about G including the reflected rotor and gearbox, Table 3.6."""
    mass_kg: float
    """Link body mass (ours; the 6 kg actuator of Table 3.6 is part of the sprung mass)."""
    trim_angle_deg: float
    """Delta theta_SL at the design trim (seed 3.1.6)."""
    velocity_servo_damping_Nms_per_rad: float
    """Implicit damping of the ideal link-velocity drive used for synthesis models (seed 4.2 (a))."""
    lock_bandwidth_hz: float
    """The passive car's link lock (ours): the velocity drive commands 2 pi f (theta_trim - theta),
    so a lasting change of the link's load (cornering, braking) does not creep the link away."""

    def validate(self, prefix="link"):
        _positive(f"{prefix}.length_m", self.length_m, 0.2)
        _positive(f"{prefix}.inertia_kg_m2", self.inertia_kg_m2, 100.0)
        _positive(f"{prefix}.mass_kg", self.mass_kg, 100.0)
        _check(f"{prefix}.trim_angle_deg", self.trim_angle_deg, 0.0, 180.0)
        _positive(f"{prefix}.velocity_servo_damping_Nms_per_rad",
                  self.velocity_servo_damping_Nms_per_rad, 1e7)
        _positive(f"{prefix}.lock_bandwidth_hz", self.lock_bandwidth_hz, 100.0)


@dc.dataclass
class Corner:
    """One SAVGS corner: masses, spring, damper, tyre, link and hardpoints."""

    name: str
    """``front`` or ``rear``."""
    sprung_mass_kg: float
    """Sprung mass carried by this corner (rear: the chapter-4 quarter car; front: Table 3.5)."""
    unsprung_mass_kg: float
    """Unsprung mass at H (rear: chapter 4; front: Table 3.5 full car)."""
    wishbone_mass_kg: float
    """Mass of each wishbone (ours: the thesis's linkage is massless; a small mass keeps Drake's
    mass matrix regular and adds about 0.3 kg to the effective unsprung mass)."""
    spring_stiffness_N_per_m: float
    """k_s, Table 3.5."""
    sprung_cm_m: list[float]
    """Reference point of the sprung mass in frame S [y, z], used for suspension deflection."""
    damper: Damper
    tyre: Tyre
    link: SingleLink
    hardpoints_m: Hardpoints
    payload_kg: float = 0.0
    """Extra sprung mass at ``sprung_cm_m`` that the spring is *not* set for: the spring's free
    length comes from ``sprung_mass_kg`` alone, so a payload lowers the corner (a model choice
    no packaged file carries: 0; :func:`varied_corner` sets it)."""
    bump_stop_m: float = 0.09
    """Wheel travel from the design pose, upward relative to the chassis (jounce of H in frame S),
    at which the bump stop is reached. The corner files carry no stops; this is ours, from the SDF
    kinematics of both packaged corners (:class:`~savgs_drake.analysis.kinematics.CornerKinematics`):
    at 0.09 m the lower wishbone has turned 12.7 deg and the strut has shortened 56 mm (R_SD 0.64
    front, 0.66 rear), the sprung reference point is still 19 mm above the wheel centre (0.109 m at
    the design pose) and the loop closes with R_SD > 0 to 0.17 m; a sports car's bump travel is
    60-100 mm. Every quarter-car and full-car run checks it (a file may set it)."""
    rebound_stop_m: float = 0.10
    """Wheel travel from the design pose, downward relative to the chassis, at which the rebound
    stop is reached (ours, as ``bump_stop_m``: at 0.10 m the lower wishbone has turned 14.4 deg
    and the strut has lengthened 57-59 mm; a passenger car's droop is 80-120 mm)."""

    def validate(self) -> "Corner":
        if self.name not in ("front", "rear"):
            raise ParameterError(f"name = {self.name!r} is not one of ['front', 'rear']")
        _positive("sprung_mass_kg", self.sprung_mass_kg, 5000.0)
        _check("payload_kg", self.payload_kg, 0.0, MAX_PAYLOAD_KG)
        _positive("unsprung_mass_kg", self.unsprung_mass_kg, 500.0)
        _positive("wishbone_mass_kg", self.wishbone_mass_kg, 50.0)
        _positive("spring_stiffness_N_per_m", self.spring_stiffness_N_per_m, 1e7)
        if len(self.sprung_cm_m) != 2:
            raise ParameterError(f"sprung_cm_m = {self.sprung_cm_m!r} must be a pair [y, z]")
        for i, c in enumerate(self.sprung_cm_m):
            _check(f"sprung_cm_m[{i}]", float(c), -2.0, 2.0)
        self.damper.validate()
        self.tyre.validate()
        self.link.validate()
        hp = self.hardpoints_m
        hp.validate()
        check_physical(self, "corner")
        if abs(hp.H[1] - self.tyre.radius_m) > WHEEL_CENTRE_TOLERANCE_M:
            raise ParameterError(
                f"hardpoints_m.H[1] = {hp.H[1]!r} m must be the tyre radius (tyre.radius_m = "
                f"{self.tyre.radius_m!r} m, within {WHEEL_CENTRE_TOLERANCE_M:g} m): frame S's "
                "origin is on the ground under the undeflected tyre")
        for a, b, member in MEMBERS:
            gap = math.dist(getattr(hp, a), getattr(hp, b))
            if gap < MIN_MEMBER_LENGTH_M:
                raise ParameterError(f"hardpoints_m.{a} and {b} are {gap:.4g} m apart: the {member} "
                                     f"needs at least {MIN_MEMBER_LENGTH_M:g} m")
        # The strut runs from E to the link's tip F, which circles G at the link length.
        gap = math.dist(hp.E, hp.G)
        if gap < self.link.length_m + MIN_MEMBER_LENGTH_M:
            raise ParameterError(
                f"hardpoints_m.E and G are {gap:.4g} m apart: the strut (E to the link tip, which "
                f"circles G at link.length_m = {self.link.length_m:g} m) needs more than "
                f"{self.link.length_m + MIN_MEMBER_LENGTH_M:.4g} m")
        return self

    @property
    def supported_mass_kg(self) -> float:
        """Everything the tyre carries: sprung (with the payload), unsprung, both wishbones and
        the link."""
        return (self.sprung_mass_kg + self.payload_kg + self.unsprung_mass_kg
                + 2 * self.wishbone_mass_kg + self.link.mass_kg)

    @property
    def unloaded(self) -> "Corner":
        """This corner without its payload (what its spring is set for)."""
        return dc.replace(self, payload_kg=0.0)


def _has_default(field: dc.Field) -> bool:
    return field.default is not dc.MISSING or field.default_factory is not dc.MISSING


def _missing_keys(schema, node) -> list[str]:
    """Dotted names of the fields of the dataclass ``schema`` (and of its nested dataclasses) that
    have no default and are absent from the parsed YAML mapping ``node``."""
    if not isinstance(node, Mapping):
        return []  # not a mapping: yaml_load_typed names the problem
    hints = typing.get_type_hints(schema)
    missing = []
    for f in dc.fields(schema):
        if f.name in node:
            if dc.is_dataclass(hints[f.name]):
                missing += [f"{f.name}.{k}" for k in _missing_keys(hints[f.name], node[f.name])]
        elif not _has_default(f):
            missing.append(f.name)
    return missing


def _placeholder(schema):
    """An instance of ``schema`` for yaml_load_typed to load into. Fields without a default hold the
    type's empty value (0.0, 0, "", []); :func:`_missing_keys` has checked that the YAML overwrites
    every one of them, so none survives a load."""
    hints = typing.get_type_hints(schema)
    kwargs = {}
    for f in dc.fields(schema):
        if not _has_default(f):
            t = hints[f.name]
            kwargs[f.name] = _placeholder(t) if dc.is_dataclass(t) else (typing.get_origin(t) or t)()
    return schema(**kwargs)


class _StrictLoader(yaml.SafeLoader):
    """PyYAML's safe loader that refuses a key given twice (YAML would keep the last silently)."""

    def construct_mapping(self, node, deep=False):
        seen = set()
        for key_node, _ in node.value:
            key = self.construct_object(key_node, deep=deep)
            if key in seen:
                raise yaml.constructor.ConstructorError(
                    None, None, f"key {key!r} is given twice", key_node.start_mark)
            seen.add(key)
        return super().construct_mapping(node, deep=deep)


# YAML 1.2 floats (PyYAML's 1.1 rules read 3.0e5 and 1e-3 as strings; Drake's parser reads floats).
_StrictLoader.add_implicit_resolver("tag:yaml.org,2002:float", re.compile(
    r"^[-+]?(?:[0-9][0-9_]*\.[0-9_]*(?:[eE][-+]?[0-9]+)?|[0-9][0-9_]*[eE][-+]?[0-9]+"
    r"|\.[0-9_]+(?:[eE][-+]?[0-9]+)?)$"), list("-+0123456789."))


def _parse_yaml(source: str, filename=None, data=None):
    """The YAML document as Python data; ParameterError naming the file, line and problem for a
    syntax error or a duplicate key."""
    try:
        if filename is not None:
            with open(filename) as f:
                return yaml.load(f, Loader=_StrictLoader)
        return yaml.load(data, Loader=_StrictLoader)
    except yaml.YAMLError as err:
        mark = getattr(err, "problem_mark", None)
        where = f" at line {mark.line + 1}, column {mark.column + 1}" if mark else ""
        raise ParameterError(f"{source}{where}: {getattr(err, 'problem', None) or err}") from None


def _wrong_types(schema, node, prefix="") -> list[str]:
    """``key = value is not a number`` for each number field (or list of numbers) of ``schema``
    whose YAML value is not one, nested dataclasses included."""
    if not isinstance(node, Mapping):
        return []
    hints = typing.get_type_hints(schema)
    bad = []
    for f in dc.fields(schema):
        if f.name not in node:
            continue
        t, v, key = hints[f.name], node[f.name], prefix + f.name
        if dc.is_dataclass(t):
            bad += _wrong_types(t, v, key + ".")
        elif t in (float, int) and (isinstance(v, bool) or not isinstance(v, int | float)):
            bad.append(f"{key} = {v!r} is not a number")
        elif typing.get_origin(t) is list and typing.get_args(t) in ((float,), (int,)):
            if not isinstance(v, list) or any(isinstance(x, bool) or not isinstance(x, int | float)
                                              for x in v):
                bad.append(f"{key} = {v!r} is not a list of numbers")
    return bad


def _load_typed(schema, source: str, *, filename=None, data=None):
    node = _parse_yaml(source, filename=filename, data=data)
    wrong = _wrong_types(schema, node)
    if wrong:
        raise ParameterError(f"{source}: {'; '.join(wrong)}")
    missing = _missing_keys(schema, node)
    if missing:
        raise ParameterError(f"{source}: missing key{'s' if len(missing) > 1 else ''} "
                             f"{', '.join(missing)} (no defaults: every value comes from the file)")
    try:
        # yaml_load_typed rejects unknown keys and type mismatches; validate() rejects values.
        return yaml_load_typed(schema=schema, filename=filename, data=data,
                               defaults=_placeholder(schema)).validate()
    except (RuntimeError, ParameterError) as err:
        raise ParameterError(f"{source}: {err}") from err


def load_typed_yaml(schema, path: str | Path):
    """Load ``path`` into the dataclass ``schema`` and validate it. A missing key (one whose field has
    no default), an unknown key, a type mismatch or a value out of range is one ParameterError line
    naming the file and the key."""
    path = Path(path)
    return _load_typed(schema, path.name, filename=str(path))


def models_dir() -> Path:
    """The folder of model data (SDF template, YAML) shipped with ``savgs_drake.systems``."""
    return Path(str(resources.files("savgs_drake.systems") / "models"))


def load_corner(corner: str | Path = "rear") -> Corner:
    """Load and validate a corner: ``"front"``, ``"rear"`` or a path to a YAML file."""
    if isinstance(corner, str) and corner in ("front", "rear"):
        path = models_dir() / f"corner_{corner}.yaml"
    elif isinstance(corner, str | Path) and Path(corner).suffix.lower() in (".yaml", ".yml"):
        path = _yaml_path(corner, "corner")
    else:
        raise ParameterError(f"corner = {corner!r} is not one of ['front', 'rear'] or a .yaml path")
    return load_typed_yaml(Corner, path)


def load_corner_from_string(text: str) -> Corner:
    """Load and validate a corner from YAML text (a complete corner file; handy in notebooks)."""
    return _load_typed(Corner, "YAML text", data=text)


@dc.dataclass
class Vehicle:
    """The GT car of seed Table 3.5 (full-car quantities). Springs, dampers and tyres live once, in
    the corner files (``corner_front.yaml``, ``corner_rear.yaml``). Table 3.5's damper c_s is not
    model data: it is in :data:`savgs_drake.thesis.TABLE_3_5_DAMPER_NS_PER_M`, read only by the
    corner report."""

    sprung_mass_kg: float
    """m_s, Table 3.5."""
    unsprung_mass_front_kg: float
    """m_u_f, Table 3.5."""
    unsprung_mass_rear_kg: float
    """m_u_r, Table 3.5."""
    wheelbase_m: float
    """l, Table 3.5."""
    cm_height_m: float
    """h_CM, Table 3.5."""
    front_weight_fraction: float
    """Front share of the weight, Table 3.5 (F/R weight distribution)."""
    track_front_m: float
    """t_f, Table 3.5."""
    track_rear_m: float
    """t_r, Table 3.5."""
    Ixx_kg_m2: float
    """Chassis roll inertia, Table 3.5."""
    Iyy_kg_m2: float
    """Chassis pitch inertia, Table 3.5."""
    Izz_kg_m2: float
    """Chassis yaw inertia, Table 3.5."""

    def validate(self) -> "Vehicle":
        for f in dc.fields(self):
            value = getattr(self, f.name)
            if f.name == "front_weight_fraction":
                _check(f.name, value, 0.0, 1.0, low_open=True, high_open=True)
            else:
                _positive(f.name, value, 1e7)
        check_physical(self, "vehicle")
        return self

    @property
    def corner_sprung_mass_front_kg(self) -> float:
        return self.sprung_mass_kg * self.front_weight_fraction / 2

    @property
    def corner_sprung_mass_rear_kg(self) -> float:
        return self.sprung_mass_kg * (1 - self.front_weight_fraction) / 2


@dc.dataclass
class Actuator:
    """PMSM (Kollmorgen AKM33H), gearbox (Danaher UT075-40) and converters, seed Table 3.6."""

    pole_pairs: int
    """Number of pole pairs, Table 3.6."""
    resistance_ohm: float
    """dq resistance, Table 3.6."""
    inductance_H: float
    """dq inductance, Table 3.6 (given there in mH)."""
    magnet_flux_Vs_per_rad: float
    """Flux linkage due to the rotor magnets, Table 3.6 (given there in mVs/rad)."""
    stray_loss_Vs_per_rad: float
    """Stray losses coefficient, Table 3.6 (given there in mVs/rad)."""
    core_resistance_ohm: float
    """Core (iron) loss parallel resistance, Table 3.6."""
    static_friction_Nm: float
    """Motor static friction, Table 3.6."""
    winding_damping_Nms_per_rad: float
    """Winding (damping) coefficient, Table 3.6."""
    gear_ratio: float
    """Gearbox ratio, Table 3.6."""
    gear_efficiency: float
    """Gearbox efficiency, Table 3.6."""
    gear_max_torque_Nm: float
    """Gearbox maximum acceleration torque, Table 3.6."""
    gear_static_torque_Nm: float
    """Gearbox static output torque, Table 3.6."""
    gear_max_speed_rpm: float
    """Gearbox maximum output speed, Table 3.6."""
    current_continuous_A: float
    """Maximum continuous phase current amplitude, Table 3.6."""
    current_peak_A: float
    """Maximum peak phase current amplitude, Table 3.6."""
    dc_voltage_V: float
    """Maximum DC voltage, Table 3.6."""
    dcdc_efficiency: float
    """DC-DC converter efficiency, Table 3.6."""
    dcac_efficiency: float
    """DC-AC converter efficiency, Table 3.6."""
    actuator_mass_kg: float
    """Actuator mass (part of the sprung mass), Table 3.6."""
    thermal_window_s: float = 60.0
    """Window over which the RMS phase current is held to the continuous rating (ours: the motor's
    winding heats over minutes; shorter runs are held to the peak current only). A model choice of
    ours, not Table 3.6 data, so ``actuator.yaml`` does not carry it (a file may still set it)."""

    def validate(self) -> "Actuator":
        if not isinstance(self.pole_pairs, int) or self.pole_pairs < 1:
            raise ParameterError(f"pole_pairs = {self.pole_pairs!r} is outside the allowed "
                                 "range [1, 100] (integer)")
        for f in dc.fields(self):
            value = getattr(self, f.name)
            if f.name == "pole_pairs":
                continue
            if f.name.endswith("efficiency"):
                _check(f.name, value, 0.0, 1.0, low_open=True)
            elif f.name in ("static_friction_Nm", "winding_damping_Nms_per_rad",
                            "stray_loss_Vs_per_rad"):
                _check(f.name, value, 0.0, 1e3)
            else:
                _positive(f.name, value, 1e6)
        if self.current_continuous_A > self.current_peak_A:
            raise ParameterError(
                f"current_continuous_A = {self.current_continuous_A!r} must not exceed "
                f"current_peak_A = {self.current_peak_A!r}")
        return self


def _yaml_path(path, what="path") -> Path:
    """``path`` as a Path if it names a YAML file (.yaml or .yml, any case) that exists;
    ParameterError naming it otherwise."""
    if not isinstance(path, str | Path) or Path(path).suffix.lower() not in (".yaml", ".yml"):
        raise ParameterError(f"{what} = {str(path)!r} is not a .yaml or .yml file")
    if not Path(path).is_file():
        raise ParameterError(f"{what} = {str(path)!r}: no such file")
    return Path(path)


def load_packaged_or_path(schema, name: str, key: str):
    """``name``: a packaged file's name (in ``systems/models``, e.g. ``h2_full_car.yaml``) or a
    YAML path; ParameterError naming ``key`` otherwise."""
    packaged = models_dir() / name
    if Path(name).name == name and packaged.is_file():
        return load_typed_yaml(schema, packaged)
    return load_typed_yaml(schema, _yaml_path(name, key))


def load_model_yaml(schema, name_or_path, stem):
    """The packaged ``stem``.yaml when ``name_or_path`` is None, else that YAML file."""
    if name_or_path is None:
        return load_typed_yaml(schema, models_dir() / f"{stem}.yaml")
    return load_typed_yaml(schema, _yaml_path(name_or_path))


MAX_PAYLOAD_KG = 1000.0
DAMPER_SCALE_RANGE = (0.5, 3.0)
"""x every damper's coefficient: up to 3 so that the linear damper reaches 1.2 x the digressive
curve's slope at rest (c0 = 2.44 c) and road A's equivalent (2.16 c) in the stability sweep."""


def check_variation(payload_kg: float, damper_scale: float):
    """ParameterError unless the payload (kg, added at the sprung centre of mass) and the damper
    scale (x every damper's coefficient) are within what the models describe."""
    _check("payload_kg", payload_kg, 0.0, MAX_PAYLOAD_KG)
    _check("damper_scale", damper_scale, *DAMPER_SCALE_RANGE)


def varied_corner(corner: Corner, *, damper_scale: float = 1.0, payload_kg: float = 0.0) -> Corner:
    """``corner`` with its damper scaled by ``damper_scale`` (the linear coefficient and with it
    the digressive curve's, c0 = c / linear_fraction) and ``payload_kg`` more sprung mass at its
    sprung reference point, for which its spring is not re-set (:attr:`Corner.payload_kg`)."""
    check_variation(payload_kg, damper_scale)
    # The whole curve scales, so its road equivalent on the same strut rates scales with it.
    damper = dc.replace(corner.damper, linear_Ns_per_m=corner.damper.linear_Ns_per_m * damper_scale,
                        road_equivalent_Ns_per_m=corner.damper.road_equivalent_Ns_per_m * damper_scale)
    return dc.replace(corner, damper=damper, payload_kg=corner.payload_kg + payload_kg).validate()


def varied_vehicle(vehicle: "Vehicle", *, payload_kg: float = 0.0) -> "Vehicle":
    """``vehicle`` with ``payload_kg`` added at its sprung centre of mass (a point mass there: the
    centre of mass, the weight split and the inertias about it stay). The full-car plant takes a
    payload this way for its body while its springs keep ``vehicle``'s free lengths."""
    check_variation(payload_kg, 1.0)
    return dc.replace(vehicle, sprung_mass_kg=vehicle.sprung_mass_kg + payload_kg).validate()


def load_vehicle(path: str | Path | None = None) -> Vehicle:
    """Load and validate the GT vehicle (``systems/models/vehicle_gt.yaml`` by default)."""
    return load_model_yaml(Vehicle, path, "vehicle_gt")


def load_actuator(path: str | Path | None = None) -> Actuator:
    """Load and validate the actuator (``systems/models/actuator.yaml`` by default)."""
    return load_model_yaml(Actuator, path, "actuator")


@dc.dataclass
class ActuatorLimits:
    """Operating limits the inner loop must never break (seed 4.2, 4.4.1, 5.4.4); the values differ
    between the chapter-4 and the full-car profiles (``inner_loop_*.yaml``)."""

    torque_Nm: float
    """Link torque, symmetric (seed 4.4.1; below the gearbox peak of Table 3.6)."""
    link_speed_rad_per_s: float
    """Link speed, symmetric (seed 4.4.1; below the gearbox maximum speed of Table 3.6)."""
    power_max_W: float
    """Electrical power drawn (driving), at most (seed 4.4.1, 5.4.4)."""
    power_min_W: float
    """Electrical power regenerated, at least (negative; seed 4.4.1, 5.4.4)."""
    current_A: float
    """Phase current amplitude, peak (Table 3.6)."""
    angle_min_deg: float
    """Link angle reference range, lower end (seed 4.2)."""
    angle_max_deg: float
    """Link angle reference range, upper end (seed 4.2 in chapter 4, 6.3 from chapter 5 on)."""

    def validate(self, prefix="limits"):
        _positive(f"{prefix}.torque_Nm", self.torque_Nm, 1e4)
        _positive(f"{prefix}.link_speed_rad_per_s", self.link_speed_rad_per_s, 100.0)
        _positive(f"{prefix}.power_max_W", self.power_max_W, 1e5)
        _check(f"{prefix}.power_min_W", self.power_min_W, -1e5, 0.0, high_open=True)
        _positive(f"{prefix}.current_A", self.current_A, 1e3)
        _check(f"{prefix}.angle_min_deg", self.angle_min_deg, 0.0, 180.0)
        _check(f"{prefix}.angle_max_deg", self.angle_max_deg, self.angle_min_deg, 180.0,
               low_open=True)


@dc.dataclass
class InnerLoop:
    """Cascade position / speed / current controller of the single link (ours: the thesis takes
    it from earlier work, seed Fig 4.2, and publishes no gains)."""

    position_bandwidth_hz: float
    """Position loop gain K_theta / (2 pi). The files' value gives a measured small-signal
    link-velocity bandwidth of ~18 Hz on the loaded corner (the thesis models the inner loop as a 17.8 Hz lag,
    W_lp in seed 6.2.2; the sampled speed loop adds the difference)."""
    speed_bandwidth_hz: float
    """Speed loop crossover (PI, integral corner at a fifth of it)."""
    speed_integral_ratio: float
    """Integral corner frequency / speed bandwidth."""
    speed_margin_rad_per_s: float
    """The speed reference stays this far inside the speed limit."""
    braking_deceleration_rad_per_s2: float
    """Deceleration assumed when approaching the angle limits (sets the braking speed curve)."""
    limits: ActuatorLimits
    prediction_margin: float = 0.02
    """Fraction by which the power limits are tightened at the predicted end-of-step speed (the
    prediction uses a load torque estimated from the last step). A model choice of ours that no
    inner-loop file carries (a file may still set it)."""
    angle_guard_deg: float = 0.1
    """The reference clamp and the braking curve aim this far inside the angle range, so that the
    holding error at a limit under road loads stays inside it (ours; without it the links passed
    160 deg by up to 0.03 deg on ISO road C). No inner-loop file carries it (a file may set it)."""

    def reference_range_deg(self) -> tuple[float, float]:
        """The range the link-angle references are held in: the angle limits, the guard inside."""
        return (self.limits.angle_min_deg + self.angle_guard_deg,
                self.limits.angle_max_deg - self.angle_guard_deg)

    def validate(self) -> "InnerLoop":
        _positive("position_bandwidth_hz", self.position_bandwidth_hz, 200.0)
        _positive("speed_bandwidth_hz", self.speed_bandwidth_hz, 400.0)
        _check("speed_integral_ratio", self.speed_integral_ratio, 0.0, 1.0)
        _check("speed_margin_rad_per_s", self.speed_margin_rad_per_s, 0.0,
               self.limits.link_speed_rad_per_s, high_open=True)
        _positive("braking_deceleration_rad_per_s2", self.braking_deceleration_rad_per_s2, 1e5)
        _check("prediction_margin", self.prediction_margin, 0.0, 0.5)
        self.limits.validate()
        _check("angle_guard_deg", self.angle_guard_deg, 0.0,
               0.5 * (self.limits.angle_max_deg - self.limits.angle_min_deg), high_open=True)
        return self


def load_inner_loop(profile: str | Path = "full_car") -> InnerLoop:
    """Load the inner-loop gains and limits: ``"full_car"`` (500 / -1500 W, 0..160 deg),
    ``"chapter4"`` (+-1500 W, 0..180 deg) or a YAML path."""
    if isinstance(profile, str) and profile in ("full_car", "chapter4"):
        return load_model_yaml(InnerLoop, None, f"inner_loop_{profile}")
    if isinstance(profile, str | Path) and Path(profile).suffix.lower() in (".yaml", ".yml"):
        return load_typed_yaml(InnerLoop, _yaml_path(profile, "profile"))
    raise ParameterError(f"profile = {profile!r} is not one of ['full_car', 'chapter4'] or a .yaml path")


@dc.dataclass
class PidGains:
    """One motion's gains on one axle, in the printed form of seed eqs 7.1-7.3: the link-angle
    reference *rate* (rad/s) is ``p`` x the motion's rate + ``i`` x its displacement + ``d`` x its
    acceleration (heave in m, pitch and roll in rad)."""

    p: float
    i: float
    d: float

    def validate(self, key):
        for name in ("p", "i", "d"):
            _check(f"{key}.{name}", getattr(self, name), 0.0, 1e4)


@dc.dataclass
class AxlePidGains:
    front: PidGains
    rear: PidGains

    def validate(self, key):
        self.front.validate(f"{key}.front")
        self.rear.validate(f"{key}.rear")


@dc.dataclass
class AttitudePid:
    """The attitude PID of seed 7.1.2 (``attitude_pid.yaml``; Table 7.1 as read in
    ``attitude_pid_thesis.yaml``)."""

    heave: AxlePidGains
    pitch: AxlePidGains
    roll: AxlePidGains
    filter_time_constant_s: float
    """The low-pass LF before the measurements (seed 7.1.2: 5 ms)."""

    def validate(self) -> "AttitudePid":
        for motion in ("heave", "pitch", "roll"):
            getattr(self, motion).validate(motion)
        _check("filter_time_constant_s", self.filter_time_constant_s, 0.0, 1.0)
        return self


def load_attitude_pid(path: str | Path | None = None) -> AttitudePid:
    """``attitude_pid.yaml`` (the gains used) unless ``path`` (``attitude_pid_thesis.yaml``: Table
    7.1 as read)."""
    return load_model_yaml(AttitudePid, path, "attitude_pid")


@dc.dataclass
class FuzzyRules:
    """The consequents of FUZZY-SAVGS's four zero-order Sugeno rules: the skyhook share of the
    blend (0: groundhook only, 1: skyhook only) when the body's and the wheel's speeds are small
    or large."""

    body_small_wheel_small: float
    body_large_wheel_small: float
    body_small_wheel_large: float
    body_large_wheel_large: float

    def validate(self):
        for f in dc.fields(self):
            _check(f"rules.{f.name}", getattr(self, f.name), 0.0, 1.0)


@dc.dataclass
class FuzzyBlend:
    """FUZZY-SAVGS (``fuzzy_quarter_car.yaml``; :mod:`savgs_drake.systems.fuzzy_link_reference`):
    a Sugeno blend of a skyhook and a groundhook link-rate law, scheduled on the estimated body and
    wheel speeds."""

    skyhook_gain_rad_per_m: float
    """Link rate per body speed (rad/s per m/s) of the skyhook law."""
    groundhook_gain_rad_per_m: float
    """Link rate per wheel speed (rad/s per m/s) of the groundhook law."""
    body_speed_scale_m_per_s: float
    wheel_speed_scale_m_per_s: float
    """Membership of "small": exp(-(v / scale)^2 / 2); "large" is its complement."""
    rules: FuzzyRules
    body_speed_leak_hz: float
    """The body speed is the sprung acceleration integrated with this leak."""
    rate_filter_hz: float
    """The deflection rate is the deflection's derivative low-passed at this corner."""
    link_washout_hz: float
    """The integrated link reference leaks back to the trim at this corner."""

    def validate(self) -> "FuzzyBlend":
        _check("skyhook_gain_rad_per_m", self.skyhook_gain_rad_per_m, 0.0, 1e4)
        _check("groundhook_gain_rad_per_m", self.groundhook_gain_rad_per_m, 0.0, 1e4)
        _positive("body_speed_scale_m_per_s", self.body_speed_scale_m_per_s, 10.0)
        _positive("wheel_speed_scale_m_per_s", self.wheel_speed_scale_m_per_s, 10.0)
        self.rules.validate()
        _positive("body_speed_leak_hz", self.body_speed_leak_hz, 10.0)
        _positive("rate_filter_hz", self.rate_filter_hz, 400.0)
        _check("link_washout_hz", self.link_washout_hz, 0.0, 5.0)
        return self


def load_fuzzy_blend(path: str | Path | None = None) -> FuzzyBlend:
    """``fuzzy_quarter_car.yaml`` unless ``path``."""
    return load_model_yaml(FuzzyBlend, path, "fuzzy_quarter_car")


@dc.dataclass
class RoadSensor:
    """A look-ahead road sensor on the car's nose (``road_sensor.yaml``; ours): one per side, it
    measures the road height ``look_ahead_m`` ahead of the front wheels' contact, the reading
    ``latency_s`` old when it arrives, with white noise of ``noise_rms_m`` per sample."""

    look_ahead_m: float
    latency_s: float
    noise_rms_m: float
    noise_seed: int
    """Added to the road's seed for the noise (the same road, the same noise, every machine)."""

    def validate(self) -> "RoadSensor":
        _check("look_ahead_m", self.look_ahead_m, 0.1, 30.0)
        _check("latency_s", self.latency_s, 0.0, 0.5)
        _check("noise_rms_m", self.noise_rms_m, 0.0, 0.05, low_open=True)
        _check("noise_seed", self.noise_seed, 0, 2**31 - 1)
        return self

    def ahead_s(self, speed_m_per_s: float) -> float:
        """How long before the front wheels the sensor reads a point, its latency taken off;
        ValueError unless positive (the reading arrives before the wheel gets there)."""
        lead = self.look_ahead_m / speed_m_per_s - self.latency_s
        if not lead > 0:
            raise ValueError(f"look_ahead_m = {self.look_ahead_m!r} at {speed_m_per_s * 3.6:g} km/h "
                             f"is read {self.latency_s!r} s late: the wheel is there first")
        return lead


def load_road_sensor(path: str | Path | None = None) -> RoadSensor:
    """``road_sensor.yaml`` unless ``path``."""
    return load_model_yaml(RoadSensor, path, "road_sensor")


@dc.dataclass
class SingleTrackParams:
    """The tyres and steering of the single-track model (``single_track.yaml``; ours, the thesis's
    AutoSim vehicle publishes neither)."""

    cornering_stiffness_front_N_per_rad: float
    """Both front tyres together."""
    cornering_stiffness_rear_N_per_rad: float
    steering_ratio: float
    """Steering-wheel angle / road-wheel angle."""

    def validate(self) -> "SingleTrackParams":
        _positive("cornering_stiffness_front_N_per_rad", self.cornering_stiffness_front_N_per_rad, 1e7)
        _positive("cornering_stiffness_rear_N_per_rad", self.cornering_stiffness_rear_N_per_rad, 1e7)
        _check("steering_ratio", self.steering_ratio, 1.0, 50.0)
        return self


def load_single_track(path: str | Path | None = None) -> SingleTrackParams:
    return load_model_yaml(SingleTrackParams, path, "single_track")


@dc.dataclass
class MagicFormulaTyre:
    """Magic Formula coefficients of one tyre (``tyre_mf_205_60r15.yaml``: Pacejka 2012, Appendix
    3), named as in a .tir file in lower case; the subset
    :mod:`savgs_drake.systems.magic_formula_tyres` evaluates (zero inclination, nominal pressure,
    every scaling factor 1)."""

    nominal_load_N: float
    reference_speed_m_per_s: float
    pcx1: float
    pdx1: float
    pdx2: float
    pex1: float
    pex2: float
    pex3: float
    pex4: float
    pkx1: float
    pkx2: float
    pkx3: float
    phx1: float
    phx2: float
    pvx1: float
    pvx2: float
    rbx1: float
    rbx2: float
    rcx1: float
    rex1: float
    rex2: float
    rhx1: float
    pcy1: float
    pdy1: float
    pdy2: float
    pey1: float
    pey2: float
    pey3: float
    pky1: float
    pky2: float
    pky4: float
    phy1: float
    phy2: float
    pvy1: float
    pvy2: float
    rby1: float
    rby2: float
    rby3: float
    rcy1: float
    rey1: float
    rey2: float
    rhy1: float
    rhy2: float
    rvy1: float
    rvy2: float
    rvy4: float
    rvy5: float
    rvy6: float
    qsy1: float
    qsy3: float
    qsy4: float
    longitudinal_stiffness_N_per_m: float
    lateral_stiffness_N_per_m: float
    pcfx1: float
    pcfy1: float

    def validate(self) -> "MagicFormulaTyre":
        _positive("nominal_load_N", self.nominal_load_N, 1e6)
        _positive("reference_speed_m_per_s", self.reference_speed_m_per_s, 1e3)
        _positive("pdx1", self.pdx1, 5.0)
        _positive("pdy1", self.pdy1, 5.0)
        _positive("pkx1", self.pkx1, 1e3)
        _check("pky1", self.pky1, -1e3, 0.0, high_open=True)  # ISO: Kya < 0
        _positive("pky2", self.pky2, 1e2)
        for key in ("pcx1", "pcy1"):
            _check(key, getattr(self, key), 0.5, 2.0)
        _positive("longitudinal_stiffness_N_per_m", self.longitudinal_stiffness_N_per_m, 1e8)
        _positive("lateral_stiffness_N_per_m", self.lateral_stiffness_N_per_m, 1e8)
        return self


@dc.dataclass
class Wheel:
    mass_kg: float
    """The wheel and tyre (spinning), taken out of the corner's unsprung mass."""
    spin_inertia_kg_m2: float
    rolling_radius_loss: float
    """R_e = R - this x the tyre's deflection."""

    def validate(self) -> "Wheel":
        _positive("wheel.mass_kg", self.mass_kg, 200.0)
        _positive("wheel.spin_inertia_kg_m2", self.spin_inertia_kg_m2, 50.0)
        _check("wheel.rolling_radius_loss", self.rolling_radius_loss, 0.0, 1.0)
        return self


@dc.dataclass
class Steering:
    ratio: float
    """Steering-wheel angle / road-wheel angle at the straight ahead."""
    ackermann_fraction: float
    """0: both wheels at the same angle; 1: full Ackermann (the inner wheel on the turn's radius)."""
    stiffness_Nm_per_rad: float
    """Each front wheel's rack-and-column compliance about its kingpin."""
    damping_Nms_per_rad: float
    max_road_wheel_angle_deg: float

    def validate(self) -> "Steering":
        _check("steering.ratio", self.ratio, 1.0, 50.0)
        _check("steering.ackermann_fraction", self.ackermann_fraction, 0.0, 1.0)
        _positive("steering.stiffness_Nm_per_rad", self.stiffness_Nm_per_rad, 1e6)
        _check("steering.damping_Nms_per_rad", self.damping_Nms_per_rad, 0.0, 1e4)
        _check("steering.max_road_wheel_angle_deg", self.max_road_wheel_angle_deg, 1.0, 60.0)
        return self


@dc.dataclass
class Powertrain:
    max_power_W: float
    max_wheel_torque_Nm: float
    """Both driven (rear) wheels together."""

    def validate(self) -> "Powertrain":
        _positive("powertrain.max_power_W", self.max_power_W, 5e6)
        _positive("powertrain.max_wheel_torque_Nm", self.max_wheel_torque_Nm, 5e4)
        return self


@dc.dataclass
class Brakes:
    front_fraction: float
    max_torque_Nm: float
    """All four wheels together."""
    speed_knee_rad_per_s: float
    """The brake torque is x tanh(wheel speed / this): it opposes the spin, smoothly at a stop."""
    abs_slip_on: float
    """Anti-lock: the braking slip from which a wheel's torque is released."""
    abs_slip_band: float
    """... and over which it is released entirely."""
    abs_min_speed_m_per_s: float
    """Anti-lock off below this forward speed."""

    def validate(self) -> "Brakes":
        _check("brakes.front_fraction", self.front_fraction, 0.0, 1.0)
        _check("brakes.abs_slip_on", self.abs_slip_on, 0.0, 1.0)
        _positive("brakes.abs_slip_band", self.abs_slip_band, 1.0)
        _check("brakes.abs_min_speed_m_per_s", self.abs_min_speed_m_per_s, 0.0, 50.0)
        _positive("brakes.max_torque_Nm", self.max_torque_Nm, 1e5)
        _positive("brakes.speed_knee_rad_per_s", self.speed_knee_rad_per_s, 100.0)
        return self


@dc.dataclass
class Aerodynamics:
    air_density_kg_per_m3: float
    drag_area_m2: float
    lift_area_front_m2: float
    lift_area_rear_m2: float
    centre_of_pressure_height_m: float

    def validate(self) -> "Aerodynamics":
        _check("aerodynamics.air_density_kg_per_m3", self.air_density_kg_per_m3, 0.0, 2.0)
        _check("aerodynamics.drag_area_m2", self.drag_area_m2, 0.0, 5.0)
        _check("aerodynamics.lift_area_front_m2", self.lift_area_front_m2, -5.0, 5.0)
        _check("aerodynamics.lift_area_rear_m2", self.lift_area_rear_m2, -5.0, 5.0)
        _check("aerodynamics.centre_of_pressure_height_m", self.centre_of_pressure_height_m, 0.0, 2.0)
        return self


@dc.dataclass
class VehicleDynamics:
    """The GT as a vehicle (``vehicle_dynamics.yaml``; ours): what the ride model (``Vehicle``
    and the corners) leaves out."""

    tyre_file: str
    wheel: Wheel
    steering: Steering
    powertrain: Powertrain
    brakes: Brakes
    aerodynamics: Aerodynamics

    def validate(self) -> "VehicleDynamics":
        for part in (self.wheel, self.steering, self.powertrain, self.brakes, self.aerodynamics):
            part.validate()
        return self

    def tyre(self) -> MagicFormulaTyre:
        """The Magic Formula tyre ``tyre_file`` names (packaged, or a path)."""
        return load_packaged_or_path(MagicFormulaTyre, self.tyre_file, "tyre_file")


def load_vehicle_dynamics(path: str | Path | None = None) -> VehicleDynamics:
    """``vehicle_dynamics.yaml`` unless ``path``."""
    return load_model_yaml(VehicleDynamics, path, "vehicle_dynamics")


def load_magic_formula_tyre(path: str | Path | None = None) -> MagicFormulaTyre:
    """``tyre_mf_205_60r15.yaml`` unless ``path``."""
    return load_model_yaml(MagicFormulaTyre, path, "tyre_mf_205_60r15")
