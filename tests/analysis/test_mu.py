"""The structured singular value's bounds against cases with a known mu: they bracket it, the
upper bound's scalings prove it, the lower bound's perturbation makes I - M Delta singular."""

import numpy as np
import pytest

from savgs_drake.analysis.mu import Structure, certificate_margin, mu_lower_bound, mu_upper_bound


@pytest.mark.parametrize("kinds", [("complex", "complex"), ("real", "real"), ("real", "complex")])
def test_the_textbook_case_where_mu_is_sigma_max_and_rho_is_zero(kinds):
    """M = [[a, a], [-a, -a]] with diagonal Delta (Skogestad and Postlethwaite, Multivariable
    Feedback Control, 2nd ed., ch. 8): det(I - M Delta) = 1 - a (d1 - d2), so the smallest
    singular Delta is d1 = -d2 = 1 / (2a), real: mu = 2|a| = sigma_max(M) while rho(M) = 0."""
    a = 0.7
    M = np.array([[a, a], [-a, -a]])
    s = Structure(tuple((1, k) for k in kinds))
    upper, d, g = mu_upper_bound(M, s)
    lower, delta = mu_lower_bound(M, s)
    assert upper == pytest.approx(2 * a, rel=1e-9)
    assert lower == pytest.approx(2 * a, rel=1e-9)
    assert certificate_margin(M, upper, d, g) < 1e-9
    assert abs(np.linalg.det(np.eye(2) - M @ delta)) < 1e-12
    assert np.linalg.norm(delta, 2) == pytest.approx(1 / (2 * a), rel=1e-9)
    assert max(abs(np.linalg.eigvals(M))) < 1e-12


def test_one_full_complex_block_gives_the_largest_singular_value():
    M = np.random.default_rng(3).standard_normal((3, 3)) + 1j
    s = Structure(((3, "complex"),))
    assert mu_upper_bound(M, s)[0] == pytest.approx(np.linalg.norm(M, 2), rel=1e-6)
    assert mu_lower_bound(M, s)[0] == pytest.approx(np.linalg.norm(M, 2), rel=1e-6)


def test_complex_structures_are_bracketed_and_the_perturbation_is_singular():
    rng = np.random.default_rng(1)
    s = Structure(((1, "complex"), (1, "complex"), (2, "complex")))
    for _ in range(10):
        M = rng.standard_normal((4, 4)) + 1j * rng.standard_normal((4, 4))
        upper, d, g = mu_upper_bound(M, s)
        lower, delta = mu_lower_bound(M, s)
        assert 0.999 * upper <= lower <= upper * (1 + 1e-9)
        assert certificate_margin(M, upper, d, g) < 1e-6
        assert abs(np.linalg.det(np.eye(4) - M @ delta)) < 1e-8
        assert max(abs(np.linalg.eigvals(M))) <= upper * (1 + 1e-9) <= np.linalg.norm(M, 2) * (1 + 1e-9)


def test_a_real_scalar_block():
    """A real delta only makes 1 - delta m vanish for a real m: mu of 0.3 + 1j is 0 (complex: its
    modulus, 1.044), of 2 it is 2."""
    real, cplx = Structure(((1, "real"),)), Structure(((1, "complex"),))
    assert mu_upper_bound([[0.3 + 1j]], real)[0] == 0.0
    assert mu_lower_bound([[0.3 + 1j]], real) == (0.0, None)
    assert mu_upper_bound([[0.3 + 1j]], cplx)[0] == pytest.approx(abs(0.3 + 1j), rel=1e-9)
    assert mu_upper_bound([[2.0]], real)[0] == pytest.approx(2.0)
    assert mu_lower_bound([[2.0]], real)[0] == pytest.approx(2.0)


def test_bad_structures_are_refused():
    with pytest.raises(ValueError, match="a real block is 1"):
        Structure(((2, "real"),))
    with pytest.raises(ValueError, match="is not 'real' or 'complex'"):
        Structure(((1, "parametric"),))
    with pytest.raises(ValueError, match="the structure is 2 x 2"):
        mu_upper_bound(np.eye(3), Structure(((1, "real"), (1, "complex"))))
