"""Cases light enough to spawn worker processes for (no pydrake import in the worker)."""

import os


def argument_and_pid(x):
    """The argument and the PID of the process that ran the case."""
    return x, os.getpid()


def fails_on_2(x):
    if x == 2:
        raise ValueError("case 2 is bad")
    return x
