"""The toolbox's own exception for bad input, in a module that imports nothing, so that the
command line can name it before its first heavy import (``savgs_drake.cli``)."""


class ParameterError(ValueError):
    """A parameter file is missing a key, has an unknown one, or a value is outside its allowed range;
    the message names the file and the key (and the value and the range)."""
