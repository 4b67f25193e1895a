"""Kinematic roll centres, roll stiffness and the corner terms against independent constructions:
the instant centre from Drake's velocities against the wishbones' lines, the roll centre against
rolling the body about it (point positions only), the wheel rate against the spring energy's second
derivative; the corner bodies' levers against finite differences of positions and the wheel's
geometric tilt, the roll moment (with the wheels' gyroscopic couple) against the vehicle plant's
own dynamics, the stiffness correction against the energy's curvature, and the static gradient
against an exact linear planar model of the axles."""

import math

import numpy as np
import pytest
from pydrake.multibody.tree import JacobianWrtVariable
from savgs_drake.systems.corner_plant import make_corner_plant
from savgs_drake.systems.vehicle_plant import make_vehicle_plant
from scipy.optimize import brentq

from savgs_drake.analysis.kinematics import CornerKinematics
from savgs_drake.analysis.roll_centre import (
    AXLES,
    CORNER_BODIES,
    contact_material_point,
    manifold_tangent,
    pinned_roll,
    roll_prediction,
    series,
)
from savgs_drake.analysis.trim import trim_full_car
from savgs_drake.params import GRAVITY_M_PER_S2

LINK = math.radians(90.0)


@pytest.fixture(scope="module")
def trim():
    return trim_full_car(90.0)


@pytest.fixture(scope="module")
def prediction(trim):
    return roll_prediction(90.0, trim=trim)


@pytest.fixture(scope="module")
def corners(trim):
    """Per axle: the kinematics of the full car's (loaded) left corner and its trim configuration."""
    out = {}
    for axle in AXLES:
        kin = CornerKinematics(make_corner_plant(trim.handles.corner_params[axle])[1])
        lw = trim.state[trim.handles.q_index[f"{axle}_left/lower_wishbone_pivot"]]
        out[axle] = (kin, kin.configuration(lw, LINK))
    return out


def test_instant_centre_from_drakes_velocities_is_the_wishbones_intersection(prediction):
    """Drake's Jacobians on the closed loop (the hub's rate and its contact point's velocity)
    against the intersection of A-B and C-D; the roll centre through either."""
    print({k: v for k, v in prediction.as_json().items() if k != "axles"})
    for axle in AXLES:
        r = prediction.axles[axle]
        print(axle, r.as_json())
        # Achieved: 4e-14 / 2e-15 m (the centres are 6.8 m inboard); 1e-9 m allowed.
        assert np.allclose(r.instant_centre_m, r.instant_centre_geometric_m, rtol=0.0, atol=1e-9)
        assert r.roll_centre_height_m == pytest.approx(r.roll_centre_height_geometric_m, abs=1e-9)
        assert math.isfinite(r.roll_centre_height_m)


def test_at_rest_the_suspension_sits_at_its_design_pose_on_ground_a_tyre_deflection_up(prediction):
    """The module's premise: the hardpoints need no trim offset; the loaded contact point lies the
    trim's tyre deflection above the corner frame's origin (achieved 3.5e-5 m front, 1.2e-5 m rear:
    the wishbones' and mounts' weight the springs' free lengths leave out)."""
    for axle in AXLES:
        r = prediction.axles[axle]
        y, z = r.contact_point_m
        assert abs(y) < 1e-4 and abs(z - r.static_tyre_deflection_m) < 1e-4


def _contact_after_roll(kin, q0, p_hub, track, ground_z, centre_z, phi):
    """World [y, z] (car frame, design heights) of the hub's point ``p_hub`` with the body rolled
    by ``phi`` about (0, ``centre_z``) and the wheel's travel set so the point is on the ground."""
    plant, hub = kin.plant, kin._bodies["hub"]
    c, s = math.cos(phi), math.sin(phi)

    def world(lw):
        q = kin.configuration(lw, LINK)
        kin._set(q)
        p = plant.CalcPointsPositions(kin.context, hub, p_hub, plant.world_frame())[1:, 0]
        d = np.array([track / 2 + p[0], p[1] - centre_z])
        return np.array([c * d[0] - s * d[1], centre_z + s * d[0] + c * d[1]])

    lw0 = q0[kin.i_lw]
    lw = brentq(lambda a: world(a)[1] - ground_z, lw0 - 0.01, lw0 + 0.01, xtol=1e-15, rtol=1e-15)
    return world(lw)


def test_rolling_the_body_about_the_roll_centre_slides_no_contact_point(prediction, corners):
    """The roll centre's definition, from point positions only (no Jacobian): roll the body about
    it, move the wheel so its contact point stays on the ground (through the contact point at
    rest), and the point does not move
    sideways to first order. A centre ``d`` higher slides it ``d`` per radian: the test's
    resolution. The left wheel at +phi is the right one at -phi (mirror), so both are covered."""
    phi, offset = 1e-4, 1e-3
    for axle in AXLES:
        r = prediction.axles[axle]
        kin, q0 = corners[axle]
        p_hub = contact_material_point(kin, q0, kin.h.params.tyre.radius_m - r.static_tyre_deflection_m)

        def slide(centre_z, kin=kin, q0=q0, p_hub=p_hub, r=r):
            ys = [_contact_after_roll(kin, q0, p_hub, r.track_m, r.contact_point_m[1], centre_z,
                                      a)[0] for a in (phi, -phi)]
            return (ys[0] - ys[1]) / (2 * phi)  # m per rad

        # Achieved: 1.3e-9 / 1.2e-9 m/rad (front / rear) at the roll centre, an O(phi^2) residue;
        # 1e-6 allowed (0.1 % of the offset's slide).
        assert abs(slide(r.roll_centre_height_m)) < 1e-6
        assert slide(r.roll_centre_height_m + offset) == pytest.approx(offset, abs=1e-6)


def test_wheel_rate_is_the_spring_energys_second_derivative_along_the_wheel_travel(prediction, corners):
    """k_w = d^2 V / d z_H^2 with V = k_s (l0 - l)^2 / 2, by finite differences of Drake's point
    positions (strut length and wheel centre over the lower-wishbone angle at the design pose);
    K_phi is (t^2 / 2) of it in series with the tyre."""
    h = 1e-3
    for axle in AXLES:
        r = prediction.axles[axle]
        kin, _ = corners[axle]
        p, l0 = kin.h.params, kin.h.spring_free_length_m
        qs = [kin.configuration(a, LINK) for a in (-h, 0.0, h)]
        V = np.array([0.5 * p.spring_stiffness_N_per_m * (l0 - kin.strut_length(q)) ** 2 for q in qs])
        x = np.array([kin.wheel_centre(q)[2] for q in qs])
        d1 = lambda f: (f[2] - f[0]) / (2 * h)  # noqa: E731
        d2 = lambda f: (f[2] - 2 * f[1] + f[0]) / h**2  # noqa: E731
        k_fd = (d2(V) * d1(x) - d1(V) * d2(x)) / d1(x) ** 3
        # Achieved: 1.6e-7 / 2.4e-7 relative (front / rear); 1e-5 allowed.
        assert r.wheel_rate_N_per_m == pytest.approx(k_fd, rel=1e-5)
        k_phi = r.track_m**2 / 2 * series(k_fd, p.tyre.stiffness_N_per_m)
        assert r.roll_stiffness_Nm_per_rad == pytest.approx(k_phi, rel=1e-5)


def test_the_full_cars_arm_is_its_centre_of_mass_height(prediction, trim):
    """The full car's D'Alembert roll torque per unit a_y, read from its plant's load map, is
    m_s h_CM: the lateral load acts as if about a roll axis on the design-pose ground."""
    assert prediction.full_car_roll_moment_arm_m == pytest.approx(trim.handles.vehicle.cm_height_m,
                                                                  rel=1e-12)


# --- The corner terms (module steps 6-8) -------------------------------------------------------

def _rolled(kin, lw, track, centre_z, phi):
    """The left corner with its lower wishbone at ``lw`` (loop closed, link held) and the body
    rolled by ``phi`` about (0, ``centre_z``) in the car's frame: a function giving the car-frame
    [y, z] of a point ``p`` of body ``name``, and the hub's absolute tilt (rad)."""
    plant = kin.plant
    q = kin.configuration(lw, LINK)
    c, s = math.cos(phi), math.sin(phi)

    def world(name, p):
        kin._set(q)
        y, z = kin._point(name, p)[1:]
        d = np.array([track / 2 + y, z - centre_z])
        return np.array([c * d[0] - s * d[1], centre_z + s * d[0] + c * d[1]])

    kin._set(q)
    R = plant.EvalBodyPoseInWorld(kin.context, plant.GetBodyByName("hub")).rotation().matrix()
    return world, phi + math.atan2(R[2, 1], R[1, 1])


def _roll_holding(kin, lw0, track, centre_z, phi, name, p, height):
    """:func:`_rolled` with the lower wishbone set so that point ``p`` of body ``name`` stays at
    ``height``: (that wishbone angle, the position function, the hub's tilt)."""
    lw = brentq(lambda a: _rolled(kin, a, track, centre_z, phi)[0](name, p)[1] - height,
                lw0 - 0.01, lw0 + 0.01, xtol=1e-15, rtol=1e-15)
    return (lw, *_rolled(kin, lw, track, centre_z, phi))


def _mass_centre(kin, name):
    body = kin.plant.GetBodyByName(name)
    return body.default_mass(), body.CalcCenterOfMassInBodyFrame(kin.context)


def test_corner_levers_from_jacobians_are_finite_differences_of_positions(prediction, corners):
    """Step 6's levers -dy_i/d phi and hub tilt f (Drake's Jacobians on the loop plus the body's
    rotation about the roll centre) against central differences of exact positions: the body
    rolled about the roll centre, the wheel moved so that its contact point stays on the ground
    (the contact's lateral slide is O(phi^2), even in phi: it cancels)."""
    phi = 1e-4
    for axle in AXLES:
        r = prediction.axles[axle]
        kin, q0 = corners[axle]
        p_hub = contact_material_point(kin, q0, kin.h.params.tyre.radius_m - r.static_tyre_deflection_m)
        rolls = [_roll_holding(kin, q0[kin.i_lw], r.track_m, r.roll_centre_height_m, a, "hub",
                               p_hub, r.contact_point_m[1]) for a in (phi, -phi)]
        levers, moment = {}, 0.0
        for n in CORNER_BODIES:
            m, c = _mass_centre(kin, n)
            levers[n] = -(rolls[0][1](n, c)[0] - rolls[1][1](n, c)[0]) / (2 * phi)
            moment += 2 * m * levers[n]
        tilt = (rolls[0][2] - rolls[1][2]) / (2 * phi)
        print(axle, {n: r.corner_levers_m[n] - levers[n] for n in levers},
              r.camber_per_roll - tilt, r.unsprung_roll_moment_Nm_per_m_per_s2 / moment - 1)
        # Achieved: within 2e-9 m and 3e-9 (tilt); 1e-7 allowed.
        for n in CORNER_BODIES:
            assert r.corner_levers_m[n] == pytest.approx(levers[n], abs=1e-7)
        assert r.camber_per_roll == pytest.approx(tilt, abs=1e-7)
        assert r.unsprung_roll_moment_Nm_per_m_per_s2 == pytest.approx(moment, rel=1e-7)


def test_hub_lever_is_the_wheels_geometric_tilt_about_its_contact_point(prediction, corners):
    """The hub (the whole unsprung mass, at H) tilts about its held contact point by
    f = 1 - |P - RC| / |P - IC| of the body's roll, so its lever is (z_H - z_P) f; the rough
    estimate with the half track for |P - RC| and |y_IC - y_P| for |P - IC| is within 1e-6."""
    for axle in AXLES:
        r = prediction.axles[axle]
        kin, q0 = corners[axle]
        P, ic = np.array(r.contact_point_m), np.array(r.instant_centre_geometric_m)
        rc = np.array([-r.track_m / 2, r.roll_centre_height_m])
        f = 1 - np.linalg.norm(P - rc) / np.linalg.norm(P - ic)
        rough = 1 - (r.track_m / 2) / abs(ic[0] - P[0])
        lever = (kin.wheel_centre(q0)[2] - P[1]) * rough
        print(axle, r.camber_per_roll - f, r.camber_per_roll / rough - 1,
              r.corner_levers_m["hub"] / lever - 1)
        # Achieved: 1e-15 (f); 4.4e-7 / 1.5e-7 relative (rough, front / rear; the lever alike).
        assert r.camber_per_roll == pytest.approx(f, abs=1e-9)
        assert r.camber_per_roll == pytest.approx(rough, rel=1e-4)
        assert r.corner_levers_m["hub"] == pytest.approx(lever, rel=1e-4)


def _pinned_roll_velocities(plant, handles, prediction, corners):
    """The vehicle's generalised velocities per unit body roll about the roll axis with every
    contact point held (module step 6): the body's lateral rate and yaw so the roll centres do
    not move sideways, each corner's loop joints at step 6's rate (the right corners mirrored:
    their frames are turned 180 deg about z, so their joints' rates change sign)."""
    context = plant.CreateDefaultContext()
    W, body = plant.world_frame(), plant.GetBodyByName("body")
    vi = handles.v_index
    dv = np.zeros(plant.num_velocities())
    dv[vi["roll"]] = 1.0
    X_WB = plant.EvalBodyPoseInWorld(context, body)
    rows, rhs = [], []
    for axle in AXLES:
        p_B = X_WB.inverse() @ np.array([handles.layout[f"{axle}_left"][0], 0.0,
                                         prediction.axles[axle].roll_centre_height_m])
        J = plant.CalcJacobianTranslationalVelocity(context, JacobianWrtVariable.kV,
                                                    body.body_frame(), p_B, W, W)[1]
        rows.append([J[vi["y"]], J[vi["yaw"]]])
        rhs.append(-J[vi["roll"]])
    dv[[vi["y"], vi["yaw"]]] = np.linalg.solve(rows, rhs)
    for axle in AXLES:
        r = prediction.axles[axle]
        kin, q0 = corners[axle]
        p_hub = contact_material_point(kin, q0, kin.h.params.tyre.radius_m - r.static_tyre_deflection_m)
        rate, _, _ = pinned_roll(kin, q0, p_hub, track_m=r.track_m,
                                 roll_centre_height_m=r.roll_centre_height_m)
        tangent = manifold_tangent(kin, q0)
        joints = {"lower_wishbone_pivot": kin.i_lw, "lower_ball_joint": kin.i_hub,
                  "upper_wishbone_pivot": kin.i_uw}
        for side, sign in (("left", 1.0), ("right", -1.0)):
            for joint, i in joints.items():
                dv[vi[f"{axle}_{side}/{joint}"]] = sign * rate * tangent[i]
    return dv


def test_the_vehicles_own_dynamics_give_the_roll_moment_and_the_wheels_gyroscopic_couple(
        prediction, corners):
    """m_s h_arm + M_u + M_w from Drake's dynamics of the vehicle plant itself (its hub, knuckle
    and wheel bodies, its spin joints): steady circling at V with yaw rate r (the translational
    acceleration V r to the left, every other rate steady), the D'Alembert generalised forces
    -(M vdot + C(q, v) v) worked through step 6's motion (contact points held, so the tyres' forces
    do no work), per unit a_y; with the wheels spinning at V / R_e, and without."""
    diagram, handles = make_vehicle_plant()
    plant = handles.plant
    context = plant.CreateDefaultContext()
    vi = handles.v_index
    # The vehicle's unsprung bodies add up to the corner plant's hub at H (the module's premise).
    for corner, axle in (("front_left", "front"), ("rear_left", "rear")):
        inst = handles.instances[corner]
        names = ("hub", "knuckle", "wheel") if axle == "front" else ("hub", "wheel")
        bodies = [plant.GetBodyByName(n, inst) for n in names]
        assert sum(b.default_mass() for b in bodies) == pytest.approx(
            prediction.axles[axle].corner_masses_kg["hub"], rel=1e-12)
        H = corners[axle][0].g.H
        for b in bodies:
            X = plant.EvalBodyPoseInWorld(context, b)
            com = X @ b.CalcCenterOfMassInBodyFrame(context)
            assert np.allclose(com - plant.EvalBodyPoseInWorld(
                context, plant.GetBodyByName("chassis", inst)).translation(), H, atol=1e-12)
    dv = _pinned_roll_velocities(plant, handles, prediction, corners)
    speed, yaw_rate = 20.0, 0.2
    a_y = speed * yaw_rate
    moments = []
    for spin in (False, True):
        v = np.zeros(plant.num_velocities())
        v[vi["x"]], v[vi["yaw"]] = speed, yaw_rate
        if spin:
            for corner in handles.instances:
                r_e = prediction.axles[corner.split("_")[0]].rolling_radius_m
                v[vi[f"{corner}/wheel_spin"]] = speed / r_e
        plant.SetVelocities(context, v)
        vdot = np.zeros_like(v)
        vdot[vi["y"]] = a_y
        forces = -(plant.CalcMassMatrix(context) @ vdot + plant.CalcBiasTerm(context))
        moments.append(forces @ dv / a_y)
    p = prediction
    expected = p.sprung_mass_kg * p.roll_moment_arm_m + p.unsprung_roll_moment_Nm_per_m_per_s2
    print(moments, expected, moments[0] / expected - 1,
          (moments[1] - moments[0]) / p.wheel_spin_roll_moment_Nm_per_m_per_s2 - 1)
    # Achieved: 3.0e-4 relative (the four 0.1 kg chassis mounts the module leaves out: 0.19 N m)
    # and 2e-14 relative (the spin couple).
    assert moments[0] == pytest.approx(expected, rel=5e-4)
    assert moments[1] - moments[0] == pytest.approx(p.wheel_spin_roll_moment_Nm_per_m_per_s2,
                                                    rel=1e-5)


def test_stiffness_correction_is_the_spring_energys_curvature_with_the_wheel_centre_held(
        prediction, corners):
    """Step 7 by finite differences of exact positions: the body rolled about the roll centre, the
    wheel moved so that H keeps its height; the strut's energy's second derivative less
    k_w x'^2 is F_w x'' (with x'' from H's height in the body frame); the hub's weight does no
    work (H held) and the wishbones' and link's, left out, are under 1 % of dK."""
    phi = 1e-3
    for axle in AXLES:
        r = prediction.axles[axle]
        kin, q0 = corners[axle]
        p, l0 = kin.h.params, kin.h.spring_free_length_m
        z_H = kin.wheel_centre(q0)[2]
        energy, travel, weight = [], [], []
        for a in (-phi, 0.0, phi):
            lw, world, _ = _roll_holding(kin, q0[kin.i_lw], r.track_m, r.roll_centre_height_m,
                                         a, "hub", kin.g.H, z_H)
            q = kin.configuration(lw, LINK)
            energy.append(0.5 * p.spring_stiffness_N_per_m * (l0 - kin.strut_length(q)) ** 2)
            travel.append(kin.wheel_centre(q)[2])
            weight.append({n: _mass_centre(kin, n)[0] * GRAVITY_M_PER_S2
                           * world(n, _mass_centre(kin, n)[1])[1] for n in CORNER_BODIES})
        d1 = lambda f, h=phi: (f[2] - f[0]) / (2 * h)  # noqa: E731
        d2 = lambda f, h=phi: (f[2] - 2 * f[1] + f[0]) / h**2  # noqa: E731
        # The wheel rate at the trim (``wheel_rate_N_per_m`` is the design pose's, 1e-4 rad away).
        qs = [kin.configuration(q0[kin.i_lw] + a, LINK) for a in (-phi, 0.0, phi)]
        V = [0.5 * p.spring_stiffness_N_per_m * (l0 - kin.strut_length(q)) ** 2 for q in qs]
        x = [kin.wheel_centre(q)[2] for q in qs]
        k_w = (d2(V) * d1(x) - d1(V) * d2(x)) / d1(x) ** 3
        spring = 2 * (d2(energy) - k_w * d1(travel) ** 2)
        gravity = {n: 2 * d2([w[n] for w in weight]) for n in CORNER_BODIES}
        print(axle, d1(travel), d2(travel), r.wheel_travel_curvature_m, spring,
              r.roll_stiffness_correction_Nm_per_rad, gravity)
        # Achieved: x'' 2.5e-7 m (the difference step); the spring's 1.8e-5 / 5.7e-5 relative
        # (front / rear); hub 1e-7 N m/rad, the others -7.4 / -7.3 N m/rad an axle, 0.45 / 0.57 %
        # of dK (0.014 % of the roll stiffness).
        assert d1(travel) == pytest.approx(-(r.track_m / 2), rel=1e-4)
        assert r.wheel_travel_curvature_m == pytest.approx(d2(travel), abs=1e-6)
        assert r.roll_stiffness_correction_Nm_per_rad == pytest.approx(spring, rel=2e-4)
        assert abs(gravity["hub"]) < 1e-3
        assert abs(sum(gravity.values())) < 1e-2 * r.roll_stiffness_correction_Nm_per_rad


class _PlanarAxle:
    """An independent check of the whole static balance: one axle as a planar mechanism (body
    lateral, heave, roll; both lower wishbones; the loops closed, links held), its share of m_s at
    the centre of mass, and the energy V of the struts, the vertical tyres (k_t (z_H - R)^2 / 2, the
    road at 0) and every weight; the loads per unit a_y the D'Alembert forces on every mass centre
    and the lateral tyre forces at the contact points (the axle's share of the total). Linear
    response: the Hessian of V at its own symmetric equilibrium against the loads' generalised
    forces, from finite differences of Drake's point positions (no roll centre, no formula)."""

    def __init__(self, kin, track, sprung_mass, cm_height, tyre_scale, p_hub):
        self.kin, self.t, self.ms, self.h = kin, track, sprung_mass, cm_height
        p = kin.h.params
        self.ks, self.l0 = p.spring_stiffness_N_per_m, kin.h.spring_free_length_m
        self.kt, self.R = tyre_scale * p.tyre.stiffness_N_per_m, p.tyre.radius_m
        self.p_hub = p_hub
        self.masses = {n: _mass_centre(kin, n) for n in CORNER_BODIES}
        self._cache = {}

    def _corner(self, lw):
        if lw not in self._cache:
            kin = self.kin
            q = kin.configuration(lw, LINK)
            kin._set(q)
            points = {n: kin._point(n, c)[1:] for n, (_, c) in self.masses.items()}
            points |= {"H": kin._point("hub", kin.g.H)[1:], "P": kin._point("hub", self.p_hub)[1:]}
            self._cache[lw] = (points, kin.strut_length(q))
        return self._cache[lw]

    def _world(self, x, side, yz):
        yb, zb, phi = x[:3]
        Y, Z = side * (self.t / 2 + yz[0]), yz[1]
        return np.array([math.cos(phi) * Y - math.sin(phi) * Z + yb,
                         math.sin(phi) * Y + math.cos(phi) * Z + zb])

    def energy(self, x):
        cm = self._world(x, 1, (-self.t / 2, self.h))
        v = self.ms * GRAVITY_M_PER_S2 * cm[1]
        for side, lw in ((1, x[3]), (-1, x[4])):
            points, length = self._corner(lw)
            v += 0.5 * self.ks * (self.l0 - length) ** 2
            v += 0.5 * self.kt * (self._world(x, side, points["H"])[1] - self.R) ** 2
            v += sum(m * GRAVITY_M_PER_S2 * self._world(x, side, points[n])[1]
                     for n, (m, _) in self.masses.items())
        return v

    def lateral_work(self, x):
        """The loads' potential per unit a_y (minus their work): D'Alembert forces and the tyres'
        lateral forces, held constant."""
        total = self.ms + 2 * sum(m for m, _ in self.masses.values())
        w = self.ms * self._world(x, 1, (-self.t / 2, self.h))[0]
        for side, lw in ((1, x[3]), (-1, x[4])):
            points, _ = self._corner(lw)
            w += sum(m * self._world(x, side, points[n])[0] for n, (m, _) in self.masses.items())
            w -= total / 2 * self._world(x, side, points["P"])[0]
        return w

    def gradient(self, f, x, h=1e-6):
        return np.array([(f(x + h * e) - f(x - h * e)) / (2 * h) for e in np.eye(5)])

    def linear_system(self, z_guess, lw_guess):
        """(K, F) over (heave, roll, left and right wishbones) at the symmetric equilibrium."""
        def residual(u):
            g = self.gradient(self.energy, np.array([0.0, u[0], 0.0, u[1], u[1]]))
            return np.array([g[1], g[3] + g[4]])

        u, h = np.array([z_guess, lw_guess]), 1e-6
        for _ in range(4):  # Newton, from the trim's heave and wishbone angle
            J = np.column_stack([(residual(u + h * e) - residual(u - h * e)) / (2 * h)
                                 for e in np.eye(2)])
            u = u - np.linalg.solve(J, residual(u))
        assert np.all(np.abs(residual(u)) < 1e-5)
        x0 = np.array([0.0, u[0], 0.0, u[1], u[1]])
        h = 1e-4
        K = np.column_stack([(self.gradient(self.energy, x0 + h * e)
                              - self.gradient(self.energy, x0 - h * e)) / (2 * h)
                             for e in np.eye(5)])
        keep = [1, 2, 3, 4]  # body lateral: no stiffness, no net load
        return (0.5 * (K + K.T))[np.ix_(keep, keep)], -self.gradient(self.lateral_work, x0)[keep]


def _planar_car_gradient(trim, prediction, corners, tyre_scale):
    """The two axles sharing the body's roll: deg per m/s^2."""
    car = trim.handles
    a, b = car.layout["front_left"][0], -car.layout["rear_left"][0]
    shares = {"front": b / (a + b), "rear": a / (a + b)}
    K, F = np.zeros((7, 7)), np.zeros(7)
    for axle, rows in (("front", [0, 1, 2, 3]), ("rear", [0, 4, 5, 6])):
        r = prediction.axles[axle]
        kin, q0 = corners[axle]
        p_hub = contact_material_point(kin, q0, kin.h.params.tyre.radius_m - r.static_tyre_deflection_m)
        model = _PlanarAxle(kin, r.track_m, car.vehicle.sprung_mass_kg * shares[axle],
                            car.vehicle.cm_height_m, tyre_scale, p_hub)
        k, f = model.linear_system(-r.static_tyre_deflection_m / tyre_scale, q0[kin.i_lw])
        order = [1, 0, 2, 3]  # (roll, heave, left, right)
        K[np.ix_(rows, rows)] += k[np.ix_(order, order)]
        F[rows] += f[order]
    return math.degrees(np.linalg.solve(K, F)[0])


def test_static_gradient_against_an_exact_planar_linear_model(trim, prediction, corners):
    """The formula with M_u and dK against :class:`_PlanarAxle` (no wheel spin in either): with
    rigid tyres (k_t x 1000; the formula's K_phi then k_w t^2 / 2) the suspension terms alone are
    checked, to 0.05 %; with the tyres as they are, the series spring's treatment of the tyres' own
    roll (module docstring) leaves the formula 0.6 % high (1 % allowed). Without M_u or dK it
    would be off by about 11 % / 3 %."""
    p = prediction
    numerator = p.sprung_mass_kg * p.roll_moment_arm_m + p.unsprung_roll_moment_Nm_per_m_per_s2
    gravity = p.sprung_mass_kg * GRAVITY_M_PER_S2 * p.roll_moment_arm_m
    k_rigid = sum(r.track_m**2 / 2 * r.wheel_rate_N_per_m for r in p.axles.values())
    rigid = math.degrees(numerator / (k_rigid - gravity + p.roll_stiffness_correction_Nm_per_rad))
    exact_rigid = _planar_car_gradient(trim, prediction, corners, 1000.0)
    exact = _planar_car_gradient(trim, prediction, corners, 1.0)
    print(rigid, exact_rigid, p.roll_gradient_static_deg_per_m_per_s2, exact)
    # Achieved: -0.027 % (rigid), +0.60 % (compliant).
    assert rigid == pytest.approx(exact_rigid, rel=5e-4)
    assert p.roll_gradient_static_deg_per_m_per_s2 == pytest.approx(exact, rel=1e-2)
    assert p.roll_gradient_static_deg_per_m_per_s2 > exact

