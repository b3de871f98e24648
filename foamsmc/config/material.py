"""The material card: a YAML file of the SMC's properties with units written as
engineers write them.  Validated into SI floats; see docs/material_card.md.

Built-in cards live in ``foamsmc/cards/`` and are referred to by name
(``UPPH-GF-SMC``, the default); any other card by its path.
"""

from __future__ import annotations

import functools
import math
from pathlib import Path
from typing import Literal, Optional

import numpy as np
import pydantic

from foamsmc import units
from foamsmc.config.quantity import Count, Number, Q, Strict
from foamsmc.config.yamlio import Document, KeyValueError
from foamsmc.errors import InputError
from foamsmc.materials import compaction, friction, viscosity
from foamsmc.orientation.closures import CLOSURES

CARDS = Path(__file__).resolve().parent.parent / "cards"
DEFAULT_CARD = "UPPH-GF-SMC"

#: Plausible ranges (SI) of the card's quantities that no physical SMC leaves (docs/refuses.md).
T_STAR = (73.15, 673.15)             # -200 ... 400 degC
EOS_STRAIN = -5.0                    # h/h0 = 0.7 %: far beyond any compaction
EOS_PRESSURE = 1e10                  # 100 kbar
EOS_ROWS = 10_000


class Viscosity(Strict):
    """Cross-WLF-like paste viscosity (model.md §1.1)."""

    model: Literal["cross_wlf"] = "cross_wlf"
    D1: Q("viscosity", gt=0, plausible=(1e-3, 1e10))
    shear_rate_0: Q("rate", gt=0, plausible=(None, 1e6))
    n: Number(gt=0, le=1)
    T_star: Q("temperature", plausible=T_STAR)
    alpha1: Number(ge=0, le=100)
    alpha2: Q("temperature difference", gt=0, plausible=(None, 1000.0))

    def __call__(self, shear_rate, T):
        """eta(gamma_dot [1/s], T [K]) in Pa s."""
        return viscosity.cross_wlf(shear_rate, T, self.D1, self.shear_rate_0, self.n,
                                   self.T_star, self.alpha1, self.alpha2)


class EOSTable(Strict):
    """One compaction table: inline columns, or a CSV file (hencky_strain, pressure_<unit>)."""

    source: str = ""
    hencky_strain: list[Number()] | None = pydantic.Field(default=None, max_length=EOS_ROWS)
    pressure: list[Number()] | None = pydantic.Field(default=None, max_length=EOS_ROWS)
    pressure_unit: str = "bar"
    file: str | None = None

    @pydantic.model_validator(mode="after")
    def _one_form(self):
        inline = self.hencky_strain is not None or self.pressure is not None
        if inline == (self.file is not None):
            raise ValueError("give either 'hencky_strain' and 'pressure' lists or a 'file'")
        if inline and (self.hencky_strain is None or self.pressure is None):
            raise ValueError("'hencky_strain' and 'pressure' must both be given")
        units.parse(f"1 {self.pressure_unit}", "pressure")
        return self

    def arrays(self, base: Path | None) -> tuple[np.ndarray, np.ndarray]:
        """(strain, pressure in Pa) of the table; a file is read relative to ``base``."""
        if self.file is None:
            scale = units.parse(f"1 {self.pressure_unit}", "pressure")
            return np.asarray(self.hencky_strain), np.asarray(self.pressure) * scale
        from foamsmc.config.files import csv_table
        from foamsmc.tables import read_csv
        path = Path(self.file) if base is None else base / self.file
        csv_table(path, "a compaction table", "hencky_strain,pressure_bar")
        cols = read_csv(path, ["hencky_strain"], prefix_columns=["pressure_"])
        name = next(c for c in cols if c.startswith("pressure_"))
        try:
            scale = units.parse(f"1 {name[len('pressure_'):]}", "pressure")
        except ValueError as exc:
            raise InputError(f"column '{name}': {exc}", file=str(path)) from None
        return cols["hencky_strain"], cols[name] * scale


class Compaction(Strict):
    """Tabulated compaction equation of state (model.md §1.2)."""

    table: str
    interpolation: Literal["pchip", "linear"] = "pchip"
    tension_modulus: Q("pressure", ge=0, plausible=(None, 1e11)) = 0.0
    tables: dict[str, EOSTable] = pydantic.Field(max_length=100)

    @pydantic.model_validator(mode="after")
    def _check(self, info: pydantic.ValidationInfo):
        if self.table not in self.tables:
            raise ValueError(f"table '{self.table}' is not among the tables given "
                             f"({', '.join(self.tables)})")
        base = (info.context or {}).get("base")
        for name, t in self.tables.items():
            try:
                E, p = compaction.check_table(*t.arrays(base))
                if E.size > EOS_ROWS:
                    raise ValueError(f"{E.size} rows: expected at most {EOS_ROWS}")
                if E.min() < EOS_STRAIN:
                    raise ValueError(f"a Hencky strain of {E.min():g}: expected at least "
                                     f"{EOS_STRAIN:g} (h/h0 = {math.exp(EOS_STRAIN):.2g}; a "
                                     "unit slip?)")
                if p.max() > EOS_PRESSURE:
                    raise ValueError(f"a pressure of {units.format(p.max(), 'bar', 4)}: "
                                     f"expected at most {units.format(EOS_PRESSURE, 'bar', 4)} "
                                     "(a unit slip?)")
            except ValueError as exc:
                raise KeyValueError(f"tables.{name}" + (".file" if t.file is not None else ""),
                                    str(exc)) from None
        return self

    def eos(self, base: Path | None = None) -> compaction.CompactionEOS:
        """The selected table as a :class:`~foamsmc.materials.compaction.CompactionEOS`."""
        return _eos(self.tables[self.table].arrays(base), self.interpolation, self.tension_modulus)


def _eos(arrays, interpolation, tension_modulus):
    return compaction.CompactionEOS(*arrays, interpolation=interpolation,
                                    tension_modulus=tension_modulus)


class Friction(Strict):
    """Power-law hydrodynamic mold friction (model.md §1.3)."""

    model_config = pydantic.ConfigDict(populate_by_name=True)
    model: Literal["power_law"] = "power_law"
    lambda_: Q("friction coefficient", ge=0, plausible=(None, 1e12)) = pydantic.Field(
        alias="lambda")
    m: Number(gt=0, le=2)
    v0: Q("velocity", gt=0, plausible=(None, 1.0))
    v_floor: Q("velocity", gt=0, plausible=(None, 1.0)) | None = None

    def stress(self, v_s):
        """Friction shear stress (Pa) at slip velocity v_s (m/s)."""
        return friction.friction_stress(v_s, self.lambda_, self.m, self.v0, self.v_floor)


class Thermal(Strict):
    """Transverse thermal properties (paper section 2.1)."""

    specific_heat: Q("specific heat", gt=0, plausible=(100.0, 1e5))
    conductivity: Q("conductivity", gt=0, plausible=(None, 1e3))
    gap_conductance: Q("heat transfer coefficient", gt=0, plausible=(None, 1e6))


class Fibers(Strict):
    """Glass-fiber bundles and their orientation model (model.md §1.4)."""

    volume_fraction: Number(gt=0, lt=1)
    length: Q("length", gt=0, plausible=(1e-4, 1.0))
    bundle_area: Q("area", gt=0, plausible=(1e-10, 1e-4))
    # a flat bundle's (tape's) thickness: the contact distance of the laid stack (docs/bundles.md);
    # none: the population is left as drawn
    bundle_thickness: Optional[Q("length", gt=0, plausible=(1e-6, 0.01))] = None
    aspect_ratio: Number(gt=1, le=1e5) | None = None
    youngs_modulus: Q("pressure", gt=0, plausible=(1e8, 1e12))
    shape_factor: Number(ge=-1, le=1) = 1.0
    interaction: Number(ge=0, le=1) = 0.0
    closure: str = "ibof"

    @pydantic.field_validator("closure")
    @classmethod
    def _known_closure(cls, v):
        if v not in CLOSURES:
            raise ValueError(f"unknown closure {v!r}; expected one of {', '.join(CLOSURES)}")
        return v

    @property
    def radius(self) -> float:
        """Equivalent bundle radius R = sqrt(A_b/pi), m."""
        return math.sqrt(self.bundle_area / math.pi)

    @property
    def r_p(self) -> float:
        """Aspect ratio l/(2R), or the card's value."""
        return self.aspect_ratio if self.aspect_ratio is not None else self.length / (2 * self.radius)

    @property
    def eta2_ratio(self) -> float:
        """eta2/eta (Shaqfeh & Fredrickson)."""
        return float(viscosity.eta2_ratio(self.volume_fraction, self.r_p))


class Material(Strict):
    """A whole material card."""

    name: str
    source: str = ""
    density: Q("density", gt=0, plausible=(100.0, 2e4))
    viscosity: Viscosity
    compaction: Compaction
    friction: Friction
    thermal: Thermal
    fibers: Fibers
    _card_dir: Path | None = pydantic.PrivateAttr(default=None)

    @functools.cached_property
    def eos(self) -> compaction.CompactionEOS:
        """The card's compaction equation of state."""
        return self.compaction.eos(self._card_dir)


def card_path(name_or_path: str | Path) -> Path:
    """Path of a built-in card by name, or the given path (an InputError saying what is
    expected when it is neither: a folder, an empty name, a card that does not exist)."""
    text = str(name_or_path)
    known = ", ".join(sorted(c.stem for c in CARDS.glob("*.yaml")))
    expected = f"expected a built-in card ({known}) or the path of a .yaml card"
    if not text.strip():
        raise InputError(f"an empty card name: {expected}")
    p = Path(name_or_path)
    if p.is_dir():
        raise InputError(f"{_cut(text)} is a folder, not a card: {expected}")
    if p.suffix in (".yaml", ".yml") or p.exists():
        return p
    if "/" not in text and "\\" not in text and len(text) <= 100:
        builtin = CARDS / f"{text}.yaml"
        if builtin.is_file():
            return builtin
    raise InputError(f"no material card named {_cut(text)!r}: {expected}")


def _cut(text: str) -> str:
    return text if len(text) <= 100 else text[:100] + "..."


def load_material(name_or_path: str | Path = DEFAULT_CARD,
                  overrides: list[str] | None = None) -> Material:
    """Read and validate a material card; ``overrides`` are ``dotted.key=value`` strings."""
    path = card_path(name_or_path)
    return material_from_document(Document.read(path).override(overrides), path.parent)


def material_from_document(doc: Document, base: Path | None) -> Material:
    """Validate a card document; EOS files are read relative to ``base``."""
    mat = doc.validate(Material, base=base)
    mat._card_dir = base
    return mat
