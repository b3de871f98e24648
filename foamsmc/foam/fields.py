"""The cell fields of an smcFoam run at its write times on the moved mesh, SI units: one
place for export, post and the gap profiles. The mesh comes from VTK's OpenFOAM reader
(pyvista), the values from the field files themselves, ASCII or binary, through foamlib (VTK
reads setFields' integer lists in 0/ as zeros)."""

from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from foamsmc.errors import InputError

#: OpenFOAM writes a symmTensor xx, xy, xz, yy, yz, zz.
_SYMM = ((0, 0), (0, 1), (0, 2), (1, 1), (1, 2), (2, 2))
_VTK_HEXAHEDRON = 12


@dataclass
class Cells:
    """The hexahedral cells of a case at one write time."""
    time: float                     #: s
    points: np.ndarray              #: (m, 3) mesh points, m
    hexes: np.ndarray               #: (n, 8) point indices of each cell
    fields: dict[str, np.ndarray]   #: name -> (n,), (n, 3) or (n, 3, 3) cell values, SI

    @property
    def centroids(self) -> np.ndarray:
        """(n, 3) the mean of each hexahedron's vertices, m."""
        return self.points[self.hexes].mean(axis=1)


#: The values per cell of an OpenFOAM field class (``vol<Type>Field`` and the like).
_COMPONENTS = {"Scalar": (), "Vector": (3,), "SymmTensor": (6,), "SphericalTensor": (),
               "Tensor": (9,)}


#: The class smcFoam writes each of its fields in: a file of another class is refused.
EXPECTED_CLASS = {"A": "volSymmTensorField", "alpha.smc": "volScalarField",
                  "alpha.air": "volScalarField", "T": "volScalarField", "p": "volScalarField",
                  "p_rgh": "volScalarField", "mu": "volScalarField", "rho": "volScalarField",
                  "U": "volVectorField"}

#: How far an orientation tensor may be off trace 1 and eigenvalues in [0, 1] (the solver
#: projects A back after each step; round-off and the written digits stay far below this).
ORIENTATION_TOLERANCE = 1e-3


def check_orientation(A: np.ndarray, path: str | Path, uniform: bool = False) -> None:
    """InputError naming ``path`` and the first cell if a value of A (n, 6) symmTensors, or
    (n, 3, 3)) is not an orientation tensor: trace 1, eigenvalues in [0, 1]."""
    A = np.asarray(A, dtype=float)
    if A.ndim == 1:
        A = A[None]
    if A.shape[-1] == 6:
        t = np.empty(A.shape[:-1] + (3, 3))
        for c, (i, j) in enumerate(_SYMM):
            t[..., i, j] = t[..., j, i] = A[..., c]
        A = t
    if not len(A):
        return
    tol = ORIENTATION_TOLERANCE
    trace = np.trace(A, axis1=-2, axis2=-1)
    eig = np.linalg.eigvalsh(A)
    bad = np.flatnonzero((np.abs(trace - 1) > tol) | (eig.min(axis=1) < -tol)
                         | (eig.max(axis=1) > 1 + tol))
    if bad.size:
        c = int(bad[0])
        which = "the uniform value" if uniform else f"the value of cell {c}"
        raise InputError(f"internalField: {which} is not an orientation tensor "
                         f"(trace {trace[c]:.6g}, eigenvalues {', '.join(f'{e:.4g}' for e in eig[c])}; "
                         f"expected trace 1 and eigenvalues in [0, 1] within {tol:g}"
                         + (f"; {bad.size} cells in all" if bad.size > 1 else "") + ")",
                         file=str(path))


def _per_cell(field_class: str | None) -> tuple[int, ...] | None:
    """The shape of one cell's value for a field class, None for a class not known here."""
    m = re.search(r"(Scalar|Vector|SymmTensor|SphericalTensor|Tensor)Field$", field_class or "")
    return _COMPONENTS[m[1]] if m else None


#: The header entries read from a field file's text (also in a binary file: its header and
#: the internalField's keyword line are text).
_HEADER = re.compile(rb"\bFoamFile\s*\{([^{}]*)\}")
_KEYWORD = re.compile(rb"(?m)^[ \t]*internalField\s+(uniform|nonuniform)\b")
_LIST = re.compile(rb"(?m)^[ \t]*internalField\s+nonuniform\s+List<(\w+)>\s*(\d+)\s*\(")
_ENTRY = re.compile(rb"\(([^()]*)\)")
_END = re.compile(rb"\)\s*;")
_LIST_TYPES = {"scalar": 1, "vector": 3, "symmTensor": 6, "tensor": 9, "sphericalTensor": 1}


def _header(raw: bytes) -> dict[str, str]:
    """``format`` and ``class`` of the file's FoamFile header (those found)."""
    m = _HEADER.search(raw[:4096])
    out = {}
    for key in ("format", "class"):
        e = re.search(rb"\b" + key.encode() + rb"\s+(\w+)\s*;", m[1]) if m else None
        if e:
            out[key] = e[1].decode("ascii", "replace")
    return out


def _ascii_list(raw: bytes, path: Path) -> np.ndarray | None:
    """The internalField ``nonuniform List<T> N (...)`` of an ASCII field file as (N,) or
    (N, components), checked before anything parses it (foamlib takes minutes over a list
    cut off in the middle); None for another form (foamlib reads it)."""
    m = _LIST.search(raw)
    if m is None or m[1].decode() not in _LIST_TYPES:
        return None
    kind, count, comps = m[1].decode(), int(m[2]), _LIST_TYPES[m[1].decode()]
    where = dict(file=str(path))
    end = _END.search(raw, m.end())
    if end is None:
        raise InputError(f"internalField: the list of {count} values does not end (no ');'): "
                         "the file is cut off (a run stopped while writing it?)", **where)
    body = raw[m.end():end.start()]
    if comps == 1:
        if b"(" in body:
            raise InputError(f"internalField: List<{kind}> {count} holds entries in "
                             "parentheses; a scalar is one number", **where)
        tokens = body.split()
    else:
        entries = _ENTRY.findall(body)
        if _ENTRY.sub(b"", body).strip():              # text outside the entries
            raise InputError(f"internalField: List<{kind}> {count}: expected entries "
                             f"({' '.join(['v'] * comps)}), found other text", **where)
        sizes = sorted({len(e.split()) for e in entries} - {comps})
        if sizes:
            raise InputError(f"internalField: List<{kind}> entries of {sizes[0]} values, a "
                             f"{kind} has {comps}", **where)
        tokens = b" ".join(entries).split()
    if len(tokens) != count * comps:
        raise InputError(f"internalField: List<{kind}> {count} holds {len(tokens) // comps} "
                         "values (cut off or edited?)", **where)
    try:
        v = np.array(tokens, dtype=float)
    except ValueError:
        raise InputError(f"internalField: List<{kind}>: expected numbers", **where) from None
    return v.reshape(count, comps) if comps > 1 else v


def read_internal_field(path: str | Path, cells: int | None = None) -> np.ndarray:
    """internalField of an OpenFOAM field file, ASCII or binary (foamlib): (N,) scalars, (N, 3)
    vectors or (N, 6) symmTensors (xx xy xz yy yz zz); a uniform value as a 0-d, (3,) or (6,)
    array, or repeated for each of ``cells`` cells if given.

    Refused (InputError naming the file): a file that cannot be parsed (a list cut off, or
    with fewer or more values than its count), values that are not finite, values with
    another number of components than the field's class has (a ``List<scalar>`` in a
    volVectorField), and, given ``cells``, a list of another length than the mesh's cell
    count."""
    from foamlib import FoamFieldFile

    path = Path(path)
    try:
        raw_bytes = path.read_bytes()
    except FileNotFoundError:
        raise InputError("no such field file", file=str(path)) from None
    except OSError as exc:
        raise InputError(f"cannot read the file ({exc.strerror})", file=str(path)) from None
    head = _header(raw_bytes)
    expected = EXPECTED_CLASS.get(path.name)
    if expected is not None and head.get("class") != expected:
        found = f"declares class {head['class']}" if "class" in head else \
            "declares no class in its FoamFile header"
        raise InputError(f"the file {found}; expected class {expected} (smcFoam's "
                         f"{path.name})", file=str(path))
    keyword = _KEYWORD.search(raw_bytes)
    uniform = None if keyword is None else keyword[1] == b"uniform"
    field_class = head.get("class")
    v = _ascii_list(raw_bytes, path) if head.get("format", "ascii") == "ascii" and \
        uniform is False else None
    if v is None:
        try:
            raw = FoamFieldFile(path).internal_field
        except Exception as exc:      # foamlib's parser raises its own types on bad files
            first = (str(exc).strip().splitlines() or [type(exc).__name__])[0].rstrip(":")
            raise InputError(f"cannot read the internalField ({first}; the file is cut off "
                             "or corrupted?)", file=str(path)) from None
        try:
            v = np.asarray(raw, dtype=float)
        except (TypeError, ValueError):
            raise InputError("internalField: expected numbers (uniform VALUE or nonuniform "
                             "List<TYPE> N (...) with N values)", file=str(path)) from None
    per_cell = _per_cell(field_class)
    if uniform is None:   # not told by the text: foamlib gives a uniform value as a float or
        # a (3,) / (6,) array, a list as (N, ...)
        uniform = v.ndim == 0 if per_cell == () else (
            v.shape == per_cell if per_cell is not None
            else v.ndim == 1 and v.size in (3, 6) and v.size != cells)
    what = f"a {field_class}" if field_class else "the field"
    one = v.shape if uniform else v.shape[1:]
    if v.ndim == 0 and not uniform:
        raise InputError("internalField nonuniform: expected a list of values, one per cell",
                         file=str(path))
    if per_cell is not None and one != per_cell:
        raise InputError(f"internalField: values of {int(np.prod(one))} component(s), "
                         f"{what} has {int(np.prod(per_cell))} per cell", file=str(path))
    if not np.all(np.isfinite(v)):
        if uniform:
            raise InputError("internalField: the uniform value is not a finite number (the "
                             "run diverged, or the file is corrupted)", file=str(path))
        bad = int(np.flatnonzero(~np.isfinite(v.reshape(len(v), -1)).all(axis=1))[0])
        raise InputError(f"internalField: the value of cell {bad} is not a finite number "
                         "(the run diverged, or the file is corrupted)", file=str(path))
    if not uniform and cells is not None and len(v) != cells:
        raise InputError(f"internalField: {len(v)} values for the mesh's {cells} cells",
                         file=str(path))
    if path.name == "A" and field_class == "volSymmTensorField":
        check_orientation(v, path, uniform)
    if uniform and cells is not None:
        return np.tile(v, (cells,) + (1,) * v.ndim)
    return v


def mesh_cells(case_dir: str | Path) -> int | None:
    """The cell count of the case's mesh: from constant/polyMesh/owner's header (OpenFOAM
    writes ``note "nPoints:.. nCells:.."``), else from the largest cell label of the owners
    and neighbours + 1 (read as text, or by foamlib for a binary file); None without a mesh
    (or one that cannot be read)."""
    mesh = Path(case_dir) / "constant" / "polyMesh"
    if not (mesh / "owner").is_file():
        return None
    with (mesh / "owner").open("rb") as fh:
        m = re.search(rb"nCells:\s*(\d+)", fh.read(4096))
    if m:
        return int(m[1])
    try:
        labels = [_labels(mesh / n) for n in ("owner", "neighbour") if (mesh / n).is_file()]
        return int(max(a.max() for a in labels if a.size)) + 1
    except Exception:                 # foamlib's parser raises its own types on bad files
        return None


_LABELS = re.compile(rb"(?s)\}.*?(?:^|\s)(\d+)\s*\((.*?)\)")


def _labels(path: Path) -> np.ndarray:
    """The labels of a polyMesh labelList file (owner, neighbour)."""
    raw = path.read_bytes()
    head = _header(raw)
    if head.get("format", "ascii") == "ascii":
        h = _HEADER.search(raw)
        m = _LABELS.search(raw, h.end() - 1 if h else 0)
        if m:
            v = np.array(m[2].split(), dtype=np.int64)
            if len(v) == int(m[1]):
                return v
    from foamlib import FoamFile
    return np.asarray(FoamFile(path)[None])


def time_folders(folder: Path) -> list[Path]:
    """The time folders of a case or of one of its processor folders, sorted by time
    (foamlib's listing, the same layer that reads the fields)."""
    from foamlib import FoamCase

    if not Path(folder).is_dir():
        return []
    return [Path(t.path) for t in FoamCase(folder)]


def times(case_dir: Path) -> list[float]:
    """Time folders of the case (and of processor0), sorted."""
    return sorted({float(p.name) for d in (case_dir, case_dir / "processor0")
                   for p in time_folders(d)})


def write_times(case_dir: str | Path, names=("A", "alpha.smc")) -> list[str]:
    """The time folders of a meshed case that hold all the fields ``names``, by time."""
    case_dir = Path(case_dir)
    if not (case_dir / "constant" / "polyMesh" / "owner").is_file():
        return []
    return [p.name for p in time_folders(case_dir) if all((p / n).is_file() for n in names)]


def write_time(case_dir: str | Path, names, time: str | None = None) -> str:
    """The write time folder ``time`` of ``case_dir`` if it holds the fields ``names``
    (default: the latest that does); InputError naming the case otherwise."""
    case_dir = Path(case_dir)
    mesh = case_dir / "constant" / "polyMesh"
    if not mesh.is_dir():
        raise InputError("constant/polyMesh is missing: the case has no mesh (foamsmc run "
                         "meshes it; or run blockMesh in it)", file=str(case_dir))
    if not (mesh / "owner").is_file():
        raise InputError("constant/polyMesh/owner is missing: the mesh is incomplete (mesh "
                         "the case again: blockMesh)", file=str(case_dir))
    if time is not None:
        folder = case_dir / time
        if folder.exists() and not folder.is_dir():
            raise InputError(f"--time {time}: {time} is not a write time folder (it is a "
                             "file); expected a folder holding the fields "
                             f"{', '.join(names)}", file=str(folder))
        if folder.is_dir():
            missing = [n for n in names if not (folder / n).is_file()]
            if missing:
                raise InputError(f"--time {time}: the write time folder has no "
                                 f"{', '.join(missing)} (expected the fields "
                                 f"{', '.join(names)})", file=str(folder))
    times = write_times(case_dir, names)
    if not times:
        raise InputError(f"no mesh or no write time with the fields {', '.join(names)}: run "
                         "the case first (foamsmc run)", file=str(case_dir))
    if time is None:
        return times[-1]
    if time not in times:
        raise InputError(f"no write time {time!r} with {', '.join(names)}; the case has "
                         f"{', '.join(times)}", file=str(case_dir))
    return time


def read_cells(case_dir: str | Path, names, time: str | None = None) -> Cells:
    """The fields ``names`` of ``case_dir`` at the write time ``time`` (default: the latest
    with all of them). symmTensors come back as (n, 3, 3)."""
    import pyvista as pv

    from foamsmc.foam.dictionary import built

    d = built(case_dir)
    time = write_time(d, names, time)
    # the values first, against the mesh's cell count: VTK reads the fields' headers too and
    # prints its own errors for a file it cannot use
    n = mesh_cells(d)
    if not n:
        raise InputError("cannot read the cell count (no nCells note in its header, and no "
                         "cell labels read): expected OpenFOAM's labelList of the faces' "
                         "owner cells", file=str(d / "constant" / "polyMesh" / "owner"))
    values = {name: read_internal_field(d / time / name, n) for name in names}
    foam = d / "case.foam"                 # VTK's handle on the case (build-case writes it)
    made = not foam.exists()
    if made:
        foam.touch()
    try:
        reader = pv.OpenFOAMReader(str(foam))
        reader.skip_zero_time = False          # VTK skips 0/ by default: the initial fields
        reader.set_active_time_value(float(time))
        reader.cell_to_point_creation = False
        reader.disable_all_patch_arrays()
        reader.enable_patch_array("internalMesh")
        reader.disable_all_cell_arrays()       # the mesh only: values from the files below
        grid = reader.read()["internalMesh"]
    finally:
        if made:
            foam.unlink(missing_ok=True)
    if not np.all(grid.celltypes == _VTK_HEXAHEDRON):
        raise InputError("smcFoam cases are hexahedral meshes (blockMesh) only", file=str(d))
    if n is not None and grid.n_cells != n:
        raise InputError(f"the mesh at t = {time} has {grid.n_cells} cells, "
                         f"constant/polyMesh/owner says {n}", file=str(d))
    n = grid.n_cells
    fields = {}
    for name in names:
        v = values[name] if name in values else read_internal_field(d / time / name, n)
        if v.ndim == 2 and v.shape[1] == 6:
            t = np.empty((n, 3, 3))
            for c, (i, j) in enumerate(_SYMM):
                t[:, i, j] = t[:, j, i] = v[:, c]
            v = t
        fields[name] = v
    return Cells(float(time), np.asarray(grid.points, dtype=float),
                 np.asarray(grid.cells_dict[_VTK_HEXAHEDRON]), fields)
