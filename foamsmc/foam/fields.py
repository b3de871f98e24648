"""The cell fields of an smcFoam run at its write times on the moved mesh, SI units: one
place for export, post and the gap profiles. The mesh comes from VTK's OpenFOAM reader
(pyvista), the values from the field files themselves, ASCII or binary, through foamlib (VTK
reads setFields' integer lists in 0/ as zeros)."""

from __future__ import annotations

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


def read_internal_field(path: str | Path, cells: int | None = None) -> np.ndarray:
    """internalField of an OpenFOAM field file, ASCII or binary (foamlib): (N,) scalars, (N, 3)
    vectors or (N, 6) symmTensors (xx xy xz yy yz zz); a uniform value as a 0-d, (3,) or (6,)
    array, or repeated for each of ``cells`` cells if given."""
    from foamlib import FoamFieldFile

    path = Path(path)
    try:
        v = np.asarray(FoamFieldFile(path).internal_field, dtype=float)
    except FileNotFoundError:
        raise InputError("no such field file", file=str(path)) from None
    except Exception as exc:          # foamlib's parser raises its own types on bad files
        raise InputError(f"cannot read the internalField ({exc})", file=str(path)) from None
    # foamlib gives a uniform value as a float or a (3,) / (6,) array, a list as (N, ...)
    uniform = v.ndim == 0 or (v.ndim == 1 and v.size in (3, 6) and v.size != cells)
    if uniform and cells is not None:
        return np.tile(v, (cells,) + (1,) * v.ndim)
    return v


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


def read_cells(case_dir: str | Path, names, time: str | None = None) -> Cells:
    """The fields ``names`` of ``case_dir`` at the write time ``time`` (default: the latest
    with all of them). symmTensors come back as (n, 3, 3)."""
    import pyvista as pv

    from foamsmc.foam.dictionary import built

    d = built(case_dir)
    times = write_times(d, names)
    if not times:
        raise InputError(f"no mesh or no write time with the fields {', '.join(names)}: run "
                         "the case first (foamsmc run)", file=str(d))
    if time is None:
        time = times[-1]
    elif time not in times:
        raise InputError(f"no write time {time!r} with {', '.join(names)}; the case has "
                         f"{', '.join(times)}", file=str(d))
    foam = d / "case.foam"
    foam.touch(exist_ok=True)
    reader = pv.OpenFOAMReader(str(foam))
    reader.skip_zero_time = False          # VTK skips 0/ by default: the initial fields
    reader.set_active_time_value(float(time))
    reader.cell_to_point_creation = False
    reader.disable_all_patch_arrays()
    reader.enable_patch_array("internalMesh")
    reader.disable_all_cell_arrays()       # the mesh only: values from the files below
    grid = reader.read()["internalMesh"]
    if not np.all(grid.celltypes == _VTK_HEXAHEDRON):
        raise InputError("smcFoam cases are hexahedral meshes (blockMesh) only", file=str(d))
    n = grid.n_cells
    fields = {}
    for name in names:
        v = read_internal_field(d / time / name, n)
        if len(v) != n:
            raise InputError(f"{len(v)} values for {n} cells", file=str(d / time / name))
        if v.ndim == 2 and v.shape[1] == 6:
            t = np.empty((n, 3, 3))
            for c, (i, j) in enumerate(_SYMM):
                t[:, i, j] = t[:, j, i] = v[:, c]
            v = t
        fields[name] = v
    return Cells(float(time), np.asarray(grid.points, dtype=float),
                 np.asarray(grid.cells_dict[_VTK_HEXAHEDRON]), fields)
