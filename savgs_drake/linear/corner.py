"""Drake linearisation of a corner at its trim, reduced to a continuous-time model (seed 4.3.1).

1. The corner is built with the ideal link-velocity drive and the linear damper (the thesis's
   synthesis model, seed 4.2 (a)), wrapped in a harness that multiplexes its inputs
   (road height, road height rate, external force, link rate) and outputs, and trimmed.
2. :func:`pydrake.systems.primitives.Linearize` linearises Drake's discrete (SAP) update, at the
   step ``LINEARISATION_TIME_STEP_S``.
3. The discrete model is split by an ordered Schur decomposition into slow modes (equivalent
   continuous frequency below ``cutoff_hz``, 100 Hz by default) and fast ones (SAP loop-constraint
   compliance, the velocity servo); the fast part is residualised (its static gain stays in D).
4. The slow part goes to continuous time through the matrix logarithm of the zero-order-hold block
   matrix; road height then becomes a state driven by the road height rate input, and
   the unobservable common-mode integrator (road, body and wheel heaving together) is dropped.
"""

import dataclasses as dc

import control
import numpy as np
import scipy.linalg as sla
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import ConstantVectorSource, Demultiplexer, Linearize, Multiplexer

from savgs_drake.analysis.trim import holding_torque_setter, trim_context
from savgs_drake.analysis.trim import zero_inputs as zero_inputs_of
from savgs_drake.atomic import atomic_save_npz
from savgs_drake.linear import lti
from savgs_drake.params import Corner, load_corner
from savgs_drake.systems.corner_plant import DEFAULT_LOOP_CLOSURE, make_corner_plant

RIGID_LOOP = "ball"
"""The synthesis models linearise the rigid, ball-constrained loop (the mechanism as drawn); the
C-D bushing option of the plant adds hub modes near 92-100 Hz and moves the others by < 0.1 %
(:mod:`savgs_drake.systems.corner_plant`)."""

CORNER_INPUTS = ["road_height_m", "road_height_rate_m_per_s", "external_force_N",
                 "link_rate_rad_per_s"]
INPUT_NAMES = ["road_height_rate_m_per_s", "external_force_N", "link_rate_rad_per_s"]
LINEARISATION_TIME_STEP_S = 2.5e-4
"""Plant step used for linearisation. The simulation step (1 ms) moves the invariant-point notch of
the discrete model by ~1.3 dB against any continuous model (sampling, not reduction, error); at
0.25 ms the reduced model matches the discrete linearisation within 0.5 dB up to 30 Hz."""
OUTPUT_NAMES = ["tyre_deflection_m", "sprung_acceleration_m_per_s2", "suspension_deflection_m",
                "link_angle_rad", "tyre_force_N", "strut_force_N"]


@dc.dataclass
class LinearCorner:
    """Continuous-time LTI model of a corner at a trim, with named inputs and outputs (SI)."""

    corner: str
    angle_deg: float
    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    D: np.ndarray
    inputs: list
    outputs: list
    discrete: tuple = dc.field(repr=False)
    """(Ad, Bd, Cd, Dd, h): Drake's full discrete linearisation; its inputs are road height,
    road height rate, external force and link rate (``CORNER_INPUTS``), outputs the same."""
    cutoff_hz: float = 100.0
    n_roads: int = 1
    """Number of road inputs (1 corner, 4 full car): the discrete model's first 2 n_roads inputs are
    road heights then road height rates."""

    @property
    def n_states(self):
        return self.A.shape[0]

    def ss(self):
        """A python-control StateSpace with the input/output names."""
        return control.ss(self.A, self.B, self.C, self.D, inputs=self.inputs,
                          outputs=self.outputs)

    def modes(self):
        """Modal frequencies (Hz) and damping ratios, one entry per complex pair or real pole."""
        return lti.modes(self.A)

    def frequency_response(self, f_hz):
        """Complex response G[output, input, frequency] of the continuous model."""
        return lti.frequency_response(self.ss(), f_hz)

    def discrete_frequency_response(self, f_hz):
        """Complex response of the full discrete linearisation at z = exp(j w h), with the same
        inputs as the reduced model: a sampled road of rate zdot_r has height zdot_r / (j w)."""
        Ad, Bd, Cd, Dd, h = self.discrete
        n = Ad.shape[0]
        f_hz = np.asarray(f_hz, dtype=float)
        k = self.n_roads
        out = []
        for f in f_hz:
            z = np.exp(2j * np.pi * f * h)
            G = Cd @ np.linalg.solve(z * np.eye(n) - Ad, Bd) + Dd
            road = G[:, k:2 * k] + G[:, :k] / (2j * np.pi * f)
            out.append(np.column_stack([road, G[:, 2 * k:]]))
        return np.stack(out, axis=-1)

    def as_json(self):
        return {"corner": self.corner, "angle_deg": self.angle_deg, "n_states": self.n_states,
                "inputs": list(self.inputs), "outputs": list(self.outputs),
                "modes": self.modes()}

    def save(self, path):
        """Write A, B, C, D and the names to ``path`` (.npz), atomically."""
        atomic_save_npz(path, A=self.A, B=self.B, C=self.C, D=self.D,
                        inputs=np.array(self.inputs), outputs=np.array(self.outputs),
                        corner=self.corner, angle_deg=self.angle_deg)


def augment_road_integrators(A, B, C, D, n_roads: int = 1):
    """Make road heights states driven by road height rates.

    Input columns of the continuous (A, B, C, D): [z_r (n_roads), zdot_r (n_roads), others...];
    the result's inputs are [zdot_r (n_roads), others...] and its last n_roads states are z_r."""
    n, k = A.shape[0], n_roads
    m = B.shape[1] - k
    Aa = np.zeros((n + k, n + k))
    Aa[:n, :n] = A
    Aa[:n, n:] = B[:, :k]
    Ba = np.zeros((n + k, m))
    Ba[:n] = B[:, k:]
    Ba[n:, :k] = np.eye(k)
    Ca = np.hstack([C, D[:, :k]])
    return Aa, Ba, Ca, D[:, k:].copy()


def drop_unobservable_integrators(A, B, C, D, rel_tol=1e-9):
    """Remove exact integrators (eigenvalue 0) that no output sees, e.g. the common heave of road,
    body and wheel once road height is a state. Raises if such an integrator is observable."""
    scale = max(1.0, np.linalg.norm(A))
    T, Q, k = sla.schur(A, output="real", sort=lambda x: abs(complex(x)) < rel_tol * scale)
    if k == 0:
        return A, B, C, D
    V = Q[:, :k]
    if np.linalg.norm(C @ V) > 1e-6 * np.linalg.norm(C):
        raise ArithmeticError("an observable integrator cannot be dropped")
    Bz = Q.T @ B
    return T[k:, k:], Bz[k:], (C @ Q)[:, k:], D


def reduce_discrete(Ad, Bd, Cd, Dd, h, cutoff_hz=100.0):
    """Keep the modes below ``cutoff_hz`` of a discrete model and return it in continuous time.

    Returns (A, B, C, D, n_fast). Fast modes are residualised (their DC contribution added to D).
    """
    wc = 2 * np.pi * cutoff_hz

    def slow(z):
        z = complex(z)
        return abs(z) > 1e-12 and abs(np.log(z)) / h < wc and not (
            abs(z.imag) < 1e-12 and z.real < 0)

    T, Q, n_slow = sla.schur(Ad, output="real", sort=slow)
    A11, A12, A22 = T[:n_slow, :n_slow], T[:n_slow, n_slow:], T[n_slow:, n_slow:]
    # Decouple: with S = [I X; 0 I] and A11 X - X A22 = -A12, S^-1 T S = diag(A11, A22).
    X = sla.solve_sylvester(A11, -A22, -A12)
    n_fast = len(T) - n_slow
    S = np.eye(len(T))
    S[:n_slow, n_slow:] = X
    S_inv = np.eye(len(T))
    S_inv[:n_slow, n_slow:] = -X
    Bm = S_inv @ Q.T @ Bd
    Cm = Cd @ Q @ S
    B1, B2 = Bm[:n_slow], Bm[n_slow:]
    C1, C2 = Cm[:, :n_slow], Cm[:, n_slow:]
    D = Dd + (C2 @ np.linalg.solve(np.eye(n_fast) - A22, B2) if n_fast else 0.0)
    m = Bd.shape[1]
    M = np.zeros((n_slow + m, n_slow + m))
    M[:n_slow, :n_slow] = A11
    M[:n_slow, n_slow:] = B1
    M[n_slow:, n_slow:] = np.eye(m)
    L = sla.logm(M) / h
    if np.max(np.abs(L.imag)) > 1e-6 * max(1.0, np.max(np.abs(L.real))):
        raise ArithmeticError("the slow discrete modes have no real continuous equivalent")
    L = L.real
    return L[:n_slow, :n_slow], L[:n_slow, n_slow:], C1, D, n_fast


def linearisation_harness(system, input_names, output_names, zero_inputs=()):
    """Wrap ``system`` with one vector input ``u`` (demultiplexed to ``input_names``) and one
    vector output ``y`` (``output_names`` multiplexed); ``zero_inputs`` are held at zero.
    Returns ``(harness, context)`` with ``u`` fixed at zero."""
    builder = DiagramBuilder()
    builder.AddSystem(system)
    demux = builder.AddSystem(Demultiplexer(len(input_names), 1))
    for i, name in enumerate(input_names):
        builder.Connect(demux.get_output_port(i), system.GetInputPort(name))
    for name in zero_inputs:
        zero = builder.AddSystem(ConstantVectorSource([0.0]))
        builder.Connect(zero.get_output_port(), system.GetInputPort(name))
    mux = builder.AddSystem(Multiplexer(len(output_names)))
    for i, name in enumerate(output_names):
        builder.Connect(system.GetOutputPort(name), mux.get_input_port(i))
    builder.ExportInput(demux.get_input_port(), "u")
    builder.ExportOutput(mux.get_output_port(), "y")
    harness = builder.Build()
    context = harness.CreateDefaultContext()
    zero_inputs_of(harness, context)
    return harness, context


def trimmed_harness(params: Corner, angle_deg: float = 90.0, *,
                    time_step_s: float = LINEARISATION_TIME_STEP_S,
                    loop_closure: str = DEFAULT_LOOP_CLOSURE):
    """The velocity-driven corner wrapped with one vector input ``u`` (``CORNER_INPUTS``) and one
    vector output ``y`` (``OUTPUT_NAMES``), its context at the trim, and the corner handles."""
    corner_diagram, handles = make_corner_plant(params, link_drive="velocity",
                                                damper_model="linear", time_step_s=time_step_s,
                                                loop_closure=loop_closure)
    harness, context = linearisation_harness(corner_diagram, CORNER_INPUTS, OUTPUT_NAMES)
    trim_context(harness, context, handles, angle_deg,
                 holding_torque_setter(corner_diagram, handles))
    return harness, context, handles


def linearise(corner: str | Corner = "rear", angle_deg: float = 90.0, *, cutoff_hz: float = 100.0,
              time_step_s: float = LINEARISATION_TIME_STEP_S,
              loop_closure: str = RIGID_LOOP) -> LinearCorner:
    """Linearise the corner about the trim at ``angle_deg``; see the module docstring."""
    params = load_corner(corner) if isinstance(corner, str) else corner
    harness, context, _ = trimmed_harness(params, angle_deg, time_step_s=time_step_s,
                                          loop_closure=loop_closure)
    lin = Linearize(harness, context, equilibrium_check_tolerance=1e-6)
    Ad, Bd, Cd, Dd = lin.A(), lin.B(), lin.C(), lin.D()
    h = time_step_s
    A, B, C, D, _ = reduce_discrete(Ad, Bd, Cd, Dd, h, cutoff_hz)
    A, B, C, D = augment_road_integrators(A, B, C, D)
    A, B, C, D = drop_unobservable_integrators(A, B, C, D)
    return LinearCorner(corner=params.name, angle_deg=float(angle_deg), A=A, B=B, C=C, D=D,
                        inputs=list(INPUT_NAMES),
                        outputs=list(OUTPUT_NAMES), discrete=(Ad, Bd, Cd, Dd, h),
                        cutoff_hz=cutoff_hz)
