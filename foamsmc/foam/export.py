"""`foamsmc export`: the fiber orientation and fiber volume fraction of an smcFoam run per
element, the input a structural analysis maps onto its part mesh.

The cells of the smcFoam mesh at the chosen write time (the moved mesh, SI metres) with

- ``A``: the second-order orientation tensor (3 x 3, symmetric, trace 1),
- ``fiber_volume_fraction``: the card's fiber volume fraction times the SMC fraction of the
  cell (0 in the air),
- ``alpha.smc``: the SMC fraction.

Formats (meshio): ``vtu`` (one file, the tensor as 9 components, row by row: ParaView shows it
as a tensor) and ``abaqus`` (the mesh as ``.inp``, element labels 1..n in cell order, and
``<name>_orientation.csv`` with one row per element label: centroid, the six independent
components of A and the fiber volume fraction). The fields are read with VTK's OpenFOAM
reader (pyvista); smcFoam writes ASCII fields.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from foamsmc.config.case import ORIENTATION_COLUMNS, ORIENTATION_COMPONENTS, load_case
from foamsmc.errors import InputError

FORMATS = {"vtu": ".vtu", "abaqus": ".inp"}

#: VTK's OpenFOAM reader orders a symmTensor xx, yy, zz, xy, yz, xz.
_VTK_SYMM = ((0, 0), (1, 1), (2, 2), (0, 1), (1, 2), (0, 2))
_VTK_HEXAHEDRON = 12


def write_times(case_dir: Path) -> list[str]:
    """The time folders of a meshed case that hold the fields A and alpha.smc, by time."""
    from foamsmc.foam.run import time_folders

    case_dir = Path(case_dir)
    if not (case_dir / "constant" / "polyMesh" / "owner").is_file():
        return []
    return [p.name for p in time_folders(case_dir)
            if (p / "A").is_file() and (p / "alpha.smc").is_file()]


def centroids(mesh) -> np.ndarray:
    """Cell centroids (n, 3) of a :func:`read_orientation` mesh (the mean of the hexahedra's
    vertices), m."""
    return mesh.points[mesh.cells[0].data].mean(axis=1)


def read_orientation(case_dir: str | Path, time: str | None = None):
    """The cells of ``case_dir`` at ``time`` (default: the latest write time with A) as a
    meshio.Mesh with cell data A (n, 3, 3), fiber_volume_fraction and alpha.smc."""
    import meshio
    import pyvista as pv

    d = Path(case_dir)
    if not (d / "case.yaml").is_file():
        raise InputError("not an smcFoam case folder of foamsmc build-case (no case.yaml)",
                         file=str(d))
    times = write_times(d)
    if not times:
        raise InputError("no mesh or no write time with the fields A and alpha.smc: run the "
                         "case first (foamsmc run)", file=str(d))
    if time is None:
        time = times[-1]
    elif time not in times:
        raise InputError(f"no write time {time!r} with A and alpha.smc; the case has "
                         f"{', '.join(times)}", file=str(d))
    foam = d / "case.foam"
    foam.touch(exist_ok=True)
    reader = pv.OpenFOAMReader(str(foam))
    reader.set_active_time_value(float(time))
    reader.cell_to_point_creation = False
    reader.disable_all_patch_arrays()
    reader.enable_patch_array("internalMesh")
    grid = reader.read()["internalMesh"]
    if not np.all(grid.celltypes == _VTK_HEXAHEDRON):
        raise InputError("export handles hexahedral meshes (blockMesh) only", file=str(d))
    for name in ("A", "alpha.smc"):
        if name not in grid.cell_data:
            raise InputError(f"time {time} has no field {name}", file=str(d / time))
    A6 = np.asarray(grid.cell_data["A"], dtype=float)
    A = np.empty((len(A6), 3, 3))
    for c, (i, j) in enumerate(_VTK_SYMM):
        A[:, i, j] = A[:, j, i] = A6[:, c]
    alpha = np.clip(np.asarray(grid.cell_data["alpha.smc"], dtype=float), 0.0, 1.0)
    phi = load_case(d / "case.yaml").material.fibers.volume_fraction * alpha
    hexes = np.asarray(grid.cells_dict[_VTK_HEXAHEDRON])
    return meshio.Mesh(np.asarray(grid.points, dtype=float), [("hexahedron", hexes)],
                       cell_data={"A": [A], "fiber_volume_fraction": [phi],
                                  "alpha.smc": [alpha]},
                       field_data={"time": np.array([float(time)])})


def export(case_dir: str | Path, fmt: str = "vtu", output: str | Path | None = None,
           time: str | None = None) -> list[Path]:
    """Write the orientation of ``case_dir`` (see the module docstring); returns the files.
    ``output``: the file to write (default ``DIR/results/orientation_<time>.<ext>``)."""
    import meshio

    if fmt not in FORMATS:
        raise InputError(f"unknown export format {fmt!r}; expected one of {', '.join(FORMATS)}")
    mesh = read_orientation(case_dir, time)
    t = f"{mesh.field_data['time'][0]:g}"
    path = Path(output) if output else Path(case_dir) / "results" / f"orientation_{t}{FORMATS[fmt]}"
    if path.suffix != FORMATS[fmt]:
        raise InputError(f"a {fmt} file ends in {FORMATS[fmt]}", file=str(path))
    path.parent.mkdir(parents=True, exist_ok=True)
    A = mesh.cell_data["A"][0]
    phi = mesh.cell_data["fiber_volume_fraction"][0]
    if fmt == "vtu":
        out = meshio.Mesh(mesh.points, mesh.cells,
                          cell_data={"A": [A.reshape(len(A), 9)],
                                     "fiber_volume_fraction": [phi],
                                     "alpha.smc": mesh.cell_data["alpha.smc"]})
        meshio.write(path, out, file_format="vtu")
        return [path]
    meshio.write(path, meshio.Mesh(mesh.points, mesh.cells), file_format="abaqus")
    table = path.with_name(path.stem + "_orientation.csv")
    rows = np.column_stack([np.arange(1, len(A) + 1), centroids(mesh),
                            *[A[:, i, j] for i, j in ORIENTATION_COMPONENTS], phi])
    header = ("# fiber orientation per element of " + path.name + f" at t = {t} s (SI, m)\n"
              + ",".join(["element", *ORIENTATION_COLUMNS, "fiber_volume_fraction"]))
    np.savetxt(table, rows, delimiter=",", header=header, comments="",
               fmt=["%d"] + ["%.9g"] * 10)
    return [path, table]
