"""Wheelbase preview (F-H2-PREVIEW-SAVGS, issue 22): the delay chain, the road model, the design
and what it does with the front corners' road."""

import dataclasses as dc

import control
import numpy as np
import pytest
from savgs_drake.diagrams.schemes import DesignRequest, design_for

from savgs_drake.params import ParameterError, load_vehicle
from savgs_drake.synthesis.h2_preview import (
    PreviewSynthesisError,
    delay_chain,
    design_wheelbase_preview,
    load_preview_params,
    wheelbase_road,
)
from savgs_drake.synthesis.hinf_full_car import generalised_plant

TAU = load_vehicle().wheelbase_m / (100 / 3.6)


@pytest.fixture(scope="module")
def preview():
    return design_for("f-h2-preview-savgs", DesignRequest(car="full")).design


@pytest.fixture(scope="module")
def no_preview():
    return design_for("f-h2-savgs", DesignRequest(car="full")).design


def test_delay_chain_is_an_all_pass_delay_where_the_body_and_wheels_move():
    """Unit gain at every frequency (Pade: all-pass) and the phase of e^(-j w tau) to 1 deg up to
    8 Hz and 5 deg at the wheel hop (12 Hz) for the shipped 4 sections of order 2; one section
    of order 2 is off by tens of degrees there."""
    chain, one = delay_chain(TAU, 4, 2), delay_chain(TAU, 1, 2)
    f = np.array([0.5, 1.0, 2.0, 5.0, 8.0, 12.0])
    h = np.array([complex(chain(2j * np.pi * x)) for x in f])
    assert np.allclose(np.abs(h), 1.0, atol=1e-9)
    exact = np.exp(-2j * np.pi * f * TAU)
    err_deg = np.degrees(np.abs(np.angle(h / exact)))
    assert err_deg[:-1].max() < 1.0 and err_deg[-1] < 5.0, err_deg
    err_one = np.degrees(np.abs(np.angle(np.array([complex(one(2j * np.pi * x)) for x in f]) / exact)))
    assert err_one[-1] > 30.0


def test_road_model_ties_each_rear_road_to_its_front_road():
    """Outputs FL, FR, RL, RR from [d_left, d_right, r_left, r_right]: a side's rear height is
    its front height through the chain plus the residual road (0.5 x the same shaping), and the
    sides do not mix."""
    w = design_for("f-h2-savgs", DesignRequest(car="full")).design.weights
    road, chain = wheelbase_road(w, TAU, 4, 2, 0.5), delay_chain(TAU, 4, 2)
    assert (road.ninputs, road.noutputs) == (4, 4)
    for f in (0.3, 3.0, 10.0):
        H = road(2j * np.pi * f)
        assert H[2, 0] / H[0, 0] == pytest.approx(complex(chain(2j * np.pi * f)), rel=1e-9)
        assert H[3, 1] / H[1, 1] == pytest.approx(complex(chain(2j * np.pi * f)), rel=1e-9)
        assert H[2, 2] == pytest.approx(0.5 * H[0, 0], rel=1e-9)
        assert abs(H[1, 0]) == abs(H[0, 1]) == abs(H[3, 0]) == abs(H[0, 2]) == abs(H[2, 3]) == 0.0
    assert wheelbase_road(w, TAU, 4, 2).ninputs == 2
    with pytest.raises(ValueError, match="road: 2 outputs"):
        generalised_plant(None, w, control.append(control.ss([[-1.0]], [[1.0]], [[1.0]], [[0.0]]),
                                                  control.ss([[-1.0]], [[1.0]], [[1.0]], [[0.0]])))


def test_preview_design_is_verified_stable_and_meets_the_rear_road_on_time(preview, no_preview):
    """A stable controller with a verified synthesis loop. On the synthesis loops, one road
    impulse under the left wheels (the no-preview loop: its front-left input, and its rear-left
    input a wheelbase later, exactly delayed): the preview design moves the rear-left link as the
    rear wheel arrives (the 9 ms before), several times more than the design without preview
    (which sees nothing yet), and the rear-left
    corner's weighted acceleration over the next two wheelbase times is smaller."""
    j = preview.as_json()
    assert preview.verified and j["controller_unstable_poles"] == 0
    assert j["preview_delay_s"] == pytest.approx(TAU) and j["delay_sections"] == 4
    # Two road sides and their rear residuals, seven noises, four link rates.
    assert preview.P.ninputs == 4 + 7 + 4
    t = np.linspace(0.0, 3 * TAU, 301)
    shift = 100  # samples in one wheelbase time

    def impulse(design, k):
        loop = design.P.lft(design.K_inf, nu=4, ny=7)
        one = control.ss(loop.A, loop.B[:, [k]], loop.C, loop.D[:, [k]])
        return np.asarray(control.impulse_response(one, T=t).outputs).reshape(loop.noutputs, -1)

    with_preview = impulse(preview, 0)
    without = impulse(no_preview, 0)
    without[:, shift:] += impulse(no_preview, 2)[:, :-shift]
    rl_acc, rl_link = 2, 13  # weighted outputs: corner accelerations first, link rates last
    before_arrival = slice(shift - 10, shift)  # the last 9 ms before the rear wheel meets it
    assert (np.abs(with_preview[rl_link, before_arrival]).max()
            > 3.0 * np.abs(without[rl_link, before_arrival]).max())
    after = slice(shift, None)
    assert (np.sqrt(np.mean(with_preview[rl_acc, after] ** 2))
            < 0.9 * np.sqrt(np.mean(without[rl_acc, after] ** 2)))


def test_preview_design_speed_sets_the_delay_and_the_search_finds_a_stable_controller():
    """At 20 km/h (the bump) the delay is 5 x the roads', and the search settles on a count with
    a stable controller; a chain that gives an unstable controller, with no other count
    allowed, is one clear error naming the speed and what each count gave."""
    from savgs_drake.synthesis.recipes import design_fcl, full_car_preview_design

    fcl = design_fcl()
    slow = full_car_preview_design(fcl=fcl, speed_kmh=20.0)
    assert slow.preview_delay_s == pytest.approx(5 * TAU)
    assert slow.verified and slow.as_json()["controller_unstable_poles"] == 0
    # One section of order 3 at 100 km/h, no rear residual: two right-half-plane controller
    # poles (13 Hz).
    p = dc.replace(load_preview_params(), pade_order=3, max_sections=1, rear_residual=0.0)
    with pytest.raises(PreviewSynthesisError, match=r"design_speed_kmh = 100 .*1: 2 unstable"):
        design_wheelbase_preview(fcl, p)


def test_preview_parameters_are_checked():
    p = load_preview_params()
    for key, bad in (("design_speed_kmh", 0.0), ("section_s", 0.0), ("pade_order", 9),
                     ("max_sections", 0), ("rear_residual", 1.5)):
        with pytest.raises(ParameterError, match=key):
            dc.replace(p, **{key: bad}).validate()
    with pytest.raises(ParameterError, match="no_such.yaml"):
        dc.replace(p, weights="no_such.yaml").feedback_weights()


def test_a_run_gets_the_preview_design_of_its_own_speed():
    """The preview scheme is speed-dependent: a run at 60 km/h gets a design whose delay is the
    wheelbase at 60 km/h, and on the bump at the bump's own speed; F-H2-SAVGS's design is the
    same at every speed (one cache key)."""
    from savgs_drake.diagrams.full_car import FullCarConfig, FullCarRoadConfig

    from savgs_drake.studies.designs import prepare_full_car, scheme_design

    cfg = FullCarConfig(scheme="f-h2-preview-savgs", road=FullCarRoadConfig(kind="A", speed_kmh=60.0))
    assert prepare_full_car(cfg).design.preview_delay_s == pytest.approx(TAU * 100 / 60)
    bump = dc.replace(cfg, road=FullCarRoadConfig(kind="bump-left"))
    assert prepare_full_car(bump).design.preview_delay_s == pytest.approx(TAU * 100 / 20)
    keys = {scheme_design("f-h2-savgs", "full", speed_kmh=v).key for v in (20.0, 60.0, None)}
    assert len(keys) == 1


def test_the_road_sensor_reads_the_front_wheels_road_ahead_with_its_latency_and_noise():
    """On road A the reading at t is the front wheels' road look-ahead / V - latency later, plus
    noise of the stated rms; nothing before the first reading arrives; the same bytes for the
    same road; on the left bump only the left reading moves, before the wheel meets it."""
    from savgs_drake.diagrams.full_car import FullCarRoadConfig, road_ahead_profiles, road_profiles

    from savgs_drake.params import load_road_sensor

    sensor = load_road_sensor()
    road = FullCarRoadConfig(kind="A", length_m=100.0, seed=3)
    t, sensed = road_ahead_profiles(road, sensor)
    # The wheels' road of a longer record (the same road, its first metres bit for bit) holds
    # what the sensor reads at the end of this one.
    longer = dc.replace(road, length_m=road.length_m + 2 * sensor.look_ahead_m)
    tw, wheels, _ = road_profiles(longer, load_vehicle().wheelbase_m)
    lead = sensor.ahead_s(road.speed_kmh / 3.6)
    ok = t >= sensor.latency_s
    for side, wheel in ((0, 0), (1, 1)):  # left, right: front_left, front_right
        truth = np.interp(t[ok] + lead, tw, wheels[wheel])
        error = sensed[side, ok] - truth
        assert np.std(error) == pytest.approx(sensor.noise_rms_m, rel=0.05)
        assert abs(np.mean(error)) < 3 * sensor.noise_rms_m / np.sqrt(ok.sum())
    assert np.abs(sensed[:, t < sensor.latency_s]).max() < 6 * sensor.noise_rms_m
    assert np.array_equal(sensed, road_ahead_profiles(road, sensor)[1])
    # The flat road (the trim, for linearisation) reads zero: its noise is no equilibrium.
    assert not road_ahead_profiles(FullCarRoadConfig(kind="flat"), sensor)[1].any()
    _, bump = road_ahead_profiles(FullCarRoadConfig(kind="bump-left"), dc.replace(sensor, noise_rms_m=1e-9))
    tb, wb, _ = road_profiles(FullCarRoadConfig(kind="bump-left"), load_vehicle().wheelbase_m)
    assert np.abs(bump[1]).max() < 1e-8 and bump[0].max() == pytest.approx(wb[0].max(), rel=1e-6)
    assert tb[np.argmax(bump[0])] < tb[np.argmax(wb[0])]
    with pytest.raises(ValueError, match="the wheel is there first"):
        dc.replace(sensor, latency_s=0.2).ahead_s(100 / 3.6)


def test_look_ahead_design_reads_the_sensor_and_is_stable():
    """Nine measurements (F-SAVGS's seven, the two sensed heights), a stable controller and a
    verified loop whose H2 norm is below the wheelbase preview's (it knows the front roads too);
    in its road model the front height is the sensed one, look-ahead / V - latency later."""
    from savgs_drake.params import load_road_sensor
    from savgs_drake.synthesis.h2_preview import look_ahead_road

    la = design_for("f-h2-sensor-preview-savgs", DesignRequest(car="full")).design
    wb = design_for("f-h2-preview-savgs", DesignRequest(car="full")).design
    assert la.verified and la.n_measurements == 9 and la.as_json()["controller_unstable_poles"] == 0
    assert la.h2_norm < wb.h2_norm
    sensor, p = load_road_sensor(), load_preview_params()
    road = look_ahead_road(la.weights, sensor, 100 / 3.6, load_vehicle().wheelbase_m, p)
    lead = sensor.ahead_s(100 / 3.6)
    for f in (0.5, 2.0, 5.0):
        H = road(2j * np.pi * f)
        assert H[0, 0] / H[4, 0] == pytest.approx(np.exp(-2j * np.pi * f * lead), abs=0.02)
