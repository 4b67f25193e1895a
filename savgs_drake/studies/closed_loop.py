"""``savgs-drake linearise --closed-loop``: a scheme's closed loop built as for a simulation, on a
flat road, at its trim, linearised (:mod:`savgs_drake.linear.closed_loop`)."""

from savgs_drake.diagrams.full_car import FullCarConfig, FullCarRoadConfig, make_full_car_diagram
from savgs_drake.diagrams.quarter_car import QuarterCarConfig, RoadConfig, make_quarter_car_diagram
from savgs_drake.linear.closed_loop import ClosedLoop, linearise_diagram
from savgs_drake.params import ParameterError
from savgs_drake.studies.designs import prepare_full_car, prepare_quarter_car


def closed_loop(car: str, scheme: str, *, damper_model: str = "nonlinear", design=None,
                trim=None, payload_kg: float = 0.0, damper_scale: float = 1.0,
                use_cache: bool = True) -> ClosedLoop:
    """The closed loop of ``scheme`` on the ``car`` (``quarter`` or ``full``) linearised at its
    90 deg trim on a flat road. ``trim``, ``design``: computed (as for a simulation) when None;
    the design is the nominal car's, the plant carries ``payload_kg`` and ``damper_scale``."""
    variation = {"payload_kg": payload_kg, "damper_scale": damper_scale}
    if car == "quarter":
        config = QuarterCarConfig(scheme=scheme, road=RoadConfig(kind="flat", duration_s=1.0),
                                  damper_model=damper_model, **variation)
        prepare, make = prepare_quarter_car, make_quarter_car_diagram
    elif car == "full":
        config = FullCarConfig(scheme=scheme, road=FullCarRoadConfig(kind="flat"),
                               damper_model=damper_model, **variation)
        prepare, make = prepare_full_car, make_full_car_diagram
    else:
        raise ParameterError(f"car = {car!r} is not one of ['quarter', 'full']")
    diagram, handles = make(config, prepare(config, design=design, trim=trim, use_cache=use_cache))
    step = (handles.corner if car == "quarter" else handles.car_handles).time_step_s
    context = diagram.CreateDefaultContext()
    handles.start(context)
    return ClosedLoop(car, scheme, step, linearise_diagram(diagram, context))
