"""Kinematic roll centres and roll stiffness against independent constructions: the instant centre
from Drake's velocities against the wishbones' lines, the roll centre against rolling the body
about it (point positions only), the wheel rate against the spring energy's second derivative."""

import math

import numpy as np
import pytest
from savgs_drake.systems.corner_plant import make_corner_plant
from scipy.optimize import brentq

from savgs_drake.analysis.kinematics import CornerKinematics
from savgs_drake.analysis.roll_centre import AXLES, contact_material_point, roll_prediction, series
from savgs_drake.analysis.trim import trim_full_car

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
