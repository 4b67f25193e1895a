"""The structured singular value mu of a complex matrix: its mixed upper bound and a lower bound.

For M (n x n) and a block-diagonal uncertainty structure Delta (``Structure``: real scalar blocks
and full complex blocks), mu(M) = 1 / min{sigma_max(Delta) : det(I - M Delta) = 0}, 0 when no
Delta of the structure makes I - M Delta singular. Two bounds bracket it:

* **upper** (:func:`mu_upper_bound`): SLICOT AB13MD through slycot (Fan, Tits and Doyle's mixed
  bound): the smallest beta for which D and G scalings exist with
  M^H D^2 M + j (G M - M^H G) - beta^2 D^2 <= 0; the scalings are returned, so the bound is a
  certificate a caller can check (:func:`certificate_margin`);
* **lower** (:func:`mu_lower_bound`): a perturbation of the structure that makes I - M Delta
  singular, its size giving mu >= 1 / sigma_max(Delta). It is found by the power iteration of
  Packard, Fan and Doyle for the complex blocks (a real block taken as a complex one, then its
  phase projected to the real line and the block's gain found on that line), and returned, so a
  caller can apply it (the worst-case perturbation). With real blocks the projection can leave
  no real eigenvalue to scale on, and the bound is then 0 (no perturbation found): a weak lower
  bound there, the gap to the upper bound reported by the caller.

For a real scalar block and a non-real scalar M the upper bound is 0, correctly: no real delta
makes 1 - delta M vanish.
"""

from __future__ import annotations

import dataclasses as dc

import numpy as np

REAL, COMPLEX = "real", "complex"


@dc.dataclass(frozen=True)
class Structure:
    """The uncertainty's blocks, in order along the diagonal: (size, kind), ``kind`` ``real``
    (scalar, size 1) or ``complex`` (full)."""

    blocks: tuple

    def __post_init__(self):
        for k, (size, kind) in enumerate(self.blocks):
            if kind not in (REAL, COMPLEX):
                raise ValueError(f"blocks[{k}] kind = {kind!r} is not 'real' or 'complex'")
            if int(size) < 1 or (kind == REAL and int(size) != 1):
                raise ValueError(f"blocks[{k}] size = {size!r}: a real block is 1, a complex one "
                                 ">= 1")

    @property
    def n(self) -> int:
        return sum(int(s) for s, _ in self.blocks)

    def slices(self):
        start = 0
        for size, kind in self.blocks:
            yield slice(start, start + int(size)), kind
            start += int(size)


def _check(M, structure: Structure) -> np.ndarray:
    M = np.atleast_2d(np.asarray(M, dtype=complex))
    if M.shape != (structure.n, structure.n):
        raise ValueError(f"M is {M.shape[0]} x {M.shape[1]}; the structure is {structure.n} x "
                         f"{structure.n}")
    return M


def mu_upper_bound(M, structure: Structure) -> tuple:
    """(bound, d, g): AB13MD's mixed upper bound of mu(M) for ``structure`` and its scalings."""
    from slycot import ab13md

    M = _check(M, structure)
    sizes = np.array([int(s) for s, _ in structure.blocks])
    kinds = np.array([1 if k == REAL else 2 for _, k in structure.blocks])
    bound, d, g, _ = ab13md(M, sizes, kinds)
    return float(bound), np.asarray(d, dtype=float), np.asarray(g, dtype=float)


def certificate_margin(M, bound: float, d, g) -> float:
    """The largest eigenvalue of M^H D^2 M + j (G M - M^H G) - bound^2 D^2 (D = diag(d),
    G = diag(g)), relative to bound^2 max(d)^2: <= ~1e-6 when the scalings prove the bound."""
    M = np.asarray(M, dtype=complex)
    D2, G = np.diag(np.asarray(d, float) ** 2), np.diag(np.asarray(g, float))
    H = M.conj().T @ D2 @ M + 1j * (G @ M - M.conj().T @ G) - bound**2 * D2
    H = (H + H.conj().T) / 2
    return float(np.max(np.linalg.eigvalsh(H))) / max(bound**2 * float(np.max(d)) ** 2, 1e-300)


def _blocks_of(x, structure):
    return [x[s] for s, _ in structure.slices()]


def mu_lower_bound(M, structure: Structure, *, iterations: int = 200, tol: float = 1e-10,
                   starts: int = 8, seed: int = 0) -> tuple:
    """(bound, Delta): a perturbation of ``structure`` with det(I - M Delta) = 0 and
    sigma_max(Delta) = 1 / bound (bound 0 and Delta None when none was found): the best of
    ``starts`` power iterations from random vectors (``seed``: the same bound every run).

    The power iteration on the complex blocks (b = M a, z = M^H w; each block's a_i, w_i aligned
    with b_i, z_i at their norms), Delta_i = w_i a_i^H / (|a_i| |w_i|) / beta; a real block's
    phase then projected to the real line and the structure's scale found on it by the
    eigenvalues of M Delta (the largest real, positive one). A mixed structure also tries its
    complex blocks alone (the real ones zero)."""
    M = _check(M, structure)
    rng = np.random.default_rng(seed)
    best = (0.0, None)
    for _ in range(starts):
        found = _power_iteration(M, structure, rng, iterations, tol)
        if found[0] > best[0]:
            best = found
    kinds = {kind for _, kind in structure.blocks}
    if kinds == {REAL, COMPLEX}:
        # The projection to real blocks rarely leaves a real eigenvalue: the complex blocks alone
        # (the real ones at zero, a member of the set) give a bound too.
        idx = np.concatenate([np.arange(s.start, s.stop) for s, kind in structure.slices()
                              if kind == COMPLEX])
        sub = Structure(tuple(b for b in structure.blocks if b[1] == COMPLEX))
        bound, delta = mu_lower_bound(M[np.ix_(idx, idx)], sub, iterations=iterations, tol=tol,
                                      starts=starts, seed=seed)
        if bound > best[0]:
            full = np.zeros((structure.n, structure.n), complex)
            full[np.ix_(idx, idx)] = delta
            best = (bound, full)
    return best


def _power_iteration(M, structure, rng, iterations, tol):
    n = structure.n
    a = rng.standard_normal(n) + 1j * rng.standard_normal(n)
    w = rng.standard_normal(n) + 1j * rng.standard_normal(n)
    beta = 0.0
    for _ in range(iterations):
        b = M @ a
        beta_new = np.linalg.norm(b)
        if beta_new == 0:
            return 0.0, None
        b /= beta_new
        z = M.conj().T @ w
        z /= max(np.linalg.norm(z), 1e-300)
        a_new, w_new = np.empty(n, complex), np.empty(n, complex)
        for (s, _), bi, zi in zip(structure.slices(), _blocks_of(b, structure),
                                  _blocks_of(z, structure), strict=True):
            nb, nz = np.linalg.norm(bi), np.linalg.norm(zi)
            a_new[s] = zi * (nb / max(nz, 1e-300))
            w_new[s] = bi * (nz / max(nb, 1e-300))
        a, w = a_new / np.linalg.norm(a_new), w_new / np.linalg.norm(w_new)
        if abs(beta_new - beta) < tol * max(beta_new, 1.0):
            beta = beta_new
            break
        beta = beta_new
    # The perturbation's shape, one unit-norm block each (the real ones made real), then scaled.
    b = M @ a
    shape = np.zeros((n, n), complex)
    for (s, kind), bi, ai in zip(structure.slices(), _blocks_of(b, structure),
                                 _blocks_of(a, structure), strict=True):
        na, nb = np.linalg.norm(ai), np.linalg.norm(bi)
        if na == 0 or nb == 0:
            continue
        block = np.outer(ai, bi.conj()) / (na * nb)
        if kind == REAL:
            block = np.sign(block.real) if block.real != 0 else np.ones((1, 1))
        shape[s, s] = block
    # det(I - c M shape) = 0 for a real c > 0: 1 / c an eigenvalue of M shape, real and positive.
    eig = np.linalg.eigvals(M @ shape)
    scale = max(np.linalg.norm(M, 2), 1e-300)
    real = eig[(np.abs(eig.imag) <= 1e-9 * scale) & (eig.real > 1e-9 * scale)]
    if not len(real):
        return 0.0, None
    lam = float(np.max(real.real))
    delta = shape / lam
    return float(lam / max(np.linalg.norm(shape, 2), 1e-300)), delta
