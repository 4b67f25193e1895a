"""SuspensionForces against Drake's own kinematics, and the strut, tyre and damper laws."""

import numpy as np
import pytest
from pydrake.autodiffutils import AutoDiffXd, ExtractGradient, InitializeAutoDiff
from pydrake.multibody.tree import JacobianWrtVariable
from savgs_drake.systems.corner_plant import make_corner_plant
from savgs_drake.systems.full_car_plant import CORNERS, make_full_car_plant
from savgs_drake.systems.suspension_forces import SIGNALS, SuspensionForces_, damper_force

from savgs_drake.params import load_corner


def _drake_reference(plant, pc, instance, linkage, z_road, zd_road):
    """Strut length/rate, tyre deflection and suspension deflection from Drake's point positions
    and Jacobians, and the generalised force J^T f of the strut and tyre."""
    world = plant.world_frame()
    p = linkage.params

    def point(body, yz):
        frame = plant.GetBodyByName(body, instance).body_frame()
        pt = np.array([0.0, yz[0], yz[1]])
        pos = plant.CalcPointsPositions(pc, frame, pt, world)[:, 0]
        J = plant.CalcJacobianTranslationalVelocity(pc, JacobianWrtVariable.kV, frame, pt, world,
                                                    world)
        return pos, J

    v = plant.GetVelocities(pc)
    pE, JE = point("lower_wishbone", linkage.E)
    pF, JF = point("single_link", linkage.F0)
    pH, JH = point("hub", linkage.H)
    pS, JS = point("chassis", linkage.cm)
    d = pF - pE
    length = np.linalg.norm(d)
    u = d / length
    rate = u @ ((JF - JE) @ v)
    f_strut = (p.spring_stiffness_N_per_m * (linkage.free_length_m - length)
               + damper_force(float, p.damper, rate, linkage.damper_model))
    deflection = z_road - (pH[2] - p.tyre.radius_m)
    f_tyre = max(0.0, p.tyre.stiffness_N_per_m * deflection
                 + p.tyre.damping_Ns_per_m * (zd_road - JH[2] @ v)) if deflection > 0 else 0.0
    Q = (JF - JE).T @ (f_strut * u) + JH.T @ np.array([0.0, 0.0, f_tyre])
    return dict(strut_length_m=length, strut_rate_m_per_s=rate, strut_force_N=f_strut,
                tyre_deflection_m=deflection, tyre_force_N=f_tyre,
                suspension_deflection_m=pS[2] - pH[2],
                suspension_deflection_rate_m_per_s=(JS[2] - JH[2]) @ v), Q


def _check_against_drake(plant, forces, instances, rng, road_z, road_zd):
    fc = forces.CreateDefaultContext()
    pc = plant.CreateDefaultContext()
    nq, nv = plant.num_positions(), plant.num_velocities()
    for _ in range(3):
        x = np.concatenate([rng.uniform(-0.15, 0.15, nq), rng.uniform(-2.0, 2.0, nv)])
        x[[c.q[2] for c in forces.corners]] += 1.5  # links near 90 deg
        plant.SetPositionsAndVelocities(pc, x)
        forces.GetInputPort("state").FixValue(fc, x)
        forces.GetInputPort("road_height_m").FixValue(fc, road_z)
        forces.GetInputPort("road_height_rate_m_per_s").FixValue(fc, road_zd)
        Q_total = np.zeros(nv)
        for k, (c, inst) in enumerate(zip(forces.corners, instances, strict=True)):
            ref, Q = _drake_reference(plant, pc, inst, c, road_z[k], road_zd[k])
            Q_total += Q
            for name, value in ref.items():
                assert forces.GetOutputPort(name).Eval(fc)[k] == pytest.approx(
                    value, rel=1e-10, abs=1e-10), name
        np.testing.assert_allclose(forces.GetOutputPort("generalized_force").Eval(fc), Q_total,
                                   rtol=1e-9, atol=1e-7)
        # The one vector the plants read holds every named output, signal after signal.
        blocks = forces.GetOutputPort("corner_signals").Eval(fc).reshape(len(SIGNALS), -1)
        for name, block in zip(SIGNALS, blocks, strict=True):
            np.testing.assert_array_equal(block, forces.GetOutputPort(name).Eval(fc))


@pytest.mark.parametrize("model", ["linear", "nonlinear"])
def test_corner_matches_drake_kinematics(model):
    _, h = make_corner_plant(load_corner("front"), damper_model=model)
    inst = h.plant.GetModelInstanceByName("savgs_corner_front")
    # A road high enough that the tyre is loaded for some draws and lifts off for others.
    _check_against_drake(h.plant, h.forces, [inst], np.random.default_rng(1), [0.02], [0.3])


def test_full_car_matches_drake_kinematics():
    _, h = make_full_car_plant(damper_model="nonlinear")
    _check_against_drake(h.plant, h.forces, [h.instances[c] for c in CORNERS],
                         np.random.default_rng(2), np.array([0.03, -0.01, 0.02, 0.0]),
                         np.array([0.5, -0.2, 0.0, 0.1]))


def _forces_at(h, x, z=0.0, zd=0.0):
    fc = h.forces.CreateDefaultContext()
    h.forces.GetInputPort("state").FixValue(fc, x)
    h.forces.GetInputPort("road_height_m").FixValue(fc, [z])
    h.forces.GetInputPort("road_height_rate_m_per_s").FixValue(fc, [zd])
    return fc


def test_tyre_lifts_off_and_never_pulls():
    _, h = make_corner_plant(load_corner("rear"))
    nx = h.plant.num_positions() + h.plant.num_velocities()
    x = np.zeros(nx)
    x[h.q_index["single_link_pivot"]] = np.pi / 2
    # Wheel 1 cm above the road: no force, negative deflection.
    fc = _forces_at(h, x, z=-0.01)
    assert h.forces.GetOutputPort("tyre_deflection_m").Eval(fc)[0] == pytest.approx(-0.01, abs=1e-12)
    assert h.forces.GetOutputPort("tyre_force_N").Eval(fc)[0] == 0.0
    # Compressed 1 mm but the road falling away fast: the damper would pull; the tyre does not.
    fc = _forces_at(h, x, z=0.001, zd=-5.0)
    assert h.forces.GetOutputPort("tyre_force_N").Eval(fc)[0] == 0.0
    fc = _forces_at(h, x, z=0.001)
    k = h.params.tyre.stiffness_N_per_m
    assert h.forces.GetOutputPort("tyre_force_N").Eval(fc)[0] == pytest.approx(k * 1e-3, rel=1e-12)


def test_damper_curve_keeps_its_calibration():
    d = load_corner("rear").damper
    v = np.array([1e-6, 0.05, 0.3, 2.0])
    f = -damper_force(float, d, v, "nonlinear")
    # Maximum slope c0 at rest, c = 0.41 c0, high-speed slope r c0, monotonic and digressive.
    assert f[0] / v[0] == pytest.approx(d.c0_Ns_per_m, rel=1e-6)
    assert d.linear_Ns_per_m == pytest.approx(d.linear_fraction * d.c0_Ns_per_m, rel=1e-12)
    slope_far = (-damper_force(float, d, 3.0, "nonlinear") - f[3]) / 1.0
    assert slope_far == pytest.approx(d.high_speed_slope_ratio * d.c0_Ns_per_m, rel=1e-6)
    assert np.all(np.diff(f / v) < 0)


def test_autodiff_gives_the_stiffness_of_strut_and_tyre():
    _, h = make_corner_plant(load_corner("rear"))
    ad = h.forces.ToAutoDiffXd()
    assert isinstance(ad, SuspensionForces_[AutoDiffXd])
    nx = h.plant.num_positions() + h.plant.num_velocities()
    x = np.zeros(nx)
    x[h.q_index["single_link_pivot"]] = np.pi / 2
    ctx = ad.CreateDefaultContext()
    xa = InitializeAutoDiff(np.concatenate([x, [0.001]]))[:, 0]
    ad.GetInputPort("state").FixValue(ctx, xa[:nx])
    ad.GetInputPort("road_height_m").FixValue(ctx, xa[nx:])
    ad.GetInputPort("road_height_rate_m_per_s").FixValue(ctx, [xa[nx] * 0.0])
    grad = ExtractGradient(ad.GetOutputPort("tyre_force_N").Eval(ctx))
    # d(tyre force)/d(road height) = k_t; d/d(heave) = -k_t (the wheel centre rides on the slider).
    k = h.params.tyre.stiffness_N_per_m
    assert grad[0, nx] == pytest.approx(k, rel=1e-12)
    assert grad[0, h.q_index["heave"]] == pytest.approx(-k, rel=1e-12)
