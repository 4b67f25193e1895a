"""The hand-derived full-car linear equivalent model (FECL, seed 3.1.10), from its equations of motion.

Seven degrees of freedom (body heave, pitch, roll; four wheel hops) with, at each corner, the
equivalent spring k_eq and damper c_eq (seed 3.1.9) in series with the equivalent linear actuator
z_lin (z_lin rate = -alpha x link rate: the link retracts it as its angle grows, see
:mod:`savgs_drake.systems.link_conversion`), on a tyre k_t, c_t. States, inputs and outputs in the
thesis's order (seed 3.1.10)::

    x = [z_CM', theta', phi', z_u1..4', dl_s1..4, dl_t1..4, z_lin1..4]          (19)
    u = [z_r1..4', T_p, T_r, z_lin1..4']                                         (10)
    y = [z_lin1..4, dl_t1..4, dl_s1..4', z_CM'', theta'', phi'']                  (15)

in Drake's axes (z up; theta about +y, nose down; phi about +x, left side up; corners 1 FL, 2 FR,
3 RL, 4 RR): the body point above wheel i is z_i = z_CM - x_i theta + y_i phi (x_i = a_f or -a_r,
y_i = +-t/2), dl_si = z_i - z_ui is the suspension extension, dl_ti = z_ri - z_ui the tyre
compression, z_lin the equivalent actuator's extension (pushing body and wheel apart). The thesis
writes the same equations in SAE axes (z down), where its dl_s (= z_u - z_i) is also an extension
and its dl_t (= z_r - z_u) a tyre extension: every sign difference is the axes' (compare
sparsity, not signs). The equations, written once, as the code below:

    f_si  = k_eq (dl_si - z_lini) + c_eq (dl_si' - z_lini')      (pulls body and wheel together)
    m_s z_CM'' = -sum f_si,   I_yy theta'' = sum x_i f_si + T_p,   I_xx phi'' = -sum y_i f_si + T_r
    m_u z_ui'' = f_si + k_t dl_ti + c_t dl_ti'

Every parameter comes from the Drake plant and the YAML (:func:`fecl_parameters`): k_eq, c_eq and
alpha from the kinematics at the 90 deg trim (c_eq = c_s R_SD^2 with the YAML's linear damper,
never Table 3.5's c_s), masses and inertias, axle positions and tracks from ``vehicle_gt.yaml``.
"""

import dataclasses as dc

import control
import numpy as np

from savgs_drake.analysis.kinematics import equivalent_properties
from savgs_drake.atomic import atomic_save_npz
from savgs_drake.linear import lti
from savgs_drake.params import load_corner, load_vehicle
from savgs_drake.systems.corner_plant import make_corner_plant
from savgs_drake.systems.full_car_plant import CORNERS, corner_layout, full_car_corner_params

STATE_NAMES = (["heave_rate_m_per_s", "pitch_rate_rad_per_s", "roll_rate_rad_per_s"]
               + [f"{c}_unsprung_velocity_m_per_s" for c in CORNERS]
               + [f"{c}_suspension_extension_m" for c in CORNERS]
               + [f"{c}_tyre_deflection_m" for c in CORNERS]
               + [f"{c}_z_lin_m" for c in CORNERS])
INPUT_NAMES = ([f"{c}_road_height_rate_m_per_s" for c in CORNERS]
               + ["pitch_torque_Nm", "roll_torque_Nm"]
               + [f"{c}_z_lin_rate_m_per_s" for c in CORNERS])
OUTPUT_NAMES = ([f"{c}_z_lin_m" for c in CORNERS]
                + [f"{c}_tyre_deflection_m" for c in CORNERS]
                + [f"{c}_suspension_extension_rate_m_per_s" for c in CORNERS]
                + ["heave_acceleration_m_per_s2", "pitch_acceleration_rad_per_s2",
                   "roll_acceleration_rad_per_s2"])

THESIS_A_SPARSITY = [
    "**0********0000****", "**0********0000****", "00*********0000****",
    "****000*000*000*000", "***0*000*000*000*00", "***00*000*000*000*0", "***000*000*000*000*",
    "****000000000000000", "***0*00000000000000", "***00*0000000000000", "***000*000000000000",
    "000*000000000000000", "0000*00000000000000", "00000*0000000000000", "000000*000000000000",
    "0000000000000000000", "0000000000000000000", "0000000000000000000", "0000000000000000000",
]
"""The non-zero pattern of A as printed (seed 3.1.10, lines 1258-1277), transcribed row by row.
(The printed B, C, D patterns are garbled in the text; the entry lists that follow them have
typos, which is why the model is derived from the equations of motion.)"""


@dc.dataclass(frozen=True)
class FeclParameters:
    """Every number the FECL uses (SI), named as the thesis names them."""

    ms: float
    Ixx: float
    Iyy: float
    a_f: float
    a_r: float
    t_f: float
    t_r: float
    mu_f: float
    mu_r: float
    k_f: float
    c_f: float
    k_r: float
    c_r: float
    kt_f: float
    ct_f: float
    kt_r: float
    ct_r: float
    alpha_f: float
    """z_lin rate per link rate at the trim (m/rad), front; for the conversions."""
    alpha_r: float

    def corner(self, c: str):
        """(x, y, m_u, k_eq, c_eq, k_t, c_t) of corner ``c``."""
        front = c.startswith("front")
        x = self.a_f if front else -self.a_r
        y = (self.t_f if front else self.t_r) / 2 * (1.0 if c.endswith("left") else -1.0)
        if front:
            return x, y, self.mu_f, self.k_f, self.c_f, self.kt_f, self.ct_f
        return x, y, self.mu_r, self.k_r, self.c_r, self.kt_r, self.ct_r

    def as_json(self):
        return dc.asdict(self)


def fecl_parameters(angle_deg: float = 90.0) -> FeclParameters:
    """The FECL's parameters from our Drake plant (equivalent properties of the full car's front and
    rear corners at ``angle_deg``) and the vehicle YAML."""
    v = load_vehicle()
    params = full_car_corner_params(v, load_corner("front"), load_corner("rear"))
    eq = {a: equivalent_properties(make_corner_plant(params[a])[1], angle_deg, table_step_deg=90.0)
          for a in ("front", "rear")}
    layout = corner_layout(v)
    return FeclParameters(
        ms=v.sprung_mass_kg, Ixx=v.Ixx_kg_m2, Iyy=v.Iyy_kg_m2,
        a_f=layout["front_left"][0], a_r=-layout["rear_left"][0],
        t_f=v.track_front_m, t_r=v.track_rear_m,
        mu_f=params["front"].unsprung_mass_kg, mu_r=params["rear"].unsprung_mass_kg,
        k_f=eq["front"].k_eq_N_per_m, c_f=eq["front"].c_eq_Ns_per_m,
        k_r=eq["rear"].k_eq_N_per_m, c_r=eq["rear"].c_eq_Ns_per_m,
        kt_f=params["front"].tyre.stiffness_N_per_m, ct_f=params["front"].tyre.damping_Ns_per_m,
        kt_r=params["rear"].tyre.stiffness_N_per_m, ct_r=params["rear"].tyre.damping_Ns_per_m,
        alpha_f=eq["front"].alpha_m_per_rad, alpha_r=eq["rear"].alpha_m_per_rad)


@dc.dataclass
class Fecl:
    parameters: FeclParameters
    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    D: np.ndarray
    states: list = dc.field(default_factory=lambda: list(STATE_NAMES))
    inputs: list = dc.field(default_factory=lambda: list(INPUT_NAMES))
    outputs: list = dc.field(default_factory=lambda: list(OUTPUT_NAMES))

    def ss(self) -> control.StateSpace:
        return control.ss(self.A, self.B, self.C, self.D, states=self.states, inputs=self.inputs,
                          outputs=self.outputs)

    def modes(self):
        """Modes without the actuator integrators (z_lin) and rigid tilts (exact zeros)."""
        return lti.modes(self.A, drop_zero=True)

    def as_json(self):
        return {"parameters": self.parameters.as_json(), "n_states": len(self.states),
                "states": self.states, "inputs": self.inputs, "outputs": self.outputs,
                "modes": self.modes()}

    def save(self, path):
        atomic_save_npz(path, A=self.A, B=self.B, C=self.C, D=self.D,
                        state_names=np.array(self.states), input_names=np.array(self.inputs),
                        output_names=np.array(self.outputs))


def fecl(p: FeclParameters | None = None, *, dampers: dict | None = None) -> Fecl:
    """The FECL of the module docstring for parameters ``p`` (default: :func:`fecl_parameters`);
    ``dampers``: corner -> c_eq (N s/m) for corners whose damper differs from its axle's (the
    robust analysis varies each one, :mod:`savgs_drake.linear.uncertainty`)."""
    p = p or fecl_parameters()
    n = len(CORNERS)
    iv, ius, ils, ilt, ilin = 0, 3, 3 + n, 3 + 2 * n, 3 + 3 * n  # state blocks
    nx, nu = 3 + 4 * n, 2 * n + 2
    A, B = np.zeros((nx, nx)), np.zeros((nx, nu))
    Mb = np.array([p.ms, p.Iyy, p.Ixx])
    for i, c in enumerate(CORNERS):
        x, y, mu, k, cd, kt, ct = p.corner(c)
        cd = (dampers or {}).get(c, cd)
        g = np.array([1.0, -x, y])  # body point height per (z_CM, theta, phi)
        # dl_si' = g . body rates - z_ui'  (row of d(dl_s)/dt in x, and its input part: none)
        dls_rate = np.zeros(nx)
        dls_rate[iv:iv + 3] = g
        dls_rate[ius + i] = -1.0
        # f_si = k (dl_s - z_lin) + c (dl_s' - z_lin'): state part and input part
        f_x = cd * dls_rate
        f_x[ils + i] += k
        f_x[ilin + i] -= k
        f_u = np.zeros(nu)
        f_u[2 + n + i] = -cd
        # Body: M_b vb' = -g f_si (+ torques below); wheel: m_u z_u'' = f_si + k_t dl_t + c_t dl_t'
        A[iv:iv + 3] -= np.outer(g / Mb, f_x)
        B[iv:iv + 3] -= np.outer(g / Mb, f_u)
        A[ius + i] += f_x / mu
        B[ius + i] += f_u / mu
        A[ius + i, ilt + i] += kt / mu
        A[ius + i, ius + i] -= ct / mu
        B[ius + i, i] += ct / mu
        A[ils + i] = dls_rate
        A[ilt + i, ius + i] = -1.0  # dl_t' = z_r' - z_u'
        B[ilt + i, i] = 1.0
        B[ilin + i, 2 + n + i] = 1.0
    B[iv + 1, n] = 1.0 / p.Iyy  # T_p about +y
    B[iv + 2, n + 1] = 1.0 / p.Ixx  # T_r about +x
    C = np.vstack([np.eye(nx)[ilin:ilin + n], np.eye(nx)[ilt:ilt + n], A[ils:ils + n],
                   A[iv:iv + 3]])
    D = np.vstack([np.zeros((2 * n, nu)), B[ils:ils + n], B[iv:iv + 3]])
    return Fecl(p, A, B, C, D)


def sparsity(M: np.ndarray, tol: float = 0.0) -> list:
    """Rows of '*' (non-zero) and '0'."""
    return ["".join("*" if abs(v) > tol else "0" for v in row) for row in M]


def sparsity_differences(M: np.ndarray, printed: list) -> list:
    """(row, column, ours, printed) where the patterns differ (1-based, as the thesis counts)."""
    ours = sparsity(M)
    return [(r + 1, k + 1, a, b) for r, (ra, rb) in enumerate(zip(ours, printed, strict=True))
            for k, (a, b) in enumerate(zip(ra, rb, strict=True)) if a != b]
