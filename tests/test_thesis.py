"""The transcribed thesis reference data is self-consistent."""

import numpy as np
import pytest

from savgs_drake import thesis
from savgs_drake.linear import lti


def test_qcl_matrix_has_the_published_modes():
    modes = lti.modes(thesis.QCL_A)
    for ours, ref in zip(modes, thesis.QCL_MODES, strict=True):
        assert ours["frequency_hz"] == pytest.approx(ref["frequency_hz"], abs=0.01)
        assert ours["damping_ratio"] == pytest.approx(ref["damping_ratio"], abs=0.001)


def test_qcl_unit_readings_differ_only_by_scaling():
    si = thesis.qcl("si")
    cm = thesis.qcl("table4.1")
    assert np.allclose(si[0], cm[0])
    assert cm[1][0, 0] == pytest.approx(100 * si[1][0, 0])
    assert cm[2][0, 0] == pytest.approx(0.01 * si[2][0, 0])
    with pytest.raises(ValueError, match="units"):
        thesis.qcl("inch")


def test_table_3_5_dampers_are_0_41_of_the_fig_3_6_curve_slopes():
    # Table 3.4's rule, c_s = 0.41 c0, holds for the transcribed pairs (to the printed digits).
    for axle in ("front", "rear"):
        c_s, c0 = thesis.TABLE_3_5_DAMPER_NS_PER_M[axle], thesis.FIG_3_6_DAMPER_C0_NS_PER_M[axle]
        assert c_s == pytest.approx(0.41 * c0, rel=2e-4)
