"""Linearisation of a whole nonlinear closed loop at its trim (``savgs-drake linearise
--closed-loop``).

The scheme's diagram is built as for a simulation, on a flat road (so the trim is an equilibrium
of the sampled loop: plant, inner loops, H-infinity controller and integrators), put at its trim,
converted to AutoDiffXd as a whole (``ToAutoDiffXd``: every system in it is scalar-convertible) and
differentiated through Drake's own discrete update. The result is the
discrete closed loop at the plant step: stable when every eigenvalue is inside the unit circle.
Modes are reported through s = ln(z) / h, least damped first.
"""

import dataclasses as dc

import numpy as np
from pydrake.autodiffutils import ExtractGradient, ExtractValue, InitializeAutoDiff

from savgs_drake.linear.lti import discrete_modes

N_MODES_REPORTED = 5


INTEGRATOR_TOLERANCE = 1e-9
"""|z - 1| below which a closed-loop eigenvalue is an integrator at rest, not a drift (the slowest
drift measured here, Q1-SAVGS's, is 1e-4 from z = 1)."""


@dc.dataclass
class ClosedLoop:
    car: str
    scheme: str
    time_step_s: float
    A: np.ndarray
    """Discrete closed-loop state matrix (Drake's state order)."""

    @property
    def eigenvalues(self):
        return np.linalg.eigvals(self.A)

    @property
    def max_abs_eigenvalue(self) -> float:
        return float(np.max(np.abs(self.eigenvalues)))

    @property
    def marginal_integrators(self) -> int:
        """Eigenvalues at z = 1 (to ``INTEGRATOR_TOLERANCE``): integrators that nothing drives back,
        which hold their value (e.g. FE-PID-SAVGS's warp combination of the PID increments)."""
        return int(np.sum(np.abs(self.eigenvalues - 1.0) < INTEGRATOR_TOLERANCE))

    @property
    def moving_eigenvalues(self):
        """The eigenvalues without the :attr:`marginal_integrators` (the modes that move)."""
        z = self.eigenvalues
        return z[np.abs(z - 1.0) >= INTEGRATOR_TOLERANCE]

    @property
    def stable(self) -> bool:
        """Every mode decays (|z| < 1), apart from the :attr:`marginal_integrators`."""
        return bool(np.all(np.abs(self.moving_eigenvalues) < 1.0))

    def modes(self, n: int | None = N_MODES_REPORTED):
        """The ``n`` least-damped modes (all when None), least damped first."""
        ms = sorted(discrete_modes(self.A, self.time_step_s), key=lambda m: m["damping_ratio"])
        return ms if n is None else ms[:n]

    def as_json(self):
        return {"car": self.car, "scheme": self.scheme, "n_states": int(self.A.shape[0]),
                "time_step_s": self.time_step_s, "stable": self.stable,
                "marginal_integrators": self.marginal_integrators,
                "max_abs_eigenvalue": self.max_abs_eigenvalue, "modes": self.modes()}


def linearise_diagram(diagram, context, *, tolerance: float = 1e-6):
    """The discrete closed loop x+ = A x of a diagram with no inputs about ``context``, which must
    be a fixed point of its (unique, periodic) discrete update to ``tolerance``: the Jacobian of
    Drake's ``EvalUniquePeriodicDiscreteUpdate`` on the AutoDiffXd-converted diagram (Drake's
    ``Linearize`` takes a single discrete state group only; a closed loop has one per system).
    Returns A over the concatenated discrete state groups."""
    return discrete_linearisation(diagram, context, tolerance=tolerance)[0]


def discrete_linearisation(diagram, context, *, input_port: int | None = None,
                           output_port: int | None = None, tolerance: float = 1e-6):
    """(A, B, C, D) of x+ = A x + B u, y = C x + D u about ``context`` (a fixed point, as for
    :func:`linearise_diagram`), u the diagram's input port ``input_port`` at the value fixed in
    ``context`` and y its output port ``output_port`` (B, C, D empty when None)."""
    ad = diagram.ToAutoDiffXd()
    ctx = ad.CreateDefaultContext()
    ctx.SetTimeStateAndParametersFrom(context)
    groups = context.get_discrete_state()
    sizes = [groups.get_vector(i).size() for i in range(groups.num_groups())]
    x0 = np.concatenate([groups.get_vector(i).CopyToVector() for i in range(len(sizes))])
    u0 = (np.zeros(0) if input_port is None
          else np.asarray(diagram.get_input_port(input_port).Eval(context), dtype=float))
    seeded = InitializeAutoDiff(np.concatenate([x0, u0]))[:, 0]
    mutable = ctx.get_mutable_discrete_state()
    start = 0
    for i, n in enumerate(sizes):
        mutable.get_mutable_vector(i).SetFromVector(seeded[start:start + n])
        start += n
    if input_port is not None:
        ad.get_input_port(input_port).FixValue(ctx, seeded[start:])
    update = ad.EvalUniquePeriodicDiscreteUpdate(ctx)
    nxt = np.concatenate([update.get_vector(i).CopyToVector() for i in range(len(sizes))])
    values = ExtractValue(nxt)[:, 0]
    drift = float(np.max(np.abs(values - x0))) if len(x0) else 0.0
    if drift > tolerance:
        raise ValueError(f"the context is not an equilibrium of the closed loop: the discrete "
                         f"update moves the state by {drift:.3g} (tolerance {tolerance:g})")
    AB = ExtractGradient(nxt).reshape(len(x0), len(x0) + len(u0))
    n = len(x0)
    if output_port is None:
        return AB[:, :n], AB[:, n:], np.zeros((0, n)), np.zeros((0, len(u0)))
    y = ad.get_output_port(output_port).Eval(ctx)
    CD = ExtractGradient(y).reshape(len(y), n + len(u0))
    return AB[:, :n], AB[:, n:], CD[:, :n], CD[:, n:]
