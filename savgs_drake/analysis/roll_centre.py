"""Kinematic roll centres and the passive car's steady roll gradient: the classic hand formula and
its corner-mass and tyre-load terms.

What it predicts: the body roll angle per unit steady lateral acceleration, phi / a_y, of the
passive GT with its links held at ``angle_deg``, for two cars:

* **the vehicle** (:mod:`savgs_drake.systems.vehicle_plant`: body free in 6 DOF, lateral tyre
  forces at the contact points, so roll centres emerge from the hardpoints), in two versions:

  - *classic* (``roll_gradient_classic_deg_per_m_per_s2``): the sprung mass alone,
    phi / a_y = m_s h_arm / (K_phi - m_s g h_arm), h_arm = h_CM - h_RA, the centre of mass's
    height above the roll axis;
  - *with the corner terms* (``roll_gradient_deg_per_m_per_s2``):
    phi / a_y = (m_s h_arm + M_u + M_w) / (K_phi - m_s g h_arm + dK), with M_u the corner bodies'
    D'Alembert roll moment (step 6), M_w the spinning wheels' gyroscopic one (step 8) and dK the
    springs' preload working through the wheel travel's curvature (step 7); without M_w it is
    ``roll_gradient_static_deg_per_m_per_s2`` (a tilt table's, no wheel spin);
* **today's full car** (:mod:`savgs_drake.systems.full_car_plant`, the ride model): no lateral
  DOF, the body rolls about an axis through its centre of mass, and the lateral acceleration acts
  as the D'Alembert roll torque m_s h a_y on the roll joint (``_add_loads``, the ``load_map``
  gain; h = ``Vehicle.cm_height_m``, the D'Alembert force's moment about the ground, where the
  body's constraint carries the lateral reaction). The same balance then reads
  phi / a_y = m_s h / (K_phi_f + K_phi_r): arm h (a roll axis on the ground for the load) and no
  gravity term (the roll axis passes through the centre of mass). The arm is read from the
  built plant's ``load_map`` (its roll torque per unit ``lateral_acceleration_m_per_s2`` over the
  body's mass), not restated.

The classic vehicle and the full car differ by the arm (h_CM - h_RA against h) and by the gravity
term m_s g h_arm.

Method, per axle (the left corner; the right one is its mirror image, so the axle is symmetric):

1. **Trim.** :func:`savgs_drake.analysis.trim.trim_full_car` at ``angle_deg`` (the vehicle's own
   trim is the same: same corners, same loads). At rest the suspension sits at its design pose
   (wishbones within about 1e-4 rad of it): the hardpoints need no trim offset relative to the
   body. What the trim moves is the ground: the body heaves down by the tyre deflection (about
   -14.35 mm at the centre of mass, 1.3 mrad of pitch), so the loaded contact point lies about
   delta (the trim's tyre deflection, 15.7 mm front, 12.4 mm rear; plus the wheel's few hundredths
   of a millimetre off its design height) *above* the corner frame's origin.
   The corners' configurations are taken from the trim (wishbone angles), and the contact point is
   where the vehicle's tyres put it (:mod:`savgs_drake.systems.magic_formula_tyres`): R - delta
   below the wheel centre H, vertically, the lateral force acting on the hub's material point
   there.
2. **Instant centre** of the hub relative to the body, twice: (a) from Drake's Jacobians on the
   closed loop (the hub's angular velocity and its contact point's velocity per unit
   lower-wishbone rate, the dependent joints from the implicit-function theorem on the loop
   closure at D, as :class:`savgs_drake.analysis.kinematics.CornerKinematics` does): IC = P +
   (-v_z, v_y) / omega; (b) from the geometry, the intersection of the line through the lower
   wishbone's chassis pivot A and its ball joint B with the line through C and D.
3. **Roll centre**: where the line from the contact point P through the IC crosses the car's
   centre line (y_S = -t/2 in the corner frame, y_S outward). From the contact point's lateral
   motion per unit jounce dy/dz = v_y / v_z (it moves perpendicular to P - IC):
   h_RC = z_P + (t/2 + y_P) dy/dz, above the contact point when the contact moves outboard in
   jounce. From (b): the same line drawn through the geometric IC.
4. **Roll stiffness**: K_phi = (t^2 / 2) k_w k_t / (k_w + k_t), the wheel rate k_w = ``k_eq`` of
   :func:`savgs_drake.analysis.kinematics.equivalent_properties` (at the design pose) in series
   with the vertical tyre k_t, at half-track lever arms. The car has no anti-roll bars (none in
   the parameters or the plants).
5. **Roll axis**: the line through the front and rear roll centres, at the centre of mass's x
   (a = l (1 - front share) behind the front axle):
   h_RA = (b h_RC,f + a h_RC,r) / l.
6. **Corner bodies' roll moment** M_u, by virtual work: the body rolls by phi about the roll
   centre with the contact points held on the ground (the hub's material point at P fixed: the
   lower-wishbone rate per unit roll that cancels the body's velocity at P, the dependent joints
   on the loop as in 2; P - RC and P - IC are collinear, so one rate cancels both components).
   Each corner body i (the hub, carrying the whole unsprung mass at H: in the vehicle the
   hub, knuckle and 22 kg wheel bodies, all with their mass centres at H, :func:`_hub_params`
   of :mod:`~savgs_drake.systems.vehicle_plant`; the two wishbones; the single link, held, moving
   with the body; all outside m_s) has the D'Alembert force -m_i a_y at its mass centre, whose
   work per unit roll is m_i a_y l_i with the lever l_i = -d y_i / d phi (Drake's translational
   Jacobians at the mass centres plus the body's rotation about the roll centre). M_u =
   sum of m_i l_i over the four corners. The lateral tyre forces do no work (their points are
   held), and a uniform lateral shift of the motion changes nothing (they balance the D'Alembert
   forces). The hub tilts by f = d theta_hub / d phi = 1 - |P - RC| / |P - IC| (about 0.88 here:
   the instant centres are 6.8 m inboard), so its lever is about f (z_H - z_P): the classic
   formula's "unsprung inertia goes straight to the ground" would be f = 0.
7. **Stiffness correction** dK. The tyre's vertical force acts through the wheel centre H (the
   contact point stays below H as the wheel cambers; ``SuspensionForces``: a potential in z_H
   alone), so a rigid tyre holds H's height, not the contact point's. Roll the body about the roll
   centre with H held: the wheel travel x (H's height in the body frame) moves by
   x' = -(t/2 + y_H) per radian (so k_w t^2 / 2 per axle, the classic) and, to second order,
   x'' = (z_H - h_RC) + 2 (t/2 + y_H) dy_H/dz_H (dy_H/dz_H: H's lateral motion per unit jounce
   relative to the body, from Drake's Jacobian on the loop). The spring's energy V_s(x) then has
   d^2 V_s / d phi^2 = k_w x'^2 + F_w x'', F_w = dV_s/dx the spring's load at the wheel (strut
   force times the installation ratio, at the trim): dK = 2 F_w x'' per axle. With the hub's mass
   centre at H its weight does no work (its height is held); the wishbones' and link's
   d^2 z / d phi^2 terms (about -3.7 N m/rad a corner, 0.5 % of dK) are left out. Physically, the
   first part of x'' with -m_s g h_arm turns the sprung weight's overturning arm from
   h_CM - h_RC into about h_CM - z_H (2 F_w is about the axle's sprung weight; the vertical
   loads' lines of action follow the wheel centres), the second is H's scrub.
8. **Wheel spin**: each wheel spins at omega = V / R_e (R_e = R - loss x delta, the tyres'
   rolling radius) while the car yaws at r = a_y / V, so its angular momentum I_s omega about its
   axle turns at r: the D'Alembert couple I_s omega r = I_s a_y / R_e about x (rolling the body
   out of the turn), whatever the speed. It acts on the hub, which tilts by f per unit body
   roll: M_w = sum of I_s f / R_e over the four wheels.

Heights and frames: every height is in the body's design frame, measured from the plane of the
corner frames' origins (the ground under undeflected tyres in the design pose), where the centre
of mass sits at ``cm_height_m``. Both h_CM and h_RA are fixed to the body in that frame, so the
trim's heave cancels from h_arm; above the ground at rest, subtract the contact point's height
(:attr:`AxleRollCentre.roll_centre_height_above_ground_m`). Signs: Drake's axes (x forward,
y left, z up); a_y > 0 to the left; a positive roll gradient is the body rolling out of the turn
(left side up in a left turn, the full car's positive roll). SI units; gradients in deg per
m/s^2.

Assumptions of the formula: small angles (linear in phi and a_y); a rigid roll axis fixed in the
body (roll centres fixed to first order); no compliance but the strut springs and the vertical
tyres (rigid bushings and links, no lateral tyre compliance, no anti-roll bars); the lateral
load transfer through the roll centres kinematic (the tyres' lateral forces at the contact
points, the linkage carrying them to the body through the roll centres, split between the sides
in any way: only their sum enters); each axle's lateral force carrying its share of the masses
(no yaw acceleration); the dampers do not act at steady state and the links hold their angle.
The corner terms (M_u, dK, M_w) are computed for the suspension's roll with rigid tyres and then
put into the classic balance, whose tyre compliance is K_phi's series spring: that treats the
tyres' own roll (the whole axle tilting about the ground) as if loaded by the sprung moment about
the roll axis, with the same gravity term. Against an exact linear planar model (the Hessian of
the springs', tyres' and weights' energy over the axles' joints; ``tests``) the static gradient
is 0.6 % high with compliant tyres and within 0.03 % with rigid ones. Not modelled: camber
thrust and the tyres' overturning and aligning moments (the Magic Formula tyres leave them out
too), the body's yaw-rate gyroscopics (r^2 terms), aerodynamic loads, steer.
"""

import dataclasses as dc
import math

import numpy as np
from pydrake.multibody.tree import JacobianWrtVariable

from savgs_drake.analysis.kinematics import CornerKinematics, equivalent_properties
from savgs_drake.analysis.trim import Trim, trim_full_car, zero_inputs
from savgs_drake.params import GRAVITY_M_PER_S2, VehicleDynamics, Wheel, load_vehicle_dynamics
from savgs_drake.systems.corner_plant import make_corner_plant

AXLES = ("front", "rear")
CORNER_BODIES = ("hub", "lower_wishbone", "upper_wishbone", "single_link")
"""The corner plant's bodies besides its chassis: the masses outside m_s (step 6)."""


@dc.dataclass(frozen=True)
class AxleRollCentre:
    """One axle's kinematic roll centre, roll stiffness and corner terms (SI, corner frame S of its
    left corner: [y outward, z up], origin on the design-pose ground below the wheel centre;
    "axle" quantities are both corners')."""

    axle: str
    track_m: float
    contact_point_m: tuple
    """Loaded contact point P at the trim, [y, z] in S (z = the tyre deflection: the ground)."""
    static_tyre_deflection_m: float
    contact_lateral_per_jounce: float
    """dy_P / dz_P of the hub's material point at P relative to the body (> 0: outboard in jounce)."""
    instant_centre_m: tuple
    """The hub's instant centre relative to the body from Drake's velocities, [y, z] in S."""
    instant_centre_geometric_m: tuple
    """The same from the wishbones' lines (A-B and C-D)."""
    roll_centre_height_m: float
    """From ``contact_lateral_per_jounce``, in the design frame (above S's origin)."""
    roll_centre_height_geometric_m: float
    """From ``instant_centre_geometric_m``."""
    wheel_rate_N_per_m: float
    """k_eq of :func:`savgs_drake.analysis.kinematics.equivalent_properties`."""
    tyre_stiffness_N_per_m: float
    roll_stiffness_Nm_per_rad: float
    corner_masses_kg: dict
    """One corner's bodies outside m_s (:data:`CORNER_BODIES`), kg."""
    corner_levers_m: dict
    """Their mass centres' lever l_i = -dy_i / d phi (m per rad) with the contact point held."""
    camber_per_roll: float
    """f = d theta_hub / d phi, the hub's absolute tilt per unit body roll, contact point held."""
    unsprung_roll_moment_Nm_per_m_per_s2: float
    """The axle's M_u: 2 sum m_i l_i (step 6)."""
    spring_wheel_load_N: float
    """F_w: the strut's force at the wheel (strut force x installation ratio) at the trim."""
    wheel_travel_curvature_m: float
    """x'' = d^2 x / d phi^2 (m per rad^2) with the body rolled about the roll centre and H held."""
    roll_stiffness_correction_Nm_per_rad: float
    """The axle's dK = 2 F_w x'' (step 7)."""
    rolling_radius_m: float
    wheel_spin_roll_moment_Nm_per_m_per_s2: float
    """The axle's M_w = 2 I_s f / R_e (step 8)."""

    @property
    def roll_centre_height_above_ground_m(self) -> float:
        """Above the ground at rest (through the loaded contact point)."""
        return self.roll_centre_height_m - self.contact_point_m[1]

    def as_json(self):
        return {f.name: getattr(self, f.name) for f in dc.fields(self)} | {
            "roll_centre_height_above_ground_m": self.roll_centre_height_above_ground_m}


@dc.dataclass(frozen=True)
class RollPrediction:
    """The passive car's predicted steady roll gradient (module docstring; heights in the body's
    design frame, gradients in deg per m/s^2, positive rolling out of the turn)."""

    angle_deg: float
    roll_centre_height_front_m: float
    roll_centre_height_rear_m: float
    roll_axis_height_at_cg_m: float
    roll_stiffness_front_Nm_per_rad: float
    roll_stiffness_rear_Nm_per_rad: float
    sprung_mass_kg: float
    cg_height_m: float
    roll_moment_arm_m: float
    """h_arm = h_CM - h_RA: the vehicle's arm."""
    unsprung_roll_moment_Nm_per_m_per_s2: float
    """M_u, both axles (step 6)."""
    roll_stiffness_correction_Nm_per_rad: float
    """dK, both axles (step 7)."""
    wheel_spin_roll_moment_Nm_per_m_per_s2: float
    """M_w, four wheels (step 8)."""
    roll_gradient_classic_deg_per_m_per_s2: float
    """The vehicle's, sprung mass only: m_s h_arm / (K_phi - m_s g h_arm)."""
    roll_gradient_static_deg_per_m_per_s2: float
    """(m_s h_arm + M_u) / (K_phi - m_s g h_arm + dK): no wheel spin."""
    roll_gradient_deg_per_m_per_s2: float
    """The vehicle's: (m_s h_arm + M_u + M_w) / (K_phi - m_s g h_arm + dK)."""
    full_car_roll_moment_arm_m: float
    """The full car's D'Alembert arm, read from its plant's load map."""
    full_car_roll_gradient_deg_per_m_per_s2: float
    """The full car's: m_s h / K_phi."""
    axles: dict = dc.field(compare=False)
    """:class:`AxleRollCentre` by axle."""

    @property
    def roll_stiffness_Nm_per_rad(self) -> float:
        return self.roll_stiffness_front_Nm_per_rad + self.roll_stiffness_rear_Nm_per_rad

    def as_json(self):
        d = {f.name: getattr(self, f.name) for f in dc.fields(self) if f.name != "axles"}
        d["axles"] = {a: r.as_json() for a, r in self.axles.items()}
        return d


def series(k1: float, k2: float) -> float:
    """Two springs in series."""
    return k1 * k2 / (k1 + k2)


def manifold_tangent(kin: CornerKinematics, q) -> np.ndarray:
    """dq / d theta_LW on the closed loop at ``q`` (link and heave held): the hub and
    upper-wishbone rates from the loop closure at D, by the implicit-function theorem (the
    construction of :meth:`CornerKinematics.first_derivatives`)."""
    kin._set(q)
    closure = (kin._jac("hub", kin.g.D) - kin._jac("upper_wishbone", kin.g.D))[1:]
    dep = [kin.i_hub, kin.i_uw]
    tangent = np.zeros(len(q))
    tangent[kin.i_lw] = 1.0
    tangent[dep] = -np.linalg.solve(closure[:, dep], closure[:, kin.i_lw])
    return tangent


def contact_material_point(kin: CornerKinematics, q, drop_m: float) -> np.ndarray:
    """The hub's material point (in the hub frame) ``drop_m`` vertically below the wheel centre H
    in configuration ``q``."""
    kin._set(q)
    p_S = kin.wheel_centre(q) - np.array([0.0, 0.0, drop_m])
    plant = kin.plant
    hub = kin._bodies["hub"]
    return plant.CalcPointsPositions(kin.context, plant.world_frame(), p_S, hub)[:, 0]


def hub_point_motion(kin: CornerKinematics, q, p_hub):
    """([y, z] velocity of the hub's point ``p_hub`` relative to the body, hub angular rate about
    x) per unit lower-wishbone rate on the closed loop, from Drake's Jacobians (the corner's
    chassis does not move: heave is held)."""
    tangent = manifold_tangent(kin, q)
    kin._set(q)
    W = kin.plant.world_frame()
    hub = kin._bodies["hub"]
    v = kin._jac("hub", p_hub) @ tangent
    Jw = kin.plant.CalcJacobianAngularVelocity(kin.context, JacobianWrtVariable.kQDot, hub, W, W)
    return v[1:], float((Jw @ tangent)[0])


def velocity_instant_centre(p, v, omega) -> np.ndarray:
    """Instant centre [y, z] of a planar rotation about x at rate ``omega`` that moves point ``p``
    at ``v``: v = omega x (p - IC) gives IC = p + (-v_z, v_y) / omega."""
    return np.array([p[0] - v[1] / omega, p[1] + v[0] / omega])


def wishbone_instant_centre(points: dict) -> np.ndarray:
    """Intersection of the line A-B (lower wishbone) with C-D (upper), [y, z]."""
    A, B, C, D = (np.asarray(points[k], float) for k in "ABCD")
    s, _ = np.linalg.solve(np.column_stack([B - A, C - D]), C - A)
    return A + s * (B - A)


def roll_centre_height(p, ic, track_m: float) -> float:
    """Height where the line from contact point ``p`` through ``ic`` crosses the centre line
    y_S = -t/2 (corner frame, y outward)."""
    return float(p[1] + (ic[1] - p[1]) * (-track_m / 2 - p[0]) / (ic[0] - p[0]))


def roll_velocity(p, centre) -> np.ndarray:
    """[y, z] velocity of a point ``p`` of a body turning at unit rate about x through ``centre``
    (x cross (p - centre))."""
    return np.array([-(p[1] - centre[1]), p[0] - centre[0]])


def body_mass_centre(kin: CornerKinematics, name: str):
    """(mass, mass centre in the body's frame) of the corner plant's body ``name``."""
    body = kin.plant.GetBodyByName(name)
    return body.default_mass(), body.CalcCenterOfMassInBodyFrame(kin.context)


def pinned_roll(kin: CornerKinematics, q, p_hub, *, track_m: float, roll_centre_height_m: float):
    """The corner's motion per unit body roll about the roll centre with the hub's material point
    ``p_hub`` (the contact point) held (step 6), in the closed-loop configuration ``q``. Returns
    (lower-wishbone rate, hub tilt f, {body: (mass, lever -dy/d phi of its mass centre)})."""
    centre = np.array([-track_m / 2, roll_centre_height_m])
    v_rel, omega_rel = hub_point_motion(kin, q, p_hub)
    tangent = manifold_tangent(kin, q)
    kin._set(q)
    P = kin._point("hub", p_hub)[1:]
    rate = -roll_velocity(P, centre)[1] / v_rel[1]
    levers = {}
    for name in CORNER_BODIES:
        mass, com = body_mass_centre(kin, name)
        kin._set(q)
        p = kin._point(name, com)[1:]
        v = roll_velocity(p, centre) + rate * (kin._jac(name, com) @ tangent)[1:]
        levers[name] = (mass, float(-v[0]))
    return float(rate), float(1.0 + rate * omega_rel), levers


def wheel_travel_curvature(kin: CornerKinematics, q, *, track_m: float,
                           roll_centre_height_m: float) -> float:
    """x'' (step 7): the second derivative of the wheel centre's height in the body frame per unit
    body roll about the roll centre with H's height held, (z_H - h_RC) + 2 (t/2 + y_H) dy_H/dz_H."""
    tangent = manifold_tangent(kin, q)
    kin._set(q)
    H = kin._point("hub", kin.g.H)[1:]
    v = (kin._jac("hub", kin.g.H) @ tangent)[1:]
    return float(H[1] - roll_centre_height_m + 2 * (track_m / 2 + H[0]) * v[0] / v[1])


def spring_wheel_load(kin: CornerKinematics, q) -> float:
    """F_w = dV_s / dx: the strut spring's force (compression positive) times the installation
    ratio -dl/dx, in configuration ``q``."""
    p = kin.h.params
    force = p.spring_stiffness_N_per_m * (kin.h.spring_free_length_m - kin.strut_length(q))
    return float(force * kin.installation_ratio(q))


def axle_roll_centre(kin: CornerKinematics, q, *, track_m: float, tyre_deflection_m: float,
                     wheel_rate_N_per_m: float, wheel: Wheel | None = None) -> AxleRollCentre:
    """The roll centre, roll stiffness and corner terms of a symmetric axle of ``kin``'s corner in
    the closed-loop configuration ``q`` (:meth:`CornerKinematics.configuration`), the tyre
    deflected by ``tyre_deflection_m``; ``wheel``: the spinning wheel (none: no spin moment)."""
    p = kin.h.params
    p_hub = contact_material_point(kin, q, p.tyre.radius_m - tyre_deflection_m)
    kin._set(q)
    P = kin._point("hub", p_hub)[1:]
    v, omega = hub_point_motion(kin, q, p_hub)
    dy_dz = float(v[0] / v[1])
    ic = velocity_instant_centre(P, v, omega)
    ic_geometric = wishbone_instant_centre(kin.points(q))
    k_t = p.tyre.stiffness_N_per_m
    h_rc = float(P[1] + (track_m / 2 + P[0]) * dy_dz)
    _, camber, levers = pinned_roll(kin, q, p_hub, track_m=track_m, roll_centre_height_m=h_rc)
    x_dd = wheel_travel_curvature(kin, q, track_m=track_m, roll_centre_height_m=h_rc)
    f_w = spring_wheel_load(kin, q)
    r_e = p.tyre.radius_m - (wheel.rolling_radius_loss if wheel else 0.0) * tyre_deflection_m
    return AxleRollCentre(
        axle=p.name, track_m=float(track_m), contact_point_m=tuple(float(c) for c in P),
        static_tyre_deflection_m=float(tyre_deflection_m), contact_lateral_per_jounce=dy_dz,
        instant_centre_m=tuple(float(c) for c in ic),
        instant_centre_geometric_m=tuple(float(c) for c in ic_geometric),
        roll_centre_height_m=h_rc,
        roll_centre_height_geometric_m=roll_centre_height(P, ic_geometric, track_m),
        wheel_rate_N_per_m=float(wheel_rate_N_per_m), tyre_stiffness_N_per_m=float(k_t),
        roll_stiffness_Nm_per_rad=float(track_m**2 / 2 * series(wheel_rate_N_per_m, k_t)),
        corner_masses_kg={n: m for n, (m, _) in levers.items()},
        corner_levers_m={n: lever for n, (_, lever) in levers.items()},
        camber_per_roll=camber,
        unsprung_roll_moment_Nm_per_m_per_s2=2 * sum(m * lever for m, lever in levers.values()),
        spring_wheel_load_N=f_w, wheel_travel_curvature_m=x_dd,
        roll_stiffness_correction_Nm_per_rad=2 * f_w * x_dd, rolling_radius_m=float(r_e),
        wheel_spin_roll_moment_Nm_per_m_per_s2=(
            2 * wheel.spin_inertia_kg_m2 * camber / r_e if wheel else 0.0))


def full_car_roll_moment_arm(trim: Trim) -> float:
    """The full car's roll torque per unit lateral acceleration over its body's mass (m): the
    D'Alembert arm its ``load_map`` applies, evaluated on the trim's diagram."""
    diagram, h = trim.diagram, trim.handles
    context = diagram.CreateDefaultContext()
    zero_inputs(diagram, context)
    diagram.GetInputPort("lateral_acceleration_m_per_s2").FixValue(context, [1.0])
    load_map = diagram.GetSubsystemByName("load_map")
    torque = load_map.get_output_port().Eval(load_map.GetMyContextFromRoot(context))
    mass = h.plant.GetBodyByName("body").default_mass()
    return float(torque[h.v_index["roll"]] / mass)


def roll_prediction(angle_deg: float = 90.0, *, trim: Trim | None = None,
                    dynamics: VehicleDynamics | None = None) -> RollPrediction:
    """The passive car's steady roll gradient with its links at ``angle_deg`` (module docstring).
    ``trim``: the full car's :func:`~savgs_drake.analysis.trim.trim_full_car` at ``angle_deg``
    with its diagram (computed when not given); ``dynamics``: the vehicle's wheels
    (``vehicle_dynamics.yaml`` when not given)."""
    if not 0.0 <= angle_deg <= 180.0:
        raise ValueError(f"angle_deg = {angle_deg!r} is outside the allowed range [0, 180]")
    trim = trim or trim_full_car(angle_deg)
    if trim.model != "full_car" or trim.angle_deg != float(angle_deg) or trim.diagram is None:
        raise ValueError(f"trim = (model {trim.model!r}, angle_deg {trim.angle_deg}, diagram "
                         f"{'none' if trim.diagram is None else 'kept'}): roll_prediction needs the "
                         f"full car's trim at angle_deg {angle_deg} with its diagram")
    wheel = (dynamics or load_vehicle_dynamics()).wheel
    car = trim.handles
    vehicle = car.vehicle
    axles = {}
    for axle in AXLES:
        corner = f"{axle}_left"
        handles = make_corner_plant(car.corner_params[axle])[1]
        kin = CornerKinematics(handles)
        q = kin.configuration(trim.state[car.q_index[f"{corner}/lower_wishbone_pivot"]],
                              math.radians(angle_deg))
        k_w = equivalent_properties(handles, angle_deg, table_step_deg=90.0).k_eq_N_per_m
        axles[axle] = axle_roll_centre(
            kin, q, track_m=2 * car.layout[corner][1],
            tyre_deflection_m=trim.outputs[f"{corner}_tyre_deflection_m"], wheel_rate_N_per_m=k_w,
            wheel=wheel)
    a = car.layout["front_left"][0]   # centre of mass to the front axle
    b = -car.layout["rear_left"][0]   # to the rear axle
    h_f, h_r = axles["front"].roll_centre_height_m, axles["rear"].roll_centre_height_m
    h_ra = (b * h_f + a * h_r) / (a + b)
    m_s, h_cg = vehicle.sprung_mass_kg, vehicle.cm_height_m
    k_phi = sum(r.roll_stiffness_Nm_per_rad for r in axles.values())
    h_arm = h_cg - h_ra
    m_u = sum(r.unsprung_roll_moment_Nm_per_m_per_s2 for r in axles.values())
    d_k = sum(r.roll_stiffness_correction_Nm_per_rad for r in axles.values())
    m_w = sum(r.wheel_spin_roll_moment_Nm_per_m_per_s2 for r in axles.values())
    gravity = m_s * GRAVITY_M_PER_S2 * h_arm
    h_full = full_car_roll_moment_arm(trim)
    return RollPrediction(
        angle_deg=float(angle_deg), roll_centre_height_front_m=h_f, roll_centre_height_rear_m=h_r,
        roll_axis_height_at_cg_m=float(h_ra),
        roll_stiffness_front_Nm_per_rad=axles["front"].roll_stiffness_Nm_per_rad,
        roll_stiffness_rear_Nm_per_rad=axles["rear"].roll_stiffness_Nm_per_rad,
        sprung_mass_kg=float(m_s), cg_height_m=float(h_cg), roll_moment_arm_m=float(h_arm),
        unsprung_roll_moment_Nm_per_m_per_s2=float(m_u),
        roll_stiffness_correction_Nm_per_rad=float(d_k),
        wheel_spin_roll_moment_Nm_per_m_per_s2=float(m_w),
        roll_gradient_classic_deg_per_m_per_s2=math.degrees(m_s * h_arm / (k_phi - gravity)),
        roll_gradient_static_deg_per_m_per_s2=math.degrees(
            (m_s * h_arm + m_u) / (k_phi - gravity + d_k)),
        roll_gradient_deg_per_m_per_s2=math.degrees(
            (m_s * h_arm + m_u + m_w) / (k_phi - gravity + d_k)),
        full_car_roll_moment_arm_m=h_full,
        full_car_roll_gradient_deg_per_m_per_s2=math.degrees(m_s * h_full / k_phi),
        axles=axles)
