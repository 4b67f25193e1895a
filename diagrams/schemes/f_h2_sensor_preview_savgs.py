"""``f-h2-sensor-preview-savgs`` (ours, issue 22): F-H2-SAVGS with a look-ahead road sensor.

F-SAVGS's measurements and the two readings of a road sensor on the car's nose
(``road_sensor.yaml``: the road 2.5 m ahead of the front wheels, 10 ms late, 1 mm noise; the
builder adds it as a source of the run's own road), the same integrators, washout and saturation
(F-SAVGS's ``add_controller``). The controller is the H2 design whose road model carries the
sensed height to the front wheels look-ahead / V later and to the rear ones a wheelbase after
that (:func:`savgs_drake.synthesis.h2_preview.design_look_ahead_preview`), at the run's speed.
"""

from savgs_drake.diagrams.full_car import ROAD_SENSOR_PORTS
from savgs_drake.diagrams.schemes import Scheme
from savgs_drake.diagrams.schemes.f_savgs import MEASUREMENTS as CAR_MEASUREMENTS
from savgs_drake.diagrams.schemes.f_savgs import add_controller

from savgs_drake.synthesis.h2_full_car import FullCarH2Design
from savgs_drake.synthesis.recipes import full_car_look_ahead_design

MEASUREMENTS = CAR_MEASUREMENTS + ROAD_SENSOR_PORTS


def add(rig, design):
    return add_controller(rig, design, "f_h2_sensor_preview_savgs_controller", MEASUREMENTS)


SCHEME = Scheme(name="f-h2-sensor-preview-savgs", cars=("full",), add=add,
                design=lambda request: full_car_look_ahead_design(request.weights or None,
                                                                  speed_kmh=request.speed_kmh),
                design_type=FullCarH2Design, weights_file="h2_preview_full_car.yaml",
                measurements=MEASUREMENTS, speed_dependent=True,
                summary="F-H2-SAVGS with a look-ahead road sensor 2.5 m ahead of the front wheels")
