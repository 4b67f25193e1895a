"""LinkDrives: its one combined output holds every named output, and it converts to AutoDiffXd."""

import numpy as np
import pytest
from pydrake.autodiffutils import AutoDiffXd
from savgs_drake.systems.link_drives import OUTPUTS, LinkDrives, drive_signal_names
from savgs_drake.systems.pmsm_actuator import LOSS_NAMES

from savgs_drake.params import load_actuator, load_inner_loop

CORNERS = ("front_left", "front_right", "rear_left", "rear_right")


@pytest.fixture(scope="module")
def drives():
    return LinkDrives(load_inner_loop("full_car"), load_actuator(), [0.16, 0.16, 0.2, 0.2], 1e-3)


def _context(drives, rng):
    ctx = drives.CreateDefaultContext()
    drives.set_holding_torques(ctx, rng.uniform(-40.0, 40.0, 4))
    drives.GetInputPort("link_angle_reference_rad").FixValue(ctx, rng.uniform(0.2, 2.6, 4))
    drives.GetInputPort("link_angle_rad").FixValue(ctx, rng.uniform(0.3, 2.5, 4))
    drives.GetInputPort("link_speed_rad_per_s").FixValue(ctx, rng.uniform(-4.0, 4.0, 4))
    return ctx


def test_drive_signals_hold_every_named_output(drives):
    rng = np.random.default_rng(3)
    names = drive_signal_names(CORNERS)
    assert len(names) == len(set(names)) == drives.GetOutputPort("drive_signals").size()
    for _ in range(5):
        ctx = _context(drives, rng)
        signals = dict(zip(names, drives.GetOutputPort("drive_signals").Eval(ctx), strict=True))
        for name in OUTPUTS:
            np.testing.assert_array_equal([signals[f"{c}_{name}"] for c in CORNERS],
                                          drives.GetOutputPort(name).Eval(ctx))
        np.testing.assert_array_equal(
            [signals[f"{c}_{loss}_loss_W"] for c in CORNERS for loss in LOSS_NAMES],
            drives.GetOutputPort("losses_W").Eval(ctx))
        # Physics, not layout: the link torque is the motor's through the gearbox, so the link
        # power never exceeds what the bus gives (plus what the link gives back when braking).
        for c in CORNERS:
            losses = sum(signals[f"{c}_{loss}_loss_W"] for loss in LOSS_NAMES)
            assert signals[f"{c}_electrical_power_W"] == pytest.approx(
                signals[f"{c}_mechanical_power_W"] + losses, rel=1e-9, abs=1e-9)


def test_converts_to_autodiff_with_the_combined_port(drives):
    ad = drives.ToAutoDiffXd()
    ctx = ad.CreateDefaultContext()
    for name, value in (("link_angle_reference_rad", 1.7), ("link_angle_rad", 1.6),
                        ("link_speed_rad_per_s", 0.3)):
        ad.GetInputPort(name).FixValue(ctx, [AutoDiffXd(value)] * 4)
    out = ad.GetOutputPort("drive_signals").Eval(ctx)
    assert out.shape == (len(drive_signal_names(CORNERS)),)
    assert float(out[0].value()) == pytest.approx(
        float(ad.GetOutputPort("link_torque_Nm").Eval(ctx)[0].value()), rel=0, abs=0)
