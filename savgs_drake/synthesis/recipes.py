"""The design recipes of the shipped schemes: pure functions of the YAML files (corners, vehicle,
weights) that never run a simulation.

* QA-SAVGS (seed 4.3): the H-infinity design on our linearisation of a corner at 90 deg whose
  linear damper is the *road equivalent* of its digressive one (:func:`design_corner`): the
  coefficient -E[F v] / E[v^2] of the nonlinear passive quarter car on the chapter-4 random road,
  a calibration result stored in the corner's YAML (``damper.road_equivalent_Ns_per_m``, written by
  ``savgs-drake calibrate-damper --road-equivalent --write``; a test re-measures it);
* Q1-SAVGS: the same weights on each axle's corner, linearised with the damper's slope at rest
  (:func:`at_rest_corner`, below); Q2-SAVGS (seed Table 3.7): the same weights on each axle's
  hand-derived QECL with the road-equivalent damper, 30 % above the optimal gamma
  (:data:`Q2_DESIGN_RELAXATION`);
* F-SAVGS (seed 5.3): the design on our FCL, its dampers at their slope at rest; F-H2-SAVGS and
  F-H2-PREVIEW-SAVGS (ours): H2 designs on the same plant, the second with the rear roads a
  wheelbase behind the front ones; FE-SAVGS
  (seed 6.2): on the FECL, with each axle's alpha/beta conversion table; FE-PID-SAVGS (seed 7.1):
  its own FE design and the attitude PID's gains; PID-SAVGS: the gains alone.

Why the full-car H-infinity designs on the corner linearisation (F, Q1) see the damper at rest,
c0 = c / 0.41 (the digressive curve's steepest slope), not c or the road equivalent: the
link's motion reaches the body through the damper, and above ~50 Hz that path closes a loop
(link rate -> damper force -> body and corner accelerations -> controller) whose gain is the
damper's slope. Designed with c, F-SAVGS met c0 = 2.44 c at the trim and went unstable at
75.3 Hz (|z| 1.0104, zeta -0.022: `linearise --closed-loop`); Q1-SAVGS on the road equivalent
(1.47 c) kept 0.2 % damping at 79 Hz with the dampers x1.2, Q2-SAVGS 1.5 %. Designed on c0,
the slope can only fall from there (faster strokes), and every point of payload 0..+20 % x
damper 0.8..1.2 is stable at rest and at roads A and C's equivalents (tests/test_stability.py).
Smooth roads, where the strokes are slow, see nearly c0 too (road A: 0.89 c0): there the
schemes gained RCI (measured in the README, chapter 5).

Every design returned is a typed dataclass that pickles (with cloudpickle: python-control state
spaces hold lambdas), so the scheme registry can cache it on disk
(:mod:`savgs_drake.synthesis.cache`).
"""

import dataclasses as dc
from pathlib import Path

import numpy as np

from savgs_drake.analysis.kinematics import equivalent_properties
from savgs_drake.linear.corner import LinearCorner, linearise
from savgs_drake.linear.fecl import Fecl, fecl, fecl_parameters
from savgs_drake.linear.full_car import linearise_full_car
from savgs_drake.linear.qecl import OUTPUT_NAMES as QECL_OUTPUTS
from savgs_drake.linear.qecl import qecl
from savgs_drake.params import AttitudePid, Corner, load_attitude_pid, load_corner, load_vehicle, models_dir
from savgs_drake.synthesis.h2_design import design_h2, load_h2_weights
from savgs_drake.synthesis.h2_full_car import design_full_car_h2, load_h2_full_car_weights
from savgs_drake.synthesis.h2_preview import (
    design_look_ahead_preview,
    design_wheelbase_preview,
    load_preview_params,
)
from savgs_drake.synthesis.hinf import DESIGN_RELAXATION, HinfDesign, design_quarter_car, load_weights
from savgs_drake.synthesis.hinf_fe_savgs import FeDesign, design_fe_savgs, load_fe_weights, with_controller
from savgs_drake.synthesis.hinf_full_car import design_full_car, load_full_car_weights
from savgs_drake.synthesis.mpc_design import design_mpc, load_mpc_params
from savgs_drake.synthesis.mu_synthesis import MuSynthesis, dk_iteration
from savgs_drake.systems.corner_plant import make_corner_plant
from savgs_drake.systems.full_car_plant import full_car_corner_params
from savgs_drake.systems.link_conversion import ConversionTable

AXLES = ("front", "rear")


def with_damper_coefficient(params: Corner, c_Ns_per_m: float) -> Corner:
    """A copy of ``params`` whose linear damper has coefficient ``c_Ns_per_m`` (e.g. the equivalent
    on a given road), for linear models; the nonlinear curve keeps its c0 and knee only in name, so
    use the copy with ``damper_model="linear"``."""
    return dc.replace(params, damper=dc.replace(params.damper, linear_Ns_per_m=float(c_Ns_per_m))
                      ).validate()


def design_damper_Ns_per_m(corner: str | Path | Corner = "rear") -> float:
    """The damper coefficient of the chapter-4 synthesis plant: the corner's stored road
    equivalent (``damper.road_equivalent_Ns_per_m``)."""
    params = corner if isinstance(corner, Corner) else load_corner(corner)
    return params.damper.road_equivalent_Ns_per_m


def design_corner(corner: str | Path | Corner = "rear", damper_Ns_per_m: float | None = None) -> Corner:
    """The corner parameters linearised for the chapter-4 design: its linear damper is the road
    equivalent (``damper_Ns_per_m``, the stored one when None)."""
    params = corner if isinstance(corner, Corner) else load_corner(corner)
    c = params.damper.road_equivalent_Ns_per_m if damper_Ns_per_m is None else damper_Ns_per_m
    return with_damper_coefficient(params, c)


def at_rest_corner(corner: str | Path | Corner = "rear") -> Corner:
    """The corner parameters with a linear damper of the nonlinear curve's slope at rest, c0 (the
    damper a linearisation at the trim sees; the full-car designs' synthesis plant, module
    docstring)."""
    params = corner if isinstance(corner, Corner) else load_corner(corner)
    return design_corner(params, params.damper.c0_Ns_per_m)


def design_linearisation(corner: str | Path | Corner = "rear", damper_Ns_per_m: float | None = None):
    """The chapter-4 synthesis plant: our linearisation of :func:`design_corner` at 90 deg (the
    design, the weight sweep and the H2 bound share it)."""
    return linearise(design_corner(corner, damper_Ns_per_m), 90.0)


def quarter_car_design(corner: str | Path | Corner = "rear", weights: str | Path | None = None, *,
                       linearisation=None, relax: float = DESIGN_RELAXATION) -> HinfDesign:
    """QA-SAVGS: the H-infinity design on ``linearisation`` (default :func:`design_linearisation`
    of ``corner``) with the weights file ``weights`` (None: ``hinf_quarter_car.yaml``), ``relax``
    x the optimal gamma."""
    lin = design_linearisation(corner) if linearisation is None else linearisation
    return design_quarter_car(lin, load_weights(weights or None), relax=relax)


def h2_savgs_design(corner: str | Path | Corner = "rear", weights: str | Path | None = None):
    """H2-SAVGS: the H2 bound's frontier controller (:mod:`savgs_drake.synthesis.h2_design`) on
    :func:`design_linearisation` of ``corner`` with the weights file ``weights`` (None:
    ``h2_quarter_car.yaml``)."""
    return design_h2(design_linearisation(corner), load_h2_weights(weights or None))


def mpc_savgs_design(corner: str | Path | Corner = "rear", params: str | Path | None = None):
    """MPC-SAVGS: the constrained MPC (:mod:`savgs_drake.synthesis.mpc_design`) on
    :func:`design_linearisation` of ``corner`` with the MPC file ``params`` (None:
    ``mpc_quarter_car.yaml``), its model, cost and estimator H2-SAVGS's."""
    return design_mpc(design_linearisation(corner), load_mpc_params(params or None))


@dc.dataclass
class AxleDesigns:
    """Q1-SAVGS: one quarter-car design per axle, each applied at both of its corners."""

    front: HinfDesign
    rear: HinfDesign

    def of(self, corner: str) -> HinfDesign:
        """The design of ``corner`` (``front_left`` ... or an axle name)."""
        return getattr(self, corner.split("_")[0])


def q1_savgs_design() -> AxleDesigns:
    """Q1-SAVGS (seed 4.4.2, method 1): the chapter-4 weights on each axle's corner at 90 deg,
    its damper at its slope at rest (:func:`at_rest_corner`)."""
    return AxleDesigns(*(quarter_car_design(axle, linearisation=linearise(at_rest_corner(axle), 90.0))
                         for axle in AXLES))


def design_fcl():
    """The F-SAVGS synthesis plant: our FCL at 90 deg in road-height form, its dampers at their
    slope at rest (:func:`at_rest_corner`)."""
    return linearise_full_car(90.0, road_input="height", front=at_rest_corner("front"),
                              rear=at_rest_corner("rear"))


def full_car_design(weights: str | Path | None = None, *, fcl=None):
    """F-SAVGS: the design on our FCL (road-height form, ``fcl``: computed when None, its dampers
    at their slope at rest, :func:`at_rest_corner`) at 90 deg with the weights file ``weights``
    (None: ``hinf_full_car.yaml``)."""
    fcl = design_fcl() if fcl is None else fcl
    return design_full_car(fcl, load_full_car_weights(weights or None))


def full_car_h2_design(weights: str | Path | None = None, *, fcl=None):
    """F-H2-SAVGS: the H2 design (:mod:`savgs_drake.synthesis.h2_full_car`) on F-SAVGS's synthesis
    plant (``fcl``: :func:`design_fcl` when None) with the weights file ``weights`` (None:
    ``h2_full_car.yaml``)."""
    fcl = design_fcl() if fcl is None else fcl
    return design_full_car_h2(fcl, load_h2_full_car_weights(weights or None))


def full_car_preview_design(params: str | Path | None = None, *, fcl=None,
                            speed_kmh: float | None = None):
    """F-H2-PREVIEW-SAVGS: the wheelbase-preview H2 design
    (:mod:`savgs_drake.synthesis.h2_preview`) on F-SAVGS's synthesis plant (``fcl``:
    :func:`design_fcl` when None) with the preview file ``params`` (None:
    ``h2_preview_full_car.yaml``), for ``speed_kmh`` (None: the file's design speed)."""
    return design_wheelbase_preview(design_fcl() if fcl is None else fcl,
                                    _preview_params(params, speed_kmh))


def _preview_params(params, speed_kmh):
    """The preview file ``params`` (None: the packaged one) at ``speed_kmh`` (None: its own)."""
    p = load_preview_params(params or None)
    return p if speed_kmh is None else dc.replace(p, design_speed_kmh=float(speed_kmh))


def full_car_look_ahead_design(params: str | Path | None = None, *, fcl=None,
                               speed_kmh: float | None = None):
    """F-H2-SENSOR-PREVIEW-SAVGS: the look-ahead preview H2 design
    (:func:`savgs_drake.synthesis.h2_preview.design_look_ahead_preview`) on F-SAVGS's synthesis
    plant with the preview file ``params`` (None: ``h2_preview_full_car.yaml``) and the car's
    ``road_sensor.yaml``, for ``speed_kmh`` (None: the file's design speed)."""
    return design_look_ahead_preview(design_fcl() if fcl is None else fcl,
                                     _preview_params(params, speed_kmh))


@dc.dataclass
class FeSavgsDesign:
    """FE-SAVGS: the H-infinity design on the FECL and each axle's alpha/beta conversion table."""

    hinf: FeDesign
    tables: dict
    """axle -> :class:`savgs_drake.systems.link_conversion.ConversionTable`."""
    fecl: Fecl


def fe_savgs_design(weights: str | Path | None = None, *, table_step_deg: float = 2.0) -> FeSavgsDesign:
    """FE-SAVGS on the FECL of our plant at 90 deg, with the weights file ``weights`` (None: the
    set used, ``hinf_fe_savgs.yaml``; the seed 6.2.2 set is ``hinf_fe_savgs_thesis.yaml``), and
    the full car's corners' conversion tables from the Drake kinematics."""
    model = fecl(fecl_parameters(90.0))
    v = load_vehicle()
    params = full_car_corner_params(v, load_corner("front"), load_corner("rear"))
    tables = {a: ConversionTable.from_equivalent(equivalent_properties(
        make_corner_plant(params[a])[1], 90.0, table_step_deg=table_step_deg)) for a in params}
    return FeSavgsDesign(design_fe_savgs(model, load_fe_weights(weights or None)), tables, model)


Q2_DESIGN_RELAXATION = 1.3
"""Q2-SAVGS's central controllers sit 30 % above the optimal gamma, not 10 %: the QECL leaves
out the hub and linkage dynamics the link's loop through the damper meets above 50 Hz, and at
1.1 x the optimum the full car kept 1.5 % damping there with the dampers at rest x1.2 and a disk
margin of 0.18 for all loops at once; at 1.3 x: 10.8 % and 0.49 (measured,
tests/test_stability.py). On the corner linearisation (Q1-SAVGS) the damper at rest does it."""


@dc.dataclass
class Q2SavgsDesign:
    """Q2-SAVGS (seed Table 3.7): per axle, the chapter-4 design on that corner's QECL (its input
    the equivalent link rate at the trim, v = -z_lin rate / alpha_trim, so the chapter-4 weights
    keep their meaning), the alpha/beta table and alpha at the trim."""

    hinf: dict
    tables: dict
    alpha_trim: dict


def q2_savgs_design(weights: str | Path | None = None) -> Q2SavgsDesign:
    """Q2-SAVGS on the QECL of each axle's corner, its damper the chapter-4 road equivalent, at
    :data:`Q2_DESIGN_RELAXATION` x the optimal gamma."""
    hinf, tables, alpha = {}, {}, {}
    for axle in AXLES:
        params = design_corner(axle)
        eq = equivalent_properties(make_corner_plant(params)[1], 90.0, table_step_deg=2.0)
        A, B, C, D = qecl(params.sprung_mass_kg, params.unsprung_mass_kg, eq.k_eq_N_per_m,
                          eq.c_eq_Ns_per_m, params.tyre.stiffness_N_per_m,
                          params.tyre.damping_Ns_per_m)
        a = eq.alpha_m_per_rad
        scale = np.diag([1.0, 1.0, -a])  # z_lin rate = -alpha v
        lin = LinearCorner(corner=f"{axle}, QECL", angle_deg=90.0, A=A, B=B @ scale, C=C,
                           D=D @ scale, inputs=["road_height_rate_m_per_s", "external_force_N",
                                                "link_rate_rad_per_s"],
                           outputs=list(QECL_OUTPUTS), discrete=None)
        hinf[axle] = design_quarter_car(lin, load_weights(weights or None),
                                        relax=Q2_DESIGN_RELAXATION)
        tables[axle] = ConversionTable.from_equivalent(eq)
        alpha[axle] = a
    return Q2SavgsDesign(hinf, tables, alpha)


@dc.dataclass
class FeMuSavgsDesign(FeSavgsDesign):
    """FE-MU-SAVGS: FE-SAVGS's framework (FECL, conversion tables) with the D-K design
    (:mod:`savgs_drake.synthesis.mu_synthesis`) in place of the H-infinity one: ``hinf`` holds
    the mu controller on the same generalised plant, ``h_infinity`` the design it started from."""

    mu: MuSynthesis = None
    h_infinity: FeDesign = None


def fe_mu_savgs_design(weights: str | Path | None = None, uncertainty: str | Path | None = None, *,
                       fe: FeSavgsDesign | None = None) -> FeMuSavgsDesign:
    """mu-synthesis from FE-SAVGS of ``weights`` (or ``fe``, already computed) over the
    uncertainty of ``uncertainty`` (None: ``uncertainty.yaml``; payload 0..+20 % of the sprung
    mass, dampers 0.8..1.2): D-K with the actuators' blocks in the K steps, accepted by the mixed
    mu_RP over every block (:func:`~savgs_drake.synthesis.mu_synthesis.dk_iteration`)."""
    from savgs_drake.analysis.robust import UncertaintyRequest, full_car_case
    from savgs_drake.linear.uncertainty import load_uncertainty

    fe = fe or fe_savgs_design(weights)
    case = full_car_case("fe-mu-savgs", fe.hinf, fe.fecl, UncertaintyRequest(load_uncertainty(uncertainty)))
    mu = dk_iteration(case, fe.hinf.K_inf, gamma_max=fe.hinf.weights.gamma_max,
                      iterations=FE_DK_ITERATIONS, real_blocks=MU_REAL_BLOCKS_IN_K_STEP,
                      label="the full car (FECL, FE-MU-SAVGS)")
    hinf = with_controller(fe.hinf, mu.K, iterations=len(mu.steps) - 1)
    return FeMuSavgsDesign(hinf, fe.tables, fe.fecl, mu, fe.hinf)


FE_DK_ITERATIONS = 1
"""One D-K step for the full car: a second did not lower the mixed mu_RP (measured on the D-K
grid: FE-SAVGS 1.129 -> 1.097 at the first step, 1.151 at the second; FE-PID-SAVGS 1.051 ->
1.046 -> 1.048; with four steps and an earlier fit weighting FE-SAVGS went 1.106 -> 1.082 ->
1.131 -> 1.200 -> 1.150), and each step costs ~35 s on the 58-state plant."""
MU_REAL_BLOCKS_IN_K_STEP = False
"""The D-K K steps see the actuators' complex blocks only: with the real parameters scaled as
complex ones too, the K steps lowered the all-complex bound and raised the mixed mu_RP the
acceptance measures (measured: QA-SAVGS 1.164 -> 1.170 at the first step, FE-SAVGS 1.106 ->
1.280); with the actuators only, both cars' mixed mu_RP fell (README, "Robust by design")."""


@dc.dataclass
class FePidSavgsDesign:
    """FE-PID-SAVGS (seed 7.1): the FE-SAVGS design and the attitude PID's gains."""

    fe: FeSavgsDesign
    pid: AttitudePid


def fe_pid_savgs_design(weights: str | Path | None = None, pid: str | Path | None = None, *,
                        fe: FeSavgsDesign | None = None) -> FePidSavgsDesign:
    """FE-SAVGS of ``weights`` (None: ``hinf_fe_pid_savgs.yaml``, the chapter-6 set with the
    heavier tracking weight whose header gives the measured trade; or ``fe``, already computed)
    with the PID gains of ``pid`` (None: ``attitude_pid.yaml``)."""
    return FePidSavgsDesign(fe or fe_savgs_design(weights or models_dir() / "hinf_fe_pid_savgs.yaml"),
                            load_attitude_pid(pid))


def fe_mu_pid_savgs_design(weights: str | Path | None = None, pid: str | Path | None = None,
                           uncertainty: str | Path | None = None) -> FePidSavgsDesign:
    """FE-MU-PID-SAVGS: FE-PID-SAVGS with the mu design (:func:`fe_mu_savgs_design`) from its
    own FE set (``hinf_fe_pid_savgs.yaml`` unless ``weights``) in place of the H-infinity one."""
    fe = fe_savgs_design(weights or models_dir() / "hinf_fe_pid_savgs.yaml")
    return FePidSavgsDesign(fe_mu_savgs_design(uncertainty=uncertainty, fe=fe), load_attitude_pid(pid))
