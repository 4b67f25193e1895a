"""Benchmark: long and many (issue 12), three parts (``--parts``):

* ``many``: ``--cases`` short full-car cases in this process, its resident memory read after every
  case; growth per case is the slope of a least-squares line through cases ``--warmup``..N (the
  first cases' one-off caches do not count). pydrake keeps every diagram built, so this grows;
* ``recycled``: the same cases as a sweep runs them (:func:`savgs_drake.studies.parallel.map_cases`
  with ``recycle_after``): this process's memory before and after, and each worker's memory after
  each case, which the restarts bound;
* ``long``: one run of ``--long-length-m`` (10 km by default): wall time, peak memory, logged bytes.

Run: ``python benchmarks/bench_long_runs.py [--parts many,recycled,long] [--scheme fe-savgs]
[--cases 100] [--case-length-m 30] [--long-length-m 10000]``; prints JSON.
"""

import argparse
import json
import os
import resource
import time

import numpy as np
from savgs_drake.diagrams.full_car import FullCarConfig, FullCarRoadConfig

from savgs_drake.studies.designs import prepare_full_car, scheme_design
from savgs_drake.studies.full_car import simulate_full_car
from savgs_drake.studies.parallel import map_cases
from savgs_drake.studies.sweep import RECYCLE_AFTER_CASES, sweep_case, sweep_configs


def rss_mb() -> float:
    """This process's resident memory now (MB)."""
    with open("/proc/self/statm") as f:
        pages = int(f.read().split()[1])
    return pages * os.sysconf("SC_PAGE_SIZE") / 1e6


def peak_rss_mb() -> float:
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1e3


def many(scheme, cases, length_m, warmup) -> dict:
    configs = sweep_configs([scheme], "A", list(range(cases)), [100.0], length_m)
    design = scheme_design(scheme, "full").design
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


def _case_and_memory(config, design):
    sweep_case(config, design)
    return rss_mb()


def recycled(scheme, cases, length_m, recycle_after) -> dict:
    configs = sweep_configs([scheme], "A", list(range(cases)), [100.0], length_m)
    design = scheme_design(scheme, "full").design
    before, t0 = rss_mb(), time.perf_counter()
    worker = map_cases(_case_and_memory, [(c, design) for c in configs], workers=1, progress=False,
                       recycle_after=recycle_after)
    return {"cases": cases, "recycle_after": recycle_after, "wall_s": time.perf_counter() - t0,
            "main_rss_mb_before": before, "main_rss_mb_after": rss_mb(),
            "worker_rss_mb_max": max(worker), "worker_rss_mb_min": min(worker),
            "worker_rss_mb_after_case": {str(i + 1): round(worker[i], 1)
                                         for i in sorted({0, recycle_after - 1, recycle_after,
                                                          cases - 1}) if i < cases}}


def long(scheme, length_m) -> dict:
    cfg = FullCarConfig(scheme=scheme, road=FullCarRoadConfig(kind="A", length_m=length_m))
    prepared = prepare_full_car(cfg)
    before, t0 = rss_mb(), time.perf_counter()
    run = simulate_full_car(cfg, prepared)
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
    parser.add_argument("--parts", default="many,recycled,long")
    args = parser.parse_args(argv)
    parts = args.parts.split(",")
    out = {"scheme": args.scheme}
    if "many" in parts:
        out["many"] = many(args.scheme, args.cases, args.case_length_m, min(args.warmup, args.cases))
    if "recycled" in parts:
        out["recycled"] = recycled(args.scheme, args.cases, args.case_length_m, RECYCLE_AFTER_CASES)
    if "long" in parts:
        out["long"] = long(args.scheme, args.long_length_m)
    print(json.dumps(out, indent=2))


if __name__ == "__main__":
    main()
