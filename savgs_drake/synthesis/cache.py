"""An on-disk cache of designs, keyed by the content of everything a design depends on.

A design is a pure function of the model files (``systems/models/*``: corners, vehicle, weights,
actuator, inner loop), of any weights file given by path, of the code that computes it and of the
numerical libraries' versions. :func:`design_key` hashes exactly those (a file's bytes, never its
path or modification time), so an edited YAML or a changed line of code is a new key and a stale
design is never reused, while the same content under another path is the same key.

The cache folder is ``$SAVGS_DRAKE_CACHE`` if set, else ``$XDG_CACHE_HOME/savgs-drake`` (default
``~/.cache/savgs-drake``); its ``designs/`` holds one ``<key>.pickle`` (cloudpickle: the python-control
state spaces hold lambdas) and one ``<key>.json`` (what it is, for a person) per design. Writes are
atomic, and a lock file per key makes a second process wait for the first one's design instead of
computing it again (pytest-xdist, dask workers). ``use_cache=False`` (``--no-cache``) computes and
neither reads nor writes.
"""

import dataclasses as dc
import fcntl
import functools
import hashlib
import importlib.metadata
import json
import os
import time
from collections.abc import Callable
from pathlib import Path

import cloudpickle

CACHE_ENV = "SAVGS_DRAKE_CACHE"
LIBRARIES = ("drake", "numpy", "scipy", "control", "slycot")
"""Distributions whose versions enter every key (the synthesis runs on them)."""


def cache_dir() -> Path:
    """Where designs are kept (module docstring)."""
    if os.environ.get(CACHE_ENV):
        return Path(os.environ[CACHE_ENV])
    base = os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache"
    return Path(base) / "savgs-drake"


def _hash_files(paths) -> str:
    h = hashlib.sha256()
    for p in sorted(Path(p) for p in paths):
        h.update(p.name.encode() + b"\0" + p.read_bytes() + b"\0")
    return h.hexdigest()


DESIGN_CODE = ("params.py", "thesis.py", "linear", "synthesis", "analysis")
"""What of ``savgs_drake`` a design's computation runs (with all of ``savgs_drake.systems`` and
``savgs_drake.diagrams``, where the schemes' recipes are); the studies, the reporting, the CLI and
the test helpers are not part of any design."""


@functools.cache
def code_fingerprint() -> str:
    """A hash of the source a design runs (:data:`DESIGN_CODE`, ``savgs_drake.systems``,
    ``savgs_drake.diagrams``) and of the versions of :data:`LIBRARIES` (once per process)."""
    import savgs_drake
    import savgs_drake.diagrams
    import savgs_drake.systems

    core = Path(savgs_drake.__file__).parent
    roots = [core / name for name in DESIGN_CODE]
    roots += [Path(pkg.__file__).parent for pkg in (savgs_drake.systems, savgs_drake.diagrams)]
    files = [p for r in roots for p in ([r] if r.is_file() else r.rglob("*.py"))
             if "__pycache__" not in p.parts]
    h = hashlib.sha256(_hash_files(files).encode())
    for lib in LIBRARIES:
        try:
            h.update(f"{lib}={importlib.metadata.version(lib)};".encode())
        except importlib.metadata.PackageNotFoundError:
            h.update(f"{lib}=none;".encode())
    return h.hexdigest()


def models_fingerprint() -> str:
    """A hash of every packaged model file (read at each call: a file may be edited meanwhile)."""
    from savgs_drake.params import models_dir

    return _hash_files(p for p in models_dir().iterdir() if p.is_file())


def design_key(scheme: str, options: dict) -> str:
    """The cache key of ``scheme``'s design with ``options`` (JSON-able values; a value that names
    an existing file enters by its content, not its path)."""
    def content(v):
        if isinstance(v, str | Path) and str(v) and Path(v).is_file():
            return {"file_sha256": hashlib.sha256(Path(v).read_bytes()).hexdigest()}
        return v

    data = {"scheme": scheme, "options": {k: content(v) for k, v in sorted(options.items())},
            "models": models_fingerprint(), "code": code_fingerprint()}
    return hashlib.sha256(json.dumps(data, sort_keys=True, default=str).encode()).hexdigest()[:20]


@dc.dataclass(frozen=True)
class CachedDesign:
    """A design and where it came from."""

    design: object
    key: str
    """The content hash (:func:`design_key`): the same key, the same design."""
    source: str
    """``"cache"`` (read from disk), ``"computed"`` (computed now, and written) or
    ``"computed, not cached"`` (``use_cache=False``)."""
    seconds: float
    """Wall time to compute or read it."""


def cached(scheme: str, options: dict, compute: Callable[[], object], *,
           use_cache: bool = True) -> CachedDesign:
    """``compute()``'s design for ``scheme`` with ``options``, from the cache when it holds this key
    (module docstring), else computed and stored."""
    t0 = time.perf_counter()
    key = design_key(scheme, options)
    if not use_cache:
        return CachedDesign(compute(), key, "computed, not cached", time.perf_counter() - t0)
    folder = cache_dir() / "designs"
    folder.mkdir(parents=True, exist_ok=True)
    path = folder / f"{key}.pickle"
    with open(folder / f"{key}.lock", "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        if path.is_file():
            try:
                design = cloudpickle.loads(path.read_bytes())
                return CachedDesign(design, key, "cache", time.perf_counter() - t0)
            except Exception:  # noqa: BLE001 - a truncated or foreign file is recomputed
                path.unlink()
        design = compute()
        tmp = path.with_suffix(f".tmp{os.getpid()}")
        tmp.write_bytes(cloudpickle.dumps(design))
        os.replace(tmp, path)
        info = {"scheme": scheme, "options": {k: str(v) for k, v in options.items()},
                "type": type(design).__name__, "computed_s": round(time.perf_counter() - t0, 3)}
        (folder / f"{key}.json").write_text(json.dumps(info, indent=2) + "\n")
    return CachedDesign(design, key, "computed", time.perf_counter() - t0)
