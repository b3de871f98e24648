"""The case YAML: one molding trial, for every solver of the project.

Geometry, material (a card name, a card path relative to the case, or an inline
card), process, press, fibers, numerics per solver and output.  Validated into
SI values; see docs/case.md.  ``--set`` overrides reach into the material card
too (``--set material.friction.lambda="0 MPa s/m"``).
"""

from __future__ import annotations

from pathlib import Path
from typing import Literal

import pydantic

from foamsmc.config.material import Material, card_path
from foamsmc.config.quantity import Q, Strict
from foamsmc.config.yamlio import Document
from foamsmc.errors import InputError


class Sensor(Strict):
    """A pressure sensor on the lower mold: x along the flow, y across (0: centre line)."""

    x: Q("length", ge=0)
    y: Q("length") = 0.0


class Geometry(Strict):
    tool_length: Q("length", gt=0)
    tool_width: Q("length", gt=0)
    stack_length: Q("length", gt=0)
    stack_height: Q("length", gt=0)
    sensors: dict[str, Sensor] = {}

    @pydantic.field_validator("sensors", mode="before")
    @classmethod
    def _positions(cls, v):
        # a sensor is written as its x position, as [x, y], or as {x: ..., y: ...}
        if not isinstance(v, dict):
            return v
        out = {}
        for name, pos in v.items():
            if isinstance(pos, (str, int, float)):
                pos = {"x": pos}
            elif isinstance(pos, (list, tuple)) and len(pos) == 2:
                pos = {"x": pos[0], "y": pos[1]}
            out[name] = pos
        return out

    @pydantic.model_validator(mode="after")
    def _fits(self):
        if self.stack_length > self.tool_length:
            raise ValueError("stack_length exceeds tool_length")
        for name, s in self.sensors.items():
            if s.x > self.tool_length:
                raise ValueError(f"sensor {name} at x = {s.x * 1e3:g} mm lies beyond the tool "
                                 f"(tool_length {self.tool_length * 1e3:g} mm)")
        return self

    @property
    def coverage(self) -> float:
        """Fraction of the tool length covered by the stack."""
        return self.stack_length / self.tool_length


class Process(Strict):
    mold_temperature: Q("temperature", gt=0)
    initial_temperature: Q("temperature", gt=0)
    preheat_time: Q("time", ge=0) = 10.0


class ContinuousPI(Strict):
    """Time-step independent PI on the closing speed (see foamsmc.press)."""

    K_p: float = pydantic.Field(default=0.5, ge=0)
    T_i: Q("time", gt=0) = 0.05


class Press(Strict):
    profile: list[tuple[Q("length", ge=0), Q("velocity")]]
    max_force: Q("force", gt=0)
    controller: Literal["exact", "pi", "pi_paper"] = "exact"
    control_period: Q("time", gt=0) = 0.01
    P_p: float = 0.5
    P_i: float = 0.5
    pi: ContinuousPI = ContinuousPI()

    @pydantic.field_validator("profile")
    @classmethod
    def _profile(cls, v):
        if len(v) < 1:
            raise ValueError("give at least one (gap, closing speed) pair")
        gaps = [g for g, _ in v]
        if any(b >= a for a, b in zip(gaps, gaps[1:])):
            raise ValueError("the gaps of the profile must decrease strictly from pair to pair")
        if any(s >= 0 for _, s in v):
            raise ValueError("closing speeds must be negative (the gap shrinks), e.g. '-1 mm/s'")
        return v


class Fibers(Strict):
    initial_orientation: Literal["planar_isotropic"] = "planar_isotropic"


class OneD(Strict):
    """Numerics of the 1D model (foamsmc.oned)."""

    cells: int = pydantic.Field(default=80, ge=4)
    grid: Literal["lagrangian", "stretched"] = "lagrangian"
    temperature: Literal["dirichlet", "conduction"] = "conduction"
    thickness_cells: int = pydantic.Field(default=40, ge=4)
    viscosity_average: Literal["temperature", "viscosity"] = "temperature"
    dt_max: Q("time", gt=0) = 0.05
    dt_min: Q("time", gt=0) = 1e-6
    change_tolerance: float = pydantic.Field(default=0.005, gt=0)
    inertia: bool = False


class Numerics(Strict):
    oned: OneD = OneD()


class Output(Strict):
    end_after_switch: Q("time", gt=0) = 8.0
    max_time: Q("time", gt=0) = 60.0
    profile_times: list[Q("time")] = [-1.0, 0.0, 0.5, 1.0, 2.0, 8.0]


class Case(Strict):
    name: str
    description: str = ""
    geometry: Geometry
    material: Material
    process: Process
    press: Press
    fibers: Fibers = Fibers()
    numerics: Numerics = Numerics()
    output: Output = Output()
    _file: str | None = pydantic.PrivateAttr(default=None)

    @pydantic.model_validator(mode="after")
    def _consistent(self):
        h0 = self.geometry.stack_height
        if self.press.profile[0][0] < h0:
            raise ValueError(f"press.profile starts at a gap of {self.press.profile[0][0] * 1e3:g} "
                             f"mm, below the stack height {h0 * 1e3:g} mm: the mold must start open")
        return self

    @property
    def file(self) -> str | None:
        return self._file


def load_case(path: str | Path, overrides: list[str] | None = None) -> Case:
    """Read a case YAML, resolve its material card, apply overrides and validate."""
    path = Path(path)
    doc = Document.read(path)
    base = path.parent
    material = doc.data.get("material")
    card_dir = base
    if isinstance(material, str):  # a card by name or path: splice it in so --set reaches it
        p = Path(material)
        card = card_path(base / p if (base / p).exists() else material)
        card_doc = Document.read(card)
        doc.data["material"] = card_doc.data
        card_dir = card.parent
    doc = doc.override(overrides)
    case = doc.validate(Case, base=card_dir)
    case.material._card_dir = card_dir
    case._file = str(path)
    return case
