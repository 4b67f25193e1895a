"""A measurement that is lost from a given time: the sensor reports itself invalid (NaN), and the
controllers' input holds its last valid sample.

.. pydrake_system::

    name: SensorLoss
    input_ports:
    - measured
    output_ports:
    - reported
    - held

``measured``: ``size`` entries, any units. ``reported`` is ``measured`` except entry ``index``,
which is NaN from ``time_s`` on (what a supervisor checks); ``held`` is ``measured`` except entry
``index``, which keeps its last sample before ``time_s`` (what a controller reads: a lost input
freezes rather than poisoning the controller's states). The fault injection of issue 12 puts one
between a car output port and its readers (the logs keep the true signal). Discrete state
(period ``time_step_s``): the last sample of entry ``index``. Double and AutoDiffXd.
"""

import numpy as np
from pydrake.systems.framework import LeafSystem_
from pydrake.systems.scalar_conversion import TemplateSystem
from savgs_drake.systems._scalar import SCALARS


@TemplateSystem.define("SensorLoss_", T_list=SCALARS)
def SensorLoss_(T):
    class Impl(LeafSystem_[T]):
        def _construct(self, size: int, index: int, time_s: float, time_step_s: float,
                       converter=None):
            LeafSystem_[T].__init__(self, converter)
            if not 0 <= index < size:
                raise ValueError(f"index = {index} is outside [0, {size})")
            self._args = (size, index, time_s, time_step_s)
            self._index, self._time_s = index, time_s
            self.DeclareVectorInputPort("measured", size)
            self._last = self.DeclareDiscreteState(1)
            self.DeclarePeriodicDiscreteUpdateEvent(time_step_s, 0.0, self._update)
            self.DeclareVectorOutputPort("reported", size, self._reported)
            self.DeclareVectorOutputPort("held", size, self._held)

        def _construct_copy(self, other, converter=None):
            Impl._construct(self, *other._args, converter=converter)

        def _lost(self, context):
            return context.get_time() >= self._time_s

        def _reported(self, context, output):
            y = self.get_input_port().Eval(context).copy()
            if self._lost(context):
                y[self._index] = np.nan
            output.SetFromVector(y)

        def _held(self, context, output):
            y = self.get_input_port().Eval(context).copy()
            if self._lost(context):
                y[self._index] = context.get_discrete_state(self._last).GetAtIndex(0)
            output.SetFromVector(y)

        def _update(self, context, discrete_state):
            if not self._lost(context):
                discrete_state.get_mutable_vector(self._last).SetAtIndex(
                    0, self.get_input_port().Eval(context)[self._index])

    return Impl


SensorLoss = SensorLoss_[None]
