"""Engineers' units to SI, converted once at the edge.

Quantities are written as engineers write them (``"72 kPa s"``,
``"403 W/(m^2 K)"``, ``"3.0 MN s/m^3"``, ``"145 degC"``) and parsed with pint.
Inside foamsmc every number is SI: m, s, kg, Pa, N, W, and temperatures in K.
"""

from __future__ import annotations

import functools
import math
import numbers
import re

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

#: A quantity as the project reads it: a plain number, then a unit written as engineers write
#: it.  pint evaluates whole expressions (``9**9**9 mm`` would compute a number of 370 million
#: digits), so the text is checked against this grammar before pint sees it: the magnitude is
#: a decimal number (ASCII digits, ``inf``/``nan`` read to be refused as not finite), the unit
#: products and quotients of unit names, each with at most one small power (``m^2``,
#: ``m**-1``, ``s^0.5``), in one level of parentheses (``W/(m^2 K)``), ``1/s`` for rates.
MAX_TEXT = 100
_NUMBER = r"[+-]?(?:(?:[0-9]+(?:\.[0-9]*)?|\.[0-9]+)(?:[eE][+-]?[0-9]+)?|inf(?:inity)?|nan)"
_EXPONENT = r"[+-]?[0-9](?:\.[0-9]{1,3})?"
_POWER = rf"\s*(?:\^|\*\*)\s*(?:{_EXPONENT}|\(\s*{_EXPONENT}\s*\))"
_NAME = r"(?:[A-Za-zµμΩ_]+[²³]?|%)"         # a unit name: letters and '_', then m² or m³
_ATOM = rf"{_NAME}(?:{_POWER})?"
_SEP = r"(?:\s*[*/]\s*|\s+)"
_TERM = rf"(?:{_ATOM}|\(\s*{_ATOM}(?:{_SEP}{_ATOM})*\s*\)(?:{_POWER})?)"
_UNIT = rf"(?:1\s*/\s*)?{_TERM}(?:{_SEP}{_TERM})*"
_QUANTITY = re.compile(rf"\s*(?P<number>{_NUMBER})(?:\s*(?P<unit>{_UNIT}))?\s*", re.IGNORECASE)


def split(text: str) -> tuple[float, str]:
    """(magnitude, unit text) of a quantity string such as ``"72 kPa s"``, checked against
    the grammar above; raises ``ValueError`` saying what is expected."""
    s = text.strip().replace("°C", "degC").replace("°", "deg")
    if len(s) > MAX_TEXT:
        raise ValueError(f"a quantity of more than {MAX_TEXT} characters")
    m = _QUANTITY.fullmatch(s)
    if m is None:
        raise ValueError("expected a plain number and a unit, e.g. 1.5e3 kg/m^3 or "
                         "403 W/(m^2 K): no arithmetic, no powers of numbers, unit powers "
                         "of one digit")
    return float(m["number"]), (m["unit"] or "").strip()


def parse(text: str | float, dimension: str) -> float:
    """Value of ``text`` in the SI unit of ``dimension`` (a key of :data:`SI`).

    A bare number is accepted only for dimensionless quantities; a temperature
    *difference* written in degC (as engineers do, e.g. WLF's alpha2) is read
    as a difference.  Only a number followed by a unit is read (:func:`split`): no
    arithmetic, no powers of numbers.  Raises ``ValueError`` with what was expected.
    """
    target = SI[dimension]
    expected = f"a {dimension}" + (f" such as '{EXAMPLE[dimension]}'" if dimension in EXAMPLE else "")
    if isinstance(text, bool):
        raise ValueError(f"expected {expected}, got {text!r}")
    if isinstance(text, numbers.Real):
        if dimension == "dimensionless":
            return _physical(_float(text), text, dimension, expected)
        raise ValueError(f"expected {expected}: the unit is missing in {_shown(text)}")
    if not isinstance(text, str):
        raise ValueError(f"expected {expected}, got {_shown(repr(text))}")
    return _parse_text(text, dimension, expected)


@functools.lru_cache(maxsize=4096)
def _parse_text(text: str, dimension: str, expected: str) -> float:
    """:func:`parse` of a string (pure: cached, a card's values are read for every case)."""
    target = SI[dimension]
    shown = _shown(text)
    try:
        magnitude, unit = split(text)
    except ValueError as exc:
        raise ValueError(f"expected {expected}, cannot read {shown!r} ({exc})") from None
    if not math.isfinite(magnitude):
        raise ValueError(f"expected {expected}: {shown!r} is not a finite number")
    try:
        q = ureg.Quantity(magnitude, unit)
    except Exception as exc:  # pint raises many types for unparsable text
        raise ValueError(f"expected {expected}, cannot read {shown!r} ({exc})") from None
    if dimension == "dimensionless":
        if not q.dimensionless:
            raise ValueError(f"expected a dimensionless number, got {shown!r}")
        return _physical(float(q.to("").magnitude), text, dimension, expected)
    if q.unitless:
        raise ValueError(f"expected {expected}: the unit is missing in {shown!r}")
    if dimension == "temperature difference" and q.units == ureg.degC:
        q = ureg.Quantity(q.magnitude, "delta_degC")
    try:
        value = float(q.to(target).magnitude)
    except pint.DimensionalityError:
        raise ValueError(
            f"expected {expected}, got {shown!r} (units of {q.dimensionality})") from None
    except (ArithmeticError, pint.PintError) as exc:
        raise ValueError(f"expected {expected}, cannot convert {shown!r} ({exc})") from None
    return _physical(value, text, dimension, expected)


def _shown(text) -> str:
    """``text`` for a message, cut to :data:`MAX_TEXT` characters."""
    text = str(text)
    return text if len(text) <= MAX_TEXT else text[:MAX_TEXT] + "..."


def _float(value) -> float:
    """``value`` as a float; an integer too large for one is infinite (refused as such)."""
    try:
        return float(value)
    except OverflowError:
        return math.inf


def _physical(value: float, text, dimension: str, expected: str) -> float:
    """``value`` if it is finite (and, for an absolute temperature, above 0 K)."""
    if not math.isfinite(value):
        raise ValueError(f"expected {expected}: {_shown(text)!r} is not a finite number")
    if dimension == "temperature" and value <= 0:
        raise ValueError(f"expected {expected}: {_shown(text)!r} is at or below absolute zero "
                         "(0 K)")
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
