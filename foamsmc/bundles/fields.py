"""Fields of the bundles on a mesh: per cell, the length-weighted orientation
tensor A = sum l_s p p / sum l_s of the segments whose midpoints lie in the cell, and the
fiber volume fraction A_b sum l_s / V_cell.  Cells without a segment get A = 0."""

from __future__ import annotations

import numpy as np


def cell_fields(bundles, mesh, scale_z: float = 1.0) -> tuple[np.ndarray, np.ndarray]:
    """(A (N, 3, 3), fiber volume fraction (N,)) on ``mesh`` (foamsmc.foam.build.Mesh),
    cells in blockMesh's order; segments outside the mesh are left out.  ``scale_z``: the mesh
    as smcFoam has closed it, its z (and cell volumes) times ``scale_z`` = h/h0."""
    d = bundles.segments()
    cell = mesh.locate(bundles.midpoints() * np.array([1.0, 1.0, 1.0 / scale_z]))
    keep = cell >= 0
    d, cell = d[keep], cell[keep]
    lengths = np.linalg.norm(d, axis=1)
    pp = np.einsum("s,si,sj->sij", 1.0 / np.maximum(lengths, 1e-300), d, d)   # l p p
    n = len(mesh.volumes())
    A = np.zeros((n, 3, 3))
    np.add.at(A, cell, pp)
    total = np.bincount(cell, lengths, minlength=n)
    A /= np.where(total > 0, total, 1.0)[:, None, None]
    return A, bundles.area * total / (mesh.volumes() * scale_z)
