"""A measurement that is lost from a given time: it reads NaN (the sensor reports itself invalid).

.. pydrake_system::

    name: SensorLoss
    input_ports:
    - measured
    output_ports:
    - reported

``reported`` is ``measured`` (any units, ``size`` entries) except entry ``index``, which is NaN from
``time_s`` on. The fault injection of issue 12 puts one between a car output port and the
controllers that read it (the logs keep the true signal). Double and AutoDiffXd.
"""

import numpy as np
from pydrake.systems.framework import LeafSystem_
from pydrake.systems.scalar_conversion import TemplateSystem
from savgs_drake.systems._scalar import SCALARS


@TemplateSystem.define("SensorLoss_", T_list=SCALARS)
def SensorLoss_(T):
    class Impl(LeafSystem_[T]):
        def _construct(self, size: int, index: int, time_s: float, converter=None):
            LeafSystem_[T].__init__(self, converter)
            if not 0 <= index < size:
                raise ValueError(f"index = {index} is outside [0, {size})")
            self._args = (size, index, time_s)
            self._index, self._time_s = index, time_s
            self.DeclareVectorInputPort("measured", size)
            self.DeclareVectorOutputPort("reported", size, self._calc)

        def _construct_copy(self, other, converter=None):
            Impl._construct(self, *other._args, converter=converter)

        def _calc(self, context, output):
            y = self.get_input_port().Eval(context).copy()
            if context.get_time() >= self._time_s:
                y[self._index] = np.nan
            output.SetFromVector(y)

    return Impl


SensorLoss = SensorLoss_[None]
