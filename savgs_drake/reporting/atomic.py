"""Atomic file writers: every output goes through a temporary file in the same folder and a
rename, so a reader never sees a half-written file."""

import os
import tempfile
from pathlib import Path

import numpy as np


def atomic_write_text(path: Path, text: str):
    """Write ``text`` to ``path`` through a temporary file and a rename."""
    path = Path(path)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=path.name, suffix=".tmp")
    try:
        with os.fdopen(fd, "w") as f:
            f.write(text)
        os.replace(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.remove(tmp)


def atomic_save_npz(path: Path, **arrays):
    """Write ``arrays`` to the .npz file ``path`` through a temporary file and a rename."""
    path = Path(path)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.stem}", suffix=".npz")
    os.close(fd)
    try:
        np.savez(tmp, **arrays)
        os.replace(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.remove(tmp)


def save_signals(path: Path, time_s, signals: dict):
    """Every logged signal of a run under its port name, beside ``time_s`` (SI, one row per
    sample; multi-row logs keep their rows)."""
    atomic_save_npz(path, time_s=np.asarray(time_s), **{k: np.asarray(v) for k, v in signals.items()})


def atomic_savefig(fig, path: Path, dpi: int = 110):
    """Save a matplotlib figure through a temporary file and a rename, then close it."""
    import matplotlib.pyplot as plt

    path = Path(path)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.stem}", suffix=path.suffix)
    os.close(fd)
    try:
        fig.savefig(tmp, dpi=dpi)
        os.replace(tmp, path)
    finally:
        plt.close(fig)
        if os.path.exists(tmp):
            os.remove(tmp)
