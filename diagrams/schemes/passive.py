"""``passive``: the conventional suspension, every link held at its trim angle as a rigid bracket.

The link is driven by the ideal velocity drive of the plant (a 2000 N m s/rad implicit servo
holding the trim torque), commanded back to the trim angle at 5 Hz (:func:`link_lock`); no
actuator, no controller, no design. Fits both cars.
"""

from savgs_drake.diagrams.schemes import Scheme
from savgs_drake.systems.corner_plant import link_lock


def add(rig, design=None):
    lock = rig.builder.AddSystem(link_lock([rig.corner_params[c].link for c in rig.corners]))
    rig.connect(rig.car.GetOutputPort("link_angle_rad"), lock.get_input_port())
    rig.drive_link_rates(lock.get_output_port())


SCHEME = Scheme(name="passive", cars=("quarter", "full"), actuated=False, add=add,
                summary="links held at 90 deg as rigid brackets (the conventional suspension)")
