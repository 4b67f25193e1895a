"""Kinematic roll centres and the passive car's steady roll gradient, the classic hand formula.

What it predicts: the body roll angle per unit steady lateral acceleration, phi / a_y, of the
passive GT with its links held at ``angle_deg``, for two cars:

* **the vehicle** (:mod:`savgs_drake.systems.vehicle_plant`: body free in 6 DOF, lateral tyre
  forces at the contact points, so roll centres emerge from the hardpoints):
  phi / a_y = m_s h_arm / (K_phi_f + K_phi_r - m_s g h_arm), h_arm = h_CM - h_RA, the centre of
  mass's height above the roll axis;
* **today's full car** (:mod:`savgs_drake.systems.full_car_plant`, the ride model): no lateral
  DOF, the body rolls about an axis through its centre of mass, and the lateral acceleration acts
  as the D'Alembert roll torque m_s h a_y on the roll joint (``_add_loads``, the ``load_map``
  gain; h = ``Vehicle.cm_height_m``, the D'Alembert force's moment about the ground, where the
  body's constraint carries the lateral reaction). The same balance then reads
  phi / a_y = m_s h / (K_phi_f + K_phi_r): arm h (a roll axis on the ground for the load) and no
  gravity term (the roll axis passes through the centre of mass). The arm is read from the
  built plant's ``load_map`` (its roll torque per unit ``lateral_acceleration_m_per_s2`` over the
  body's mass), not restated.

The two differ by the arm (h_CM - h_RA against h) and by the gravity term m_s g h_arm.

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

Heights and frames: every height is in the body's design frame, measured from the plane of the
corner frames' origins (the ground under undeflected tyres in the design pose), where the centre
of mass sits at ``cm_height_m``. Both h_CM and h_RA are fixed to the body in that frame, so the
trim's heave cancels from h_arm; above the ground at rest, subtract the contact point's height
(:attr:`AxleRollCentre.roll_centre_height_above_ground_m`). Signs: Drake's axes (x forward,
y left, z up); a_y > 0 to the left; a positive roll gradient is the body rolling out of the turn
(left side up in a left turn, the full car's positive roll). SI units; gradients in deg per
m/s^2.

Assumptions of the formula: small angles (linear in phi and a_y); a rigid roll axis fixed in the
body (the roll centres do not move with roll or with the lateral load transfer); no compliance but
the strut springs and the vertical tyres (rigid bushings and links, no lateral tyre compliance,
no anti-roll bars); the lateral load transfer through the roll centres kinematic (the tyres'
lateral forces act at the contact points and the linkage carries them to the body through the
roll centres); only the sprung mass in the roll moment (m_s only): the unsprung masses'
lateral inertia, at the wheel centres, is left out, though with the instant centres far inboard
the wheels camber with the body by 1 - t / (2 |y_P - y_IC|) of its roll and the linkage carries
that share of the hub's couple to the body; the vertical loads' lateral shifts under roll (the
static tyre load times the lateral motion of its line of action, which here passes through the
wheel centre H) left out; the dampers do not act at steady state and the links hold their angle.
"""

import dataclasses as dc
import math

import numpy as np
from pydrake.multibody.tree import JacobianWrtVariable

from savgs_drake.analysis.kinematics import CornerKinematics, equivalent_properties
from savgs_drake.analysis.trim import Trim, trim_full_car, zero_inputs
from savgs_drake.params import GRAVITY_M_PER_S2
from savgs_drake.systems.corner_plant import make_corner_plant

AXLES = ("front", "rear")


@dc.dataclass(frozen=True)
class AxleRollCentre:
    """One axle's kinematic roll centre and roll stiffness (SI, corner frame S of its left corner:
    [y outward, z up], origin on the design-pose ground below the wheel centre)."""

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
    roll_gradient_deg_per_m_per_s2: float
    """The vehicle's: m_s h_arm / (K_phi - m_s g h_arm)."""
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


def axle_roll_centre(kin: CornerKinematics, q, *, track_m: float, tyre_deflection_m: float,
                     wheel_rate_N_per_m: float) -> AxleRollCentre:
    """The roll centre and roll stiffness of a symmetric axle of ``kin``'s corner in the
    closed-loop configuration ``q`` (:meth:`CornerKinematics.configuration`), the tyre deflected
    by ``tyre_deflection_m``."""
    p = kin.h.params
    p_hub = contact_material_point(kin, q, p.tyre.radius_m - tyre_deflection_m)
    kin._set(q)
    P = kin._point("hub", p_hub)[1:]
    v, omega = hub_point_motion(kin, q, p_hub)
    dy_dz = float(v[0] / v[1])
    ic = velocity_instant_centre(P, v, omega)
    ic_geometric = wishbone_instant_centre(kin.points(q))
    k_t = p.tyre.stiffness_N_per_m
    return AxleRollCentre(
        axle=p.name, track_m=float(track_m), contact_point_m=tuple(float(c) for c in P),
        static_tyre_deflection_m=float(tyre_deflection_m), contact_lateral_per_jounce=dy_dz,
        instant_centre_m=tuple(float(c) for c in ic),
        instant_centre_geometric_m=tuple(float(c) for c in ic_geometric),
        roll_centre_height_m=float(P[1] + (track_m / 2 + P[0]) * dy_dz),
        roll_centre_height_geometric_m=roll_centre_height(P, ic_geometric, track_m),
        wheel_rate_N_per_m=float(wheel_rate_N_per_m), tyre_stiffness_N_per_m=float(k_t),
        roll_stiffness_Nm_per_rad=float(track_m**2 / 2 * series(wheel_rate_N_per_m, k_t)))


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


def roll_prediction(angle_deg: float = 90.0, *, trim: Trim | None = None) -> RollPrediction:
    """The passive car's steady roll gradient with its links at ``angle_deg`` (module docstring).
    ``trim``: the full car's :func:`~savgs_drake.analysis.trim.trim_full_car` at ``angle_deg``
    with its diagram (computed when not given)."""
    if not 0.0 <= angle_deg <= 180.0:
        raise ValueError(f"angle_deg = {angle_deg!r} is outside the allowed range [0, 180]")
    trim = trim or trim_full_car(angle_deg)
    if trim.model != "full_car" or trim.angle_deg != float(angle_deg) or trim.diagram is None:
        raise ValueError(f"trim = (model {trim.model!r}, angle_deg {trim.angle_deg}, diagram "
                         f"{'none' if trim.diagram is None else 'kept'}): roll_prediction needs the "
                         f"full car's trim at angle_deg {angle_deg} with its diagram")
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
            tyre_deflection_m=trim.outputs[f"{corner}_tyre_deflection_m"], wheel_rate_N_per_m=k_w)
    a = car.layout["front_left"][0]   # centre of mass to the front axle
    b = -car.layout["rear_left"][0]   # to the rear axle
    h_f, h_r = axles["front"].roll_centre_height_m, axles["rear"].roll_centre_height_m
    h_ra = (b * h_f + a * h_r) / (a + b)
    m_s, h_cg = vehicle.sprung_mass_kg, vehicle.cm_height_m
    k_phi = sum(r.roll_stiffness_Nm_per_rad for r in axles.values())
    h_arm = h_cg - h_ra
    h_full = full_car_roll_moment_arm(trim)
    return RollPrediction(
        angle_deg=float(angle_deg), roll_centre_height_front_m=h_f, roll_centre_height_rear_m=h_r,
        roll_axis_height_at_cg_m=float(h_ra),
        roll_stiffness_front_Nm_per_rad=axles["front"].roll_stiffness_Nm_per_rad,
        roll_stiffness_rear_Nm_per_rad=axles["rear"].roll_stiffness_Nm_per_rad,
        sprung_mass_kg=float(m_s), cg_height_m=float(h_cg), roll_moment_arm_m=float(h_arm),
        roll_gradient_deg_per_m_per_s2=math.degrees(
            m_s * h_arm / (k_phi - m_s * GRAVITY_M_PER_S2 * h_arm)),
        full_car_roll_moment_arm_m=h_full,
        full_car_roll_gradient_deg_per_m_per_s2=math.degrees(m_s * h_full / k_phi),
        axles=axles)
