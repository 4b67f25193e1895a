"""F-H2-SAVGS (issue 22): an H2 design on F-SAVGS's own generalised plant.

The plant is :func:`savgs_drake.synthesis.hinf_full_car.generalised_plant` on the F-SAVGS synthesis
plant (our FCL, dampers at their slope at rest), with the weights of ``h2_full_car.yaml``: the
F-SAVGS set with a link-rate weight that rises from 10 to 300 Hz. The two torque disturbances are
left out: their direct feedthrough to the pitch and roll accelerations would make D11 non-zero (an
infinite H2 norm). The road heights (through their shaping filters) and the measurement noise stay.
python-control's ``h2syn`` (slycot sb10hd) gives the controller; as F-SAVGS's, its measurement
pre-weights are absorbed into the implemented ``K``.

Verified (:attr:`FullCarH2Design.verified`): the synthesis loop F_l(P, K) is stable and its H2
norm, measured by python-control's ``norm(..., 2)``, is finite and reported.
"""

import dataclasses as dc
from pathlib import Path

import control
import numpy as np

from savgs_drake.params import load_model_yaml
from savgs_drake.synthesis.hinf_full_car import (
    N_CAR_MEASUREMENTS,
    N_CORNERS,
    FullCarWeights,
    generalised_plant,
    implemented_controller,
)

TORQUE_INPUTS = (4, 5)
"""Inputs of the F-SAVGS generalised plant left out of the H2 problem (pitch and roll torques),
with its four independent roads (they follow a preview road model's inputs otherwise)."""


def load_h2_full_car_weights(path: str | Path | None = None) -> FullCarWeights:
    """``h2_full_car.yaml`` unless ``path``."""
    return load_model_yaml(FullCarWeights, path or None, "h2_full_car")


@dc.dataclass
class FullCarH2Design:
    K_inf: control.StateSpace
    """sb10hd's controller, input the pre-weighted measurements."""
    K: control.StateSpace
    """Implemented controller, SI, as F-SAVGS's: inputs [4 suspension deflections (m), heave (m/s^2),
    pitch and roll (rad/s^2) accelerations] (deviations from trim), outputs 4 link rates (rad/s)."""
    P: control.StateSpace
    """The H2 problem's plant (F-SAVGS's without the torque inputs)."""
    weights: FullCarWeights
    h2_norm: float
    stable: bool
    preview_delay_s: float = 0.0
    """The wheelbase delay its road model ties the rear roads to the front ones by (0: none,
    four independent roads; :mod:`savgs_drake.synthesis.h2_preview`)."""
    delay_sections: int = 0
    """The Pade sections of that delay's chain (0: no preview; a look-ahead design's own chains
    to the front wheels and for the latency are not counted)."""
    n_controls = N_CORNERS

    @property
    def n_measurements(self) -> int:
        """F-SAVGS's seven, and a road sensor's after them."""
        return self.K.ninputs

    @property
    def verified(self) -> bool:
        return bool(self.stable and np.isfinite(self.h2_norm))

    def as_json(self):
        return {"h2_norm": self.h2_norm, "verified": self.verified, "order": self.K.nstates,
                "generalised_plant_order": self.P.nstates,
                "controller_unstable_poles": int(np.sum(self.K.poles().real >= 0)),
                **({"preview_delay_s": self.preview_delay_s, "delay_sections": self.delay_sections}
                   if self.preview_delay_s else {})}


def design_full_car_h2(fcl_height, weights: FullCarWeights | None = None, *, road=None,
                       preview_delay_s: float = 0.0,
                       road_measurement_noise: float = 0.0) -> FullCarH2Design:
    """The H2 controller on ``fcl_height`` (the FCL in road-height form) with ``weights`` (default
    ``h2_full_car.yaml``); ``road``: the road model of
    :func:`savgs_drake.synthesis.hinf_full_car.generalised_plant` (four independent roads when
    None), tying the rear roads to the front ones by ``preview_delay_s`` in a preview design, its
    outputs after the four heights a road sensor's measurements (``road_measurement_noise``)."""
    w = (weights or load_h2_full_car_weights()).validate()
    P = generalised_plant(fcl_height, w, road, road_measurement_noise)
    n_road = N_CORNERS if road is None else road.ninputs
    ny = N_CAR_MEASUREMENTS + (0 if road is None else road.noutputs - N_CORNERS)
    keep = [k for k in range(P.ninputs) if k not in (n_road, n_road + 1)]
    Ph = control.ss(P.A, P.B[:, keep], P.C, P.D[:, keep])
    K = control.h2syn(Ph, ny, N_CORNERS)
    loop = Ph.lft(K, nu=N_CORNERS, ny=ny)
    stable = bool(np.all(loop.poles().real < 0))
    norm = float(control.norm(loop, 2)) if stable else float("inf")
    return FullCarH2Design(K, implemented_controller(K, w), Ph, w, norm, stable, preview_delay_s)
