"""The case YAML: one molding trial, for every solver of the project.

Geometry, material (a card name, a card path relative to the case, or an inline
card), process, press, fibers, numerics per solver and output.  Validated into
SI values; see docs/case.md.  ``--set`` overrides reach into the material card
too (``--set material.friction.lambda="0 MPa s/m"``).
"""

from __future__ import annotations

import math
import re
from pathlib import Path
from typing import Optional, Literal

import pydantic

from foamsmc import units
from foamsmc.config.material import Material, card_path
from foamsmc.config.quantity import Q, Strict
from foamsmc.config.yamlio import Document, KeyValueError
from foamsmc.errors import InputError


#: Plausible ranges (SI) of the trial's quantities (docs/refuses.md): a tool or part up to 10 m,
#: temperatures of a molding process from -100 to 400 degC, process times up to an hour.
TOOL = 10.0
TEMPERATURE = (173.15, 673.15)
HOUR = 3600.0


class Sensor(Strict):
    """A pressure sensor on the lower mold: x along the flow, y across (0: centre line)."""

    x: Q("length", ge=0, plausible=(None, TOOL))
    y: Q("length", plausible=(-TOOL, TOOL)) = 0.0


class Geometry(Strict):
    tool_length: Q("length", gt=0, plausible=(None, TOOL))
    tool_width: Q("length", gt=0, plausible=(None, TOOL))
    stack_length: Q("length", gt=0, plausible=(None, TOOL))
    stack_height: Q("length", gt=0, plausible=(None, 0.2))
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
            if abs(s.y) > self.tool_width / 2:
                raise ValueError(f"sensor {name} at y = {s.y * 1e3:g} mm lies beside the tool "
                                 f"(|y| at most tool_width/2 = {self.tool_width * 500:g} mm; "
                                 "y = 0 is the centre line)")
        return self

    @property
    def coverage(self) -> float:
        """Fraction of the tool length covered by the stack."""
        return self.stack_length / self.tool_length


class Process(Strict):
    mold_temperature: Q("temperature", gt=0, plausible=TEMPERATURE)
    initial_temperature: Q("temperature", gt=0, plausible=TEMPERATURE)
    preheat_time: Q("time", ge=0, plausible=(None, HOUR)) = 10.0


class ContinuousPI(Strict):
    """Time-step independent PI on the closing speed (see foamsmc.press)."""

    K_p: float = pydantic.Field(default=0.5, ge=0)
    T_i: Q("time", gt=0, plausible=(None, HOUR)) = 0.05


class Press(Strict):
    profile: list[tuple[Q("length", ge=0, plausible=(None, 1.0)),
                        Q("velocity", plausible=(-1.0, None))]]
    max_force: Q("force", gt=0, plausible=(None, 1e9))
    controller: Literal["exact", "pi", "pi_paper"] = "exact"
    control_period: Q("time", gt=0, plausible=(None, 10.0)) = 0.01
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


#: Columns of an initial-orientation file (m; the per-element CSV foamsmc export writes).
ORIENTATION_COLUMNS = ["x", "y", "z", "A11", "A22", "A33", "A12", "A23", "A13"]
#: The tensor components (i, j) of the columns A11 .. A13.
ORIENTATION_COMPONENTS = ((0, 0), (1, 1), (2, 2), (0, 1), (1, 2), (0, 2))


class Fibers(Strict):
    """The fibers' state in the stack (their material data are on the card).

    ``initial_orientation``: ``planar_isotropic`` (A = diag(1/2, 1/2, 0)), or a CSV file of
    orientation tensors at points (columns :data:`ORIENTATION_COLUMNS`, relative to the case
    file), mapped to each smcFoam cell from its nearest point (the 1D model starts planar
    isotropic only)."""

    initial_orientation: str = "planar_isotropic"

    @pydantic.field_validator("initial_orientation")
    @classmethod
    def _orientation_source(cls, v):
        if v == "planar_isotropic":
            return v
        if not v.endswith(".csv"):
            raise ValueError(f"expected planar_isotropic or a .csv file of orientation tensors "
                             f"(columns {', '.join(ORIENTATION_COLUMNS)}), got {v!r}")
        if not Path(v).is_file():
            raise ValueError(f"no such file {v}")
        return v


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


class Foam(Strict):
    """Numerics of the smcFoam case (foamsmc.foam, docs/foam.md): mesh, time steps, parallel run.

    The mesh spans x in [0, tool_length] (a block edge at stack_length), a strip of
    ``strip_width`` in y and the gap z in [0, stack_height]; the vent is the top
    ``vent_fraction`` of the end wall, rounded to whole cells so the z spacing stays uniform.
    """

    dimension: Literal["2d", "3d"] = "2d"
    strip_width: Q("length", gt=0, plausible=(None, TOOL)) = 0.05
    cells_x: int = pydantic.Field(default=160, ge=2)
    cells_z: int = pydantic.Field(default=8, ge=2)
    cells_y: int = pydantic.Field(default=10, ge=1)        # 3d only; 2d has one cell
    max_courant: float = pydantic.Field(default=0.5, gt=0, le=1)
    delta_t: Q("time", gt=0, plausible=(None, 1.0)) = 1e-4       # initial step
    max_delta_t: Q("time", gt=0, plausible=(None, 1.0)) = 1e-3
    # the largest step once the paste's front has reached the tool's end (the hold: the charge
    # at rest, its pressure relaxing); default max_delta_t
    max_delta_t_filled: Optional[Q("time", gt=0, plausible=(None, 1.0))] = None
    outer_correctors: int = pydantic.Field(default=60, ge=1)  # PIMPLE cap per time step
    force_tolerance: float = pydantic.Field(default=1e-3, ge=0, lt=1)  # F change over 5 its
    # the SMC compacts by the card's EOS (false: incompressible, the exact solutions' SMC)
    compaction: bool = True
    # under-relaxation of p_rgh per outer iteration (U's is set per cell, see fvSolution)
    pressure_relaxation: float = pydantic.Field(default=0.3, gt=0, le=1)
    # the shear-thinning viscosity relaxed geometrically between outer iterations (1: not)
    viscosity_relaxation: float = pydantic.Field(default=1.0, gt=0, le=1)
    end_after_switch: Optional[Q("time", gt=0, plausible=(None, HOUR))] = None    # default output.end_after_switch
    # how the press estimates dF/dhdot after the switch (pressController.H, docs/press.md)
    press_sensitivity: Literal["proportional", "secant"] = "proportional"
    write_interval: Q("time", gt=0) = 0.1
    # the fields' format in the time folders: binary is smaller and faster to write and read
    # (foamsmc reads both; docs/foam.md), ascii readable in an editor
    write_format: Literal["ascii", "binary"] = "ascii"
    processors: int = pydantic.Field(default=1, ge=1)
    vent_fraction: float = pydantic.Field(default=0.25, gt=0, lt=1)
    # the run ends when less of the vent is open (the tool is full); 0: never, the hold after
    # filling (the default with compaction: the compressible SMC carries the force); 0.5
    # without (the incompressible SMC cannot be squeezed once the vent is shut)
    vent_open_to_end: Optional[float] = pydantic.Field(default=None, ge=0, lt=1)
    air_viscosity: Q("kinematic viscosity", gt=0) = 1e-3
    # the air incompressible, or (experimental: the serial 75 % trial runs through, 2 ranks and
    # the 25 % trial diverge after the fill) an isothermal ideal gas that the press squeezes
    # where the paste closes it in (at the vent, behind a folding front; docs/foam.md)
    air: Literal["incompressible", "compressible"] = "incompressible"

    @pydantic.model_validator(mode="after")
    def _check(self):
        if self.delta_t > self.max_delta_t:
            raise ValueError(f"delta_t ({self.delta_t:g} s) exceeds max_delta_t "
                             f"({self.max_delta_t:g} s)")
        if self.vent_open_to_end is None:
            # resolved once here (the model is frozen)
            object.__setattr__(self, "vent_open_to_end", 0.0 if self.compaction else 0.5)
        elif self.vent_open_to_end == 0 and not self.compaction:
            raise ValueError("vent_open_to_end 0 (the hold after the tool fills) needs "
                             "compaction: true: an incompressible SMC cannot be squeezed once "
                             "the vent is shut (give vent_open_to_end > 0, e.g. 0.5)")
        if not 1 <= self.vent_cells <= self.cells_z - 1:
            raise ValueError(f"vent_fraction {self.vent_fraction:g} of cells_z {self.cells_z} "
                             f"gives {self.vent_cells} vent cells: the vent and the end wall "
                             "below it need at least one cell each")
        return self

    @property
    def vent_cells(self) -> int:
        """Cells of the gap beside the vent (the top of the end wall)."""
        return math.floor(self.cells_z * self.vent_fraction + 0.5)


class Bundles(Strict):
    """Fiber bundles resolved one by one (model.md §5): chains of straight segments in the
    stack, from the card's bundle length, cross-section and fiber volume fraction.

    The stack is ``sheets`` sheets of equal height; the bundles of the sheets in ``tagged``
    (1 = the bottom one) are tagged, like the paper's coloured centre sheet.  ``seed`` makes a
    population reproducible."""

    segment_length: Q("length", gt=0) = 2.5e-3
    sheets: int = pydantic.Field(default=4, ge=1)
    tagged: list[int] = []
    seed: int = 0
    # aspect ratio in the slender-body drag (model.md §5): the whole bundle's or a segment's
    drag_aspect_ratio: Literal["bundle", "segment"] = "bundle"
    # two_way: the drag's reaction acts on the matrix; one_way: the bundles only follow it
    coupling: Literal["two_way", "one_way"] = "two_way"
    # bundle-bundle contact: no interpenetration (rigid normal penalty) and lubrication of
    # the matrix film between close bundles (model.md §5, libsmc bundleContact)
    contact: bool = True
    lubrication: bool = True
    # normal penalty per contact (N/m), f = k delta beyond the initial overlap; none: rigid.
    # A dense random stack cannot compact against rigid contacts (its straight segments do
    # not bend over their crossings); a bundle bending between them, 48 EI/L^3, is 1e3 - 2e4
    # N/m (docs/bundles.md)
    contact_stiffness: Optional[Q("stiffness", gt=0)] = None
    # the contact's projected Gauss-Seidel sweeps per step at most, and the over-relaxation
    # of each pair's correction (1: Gauss-Seidel; 1.5 halves the overlap left on the laid
    # 75 % stack at the same cost, docs/bundles.md)
    contact_sweeps: int = pydantic.Field(default=20, ge=1, le=1000)
    contact_over_relaxation: float = pydantic.Field(default=1.5, gt=0, lt=2)

    @pydantic.model_validator(mode="after")
    def _tags(self):
        bad = [k for k in self.tagged if not 1 <= k <= self.sheets]
        if bad:
            raise ValueError(f"tagged sheets {bad} are not among the {self.sheets} sheets "
                             f"(1 = the bottom one)")
        return self


class Numerics(Strict):
    oned: OneD = OneD()
    foam: Foam = Foam()


class Output(Strict):
    end_after_switch: Q("time", gt=0, plausible=(None, HOUR)) = 8.0
    max_time: Q("time", gt=0, plausible=(None, 24 * HOUR)) = 60.0
    profile_times: list[Q("time")] = [-1.0, 0.0, 0.5, 1.0, 2.0, 8.0]


class Case(Strict):
    name: str
    description: str = ""
    geometry: Geometry
    material: Material
    process: Process
    press: Press
    fibers: Fibers = Fibers()
    bundles: Optional[Bundles] = None          # resolved bundles (issue 6); off unless given
    numerics: Numerics = Numerics()
    output: Output = Output()
    _file: str | None = pydantic.PrivateAttr(default=None)

    @pydantic.field_validator("name")
    @classmethod
    def _safe_name(cls, v):
        # it names output folders and appears in generated scripts
        if not re.fullmatch(r"[A-Za-z0-9_][A-Za-z0-9_.-]{0,99}", v):
            raise ValueError(f"expected a name of letters, digits, _ - and . (not starting with "
                             f". or -, at most 100 characters: it names folders and appears in "
                             f"scripts), got {v!r}")
        return v

    @pydantic.model_validator(mode="after")
    def _consistent(self):
        h0 = self.geometry.stack_height
        if self.press.profile[0][0] < h0:
            raise ValueError(f"press.profile starts at a gap of {self.press.profile[0][0] * 1e3:g} "
                             f"mm, below the stack height {h0 * 1e3:g} mm: the mold must start open")
        t = self.material.fibers.bundle_thickness
        if t is not None and t >= h0:
            raise KeyValueError("material.fibers.bundle_thickness",
                                f"a bundle {t * 1e3:g} mm thick does not fit in the stack "
                                f"({h0 * 1e3:g} mm high): expected a thickness below the stack "
                                "height")
        if self.bundles is not None:
            n = self.material.fibers.length / self.bundles.segment_length
            if abs(n - round(n)) > 1e-6 or round(n) < 1:
                raise ValueError(f"bundles.segment_length {self.bundles.segment_length * 1e3:g} "
                                 f"mm does not divide the bundle length "
                                 f"{self.material.fibers.length * 1e3:g} mm of the card")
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
        doc.spliced[("material",)] = card_doc
        card_dir = card.parent
    doc = doc.override(overrides)
    fibers = doc.data.get("fibers")
    if isinstance(fibers, dict) and isinstance(fibers.get("initial_orientation"), str):
        v = fibers["initial_orientation"]
        if v.endswith(".csv") and not Path(v).is_absolute():     # relative to the case file
            fibers["initial_orientation"] = str((base / v).resolve())
    case = doc.validate(Case, base=card_dir)
    case.material._card_dir = card_dir
    case._file = str(path)
    return case


def case_document(case: Case) -> dict:
    """The validated case as a YAML-ready mapping that validates back to the same values.

    Every quantity is written in its SI unit with all its digits (``"0.0045 m"``), the
    material card inline, compaction tables read from files inline (in Pa): a resolved,
    self-contained copy (what ``foamsmc build-case`` stores as DIR/case.yaml).
    """
    schema = Case.model_json_schema()
    defs = schema.get("$defs", {})

    def walk(value, s):
        while "$ref" in s:
            s = defs[s["$ref"].rsplit("/", 1)[-1]]
        if "anyOf" in s:
            if value is None:
                return None
            s = next(b for b in s["anyOf"] if b.get("type") != "null")
            while "$ref" in s:                      # an optional model
                s = defs[s["$ref"].rsplit("/", 1)[-1]]
        dim = s.get("description") if s.get("type") == "string" else None
        if dim in units.SI and isinstance(value, float):
            return value if dim == "dimensionless" else f"{value!r} {units.SI[dim]}"
        if isinstance(value, dict):
            props = s.get("properties", {})
            extra = s.get("additionalProperties", {})
            return {k: walk(v, props.get(k, extra if isinstance(extra, dict) else {}))
                    for k, v in value.items()}
        if isinstance(value, (list, tuple)):
            items = s.get("prefixItems")
            return [walk(v, items[i] if items else s.get("items", {})) for i, v in enumerate(value)]
        return value

    doc = walk(case.model_dump(by_alias=True), schema)
    base = case.material._card_dir
    for name, table in case.material.compaction.tables.items():
        if table.file is not None:
            strain, pressure = table.arrays(base)
            doc["material"]["compaction"]["tables"][name] = {
                "source": f"{table.source} (from {table.file})".strip(),
                "hencky_strain": strain.tolist(), "pressure": pressure.tolist(),
                "pressure_unit": "Pa"}
    return doc


def write_case(case: Case, path: str | Path) -> None:
    """Write :func:`case_document` of ``case`` as YAML to ``path``."""
    import yaml
    head = (f"# Resolved copy of {case.file or 'a case'}: validated, SI units, material inline.\n"
            "# Written by foamsmc; read back with foamsmc.config.case.load_case.\n")
    text = yaml.safe_dump(case_document(case), sort_keys=False, default_flow_style=None,
                          allow_unicode=True, width=100)
    Path(path).write_text(head + text)
