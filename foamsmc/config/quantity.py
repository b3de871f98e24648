"""Pydantic field types for physical quantities: a card string such as
``"72 kPa s"`` is validated and stored as its SI value (a float)."""

from __future__ import annotations

from typing import Annotated

import pydantic

from foamsmc import units


def Q(dimension: str, **constraints) -> type:
    """A float field read from a quantity string of ``dimension`` (see :data:`foamsmc.units.SI`).

    ``constraints`` are pydantic's numeric bounds on the SI value (``gt=0``, ...).
    """
    if dimension not in units.SI:
        raise KeyError(dimension)
    parse = pydantic.BeforeValidator(lambda v: units.parse(v, dimension))
    return Annotated[float, parse, pydantic.Field(**constraints),
                     pydantic.WithJsonSchema({"type": "string", "description": dimension})]


class Strict(pydantic.BaseModel):
    """Base of every card and case model: unknown keys are errors, models are immutable."""

    model_config = pydantic.ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)
