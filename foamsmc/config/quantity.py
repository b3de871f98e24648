"""Pydantic field types for physical quantities: a card string such as
``"72 kPa s"`` is validated and stored as its SI value (a float)."""

from __future__ import annotations

from typing import Annotated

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


class Strict(pydantic.BaseModel):
    """Base of every card and case model: unknown keys are errors, models are immutable."""

    model_config = pydantic.ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)
