"""Strut: length, rate and force along E-F through its ports; damper curves."""

import numpy as np
import pytest
from pydrake.autodiffutils import AutoDiffXd
from pydrake.common.cpp_param import List
from pydrake.common.value import Value
from pydrake.math import RigidTransform
from pydrake.multibody.math import SpatialVelocity
from pydrake.multibody.tree import BodyIndex
from savgs_drake.systems.strut import Strut, Strut_, damper_force

from savgs_drake.params import Damper

DAMPER = Damper()
K, L0 = 158_000.0, 0.47
E = np.array([0.0, -0.2, 0.16])   # on body 1
F = np.array([0.0, -0.5, 0.60])   # on body 2


def _strut(model="linear"):
    return Strut(K, L0, DAMPER, model, BodyIndex(1), E, BodyIndex(2), F)


def _context(strut, upper_vz=0.0):
    ctx = strut.CreateDefaultContext()
    poses = [RigidTransform()] * 3
    vels = [SpatialVelocity.Zero(), SpatialVelocity.Zero(),
            SpatialVelocity([0, 0, 0], [0, 0, upper_vz])]
    strut.GetInputPort("body_poses").FixValue(ctx, Value[List[RigidTransform]](poses))
    strut.GetInputPort("body_spatial_velocities").FixValue(ctx, Value[List[SpatialVelocity]](vels))
    return ctx


def test_length_rate_and_equal_opposite_forces():
    strut = _strut()
    ctx = _context(strut, upper_vz=0.3)
    d = F - E
    length = np.linalg.norm(d)
    u = d / length
    rate = u @ [0, 0, 0.3]
    assert strut.GetOutputPort("strut_length_m").Eval(ctx)[0] == pytest.approx(length)
    assert strut.GetOutputPort("strut_rate_m_per_s").Eval(ctx)[0] == pytest.approx(rate)
    f = K * (L0 - length) - DAMPER.linear_Ns_per_m * rate
    assert strut.GetOutputPort("strut_force_N").Eval(ctx)[0] == pytest.approx(f)
    on_f, on_e = strut.GetOutputPort("spatial_force").Eval(ctx)
    np.testing.assert_allclose(on_f.F_Bq_W.translational(), f * u)
    np.testing.assert_allclose(on_e.F_Bq_W.translational(), -f * u)
    np.testing.assert_allclose(on_f.p_BoBq_B, F)
    np.testing.assert_allclose(on_e.p_BoBq_B, E)


def test_nonlinear_damper_is_digressive_and_matches_the_linear_fit_scale():
    v = np.linspace(-1.5, 1.5, 301)
    f_nl = np.array([damper_force(float, DAMPER, x, "nonlinear") for x in v])
    assert np.all(np.diff(f_nl) < 0)  # always opposes the motion, monotonic
    slope0 = -(damper_force(float, DAMPER, 1e-6, "nonlinear") / 1e-6)
    # Table 3.4's rule: the linear coefficient is 0.41 x the curve's maximum slope (at rest).
    assert DAMPER.linear_Ns_per_m == pytest.approx(0.41 * slope0, rel=1e-6)
    # Far above the knee the slope is the blow-off slope r c0.
    f_hi, f_lo = (damper_force(float, DAMPER, v, "nonlinear") for v in (1.5, 1.4))
    hs = -(f_hi - f_lo) / 0.1
    assert hs == pytest.approx(DAMPER.high_speed_slope_ratio * slope0, rel=1e-3)
    # Digressive: the secant slope at 1 m/s is well below the slope at rest.
    assert -damper_force(float, DAMPER, 1.0, "nonlinear") < 0.5 * slope0
    # The array form (curve studies) is the same curve.
    np.testing.assert_allclose(damper_force(float, DAMPER, v, "nonlinear"), f_nl)


def test_rejects_unknown_damper_model():
    with pytest.raises(ValueError, match="damper_model"):
        _strut("magic")


def test_scalar_conversion():
    assert isinstance(_strut("nonlinear").ToAutoDiffXd(), Strut_[AutoDiffXd])
