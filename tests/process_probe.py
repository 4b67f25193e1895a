"""A case light enough to spawn many processes for (no pydrake import): its argument and the PID
of the process that ran it."""

import os


def argument_and_pid(x):
    return x, os.getpid()
