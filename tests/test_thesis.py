"""The transcribed thesis reference data is self-consistent."""

import numpy as np
import pytest

from savgs_drake import lti, thesis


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
