"""The attitude PID of FE-PID-SAVGS and PID-SAVGS (seed 7.1.2, eqs 7.1-7.3).

.. pydrake_system::

    name: AttitudePid
    input_ports:
    - body_pose
    - body_rate
    - body_acceleration
    output_ports:
    - link_angle_reference_increment_rad

Inputs as the full car's ports: ``body_pose`` = [heave m, pitch rad, roll rad] (absolute; the
trim's pose is subtracted here), ``body_rate`` (m/s, rad/s) and ``body_acceleration`` (m/s^2,
rad/s^2), in Drake's axes (z up; pitch positive nose down; roll positive left side up). Output:
the four corners' link-angle reference increments from the trim angle (rad, ``CORNERS`` order:
front_left, front_right, rear_left, rear_right).

Per motion m (heave, pitch, roll), after the low-pass LF (first order, time constant tau, seed:
5 ms; backward Euler at the sample period) on the nine measurements, and per corner i with the
corner's axle gains (``attitude_pid.yaml``)::

    d(dtheta_i)/dt = -sum_m s_i^(m) (p v_m + i x_m + d a_m)     (x, v, a: displacement, rate and
                                                                  acceleration of motion m)

Our reading of the printed equations (Table 7.1's P multiplies the rate, I the displacement, D the
acceleration): they are the increments' *rates*, so the increment is a PID on the displacement
(p on x, i on its integral, d on its rate), which is what the P, I, D names say and what can hold a
steady corner flat. The corner pattern s_i^(m) is the printed one (eqs 7.1-7.3: heave (+, +, +, +),
pitch (-, -, +, +), roll (-, +, -, +) on SAE signals) with the signals converted to ours (SAE z is
down and SAE pitch is nose up, so those two flip sign; SAE roll, right side down, is ours)::

    heave: (-1, -1, -1, -1)    pitch: (+1, +1, -1, -1)    roll: (-1, +1, -1, +1)

The overall minus is ours: with it every equation opposes its motion on our car, where a larger
link angle retracts the equivalent actuator (z_lin rate = -alpha x link rate; measured), so the
thesis's link angle must count the other way. Checked through the ports and on the car (tests): a
body above its trim raises all four link angles (retracting, which lowers it); nose down lowers
the front angles and raises the rear ones; left side up raises the left angles.

Each increment is integrated at the sample period and clamped to [theta_min, theta_max] - theta_trim
(the inner loop's reference range), so it never winds up beyond what the link can do. Discrete,
double and AutoDiffXd. (One integrator per corner: with equal front and rear gains, as Table 7.1's
"F&R", the warp combination FL - FR - RL + RR of the increments is driven by no motion, so the
closed loop keeps one undriven integrator at z = 1.)
"""

import numpy as np
from pydrake.systems.framework import BasicVector_, LeafSystem_
from pydrake.systems.scalar_conversion import TemplateSystem
from savgs_drake.systems._scalar import SCALARS, sclip

from savgs_drake.params import AttitudePid

MOTIONS = ("heave", "pitch", "roll")
CORNER_SIGNS = {"heave": (-1.0, -1.0, -1.0, -1.0), "pitch": (1.0, 1.0, -1.0, -1.0),
                "roll": (-1.0, 1.0, -1.0, 1.0)}
"""The printed corner pattern of seed eqs 7.1-7.3 in Drake's axes (see the module docstring)."""
AXLES = ("front", "front", "rear", "rear")
N_CORNERS = 4


def gain_matrix(gains: AttitudePid) -> np.ndarray:
    """The 4 x 9 map from [x (3), v (3), a (3)] (heave, pitch, roll each) to the four increments'
    rates, signs included."""
    G = np.zeros((N_CORNERS, 9))
    for k, axle in enumerate(AXLES):
        for m, motion in enumerate(MOTIONS):
            g = getattr(getattr(gains, motion), axle)
            s = -CORNER_SIGNS[motion][k]
            G[k, m], G[k, 3 + m], G[k, 6 + m] = s * g.i, s * g.p, s * g.d
    return G


@TemplateSystem.define("AttitudePid_", T_list=SCALARS)
def AttitudePid_(T):
    class Impl(LeafSystem_[T]):
        def _construct(self, gains: AttitudePid, *, time_step_s: float, trim_pose,
                       increment_min_rad: float, increment_max_rad: float, converter=None):
            LeafSystem_[T].__init__(self, converter)
            gains.validate()
            self._args = (gains, float(time_step_s), tuple(float(v) for v in trim_pose),
                          float(increment_min_rad), float(increment_max_rad))
            if not increment_min_rad <= 0.0 <= increment_max_rad:
                raise ValueError(f"increment range [{increment_min_rad}, {increment_max_rad}] rad "
                                 "must contain 0 (the trim)")
            self._G = gain_matrix(gains)
            self._G_rows = self._G.tolist()
            tau, h = gains.filter_time_constant_s, float(time_step_s)
            self._blend = h / (tau + h)
            self._h = h
            # The ports are kept: get_input_port costs more than the Eval, every step.
            self._inputs = [self.DeclareVectorInputPort(name, 3)
                            for name in ("body_pose", "body_rate", "body_acceleration")]
            # State: the 9 filtered measurements, then the 4 increments.
            state = self.DeclareDiscreteState(BasicVector_[T](np.zeros(9 + N_CORNERS)))
            self.DeclarePeriodicDiscreteUpdateEvent(h, 0.0, self._update)
            self.DeclareStateOutputPort("pid_state", state)
            self.DeclareVectorOutputPort("link_angle_reference_increment_rad", N_CORNERS,
                                         self._calc_output, {self.xd_ticket()})

        def _construct_copy(self, other, converter=None):
            g, h, pose, lo, hi = other._args
            Impl._construct(self, g, time_step_s=h, trim_pose=pose, increment_min_rad=lo,
                            increment_max_rad=hi, converter=converter)

        def _measurements(self, context):
            pose, rate, acceleration = (port.Eval(context).tolist() for port in self._inputs)
            trim = self._args[2]
            return [pose[k] - trim[k] for k in range(3)] + rate + acceleration

        def _update(self, context, discrete_state):
            s = context.get_discrete_state_vector().CopyToVector().tolist()
            u = self._measurements(context)
            b = self._blend
            f = [s[k] + b * (u[k] - s[k]) for k in range(9)]
            lo, hi = self._args[3], self._args[4]
            new = list(f)
            for k, row in enumerate(self._G_rows):
                rate = 0.0  # summed in order (sum() of floats is compensated from Python 3.12)
                for g, fj in zip(row, f, strict=True):
                    rate = rate + g * fj
                new.append(sclip(s[9 + k] + self._h * rate, lo, hi))
            discrete_state.get_mutable_vector().SetFromVector(np.array(new))

        def _calc_output(self, context, output):
            s = context.get_discrete_state_vector().CopyToVector()
            output.SetFromVector(s[9:])

    return Impl


AttitudePid = AttitudePid_[None]
