"""``pid-savgs`` (seed [10], 7.1.2-7.2): the attitude PID drives the links directly.

Heave, pitch and roll PIDs on the body pose, rates and accelerations; their link-angle
increments, added to 90 deg, are the four inner loops' references. Its "design" is the gains
(``attitude_pid.yaml``).
"""

from savgs_drake.diagrams.schemes import Scheme
from savgs_drake.diagrams.schemes._parts import PID_MEASUREMENTS, add_attitude_pid

from savgs_drake.params import AttitudePid, load_attitude_pid


def add(rig, design):
    return add_attitude_pid(rig, design)


SCHEME = Scheme(name="pid-savgs", cars=("full",), add=add, design=lambda request: load_attitude_pid(),
                design_type=AttitudePid, measurements=PID_MEASUREMENTS,
                summary="the attitude PID on the body pose (roll and pitch correction)")
