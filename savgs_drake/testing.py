"""A pytest plugin for tests of a user's own diagrams: fixtures and assertion helpers.

It ships in the package and pytest loads it by itself once savgs-drake is installed (the entry
point ``savgs_drake`` of the group ``pytest11`` in ``pyproject.toml``); ``-p no:savgs_drake``
turns it off, and ``PYTEST_DISABLE_PLUGIN_AUTOLOAD=1`` needs ``-p savgs_drake`` to turn it on.
Importing it loads no Drake: the fixtures and helpers import what they use when called.

Fixtures (session-scoped; each is a function, so a test asks for what it needs):

* ``savgs_corner(name="rear")``: the packaged corner's parameters (``load_corner``; ``"front"``,
  ``"rear"`` or a YAML path), loaded once per name; each call returns a copy to edit freely.
* ``savgs_full_car_params(front=None, rear=None, **config_kw)``: the simulated car
  ``FullCarParams.load(FullCarConfig(**config_kw), front=..., rear=...)``.
* ``savgs_prepare(car, scheme, **config_kw) -> (config, prepared)``: the config
  (``QuarterCarConfig`` for ``car="quarter"``, ``FullCarConfig`` for ``"full"``, with
  ``scheme`` and ``config_kw``) and what its builder takes (``prepare_quarter_car`` /
  ``prepare_full_car``: parameters, trim, design). Designs come through the content-keyed disk
  cache (``savgs_drake.diagrams.schemes.design_for``), so they are computed once over runs;
  each ``(car, scheme, config)`` is prepared once per session and shared: read it, vary it
  through ``prepared._replace(...)``, do not simulate its trim's context.
* ``savgs_trim(corner="rear", angle_deg=90.0, *, damper_model="linear",
  link_drive="velocity")``: the corner's static equilibrium (``savgs_drake.analysis.trim.trim``),
  once per packaged corner and arguments (shared, like ``savgs_prepare``'s).

Assertion helpers (plain functions; each raises AssertionError saying what is wrong):

* :func:`assert_ports`: a System's exact input/output port names (and sizes), each with its
  unit in its name (:data:`UNIT_SUFFIXES`), as the project's style asks.
* :func:`assert_trim_holds`: a trim's static force balance, its fixed point and its link angle.
* :func:`assert_linearisation_matches_central_differences`: Drake's Taylor linearisation
  (``FirstOrderTaylorApproximation``, on the AutoDiffXd-converted system) against central
  differences of the system's own dynamics and outputs.
* :func:`assert_stable` (a :class:`~savgs_drake.linear.closed_loop.ClosedLoop` or a Drake
  ``LinearSystem``) and :func:`assert_closed_loop_stable` (a scheme's closed loop at its trim):
  every mode decays; the failure lists the least-damped modes.

A user's test file (no conftest needed)::

    from savgs_drake.testing import assert_closed_loop_stable, assert_ports, assert_trim_holds
    from savgs_drake.studies.closed_loop import closed_loop

    def test_my_controller_ports():
        assert_ports(MyController(), inputs={"sprung_acceleration_m_per_s2": 1},
                     outputs=["link_angle_reference_rad"])

    def test_rear_trim(savgs_trim):
        assert_trim_holds(savgs_trim("rear", 60.0), link_angle_deg=60.0)

    def test_my_scheme_is_stable(savgs_prepare):
        config, prepared = savgs_prepare("quarter", "qa-savgs")
        assert_closed_loop_stable("quarter", "qa-savgs", design=prepared.design)
"""

import copy
import math

import numpy as np
import pytest

__all__ = ["UNIT_SUFFIXES", "assert_closed_loop_stable", "assert_linearisation_matches_central_differences",
           "assert_ports", "assert_stable", "assert_trim_holds"]

UNIT_SUFFIXES = (
    "_m", "_m2", "_m3", "_rad", "_deg", "_s", "_Hz", "_kg", "_kg_m2",
    "_N", "_Nm", "_W", "_J", "_A", "_V", "_ohm",
    "_m_per_s", "_m_per_s2", "_rad_per_s", "_rad_per_s2", "_kmh",
    "_N_per_m", "_Ns_per_m", "_Nm_per_rad", "_Nms_per_rad", "_Vs_per_rad",
)
"""The unit suffixes a port name may end in (SI, as the model files' keys: ``_m_per_s2`` is
m/s^2, ``_Nm`` is N m); ``assert_ports(..., extra_units=...)`` adds others."""

PACKAGED_CORNERS = ("front", "rear")
"""Corners the fixtures cache by name (a YAML path may be edited meanwhile: loaded each time)."""


# -- fixtures ----------------------------------------------------------------------------------

@pytest.fixture(scope="session")
def savgs_corner():
    """``savgs_corner(name="rear")``: the corner's :class:`savgs_drake.params.Corner` (a copy)."""
    from savgs_drake.params import load_corner

    loaded = {}

    def get(name="rear"):
        if isinstance(name, str) and name in PACKAGED_CORNERS:
            if name not in loaded:
                loaded[name] = load_corner(name)
            return copy.deepcopy(loaded[name])
        return load_corner(name)

    return get


@pytest.fixture(scope="session")
def savgs_full_car_params():
    """``savgs_full_car_params(front=None, rear=None, **config_kw)``: the simulated car's
    :class:`savgs_drake.diagrams.full_car.FullCarParams` for ``FullCarConfig(**config_kw)``."""
    from savgs_drake.diagrams.full_car import FullCarConfig, FullCarParams

    def get(front=None, rear=None, **config_kw):
        return FullCarParams.load(FullCarConfig(**config_kw), front=front, rear=rear)

    return get


@pytest.fixture(scope="session")
def savgs_prepare():
    """``savgs_prepare(car, scheme, **config_kw) -> (config, prepared)`` (module docstring)."""
    prepared = {}

    def get(car, scheme, **config_kw):
        from savgs_drake.diagrams.full_car import FullCarConfig
        from savgs_drake.diagrams.quarter_car import QuarterCarConfig
        from savgs_drake.studies.designs import prepare_full_car, prepare_quarter_car

        kinds = {"quarter": (QuarterCarConfig, prepare_quarter_car),
                 "full": (FullCarConfig, prepare_full_car)}
        if car not in kinds:
            raise ValueError(f"car = {car!r} is not one of {list(kinds)}")
        make_config, prepare = kinds[car]
        config = make_config(scheme=scheme, **config_kw)
        key = (car, repr(config))
        if key not in prepared:
            prepared[key] = prepare(config)
        return config, prepared[key]

    return get


@pytest.fixture(scope="session")
def savgs_trim():
    """``savgs_trim(corner="rear", angle_deg=90.0, *, damper_model="linear",
    link_drive="velocity")``: the corner's :class:`savgs_drake.analysis.trim.Trim`."""
    trims = {}

    def get(corner="rear", angle_deg=90.0, *, damper_model="linear", link_drive="velocity"):
        from savgs_drake.analysis.trim import trim

        def compute():
            return trim(corner, angle_deg, link_drive=link_drive, damper_model=damper_model)

        if not (isinstance(corner, str) and corner in PACKAGED_CORNERS):
            return compute()
        key = (corner, float(angle_deg), damper_model, link_drive)
        if key not in trims:
            trims[key] = compute()
        return trims[key]

    return get


def pytest_report_header(config):
    from savgs_drake.synthesis.cache import cache_dir

    return f"savgs-drake: designs cached in {cache_dir() / 'designs'}"


# -- ports -------------------------------------------------------------------------------------

def _port_sizes(system, n, get):
    from pydrake.systems.framework import PortDataType

    out = {}
    for i in range(n):
        port = get(i)
        vector = port.get_data_type() == PortDataType.kVectorValued
        out[port.get_name()] = port.size() if vector else None
    return out


def _compare_ports(kind, have: dict, want, problems: list):
    if want is None:
        return
    want_names = list(want)
    missing = [n for n in want_names if n not in have]
    extra = [n for n in have if n not in want_names]
    if missing:
        problems.append(f"{kind} ports missing: {missing}")
    if extra:
        problems.append(f"unexpected {kind} ports: {extra}")
    if isinstance(want, dict):
        for name, size in want.items():
            if name in have and have[name] != size:
                got = "abstract" if have[name] is None else have[name]
                problems.append(f"{kind} port {name!r} has size {got}, expected "
                                f"{'abstract' if size is None else size}")


def assert_ports(system, inputs=None, outputs=None, *, unitless=(), extra_units=()):
    """Assert that ``system`` has exactly the ``inputs`` and ``outputs`` ports and that every port
    name carries its unit.

    ``inputs``, ``outputs``: a dict of name -> size (None for an abstract-valued port) or a list
    of names (sizes not checked); None checks nothing of that side's names. Every port of
    ``system`` (checked or not) must end in one of :data:`UNIT_SUFFIXES` or ``extra_units``,
    unless its name is in ``unitless`` (booleans, poses, whole states, geometry queries). One
    AssertionError lists every problem."""
    suffixes = tuple(UNIT_SUFFIXES) + tuple(extra_units)
    have_in = _port_sizes(system, system.num_input_ports(), system.get_input_port)
    have_out = _port_sizes(system, system.num_output_ports(), system.get_output_port)
    problems = []
    _compare_ports("input", have_in, inputs, problems)
    _compare_ports("output", have_out, outputs, problems)
    for kind, have in (("input", have_in), ("output", have_out)):
        for name in have:
            if name in unitless:
                continue
            if not any(name.endswith(s) and len(name) > len(s) for s in suffixes):
                problems.append(f"{kind} port {name!r} has no unit suffix (one of {list(suffixes)}; "
                                "or pass it in unitless=)")
    if problems:
        raise AssertionError(f"System {system.get_name()!r} ({type(system).__name__}): "
                             + "; ".join(problems)
                             + f". Its inputs: {have_in}; its outputs: {have_out}")


# -- trims -------------------------------------------------------------------------------------

def assert_trim_holds(trim, *, residual_N: float = 1e-6, link_angle_deg: float | None = None,
                      angle_tol_deg: float = 1e-6, acceleration_tol: float = 1e-6):
    """Assert that ``trim`` (a :class:`savgs_drake.analysis.trim.Trim`, corner or full car) is a
    static equilibrium:

    * the tyres carry the supported weight: |sum of tyre forces - weight| <= ``residual_N`` (N);
    * when the trim carries its Diagram (not unpickled): its state is a fixed point of the plant's
      discrete update, re-evaluated here (the velocities after one step, over the step, are
      below ``acceleration_tol``, m/s^2 or rad/s^2), and, if ``link_angle_deg`` is given, every
      link joint in its state is at that angle to ``angle_tol_deg`` (read from the state, not
      from ``trim.angle_deg``). ValueError if ``link_angle_deg`` is asked of an unpickled trim."""
    problems = []
    tyres_N = sum(trim.tyre_force_N.values())
    imbalance_N = abs(tyres_N - trim.supported_weight_N)
    if not imbalance_N <= residual_N:
        problems.append(f"the tyres carry {tyres_N:.9g} N of {trim.supported_weight_N:.9g} N supported: "
                        f"imbalance {imbalance_N:.3g} N > residual_N = {residual_N:g} N "
                        f"(relative {trim.residual:.3g})")
    handles, context = trim.handles, trim.context
    if handles is None or context is None:
        if link_angle_deg is not None:
            raise ValueError(f"trim of {trim.model!r} carries no Diagram (unpickled): its link angle "
                             "cannot be read from its state; pass a trim computed in this process")
    else:
        plant = handles.plant
        ctx = context.Clone()
        pc = plant.GetMyMutableContextFromRoot(ctx)
        plant.SetPositionsAndVelocities(pc, trim.state)
        nq = plant.num_positions()
        accel = plant.EvalUniquePeriodicDiscreteUpdate(pc).value()[nq:] / handles.time_step_s
        worst = float(np.max(np.abs(accel))) if accel.size else 0.0
        if not worst <= acceleration_tol:
            problems.append(f"its state is not a fixed point of the plant's discrete update: one step "
                            f"leaves velocities / step up to {worst:.3g} > acceleration_tol = "
                            f"{acceleration_tol:g}")
        if link_angle_deg is not None:
            links = {j: i for j, i in handles.q_index.items() if j.endswith("single_link_pivot")}
            for joint, i in links.items():
                got = math.degrees(trim.state[i])
                if not abs(got - link_angle_deg) <= angle_tol_deg:
                    problems.append(f"link {joint!r} is at {got:.9g} deg, expected {link_angle_deg:g} "
                                    f"(+- {angle_tol_deg:g})")
    if problems:
        raise AssertionError(f"trim of {trim.model!r} at {trim.angle_deg} deg does not hold: "
                             + "; ".join(problems))


# -- linearisation -----------------------------------------------------------------------------

def _steps(step, x0):
    step = np.broadcast_to(np.asarray(step, dtype=float), x0.shape)
    return step * np.maximum(1.0, np.abs(x0))


def _check_derivatives_present(system, context, in_port, out_port, x0, u0, discrete):
    """AssertionError if an entry of the AutoDiffXd system's update or output carries no
    derivatives at all (a double written into it): Drake 1.51's ``Linearize`` and
    ``FirstOrderTaylorApproximation`` index such an entry's empty gradient and crash the process."""
    from pydrake.autodiffutils import InitializeAutoDiff

    ad = system.ToAutoDiffXd()
    ctx = ad.CreateDefaultContext()
    ctx.SetTimeStateAndParametersFrom(context)
    ad.FixInputPortsFrom(system, context, ctx)
    seeded = InitializeAutoDiff(np.concatenate([x0, u0]))[:, 0]
    if len(x0):
        (ctx.SetDiscreteState if discrete else ctx.SetContinuousState)(seeded[:len(x0)])
    if in_port is not None:
        ad.get_input_port(in_port.get_index()).FixValue(ctx, seeded[len(x0):])
    empty = []
    if len(x0):
        f = (ad.EvalUniquePeriodicDiscreteUpdate(ctx).get_vector() if discrete
             else ad.EvalTimeDerivatives(ctx)).CopyToVector()
        empty += [f"{'x[n+1]' if discrete else 'xdot'}[{i}]" for i, v in enumerate(f)
                  if v.derivatives().size == 0]
    if out_port is not None:
        y = ad.get_output_port(out_port.get_index()).Eval(ctx)
        empty += [f"{out_port.get_name()}[{i}]" for i, v in enumerate(y) if v.derivatives().size == 0]
    if empty:
        raise AssertionError(
            f"System {system.get_name()!r}: on AutoDiffXd, {empty} carry no derivatives (a double "
            "written into an AutoDiffXd vector: a constant, or a value whose gradient was dropped); "
            "Drake's Linearize and FirstOrderTaylorApproximation crash the process on it (Drake "
            "1.51; a ConstantVectorSource exported as the output does it too): give the entry "
            "derivatives (a constant c as 0 * x + c) or linearise another output")


def assert_linearisation_matches_central_differences(
        system, context, *, rtol: float = 1e-5, atol: float = 1e-8, input_port_index=None,
        output_port_index=None, state_step=1e-5, input_step=1e-5):
    """Assert that Drake's linearisation of ``system`` about ``context`` (its A, B, C, D) matches
    central differences of the system's own dynamics and outputs; return the linearisation.

    Drake's side is ``FirstOrderTaylorApproximation`` (``Linearize`` without the equilibrium
    requirement): the AutoDiffXd-converted system's Jacobians. The reference side perturbs a clone
    of ``context`` in double and evaluates the time derivatives (continuous state) or the unique
    periodic discrete update (one discrete group) and the output port, so a scalar conversion that
    drops or changes a derivative shows. Entries must satisfy
    |Drake - central difference| <= ``atol`` + ``rtol`` |central difference|.

    ``input_port_index``, ``output_port_index``: the one input and output linearised (default:
    the first of each, as Drake); other inputs stay as fixed in ``context``. ``state_step``,
    ``input_step``: the perturbations (scalar or one per entry), scaled by max(1, |value|); a
    discrete plant whose solver converges to a tolerance needs steps above it (the SAP corner:
    a link-angle step of 1e-6 rad, or an external-force step of 1e-3 N, leaves its update
    unchanged, so its central difference reads 0; the failure says so). A system that does not
    convert to AutoDiffXd fails (a double-only Python System blocks ``Linearize``)."""
    from pydrake.systems.framework import InputPortSelection, OutputPortSelection
    from pydrake.systems.primitives import FirstOrderTaylorApproximation

    if system.ToAutoDiffXdMaybe() is None:
        raise AssertionError(f"System {system.get_name()!r} ({type(system).__name__}) does not convert "
                             "to AutoDiffXd, so Drake cannot linearise it: make every System in it "
                             "scalar-convertible (TemplateSystem; Drake issue 14978)")
    n_cont = context.num_continuous_states()
    n_groups = context.num_discrete_state_groups()
    if n_cont and n_groups:
        raise ValueError("the system has both continuous and discrete state; Drake linearises one kind")
    if n_groups > 1:
        raise ValueError(f"the system has {n_groups} discrete state groups; Drake linearises one "
                         "(savgs_drake.linear.closed_loop.linearise_diagram differentiates several)")
    in_sel = InputPortSelection.kUseFirstInputIfItExists if input_port_index is None else input_port_index
    out_sel = (OutputPortSelection.kUseFirstOutputIfItExists if output_port_index is None
               else output_port_index)
    in_port = (system.get_input_port(int(input_port_index or 0)) if system.num_input_ports() else None)
    out_port = (system.get_output_port(int(output_port_index or 0)) if system.num_output_ports() else None)
    discrete = n_groups == 1
    if discrete:
        x0 = context.get_discrete_state_vector().CopyToVector()
    else:
        x0 = context.get_continuous_state_vector().CopyToVector()
    u0 = in_port.Eval(context).copy() if in_port is not None else np.zeros(0)
    _check_derivatives_present(system, context, in_port, out_port, x0, u0, discrete)
    lin = FirstOrderTaylorApproximation(system, context, input_port_index=in_sel,
                                        output_port_index=out_sel)

    def evaluate(x, u):
        ctx = context.Clone()
        if discrete:
            ctx.SetDiscreteState(x)
            if in_port is not None:
                in_port.FixValue(ctx, u)
            f = system.EvalUniquePeriodicDiscreteUpdate(ctx).get_vector().CopyToVector()
        else:
            ctx.SetContinuousState(x)
            if in_port is not None:
                in_port.FixValue(ctx, u)
            f = system.EvalTimeDerivatives(ctx).CopyToVector() if len(x) else np.zeros(0)
        y = out_port.Eval(ctx).copy() if out_port is not None else np.zeros(0)
        return f, y

    def central(x_or_u, steps, perturb):
        cols_f, cols_y = [], []
        for k, dk in enumerate(steps):
            e = np.zeros(len(x_or_u))
            e[k] = dk
            fp, yp = perturb(x_or_u + e)
            fm, ym = perturb(x_or_u - e)
            cols_f.append((fp - fm) / (2 * dk))
            cols_y.append((yp - ym) / (2 * dk))
        return cols_f, cols_y

    nf, ny = len(x0), (out_port.size() if out_port is not None else 0)
    cf, cy = central(x0, _steps(state_step, x0), lambda x: evaluate(x, u0))
    A_fd = np.column_stack(cf) if cf else np.zeros((nf, 0))
    C_fd = np.column_stack(cy) if cy else np.zeros((ny, 0))
    cf, cy = central(u0, _steps(input_step, u0), lambda u: evaluate(x0, u))
    B_fd = np.column_stack(cf) if cf else np.zeros((nf, 0))
    D_fd = np.column_stack(cy) if cy else np.zeros((ny, 0))
    problems = []
    for name, drake, fd in (("A", lin.A(), A_fd), ("B", lin.B(), B_fd), ("C", lin.C(), C_fd),
                            ("D", lin.D(), D_fd)):
        drake = np.asarray(drake, dtype=float).reshape(fd.shape)
        bad = np.abs(drake - fd) > atol + rtol * np.abs(fd)
        if bad.any():
            i, j = np.unravel_index(np.argmax(np.where(bad, np.abs(drake - fd), -1.0)), bad.shape)
            problems.append(f"{name}: {int(bad.sum())} of {bad.size} entries differ, worst "
                            f"{name}[{i}, {j}] = {drake[i, j]:.9g} (Drake) vs {fd[i, j]:.9g} "
                            f"(central differences)")
            flat = [int(k) for k in np.flatnonzero(bad.any(axis=0) & ~fd.any(axis=0))]
            if flat:
                step = "state_step" if name in ("A", "C") else "input_step"
                problems.append(f"the central differences of {name}'s column(s) {flat} are exactly 0: "
                                f"a step below a solver's tolerance moves nothing (raise {step})")
    if problems:
        kind = "discrete update" if discrete else "time derivatives"
        raise AssertionError(f"System {system.get_name()!r}: Drake's linearisation does not match central "
                             f"differences of its {kind} and output (rtol {rtol:g}, atol {atol:g}): "
                             + "; ".join(problems))
    return lin


# -- stability ---------------------------------------------------------------------------------

def _as_closed_loop(loop):
    from savgs_drake.linear.closed_loop import ClosedLoop

    if isinstance(loop, ClosedLoop):
        return loop
    if hasattr(loop, "A") and hasattr(loop, "time_period"):  # a Drake LinearSystem / AffineSystem
        name = loop.get_name() or type(loop).__name__
        return ClosedLoop("system", name, float(loop.time_period()), np.asarray(loop.A()))
    raise TypeError(f"loop = {loop!r} is neither a ClosedLoop nor a Drake LinearSystem")


def assert_stable(loop, *, allow_marginal: bool = True, n_modes: int = 5):
    """Assert that every mode of ``loop`` decays; return it.

    ``loop``: a :class:`savgs_drake.linear.closed_loop.ClosedLoop` or a Drake ``LinearSystem`` /
    ``AffineSystem`` (discrete: |z| < 1; continuous, ``time_period() == 0``: Re s < 0).
    ``allow_marginal``: integrators at rest (z = 1 to
    :data:`~savgs_drake.linear.closed_loop.INTEGRATOR_TOLERANCE`, as ``ClosedLoop.stable``) pass;
    False fails them too. The failure names the unstable eigenvalues and the ``n_modes``
    least-damped modes."""
    from savgs_drake.linear import lti

    loop = _as_closed_loop(loop)
    where = f"{loop.car} {loop.scheme!r} loop"
    if loop.time_step_s > 0:
        z = loop.eigenvalues
        marginal = loop.marginal_integrators
        moving = loop.moving_eigenvalues if allow_marginal else z
        unstable = moving[np.abs(moving) >= 1.0]
        modes = loop.modes(n_modes)
        size = f"largest |z| = {loop.max_abs_eigenvalue:.9g}"
    else:
        s = np.linalg.eigvals(loop.A)
        marginal = int(np.sum(np.abs(s) < 1e-9))
        moving = s[np.abs(s) >= 1e-9] if allow_marginal else s
        unstable = moving[moving.real >= 0.0]
        modes = sorted(lti.modes_of(s), key=lambda m: m["damping_ratio"])[:n_modes]
        size = f"largest Re s = {float(np.max(s.real)) if s.size else -np.inf:.6g} 1/s"
    if unstable.size:
        listed = ", ".join(f"{complex(v):.6g}" for v in unstable[:8])
        least = "; ".join(f"{m['frequency_hz']:.4g} Hz, zeta {m['damping_ratio']:.4g}" for m in modes)
        raise AssertionError(
            f"{where} is not stable: {unstable.size} eigenvalue(s) on or outside the stability "
            f"boundary ({listed}; {size}); {marginal} marginal integrator(s) "
            f"({'allowed' if allow_marginal else 'not allowed'}); least-damped modes: {least}")
    return loop


def assert_closed_loop_stable(car: str, scheme: str, *, design=None, damper_model: str = "nonlinear",
                              allow_marginal: bool = True, n_modes: int = 5, **closed_loop_kw):
    """Build ``scheme``'s closed loop on ``car`` at its trim on a flat road, linearised through
    Drake's discrete update (:func:`savgs_drake.studies.closed_loop.closed_loop`; ``design``: the
    scheme's cached design when None; ``closed_loop_kw``: ``trim``, ``payload_kg``,
    ``damper_scale``, ``use_cache``) and :func:`assert_stable` it; return the ClosedLoop."""
    from savgs_drake.studies.closed_loop import closed_loop

    loop = closed_loop(car, scheme, damper_model=damper_model, design=design, **closed_loop_kw)
    return assert_stable(loop, allow_marginal=allow_marginal, n_modes=n_modes)
