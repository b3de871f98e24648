"""Engineers' units to SI, converted once at the edge.

Quantities are written as engineers write them (``"72 kPa s"``,
``"403 W/(m^2 K)"``, ``"3.0 MN s/m^3"``, ``"145 degC"``) and parsed with pint.
Inside foamsmc every number is SI: m, s, kg, Pa, N, W, and temperatures in K.
"""

from __future__ import annotations

import math
import numbers

import pint

ureg = pint.UnitRegistry(autoconvert_offset_to_baseunit=True)
ureg.formatter.default_format = "~P"

#: SI target unit of each physical dimension the project reads.
SI = {
    "length": "m",
    "time": "s",
    "velocity": "m/s",
    "rate": "1/s",
    "mass": "kg",
    "density": "kg/m^3",
    "pressure": "Pa",
    "force": "N",
    "viscosity": "Pa*s",
    "kinematic viscosity": "m^2/s",
    "friction coefficient": "Pa*s/m",
    "temperature": "K",
    "temperature difference": "K",
    "specific heat": "J/(kg*K)",
    "conductivity": "W/(m*K)",
    "heat transfer coefficient": "W/(m^2*K)",
    "area": "m^2",
    "stiffness": "N/m",
    "dimensionless": "",
}

#: An example of each dimension, for error messages.
EXAMPLE = {
    "length": "4.5 mm", "time": "10 s", "velocity": "-1 mm/s", "rate": "0.1 1/s",
    "mass": "1 kg", "density": "1480 kg/m^3", "pressure": "122 bar", "force": "4400 kN",
    "viscosity": "72 kPa s", "kinematic viscosity": "1e-3 m^2/s", "friction coefficient": "3.0 MN s/m^3",
    "temperature": "145 degC", "temperature difference": "105.96 K",
    "specific heat": "1530 J/(kg K)", "conductivity": "0.163 W/(m K)",
    "heat transfer coefficient": "403 W/(m^2 K)", "area": "0.03 mm^2", "stiffness": "1000 N/m",
    "dimensionless": "0.6",
}

def parse(text: str | float, dimension: str) -> float:
    """Value of ``text`` in the SI unit of ``dimension`` (a key of :data:`SI`).

    A bare number is accepted only for dimensionless quantities; a temperature
    *difference* written in degC (as engineers do, e.g. WLF's alpha2) is read
    as a difference.  Raises ``ValueError`` with what was expected.
    """
    target = SI[dimension]
    expected = f"a {dimension}" + (f" such as '{EXAMPLE[dimension]}'" if dimension in EXAMPLE else "")
    if isinstance(text, bool):
        raise ValueError(f"expected {expected}, got {text!r}")
    if isinstance(text, numbers.Real):
        if dimension == "dimensionless":
            return _physical(float(text), text, dimension, expected)
        raise ValueError(f"expected {expected}: the unit is missing in {text!r}")
    if not isinstance(text, str):
        raise ValueError(f"expected {expected}, got {text!r}")
    s = text.strip().replace("°C", "degC").replace("°", "deg")
    try:
        q = ureg.Quantity(s)
    except Exception as exc:  # pint raises many types for unparsable text
        raise ValueError(f"expected {expected}, cannot read {text!r} ({exc})") from None
    if not isinstance(q, pint.Quantity):
        q = ureg.Quantity(float(q), "")
    if dimension == "dimensionless":
        if not q.dimensionless:
            raise ValueError(f"expected a dimensionless number, got {text!r}")
        return _physical(float(q.to("").magnitude), text, dimension, expected)
    if q.unitless:
        raise ValueError(f"expected {expected}: the unit is missing in {text!r}")
    if dimension == "temperature difference" and q.units == ureg.degC:
        q = ureg.Quantity(q.magnitude, "delta_degC")
    try:
        value = float(q.to(target).magnitude)
    except pint.DimensionalityError:
        raise ValueError(
            f"expected {expected}, got {text!r} (units of {q.dimensionality})") from None
    return _physical(value, text, dimension, expected)


def _physical(value: float, text, dimension: str, expected: str) -> float:
    """``value`` if it is finite (and, for an absolute temperature, above 0 K)."""
    if not math.isfinite(value):
        raise ValueError(f"expected {expected}: {text!r} is not a finite number")
    if dimension == "temperature" and value <= 0:
        raise ValueError(f"expected {expected}: {text!r} is at or below absolute zero (0 K)")
    return value


def format(value: float, unit: str, digits: int = 6) -> str:
    """``value`` (SI) written in ``unit`` as a card string, e.g. ``format(72e3, "kPa s")``."""
    u = unit.replace(" ", "*")
    si_unit = ureg.Quantity(1.0, u).to_base_units().units
    mag = ureg.Quantity(value, si_unit).to(u).magnitude
    return f"{mag:.{digits}g} {unit}"


def to(value, unit: str):
    """Convert an SI value (or array) to an engineers' ``unit`` for output, e.g. ``to(p, "bar")``."""
    u = unit.replace(" ", "*")
    q = ureg.Quantity(1.0, u)
    base = q.to_base_units()
    if q.units in (ureg.degC, ureg.degF):  # absolute temperature: offset, not factor
        return ureg.Quantity(value, "K").to(u).magnitude
    return value / base.magnitude


def si(value, unit: str):
    """Convert a value (or array) given in ``unit`` to SI, the inverse of :func:`to`."""
    u = unit.replace(" ", "*")
    q = ureg.Quantity(1.0, u)
    if q.units in (ureg.degC, ureg.degF):
        return ureg.Quantity(value, u).to("K").magnitude
    return value * q.to_base_units().magnitude
