"""`foamsmc export`: the fiber orientation and fiber volume fraction of an smcFoam run per
element, the input a structural analysis maps onto its part mesh.

The cells of the smcFoam mesh at the chosen write time (the moved mesh, SI metres) with

- ``A``: the second-order orientation tensor (3 x 3, symmetric, trace 1),
- ``fiber_volume_fraction``: the card's fiber volume fraction times the SMC fraction of the
  cell (0 in the air),
- ``alpha.smc``: the SMC fraction.

Formats: ``vtu`` (meshio; one file, the tensor as 9 components, row by row: ParaView shows it
as a tensor) and ``abaqus`` (an input deck of C3D8R elements, labels 1..n in cell order, with
the local material axes from A's principal directions and A's principal values and the fiber
volume fraction per element: foamsmc.structural.abaqus; and ``<name>_orientation.csv`` with one
row per element label: centroid, the six independent components of A and the fiber volume
fraction). The cells come from foamsmc.foam.fields (the
mesh through VTK's OpenFOAM reader, the ASCII fields smcFoam writes from their files).

With a part mesh (``--map MESH``: VTU or Abaqus .inp, in ``--mesh-unit``) the same fields are
written per element of that mesh instead, mapped by foamsmc.structural.mapping (nearest cell
or volume average), in the mesh's own unit and element order.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from foamsmc.config.case import ORIENTATION_COLUMNS, ORIENTATION_COMPONENTS
from foamsmc.errors import InputError
from foamsmc.foam import dictionary
from foamsmc.foam.fields import read_cells, write_time

FORMATS = {"vtu": ".vtu", "abaqus": ".inp"}


def read_orientation(case_dir: str | Path, time: str | None = None):
    """The cells of ``case_dir`` at ``time`` (default: the latest write time with A) as a
    meshio.Mesh with cell data A (n, 3, 3), fiber_volume_fraction and alpha.smc."""
    import meshio

    cells = read_cells(case_dir, ("A", "alpha.smc"), time)
    alpha = np.clip(cells.fields["alpha.smc"], 0.0, 1.0)
    phi = dictionary.built_case(case_dir).material.fibers.volume_fraction * alpha
    return meshio.Mesh(cells.points, [("hexahedron", cells.hexes)],
                       cell_data={"A": [cells.fields["A"]], "fiber_volume_fraction": [phi],
                                  "alpha.smc": [alpha]},
                       field_data={"time": np.array([cells.time])})


def export(case_dir: str | Path, fmt: str = "vtu", output: str | Path | None = None,
           time: str | None = None, overwrite: bool = False, onto: str | Path | None = None,
           method: str = "nearest", mesh_unit: str = "m") -> list[Path]:
    """Write the orientation of ``case_dir`` (see the module docstring); returns the files.
    ``output``: the file to write (default ``DIR/results/orientation_<time>.<ext>``, or
    ``orientation_<time>_on_<mesh>.<ext>`` mapped). ``onto``: a part mesh (VTU or Abaqus
    .inp, coordinates in ``mesh_unit``) to map the orientation onto by ``method``
    (foamsmc.structural.mapping) instead of writing the run's own cells.
    Without ``time``, a run whose latest fields are still decomposed, or that has written
    nothing after t = 0, is refused; an unfinished run is exported with a warning."""
    import sys

    from foamsmc import units
    from foamsmc.foam.run import run_state
    from foamsmc.outputs import Outputs
    from foamsmc.structural import mapping

    if fmt not in FORMATS:
        raise InputError(f"unknown export format {fmt!r}; expected one of {', '.join(FORMATS)}")
    target = None
    if onto is not None:
        try:
            unit = units.parse(f"1 {mesh_unit}", "length")
        except ValueError:
            raise InputError(f"--mesh-unit {mesh_unit!r}: expected a length unit such as mm "
                             "or m") from None
        if method not in mapping.METHODS:
            raise InputError(f"--method {method!r}: expected one of {', '.join(mapping.METHODS)}")
        target = mapping.read_target(onto)
        if fmt == "abaqus" and any(c.type != "hexahedron" for c in target.cells):
            raise InputError("the Abaqus deck is written for 8-node hexahedra (C3D8R); this "
                             "mesh has " + ", ".join(sorted({c.type for c in target.cells}))
                             + ": export it as --format vtu", file=str(onto))
    dictionary.built(case_dir)
    state = run_state(case_dir)
    if time is None:
        if state.decomposed_ahead:
            raise InputError(state.decomposed_note() + " (or give --time)", file=str(case_dir))
        if not state.latest:
            raise InputError("the run has written no time after t = 0 (run it first: "
                             "foamsmc run DIR; --time 0 exports the initial orientation)",
                             file=str(case_dir))
    # the output named and checked before the fields are read, the fields checked (finite,
    # one value per cell of the mesh: foamsmc.foam.fields) before anything is written
    time = write_time(dictionary.built(case_dir), ("A", "alpha.smc"), time)
    t = f"{float(time):g}"
    stem = f"orientation_{t}" + (f"_on_{target.path.stem}" if target is not None else "")
    path = Path(output) if output else Path(case_dir) / "results" / f"{stem}{FORMATS[fmt]}"
    if path.suffix != FORMATS[fmt]:
        raise InputError(f"a {fmt} file ends in {FORMATS[fmt]}", file=str(path))
    names = [path.name] + ([path.stem + "_orientation.csv"] if fmt == "abaqus" else [])
    out = Outputs(path.parent, files=names, overwrite=overwrite)
    for w in state.warnings():
        print(f"foamsmc: warning: {case_dir}: {w}", file=sys.stderr)
    mesh = read_orientation(case_dir, time)
    if target is not None:
        A, phi, smc = mapping.map_orientation(mesh, target, method, unit)
        mesh = meshio_mesh(target.points, target.cells, A, phi, smc)
    with out.writing() as tmp:
        _write(mesh, fmt, tmp / path.name, t, mesh_unit if target is not None else "m")
    return [path.parent / n for n in names]


def meshio_mesh(points, cells, A, phi, smc):
    """A meshio.Mesh of ``cells`` (CellBlocks) with the cell data of read_orientation, the
    values (per element, in the blocks' order) split into the blocks."""
    import meshio

    split = np.cumsum([len(c.data) for c in cells])[:-1]
    return meshio.Mesh(points, cells, cell_data={
        "A": np.split(A, split), "fiber_volume_fraction": np.split(phi, split),
        "alpha.smc": np.split(smc, split)})


def _write(mesh, fmt: str, path: Path, t: str, length_unit: str) -> None:
    import meshio

    if fmt == "vtu":
        out = meshio.Mesh(mesh.points, mesh.cells, cell_data={
            "A": [a.reshape(len(a), 9) for a in mesh.cell_data["A"]],
            "fiber_volume_fraction": mesh.cell_data["fiber_volume_fraction"],
            "alpha.smc": mesh.cell_data["alpha.smc"]})
        meshio.write(path, out, file_format="vtu")
        return
    from foamsmc.structural.abaqus import write_deck
    A = mesh.cell_data["A"][0]
    phi = mesh.cell_data["fiber_volume_fraction"][0]
    write_deck(path, mesh.points, mesh.cells[0].data, A, phi, mesh.cell_data["alpha.smc"][0],
               f"fiber orientation at t = {t} s", length_unit)
    table = path.with_name(path.stem + "_orientation.csv")
    rows = np.column_stack([np.arange(1, len(A) + 1), mesh.points[mesh.cells[0].data].mean(axis=1),
                            *[A[:, i, j] for i, j in ORIENTATION_COMPONENTS], phi])
    header = ("# fiber orientation per element of " + path.name
              + f" at t = {t} s (coordinates in {length_unit})\n"
              + ",".join(["element", *ORIENTATION_COLUMNS, "fiber_volume_fraction"]))
    np.savetxt(table, rows, delimiter=",", header=header, comments="",
               fmt=["%d"] + ["%.9g"] * 10)
