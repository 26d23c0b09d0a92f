"""Refusals in the Python layer's own words.

The C++ library names a refused parameter by its own name or by the command line's option
("d-over-D", "u-final"); a Python caller gave ``d_over_D`` or ``final_speed``. Each
wrapped function maps the library's names to its own parameters, so that a ValueError
starts with the name the caller wrote.
"""
import functools


def speaks_python(names):
    """Decorate a function so that a ValueError "LIBRARY_NAME: reason" is raised again as
    "PYTHON_NAME: reason" for each LIBRARY_NAME in ``names``."""
    def wrap(function):
        @functools.wraps(function)
        def call(*args, **kwargs):
            try:
                return function(*args, **kwargs)
            except ValueError as error:
                name, separator, reason = str(error).partition(": ")
                if separator and name in names:
                    raise ValueError(f"{names[name]}: {reason}") from None
                raise
        return call
    return wrap
