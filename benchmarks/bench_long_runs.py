"""Benchmark: long and many (issue 12). A sweep of ``--cases`` short full-car cases in one process,
its resident memory read after every case (growth per case: the slope of a least-squares line
through cases ``--warmup``..N, so the first cases' one-off caches do not count), and one long
run of ``--long-length-m`` (10 km by default) with its wall time, peak memory and logged bytes.

Run: ``python benchmarks/bench_long_runs.py [--scheme fe-savgs] [--cases 100]
[--case-length-m 30] [--long-length-m 10000]``; prints JSON. ``--long-length-m 0`` skips the
long run.
"""

import argparse
import json
import os
import resource
import time

import numpy as np
from savgs_drake.diagrams.full_car import FullCarConfig, FullCarRoadConfig

from savgs_drake.studies.designs import prepare_full_car
from savgs_drake.studies.full_car import simulate_full_car
from savgs_drake.studies.sweep import sweep_case, sweep_configs


def rss_mb() -> float:
    """This process's resident memory now (MB)."""
    with open("/proc/self/statm") as f:
        pages = int(f.read().split()[1])
    return pages * os.sysconf("SC_PAGE_SIZE") / 1e6


def peak_rss_mb() -> float:
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1e3


def many(scheme, cases, length_m, warmup) -> dict:
    configs = sweep_configs([scheme], "A", list(range(cases)), [100.0], length_m)
    design = prepare_full_car(FullCarConfig(scheme=scheme, road=FullCarRoadConfig(kind="flat")))[1]
    rss, t0 = [], time.perf_counter()
    for cfg in configs:
        sweep_case(cfg, design)
        rss.append(rss_mb())
    k = np.arange(warmup, cases)
    slope = float(np.polyfit(k, np.asarray(rss)[warmup:], 1)[0]) if cases - warmup >= 2 else None
    return {"cases": cases, "case_length_m": length_m, "wall_s": time.perf_counter() - t0,
            "rss_mb_after_case": {str(i + 1): round(rss[i], 1) for i in sorted({0, warmup - 1,
                                                                                cases // 2, cases - 1})},
            "rss_growth_kb_per_case": None if slope is None else 1e3 * slope}


def long(scheme, length_m) -> dict:
    cfg = FullCarConfig(scheme=scheme, road=FullCarRoadConfig(kind="A", length_m=length_m))
    trim, design = prepare_full_car(cfg)
    before, t0 = rss_mb(), time.perf_counter()
    run = simulate_full_car(cfg, trim=trim, design=design)
    wall = time.perf_counter() - t0
    logged = sum(v.nbytes for v in run.signals.values())
    m = run.metrics
    return {"length_m": length_m, "simulated_s": cfg.road.duration_s, "wall_s": wall,
            "sim_s_per_wall_s": cfg.road.duration_s / wall, "rss_mb_before": before,
            "peak_rss_mb": peak_rss_mb(), "logged_signals_mb": logged / 1e6,
            "samples": int(run.time_s.size),
            "rms_heave_acceleration_m_per_s2": m["rms_heave_acceleration_m_per_s2"],
            "limits_violated": m["limits_violated"]}


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scheme", default="fe-savgs")
    parser.add_argument("--cases", type=int, default=100)
    parser.add_argument("--case-length-m", type=float, default=30.0)
    parser.add_argument("--warmup", type=int, default=10)
    parser.add_argument("--long-length-m", type=float, default=10000.0)
    args = parser.parse_args(argv)
    out = {"scheme": args.scheme,
           "many": many(args.scheme, args.cases, args.case_length_m, min(args.warmup, args.cases))}
    if args.long_length_m > 0:
        out["long"] = long(args.scheme, args.long_length_m)
    print(json.dumps(out, indent=2))


if __name__ == "__main__":
    main()
