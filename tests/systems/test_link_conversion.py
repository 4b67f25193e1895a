"""alpha / beta conversion: ports, inverse of the kinematics, safe ends and limits, AutoDiffXd."""

import math

import numpy as np
import pytest
from pydrake.autodiffutils import AutoDiffXd, ExtractGradient, InitializeAutoDiff
from savgs_drake.systems.corner_plant import make_corner_plant
from savgs_drake.systems.link_conversion import ConversionTable, LinkConversion, LinkConversion_

from savgs_drake.analysis.kinematics import equivalent_properties
from savgs_drake.params import load_corner

LIMITS = (0.0, math.radians(160.0))


@pytest.fixture(scope="module")
def tables():
    return {c: ConversionTable.from_equivalent(equivalent_properties(
        make_corner_plant(load_corner(c))[1], 90.0, table_step_deg=5.0)) for c in ("front", "rear")}


def _eval(system, zd, theta):
    ctx = system.CreateDefaultContext()
    system.GetInputPort("z_lin_rate_m_per_s").FixValue(ctx, zd)
    system.GetInputPort("link_angle_rad").FixValue(ctx, theta)
    return (system.GetOutputPort("link_rate_rad_per_s").Eval(ctx),
            system.GetOutputPort("z_lin_m").Eval(ctx))


def test_rate_and_displacement_invert_the_kinematics(tables):
    conv = LinkConversion([tables["front"], tables["rear"]], *LIMITS)
    theta = math.radians(90.0)
    rate, z = _eval(conv, [0.025, 0.0185], [theta, theta])
    # At 90 deg alpha is the published peak (25 / 18.5 mm/rad): extending z_lin takes the links
    # back at 1 rad/s each (z_lin rate = -alpha x link rate); z_lin = 0 at the trim.
    np.testing.assert_allclose(rate, [-1.0, -1.0], rtol=1e-3)
    np.testing.assert_allclose(z, [0.0, 0.0], atol=1e-12)
    # Integrating the commanded link rate for a z_lin rate reproduces beta: a 1 mm/s z_lin rate
    # for 5 s from 90 deg, Euler at 1 ms, ends 5 mm up the beta curve.
    th, dt = theta, 1e-3
    for _ in range(5000):
        th += dt * _eval(conv, [1e-3, 1e-3], [th, th])[0][0]
    assert _eval(conv, [0, 0], [th, th])[1][0] == pytest.approx(5e-3, rel=2e-3)


def test_safe_near_the_zeros_of_alpha_and_at_the_limits(tables):
    t = tables["rear"]
    conv = LinkConversion([t], *LIMITS)
    peak = max(t.alpha_m_per_rad)
    # At 1 deg alpha is nearly zero: the divisor is floored at 10 % of the peak, the sign kept.
    rate, _ = _eval(conv, [-1e-3], [math.radians(1.0)])
    assert 0 < rate[0] <= 1e-3 / (0.1 * peak) * (1 + 1e-9)
    # At the limits, no link rate further out (retracting z_lin raises the angle); back is allowed.
    assert _eval(conv, [-1e-3], [LIMITS[1]])[0][0] == 0.0
    assert _eval(conv, [1e-3], [LIMITS[1]])[0][0] < 0.0
    assert _eval(conv, [1e-3], [LIMITS[0]])[0][0] == 0.0
    assert np.isfinite(_eval(conv, [1.0], [math.radians(180.0)])[0][0])
    with pytest.raises(ValueError, match="alpha_floor_fraction = 0.0"):
        LinkConversion([t], *LIMITS, 0.0)


def test_converts_to_autodiff_with_the_derivative_of_beta(tables):
    conv = LinkConversion([tables["rear"]], *LIMITS)
    ad = conv.ToAutoDiffXd()
    assert isinstance(ad, LinkConversion_[AutoDiffXd])
    ctx = ad.CreateDefaultContext()
    x = InitializeAutoDiff(np.array([math.radians(90.0)]))[:, 0]
    ad.GetInputPort("link_angle_rad").FixValue(ctx, x)
    ad.GetInputPort("z_lin_rate_m_per_s").FixValue(ctx, [AutoDiffXd(0.0)])
    dz = ExtractGradient(ad.GetOutputPort("z_lin_m").Eval(ctx))[0, 0]
    assert dz == pytest.approx(-max(tables["rear"].alpha_m_per_rad), rel=0.01)  # -d beta / d theta
