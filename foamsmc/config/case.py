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
from foamsmc.config.quantity import Count, Flag, Number, Q, Strict
from foamsmc.config.yamlio import Document, KeyValueError
from foamsmc.errors import InputError


#: Plausible ranges (SI) of the trial's quantities (docs/refuses.md): a tool or part up to 10 m,
#: temperatures of a molding process from -100 to 400 degC, process times up to an hour.
TOOL = 10.0
#: Smallest plausible sizes (SI, docs/refuses.md): a tool, stack or strip of at least 1 mm, a
#: stack at least 0.1 mm high (SMC charges are 2-20 mm; a thinner one is a unit slip, and a
#: gap of nanometres breaks the 1D model's arithmetic down).
MIN_SIZE = 1e-3
MIN_HEIGHT = 1e-4
TEMPERATURE = (173.15, 673.15)
HOUR = 3600.0
#: Bounds of the numerics (docs/refuses.md): the largest meshes a workstation solves, time
#: steps from a nanosecond (a press acts within milliseconds) to a second.
FOAM_CELLS = 5_000_000
WRITES = 100_000


class Sensor(Strict):
    """A pressure sensor on the lower mold: x along the flow, y across (0: centre line)."""

    x: Q("length", ge=0, plausible=(None, TOOL))
    y: Q("length", plausible=(-TOOL, TOOL)) = 0.0


class Geometry(Strict):
    tool_length: Q("length", gt=0, plausible=(MIN_SIZE, TOOL))
    tool_width: Q("length", gt=0, plausible=(MIN_SIZE, TOOL))
    stack_length: Q("length", gt=0, plausible=(MIN_SIZE, TOOL))
    stack_height: Q("length", gt=0, plausible=(MIN_HEIGHT, 0.2))
    sensors: dict[str, Sensor] = pydantic.Field(default={}, max_length=1000)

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

    K_p: Number(ge=0, le=100) = 0.5
    T_i: Q("time", gt=0, plausible=(1e-6, HOUR)) = 0.05


class Press(Strict):
    profile: list[tuple[Q("length", ge=0, plausible=(None, 1.0)),
                        Q("velocity", plausible=(-1.0, None))]] = pydantic.Field(max_length=1000)
    max_force: Q("force", gt=0, plausible=(None, 1e9))
    controller: Literal["exact", "pi", "pi_paper"] = "exact"
    control_period: Q("time", gt=0, plausible=(1e-6, 10.0)) = 0.01
    P_p: Number(ge=0, le=100) = 0.5          # dimensionless, per control period
    P_i: Number(ge=0, le=1e4) = 0.5          # 1/s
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
    isotropic only).  Every row must be an orientation tensor (:func:`check_orientation`)."""

    initial_orientation: str = "planar_isotropic"

    @pydantic.field_validator("initial_orientation")
    @classmethod
    def _orientation_source(cls, v):
        if v == "planar_isotropic":
            return v
        if not v.endswith(".csv"):
            raise ValueError(f"expected planar_isotropic or a .csv file of orientation tensors "
                             f"(columns {', '.join(ORIENTATION_COLUMNS)}), got {v[:100]!r}")
        if not Path(v).is_file():
            raise ValueError(f"{v} is a folder" if Path(v).is_dir() else
                             f"{v} is not a regular file" if Path(v).exists() else
                             f"no such file {v}")
        check_orientation(v)
        return v


#: How far an orientation file's tensor may be from one (its eigenvalues in [0, 1], its trace
#: 1): rounding of the digits written, not a tensor to be projected onto one.
ORIENTATION_TOLERANCE = 1e-6


def check_orientation(path: str | Path) -> None:
    """Refuse an orientation file with a row that is not an orientation tensor (eigenvalues
    within [0, 1] and trace 1 to :data:`ORIENTATION_TOLERANCE`), naming the file and line."""
    import numpy as np

    from foamsmc.config.files import csv_table
    from foamsmc.tables import read_csv

    lines = csv_table(path, "an orientation file", ",".join(ORIENTATION_COLUMNS))
    t = read_csv(path, ORIENTATION_COLUMNS)
    A = np.empty((len(t["x"]), 3, 3))
    for name, (i, j) in zip(ORIENTATION_COLUMNS[3:], ORIENTATION_COMPONENTS):
        A[:, i, j] = A[:, j, i] = t[name]
    tol = ORIENTATION_TOLERANCE
    with np.errstate(all="ignore"):
        trace = np.trace(A, axis1=1, axis2=2)
        eig = np.linalg.eigvalsh(A)                      # ascending
    bad = ((np.abs(trace - 1) > tol) | (eig[:, 0] < -tol) | (eig[:, -1] > 1 + tol)
           | ~np.all(np.isfinite(eig), axis=1))
    if not np.any(bad):
        return
    k = int(np.argmax(bad))
    got = (f"trace of A is {trace[k]:.6g}" if abs(trace[k] - 1) > tol else
           f"eigenvalues of A are {', '.join(f'{e:.6g}' for e in eig[k])}")
    raise InputError(f"{got}: expected an orientation tensor, symmetric with eigenvalues "
                     f"within [0, 1] and trace A11 + A22 + A33 = 1 (to {tol:g}; rows that are "
                     f"not: {int(np.count_nonzero(bad))} of {len(bad)})",
                     file=str(path), line=lines[k] if k < len(lines) else None)


class OneD(Strict):
    """Numerics of the 1D model (foamsmc.oned)."""

    cells: Count(ge=4, le=5000) = 80         # the stretched grid's Jacobian is dense: 1000
    grid: Literal["lagrangian", "stretched"] = "lagrangian"
    temperature: Literal["dirichlet", "conduction"] = "conduction"
    thickness_cells: Count(ge=4, le=1000) = 40
    viscosity_average: Literal["temperature", "viscosity"] = "temperature"
    dt_max: Q("time", gt=0, plausible=(1e-6, 1.0)) = 0.05
    dt_min: Q("time", gt=0, plausible=(1e-12, 1.0)) = 1e-6
    change_tolerance: Number(gt=0, le=0.5) = 0.005
    inertia: Flag = False

    @pydantic.model_validator(mode="after")
    def _check(self):
        if self.dt_min > self.dt_max:
            raise KeyValueError("dt_min", f"dt_min ({self.dt_min:g} s) exceeds dt_max "
                                f"({self.dt_max:g} s): expected dt_min <= dt_max")
        if self.grid == "stretched" and self.cells > 1000:
            raise KeyValueError("cells", f"{self.cells} cells on the stretched grid: expected "
                                "at most 1000 (its Jacobian is dense, cells x cells)")
        return self


class Foam(Strict):
    """Numerics of the smcFoam case (foamsmc.foam, docs/foam.md): mesh, time steps, parallel run.

    The mesh spans x in [0, tool_length] (a block edge at stack_length), a strip of
    ``strip_width`` in y and the gap z in [0, stack_height]; the vent is the top
    ``vent_fraction`` of the end wall, rounded to whole cells so the z spacing stays uniform.
    """

    dimension: Literal["2d", "3d"] = "2d"
    strip_width: Q("length", gt=0, plausible=(MIN_SIZE, TOOL)) = 0.05
    cells_x: Count(ge=2, le=20_000) = 160
    cells_z: Count(ge=2, le=1000) = 8
    cells_y: Count(ge=1, le=1000) = 10                     # 3d only; 2d has one cell
    max_courant: Number(gt=0, le=1) = 0.5
    delta_t: Q("time", gt=0, plausible=(1e-9, 1.0)) = 1e-4       # initial step
    max_delta_t: Q("time", gt=0, plausible=(1e-9, 1.0)) = 1e-3
    # the largest step once the paste's front has reached the tool's end (the hold: the charge
    # at rest, its pressure relaxing); default max_delta_t
    max_delta_t_filled: Optional[Q("time", gt=0, plausible=(1e-9, 1.0))] = None
    outer_correctors: Count(ge=1, le=1000) = 60           # PIMPLE cap per time step
    force_tolerance: Number(ge=0, lt=1) = 1e-3           # F change over 5 its
    # the SMC compacts by the card's EOS (false: incompressible, the exact solutions' SMC)
    compaction: Flag = True
    # under-relaxation of p_rgh per outer iteration (U's is set per cell, see fvSolution)
    pressure_relaxation: Number(gt=0, le=1) = 0.3
    # the shear-thinning viscosity relaxed geometrically between outer iterations (1: not)
    viscosity_relaxation: Number(gt=0, le=1) = 1.0
    end_after_switch: Optional[Q("time", gt=0, plausible=(None, HOUR))] = None    # default output.end_after_switch
    # how the press estimates dF/dhdot after the switch (pressController.H, docs/press.md)
    press_sensitivity: Literal["proportional", "secant"] = "proportional"
    write_interval: Q("time", gt=0, plausible=(1e-6, HOUR)) = 0.1
    # the fields' format in the time folders: binary is smaller and faster to write and read
    # (foamsmc reads both; docs/foam.md), ascii readable in an editor
    write_format: Literal["ascii", "binary"] = "ascii"
    processors: Count(ge=1, le=1024) = 1
    vent_fraction: Number(gt=0, lt=1) = 0.25
    # the run ends when less of the vent is open (the tool is full); 0: never, the hold after
    # filling (the default with compaction: the compressible SMC carries the force); 0.5
    # without (the incompressible SMC cannot be squeezed once the vent is shut)
    vent_open_to_end: Optional[Number(ge=0, lt=1)] = None
    air_viscosity: Q("kinematic viscosity", gt=0, plausible=(1e-7, 1.0)) = 1e-3
    # the air incompressible, or (experimental: the serial 75 % trial runs through, 2 ranks and
    # the 25 % trial diverge after the fill) an isothermal ideal gas that the press squeezes
    # where the paste closes it in (at the vent, behind a folding front; docs/foam.md)
    air: Literal["incompressible", "compressible"] = "incompressible"

    @pydantic.model_validator(mode="after")
    def _check(self):
        if self.delta_t > self.max_delta_t:
            raise ValueError(f"delta_t ({self.delta_t:g} s) exceeds max_delta_t "
                             f"({self.max_delta_t:g} s)")
        cells = self.cells_x * self.cells_z * (self.cells_y if self.dimension == "3d" else 1)
        if cells > FOAM_CELLS:
            raise ValueError(f"cells_x x cells_z{' x cells_y' if self.dimension == '3d' else ''}"
                             f" = {cells} cells: expected at most {FOAM_CELLS} (the largest "
                             "mesh a workstation solves, docs/refuses.md)")
        if self.processors > self.cells_x:
            raise KeyValueError("processors", f"{self.processors} processors for "
                                f"{self.cells_x} cells along the flow: expected at most one "
                                "processor per cell (the mesh is sliced along x)")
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

    segment_length: Q("length", gt=0, plausible=(1e-5, 1.0)) = 2.5e-3
    sheets: Count(ge=1, le=1000) = 4
    tagged: list[Count(ge=1, le=1000)] = pydantic.Field(default=[], max_length=1000)
    seed: Count(ge=0, le=2**32 - 1) = 0      # numpy's seeds
    # aspect ratio in the slender-body drag (model.md §5): the whole bundle's or a segment's
    drag_aspect_ratio: Literal["bundle", "segment"] = "bundle"
    # two_way: the drag's reaction acts on the matrix; one_way: the bundles only follow it
    coupling: Literal["two_way", "one_way"] = "two_way"
    # bundle-bundle contact: no interpenetration (rigid normal penalty) and lubrication of
    # the matrix film between close bundles (model.md §5, libsmc bundleContact)
    contact: Flag = True
    lubrication: Flag = True
    # normal penalty per contact (N/m), f = k delta beyond the initial overlap; none: rigid.
    # A dense random stack cannot compact against rigid contacts (its straight segments do
    # not bend over their crossings); a bundle bending between them, 48 EI/L^3, is 1e3 - 2e4
    # N/m (docs/bundles.md)
    contact_stiffness: Optional[Q("stiffness", gt=0, plausible=(None, 1e9))] = None
    # the contact's projected Gauss-Seidel sweeps per step at most, and the over-relaxation
    # of each pair's correction (1: Gauss-Seidel; 1.5 halves the overlap left on the laid
    # 75 % stack at the same cost, docs/bundles.md)
    contact_sweeps: Count(ge=1, le=1000) = 20
    contact_over_relaxation: Number(gt=0, lt=2) = 1.5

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
    profile_times: list[Q("time", plausible=(-24 * HOUR, 24 * HOUR))] = pydantic.Field(
        default=[-1.0, 0.0, 0.5, 1.0, 2.0, 8.0], max_length=1000)


class Case(Strict):
    name: str
    description: str = ""
    geometry: Geometry
    material: Material
    process: Process
    press: Press
    fibers: Fibers = Fibers()
    bundles: Optional[Bundles] = None          # resolved bundles; off unless given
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
        writes = self.output.max_time / self.numerics.foam.write_interval
        if writes > WRITES:
            raise KeyValueError("numerics.foam.write_interval",
                                f"a write every {self.numerics.foam.write_interval:g} s over "
                                f"output.max_time = {self.output.max_time:g} s is {writes:.3g} "
                                f"time folders: expected at most {WRITES}")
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
    """Read a case YAML, resolve its material card, apply overrides and validate.

    A card named by the case (or by ``--set material=NAME``) that cannot be found is refused
    naming the case file and the key ``material``; the card's own errors name the card."""
    path = Path(path)
    doc = Document.read(path)
    base = path.parent
    overrides = list(overrides or [])
    material = doc.data.get("material")
    origin = {"file": str(path), "key": "material", "line": doc.line(("material",))}
    note = ""
    for item in [o for o in overrides if o.partition("=")[0].strip() == "material"]:
        value = doc.value(item)          # another card by name: found before the other --set
        if isinstance(value, str) or value is None:
            material, note, origin["line"] = value or "", f" (from --set {item})", None
            overrides.remove(item)
    card_dir = base
    if isinstance(material, str):  # a card by name or path: splice it in so --set reaches it
        p = Path(material)
        try:
            card = card_path(base / p if material.strip() and (base / p).exists() else material)
            if not card.is_file():
                raise InputError(f"{card} is not a regular file" if card.exists() else
                                 f"no such card file {card}")
        except InputError as exc:
            raise InputError(exc.reason + note, **origin) from None
        try:
            card_doc = Document.read(card)
        except InputError as exc:      # not a card at all (/etc/passwd, an image): the case's key
            detail = f"line {exc.line}: {exc.reason}" if exc.line else exc.reason
            what = "cannot be read as a material card" if exc.line else "is not a material card"
            raise InputError(f"{_short(str(card))} {what} ({detail}); expected a built-in card "
                             "name or the path of a YAML card (docs/case.md)" + note,
                             **origin) from None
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


def _short(text: str, n: int = 200) -> str:
    return text if len(text) <= n else text[:n] + "..."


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
