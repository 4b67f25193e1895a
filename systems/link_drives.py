"""The inner link-position loops and PMSM actuators of every corner of a car, as one System.

.. pydrake_system::

    name: LinkDrives
    input_ports:
    - link_angle_reference_rad
    - link_angle_rad
    - link_speed_rad_per_s
    - drive_enabled (only when built with ``power_loss_s``)
    output_ports:
    - link_torque_Nm
    - current_command_A
    - torque_reference_Nm
    - angle_reference_clamped_rad
    - q_current_A
    - phase_current_A
    - voltage_V
    - electrical_power_W
    - mechanical_power_W
    - losses_W
    - drive_signals

Every port holds one entry per corner (``losses_W``: the six ``LOSS_NAMES`` powers of corner 0,
then corner 1, ...); ``drive_signals`` is all of them in one vector (``OUTPUTS`` order, then
``losses_W``), what the full car logs, in one Python callback per step. Per corner this is exactly
:class:`LinkPositionController_` followed by :class:`PmsmActuator_` (seed Fig 4.2): the same
:class:`InnerLoopLaw` and :class:`PmsmModel` equations. Because the actuator has no state, the
operating point the controller predicts for its current command at the sampled speed *is* the
actuator's, so it is computed once and every output reads it: one cached evaluation and one
discrete update per step for the whole car, instead of two
systems and 14 ports per corner.

Discrete state (period ``time_step_s``), per corner: [speed-loop integral (N m), previous link
speed (rad/s), previous link torque (N m)]. :meth:`set_holding_torques` preloads the integrals
with the trim holding torques. Double and AutoDiffXd.

Faults (issue 12; built with ``power_loss_s``, one time per corner, ``inf`` for never): a corner's
drive *loses its bus power* at its time (no current from the sample after it, so no torque and no electrical
power), and ``drive_enabled`` at 0 (the fault supervisor's fall-back) switches its
current off too; both latch. The link itself is then held by the corner's spring-applied holding
brake, and a *jam* seizes it: those are the plant's joint locks, applied at the fault's time by
:meth:`savgs_drake.diagrams.full_car.FullCarDiagramHandles.advance`. One more state per corner:
[off (0/1)].
"""

import numpy as np
from pydrake.systems.framework import LeafSystem_
from pydrake.systems.primitives import Demultiplexer
from pydrake.systems.scalar_conversion import TemplateSystem
from savgs_drake.systems._scalar import SCALARS, declare_cached, sabs
from savgs_drake.systems.link_position_controller import InnerLoopLaw
from savgs_drake.systems.pmsm_actuator import LOSS_NAMES

from savgs_drake.params import Actuator, InnerLoop

STATES_PER_CORNER = 3
FAULT_STATES_PER_CORNER = 1
"""[off], after the three loop states, when built with ``power_loss_s``."""
OUTPUTS = ("link_torque_Nm", "current_command_A", "torque_reference_Nm", "angle_reference_clamped_rad",
           "q_current_A", "phase_current_A", "voltage_V", "electrical_power_W", "mechanical_power_W")
"""One entry per corner each (``losses_W``, declared after them, has six per corner)."""


@TemplateSystem.define("LinkDrives_", T_list=SCALARS)
def LinkDrives_(T):
    class Impl(LeafSystem_[T]):
        def _construct(self, inner: InnerLoop, actuator: Actuator, link_inertias_kg_m2,
                       time_step_s: float, power_loss_s=None, converter=None):
            LeafSystem_[T].__init__(self, converter)
            inertias = tuple(float(j) for j in link_inertias_kg_m2)
            self._args = (inner, actuator, inertias, time_step_s, power_loss_s)
            self.laws = [InnerLoopLaw(inner, actuator, j, time_step_s, T) for j in inertias]
            n = self.num_corners = len(inertias)
            # The ports are kept: get_input_port costs more than the Eval, every step.
            self._inputs = [self.DeclareVectorInputPort(name, n) for name in
                            ("link_angle_reference_rad", "link_angle_rad", "link_speed_rad_per_s")]
            self.power_loss_s = None if power_loss_s is None else tuple(map(float, power_loss_s))
            faulty = self.power_loss_s is not None
            self._per_corner = STATES_PER_CORNER + (FAULT_STATES_PER_CORNER if faulty else 0)
            if faulty:
                if len(self.power_loss_s) != n:
                    raise ValueError(f"power_loss_s = {power_loss_s} does not have one time per "
                                     f"corner ({n})")
                self._enabled_input = self.DeclareVectorInputPort("drive_enabled", n)
            self._state = self.DeclareDiscreteState(self._per_corner * n)
            self._cached = declare_cached(self, "operating points", self._calc)
            self.DeclarePeriodicDiscreteUpdateEvent(time_step_s, 0.0, self._update)
            for name in OUTPUTS:
                self.DeclareVectorOutputPort(name, n, self._output(name))
            self.DeclareVectorOutputPort("losses_W", len(LOSS_NAMES) * n, self._output("losses_W"))
            self.DeclareVectorOutputPort("drive_signals", (len(OUTPUTS) + len(LOSS_NAMES)) * n,
                                         self._calc_signals)

        def _construct_copy(self, other, converter=None):
            Impl._construct(self, *other._args, converter=converter)

        def set_holding_torques(self, context, torques_Nm):
            """Preload each corner's integral and previous torque with its trim holding torque."""
            x = context.get_mutable_discrete_state(self._state)
            for k, t in enumerate(torques_Nm):
                x.SetAtIndex(self._per_corner * k, t)
                x.SetAtIndex(self._per_corner * k + 2, t)

        def _calc(self, context):
            ref, theta, w = (port.Eval(context).tolist() for port in self._inputs)
            x = context.get_discrete_state(self._state).CopyToVector().tolist()
            m = self._per_corner
            enabled = self._enabled(context)
            rows = []
            for k, law in enumerate(self.laws):
                state = x[m * k:m * (k + 1)]
                row = law.command(ref[k], theta[k], w[k], state[:STATES_PER_CORNER]) + (w[k],)
                if enabled is not None and self._off(state, enabled[k]):
                    # No bus, or switched off: zero current (the drive's drag remains).
                    op = law.model.evaluate(0.0 * w[k], w[k])
                    row = (op, op.link_torque_Nm, row[2], row[3], True, w[k])
                rows.append(row)
            # Every output's vector, built once per step into one array (``drive_signals``, the
            # port the builders log: one callback); the named ports copy their blocks of it.
            ops = [r[0] for r in rows]
            torque = [op.link_torque_Nm for op in ops]
            current = [op.current_A for op in ops]
            signals = np.array(
                torque + current + torque + [r[2] for r in rows] + current
                + [sabs(i) for i in current] + [op.voltage_V for op in ops]
                + [op.electrical_power_W for op in ops]
                + [t * r[5] for t, r in zip(torque, rows, strict=True)]
                + [p for op in ops for p in op.losses_W])
            return rows, signals

        def _enabled(self, context):
            """The ``drive_enabled`` input (None when built without faults)."""
            return None if self.power_loss_s is None else self._enabled_input.Eval(context).tolist()

        @staticmethod
        def _off(state, enabled):
            """The corner's current is off: its bus was lost (latched) or its drive disabled."""
            return state[STATES_PER_CORNER] > 0.5 or enabled < 0.5

        def _output(self, name):
            n = self.num_corners
            k = OUTPUTS.index(name) if name in OUTPUTS else len(OUTPUTS)
            size = n * (len(LOSS_NAMES) if name == "losses_W" else 1)

            def calc(context, output):
                output.SetFromVector(self._cached.Eval(context)[1][k * n:k * n + size])
            return calc

        def _calc_signals(self, context, output):
            output.SetFromVector(self._cached.Eval(context)[1])

        def _update(self, context, discrete_state):
            x = context.get_discrete_state(self._state).CopyToVector().tolist()
            m, t = self._per_corner, context.get_time()
            enabled = self._enabled(context)
            new = []
            for k, (law, r) in enumerate(zip(self.laws, self._cached.Eval(context)[0], strict=True)):
                op, _, _, e, saturated, w = r
                state = x[m * k:m * (k + 1)]
                new.extend(law.next_state(state[:STATES_PER_CORNER], op, w, e, saturated))
                if enabled is not None:
                    off = self._off(state, enabled[k]) or t >= self.power_loss_s[k]
                    new.append(1.0 if off else 0.0)
            discrete_state.get_mutable_vector(self._state).SetFromVector(
                np.array(new, dtype=float if T is float else object))

    return Impl


LinkDrives = LinkDrives_[None]


def split_drive_signals(builder, drives) -> dict:
    """``drives``' outputs (every name of ``OUTPUTS`` and ``losses_W``) as the outputs of one native
    Drake ``Demultiplexer`` of its ``drive_signals``: one Python callback per step however many
    are read (the plant's torque included)."""
    n = drives.num_corners
    split = builder.AddNamedSystem(f"{drives.get_name()}_signals", Demultiplexer(
        [n] * len(OUTPUTS) + [len(LOSS_NAMES) * n]))
    builder.Connect(drives.GetOutputPort("drive_signals"), split.get_input_port())
    return {name: split.get_output_port(k) for k, name in enumerate(OUTPUTS + ("losses_W",))}
