"""Run independent study cases on ``dask.distributed`` (recycled workers: process pools), with a
progress bar.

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
that are replaced by fresh ones after every ``N * workers`` cases, so a long sweep's memory stays
bounded: each such batch runs on a fresh pool of spawned processes (the standard library's
``ProcessPoolExecutor``). dask's ``Client.restart`` gave up on a worker that took long to come back
on a loaded machine (a 120 s timeout, then a closed nanny and a hung call).
"""

import contextlib
import dataclasses as dc
import logging
import os
from collections.abc import Callable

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


SCHEDULER_TIMEOUT_S = 10.0
"""How long an existing scheduler may take to accept the connection and to send its handshake
(:func:`check_scheduler`), and (x3) dask's own connect in the run."""
HANDSHAKE_MAX_BYTES = 1 << 20
"""The largest first message a dask scheduler is believed to send (its handshake is ~100 bytes)."""


def _recv_exactly(sock, n: int, deadline: float) -> bytes:
    import time

    data = b""
    while len(data) < n:
        sock.settimeout(max(1e-3, deadline - time.monotonic()))
        chunk = sock.recv(n - len(data))
        if not chunk:
            raise ConnectionError("the connection was closed")
        data += chunk
    return data


def check_scheduler(address: str, *, flag: str = "scheduler", timeout_s: float | None = None) -> str:
    """``address`` (``tcp://HOST:PORT`` or ``HOST:PORT``) as dask's ``tcp://`` form, once a dask
    scheduler there has answered: its handshake (a length-prefixed msgpack frame that the
    scheduler sends first) read within ``timeout_s`` (None: ``SCHEDULER_TIMEOUT_S``) and
    decoded. ParameterError, one line naming ``flag``, for a malformed address, a refused or
    timed-out connection, a server that accepts and stays silent (dask's own connect would wait
    forever), and one that speaks another protocol (dask would take its first 8 bytes for a
    frame length: 3 EiB for "HTTP/1.1")."""
    import re
    import socket
    import struct
    import time

    m = re.fullmatch(r"(?:tcp://)?(\[[0-9A-Fa-f:.]+\]|[A-Za-z0-9_.-]+):(\d{1,5})", address or "")
    if m is None or not 0 < int(m.group(2)) < 65536:
        raise ParameterError(f"{flag} = {address!r} is not a dask scheduler address "
                             "(tcp://HOST:PORT, PORT 1..65535)")
    host, port = m.group(1).strip("[]"), int(m.group(2))
    timeout_s = SCHEDULER_TIMEOUT_S if timeout_s is None else timeout_s
    deadline = time.monotonic() + timeout_s
    try:
        sock = socket.create_connection((host, port), timeout=timeout_s)
    except OSError as err:
        raise ParameterError(f"{flag} = {address!r}: cannot connect "
                             f"({err.strerror or err.__class__.__name__})") from None
    with sock:
        try:
            (size,) = struct.unpack("<Q", _recv_exactly(sock, 8, deadline))
            if not 0 < size <= HANDSHAKE_MAX_BYTES:
                raise ParameterError(f"{flag} = {address!r} answers, but not as a dask scheduler "
                                     f"(its first message claims {size} bytes)")
            body = _recv_exactly(sock, size, deadline)
        except TimeoutError:
            raise ParameterError(f"{flag} = {address!r} accepted the connection but sent nothing "
                                 f"a dask scheduler sends within {timeout_s:g} s") from None
        except OSError as err:
            raise ParameterError(f"{flag} = {address!r}: the connection failed during the "
                                 f"handshake ({err})") from None
    try:
        from distributed.protocol import loads
        from distributed.protocol.utils import unpack_frames

        info = loads(unpack_frames(body))
    except Exception:  # noqa: BLE001 - anything undecodable is not a scheduler's handshake
        info = None
    if not isinstance(info, dict) or "pickle-protocol" not in info:
        raise ParameterError(f"{flag} = {address!r} answers, but not as a dask scheduler "
                             "(its first message is not a dask handshake)")
    return f"tcp://{m.group(1)}:{port}"


def default_workers() -> int:
    return max(1, os.cpu_count() or 1)


def _bar(total, desc, enabled):
    from tqdm import tqdm

    return tqdm(total=total, desc=desc, disable=not enabled, unit="case", leave=False)


@dc.dataclass
class Runner:
    """How a study runs its cases, carried as one object instead of four arguments: ``workers``
    processes or an existing dask ``scheduler`` (:func:`map_cases`), a progress bar on the
    terminal, and ``log`` for the study's one-line progress messages."""

    workers: int = 1
    scheduler: str | None = None
    progress_bar: bool = False
    log: Callable[[str], object] = print

    def map(self, fn, cases, *, desc: str = "cases", **kw):
        """:func:`map_cases` with this runner's settings (``kw``: ``on_error``, ``recycle_after``)."""
        return map_cases(fn, cases, workers=self.workers, scheduler=self.scheduler,
                         progress=self.progress_bar, desc=desc, **kw)

    def where(self) -> str:
        """Where the cases run, for a log line: ``"2 worker(s)"`` or the scheduler's address."""
        return f"{self.workers if self.scheduler is None else self.scheduler} worker(s)"


def map_cases(fn, cases, *, workers: int | None = None, scheduler: str | None = None,
              progress: bool = True, desc: str = "cases", on_error: str = "raise",
              recycle_after: int | None = None):
    """``[fn(*case) for case in cases]`` on a dask cluster (module docstring). ``on_error``:
    ``raise`` (the first failed case's error, once every case has run) or ``return`` (a
    :class:`CaseFailure` in the failed case's place). ``recycle_after``: fresh worker
    processes after every ``recycle_after * workers`` cases (not with an external ``scheduler``)."""
    cases = [tuple(c) for c in cases]
    workers = default_workers() if workers is None else int(workers)
    if workers < 1:
        raise ParameterError(f"workers = {workers!r} is outside the allowed range [1, inf)")
    if on_error not in ("raise", "return"):
        raise ParameterError(f"on_error = {on_error!r} is not one of ['raise', 'return']")
    if recycle_after is not None and (recycle_after < 1 or scheduler is not None):
        raise ParameterError(f"recycle_after = {recycle_after!r}: a number of cases >= 1, and only "
                             "for this call's own workers (no scheduler)")
    out, errors = [], []

    def keep(result=None, error=None):
        """The next case's result, or its error (kept, and a CaseFailure in its place)."""
        if error is None:
            out.append(result)
        else:
            errors.append(error)
            out.append(CaseFailure(len(out), type(error).__name__, str(error)))

    if scheduler is None and workers == 1 and recycle_after is None:
        with _bar(len(cases), desc, progress) as bar:
            for case in cases:
                try:
                    keep(fn(*case))
                except Exception as err:  # noqa: BLE001 - every case's failure is reported
                    keep(error=err)
                bar.update()
    elif recycle_after is not None:
        _run_on_recycled_processes(fn, cases, workers, recycle_after, keep,
                                   _bar(len(cases), desc, progress))
    else:
        _run_on_cluster(fn, cases, workers, scheduler, keep, _bar(len(cases), desc, progress))
    if errors and on_error == "raise":
        raise errors[0]
    return out


@contextlib.contextmanager
def _environment(values):
    """``os.environ`` with ``values`` while the block runs (the workers spawned then inherit it)."""
    saved = {k: os.environ.get(k) for k in values}
    os.environ.update(values)
    try:
        yield
    finally:
        for k, v in saved.items():
            if v is None:
                os.environ.pop(k, None)
            else:
                os.environ[k] = v


def _run_on_recycled_processes(fn, cases, workers, recycle_after, keep, bar):
    """The cases in batches of ``recycle_after * workers``, each batch on a fresh pool of
    ``workers`` spawned processes that is shut down after it; each outcome, in order, to ``keep``.
    (Python 3.11's ``max_tasks_per_child`` hangs: its replacement process never comes.)"""
    import multiprocessing
    from concurrent.futures import ProcessPoolExecutor, as_completed

    import cloudpickle

    batch = recycle_after * workers
    with _environment(WORKER_ENV), bar:
        for start in range(0, len(cases), batch):
            with ProcessPoolExecutor(max_workers=workers,
                                     mp_context=multiprocessing.get_context("spawn")) as pool:
                done = [pool.submit(_call_pickled, cloudpickle.dumps((fn, case)))
                        for case in cases[start:start + batch]]
                for _ in as_completed(done):
                    bar.update()
            for f in done:
                error = f.exception()
                if error is None:
                    keep(cloudpickle.loads(f.result()))
                else:
                    keep(error=error)


def _call_pickled(payload: bytes) -> bytes:
    """``fn(*case)`` of a cloudpickled ``(fn, case)``, its result cloudpickled: the designs hold
    python-control state spaces, whose lambdas the pool's plain pickle refuses (dask's cloudpickle
    takes them)."""
    import cloudpickle

    fn, case = cloudpickle.loads(payload)
    return cloudpickle.dumps(fn(*case))


def _run_on_cluster(fn, cases, workers, scheduler, keep, bar):
    """The cases on a ``LocalCluster`` of ``workers`` (or ``scheduler``); each outcome, in order,
    to ``keep``. While the cluster lives, distributed logs only errors, in this process (its
    loggers, and ``silence_logs`` on the cluster's handlers) and in the worker processes it spawns
    (``DASK_LOGGING__DISTRIBUTED``, read when they import distributed): a run prints only the
    study's progress, not the nanny's and workers' warnings (a worker killed at close, an event
    loop unresponsive on a loaded machine). The scheduler's HTTP routes (there is no dashboard)
    take a free local port, so a second cluster on the machine does not warn about 8787."""
    from dask.distributed import Client, LocalCluster, as_completed

    quiet = logging.ERROR
    names = ["distributed", *(n for n in logging.root.manager.loggerDict if n.startswith("distributed."))]
    levels = {n: logging.getLogger(n).level for n in names}
    with contextlib.ExitStack() as stack:
        stack.callback(lambda: [logging.getLogger(n).setLevel(v) for n, v in levels.items()])
        for n, v in levels.items():
            logging.getLogger(n).setLevel(max(v, quiet))
        cluster = None
        if scheduler is None:
            stack.enter_context(_environment({"DASK_LOGGING__DISTRIBUTED": "error"}))
            cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                                   dashboard_address=None, env=WORKER_ENV, silence_logs=quiet,
                                   scheduler_kwargs={"dashboard_address": "127.0.0.1:0"})
            stack.callback(cluster.close)
        client = Client(cluster if cluster is not None else scheduler,
                        timeout=3 * SCHEDULER_TIMEOUT_S)
        stack.callback(client.close)
        with bar:
            done = [client.submit(fn, *case, pure=False) for case in cases]
            for _ in as_completed(done):
                bar.update()
            for f in done:
                if f.status == "error":
                    keep(error=f.exception())
                else:
                    keep(f.result())
