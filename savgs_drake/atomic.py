"""Atomic writers: every output goes through a temporary file in the same folder and a rename, so a
reader never sees a half-written file; a study's whole folder is written beside its target and
moved in at the end (:func:`atomic_folder`), so an interrupted run leaves the previous set whole.
Files get the usual mode (0666 less the umask), not the temporary file's 0600.

Temporary names are ``.savgs-tmp-<pid>-<random><suffix>`` (files) and ``.savgs-tmp-<pid>-<random>``
(folders): short whatever the target's name (a legal 255-byte name still has room for them), and
recognisably ours. A writer killed outright (SIGKILL, power loss) cannot remove its temporary; the
next write into the same folder removes every one of ours whose process is gone
(:func:`remove_stale_temporaries`), and nothing else."""

import contextlib
import os
import re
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


TEMPORARY_PREFIX = ".savgs-tmp-"
"""The start of every temporary name of this module (then ``<pid>-``)."""
_OURS = re.compile(re.escape(TEMPORARY_PREFIX) + r"(\d+)-")


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:  # another user's live process
        return True
    return True


def remove_stale_temporaries(folder: Path) -> list[Path]:
    """Remove the temporaries of this module in ``folder`` whose writing process no longer runs
    (a killed ``--save``); returns what was removed. Names of any other form are never touched."""
    removed = []
    with contextlib.suppress(OSError):
        for item in Path(folder).iterdir():
            m = _OURS.match(item.name)
            if m is None or int(m.group(1)) == os.getpid() or _alive(int(m.group(1))):
                continue
            with contextlib.suppress(OSError):
                if item.is_dir() and not item.is_symlink():
                    shutil.rmtree(item)
                else:
                    item.unlink()
                removed.append(item)
    return removed


def _prefix() -> str:
    return f"{TEMPORARY_PREFIX}{os.getpid()}-"


def name_too_long(path: Path) -> str | None:
    """Why ``path``'s file name is not one the file system takes (None if it is): over its byte
    limit (``PC_NAME_MAX`` of the folder, 255 where it cannot say). Asks nothing about ``path``
    itself, on which the file system would raise."""
    path = Path(path)
    try:
        limit = os.pathconf(path.parent, "PC_NAME_MAX")
    except (OSError, ValueError):
        limit = 255
    size = len(os.fsencode(path.name))
    return f"the file name is {size} bytes, over the {limit} allowed" if size > limit else None


def probe_folder(folder: Path, suffix: str = "") -> str | None:
    """Why no file can be written in the existing folder ``folder`` (None if one can): creates
    and removes one temporary file of this module's naming."""
    try:
        fd, tmp = tempfile.mkstemp(dir=folder, prefix=_prefix(), suffix=suffix)
    except OSError as err:
        return f"cannot write in {str(folder)!r} ({err.strerror or err})"
    os.close(fd)
    os.remove(tmp)
    return None


def check_writable(path: Path) -> str | None:
    """Why the atomic writers could not write ``path`` (None if they can): a name longer than the
    file system allows, a dangling symbolic link, or a folder where no temporary file can be
    made. Checked before any work."""
    path = Path(path)
    if why := name_too_long(path):
        return why
    if path.is_symlink() and not path.exists():
        return f"it is a symbolic link to {os.readlink(path)!r}, which does not exist"
    return probe_folder(path.parent, path.suffix)


@contextlib.contextmanager
def _temporary_beside(path: Path, suffix: str):
    """A hidden temporary file name beside ``path`` (removed unless renamed onto ``path``)."""
    remove_stale_temporaries(path.parent)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=_prefix(), suffix=suffix)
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
    exception, Ctrl-C included, the folder is removed and ``out`` is left as it was. Folders
    missing on the way to ``out`` are made only on success (the temporary one sits in the
    nearest existing folder on the same file system)."""
    out = Path(out)
    base = out.parent  # the nearest existing folder: nothing is created before success
    while not base.exists():
        base = base.parent
    remove_stale_temporaries(base)
    tmp = Path(tempfile.mkdtemp(dir=base, prefix=_prefix()))
    try:
        yield tmp
        os.chmod(tmp, 0o777 & ~_umask())  # mkdtemp's is 0700
        if not out.exists():
            out.parent.mkdir(parents=True, exist_ok=True)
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
