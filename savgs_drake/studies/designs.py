"""The designs and trims the schemes use, computed by the caller and passed to the diagram builders
(which only build): the chapter-4 QA-SAVGS design on the road-equivalent corner, the two axles'
designs of Q1-SAVGS, the F-SAVGS design on the FCL, Q2-, FE- and FE-PID-SAVGS on the hand-derived
models, and ``prepare_*``, everything one run of a
config needs."""

import dataclasses as dc
from pathlib import Path

import numpy as np

from savgs_drake.analysis.kinematics import equivalent_properties
from savgs_drake.analysis.trim import trim, trim_full_car
from savgs_drake.diagrams.quarter_car import QuarterCarConfig
from savgs_drake.linear.corner import LinearCorner, linearise
from savgs_drake.linear.fecl import Fecl, fecl, fecl_parameters
from savgs_drake.linear.full_car import linearise_full_car
from savgs_drake.linear.qecl import OUTPUT_NAMES as QECL_OUTPUTS
from savgs_drake.linear.qecl import qecl
from savgs_drake.params import AttitudePid, load_attitude_pid, load_corner, load_vehicle, models_dir
from savgs_drake.studies.damper_calibration import quarter_car_road_equivalent, with_damper_coefficient
from savgs_drake.synthesis.hinf import design_quarter_car, load_weights
from savgs_drake.synthesis.hinf_fe_savgs import FeDesign, design_fe_savgs, load_fe_weights
from savgs_drake.synthesis.hinf_full_car import design_full_car, load_full_car_weights
from savgs_drake.systems.corner_plant import make_corner_plant
from savgs_drake.systems.full_car_plant import full_car_corner_params
from savgs_drake.systems.link_conversion import ConversionTable


def design_damper_Ns_per_m(corner: str = "rear") -> float:
    """The damper coefficient of the chapter-4 synthesis plant: the equivalent coefficient
    -E[F v] / E[v^2] of the nonlinear passive corner on the chapter-4 random road, measured on a
    60 s record of its own seed
    (:func:`savgs_drake.studies.damper_calibration.quarter_car_road_equivalent`)."""
    return quarter_car_road_equivalent(corner)


def design_corner(corner: str = "rear", damper_Ns_per_m: float | None = None):
    """The corner parameters linearised for the chapter-4 design: the damper is the road
    equivalent (``damper_Ns_per_m``, measured by :func:`design_damper_Ns_per_m` when None)."""
    c = design_damper_Ns_per_m(corner) if damper_Ns_per_m is None else damper_Ns_per_m
    return with_damper_coefficient(load_corner(corner), c)


def design_linearisation(corner: str = "rear", damper_Ns_per_m: float | None = None):
    """The chapter-4 synthesis plant: our linearisation of :func:`design_corner` at 90 deg (the
    design, the weight sweep and the H2 bound share it)."""
    return linearise(design_corner(corner, damper_Ns_per_m), 90.0)


def quarter_car_design(corner: str = "rear", weights: str | Path | None = None, *,
                       linearisation=None):
    """QA-SAVGS: the H-infinity design on ``linearisation`` (default :func:`design_linearisation`
    of ``corner``) with the weights file ``weights`` (None: ``hinf_quarter_car.yaml``)."""
    lin = design_linearisation(corner) if linearisation is None else linearisation
    return design_quarter_car(lin, load_weights(weights or None))


def full_car_design(weights: str | Path | None = None, *, fcl=None):
    """F-SAVGS: the design on our FCL (road-height form, ``fcl``: computed when None) at 90 deg with
    the weights file ``weights`` (None: ``hinf_full_car.yaml``)."""
    fcl = linearise_full_car(90.0, road_input="height") if fcl is None else fcl
    return design_full_car(fcl, load_full_car_weights(weights or None))


@dc.dataclass
class FeSavgsDesign:
    """FE-SAVGS: the H-infinity design on the FECL and each axle's alpha/beta conversion table."""

    hinf: FeDesign
    tables: dict
    """axle -> :class:`savgs_drake.systems.link_conversion.ConversionTable`."""
    fecl: Fecl


def fe_savgs_design(weights: str | Path | None = None, *, table_step_deg: float = 2.0):
    """FE-SAVGS on the FECL of our plant at 90 deg, with the weights file ``weights`` (None: the
    set used, ``hinf_fe_savgs.yaml``; the seed 6.2.2 set is ``hinf_fe_savgs_thesis.yaml``), and
    the full car's corners' conversion tables from the Drake kinematics."""
    model = fecl(fecl_parameters(90.0))
    v = load_vehicle()
    params = full_car_corner_params(v, load_corner("front"), load_corner("rear"))
    tables = {a: ConversionTable.from_equivalent(equivalent_properties(
        make_corner_plant(params[a])[1], 90.0, table_step_deg=table_step_deg)) for a in params}
    return FeSavgsDesign(design_fe_savgs(model, load_fe_weights(weights or None)), tables, model)


@dc.dataclass
class Q2SavgsDesign:
    """Q2-SAVGS (seed Table 3.7): per axle, the chapter-4 design on that corner's QECL (its input
    the equivalent link rate at the trim, v = -z_lin rate / alpha_trim, so the chapter-4 weights
    keep their meaning), the alpha/beta table and alpha at the trim."""

    hinf: dict
    tables: dict
    alpha_trim: dict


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


def q2_savgs_design(weights: str | Path | None = None) -> Q2SavgsDesign:
    """Q2-SAVGS on the QECL of each axle's corner, its damper the chapter-4 road equivalent."""
    hinf, tables, alpha = {}, {}, {}
    for axle in ("front", "rear"):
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
        hinf[axle] = design_quarter_car(lin, load_weights(weights or None))
        tables[axle] = ConversionTable.from_equivalent(eq)
        alpha[axle] = a
    return Q2SavgsDesign(hinf, tables, alpha)


def prepare_quarter_car(config: QuarterCarConfig, *, design=None):
    """What the builder needs for ``config``: ``(trim, design)``, the corner's trim at its trim
    angle and, for QA-SAVGS, the H-infinity design of ``config.hinf_weights`` (unless given)."""
    config.validate()
    params = config.corner_params()
    tr = trim(params, params.link.trim_angle_deg, link_drive="velocity",
              damper_model=config.damper_model)
    if config.scheme == "qa-savgs" and design is None:
        design = quarter_car_design(config.corner, config.hinf_weights or None)
    return tr, design


def prepare_full_car(config, *, front=None, rear=None, design=None):
    """What the builder needs for ``config``: ``(trim, design)``: the car's trim at 90 deg and the
    scheme's design (Q1-SAVGS: both axles' quarter-car designs; F-SAVGS: the full-car design of
    ``config.hinf_weights``), unless ``design`` is given."""
    config.validate()
    tr = trim_full_car(90.0, link_drive="velocity", damper_model=config.damper_model,
                       **config.car_params(front, rear))
    if design is None and config.scheme == "q1-savgs":
        design = {axle: quarter_car_design(axle) for axle in ("front", "rear")}
    elif design is None and config.scheme == "f-savgs":
        design = full_car_design(config.hinf_weights or None)
    elif design is None and config.scheme == "q2-savgs":
        design = q2_savgs_design()
    elif design is None and config.scheme == "fe-savgs":
        design = fe_savgs_design(config.hinf_weights or None)
    elif design is None and config.scheme == "pid-savgs":
        design = load_attitude_pid()
    elif design is None and config.scheme == "fe-pid-savgs":
        design = fe_pid_savgs_design(config.hinf_weights or None)
    return tr, design


