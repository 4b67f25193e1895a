"""Run independent study cases on ``dask.distributed``, with a progress bar.

Every case is a deterministic function of its arguments (random roads take explicit seeds), so the
results do not depend on where or in which order they run: :func:`map_cases` returns them in the
order of ``cases``, bit for bit the same as a serial loop (tests/test_parallel.py). ``workers = 1``
without a scheduler runs in this process (no cluster); otherwise a ``LocalCluster`` of ``workers``
single-threaded processes is started for the call, or ``scheduler`` (an address such as
``tcp://host:8786``) names an existing cluster. Each worker builds its own diagrams, trims and
syntheses (cached per process). A failed case raises its error after the others have finished,
or (``on_error="return"``) comes back as a :class:`CaseFailure` in its place, so a sweep reports it
and keeps the others.

Memory: pydrake 1.51 never frees a Python ``LeafSystem`` (even one with a single input port; measured
in ``benchmarks/bench_long_runs.py``), so every diagram built stays in its process, about 10 MB
per full car. ``recycle_after = N`` runs the cases on worker processes (also for ``workers = 1``)
and restarts them after every N cases each, so a long sweep's memory stays bounded.
"""

import dataclasses as dc
import os

from savgs_drake.params import ParameterError

WORKER_ENV = {"OPENBLAS_NUM_THREADS": "1", "OMP_NUM_THREADS": "1", "MKL_NUM_THREADS": "1"}
"""One BLAS thread per worker process: the cores are the workers'."""


@dc.dataclass(frozen=True)
class CaseFailure:
    """A case that raised: its arguments' position in ``cases``, the error's type and message."""

    index: int
    error_type: str
    message: str

    def __str__(self):
        return f"case {self.index}: {self.error_type}: {self.message}"


class _Outcome:
    """A finished future's status, result or exception, held in this process."""

    def __init__(self, future):
        self.status = future.status
        self._exception = future.exception() if self.status == "error" else None
        self._result = future.result() if self.status != "error" else None

    def exception(self):
        return self._exception

    def result(self):
        if self._exception is not None:
            raise self._exception
        return self._result


def default_workers() -> int:
    return max(1, os.cpu_count() or 1)


def _bar(total, desc, enabled):
    from tqdm import tqdm

    return tqdm(total=total, desc=desc, disable=not enabled, unit="case", leave=False)


def map_cases(fn, cases, *, workers: int | None = None, scheduler: str | None = None,
              progress: bool = True, desc: str = "cases", on_error: str = "raise",
              recycle_after: int | None = None):
    """``[fn(*case) for case in cases]`` on a dask cluster (module docstring). ``on_error``:
    ``raise`` (the first failed case's error, once every case has run) or ``return`` (a
    :class:`CaseFailure` in the failed case's place). ``recycle_after``: restart this call's
    worker processes after that many cases per worker (not with an external ``scheduler``)."""
    cases = [tuple(c) for c in cases]
    workers = default_workers() if workers is None else int(workers)
    if workers < 1:
        raise ParameterError(f"workers = {workers!r} is outside the allowed range [1, inf)")
    if on_error not in ("raise", "return"):
        raise ParameterError(f"on_error = {on_error!r} is not one of ['raise', 'return']")
    if recycle_after is not None and (recycle_after < 1 or scheduler is not None):
        raise ParameterError(f"recycle_after = {recycle_after!r}: a number of cases >= 1, and only "
                             "for this call's own workers (no scheduler)")
    if scheduler is None and workers == 1 and recycle_after is None:
        out, first_error = [], None
        with _bar(len(cases), desc, progress) as bar:
            for k, case in enumerate(cases):
                try:
                    out.append(fn(*case))
                except Exception as err:  # noqa: BLE001 - every case's failure is reported
                    first_error = first_error or err
                    out.append(CaseFailure(k, type(err).__name__, str(err)))
                bar.update()
        if first_error is not None and on_error == "raise":
            raise first_error
        return out
    from dask.distributed import Client, LocalCluster, as_completed

    cluster = None
    if scheduler is None:
        cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                               dashboard_address=None, env=WORKER_ENV)
    client = Client(cluster if cluster is not None else scheduler)
    batch = max(1, len(cases) if recycle_after is None else recycle_after * workers)
    try:
        futures = []
        with _bar(len(cases), desc, progress) as bar:
            for start in range(0, len(cases), batch):
                if start:
                    client.restart()  # fresh worker processes: the diagrams built are gone
                done = [client.submit(fn, *case, pure=False) for case in cases[start:start + batch]]
                for _ in as_completed(done):
                    bar.update()
                # Keep the outcomes, not the futures: a restart forgets the workers' results.
                futures += [_Outcome(f) for f in done]
        errors = [f for f in futures if f.status == "error"]
        if errors and on_error == "raise":
            errors[0].result()  # raises the first failed case's error
        return [CaseFailure(k, type(f.exception()).__name__, str(f.exception()))
                if f.status == "error" else f.result() for k, f in enumerate(futures)]
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
