"""``savgs-drake linearise --closed-loop``: a scheme's closed loop built as for a simulation, on a
flat road, at its trim, linearised (:mod:`savgs_drake.linear.closed_loop`); and the same loop
broken at the drives' link-angle references (:func:`open_loop`) for its loop gains and margins
(:func:`loop_margins`)."""

import dataclasses as dc

import control
import numpy as np

from savgs_drake.diagrams import schemes
from savgs_drake.diagrams.full_car import FullCarConfig, FullCarRoadConfig, make_full_car_diagram
from savgs_drake.diagrams.quarter_car import QuarterCarConfig, RoadConfig, make_quarter_car_diagram
from savgs_drake.diagrams.rig import LOOP_INPUT, LOOP_OUTPUT
from savgs_drake.linear.closed_loop import ClosedLoop, discrete_linearisation, linearise_diagram
from savgs_drake.params import ParameterError
from savgs_drake.studies.designs import prepare_full_car, prepare_quarter_car


def _built(car, scheme, *, damper_model, design, trim, payload_kg, damper_scale, use_cache,
           open_loop=False):
    """The scheme's diagram on a flat road, a context at its trim and the plant's step."""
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
    diagram, handles = make(config, prepare(config, design=design, trim=trim, use_cache=use_cache),
                            open_loop=open_loop)
    step = (handles.corner if car == "quarter" else handles.car_handles).time_step_s
    context = diagram.CreateDefaultContext()
    handles.start(context)
    return diagram, context, step, handles


def closed_loop(car: str, scheme: str, *, damper_model: str = "nonlinear", design=None,
                trim=None, payload_kg: float = 0.0, damper_scale: float = 1.0,
                use_cache: bool = True) -> ClosedLoop:
    """The closed loop of ``scheme`` on the ``car`` (``quarter`` or ``full``) linearised at its
    90 deg trim on a flat road. ``trim``, ``design``: computed (as for a simulation) when None;
    the design is the nominal car's, the plant carries ``payload_kg`` and ``damper_scale``."""
    diagram, context, step, _ = _built(car, scheme, damper_model=damper_model, design=design,
                                       trim=trim, payload_kg=payload_kg,
                                       damper_scale=damper_scale, use_cache=use_cache)
    return ClosedLoop(car, scheme, step, linearise_diagram(diagram, context))


def open_loop(car: str, scheme: str, *, damper_model: str = "nonlinear", design=None,
              trim=None, payload_kg: float = 0.0, damper_scale: float = 1.0,
              use_cache: bool = True) -> control.StateSpace:
    """The loop of an actuated ``scheme`` broken at the drives' link-angle references: the
    discrete H (step the plant's) from the drives' references to the scheme's, one row per corner
    (rad, deviations from the trim), so the loop closes as r_drive = r_scheme and its loop
    transfer is L = -H. Keywords as :func:`closed_loop`."""
    if not schemes.get(scheme, car).actuated:
        raise ValueError(f"scheme = {scheme!r} drives no links: it has no reference loop")
    diagram, context, step, handles = _built(car, scheme, damper_model=damper_model, design=design,
                                             trim=trim, payload_kg=payload_kg,
                                             damper_scale=damper_scale, use_cache=use_cache,
                                             open_loop=True)
    inp = diagram.GetInputPort(LOOP_INPUT)
    n = inp.size()
    inp.FixValue(context, np.full(n, np.radians(handles.trim.angle_deg)))
    A, B, C, D = discrete_linearisation(diagram, context, input_port=inp.get_index(),
                                        output_port=diagram.GetOutputPort(LOOP_OUTPUT).get_index())
    return control.ss(A, B, C, D, step)


@dc.dataclass
class Margins:
    """One loop's classical and disk margins (python-control ``stability_margins``,
    ``disk_margins``, balanced skew)."""

    loop: str
    gain_margin_db: float
    """Smallest gain change (dB, either sign: negative is a gain reduction) that destabilises."""
    phase_margin_deg: float
    """Smallest phase change that takes a gain crossover onto -1, either sign (python-control's:
    180 deg + the loop's phase there; negative: a phase lead of that much)."""
    crossover_hz: float
    """The gain crossover of ``phase_margin_deg``."""
    delay_margin_ms: float
    """The extra loop delay that destabilises (over every gain crossover)."""
    disk_margin: float
    disk_gain_margin_db: float
    disk_phase_margin_deg: float

    def as_json(self):
        """JSON-safe: a margin that does not exist (no crossover: inf; the ``all`` row's classical
        margins) is None."""
        return {k: None if isinstance(v, float) and not np.isfinite(v) else v
                for k, v in dc.asdict(self).items()}

    def describe(self) -> str:
        disk = (f"disk {self.disk_margin:.3f} ({self.disk_gain_margin_db:.2f} dB, "
                f"{self.disk_phase_margin_deg:.1f} deg)")
        if self.loop == "all":
            return f"{self.loop}: {disk}"
        phase = ("no gain crossover" if not np.isfinite(self.phase_margin_deg) else
                 f"phase {self.phase_margin_deg:.1f} deg at {self.crossover_hz:.3g} Hz, delay "
                 f"{self.delay_margin_ms:.1f} ms")
        return f"{self.loop}: gain {self.gain_margin_db:.2f} dB, {phase}, {disk}"


def _db(g):
    return float(20 * np.log10(g)) if np.isfinite(g) and g > 0 else float("inf")


def loop_margins(H: control.StateSpace, names, *, f_max_hz: float | None = None,
                 points: int = 2000) -> list:
    """Loop-at-a-time :class:`Margins` of the broken loop ``H`` (:func:`open_loop`): for each
    channel k, the loop transfer l_k = -h_kk with every other channel closed; then the same for
    all channels at once (``loop="all"``: the disk margin of the MIMO L = -H, simultaneous
    perturbations of every loop; no classical margins)."""
    n = H.ninputs
    if len(names) != n:
        raise ValueError(f"names = {list(names)!r}: one name per loop, {n} needed")
    nyquist = 0.5 / H.dt
    if f_max_hz is not None and not 0.01 < f_max_hz < nyquist:
        raise ValueError(f"f_max_hz = {f_max_hz!r} is outside the allowed range (0.01, {nyquist:g})")
    f_max = f_max_hz or 0.998 * nyquist
    omega = 2 * np.pi * np.logspace(-2, np.log10(f_max), points)
    out = []
    for k in range(n):
        others = np.diag([0.0 if i == k else 1.0 for i in range(n)])
        closed = control.feedback(H, others, sign=+1)
        lk = -closed[k, k]
        # On the frequency response: on a high-order discrete state space python-control's
        # polynomial crossovers are numerically unreliable.
        response = control.frd(control.frequency_response(lk, omega).complex.ravel(), omega)
        gms, pms, _, _, wgcs, _ = control.stability_margins(response, returnall=True)
        pm, wc = _smallest_phase_margin(pms, wgcs)
        delay_ms = _delay_margin_ms(pms, wgcs)
        dm, dgm, dpm = control.disk_margins(lk, omega)
        out.append(Margins(names[k], _smallest_db(gms), pm, wc / (2 * np.pi), delay_ms,
                           float(dm), float(dgm), float(dpm)))
    dm, dgm, dpm = control.disk_margins(-H, omega)
    out.append(Margins("all", float("nan"), float("nan"), float("nan"), float("nan"), float(dm),
                       float(dgm), float(dpm)))
    return out


def _smallest_db(gms):
    gms = [g for g in np.atleast_1d(gms) if np.isfinite(g) and g > 0]
    return min((_db(g) for g in gms), key=abs, default=float("inf"))


def _smallest_phase_margin(pms, wgcs):
    """The phase margin of smallest magnitude over every gain crossover, with its frequency."""
    pairs = [(float(p), float(w)) for p, w in zip(np.atleast_1d(pms), np.atleast_1d(wgcs), strict=True)
             if np.isfinite(p)]
    return min(pairs, key=lambda pw: abs(pw[0]), default=(float("inf"), float("nan")))


def _delay_margin_ms(pms, wgcs):
    """The smallest extra loop delay that takes some gain crossover onto -1: at crossover w with
    phase margin pm the delay turns the response by -w tau, so tau = (pm mod 360 deg) / w."""
    taus = [np.radians(float(p) % 360.0) / float(w) for p, w in zip(np.atleast_1d(pms),
                                                                    np.atleast_1d(wgcs), strict=True)
            if np.isfinite(p) and w > 0]
    return float(min(taus) * 1e3) if taus else float("inf")
