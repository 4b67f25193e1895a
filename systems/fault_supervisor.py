"""Fault supervisor of a SAVGS car: detects a failed link or a lost measurement and falls back to a
safe mode, between the scheme's controller and the link drives (issue 12).

.. pydrake_system::

    name: FaultSupervisor
    input_ports:
    - link_angle_reference_rad
    - link_angle_rad
    - link_speed_rad_per_s
    - measurements
    output_ports:
    - supervised_link_angle_reference_rad
    - drive_enabled
    - fault_detected

One entry per corner on the link ports; ``measurements`` is everything the scheme's controllers
read; ``drive_enabled`` is 1 (driven) or 0 (current off, holding brake on: see
:class:`savgs_drake.systems.link_drives.LinkDrives_`); ``fault_detected`` is 0, then 1.

Detection, at every sample (period ``time_step_s``):

* **lost measurement**: a measurement or a reference that is not a finite number (a lost sensor is
  reported invalid, read here as NaN). Detected at the sample it appears.
* **link that does not follow**: the reference, clipped to the inner loop's range, is more than
  ``STALL_ERROR_DEG`` from the link while the link is still (``|w| < STALL_SPEED_RAD_PER_S``), for
  ``STALL_CONFIRM_S``. A healthy link with a 3 deg error is commanded about 5 rad/s and reaches
  it within a few ms, so it passes through standstill, never stays there; a jammed link, or one
  whose brake caught it when its bus was lost, stays.

Fall-back, latched (the supervisor never returns to normal by itself):

* a failed corner: its drive is disabled (zero current, brake on) and it stays where it is;
* every other corner: the reference leaves the scheme's and goes from the link's angle at detection
  to 90 deg (the passive car's geometry) at ``SAFE_RETURN_DEG_PER_S``, inside the limits, and the
  inner loop holds it there.

After the first detection the supervisor keeps watching (issue 25): a link that does not follow its
safe return (a second jam, a lost bus after a lost sensor) fails too, by the same test, and its
drive is disabled (its reference goes on to 90 deg, unread by a disabled drive); every
measurement lost, at any time, is recorded. The detection time and the cause stay the first
fault's.

Before detection the references pass through, except that a non-finite one is replaced by the last
finite one: nothing non-finite reaches the drives, even at the sample of detection. Discrete state:
[detection time (s, inf before), cause (``CAUSES`` index), first non-finite measurement index (-1)],
then per corner [standstill time (s), failed (0; 1 at the first detection, held at its link
angle; 2 after it), link angle (rad; the latest sample's until detection, then frozen), last
finite reference (rad)], then per measurement [lost (0/1)]. Double and AutoDiffXd.
"""

import math

import numpy as np
from pydrake.systems.framework import LeafSystem_
from pydrake.systems.scalar_conversion import TemplateSystem
from savgs_drake.systems._scalar import SCALARS, sclip, value_of

STALL_ERROR_DEG = 3.0
STALL_SPEED_RAD_PER_S = 0.2
STALL_CONFIRM_S = 0.03
SAFE_RETURN_DEG_PER_S = 10.0
CAUSES = ("none", "link", "measurement")
HEADER_STATES = 3
STATES_PER_CORNER = 4


@TemplateSystem.define("FaultSupervisor_", T_list=SCALARS)
def FaultSupervisor_(T):
    class Impl(LeafSystem_[T]):
        def _construct(self, num_corners: int, num_measurements: int, *, time_step_s: float,
                       angle_min_rad: float, angle_max_rad: float, safe_angle_rad: float,
                       initial_angles_rad, converter=None):
            LeafSystem_[T].__init__(self, converter)
            self._args = (num_corners, num_measurements)
            self.num_measurements = num_measurements
            self._kw = dict(time_step_s=time_step_s, angle_min_rad=angle_min_rad,
                            angle_max_rad=angle_max_rad, safe_angle_rad=safe_angle_rad,
                            initial_angles_rad=tuple(initial_angles_rad))
            n = self.num_corners = num_corners
            self._h, self._lo, self._hi, self._safe = (time_step_s, angle_min_rad, angle_max_rad,
                                                       safe_angle_rad)
            self._rate = math.radians(SAFE_RETURN_DEG_PER_S)
            self._ref = self.DeclareVectorInputPort("link_angle_reference_rad", n)
            self._theta = self.DeclareVectorInputPort("link_angle_rad", n)
            self._w = self.DeclareVectorInputPort("link_speed_rad_per_s", n)
            self._meas = self.DeclareVectorInputPort("measurements", num_measurements)
            x0 = [math.inf, 0.0, -1.0]
            for a in initial_angles_rad:
                x0 += [0.0, 0.0, a, a]
            x0 += [0.0] * num_measurements
            self._state = self.DeclareDiscreteState(np.array(x0))
            self.DeclarePeriodicDiscreteUpdateEvent(time_step_s, 0.0, self._update)
            self.DeclareVectorOutputPort(
                "supervised_link_angle_reference_rad", n, self._out_ref,
                {self.input_port_ticket(self._ref.get_index()), self.xd_ticket(), self.time_ticket()})
            self.DeclareVectorOutputPort("drive_enabled", n, self._out_enabled,
                                         {self.xd_ticket()})
            self.DeclareVectorOutputPort("fault_detected", 1, self._out_detected,
                                         {self.xd_ticket()})

        def _construct_copy(self, other, converter=None):
            Impl._construct(self, *other._args, **other._kw, converter=converter)

        def _x(self, context):
            return context.get_discrete_state(self._state).CopyToVector().tolist()

        @staticmethod
        def _corner(x, k):
            i = HEADER_STATES + STATES_PER_CORNER * k
            return x[i:i + STATES_PER_CORNER]

        def _safe_return(self, start, t, t_det):
            """The reference of a healthy corner after detection: from ``start`` to the safe angle
            at the safe rate."""
            step = self._rate * (t - t_det)
            return start + sclip(self._safe - start, -step, step)

        def _out_ref(self, context, output):
            x = self._x(context)
            t_det = value_of(x[0])
            refs = self._ref.Eval(context).tolist()
            out = []
            for k in range(self.num_corners):
                _, failed, start, last = self._corner(x, k)
                if math.isfinite(t_det):
                    if 0.5 < failed < 1.5:  # failed at the detection: held where it stopped
                        out.append(start)
                    else:
                        out.append(self._safe_return(start, context.get_time(), t_det))
                else:
                    out.append(refs[k] if math.isfinite(value_of(refs[k])) else last)
            output.SetFromVector(np.array(out, dtype=float if T is float else object))

        def _out_enabled(self, context, output):
            x = self._x(context)
            output.SetFromVector(np.array([0.0 if self._corner(x, k)[1] > 0.5 else 1.0
                                           for k in range(self.num_corners)]))

        def _out_detected(self, context, output):
            output.SetFromVector([1.0 if math.isfinite(value_of(self._x(context)[0])) else 0.0])

        def _stalled(self, timer, ref, theta, w):
            """The standstill timer after this sample, and whether it confirms a failed link."""
            still = abs(value_of(w)) < STALL_SPEED_RAD_PER_S
            off = abs(value_of(ref - theta)) > math.radians(STALL_ERROR_DEG)
            timer = timer + self._h if (still and off) else 0.0 * timer
            return timer, value_of(timer) >= STALL_CONFIRM_S - 1e-12

        def _lost(self, x, bad):
            """The per-measurement lost flags, with the measurements ``bad`` of this sample."""
            flags = x[HEADER_STATES + STATES_PER_CORNER * self.num_corners:]
            return [1.0 if i in bad else f for i, f in enumerate(flags)]

        def _update(self, context, discrete_state):
            x = self._x(context)
            t = context.get_time()
            theta = self._theta.Eval(context).tolist()
            w = self._w.Eval(context).tolist()
            meas = [value_of(m) for m in self._meas.Eval(context).tolist()]
            bad = [i for i, m in enumerate(meas) if not math.isfinite(m)]
            if math.isfinite(value_of(x[0])):
                self._update_latched(x, t, theta, w, bad, discrete_state)
                return
            refs = self._ref.Eval(context).tolist()
            bad_ref = [k for k, r in enumerate(refs) if not math.isfinite(value_of(r))]
            cause = 2 if (bad or bad_ref) else 0
            new = [x[0], x[1], float(bad[0]) if bad else -1.0]
            corners = []
            for k in range(self.num_corners):
                timer, failed, start, last = self._corner(x, k)
                ref = sclip(refs[k], self._lo, self._hi) if k not in bad_ref else last
                timer, stalled = self._stalled(timer, ref, theta[k], w[k])
                if stalled:
                    failed, cause = 1.0, 1 if cause == 0 else cause
                corners.append([timer, failed, theta[k], refs[k] if k not in bad_ref else last])
            if cause:
                new[0], new[1] = t, float(cause)
            for c in corners:
                new.extend(c)
            new.extend(self._lost(x, bad))
            discrete_state.get_mutable_vector(self._state).SetFromVector(
                np.array(new, dtype=float if T is float else object))

        def _update_latched(self, x, t, theta, w, bad, discrete_state):
            """After detection: the detection time, the cause and each corner's angle and last
            reference stay; a healthy corner whose link does not follow its safe return fails
            (state 2: its drive off); the standstill timers run on and every lost measurement is
            flagged."""
            new = list(x[:HEADER_STATES])
            for k in range(self.num_corners):
                timer, failed, start, last = self._corner(x, k)
                if failed < 0.5:
                    ref = sclip(self._safe_return(start, t, value_of(x[0])), self._lo, self._hi)
                    timer, stalled = self._stalled(timer, ref, theta[k], w[k])
                    if stalled:
                        failed = 2.0
                new.extend([timer, failed, start, last])
            new.extend(self._lost(x, bad))
            discrete_state.get_mutable_vector(self._state).SetFromVector(
                np.array(new, dtype=float if T is float else object))

    return Impl


FaultSupervisor = FaultSupervisor_[None]


def supervisor_report(supervisor, context, corners, measurement_names) -> dict:
    """What ``supervisor`` (in the root ``context``) detected: ``fault_detected_s`` (the first
    detection; None when nothing), ``fault_cause`` (the first fault's), every corner it switched
    off (``failed_corners``, in ``corners`` order), the first measurement lost
    (``lost_measurement``) and every one lost (``lost_measurements``, in ``measurement_names``
    order; included only when one was: a run with none reports as before)."""
    x = supervisor.GetMyContextFromRoot(context).get_discrete_state(0).CopyToVector()
    t_det, cause, bad = float(x[0]), CAUSES[int(x[1])], int(x[2])
    failed = [c for k, c in enumerate(corners)
              if x[HEADER_STATES + STATES_PER_CORNER * k + 1] > 0.5]
    flags = x[HEADER_STATES + STATES_PER_CORNER * len(corners):]
    report = {"fault_detected_s": t_det if math.isfinite(t_det) else None,
              "fault_cause": None if cause == "none" else cause,
              "failed_corners": failed,
              "lost_measurement": measurement_names[bad] if bad >= 0 else None}
    if bad >= 0:
        report["lost_measurements"] = [n for n, f in zip(measurement_names, flags, strict=True)
                                       if f > 0.5]
    return report
