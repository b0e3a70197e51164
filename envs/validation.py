"""The one check of numeric configuration fields (positive, non-negative, integer), for every layer."""

from __future__ import annotations

import math

import numpy as np


def check_number(value, name: str, lo: float = 0.0, strict: bool = True, integer: bool = False):
    """``value`` if it is a finite number above ``lo`` (``>= lo`` when not ``strict``), an integer when
    ``integer``; otherwise ``ValueError("<name> = <value>: must be a finite number > 0")`` and the like.
    A bool is not a number here, and neither is a string."""
    ok_type = isinstance(value, (int, np.integer)) if integer else isinstance(value, (int, float, np.number))
    if isinstance(value, bool) or not ok_type or not math.isfinite(float(value)) \
            or (float(value) <= lo if strict else float(value) < lo):
        kind = "an integer" if integer else "a finite number"
        raise ValueError(f"{name} = {value!r}: must be {kind} {'>' if strict else '>='} {lo:g}")
    return value


def check_fields(obj, names, lo: float = 0.0, strict: bool = True, integer: bool = False) -> None:
    """:func:`check_number` on each attribute ``names`` of a config object (named ``<Class>.<field>``)."""
    for name in names:
        check_number(getattr(obj, name), f"{type(obj).__name__}.{name}", lo=lo, strict=strict, integer=integer)
