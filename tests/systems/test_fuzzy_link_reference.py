"""FuzzyLinkReference through its ports: the rules' blend, the signs of both laws, the limits."""

import dataclasses as dc
import math

import numpy as np
import pytest
from pydrake.systems.analysis import Simulator
from savgs_drake.systems.fuzzy_link_reference import FuzzyLinkReference

from savgs_drake.params import ParameterError, load_fuzzy_blend, models_dir

H, TRIM_D, TRIM, TOP = 1e-3, 0.1, math.radians(90.0), math.radians(160.0)


def _system(blend=None, lo=0.0, hi=TOP):
    return FuzzyLinkReference(blend or load_fuzzy_blend(), time_step_s=H, trim_deflection_m=TRIM_D,
                              trim_angle_rad=TRIM, angle_min_rad=lo, angle_max_rad=hi)


def _run(system, acc, deflection, duration_s):
    context = system.CreateDefaultContext()
    system.GetInputPort("sprung_acceleration_m_per_s2").FixValue(context, [acc])
    system.GetInputPort("suspension_deflection_m").FixValue(context, [deflection])
    Simulator(system, context).AdvanceTo(duration_s)
    return context


def test_the_rules_blend_at_rest_and_when_the_body_moves():
    """At the trim (no speed) the blend is rule 'both small'; a body speed far above its scale and
    a still wheel give rule 'body large, wheel small'."""
    b, s = load_fuzzy_blend(), _system()
    ctx = _run(s, 0.0, TRIM_D, 0.01)
    assert s.GetOutputPort("skyhook_share").Eval(ctx)[0] == pytest.approx(b.rules.body_small_wheel_small)
    assert s.GetOutputPort("link_angle_reference_rad").Eval(ctx)[0] == pytest.approx(TRIM)
    v = 20 * b.body_speed_scale_m_per_s
    assert s.share(v, 0.0) == pytest.approx(b.rules.body_large_wheel_small)
    assert s.share(0.0, 20 * b.wheel_speed_scale_m_per_s) == pytest.approx(b.rules.body_small_wheel_large)


def test_skyhook_raises_the_angle_while_the_body_rises_and_groundhook_lowers_it_for_the_wheel():
    """A steady upward sprung acceleration (the body speeding up) raises the reference (a larger
    angle retracts the actuator); a deflection growing at a steady rate (the wheel rising) with the
    skyhook law off lowers it."""
    sky = _system()
    up = _run(sky, 1.0, TRIM_D, 0.05)
    assert sky.GetOutputPort("link_angle_reference_rad").Eval(up)[0] > TRIM
    ground = dc.replace(load_fuzzy_blend(), skyhook_gain_rad_per_m=0.0)
    s = _system(ground)
    ctx = s.CreateDefaultContext()
    s.GetInputPort("sprung_acceleration_m_per_s2").FixValue(ctx, [0.0])
    sim = Simulator(s, ctx)
    for k in range(1, 51):  # deflection rising at 0.2 m/s
        s.GetInputPort("suspension_deflection_m").FixValue(ctx, [TRIM_D + 0.2 * k * H])
        sim.AdvanceTo(k * H)
    assert s.GetOutputPort("link_angle_reference_rad").Eval(ctx)[0] < TRIM


def test_the_reference_stays_in_range_and_bad_data_is_refused(tmp_path):
    s = _system(lo=math.radians(80.0), hi=math.radians(100.0))
    ctx = _run(s, 50.0, TRIM_D, 1.0)
    assert s.GetOutputPort("link_angle_reference_rad").Eval(ctx)[0] == pytest.approx(math.radians(100.0))
    assert np.isfinite(s.GetOutputPort("skyhook_share").Eval(ctx)[0])
    bad = tmp_path / "fuzzy.yaml"
    text = (models_dir() / "fuzzy_quarter_car.yaml").read_text()
    bad.write_text(text.replace("body_large_wheel_small: 1.0", "body_large_wheel_small: 1.5"))
    with pytest.raises(ParameterError, match="rules.body_large_wheel_small"):
        load_fuzzy_blend(bad)


def test_a_filter_too_fast_for_the_step_is_refused():
    """Forward Euler at 1 ms: a deflection-rate filter at 400 Hz (h w = 2.5) would diverge."""
    fast = dc.replace(load_fuzzy_blend(), rate_filter_hz=400.0)
    with pytest.raises(ValueError, match="rate_filter_hz = 400.0 is too high"):
        _system(fast)
