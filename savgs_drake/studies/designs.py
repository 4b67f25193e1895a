"""What one run of a config needs, computed by the caller and handed to the builders (which only
build): ``prepare_quarter_car`` and ``prepare_full_car`` load the parameters, trim the simulated
car and fetch the scheme's design from the registry (:func:`savgs_drake.diagrams.schemes.design_for`:
the scheme's own recipe in :mod:`savgs_drake.synthesis.recipes`, through the on-disk cache keyed
by content). Designs are always the nominal car's; the simulated car carries the config's payload
and damper scale."""

from savgs_drake.analysis.trim import trim as trim_corner
from savgs_drake.analysis.trim import trim_full_car
from savgs_drake.diagrams import schemes
from savgs_drake.diagrams.full_car import FullCarConfig, FullCarParams
from savgs_drake.diagrams.quarter_car import QuarterCarConfig, QuarterCarParams
from savgs_drake.diagrams.rig import Prepared
from savgs_drake.systems.corner_plant import DEFAULT_LOOP_CLOSURE


def scheme_design(scheme: str, car: str, *, weights: str = "", corner: str = "rear",
                  speed_kmh: float | None = None, use_cache: bool = True):
    """The design of ``scheme`` on ``car`` (:class:`savgs_drake.synthesis.cache.CachedDesign`);
    ``speed_kmh``: the forward speed, for a speed-dependent scheme (ignored by the others)."""
    if not schemes.get(scheme).speed_dependent:
        speed_kmh = None
    return schemes.design_for(scheme, schemes.DesignRequest(car=car, corner=str(corner),
                                                            weights=str(weights or ""),
                                                            speed_kmh=speed_kmh),
                              use_cache=use_cache)


def _with_design(params, tr, design, scheme, car, use_cache, **request) -> Prepared:
    if design is not None:
        return Prepared(params, tr, design)
    got = scheme_design(scheme, car, use_cache=use_cache, **request)
    return Prepared(params, tr, got.design, got.key, got.source)


def prepare_quarter_car(config: QuarterCarConfig, *, design=None, trim=None,
                        use_cache: bool = True) -> Prepared:
    """``config``'s :class:`Prepared`: the :class:`QuarterCarParams`, the corner's trim at its trim
    angle (unless ``trim`` is given) and (unless ``design`` is given) the scheme's design for
    ``config.corner`` with ``config.hinf_weights``."""
    params = QuarterCarParams.load(config)
    tr = trim or trim_corner(params.corner, params.corner.link.trim_angle_deg, link_drive="velocity",
                             damper_model=config.damper_model)
    return _with_design(params, tr, design, config.scheme, "quarter", use_cache,
                        corner=config.corner, weights=config.hinf_weights)


def prepare_vehicle(config, *, design=None, trim=None, use_cache: bool = True) -> Prepared:
    """The vehicle's :class:`Prepared` (``config``: a
    :class:`savgs_drake.diagrams.vehicle.VehicleConfig`): its :class:`VehicleParams`, its trim
    at rest at 90 deg and the scheme's full-car design (the designs are the FCL's)."""
    from savgs_drake.diagrams.vehicle import VehicleParams
    from savgs_drake.systems.vehicle_plant import make_vehicle_plant

    params = VehicleParams.load(config)
    tr = trim or trim_full_car(90.0, link_drive="velocity", damper_model=config.damper_model,
                               make_plant=make_vehicle_plant, model="vehicle",
                               **params.plant_kwargs())
    return _with_design(params, tr, design, config.scheme, "full", use_cache,
                        weights=config.hinf_weights, speed_kmh=config.road.forward_speed_kmh)


def prepare_full_car(config: FullCarConfig, *, front=None, rear=None, design=None, trim=None,
                     use_cache: bool = True, loop_closure: str = DEFAULT_LOOP_CLOSURE) -> Prepared:
    """``config``'s :class:`Prepared`: the :class:`FullCarParams` (``front``, ``rear``: corner
    parameters instead of the packaged ones; ``loop_closure``: how the wishbone loops are closed),
    the car's trim at 90 deg (unless ``trim`` is given) and (unless ``design`` is given) the
    scheme's design with ``config.hinf_weights``."""
    params = FullCarParams.load(config, front=front, rear=rear, loop_closure=loop_closure)
    tr = trim or trim_full_car(90.0, link_drive="velocity", damper_model=config.damper_model,
                               **params.plant_kwargs())
    return _with_design(params, tr, design, config.scheme, "full", use_cache,
                        weights=config.hinf_weights, speed_kmh=config.road.forward_speed_kmh)
