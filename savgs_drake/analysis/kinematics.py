"""Equivalent suspension properties computed from the Drake plant's kinematics (seed 3.1.9, 6.1.2).

Everything is evaluated on the constraint manifold of the corner with the chassis held still: for a
lower-wishbone angle and a link angle, the hub and upper-wishbone angles follow from closing the loop
at D (Newton on Drake's point positions). Derivatives use Drake's exact kinematic Jacobians and the
implicit-function theorem; only dR_SD/dz_H (a second derivative) is a central difference of exact
first derivatives.

Sign conventions (thesis quantities are positive at the trim):

* jounce x = upward travel of the wheel centre H relative to the chassis (z up, Drake);
* installation ratio R_SD = -dl_SD/dx > 0 (the strut shortens in jounce);
* alpha = (1/R_SD) dl_SD/dtheta_SL > 0: the magnitude of the equivalent actuator's rate per link
  rate. A larger link angle lengthens E-F, stretching the spring at a fixed pose: the equivalent
  actuator (in series with the spring) *retracts*, z_lin rate = -alpha x link rate, the thesis's
  eq. 3.2 with its minus sign (:mod:`savgs_drake.systems.link_conversion`);
* beta(theta) = integral of alpha from 0 to theta: the equivalent actuator displacement (Fig 6.9);
* k_eq = k_s R_SD^2 + F_SD dR_SD/dx, i.e. seed eq. 3.4 with z_H downwards: the second derivative of
  the spring energy along the wheel travel; c_eq = c_s R_SD^2.
"""

import dataclasses as dc
import math

import numpy as np
from pydrake.multibody.tree import JacobianWrtVariable

from savgs_drake.systems.corner_plant import CornerHandles, make_corner_plant


class TrimError(RuntimeError):
    """No kinematic or static solution was found."""


@dc.dataclass
class EquivalentProperties:
    """Equivalent properties of one corner at one link angle (SI)."""

    corner: str
    angle_deg: float
    installation_ratio: float
    alpha_m_per_rad: float
    k_eq_N_per_m: float
    c_eq_Ns_per_m: float
    dR_dx_per_m: float
    spring_force_N: float
    alpha_table: dict
    beta_table: dict

    def as_json(self):
        return {
            "corner": self.corner,
            "angle_deg": self.angle_deg,
            "installation_ratio": self.installation_ratio,
            "alpha_m_per_rad": self.alpha_m_per_rad,
            "k_eq_N_per_m": self.k_eq_N_per_m,
            "c_eq_Ns_per_m": self.c_eq_Ns_per_m,
            "alpha_table": self.alpha_table,
            "beta_table": self.beta_table,
        }


class CornerKinematics:
    """Kinematics of the corner's closed loop, on the plant of a :class:`CornerHandles` (its
    rigid, ball-constrained twin when that plant closes the loop with the C-D bushing)."""

    def __init__(self, handles: CornerHandles):
        if handles.loop_closure != "ball":
            handles = make_corner_plant(handles.params, loop_closure="ball")[1]
        self.h = handles
        self.plant = handles.plant
        self.context = self.plant.CreateDefaultContext()
        self.g = handles.geometry
        self._bodies = {n: self.plant.GetBodyByName(n).body_frame()
                        for n in ("chassis", "lower_wishbone", "upper_wishbone", "hub",
                                  "single_link")}
        qi = handles.q_index
        self.i_lw, self.i_hub = qi["lower_wishbone_pivot"], qi["lower_ball_joint"]
        self.i_uw, self.i_link = qi["upper_wishbone_pivot"], qi["single_link_pivot"]
        self.i_heave = qi["heave"]

    # --- Drake point kinematics -------------------------------------------------------------
    def _set(self, q):
        self.plant.SetPositions(self.context, q)

    def _point(self, body, p):
        W = self.plant.world_frame()
        return self.plant.CalcPointsPositions(self.context, self._bodies[body], p, W)[:, 0]

    def _jac(self, body, p):
        W = self.plant.world_frame()
        return self.plant.CalcJacobianTranslationalVelocity(
            self.context, JacobianWrtVariable.kQDot, self._bodies[body], p, W, W)

    def loop_residual(self, q):
        """Closure error at D (hub minus upper wishbone), y and z components (m)."""
        self._set(q)
        return (self._point("hub", self.g.D) - self._point("upper_wishbone", self.g.D))[1:]

    def close_loop(self, q, tol=1e-12, max_iter=30):
        """Solve the hub and upper-wishbone angles so the loop closes; other entries kept."""
        q = np.array(q, dtype=float)
        dep = [self.i_hub, self.i_uw]
        for _ in range(max_iter):
            r = self.loop_residual(q)
            if np.linalg.norm(r) < tol:
                return q
            J = (self._jac("hub", self.g.D) - self._jac("upper_wishbone", self.g.D))[1:, dep]
            q[dep] -= np.linalg.solve(J, r)
        raise TrimError(f"loop closure at D did not converge (residual {np.linalg.norm(r):.3g} m)")

    def configuration(self, lw_angle_rad=0.0, link_angle_rad=None, heave_m=0.0):
        """A closed-loop configuration q for the given lower-wishbone and link angles."""
        if link_angle_rad is None:
            link_angle_rad = math.radians(self.h.params.link.trim_angle_deg)
        q = np.zeros(self.plant.num_positions())
        q[self.i_heave] = heave_m
        q[self.i_lw] = lw_angle_rad
        q[self.i_link] = link_angle_rad
        return self.close_loop(q)

    def strut_length(self, q):
        self._set(q)
        return float(np.linalg.norm(self._point("single_link", self.g.F0)
                                    - self._point("lower_wishbone", self.g.E)))

    def wheel_centre(self, q):
        self._set(q)
        return self._point("hub", self.g.H)

    def points(self, q):
        """World [y, z] of every named point (A..I, F) in configuration ``q``."""
        self._set(q)
        g = self.g
        where = {"A": ("chassis", g.A), "C": ("chassis", g.C), "G": ("chassis", g.G),
                 "B": ("hub", g.B), "D": ("hub", g.D), "H": ("hub", g.H), "I": ("hub", g.I),
                 "E": ("lower_wishbone", g.E), "F": ("single_link", g.F0)}
        return {name: self._point(body, p)[1:] for name, (body, p) in where.items()}

    def first_derivatives(self, q):
        """d l_SD/d theta_LW, d z_H/d theta_LW (rel. chassis) and d l_SD/d theta_SL on the manifold."""
        self._set(q)
        E = self._point("lower_wishbone", self.g.E)
        F = self._point("single_link", self.g.F0)
        u = (F - E) / np.linalg.norm(F - E)
        dl_dq = u @ (self._jac("single_link", self.g.F0) - self._jac("lower_wishbone", self.g.E))
        dzH_dq = self._jac("hub", self.g.H)[2] - self._jac("chassis", self.g.H)[2]
        Gq = (self._jac("hub", self.g.D) - self._jac("upper_wishbone", self.g.D))[1:]
        dep = [self.i_hub, self.i_uw]
        ddep_dlw = -np.linalg.solve(Gq[:, dep], Gq[:, self.i_lw])
        dl_dlw = dl_dq[self.i_lw] + dl_dq[dep] @ ddep_dlw
        dz_dlw = dzH_dq[self.i_lw] + dzH_dq[dep] @ ddep_dlw
        return dl_dlw, dz_dlw, dl_dq[self.i_link]

    def installation_ratio(self, q):
        dl_dlw, dz_dlw, _ = self.first_derivatives(q)
        return -dl_dlw / dz_dlw

    def alpha(self, q):
        dl_dlw, dz_dlw, dl_dlink = self.first_derivatives(q)
        return dl_dlink / (-dl_dlw / dz_dlw)


def equivalent_properties(handles: CornerHandles, angle_deg: float = 90.0, *,
                          table_step_deg: float = 5.0) -> EquivalentProperties:
    """R_SD, alpha, k_eq, c_eq at ``angle_deg`` (design wishbone pose) and the alpha/beta tables."""
    if not (0.0 <= angle_deg <= 180.0):
        raise ValueError(f"angle_deg = {angle_deg!r} is outside the allowed range [0, 180]")
    kin = CornerKinematics(handles)
    p = handles.params
    theta = math.radians(angle_deg)
    q = kin.configuration(0.0, theta)
    dl_dlw, dz_dlw, _ = kin.first_derivatives(q)
    R = -dl_dlw / dz_dlw
    # dR/dx by central differences in wheel travel (x = z_H relative to the chassis).
    dth = 1e-4
    qp, qm = kin.configuration(dth, theta), kin.configuration(-dth, theta)
    xp, xm = kin.wheel_centre(qp)[2], kin.wheel_centre(qm)[2]
    dR_dx = (kin.installation_ratio(qp) - kin.installation_ratio(qm)) / (xp - xm)
    spring_force = p.spring_stiffness_N_per_m * (handles.spring_free_length_m
                                                 - kin.strut_length(q))
    k_eq = p.spring_stiffness_N_per_m * R**2 + spring_force * dR_dx
    c_eq = p.damper.linear_Ns_per_m * R**2
    angles = np.arange(0.0, 180.0 + 1e-9, table_step_deg)
    alphas = np.array([kin.alpha(kin.configuration(0.0, math.radians(a))) for a in angles])
    beta = np.concatenate([[0.0], np.cumsum(0.5 * (alphas[1:] + alphas[:-1])
                                            * np.diff(np.radians(angles)))])
    return EquivalentProperties(
        corner=p.name, angle_deg=float(angle_deg), installation_ratio=float(R),
        alpha_m_per_rad=float(kin.alpha(q)), k_eq_N_per_m=float(k_eq), c_eq_Ns_per_m=float(c_eq),
        dR_dx_per_m=float(dR_dx), spring_force_N=float(spring_force),
        alpha_table={"angle_deg": angles.tolist(), "alpha_m_per_rad": alphas.tolist()},
        beta_table={"angle_deg": angles.tolist(), "beta_m": beta.tolist()},
    )
