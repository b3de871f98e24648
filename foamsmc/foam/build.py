"""`foamsmc build-case`: the smcFoam case folder of a validated case.

Every file comes from a text template in foamsmc/templates/ (placeholders ``@name``, so OpenFOAM's
and the shell's ``$`` stay as they are) filled with the case's values in SI; what the files
hold is the contract of docs/foam_case_contract.md.  The mesh is block-structured and
known here exactly (:class:`Mesh`); initial fields that depend on position are set by
setFields from the mesh's cell centres (the stack and its temperature profile), so a mesh
refined by hand still gets them. Only an orientation file is written per cell (0/A, for the
case's own mesh): :func:`check_cell_centres` then compares the cells with OpenFOAM's.
"""

from __future__ import annotations

import dataclasses
import math
import re
import shutil
import string
from pathlib import Path

import numpy as np

from foamsmc.config.case import Case, write_case
from foamsmc.errors import InputError
from foamsmc.foam.environment import foam_command

TEMPLATES = Path(__file__).resolve().parents[1] / "templates"     # package data

#: The files of a case, rendered from templates/ of the same path.
FILES = ("system/blockMeshDict", "system/controlDict", "system/fvSchemes", "system/fvSolution",
         "system/setFieldsDict", "system/decomposeParDict",
         "constant/g", "constant/transportProperties", "constant/thermalProperties",
         "constant/pressProperties", "constant/orientationProperties",
         "constant/compactionProperties",
         "0/alpha.smc.orig", "0/U", "0/p_rgh", "0/T", "0/A", "Allrun", "Allclean")

#: Planar isotropic orientation as OpenFOAM's symmTensor components (xx xy xz yy yz zz):
#: the stack's plane is x-y.
PLANAR_ISOTROPIC = (0.5, 0, 0, 0.5, 0, 0)

#: The initial bundle population of a case with a ``bundles`` section (and bundles.vtu).
BUNDLES_FILE = "constant/bundles.csv"
BUNDLE_PROPERTIES = "constant/bundleProperties"
#: What laying the bundles did (a case whose card has fibers.bundle_thickness).
LAYING_FILE = "constant/bundles_laying.txt"

#: Where build-case keeps a case's initial-orientation file.
ORIENTATION_FILE = "constant/initialOrientation.csv"

#: Air displaced by the stack (SI): density at the ambient pressure p, specific heat,
#: conductivity.
AIR = {"rho": 1.2, "Cp": 1005.0, "kappa": 0.026, "p": 1e5}

#: Patch names: the y faces are empty in 2d (one cell) and symmetry planes in 3d.
SIDES = {"2d": ("frontAndBack", "empty"), "3d": ("sides", "symmetry")}


class _Template(string.Template):
    """``@name`` / ``@{name}`` placeholders; an @ not followed by a name (the shell's
    ``"$@"``) is text, ``@@`` is one @."""

    delimiter = "@"
    pattern = (r"@(?:(?P<escaped>@)|(?P<named>[A-Za-z_][A-Za-z0-9_]*)"
               r"|\{(?P<braced>[A-Za-z_][A-Za-z0-9_]*)\}|(?P<invalid>(?!)))")


def num(v: float) -> str:
    """A number for an OpenFOAM dictionary: 12 significant digits, no trailing zeros."""
    return f"{float(v):.12g}"


def vec(v) -> str:
    return "(" + " ".join(num(c) for c in v) + ")"


# --------------------------------------------------------------------------- mesh

@dataclasses.dataclass(frozen=True)
class Mesh:
    """The block-structured mesh of the gap at first contact (SI).

    Block edges along each axis and cells per block: x is split at the stack end (so
    that setFields' box holds exactly the stack), z at the bottom of the vent; y is one
    block of the strip width, centred on y = 0.  Blocks are listed z-block by z-block,
    x fastest, and blockMesh numbers cells block by block, x fastest, then y, then z.
    """

    xs: tuple[float, ...]
    nx: tuple[int, ...]
    ys: tuple[float, float]
    ny: int
    zs: tuple[float, float, float]
    nz: tuple[int, int]
    sides: tuple[str, str]

    @classmethod
    def from_case(cls, case: Case) -> "Mesh":
        g, f = case.geometry, case.numerics.foam
        L, Ls, h0 = g.tool_length, g.stack_length, g.stack_height
        if Ls < L:
            n1 = min(max(math.floor(f.cells_x * Ls / L + 0.5), 1), f.cells_x - 1)
            xs, nx = (0.0, Ls, L), (n1, f.cells_x - n1)
        else:
            xs, nx = (0.0, L), (f.cells_x,)
        nz_low = f.cells_z - f.vent_cells
        zs = (0.0, h0 * nz_low / f.cells_z, h0)       # uniform spacing h0/cells_z in z
        ny = f.cells_y if f.dimension == "3d" else 1
        w = f.strip_width
        return cls(xs, nx, (-0.5 * w, 0.5 * w), ny, zs, (nz_low, f.vent_cells),
                   SIDES[f.dimension])

    @property
    def blocks(self) -> list[tuple[int, int]]:
        """(x block, z block) in blockMeshDict order."""
        return [(i, k) for k in range(len(self.nz)) for i in range(len(self.nx))]

    @property
    def n_cells(self) -> int:
        return sum(self.nx) * self.ny * sum(self.nz)

    def _vertex(self, i: int, j: int, k: int) -> int:
        return i + len(self.xs) * (j + 2 * k)

    def _hex(self, i: int, k: int) -> list[int]:
        v = self._vertex
        return [v(i, 0, k), v(i + 1, 0, k), v(i + 1, 1, k), v(i, 1, k),
                v(i, 0, k + 1), v(i + 1, 0, k + 1), v(i + 1, 1, k + 1), v(i, 1, k + 1)]

    def cells(self) -> tuple[np.ndarray, np.ndarray]:
        """Cell centres (N, 3) in m and the z layer (0 at the bottom mold) of each cell,
        in blockMesh's cell order."""
        centres, layers = [], []

        def mid(a, b, n):
            return a + (np.arange(n) + 0.5) * (b - a) / n

        for i, k in self.blocks:
            xc = mid(self.xs[i], self.xs[i + 1], self.nx[i])
            yc = mid(self.ys[0], self.ys[1], self.ny)
            zc = mid(self.zs[k], self.zs[k + 1], self.nz[k])
            Z, Y, X = np.meshgrid(zc, yc, xc, indexing="ij")      # x fastest, then y, then z
            centres.append(np.column_stack([X.ravel(), Y.ravel(), Z.ravel()]))
            K = np.meshgrid(sum(self.nz[:k]) + np.arange(self.nz[k]), yc, xc, indexing="ij")[0]
            layers.append(K.ravel())
        return np.concatenate(centres), np.concatenate(layers)

    def volumes(self) -> np.ndarray:
        """Cell volumes (N,) in m^3, in blockMesh's cell order."""
        dy = (self.ys[1] - self.ys[0]) / self.ny
        vol = []
        for i, k in self.blocks:
            dx = (self.xs[i + 1] - self.xs[i]) / self.nx[i]
            dz = (self.zs[k + 1] - self.zs[k]) / self.nz[k]
            vol.append(np.full(self.nx[i] * self.ny * self.nz[k], dx * dy * dz))
        return np.concatenate(vol)

    def locate(self, points: np.ndarray) -> np.ndarray:
        """The cell (blockMesh's order) holding each point (M, 3), -1 outside the mesh."""
        points = np.atleast_2d(points)

        def axis(edges, counts, c):
            """Block and cell within it along one axis; -1 outside."""
            b = np.searchsorted(edges, c, side="right") - 1
            b = np.where(c == edges[-1], len(counts) - 1, b)            # the far face
            ok = (b >= 0) & (b < len(counts))
            bb = np.clip(b, 0, len(counts) - 1)
            lo, hi = np.asarray(edges)[bb], np.asarray(edges)[bb + 1]
            n = np.asarray(counts)[bb]
            cell = np.minimum(((c - lo) / (hi - lo) * n).astype(int), n - 1)
            return np.where(ok, bb, -1), cell

        bx, lx = axis(self.xs, self.nx, points[:, 0])
        by, ly = axis(self.ys, (self.ny,), points[:, 1])
        bz, lz = axis(self.zs, self.nz, points[:, 2])
        first = {}
        total = 0
        for i, k in self.blocks:
            first[i, k] = total
            total += self.nx[i] * self.ny * self.nz[k]
        offset = np.array([first.get((i, k), 0) for i, k in zip(bx, bz)], dtype=int)
        nxb = np.asarray(self.nx)[np.clip(bx, 0, None)]
        index = offset + lx + nxb * (ly + self.ny * lz)
        return np.where((bx >= 0) & (by >= 0) & (bz >= 0), index, -1)

    def block_mesh_entries(self) -> dict[str, str]:
        """The vertices, blocks and boundary of blockMeshDict."""
        verts = [f"    {vec((x, y, z))}    // {self._vertex(i, j, k)}"
                 for k, z in enumerate(self.zs) for j, y in enumerate(self.ys)
                 for i, x in enumerate(self.xs)]
        blocks = [f"    hex ({' '.join(map(str, self._hex(i, k)))}) "
                  f"({self.nx[i]} {self.ny} {self.nz[k]}) simpleGrading (1 1 1)"
                  for i, k in self.blocks]
        last_x, last_z = len(self.nx) - 1, len(self.nz) - 1
        # faces with outward normals, from the hex's vertices
        face = {"z-": (0, 3, 2, 1), "z+": (4, 5, 6, 7), "x-": (0, 4, 7, 3), "x+": (1, 2, 6, 5),
                "y-": (0, 1, 5, 4), "y+": (3, 7, 6, 2)}
        patches = [
            ("bottomMold", "wall", [(i, 0, "z-") for i in range(len(self.nx))]),
            ("topMold", "wall", [(i, last_z, "z+") for i in range(len(self.nx))]),
            ("closedEnd", "wall", [(0, k, "x-") for k in range(len(self.nz))]),
            ("endWall", "wall", [(last_x, 0, "x+")]),
            ("vent", "patch", [(last_x, 1, "x+")]),
            (self.sides[0], self.sides[1],
             [(i, k, s) for i, k in self.blocks for s in ("y-", "y+")]),
        ]
        boundary = []
        for name, kind, faces in patches:
            quads = "\n".join(
                "            (" + " ".join(str(self._hex(i, k)[n]) for n in face[s]) + ")"
                for i, k, s in faces)
            boundary.append(f"    {name}\n    {{\n        type {kind};\n        faces\n        (\n"
                            f"{quads}\n        );\n    }}")
        return {"vertices": "\n".join(verts), "blocks": "\n".join(blocks),
                "boundary": "\n".join(boundary)}


# --------------------------------------------------------------------------- temperature

def stack_temperature(case: Case) -> np.ndarray:
    """Temperature (K) of the pre-heated stack at the heights of the mesh's cell layers.

    The pre-heating's conduction profile (``process.preheat_time`` on the bottom mold,
    gap conductance, adiabatic top) on a slab grid of r * cells_z cells, r the smallest odd
    number that makes it at least as fine as ``numerics.oned.thickness_cells``: a slab
    cell centre then lies at each layer centre z_k = (k + 1/2) h0 / cells_z.
    """
    nz = case.numerics.foam.cells_z
    _, profile = stack_temperature_slabs(case)
    r = len(profile) // nz
    return profile[np.arange(nz) * r + r // 2]


def stack_temperature_slabs(case: Case) -> tuple[np.ndarray, np.ndarray]:
    """The pre-heated stack's profile on its slab grid (see :func:`stack_temperature`):
    the slab faces z (m, r * cells_z + 1 of them) and each slab's temperature (K). setFields
    gives a cell the value of the slab its centre lies in, on any mesh of the gap; on the
    case's own mesh every layer centre is a slab centre."""
    from foamsmc.materials.thermal import preheated_profile
    nz = case.numerics.foam.cells_z
    r = max(1, -(-case.numerics.oned.thickness_cells // nz))
    r += 1 - r % 2
    m, p, h0 = case.material, case.process, case.geometry.stack_height
    profile = preheated_profile(r * nz, h0, m.thermal.conductivity, m.density,
                                m.thermal.specific_heat, m.thermal.gap_conductance,
                                p.initial_temperature, p.mold_temperature, p.preheat_time)
    return np.linspace(0.0, h0, r * nz + 1), profile


def initial_orientation(case: Case, mesh: Mesh | None = None) -> np.ndarray | None:
    """A of every cell (N, 6: xx xy xz yy yz zz) from the case's orientation file, the
    nearest point's tensor projected onto a physical one; None for planar isotropic."""
    from scipy.spatial import cKDTree

    from foamsmc.config.case import ORIENTATION_COLUMNS, ORIENTATION_COMPONENTS
    from foamsmc.orientation.jeffery import project_physical
    from foamsmc.tables import read_csv

    source = case.fibers.initial_orientation
    if source == "planar_isotropic":
        return None
    t = read_csv(source, ORIENTATION_COLUMNS)
    if len(t["x"]) == 0:
        raise InputError("no rows", file=source)
    A = np.empty((len(t["x"]), 3, 3))
    for name, (i, j) in zip(ORIENTATION_COLUMNS[3:], ORIENTATION_COMPONENTS):
        A[:, i, j] = A[:, j, i] = t[name]
    traces = np.trace(A, axis1=1, axis2=2)
    if np.any(np.abs(traces - 1) > 0.05):
        k = int(np.argmax(np.abs(traces - 1)))
        raise InputError(f"row {k + 1}: trace of A is {traces[k]:.4g}, expected 1 (an "
                         "orientation tensor)", file=source)
    points = np.column_stack([t["x"], t["y"], t["z"]])
    centres, _ = (mesh or Mesh.from_case(case)).cells()
    _, nearest = cKDTree(points).query(centres)
    A = project_physical(A[nearest])
    return np.column_stack([A[:, 0, 0], A[:, 0, 1], A[:, 0, 2], A[:, 1, 1], A[:, 1, 2],
                            A[:, 2, 2]])


def _symm_tensor_list(values: np.ndarray) -> str:
    return (f"nonuniform List<symmTensor>\n{len(values)}\n(\n"
            + "\n".join(vec(v) for v in values) + "\n)\n")


# --------------------------------------------------------------------------- rendering

def decompose_par_dict(n: int) -> str:
    """system/decomposeParDict for ``n`` processors (simple: slices along the flow)."""
    return _render("system/decomposeParDict", {"n": str(int(n))})


def _render(name: str, values: dict[str, str]) -> str:
    text = (TEMPLATES / name).read_text()
    try:
        return _Template(text).substitute(values)
    except (KeyError, ValueError) as exc:          # a template bug, not the user's
        raise RuntimeError(f"template {TEMPLATES / name}: placeholder {exc} not filled") from None


def _bundle_properties(case: Case, population) -> str:
    from foamsmc.bundles import drag
    r = drag.aspect_ratio(case)
    c_par, c_perp = drag.coefficients(r)
    thickness = case.material.fibers.bundle_thickness
    return _render(BUNDLE_PROPERTIES, {
        "bundleCount": str(population.count), "dragAspectRatio": num(r),
        "dragAspect": case.bundles.drag_aspect_ratio, "dragParallel": num(c_par),
        "dragNormal": num(c_perp), "bundleRadius": num(case.material.fibers.radius),
        "coupling": {"two_way": "twoWay", "one_way": "oneWay"}[case.bundles.coupling],
        "contact": "yes" if case.bundles.contact else "no",
        "lubrication": "yes" if case.bundles.lubrication else "no",
        "contactThickness": ("// contactThickness  (2 bundleRadius)" if thickness is None else
                             f"contactThickness {num(thickness)};      // m: the card's "
                             "bundle_thickness, the stack laid this far apart"),
        "contactSweeps": str(case.bundles.contact_sweeps),
        "contactOverRelaxation": num(case.bundles.contact_over_relaxation),
        "contactStiffness": ("// contactStiffness  1e3;" if case.bundles.contact_stiffness is None
                             else f"contactStiffness  {num(case.bundles.contact_stiffness)};")})


def _check_case(case: Case) -> None:
    # the mesh must tell the sensors apart: each in a cell column of its own
    f, xs = case.numerics.foam, sorted(s.x for s in case.geometry.sensors.values())
    dx = case.geometry.tool_length / f.cells_x
    gaps = [b - a for a, b in zip(xs, xs[1:])]
    if gaps and min(gaps) < dx:
        raise InputError(f"{f.cells_x} cells along the tool are {dx * 1e3:g} mm wide, wider than "
                         f"the closest sensors' spacing {min(gaps) * 1e3:g} mm: expected "
                         f"cells_x >= {math.ceil(case.geometry.tool_length / min(gaps))}",
                         file=case.file, key="numerics.foam.cells_x")
    for name in case.geometry.sensors:
        if not re.fullmatch(r"[A-Za-z_][A-Za-z0-9_]*", name):
            raise InputError("sensor names must be words of letters, digits and _ (they name "
                             "dictionary entries and press.dat columns)", file=case.file,
                             key=f"geometry.sensors.{name}")


def _orientation_entries(case: Case, mesh: Mesh) -> dict[str, str]:
    A = initial_orientation(case, mesh)
    if A is None:
        return {"initialOrientation": "planar isotropic",
                "AInternalField": f"uniform {vec(PLANAR_ISOTROPIC)}"}
    return {"initialOrientation": f"from {ORIENTATION_FILE}, nearest point per cell",
            "AInternalField": _symm_tensor_list(A)}


#: Pairs of the sampled EOS curve in compactionProperties.
EOS_SAMPLES = 200


def eos_table(case: Case) -> str:
    """The card's compaction curve p(E) as (p E) pairs from E = 0 to its last table strain:
    smcFoam interpolates them linearly (the card's PCHIP curve to ~1e-4 of its pressure)."""
    eos = case.material.eos
    E = np.linspace(0.0, eos.strain[-1], EOS_SAMPLES)
    p = eos.pressure_of_strain(E)
    return "\n".join(f"    ({num(pi)} {num(Ei)})" for pi, Ei in zip(p, E))


def fiber_stress_ratio(case: Case) -> float:
    """eta2/eta of smcFoam's orientation-tensor fiber stress: the card's, or 0 when two-way
    coupled bundles carry the fibers' stress themselves (it would count twice)."""
    if case.bundles is not None and case.bundles.coupling == "two_way":
        return 0.0
    return case.material.fibers.eta2_ratio


#: Files a user may edit or a run rewrites (Allrun sets startFrom, run --np the decomposition)
#: and that edited differ from case.yaml harmlessly; the others must match it.
EDITABLE = ("system/decomposeParDict", "Allrun", "Allclean")


def edited_files(case_dir: str | Path, case: Case) -> list[str]:
    """The case's dictionaries that no longer are what its case.yaml gives (edited by hand
    after build-case): post's summary and 1D overlay describe case.yaml, not them. Fields
    in 0/ are left out (setFields and the solver's restarts rewrite them)."""
    d = Path(case_dir)
    start = re.compile(r"^startFrom\s+\w+;.*$", re.M)
    out = []
    for name, text in render(case).items():
        f = d / name
        if name in EDITABLE or name.startswith("0/") or not f.is_file():
            continue
        if start.sub("", f.read_text()) != start.sub("", text):
            out.append(name)
    return out


def _temperature_regions(case: Case, margin) -> str:
    """setFieldsDict regions giving the stack's cells the temperature of their slab."""
    z, T = stack_temperature_slabs(case)
    lo, hi = [-c for c in margin], [case.geometry.stack_length, margin[1]]
    out = []
    for k, Tk in enumerate(T):
        zl = z[k] if k else -margin[2]                 # the end slabs reach past the molds
        zh = z[k + 1] if k < len(T) - 1 else 2 * margin[2]
        out.append(f"    boxToCell {{ box {vec((lo[0], lo[1], zl))} {vec((hi[0], hi[1], zh))}; "
                   f"fieldValues ( volScalarFieldValue T {num(Tk)} ); }}")
    return "\n".join(out)


def render(case: Case) -> dict[str, str]:
    """Text of every file of the case (relative path -> text), nothing written."""
    _check_case(case)
    g, m, p, pr, f = case.geometry, case.material, case.process, case.press, case.numerics.foam
    mesh = Mesh.from_case(case)
    v, fr, th = m.viscosity, m.friction, m.thermal
    sides, sides_type = mesh.sides
    margin = (g.tool_length, f.strip_width, g.stack_height)
    values = {
        "caseName": case.name,
        "geometry": (f"tool {num(g.tool_length)} m, strip {num(f.strip_width)} m of the tool's "
                     f"{num(g.tool_width)} m, gap {num(g.stack_height)} m; stack to "
                     f"x = {num(g.stack_length)} m; vent above z = {num(mesh.zs[1])} m"),
        **mesh.block_mesh_entries(),
        "endTime": num(case.output.max_time), "deltaT": num(f.delta_t),
        "writeInterval": num(f.write_interval), "writeFormat": f.write_format,
        "maxCo": num(f.max_courant),
        "maxDeltaT": num(f.max_delta_t),
        "maxDeltaTFilled": num(f.max_delta_t if f.max_delta_t_filled is None
                               else f.max_delta_t_filled),
        "nOuter": str(f.outer_correctors), "forceTolerance": num(f.force_tolerance),
        "pRelaxation": num(f.pressure_relaxation),
        "viscosityRelaxation": num(f.viscosity_relaxation),
        # compacting, the SMC's phase fraction in every outer iteration: once per step its
        # compaction source lags the pressure and the SMC's mass drifts (docs/foam.md,
        # Compaction); incompressible, once per step is cheaper and changes nothing
        "alphaOuter": "yes" if f.compaction else "no",
        "boxMin": vec([-c for c in margin]),
        "boxMax": vec((g.stack_length, margin[1], 2 * margin[2])),
        "n": str(f.processors),
        "D1": num(v.D1), "shearRate0": num(v.shear_rate_0), "nVisc": num(v.n),
        "Tstar": num(v.T_star), "alpha1": num(v.alpha1), "alpha2": num(v.alpha2),
        "rho": num(m.density), "airNu": num(f.air_viscosity), "airRho": num(AIR["rho"]),
        "airCompressible": "yes" if f.air == "compressible" else "no",
        "airPressure": num(AIR["p"]),
        "smcCp": num(th.specific_heat), "smcKappa": num(th.conductivity),
        "airCp": num(AIR["Cp"]), "airKappa": num(AIR["kappa"]),
        "widthScale": num(g.tool_width / f.strip_width),
        "profile": "\n".join(f"    ({num(gap)} {num(speed)})" for gap, speed in pr.profile),
        "maxForce": num(pr.max_force), "controller": pr.controller,
        "sensitivity": f.press_sensitivity,
        "controlPeriod": num(pr.control_period), "Pp": num(pr.P_p), "Pi": num(pr.P_i),
        "Kp": num(pr.pi.K_p), "Ti": num(pr.pi.T_i),
        "endAfterSwitch": num(f.end_after_switch or case.output.end_after_switch),
        "sensors": "\n".join(f"    {n:<8s}{num(s.x)};" for n, s in g.sensors.items()),
        "sides": sides, "sidesType": sides_type,
        "lambda": num(fr.lambda_), "m": num(fr.m), "v0": num(fr.v0),
        "T0": num(p.initial_temperature), "Tmold": num(p.mold_temperature),
        "conductance": num(th.gap_conductance), "preheat": num(p.preheat_time),
        "internalField": f"uniform {num(p.initial_temperature)}",
        "temperatureRegions": _temperature_regions(case, margin),
        **_orientation_entries(case, mesh),
        "eosName": m.compaction.table, "tensionModulus": num(m.compaction.tension_modulus),
        "eosTable": eos_table(case), "incompressible": "no" if f.compaction else "yes", "ventOpenToEnd": num(f.vent_open_to_end),
        "closure": m.fibers.closure, "shapeFactor": num(m.fibers.shape_factor),
        "interaction": num(m.fibers.interaction), "eta2Ratio": num(fiber_stress_ratio(case)),
    }
    return {name: _render(name, values) for name in FILES}


def _lay(case: Case, drawn, thickness: float, report: Path):
    """The drawn population laid ``thickness`` apart in the stack's height; what it did
    written to ``report`` (docs/bundles.md, "Laying the stack without interpenetration")."""
    import time

    from foamsmc.bundles import laying

    g = case.geometry
    start = time.perf_counter()
    laid, result = laying.lay(drawn, g.stack_height, thickness)
    volume = g.stack_length * case.numerics.foam.strip_width * g.stack_height
    report.write_text(laying.summary(drawn, laid, result, thickness, volume,
                                     time.perf_counter() - start))
    return laid


def build_case(case: Case, outdir: str | Path, overwrite: bool = False) -> Path:
    """Write the smcFoam case of the validated ``case`` into ``outdir``; returns its path.

    Everything is rendered before anything is written, into a sibling folder renamed
    into place at the end.  An existing non-empty ``outdir`` is refused unless
    ``overwrite`` and it holds an earlier build (case.yaml or system/controlDict).
    Besides the files of :data:`FILES`: case.yaml (the resolved case, for ``foamsmc post``)
    and an empty case.foam for ParaView.
    """
    outdir = Path(outdir)
    if outdir.exists() and (not outdir.is_dir() or any(outdir.iterdir())):
        if not overwrite:
            raise InputError("exists and is not empty; give --overwrite to replace it",
                             file=str(outdir))
        if not ((outdir / "case.yaml").is_file() or (outdir / "system" / "controlDict").is_file()):
            raise InputError("is not a case folder built by foamsmc; not replacing it",
                             file=str(outdir))
    files = render(case)
    tmp = outdir.parent / f".{outdir.name}.part"
    shutil.rmtree(tmp, ignore_errors=True)
    try:
        for name, text in files.items():
            path = tmp / name
            path.parent.mkdir(parents=True, exist_ok=True)
            path.write_text(text)
        (tmp / "Allrun").chmod(0o755)
        (tmp / "Allclean").chmod(0o755)
        stored = case
        if case.fibers.initial_orientation != "planar_isotropic":   # kept with the case
            shutil.copyfile(case.fibers.initial_orientation, tmp / ORIENTATION_FILE)
            stored = case.model_copy(update={"fibers": case.fibers.model_copy(
                update={"initial_orientation": ORIENTATION_FILE})})
        write_case(stored, tmp / "case.yaml")
        if case.bundles is not None:             # the initial bundles
            from foamsmc.bundles import generation
            population = generation.from_case(case)
            thickness = case.material.fibers.bundle_thickness
            if thickness is not None:            # laid without interpenetration
                population = _lay(case, population, thickness, tmp / LAYING_FILE)
            generation.write_csv(population, tmp / BUNDLES_FILE)
            generation.write_vtu(population, tmp / "bundles.vtu")
            (tmp / BUNDLE_PROPERTIES).write_text(_bundle_properties(case, population))
            from foamsmc import plots
            plots.save(plots.bundles_top_view(population, f"{case.name}: {population.count} "
                                              f"bundles, tagged sheets {case.bundles.tagged}"),
                       tmp / "bundles_top.png")
        (tmp / "case.foam").touch()
        if outdir.exists():
            shutil.rmtree(outdir)
        tmp.rename(outdir)
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
    return outdir


# --------------------------------------------------------------------------- check

def check_cell_centres(case_dir: str | Path) -> float:
    """Compare OpenFOAM's cell centres (postProcess -func writeCellCentres) of a meshed
    case with :class:`Mesh`'s, on which a per-cell 0/A was written; returns the largest difference
    (m).  Raises RuntimeError if any differs by more than 1e-9 of the domain extent."""
    from foamsmc.config.case import load_case
    from foamsmc.foam.fields import read_internal_field
    d = Path(case_dir)
    case = load_case(d / "case.yaml")
    mesh = Mesh.from_case(case)
    expected, _ = mesh.cells()
    foam_command(["postProcess", "-func", "writeCellCentres", "-time", "0"], d,
                 "log.writeCellCentres")
    try:
        C = read_internal_field(d / "0" / "C")
    finally:
        for name in ("C", "Cx", "Cy", "Cz"):
            (d / "0" / name).unlink(missing_ok=True)
    if C.shape != expected.shape:
        raise RuntimeError(f"{d}: blockMesh made {len(C)} cells, foamsmc expected "
                           f"{len(expected)}; 0/A (from the orientation file) does not fit the mesh")
    extent = np.array([mesh.xs[-1], mesh.ys[1] - mesh.ys[0], mesh.zs[-1]])
    err = np.abs(C - expected)
    if np.any(err > 1e-9 * extent):
        i = int(np.argmax(np.max(err / extent, axis=1)))
        raise RuntimeError(f"{d}: cell {i} lies at {C[i]} in OpenFOAM's mesh but at "
                           f"{expected[i]} in foamsmc's: the cell order of 0/A is wrong")
    return float(err.max())
