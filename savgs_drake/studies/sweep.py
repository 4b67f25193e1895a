"""``savgs-drake sweep``: many full-car cases (schemes x seeds x speeds) on one ISO road class.

The designs are computed once per scheme, in this process, and passed to the cases; the cases run
on dask worker processes (:mod:`savgs_drake.studies.parallel`), restarted after every
``RECYCLE_AFTER_CASES`` cases each (pydrake keeps every diagram a process builds). Each case
returns its scalar figures only, never its signals, so a long sweep's memory does not grow with
the number of cases (``benchmarks/bench_long_runs.py`` measures it). A case that fails (a
diverged run, a broken trim) is reported in its row with its error; the others still run to the
end.
"""

import itertools

from savgs_drake import validate as check
from savgs_drake.diagrams.full_car import FullCarConfig, FullCarRoadConfig
from savgs_drake.studies.designs import prepare_full_car, scheme_design
from savgs_drake.studies.full_car import simulate_full_car
from savgs_drake.studies.parallel import CaseFailure, Runner

FIGURES = ("rms_heave_acceleration_m_per_s2", "rms_pitch_acceleration_rad_per_s2",
           "rms_roll_acceleration_rad_per_s2", "mci_rad_per_s2", "rci_m_per_s2", "rhi_m",
           "power_mean_W", "power_peak_W", "limits_violated", "violations")
"""What a sweep keeps of each run."""
RECYCLE_AFTER_CASES = 20
"""Cases per worker process before it is restarted (about 10 MB each stays in a process)."""


def sweep_configs(schemes, road, seeds, speeds_kmh, length_m, *, payload_kg=0.0,
                  damper_scale=1.0) -> list:
    """Every case's validated :class:`FullCarConfig`, schemes outermost, then speeds, then seeds;
    ParameterError (before any run) for one that cannot be scored."""
    schemes = check.items("schemes", schemes)
    for s in schemes:
        check.instance("schemes", s, str, "a list of scheme names (str)")
    seeds = check.items("seeds", seeds)
    speeds_kmh = check.items("speeds_kmh", speeds_kmh)
    out = []
    for scheme, speed, seed in itertools.product(schemes, speeds_kmh, seeds):
        cfg = FullCarConfig(scheme=scheme, road=FullCarRoadConfig(
            kind=road, seed=seed, speed_kmh=speed, length_m=length_m),
            payload_kg=payload_kg, damper_scale=damper_scale).validate()
        cfg.road.check_scored()
        out.append(cfg)
    return out


def sweep_case(config: FullCarConfig, design=None) -> dict:
    """One case's scalar figures (a top-level function, for dask workers)."""
    check.instance("config", config, FullCarConfig)
    m = simulate_full_car(config, prepare_full_car(config, design=design)).metrics
    return {k: m[k] for k in FIGURES}


def sweep(configs, *, runner: Runner | None = None) -> list:
    """Run ``configs`` (:func:`sweep_configs`) with ``runner`` (serial when None); one row per
    case: ``scheme``, ``road``, ``seed``, ``speed_kmh``, ``ok`` and the ``FIGURES``, or ``ok``
    False and ``error``."""
    configs = check.items("configs", configs)
    for c in configs:
        check.instance("configs", c, FullCarConfig, "a list of FullCarConfig (sweep_configs makes it)")
    check.optional_instance("runner", runner, Runner, "a Runner or None")
    runner = runner or Runner()
    designs = {}
    for cfg in configs:
        if cfg.scheme not in designs:
            designs[cfg.scheme] = scheme_design(cfg.scheme, "full").design
    results = runner.map(sweep_case, [(c, designs[c.scheme]) for c in configs], desc="sweep",
                         on_error="return",
                         recycle_after=None if runner.scheduler else RECYCLE_AFTER_CASES)
    rows = []
    for cfg, res in zip(configs, results, strict=True):
        row = {"scheme": cfg.scheme, "road": cfg.road.kind, "seed": cfg.road.seed,
               "speed_kmh": cfg.road.speed_kmh, "length_m": cfg.road.length_m,
               "payload_kg": cfg.payload_kg, "damper_scale": cfg.damper_scale}
        if isinstance(res, CaseFailure):
            row.update(ok=False, error=f"{res.error_type}: {res.message}")
        else:
            row.update(ok=True, **res)
        rows.append(row)
    return rows
