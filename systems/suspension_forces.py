"""Strut, tyre and suspension sensor of every corner of a car, as one System on the plant state.

.. pydrake_system::

    name: SuspensionForces
    input_ports:
    - state
    - road_height_m
    - road_height_rate_m_per_s
    output_ports:
    - generalized_force
    - strut_length_m
    - strut_rate_m_per_s
    - strut_force_N
    - damper_force_N
    - tyre_deflection_m
    - tyre_force_N
    - suspension_deflection_m
    - suspension_deflection_rate_m_per_s
    - corner_signals

``state`` is the MultibodyPlant's state [q; v]; the road inputs and every corner output hold one
entry per corner (in :attr:`SuspensionForces_.corners` order); ``generalized_force`` (N or N m per
generalised velocity) goes to the plant's ``applied_generalized_force`` input.
``corner_signals`` holds every corner output in one vector, ``SIGNALS`` order, one row per corner
each (signal-major): what the plants read, split by :func:`split_signals` with native Drake
blocks, because every Python output port costs a callback per step (the named ports are for
direct users of this System).

Why one System and no poses: every corner joint turns about the corner frame's x axis, so each
force point is a closed-form planar function of the joint angles (frame S, all link frames at S in
the design pose): the lower wishbone turns about A, the hub about B on it, the link about G.

* **Strut** (seed Table 3.3): spring k_s (l0 - l) plus the damper (:func:`damper_force`) along E-F,
  E on the lower wishbone, F at the link tip. l depends only on the lower-wishbone and link angles
  (both hinged to the chassis), so by virtual work its generalised forces are f dl/dq on those two
  joints and nothing on the body: exact, with no point Jacobians.
* **Tyre** (seed 3.1.5): vertical k_t delta + c_t d(delta)/dt at the contact point I, one unloaded
  radius below the wheel centre H, delta = z_road - (z_H - R), never pulling (lift-off). A vertical
  force at I has no moment about H, so it acts as f dz_H/dq.
* **Sensor** (seed 4.2): suspension deflection z_cm - z_H, the sprung mass's reference point on the
  chassis minus the wheel centre, vertical.

z_H needs the chassis placement: on a vertical slider (quarter car: z = q_heave + z_S) or welded to
the full car's body on its heave / pitch / roll chain (``gt_body.sdf``: X_WB = Tz(h + q_z) Ry(theta)
Rx(phi), then X_BS = [x, y, -h] turned by 180 deg about z on the right). ``tests`` check every
output against Drake's own kinematics and Jacobians. Double and AutoDiffXd.
"""

from __future__ import annotations

import dataclasses as dc
import math

import numpy as np
import pydrake.math
from pydrake.systems.framework import LeafSystem_
from pydrake.systems.primitives import Demultiplexer
from pydrake.systems.scalar_conversion import TemplateSystem
from savgs_drake.systems._scalar import SCALARS, cached_part, declare_cached

from savgs_drake.params import Corner, Damper

DAMPER_MODELS = ("linear", "nonlinear")
SIGNALS = ("strut_length_m", "strut_rate_m_per_s", "strut_force_N", "damper_force_N",
           "tyre_deflection_m", "tyre_force_N", "suspension_deflection_m",
           "suspension_deflection_rate_m_per_s")
"""The corner outputs, in port (and ``corner_signals`` block) order."""


def damper_force(T, params: Damper, rate, model: str):
    """Damper force along the strut (positive pushes E and F apart) for extension rate ``rate``.

    ``linear``: -c v. ``nonlinear``: the digressive curve of :class:`savgs_drake.params.Damper`,
    -c0 ((1 - r) v_k tanh(v / v_k) + r v) with c0 = c / 0.41. ``rate`` may be a numpy array
    (double) for curve studies.
    """
    if model == "linear":
        return -params.linear_Ns_per_m * rate
    vk = params.knee_speed_m_per_s
    r = params.high_speed_slope_ratio
    c0 = params.c0_Ns_per_m
    if isinstance(rate, np.ndarray):
        return -c0 * ((1 - r) * vk * np.tanh(rate / vk) + r * rate)
    tanh = math.tanh if T is float else pydrake.math.tanh
    return -c0 * ((1 - r) * vk * tanh(rate / vk) + r * rate)


@dc.dataclass(frozen=True)
class Mount:
    """Where a corner's chassis frame S sits: on a vertical slider (``pitch_q`` is None) or on the
    full car's body (S at ``p_BS`` = (x, y, -h) in the body frame, ``mirror`` -1 on the right)."""

    heave_q: int
    heave_v: int
    pitch_q: int | None = None
    pitch_v: int | None = None
    roll_q: int | None = None
    roll_v: int | None = None
    p_BS: tuple = (0.0, 0.0, 0.0)
    mirror: float = 1.0
    body_height_m: float = 0.0
    """Height of the body frame above the ground in the design pose (q = 0)."""


@dc.dataclass(frozen=True)
class CornerLinkage:
    """One corner: its parameters, geometry (frame S, [y, z]) and state indices."""

    params: Corner
    mount: Mount
    A: tuple
    B: tuple
    E: tuple
    G: tuple
    H: tuple
    F0: tuple
    cm: tuple
    free_length_m: float
    damper_model: str
    q: tuple
    """Position indices of (lower_wishbone_pivot, lower_ball_joint, single_link_pivot)."""
    v: tuple
    """Velocity indices of the same joints."""

    def __post_init__(self):
        if self.damper_model not in DAMPER_MODELS:
            raise ValueError(f"damper_model = {self.damper_model!r} is not one of "
                             f"{list(DAMPER_MODELS)}")
        if self.mount.pitch_q is None and self.mount.roll_q is not None:
            raise ValueError("a mount has both pitch and roll joints or neither")


@TemplateSystem.define("SuspensionForces_", T_list=SCALARS)
def SuspensionForces_(T):
    class Impl(LeafSystem_[T]):
        def _construct(self, corners, num_positions, num_velocities, converter=None):
            LeafSystem_[T].__init__(self, converter)
            self._args = (tuple(corners), int(num_positions), int(num_velocities))
            self.corners = self._args[0]
            if len({(c.mount.pitch_q, c.mount.roll_q) for c in self.corners}) != 1:
                raise ValueError("every corner must sit on the same mount (one car body)")
            self._nq, self._nv = self._args[1], self._args[2]
            self._m = math if T is float else pydrake.math
            self._zero = 0.0 if T is float else T(0.0)
            n = len(self.corners)
            # The ports are kept: get_input_port costs more than the Eval, every step.
            self._inputs = (self.DeclareVectorInputPort("state", self._nq + self._nv),
                            self.DeclareVectorInputPort("road_height_m", n),
                            self.DeclareVectorInputPort("road_height_rate_m_per_s", n))
            self._k = [self._constants(c) for c in self.corners]
            self._cache = declare_cached(self, "corner forces", self._calc_all)
            self.DeclareVectorOutputPort("generalized_force", self._nv, cached_part(self._cache, 0))
            for k, name in enumerate(SIGNALS):
                self.DeclareVectorOutputPort(name, n, cached_part(self._cache, 1, k))
            self.DeclareVectorOutputPort("corner_signals", len(SIGNALS) * n,
                                         cached_part(self._cache, 2))

        def _construct_copy(self, other, converter=None):
            Impl._construct(self, *other._args, converter=converter)

        # -- kinematics ----------------------------------------------------------------------
        @staticmethod
        def _constants(c: CornerLinkage):
            """One corner's numbers for :meth:`_corner`, flat (the per-step code unpacks them)."""
            A, B, H, G, p = c.A, c.B, c.H, c.G, c.params
            mt = c.mount
            return (*c.q, *c.v, A[0], A[1], c.E[0] - A[0], c.E[1] - A[1], B[0] - A[0], B[1] - A[1],
                    H[0] - B[0], H[1] - B[1], c.F0[0] - G[0], c.F0[1] - G[1], G[0], G[1],
                    p.spring_stiffness_N_per_m, c.free_length_m, p.damper, c.damper_model,
                    p.tyre.radius_m, p.tyre.stiffness_N_per_m, p.tyre.damping_Ns_per_m, *c.cm,
                    mt.heave_q, mt.heave_v, mt.pitch_v, mt.roll_v, *mt.p_BS, mt.mirror,
                    mt.body_height_m)

        def _corner(self, k, x, body, z_road, zd_road, Q):
            """Corner ``k``'s outputs; adds its generalised forces to ``Q``. ``x`` is the state as a
            list, ``body`` the mount's (cos, sin) of pitch and roll (None on a slider)."""
            m = self._m
            nq = self._nq
            (i_lw, i_bj, i_sl, v_lw, v_bj, v_sl, Ay, Az, ey, ez, by, bz, hy, hz, fy, fz, Gy, Gz,
             k_spring, free_length, damper, damper_model, radius, k_tyre, c_tyre, cm_y, cm_z,
             heave_q, heave_v, pitch_v, roll_v, px, p_y, p_z, m_y, body_height) = self._k[k]
            q_lw, q_bj, q_sl = x[i_lw], x[i_bj], x[i_sl]
            w_lw, w_bj, w_sl = x[nq + v_lw], x[nq + v_bj], x[nq + v_sl]
            # Lower wishbone about A, hub about B on it, link about G (frame S, planar [y, z]).
            c1, s1 = m.cos(q_lw), m.sin(q_lw)
            c2, s2 = m.cos(q_lw + q_bj), m.sin(q_lw + q_bj)
            c3, s3 = m.cos(q_sl), m.sin(q_sl)
            e_y, e_z = c1 * ey - s1 * ez, s1 * ey + c1 * ez  # E - A, turned
            b_y, b_z = c1 * by - s1 * bz, s1 * by + c1 * bz  # B - A, turned
            h_y, h_z = c2 * hy - s2 * hz, s2 * hy + c2 * hz  # H - B, turned
            f_y, f_z = c3 * fy - s3 * fz, s3 * fy + c3 * fz  # F - G, turned
            # Strut E-F: length and its gradient on the two joints it spans (d/dq R v = (-v_z, v_y)).
            dy = Gy + f_y - Ay - e_y
            dz = Gz + f_z - Az - e_z
            length = m.sqrt(dy * dy + dz * dz)
            uy, uz = dy / length, dz / length
            dl_dlw = uy * e_z - uz * e_y
            dl_dsl = -uy * f_z + uz * f_y
            rate = dl_dlw * w_lw + dl_dsl * w_sl
            f_damper = damper_force(T, damper, rate, damper_model)
            f_strut = k_spring * (free_length - length) + f_damper
            Q[v_lw] += f_strut * dl_dlw
            Q[v_sl] += f_strut * dl_dsl
            # Wheel centre H in S and its gradient on the wishbone and hub angles.
            Hy, Hz = Ay + b_y + h_y, Az + b_z + h_z
            dHy_lw, dHz_lw = -b_z - h_z, b_y + h_y
            dHy_bj, dHz_bj = -h_z, h_y
            if body is None:  # on the slider: world z = heave + z_S
                z_h = x[heave_q] + Hz
                z_cm = x[heave_q] + cm_z
                g_lw, g_bj = dHz_lw, dHz_bj
                zd_h = x[nq + heave_v] + g_lw * w_lw + g_bj * w_bj
                zd_cm = x[nq + heave_v]
                grads = ((heave_v, 1.0), (v_lw, g_lw), (v_bj, g_bj))
            else:  # on the body: z = h + q_z - s_t p_x + c_t (s_p p_y + c_p p_z), p = p_BS + S point
                ct, st, cp, sp = body
                py_h, pz_h = p_y + m_y * Hy, p_z + Hz
                py_c, pz_c = p_y + m_y * cm_y, p_z + cm_z
                base = body_height + x[heave_q] - st * px
                z_h = base + ct * (sp * py_h + cp * pz_h)
                z_cm = base + ct * (sp * py_c + cp * pz_c)
                ky, kz = ct * sp * m_y, ct * cp
                g_p_h = -ct * px - st * (sp * py_h + cp * pz_h)
                g_r_h = ct * (cp * py_h - sp * pz_h)
                g_lw, g_bj = ky * dHy_lw + kz * dHz_lw, ky * dHy_bj + kz * dHz_bj
                w_z, w_p, w_r = x[nq + heave_v], x[nq + pitch_v], x[nq + roll_v]
                zd_h = w_z + g_p_h * w_p + g_r_h * w_r + g_lw * w_lw + g_bj * w_bj
                zd_cm = (w_z + (-ct * px - st * (sp * py_c + cp * pz_c)) * w_p
                         + ct * (cp * py_c - sp * pz_c) * w_r)
                grads = ((heave_v, 1.0), (pitch_v, g_p_h), (roll_v, g_r_h),
                         (v_lw, g_lw), (v_bj, g_bj))
            deflection = z_road - (z_h - radius)
            f_tyre = self._zero
            if deflection > 0.0:
                f = k_tyre * deflection + c_tyre * (zd_road - zd_h)
                if f > 0.0:
                    f_tyre = f
                    for j, g in grads:
                        Q[j] += f * g
            return (length, rate, f_strut, f_damper, deflection, f_tyre, z_cm - z_h,
                    zd_cm - zd_h)

        def _calc_all(self, context):
            x, z, zd = (port.Eval(context).tolist() for port in self._inputs)
            mount = self.corners[0].mount
            body = None
            if mount.pitch_q is not None:
                m = self._m
                theta, phi = x[mount.pitch_q], x[mount.roll_q]
                body = (m.cos(theta), m.sin(theta), m.cos(phi), m.sin(phi))
            Q = [self._zero] * self._nv
            rows = [self._corner(k, x, body, z[k], zd[k], Q) for k in range(len(self.corners))]
            # Every output's vector, built once: the port callbacks only copy.
            signals = np.ascontiguousarray(np.array(rows).T)
            return np.array(Q), signals, signals.reshape(-1)

    return Impl


SuspensionForces = SuspensionForces_[None]


def split_signals(builder, forces) -> dict:
    """``forces``' corner outputs, by ``SIGNALS`` name, as the outputs of one native Drake
    ``Demultiplexer`` of its ``corner_signals`` (one Python callback per step however many are
    read)."""
    n = len(forces.corners)
    split = builder.AddNamedSystem(f"{forces.get_name()}_signals",
                                   Demultiplexer([n] * len(SIGNALS)))
    builder.Connect(forces.GetOutputPort("corner_signals"), split.get_input_port())
    return {name: split.get_output_port(k) for k, name in enumerate(SIGNALS)}
