"""mu analysis of the designs: the bounds bracket, the perturbation the lower bound finds really
destabilises the closed loop (and a smaller one of its shape does not), the nominal point is the
design's own verified closed loop, and the command line reports and refuses as documented."""

import json

import numpy as np
import pytest

from savgs_drake.analysis.robust import (
    UncertaintyRequest,
    analyse,
    close_uncertainty,
    destabilising_perturbation,
    full_car_case,
    quarter_car_case,
)
from savgs_drake.cli import main
from savgs_drake.linear.qecl import corner_qecl
from savgs_drake.linear.uncertainty import load_uncertainty
from savgs_drake.studies.designs import scheme_design
from savgs_drake.synthesis.hinf import peak_gain
from savgs_drake.synthesis.recipes import design_corner

GRID_HZ = np.geomspace(0.05, 200.0, 14)


@pytest.fixture(scope="module")
def quarter():
    design = scheme_design("qa-savgs", "quarter").design
    case = quarter_car_case("qa-savgs", design, corner_qecl(design_corner("rear")).parameters,
                            UncertaintyRequest(load_uncertainty()))
    return design, case, analyse(case, GRID_HZ)


def test_the_bounds_bracket_mu_and_real_blocks_lower_it(quarter):
    _, _, res = quarter
    assert np.all(res.mu_rs_lower <= res.mu_rs * (1 + 1e-6))
    assert np.all(res.mu_rs <= res.mu_rs_complex * (1 + 1e-6))
    assert res.rs_peak[0] >= res.mu_rs.max() and res.rp_peak[0] >= res.mu_rp.max()
    assert res.nominally_stable
    # Robust performance includes robust stability (its structure contains RS's).
    assert np.all(res.mu_rp >= res.mu_rs * (1 - 1e-6))
    data = res.as_json()
    assert data["robustly_stable"] == (data["mu_rs_peak"] < 1.0)


def test_the_lower_bounds_perturbation_destabilises_the_loop(quarter):
    """Realised as all-passes of its gains, the perturbation found at the lower bound's peak
    frequency puts a closed-loop pole on the imaginary axis at that frequency; 5 % more makes the
    loop unstable, while every perturbation smaller than 1 / mu_upper keeps it stable (the same
    shape scaled to 0.95 / mu_upper)."""
    _, case, res = quarter
    f = float(res.frequencies_hz[np.argmax(res.mu_rs_lower)])
    bound, Delta = destabilising_perturbation(case, f)
    assert bound == pytest.approx(res.mu_rs_lower.max(), rel=1e-6)
    poles = np.linalg.eigvals(close_uncertainty(case, Delta).A)
    nearest = poles[np.argmin(np.abs(poles - 2j * np.pi * f))]
    assert abs(nearest.real) < 1e-6 and nearest.imag / (2 * np.pi) == pytest.approx(f, rel=1e-6)
    assert np.linalg.eigvals(close_uncertainty(case, Delta * 1.05).A).real.max() > 0
    small = Delta * (0.95 * bound / res.rs_peak[0])
    assert np.linalg.eigvals(close_uncertainty(case, small).A).real.max() < 0


def test_the_full_cars_nominal_point_is_the_designs_verified_loop():
    """The FECL's LFT closed at the nominal car is the FE-SAVGS design's own generalised plant:
    the same weighted norm as the synthesis verified (the nominal performance is that / gamma),
    and the worst-case payload lies in the range with a norm at least the nominal one."""
    design = scheme_design("fe-savgs", "full").design
    case = full_car_case("fe-savgs", design.hinf, design.fecl,
                         UncertaintyRequest(load_uncertainty(), (0.0, 300.0), None))
    nominal = peak_gain(case.plant_for(case.model.deltas())).norm
    assert nominal == pytest.approx(design.hinf.closed_loop.norm, rel=1e-5)
    res = analyse(case, np.geomspace(1.0, 60.0, 4))
    assert res.nominal_performance == pytest.approx(nominal / design.hinf.gamma, rel=1e-9)
    assert 0.0 <= res.worst_case_payload_kg <= 300.0
    assert res.worst_case_norm >= res.nominal_performance * (1 - 1e-9)
    assert res.payload_range_kg == (0.0, 300.0) and res.damper_range == (0.8, 1.2)


def test_robust_on_the_command_line(tmp_path, capsys):
    out = tmp_path / "mu.npz"
    assert main(["robust", "--car", "quarter", "--frequencies", "10", "--json", "--save",
                 str(out)]) == 0
    data = json.loads(capsys.readouterr().out)
    for key in ("mu_rs_peak", "mu_rs_peak_frequency_hz", "mu_rp_peak", "worst_case_payload_kg",
                "robustly_stable"):
        assert key in data
    assert data["payload_range_kg"][1] == pytest.approx(0.2 * corner_qecl(design_corner("rear"))
                                                        .parameters["ms"])
    curves = np.load(out)
    assert len(curves["frequency_hz"]) == 10
    assert curves["mu_rs_upper"].max() <= data["mu_rs_peak"]


@pytest.mark.parametrize("argv, names", [
    (["--payload-range", "50", "10"], "--payload-range = 50 10"),
    (["--payload-range", "-1", "10"], "--payload-range = -1 10"),
    (["--damper-range", "0.1", "1.2"], "--damper-range = 0.1 1.2"),
    (["--scheme", "passive"], "--scheme = 'passive' has no mu analysis"),
    (["--scheme", "f-savgs"], "--scheme = 'f-savgs'"),
    (["--corner", "front"], "--corner = 'front'"),
])
def test_robust_refuses_bad_input(argv, names, tmp_path, capsys):
    out = tmp_path / "mu.npz"
    car = ["--car", "full"]
    assert main(["robust", *car, *argv, "--save", str(out)]) == 2
    err = capsys.readouterr().err.strip()
    assert names in err and "\n" not in err
    assert not out.exists()
