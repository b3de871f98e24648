"""The fiber orientation of an smcFoam run mapped onto a structural mesh of the part.

The source is the run's cells at one write time (centres, A, fiber volume fraction, SMC
fraction; foamsmc.foam.export.read_orientation), the target a mesh the analyst gives (VTU or
Abaqus .inp, any 3D element types meshio reads), in its own length unit. A target point
(x, y, z) is looked up in the strip as

- x as it is: the tool's x, 0 at its closed end (the target is placed like the tool);
- y clamped into the strip's width: the strip stands for every y of the tool;
- z relative to the target's own thickness, z_s = h_s (z - z_min)/(z_max - z_min): the run's
  final gap h_s is the part's thickness, whatever the target was drawn at;

and finds the source cell whose centre is nearest in coordinates scaled by the source's cell
size per direction (the containing cell of the strip's uniform box mesh). Two methods:

- ``nearest``: each element takes the values of the cell of its centroid;
- ``volume``: the volume average of the cell values over the element, by 4 x 4 x 4 points per
  hexahedron, 64 per wedge and 10 per tetrahedron, equally weighted (exact where an element is
  a union of whole cells along an axis-aligned grid of it, converging with the points
  otherwise); A is weighted by the SMC fraction, the fiber volume fraction by volume.

Both give each element a convex combination of the cells' A, so trace 1 and non-negative
eigenvalues hold (checked; round-off is projected away). Only the reconstructed fields are
read: the rank count of the run does not enter.
"""

from __future__ import annotations

import contextlib
import io
import itertools
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from foamsmc.errors import InputError

METHODS = ("nearest", "volume")

#: meshio cell types of 3D elements: how many corner nodes, and their sampling weights
_CORNERS = {"tetra": 4, "tetra10": 4, "pyramid": 5, "pyramid13": 5, "wedge": 6, "wedge15": 6,
            "hexahedron": 8, "hexahedron20": 8, "hexahedron27": 8}


@dataclass
class Target:
    """A structural mesh: its points (in its own unit) and 3D cell blocks."""
    points: np.ndarray
    cells: list                 #: meshio CellBlocks of 3D elements, in file order
    path: Path

    @property
    def count(self) -> int:
        return sum(len(c.data) for c in self.cells)


def read_target(path: str | Path) -> Target:
    """The 3D elements of a VTU or Abaqus .inp mesh (meshio); InputError naming the file if it
    cannot be read or holds no 3D element."""
    import meshio

    path = Path(path)
    if path.suffix.lower() not in (".vtu", ".inp"):
        raise InputError("a mesh to map onto is a .vtu or an Abaqus .inp file", file=str(path))
    if not path.is_file():
        raise InputError("no such mesh file", file=str(path))
    said = io.StringIO()
    try:
        # meshio raises many types for a malformed file, prints, and may even exit
        with contextlib.redirect_stdout(said), contextlib.redirect_stderr(said):
            mesh = meshio.read(path)
    except (Exception, SystemExit) as exc:
        undefined = _undefined_node(path) if path.suffix.lower() == ".inp" else None
        if undefined is not None:
            element, node, line = undefined
            raise InputError(f"line {line}: element {element} refers to node {node}, which is "
                             "not defined (expected every node of an *ELEMENT line in a *NODE "
                             "block)", file=str(path)) from None
        why = " ".join(said.getvalue().split()) or str(exc)
        raise InputError(f"cannot read the mesh ({why})", file=str(path)) from None
    cells = [c for c in mesh.cells if c.type in _CORNERS and len(c.data)]
    if not cells:
        found = ", ".join(sorted({c.type for c in mesh.cells})) or "no cells"
        raise InputError(f"no 3D elements to map onto (found {found}); expected hexahedra, "
                         "wedges, pyramids or tetrahedra", file=str(path))
    if not np.isfinite(mesh.points).all():
        raise InputError("the mesh has non-finite node coordinates", file=str(path))
    return Target(np.asarray(mesh.points, dtype=float), cells, path)


def _undefined_node(path: Path) -> tuple[int, int, int] | None:
    """The first element of an Abaqus .inp file referring to a node no *NODE block defines:
    (element label, node label, line number), None if there is none (or the file cannot be
    scanned): the reason meshio's reader fails with a bare KeyError."""
    try:
        text = path.read_text(errors="replace").splitlines()
    except OSError:
        return None
    nodes, elements, section, pending = set(), [], None, None
    try:
        for number, raw in enumerate(text, 1):
            line = raw.strip()
            if not line or line.startswith("**"):
                continue
            if line.startswith("*"):
                key = line[1:].split(",")[0].strip().upper()
                section, pending = ("node" if key == "NODE" else
                                    "element" if key == "ELEMENT" else None), None
                continue
            fields = [f.strip() for f in line.split(",")]
            if section == "node":
                nodes.add(int(fields[0]))
            elif section == "element":
                values = [int(f) for f in fields if f]
                if pending is None:
                    pending = [values[0], values[1:], number]
                else:
                    pending[1] += values
                if not line.endswith(","):
                    elements.append(tuple(pending))
                    pending = None
    except (ValueError, IndexError):
        return None
    for element, refs, number in elements:
        for node in refs:
            if node not in nodes:
                return element, node, number
    return None


def _sample_weights(kind: str) -> np.ndarray:
    """(q, corners) weights of the sampling points of one element's corner nodes."""
    g = (np.arange(4) + 0.5) / 4
    if _CORNERS[kind] == 8:                      # trilinear, VTK's hexahedron order
        u, v, w = (a.ravel() for a in np.meshgrid(g, g, g, indexing="ij"))
        return np.column_stack([(1 - u) * (1 - v) * (1 - w), u * (1 - v) * (1 - w),
                                u * v * (1 - w), (1 - u) * v * (1 - w),
                                (1 - u) * (1 - v) * w, u * (1 - v) * w, u * v * w,
                                (1 - u) * v * w])
    if _CORNERS[kind] == 6:                      # triangle (4 x 4 sub-triangles' centres) x line
        tri = np.array([((i + 1 / 3) / 4, (j + 1 / 3) / 4) for i in range(4) for j in range(4 - i)]
                       + [((i + 2 / 3) / 4, (j + 2 / 3) / 4) for i in range(3) for j in range(3 - i)])
        r, s = np.repeat(tri[:, 0], 4), np.repeat(tri[:, 1], 4)
        w = np.tile(g, len(tri))
        t = 1 - r - s
        return np.column_stack([t * (1 - w), r * (1 - w), s * (1 - w), t * w, r * w, s * w])
    # tetrahedron and pyramid: the interior points of a barycentric lattice, every weight
    # (1 + k)/(n + 2) with the k's summing to 2 (10 points in a tetrahedron)
    n = _CORNERS[kind]
    ks = [k for k in itertools.product(range(3), repeat=n) if sum(k) == 2]
    return (1 + np.array(ks, dtype=float)) / (n + 2)


def map_orientation(source, target: Target, method: str = "nearest",
                    length_unit: float = 1.0) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """A (n, 3, 3), the fiber volume fraction (n,) and the SMC fraction (n,) per element of
    ``target`` (in the order of its cell blocks) from ``source``, a meshio.Mesh of
    read_orientation. ``length_unit``: the target's unit in m. See the module docstring."""
    from scipy.spatial import cKDTree

    if method not in METHODS:
        raise InputError(f"unknown mapping method {method!r}; expected one of "
                         f"{', '.join(METHODS)}")
    hexes = source.cells[0].data
    corners = source.points[hexes]                       # (n, 8, 3)
    centres = corners.mean(axis=1)
    size = np.median(np.ptp(corners, axis=1), axis=0)    # cell size per direction
    lo, hi = source.points.min(axis=0), source.points.max(axis=0)
    A_src = source.cell_data["A"][0]
    phi_src = source.cell_data["fiber_volume_fraction"][0]
    alpha = source.cell_data["alpha.smc"][0]
    tree = cKDTree(centres / size)

    pts = target.points * length_unit
    zmin, zmax = pts[:, 2].min(), pts[:, 2].max()
    if zmax <= zmin:
        raise InputError("the mesh is flat in z: it has no thickness to map the gap onto",
                         file=str(target.path))

    def cells_at(p):
        q = np.column_stack([p[:, 0], np.clip(p[:, 1], lo[1], hi[1]),
                             lo[2] + (hi[2] - lo[2]) * (p[:, 2] - zmin) / (zmax - zmin)])
        return tree.query(q / size)[1]

    A_out, phi_out, smc_out = [], [], []
    for block in target.cells:
        nodes = pts[block.data[:, :_CORNERS[block.type]]]       # (m, corners, 3)
        if method == "nearest":
            W = np.full((1, nodes.shape[1]), 1 / nodes.shape[1])
        else:
            W = _sample_weights(block.type)
        samples = np.einsum("qc,mcd->mqd", W, nodes)             # (m, q, 3)
        which = cells_at(samples.reshape(-1, 3)).reshape(len(nodes), len(W))
        a = alpha[which]
        wA = np.where(a.sum(axis=1, keepdims=True) > 0, a, 1.0)  # no SMC at all: plain mean
        A_out.append(np.einsum("mq,mqij->mij", wA, A_src[which]) / wA.sum(axis=1)[:, None, None])
        phi_out.append(phi_src[which].mean(axis=1))
        smc_out.append(a.mean(axis=1))
    return _physical(np.concatenate(A_out)), np.concatenate(phi_out), np.concatenate(smc_out)


def _physical(A: np.ndarray) -> np.ndarray:
    """A symmetric, trace 1, eigenvalues >= 0: the round-off of a convex combination removed
    (a larger departure is an error of the mapping, not round-off)."""
    from foamsmc.orientation.jeffery import project_physical

    w = np.linalg.eigvalsh(0.5 * (A + np.swapaxes(A, 1, 2)))
    assert w.min() > -1e-9 and np.abs(w.sum(axis=1) - 1).max() < 1e-9, "not a convex combination"
    return project_physical(A)
