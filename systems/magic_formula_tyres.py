"""The vehicle's four tyres: Magic Formula forces at the contact points, with relaxation.

.. pydrake_system::

    name: MagicFormulaTyres
    input_ports:
    - body_poses                   (the MultibodyPlant's, abstract)
    - body_spatial_velocities      (the MultibodyPlant's, abstract)
    - tyre_force_N                 (4: the vertical load, from SuspensionForces)
    - tyre_deflection_m            (4)
    - wheel_torque_Nm              (4: drive and brake about each axle, from VehicleLoads)
    output_ports:
    - spatial_forces               (to the plant's applied_spatial_force input, abstract)
    - tyre_longitudinal_force_N, tyre_lateral_force_N, longitudinal_slip, slip_angle_rad (4 each)
    - tyre_signals                 (the four above in one vector, signal-major, SIGNALS order)

One entry per tyre in the vehicle's corner order. Discrete state (one step h): each tyre's
relaxed longitudinal slip kappa' and the tangent of its relaxed slip angle, tan(alpha').

**Kinematics** (every wheel from Drake's poses and velocities, so steer, camber and the body's
6 DOF are exact): the contact point I is the loaded radius R - delta below the wheel centre H
(the road's normal taken vertical), the wheel's heading x_w the horizontal direction normal to
its axle, y_w to its left. The contact centre moves with the wheel carrier (knuckle or hub, not
the spinning wheel): V_c = v_carrier(I). The wheel's spin Omega is its angular velocity about
the axle relative to the carrier; the rolling radius is R_e = R - loss x delta.

**Slips, relaxed** (first-order relaxation lengths, Pacejka 2012 sect. 7.2; MF 6.1's sigma =
slip stiffness / carcass stiffness at the load): sigma_k kappa'' + |V_cx| kappa' = -V_sx with
V_sx = V_cx - Omega R_e, and sigma_a tan(alpha')' + |V_cx| tan(alpha') = V_cy (ISO: alpha > 0
with the contact centre moving left; the force then points right, Kya < 0). Each is integrated
exactly over the step for its inputs held (well-posed at any speed). kappa' is advanced with the
wheel speed the plant will reach at the end of the step (its spin equation with this step's
torques): the wheel-and-tyre mode (about 34 Hz, damped by |V_cx| / sigma_k only) is then
integrated symplectically, stable at any speed, where the explicit coupling diverges below
about 11 m/s at a 1 ms step.

**Forces** (:func:`magic_formula`): Pacejka 2012 sect. 4.3.2, eqs. (4.E9)-(4.E30) pure slip and
(4.E50)-(4.E67) combined slip, at zero inclination and the nominal pressure, every scaling factor
1, and the rolling-resistance moment's speed terms (the paper's (50) without the force and
pressure terms). Left out: camber (the wheel's inclination; the planar corner changes it with
travel), the aligning moment and overturning moment, turn slip, the low-speed (VXLOW) terms. The
force acts at I on the wheel body; Drake's J^T F carries it through the steer and spin joints,
the linkage and the body (so roll centres, anti-geometry and jacking emerge from the hardpoints).
The vertical load is SuspensionForces' (the same point-contact tyre as the ride model).
Double and AutoDiffXd.
"""

from __future__ import annotations

import dataclasses as dc
import math

import numpy as np
import pydrake.math
from pydrake.common.value import AbstractValue
from pydrake.math import RigidTransform_
from pydrake.multibody.math import SpatialForce_, SpatialVelocity_
from pydrake.multibody.plant import ExternallyAppliedSpatialForce_
from pydrake.multibody.tree import BodyIndex
from pydrake.systems.framework import BasicVector_, LeafSystem_
from pydrake.systems.scalar_conversion import TemplateSystem
from savgs_drake.systems._scalar import SCALARS, cached_part, declare_cached

from savgs_drake.params import MagicFormulaTyre

SIGNALS = ("tyre_longitudinal_force_N", "tyre_lateral_force_N", "longitudinal_slip",
           "slip_angle_rad")
LOW_SPEED_M_PER_S = 1.0
"""VXLOW of the data set: below it the curves' offsets fade with the speed (a tyre at rest pushes
nothing), as MF-Tyre's low-speed mode does."""
ROLLING_SPEED_KNEE_M_PER_S = 0.1
"""The rolling-resistance moment is x tanh(V_cx / this): it opposes the rolling and vanishes at
rest (ours: the formula's sign(V) smoothed)."""
MIN_LOAD_FRACTION = 0.05
"""The relaxation lengths are evaluated at no less than this x the nominal load (a lifted tyre's
sigma would be 0)."""


class _Ops:
    """The elementary functions for float (``math``), numpy arrays or AutoDiffXd."""

    def __init__(self, module):
        self.sin, self.cos, self.exp, self.tanh = module.sin, module.cos, module.exp, module.tanh
        self.atan = getattr(module, "atan", None) or module.arctan
        self.sign = (np.sign if module is np
                     else (lambda x: 1.0 if x >= 0 else -1.0))


FLOAT_OPS, NUMPY_OPS, AUTODIFF_OPS = _Ops(math), _Ops(np), _Ops(pydrake.math)


def _mf(B, C, D, E, x, o):
    """The Magic Formula's sine form, D sin(C atan(B x - E (B x - atan(B x))))."""
    Bx = B * x
    return D * o.sin(C * o.atan(Bx - E * (Bx - o.atan(Bx))))


def slip_stiffness(p: MagicFormulaTyre, fz, o=FLOAT_OPS):
    """(K_xk, K_ya): the longitudinal slip stiffness (N per unit slip, (4.E15)) and the cornering
    stiffness (N/rad, (4.E25), negative in the ISO convention) at load ``fz``."""
    dfz = (fz - p.nominal_load_N) / p.nominal_load_N
    kxk = fz * (p.pkx1 + p.pkx2 * dfz) * o.exp(p.pkx3 * dfz)
    kya = p.pky1 * p.nominal_load_N * o.sin(p.pky4 * o.atan(fz / (p.pky2 * p.nominal_load_N)))
    return kxk, kya


def relaxation_lengths(p: MagicFormulaTyre, fz, o=FLOAT_OPS):
    """(sigma_kappa, sigma_alpha), m: the slip stiffnesses over the carcass's stiffnesses at the
    load (MF 6.1, the [STRUCTURAL] coefficients at the nominal pressure)."""
    dfz = (fz - p.nominal_load_N) / p.nominal_load_N
    kxk, kya = slip_stiffness(p, fz, o)
    cx = p.longitudinal_stiffness_N_per_m * (1 + p.pcfx1 * dfz)
    cy = p.lateral_stiffness_N_per_m * (1 + p.pcfy1 * dfz)
    return kxk / cx, -kya / cy


def magic_formula(p: MagicFormulaTyre, fz, kappa, tan_alpha, o=FLOAT_OPS, friction=1.0,
                  shifts=1.0):
    """(F_x, F_y), N, of one tyre (or arrays of them, with ``NUMPY_OPS``) at vertical load ``fz``
    (> 0), longitudinal slip ``kappa`` and slip-angle tangent ``tan_alpha``, combined slip.
    ``friction`` scales both friction coefficients (lambda_mux = lambda_muy); ``shifts`` the
    curves' offsets S_Hx, S_Vx, S_Hy, S_Vy (the tyre's forces at zero slip: conicity and ply
    steer; 1 as measured, faded at a standstill by the System)."""
    fz0 = p.nominal_load_N
    dfz = (fz - fz0) / fz0
    kxk, kya = slip_stiffness(p, fz, o)
    # Pure longitudinal slip (4.E9-4.E18)
    shx = (p.phx1 + p.phx2 * dfz) * shifts
    kx = kappa + shx
    mux = (p.pdx1 + p.pdx2 * dfz) * friction
    dx = mux * fz
    ex = (p.pex1 + p.pex2 * dfz + p.pex3 * dfz * dfz) * (1 - p.pex4 * o.sign(kx))
    bx = kxk / (p.pcx1 * dx)
    fx0 = _mf(bx, p.pcx1, dx, ex, kx, o) + fz * (p.pvx1 + p.pvx2 * dfz) * friction * shifts
    # Pure lateral slip (4.E19-4.E30)
    shy = (p.phy1 + p.phy2 * dfz) * shifts
    ay = tan_alpha + shy
    muy = (p.pdy1 + p.pdy2 * dfz) * friction
    dy = muy * fz
    ey = (p.pey1 + p.pey2 * dfz) * (1 - p.pey3 * o.sign(ay))
    by = kya / (p.pcy1 * dy)
    fy0 = _mf(by, p.pcy1, dy, ey, ay, o) + fz * (p.pvy1 + p.pvy2 * dfz) * friction * shifts
    # Combined slip (4.E50-4.E67): weighting functions G, and the kappa-induced side force.
    bxa = p.rbx1 * o.cos(o.atan(p.rbx2 * kappa))
    exa = p.rex1 + p.rex2 * dfz
    gxa = (_mf(bxa, p.rcx1, 1.0, exa, tan_alpha + p.rhx1, _Cos(o))
           / _mf(bxa, p.rcx1, 1.0, exa, p.rhx1, _Cos(o)))
    byk = p.rby1 * o.cos(o.atan(p.rby2 * (tan_alpha - p.rby3)))
    eyk = p.rey1 + p.rey2 * dfz
    shyk = p.rhy1 + p.rhy2 * dfz
    gyk = _mf(byk, p.rcy1, 1.0, eyk, kappa + shyk, _Cos(o)) / _mf(byk, p.rcy1, 1.0, eyk, shyk, _Cos(o))
    dvyk = muy * fz * (p.rvy1 + p.rvy2 * dfz) * o.cos(o.atan(p.rvy4 * tan_alpha))
    svyk = dvyk * o.sin(p.rvy5 * o.atan(p.rvy6 * kappa))
    return gxa * fx0, gyk * fy0 + svyk


class _Cos:
    """``o`` with the sine form's sine swapped for a cosine (the combined-slip weights' form)."""

    def __init__(self, o):
        self.sin, self.atan = o.cos, o.atan


def rolling_resistance_moment(p: MagicFormulaTyre, fz, speed_m_per_s, radius_m, o=FLOAT_OPS):
    """The rolling-resistance moment about the axle, N m, signed with the rolling (it opposes a
    forward-rolling wheel when positive): R Fz (qsy1 + qsy3 |V / V0| + qsy4 (V / V0)^4), the
    Pacejka-Besselink form at no longitudinal force, x tanh(V / ROLLING_SPEED_KNEE_M_PER_S)."""
    v = speed_m_per_s / p.reference_speed_m_per_s
    v_abs = v if v >= 0 else -v
    size = radius_m * fz * (p.qsy1 + p.qsy3 * v_abs + p.qsy4 * v * v * v * v)
    return size * o.tanh(speed_m_per_s / ROLLING_SPEED_KNEE_M_PER_S)


def _phi(a, o):
    """(1 - exp(-a)) / a, 1 at a = 0 (the exact integral's weight)."""
    if a < 1e-8:
        return 1.0 - a / 2
    return (1.0 - o.exp(-a)) / a


@dc.dataclass(frozen=True)
class TyreMount:
    """Where one tyre sits in the plant: the spinning wheel's and its carrier's body indices,
    its side, the wheel's radius and spin inertia, and its rolling-radius loss. The axle is the
    carrier frame's y axis (the corner's outward one)."""

    wheel_body: int
    carrier_body: int
    side: float
    """+1 on the left, -1 on the right: the axle to the vehicle's left is side x the carrier's y,
    and a right-hand tyre is the data set's mirrored (as MF-Tyre's TYRESIDE)."""
    radius_m: float
    spin_inertia_kg_m2: float
    rolling_radius_loss: float


@TemplateSystem.define("MagicFormulaTyres_", T_list=SCALARS)
def MagicFormulaTyres_(T):
    class Impl(LeafSystem_[T]):
        def _construct(self, tyre: MagicFormulaTyre, mounts, time_step_s, friction=1.0,
                       converter=None):
            LeafSystem_[T].__init__(self, converter)
            self._args = (tyre, tuple(mounts), float(time_step_s), float(friction))
            self.tyre, self.mounts, self.h, self.friction = self._args
            n = len(self.mounts)
            self._ops = FLOAT_OPS if T is float else AUTODIFF_OPS
            self._body_indices = [BodyIndex(m.wheel_body) for m in self.mounts]
            self._inputs = (
                self.DeclareAbstractInputPort("body_poses", AbstractValue.Make([RigidTransform_[T]()])),
                self.DeclareAbstractInputPort("body_spatial_velocities",
                                              AbstractValue.Make([SpatialVelocity_[T]()])),
                self.DeclareVectorInputPort("tyre_force_N", n),
                self.DeclareVectorInputPort("tyre_deflection_m", n),
                self.DeclareVectorInputPort("wheel_torque_Nm", n))
            self._state = self.DeclareDiscreteState(BasicVector_[T](np.zeros(2 * n)))
            self.DeclarePeriodicDiscreteUpdateEvent(self.h, 0.0, self._update)
            self._cache = declare_cached(self, "tyre forces", self._calc_all)
            self.DeclareAbstractOutputPort(
                "spatial_forces", lambda: AbstractValue.Make([ExternallyAppliedSpatialForce_[T]()]),
                self._calc_spatial)
            for k, name in enumerate(SIGNALS):
                self.DeclareVectorOutputPort(name, n, cached_part(self._cache, 1, k))
            self.DeclareVectorOutputPort("tyre_signals", len(SIGNALS) * n,
                                         cached_part(self._cache, 2))

        def _construct_copy(self, other, converter=None):
            Impl._construct(self, *other._args, converter=converter)

        def _kinematics(self, context):
            """Per tyre: (wheel's R_WB rows as a list, heading (hx, hy), V_cx, V_cy, Omega, R_e,
            loaded radius, fz, axle in W) from the inputs (plain lists: numpy's small-array calls
            cost more than the arithmetic)."""
            poses, velocities = self._inputs[0].Eval(context), self._inputs[1].Eval(context)
            fz = self._inputs[2].Eval(context)
            delta = self._inputs[3].Eval(context)
            sqrt = math.sqrt if T is float else pydrake.math.sqrt
            rows = []
            for k, m in enumerate(self.mounts):
                X_C = poses[m.carrier_body]
                V_C, V_W = velocities[m.carrier_body], velocities[m.wheel_body]
                R = X_C.rotation().matrix().tolist()
                axle = (R[0][1] * m.side, R[1][1] * m.side, R[2][1] * m.side)
                # Heading: horizontal, normal to the axle (axle x up); left: up x heading.
                hx, hy = axle[1], -axle[0]
                norm = sqrt(hx * hx + hy * hy)
                hx, hy = hx / norm, hy / norm
                d = delta[k] if delta[k] > 0 else 0.0 * delta[k]
                loaded = m.radius_m - d
                H = poses[m.wheel_body].translation().tolist()
                pC = X_C.translation().tolist()
                w = V_C.rotational().tolist()
                v = V_C.translational().tolist()
                # Contact centre I = H - loaded z, moving with the carrier: v + w x (I - p_C).
                rx, ry, rz = H[0] - pC[0], H[1] - pC[1], H[2] - loaded - pC[2]
                vx = v[0] + w[1] * rz - w[2] * ry
                vy = v[1] + w[2] * rx - w[0] * rz
                v_cx = vx * hx + vy * hy
                v_cy = -vx * hy + vy * hx
                ww = V_W.rotational().tolist()
                spin = ((ww[0] - w[0]) * axle[0] + (ww[1] - w[1]) * axle[1]
                        + (ww[2] - w[2]) * axle[2])
                r_e = m.radius_m - m.rolling_radius_loss * d
                R_W = poses[m.wheel_body].rotation().matrix().tolist()
                rows.append((R_W[2], hx, hy, v_cx, v_cy, spin, r_e, loaded, fz[k], axle))
            return rows

        def _forces(self, context, rows):
            """(F_x, F_y, kappa', alpha', My) per tyre from the state and the loads."""
            s = context.get_discrete_state(0).CopyToVector()
            n, o, p = len(self.mounts), self._ops, self.tyre
            out = []
            for k in range(n):
                fz = rows[k][8]
                kappa, tan_a = s[k], s[n + k]
                if fz > 0:
                    speed = rows[k][3] if rows[k][3] >= 0 else -rows[k][3]
                    shifts = speed / LOW_SPEED_M_PER_S if speed < LOW_SPEED_M_PER_S else 1.0
                    side = self.mounts[k].side
                    # A right-hand tyre is the data set's (a left one) mirrored: Fy(a) -> -Fy(-a).
                    fx, fy = magic_formula(p, fz, kappa, side * tan_a, o, self.friction, shifts)
                    fy = side * fy
                    my = rolling_resistance_moment(p, fz, rows[k][3], rows[k][7], o)
                else:
                    fx = fy = my = 0.0 * fz
                out.append((fx, fy, kappa, o.atan(tan_a), my))
            return out

        def _calc_all(self, context):
            rows = self._kinematics(context)
            forces = self._forces(context, rows)
            applied = []
            for index, row, (fx, fy, _, _, my) in zip(self._body_indices, rows, forces, strict=True):
                Rz, hx, hy, loaded, axle = row[0], row[1], row[2], row[7], row[9]
                F = ExternallyAppliedSpatialForce_[T]()
                F.body_index = index
                # I - H = -loaded z_W, in the wheel's frame: -loaded x (row z of R_WB).
                F.p_BoBq_B = np.array([-loaded * Rz[0], -loaded * Rz[1], -loaded * Rz[2]])
                # Rolling resistance opposes the rolling (a forward-rolling wheel spins about
                # +axle).
                F.F_Bq_W = SpatialForce_[T](
                    np.array([-my * axle[0], -my * axle[1], -my * axle[2]]),
                    np.array([fx * hx - fy * hy, fx * hy + fy * hx, 0.0 * fx]))
                applied.append(F)
            signals = np.array([[f[j] for f in forces] for j in range(4)])
            return applied, signals, signals.reshape(-1), rows, forces

        def _update(self, context, discrete_state):
            _, _, _, rows, forces = self._cache.Eval(context)
            n, o, p, h = len(self.mounts), self._ops, self.tyre, self.h
            torque = self._inputs[4].Eval(context)
            s = context.get_discrete_state(0).CopyToVector()
            new = []
            for k, m in enumerate(self.mounts):
                _, _, _, v_cx, v_cy, spin, r_e, loaded, fz, _ = rows[k]
                fx, my = forces[k][0], forces[k][4]
                # The spin the plant reaches at the end of this step (its wheel equation).
                spin_next = spin + h * (torque[k] - loaded * fx - my) / m.spin_inertia_kg_m2
                fz_sigma = fz if fz > MIN_LOAD_FRACTION * p.nominal_load_N else \
                    MIN_LOAD_FRACTION * p.nominal_load_N + 0.0 * fz
                sig_k, sig_a = relaxation_lengths(p, fz_sigma, o)
                speed = v_cx if v_cx >= 0 else -v_cx
                a_k, a_a = speed * h / sig_k, speed * h / sig_a
                v_sx = v_cx - spin_next * r_e
                new.append((s[k] * o.exp(-a_k) - v_sx * h / sig_k * _phi(a_k, o),
                            s[n + k] * o.exp(-a_a) + v_cy * h / sig_a * _phi(a_a, o)))
            discrete_state.set_value(0, np.array([x[0] for x in new] + [x[1] for x in new]))

        def _calc_spatial(self, context, output):
            output.set_value(self._cache.Eval(context)[0])

    return Impl


MagicFormulaTyres = MagicFormulaTyres_[None]
