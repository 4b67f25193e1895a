"""LinkDrives: its one combined output holds every named output, and it converts to AutoDiffXd."""

import numpy as np
import pytest
from pydrake.autodiffutils import AutoDiffXd
from pydrake.systems.framework import DiagramBuilder
from savgs_drake.systems.link_drives import OUTPUTS, LinkDrives, split_drive_signals
from savgs_drake.systems.pmsm_actuator import LOSS_NAMES

from savgs_drake.params import load_actuator, load_inner_loop

CORNERS = ("front_left", "front_right", "rear_left", "rear_right")


@pytest.fixture(scope="module")
def drives():
    return LinkDrives(load_inner_loop("full_car"), load_actuator(), [0.16, 0.16, 0.2, 0.2], 1e-3)


def _context(drives, rng, diagram, ctx):
    drives.set_holding_torques(drives.GetMyMutableContextFromRoot(ctx), rng.uniform(-40.0, 40.0, 4))
    diagram.GetInputPort("link_angle_reference_rad").FixValue(ctx, rng.uniform(0.2, 2.6, 4))
    diagram.GetInputPort("link_angle_rad").FixValue(ctx, rng.uniform(0.3, 2.5, 4))
    diagram.GetInputPort("link_speed_rad_per_s").FixValue(ctx, rng.uniform(-4.0, 4.0, 4))


def test_drive_signals_hold_every_named_output():
    """What the cars read (``split_drive_signals`` of the one combined port) is every named port."""
    builder = DiagramBuilder()
    drives = builder.AddSystem(LinkDrives(load_inner_loop("full_car"), load_actuator(),
                                          [0.16, 0.16, 0.2, 0.2], 1e-3))
    split = split_drive_signals(builder, drives)
    assert set(split) == set(OUTPUTS) | {"losses_W"}
    for name, port in split.items():
        builder.ExportOutput(port, f"split_{name}")
        builder.ExportOutput(drives.GetOutputPort(name), name)
    for k in range(drives.num_input_ports()):
        builder.ExportInput(drives.get_input_port(k), drives.get_input_port(k).get_name())
    diagram = builder.Build()
    rng = np.random.default_rng(3)
    for _ in range(5):
        ctx = diagram.CreateDefaultContext()
        _context(drives, rng, diagram, ctx)
        for name in split:
            np.testing.assert_array_equal(diagram.GetOutputPort(f"split_{name}").Eval(ctx),
                                          diagram.GetOutputPort(name).Eval(ctx))
        # Physics, not layout: the bus power is the link's mechanical power plus every loss.
        losses = diagram.GetOutputPort("split_losses_W").Eval(ctx).reshape(4, len(LOSS_NAMES))
        np.testing.assert_allclose(diagram.GetOutputPort("split_electrical_power_W").Eval(ctx),
                                   diagram.GetOutputPort("split_mechanical_power_W").Eval(ctx)
                                   + losses.sum(axis=1), rtol=1e-9, atol=1e-9)


def test_converts_to_autodiff_with_the_combined_port(drives):
    ad = drives.ToAutoDiffXd()
    ctx = ad.CreateDefaultContext()
    for name, value in (("link_angle_reference_rad", 1.7), ("link_angle_rad", 1.6),
                        ("link_speed_rad_per_s", 0.3)):
        ad.GetInputPort(name).FixValue(ctx, [AutoDiffXd(value)] * 4)
    out = ad.GetOutputPort("drive_signals").Eval(ctx)
    assert out.shape == ((len(OUTPUTS) + len(LOSS_NAMES)) * 4,)
    assert float(out[0].value()) == pytest.approx(
        float(ad.GetOutputPort("link_torque_Nm").Eval(ctx)[0].value()), rel=0, abs=0)
