"""Verified H-infinity designs chosen by name (``savgs-drake design``): car, plant and weights.

* ``car="quarter"``: QA-SAVGS (:func:`savgs_drake.synthesis.hinf.design_quarter_car`) on ``plant="ours"``
  (our Drake linearisation of the rear corner at 90 deg with its road-equivalent damper: the
  synthesis plant of the design ``simulate`` uses,
  :func:`savgs_drake.synthesis.recipes.design_linearisation`) or ``plant="thesis-qcl"`` (the QCL printed
  in seed 4.3.1, in its Table 4.1 reading: deflections and road height in cm), with the retuned
  weights (``hinf_quarter_car.yaml``) or the seed 4.3.3 ones (``hinf_quarter_car_thesis.yaml``);
* ``car="full"``: F-SAVGS (:func:`savgs_drake.synthesis.hinf_full_car.design_full_car`) on our FCL
  (:func:`savgs_drake.synthesis.recipes.design_fcl`: its dampers at their slope at rest). There is
  one full-car weights file, ``hinf_full_car.yaml``: it *is* the seed 5.3.2 set (plus the scalings
  the thesis does not give), never retuned, so ``weights="retuned"`` and ``"thesis"`` both name it.

Both cars go through the same verified bisection (:func:`savgs_drake.synthesis.hinf.solve_hinf`).
"""

import dataclasses as dc
import time
from pathlib import Path

import numpy as np

from savgs_drake import thesis
from savgs_drake.atomic import atomic_save_npz
from savgs_drake.linear.corner import LinearCorner
from savgs_drake.params import ParameterError, models_dir
from savgs_drake.synthesis.hinf import DESIGN_RELAXATION, GAMMA_TOL, design_quarter_car, load_weights
from savgs_drake.synthesis.hinf_full_car import design_full_car, load_full_car_weights
from savgs_drake.synthesis.recipes import design_fcl, design_linearisation

PLANTS = {"quarter": ("ours", "thesis-qcl"), "full": ("ours",)}
"""Plants allowed for each car."""
WEIGHTS = ("retuned", "thesis")
WEIGHT_FILES = {("quarter", "retuned"): "hinf_quarter_car.yaml",
                ("quarter", "thesis"): "hinf_quarter_car_thesis.yaml",
                ("full", "retuned"): "hinf_full_car.yaml",
                ("full", "thesis"): "hinf_full_car.yaml"}


def check_choice(car: str, plant: str, weights: str):
    """ParameterError naming the argument, its value and what is allowed."""
    if car not in PLANTS:
        raise ParameterError(f"car = {car!r} is not one of {list(PLANTS)}")
    if plant not in PLANTS[car]:
        raise ParameterError(f"plant = {plant!r} is not allowed with car = {car!r}; "
                             f"allowed: {list(PLANTS[car])}")
    if weights not in WEIGHTS:
        raise ParameterError(f"weights = {weights!r} is not one of {list(WEIGHTS)}")


def thesis_qcl_corner():
    """The printed QCL (seed 4.3.1) in its Table 4.1 (cm) reading, scaled to SI, as a
    :class:`~savgs_drake.linear.corner.LinearCorner` (inputs road rate, force, link rate; outputs
    tyre deflection, sprung acceleration, suspension deflection)."""

    A, B, C, D = thesis.qcl("table4.1")
    return LinearCorner(corner="rear, thesis QCL", angle_deg=90.0, A=A, B=B, C=C, D=D,
                        inputs=["road_height_rate_m_per_s", "external_force_N", "link_rate_rad_per_s"],
                        outputs=["tyre_deflection_m", "sprung_acceleration_m_per_s2",
                                 "suspension_deflection_m"], discrete=None)


@dc.dataclass
class DesignRun:
    """One named synthesis and its verification."""
    car: str
    plant: str
    weights: str
    weights_file: str
    design: object
    """:class:`~savgs_drake.synthesis.hinf.HinfDesign` or
    :class:`~savgs_drake.synthesis.hinf_full_car.FullCarDesign`."""
    synthesis_time_s: float
    """Wall time of the synthesis alone (the plant's linearisation excluded), or of reading it
    from the design cache."""
    design_key: str = ""
    """The design cache's key when the design is a scheme's (``simulate`` prints the same)."""
    design_source: str = "computed, not cached"
    scheme: str = ""

    def as_json(self):
        d, P = self.design, self.design.P
        data = d.as_json()
        return {"car": self.car, "plant": self.plant, "weights": self.weights,
                "weights_file": self.weights_file, "gamma_opt": d.gamma_opt, "gamma": d.gamma,
                "order": d.K.nstates, "closed_loop_norm": data["closed_loop_norm"],
                "verified": data["verified"], "n_states": P.nstates, "n_inputs": P.ninputs,
                "n_outputs": P.noutputs, "n_measurements": d.n_measurements,
                "n_controls": d.n_controls, "hinfsyn_order": d.K_inf.nstates,
                "ab13dd_norm": data["ab13dd_norm"], "ab13dd_agrees": data["ab13dd_agrees"],
                "peak_frequency_hz": data["peak_frequency_hz"],
                "bisection_iterations": data["bisection_iterations"], "gamma_tol": GAMMA_TOL,
                "design_relaxation": DESIGN_RELAXATION, "synthesis_time_s": self.synthesis_time_s,
                "scheme": self.scheme, "design_key": self.design_key, "design_source": self.design_source}

    def save(self, path: str | Path):
        """Write the generalised plant ``P_A..P_D`` (last inputs the controls, last outputs the
        measurements), the controller of the LFT ``K_A..K_D`` (the one ``gamma`` was verified for),
        ``n_measurements``, ``n_controls`` and the gammas to ``path`` (.npz), atomically."""
        d = self.design
        atomic_save_npz(Path(path), P_A=d.P.A, P_B=d.P.B, P_C=d.P.C, P_D=d.P.D, K_A=d.K_inf.A,
                        K_B=d.K_inf.B, K_C=d.K_inf.C, K_D=d.K_inf.D,
                        n_measurements=d.n_measurements, n_controls=d.n_controls,
                        gamma=d.gamma, gamma_opt=d.gamma_opt,
                        closed_loop_norm=d.closed_loop.norm)


def synthesise(car: str = "quarter", plant: str = "ours", weights: str = "retuned") -> DesignRun:
    """Build the plant, load the weights and run the verified synthesis; see the module docstring.
    Raises ParameterError on a bad choice, InfeasibleSynthesis when nothing is verified."""
    check_choice(car, plant, weights)
    weights_file = WEIGHT_FILES[car, weights]
    if car == "quarter":
        lin = thesis_qcl_corner() if plant == "thesis-qcl" else design_linearisation("rear")
        w = load_weights(models_dir() / weights_file)
        t0 = time.perf_counter()
        design = design_quarter_car(lin, w)
    else:
        fcl = design_fcl()
        w = load_full_car_weights(models_dir() / weights_file)
        t0 = time.perf_counter()
        design = design_full_car(fcl, w)
    elapsed = time.perf_counter() - t0
    return DesignRun(car, plant, weights, weights_file, design, float(np.round(elapsed, 3)))
