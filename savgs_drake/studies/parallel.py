"""Run independent study cases on ``dask.distributed``, with a progress bar.

Every case is a deterministic function of its arguments (random roads take explicit seeds), so the
results do not depend on where or in which order they run: :func:`map_cases` returns them in the
order of ``cases``, bit for bit the same as a serial loop (tests/test_parallel.py). ``workers = 1``
without a scheduler runs in this process (no cluster); otherwise a ``LocalCluster`` of ``workers``
single-threaded processes is started for the call, or ``scheduler`` (an address such as
``tcp://host:8786``) names an existing cluster. Each worker builds its own diagrams, trims and
syntheses (cached per process). A failed case raises its error after the others have finished.
"""

import os

from savgs_drake.params import ParameterError

WORKER_ENV = {"OPENBLAS_NUM_THREADS": "1", "OMP_NUM_THREADS": "1", "MKL_NUM_THREADS": "1"}
"""One BLAS thread per worker process: the cores are the workers'."""


def default_workers() -> int:
    return max(1, os.cpu_count() or 1)


def _bar(total, desc, enabled):
    from tqdm import tqdm

    return tqdm(total=total, desc=desc, disable=not enabled, unit="case", leave=False)


def map_cases(fn, cases, *, workers: int | None = None, scheduler: str | None = None,
              progress: bool = True, desc: str = "cases"):
    """``[fn(*case) for case in cases]`` on a dask cluster (module docstring)."""
    cases = [tuple(c) for c in cases]
    workers = default_workers() if workers is None else int(workers)
    if workers < 1:
        raise ParameterError(f"workers = {workers!r} is outside the allowed range [1, inf)")
    if scheduler is None and workers == 1:
        out = []
        with _bar(len(cases), desc, progress) as bar:
            for case in cases:
                out.append(fn(*case))
                bar.update()
        return out
    from dask.distributed import Client, LocalCluster, as_completed

    cluster = None
    if scheduler is None:
        cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                               dashboard_address=None, env=WORKER_ENV)
    client = Client(cluster if cluster is not None else scheduler)
    try:
        futures = [client.submit(fn, *case, pure=False) for case in cases]
        with _bar(len(cases), desc, progress) as bar:
            for _ in as_completed(futures):
                bar.update()
        errors = [f for f in futures if f.status == "error"]
        if errors:
            errors[0].result()  # raises the first failed case's error
        return client.gather(futures)
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
