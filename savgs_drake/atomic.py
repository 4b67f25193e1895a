"""Atomic writers: every output goes through a temporary file in the same folder and a rename, so a
reader never sees a half-written file; a study's whole folder is written beside its target and
moved in at the end (:func:`atomic_folder`), so an interrupted run leaves the previous set whole.
Files get the usual mode (0666 less the umask), not the temporary file's 0600."""

import contextlib
import os
import shutil
import tempfile
from pathlib import Path

import numpy as np


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def _file_mode() -> int:
    return 0o666 & ~_umask()


@contextlib.contextmanager
def _temporary_beside(path: Path, suffix: str):
    """A hidden temporary file name beside ``path`` (removed unless renamed onto ``path``)."""
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.stem}.", suffix=suffix)
    os.close(fd)
    try:
        yield tmp
        os.chmod(tmp, _file_mode())
        os.replace(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.remove(tmp)


def atomic_write_text(path: Path, text: str):
    """Write ``text`` to ``path`` through a temporary file and a rename."""
    path = Path(path)
    with _temporary_beside(path, ".tmp") as tmp, open(tmp, "w") as f:
        f.write(text)


def atomic_save_npz(path: Path, **arrays):
    """Write ``arrays`` to the .npz file ``path`` through a temporary file and a rename."""
    path = Path(path)
    with _temporary_beside(path, ".npz") as tmp:
        np.savez(tmp, **arrays)


def save_signals(path: Path, time_s, signals: dict):
    """Every logged signal of a run under its port name, beside ``time_s`` (SI, one row per
    sample; multi-row logs keep their rows)."""
    atomic_save_npz(path, time_s=np.asarray(time_s), **{k: np.asarray(v) for k, v in signals.items()})


def atomic_savefig(fig, path: Path, dpi: int = 110):
    """Save a matplotlib figure through a temporary file and a rename, then close it."""
    import matplotlib.pyplot as plt

    path = Path(path)
    try:
        with _temporary_beside(path, path.suffix) as tmp:
            fig.savefig(tmp, dpi=dpi)
    finally:
        plt.close(fig)


@contextlib.contextmanager
def atomic_folder(out: Path):
    """Yield a new hidden folder beside ``out`` to write a whole output set into; on success its
    files move into ``out`` (a rename of the folder when ``out`` does not exist yet; otherwise
    file by file, replacing the previous run's and leaving any other file there alone); on any
    exception, Ctrl-C included, the folder is removed and ``out`` is left as it was."""
    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    tmp = Path(tempfile.mkdtemp(dir=out.parent, prefix=f".{out.name}."))
    try:
        yield tmp
        os.chmod(tmp, 0o777 & ~_umask())  # mkdtemp's is 0700
        if not out.exists():
            os.replace(tmp, out)
        else:
            for item in sorted(tmp.iterdir()):
                target = out / item.name
                if target.is_dir() and not item.is_dir():
                    shutil.rmtree(target)
                os.replace(item, target)
    finally:
        if tmp.exists():
            shutil.rmtree(tmp)
