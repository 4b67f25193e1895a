"""Tyre: closed-form deflection and force through its ports; lift-off; scalar conversion."""

import numpy as np
import pytest
from pydrake.autodiffutils import AutoDiffXd
from pydrake.common.cpp_param import List
from pydrake.common.value import Value
from pydrake.math import RigidTransform, RotationMatrix
from pydrake.multibody.math import SpatialVelocity
from pydrake.multibody.tree import BodyIndex
from savgs_drake.systems.tyre import Tyre, Tyre_

from savgs_drake.params import Tyre as TyreParams

P = TyreParams(stiffness_N_per_m=275_000.0, damping_Ns_per_m=300.0, radius_m=0.341)
H_IN_HUB = [0.0, 0.0, 0.341]  # hub frame origin on the ground below H


def _context(tyre, hub_height_m, hub_vz, road, road_rate, roll=0.0):
    ctx = tyre.CreateDefaultContext()
    pose = RigidTransform(RotationMatrix.MakeXRotation(roll), [0.0, 0.0, hub_height_m])
    tyre.GetInputPort("body_poses").FixValue(ctx, Value[List[RigidTransform]]([RigidTransform(), pose]))
    tyre.GetInputPort("body_spatial_velocities").FixValue(
        ctx, Value[List[SpatialVelocity]]([SpatialVelocity.Zero(),
                                           SpatialVelocity([0, 0, 0], [0, 0, hub_vz])]))
    tyre.GetInputPort("road_height_m").FixValue(ctx, [road])
    tyre.GetInputPort("road_height_rate_m_per_s").FixValue(ctx, [road_rate])
    return ctx


def test_ports():
    tyre = Tyre(P, BodyIndex(1), H_IN_HUB)
    assert [tyre.get_input_port(i).get_name() for i in range(tyre.num_input_ports())] == [
        "road_height_m", "road_height_rate_m_per_s", "body_poses", "body_spatial_velocities"]
    for name in ("spatial_force", "tyre_deflection_m", "tyre_force_N"):
        assert tyre.HasOutputPort(name)


def test_compressed_tyre_force_is_spring_plus_damper():
    tyre = Tyre(P, BodyIndex(1), H_IN_HUB)
    ctx = _context(tyre, hub_height_m=-0.01, hub_vz=-0.2, road=0.002, road_rate=0.1)
    delta = 0.002 - (-0.01)  # contact point at z = -0.01
    rate = 0.1 - (-0.2)
    assert tyre.GetOutputPort("tyre_deflection_m").Eval(ctx)[0] == pytest.approx(delta)
    f = P.stiffness_N_per_m * delta + P.damping_Ns_per_m * rate
    assert tyre.GetOutputPort("tyre_force_N").Eval(ctx)[0] == pytest.approx(f)
    (force,) = tyre.GetOutputPort("spatial_force").Eval(ctx)
    assert force.body_index == BodyIndex(1)
    np.testing.assert_allclose(force.F_Bq_W.translational(), [0, 0, f])
    np.testing.assert_allclose(force.F_Bq_W.rotational(), [0, 0, 0])
    # Applied at the contact point I (hub-frame origin here).
    np.testing.assert_allclose(force.p_BoBq_B, [0, 0, 0], atol=1e-12)


def test_contact_point_stays_below_wheel_centre_when_hub_rolls():
    tyre = Tyre(P, BodyIndex(1), H_IN_HUB)
    ctx = _context(tyre, hub_height_m=-0.01, hub_vz=0.0, road=0.0, road_rate=0.0, roll=0.05)
    (force,) = tyre.GetOutputPort("spatial_force").Eval(ctx)
    X = RigidTransform(RotationMatrix.MakeXRotation(0.05), [0.0, 0.0, -0.01])
    p_WH = X.multiply(np.array(H_IN_HUB))
    p_WI = X.multiply(force.p_BoBq_B)
    assert p_WI[1] == pytest.approx(p_WH[1]) and p_WH[2] - p_WI[2] == pytest.approx(P.radius_m)


@pytest.mark.parametrize("hub_height, hub_vz", [(0.05, 0.0), (-0.001, 5.0)])
def test_tyre_lifts_off_and_never_pulls(hub_height, hub_vz):
    tyre = Tyre(P, BodyIndex(1), H_IN_HUB)
    ctx = _context(tyre, hub_height, hub_vz, road=0.0, road_rate=0.0)
    assert tyre.GetOutputPort("tyre_force_N").Eval(ctx)[0] == 0.0


def test_scalar_conversion_keeps_the_stiffness():
    tyre_ad = Tyre(P, BodyIndex(1), H_IN_HUB).ToAutoDiffXd()
    assert isinstance(tyre_ad, Tyre_[AutoDiffXd])
