"""Pydantic field types for physical quantities: a card string such as
``"72 kPa s"`` is validated and stored as its SI value (a float)."""

from __future__ import annotations

import math
import numbers
from typing import Annotated, Any

import pydantic

from foamsmc import units


def Q(dimension: str, plausible: tuple[float | None, float | None] | None = None,
      **constraints) -> type:
    """A float field read from a quantity string of ``dimension`` (see :data:`foamsmc.units.SI`).

    ``constraints`` are pydantic's numeric bounds on the SI value (``gt=0``, ...);
    ``plausible`` the (low, high) SI range of a physical value of this quantity (docs/refuses.md:
    a 1 km tool is a unit slip, not a press), refused outside with the value in the unit the
    dimension's example uses.
    """
    if dimension not in units.SI:
        raise KeyError(dimension)
    parse = pydantic.BeforeValidator(lambda v: units.parse(v, dimension))
    checks = [parse, pydantic.Field(**constraints)]
    if plausible is not None:
        checks.append(pydantic.AfterValidator(lambda v: _plausible(v, dimension, *plausible)))
    return Annotated[float, *checks,
                     pydantic.WithJsonSchema({"type": "string", "description": dimension})]


def _plausible(value: float, dimension: str, low: float | None, high: float | None) -> float:
    if (low is None or value >= low) and (high is None or value <= high):
        return value
    unit = units.EXAMPLE[dimension].split(" ", 1)[1]
    show = lambda v: units.format(v, unit, 4)
    span = (f"from {show(low)} to {show(high)}" if low is not None and high is not None
            else f"at most {show(high)}" if high is not None else f"at least {show(low)}")
    raise ValueError(f"{show(value)} is not a plausible value: expected {span} "
                     "(the physical range, docs/refuses.md; a unit slip?)")


def Number(**constraints) -> type:
    """A float field that takes a YAML number only: not a boolean (``yes`` is not 1), not a
    string (``'0.5'`` quoted, ``5 mm`` with a unit); ``constraints`` as for :func:`Q`."""
    return Annotated[float, pydantic.BeforeValidator(lambda v: _number(v, False)),
                     pydantic.Field(strict=True, **constraints)]


def Count(**constraints) -> type:
    """An integer field that takes a YAML integer only (not ``yes``, ``'3'`` or ``3.5``)."""
    return Annotated[int, pydantic.BeforeValidator(lambda v: _number(v, True)),
                     pydantic.Field(strict=True, **constraints)]


#: A boolean field that takes ``true``/``false`` only (not 1, not the text 'yes').
Flag = Annotated[bool, pydantic.BeforeValidator(lambda v: _flag(v)), pydantic.Field(strict=True)]


def _shown(v: Any) -> str:
    text = repr(v)
    return text if len(text) <= 60 else text[:60] + "..."


def _number(v: Any, integer: bool) -> Any:
    what = "a whole number" if integer else "a number"
    if isinstance(v, bool):
        raise ValueError(f"expected {what}, got the YAML boolean {str(v).lower()} (true and "
                         "false are booleans)")
    if isinstance(v, str):
        from foamsmc.config.yamlio import FLOAT, INT
        t = v.strip()
        if INT.fullmatch(t) or FLOAT.fullmatch(t):
            hint = ": a number in quotes is text; write it without quotes"
        elif t.lower() in _WORDS:
            hint = " (yes, no, on and off are text, not numbers or booleans)"
        elif t[:1].isdigit() or t[:1] in "+-.":
            hint = ": a plain number, without a unit"
        else:
            hint = ""
        raise ValueError(f"expected {what}, got the text {_shown(v)}{hint}")
    if isinstance(v, numbers.Integral):
        if integer:
            return int(v)
        try:
            return float(v)
        except OverflowError:
            raise ValueError(f"expected a finite number, got an integer of about "
                             f"{int(v.bit_length() * 0.30103) + 1} digits") from None
    if isinstance(v, numbers.Real):
        if integer:
            if not math.isfinite(v) or v != int(v):
                raise ValueError(f"expected {what}, got {_shown(v)}")
            return int(v)
        return float(v)
    if v is None:
        raise ValueError(f"expected {what}, got no value")
    raise ValueError(f"expected {what}, got {_shown(v)}")


#: YAML 1.1's words for booleans, text for foamsmc's YAML 1.2 reader (foamsmc.config.yamlio).
_WORDS = ("yes", "no", "on", "off", "y", "n")


def _flag(v: Any) -> Any:
    if not isinstance(v, bool):
        hint = (" (a switch is true or false; yes, no, on and off are not accepted)"
                if isinstance(v, str) and v.strip().lower() in _WORDS else "")
        raise ValueError(f"expected true or false, got {_shown(v)}{hint}")
    return v


class Strict(pydantic.BaseModel):
    """Base of every card and case model: unknown keys are errors, models are immutable."""

    model_config = pydantic.ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)
