"""Mapping the orientation onto a part mesh (foamsmc.structural.mapping, `export --map`):
the containing cell exactly, volume averages exact on aligned elements, trace 1 and
non-negative eigenvalues on any element type, units, and bad meshes refused."""

import meshio
import numpy as np
import pytest

from foamsmc.errors import InputError
from foamsmc.structural.mapping import map_orientation, read_target

NX, NZ = 10, 3
L, W, H = 0.1, 0.05, 3e-3            # the source strip (m): x, y, the gap


def box(nx, ny, nz, x, y, z):
    """Points and hexahedra (VTK order) of a box mesh over the ranges x, y, z."""
    gx, gy, gz = (np.linspace(*r, n + 1) for r, n in ((x, nx), (y, ny), (z, nz)))
    P = np.array([(a, b, c) for c in gz for b in gy for a in gx])
    idx = lambda i, j, k: i + (nx + 1) * (j + (ny + 1) * k)
    hexes = np.array([[idx(i, j, k), idx(i + 1, j, k), idx(i + 1, j + 1, k), idx(i, j + 1, k),
                       idx(i, j, k + 1), idx(i + 1, j, k + 1), idx(i + 1, j + 1, k + 1),
                       idx(i, j + 1, k + 1)]
                      for k in range(nz) for j in range(ny) for i in range(nx)])
    return P, hexes


def planar(theta, a1):
    """A planar orientation tensor with principal value a1 along the angle theta in x-y."""
    p, q = np.array([np.cos(theta), np.sin(theta), 0]), np.array([-np.sin(theta), np.cos(theta), 0])
    return a1 * np.outer(p, p) + (1 - a1) * np.outer(q, q)


@pytest.fixture
def source():
    """The strip's cells, cell (i, k) with its own planar A and fiber fraction, the top layer's
    last cell air."""
    P, hexes = box(NX, 1, NZ, (0, L), (-W / 2, W / 2), (0, H))
    n = len(hexes)
    A = np.array([planar(0.1 * c, 0.5 + 0.04 * (c % NX)) for c in range(n)])
    alpha = np.ones(n)
    alpha[-1] = 0.0
    phi = 0.23 * alpha * (1 + 0.01 * np.arange(n))
    return meshio.Mesh(P, [("hexahedron", hexes)], cell_data={
        "A": [A], "fiber_volume_fraction": [phi], "alpha.smc": [alpha]})


def target(nx, ny, nz, tmp_path, name="part.vtu", thickness=4.0, kind="hexahedron"):
    """A part mesh in mm: the tool's 100 mm, 450 mm wide, ``thickness`` mm."""
    P, hexes = box(nx, ny, nz, (0, 100), (0, 450), (0, thickness))
    cells = [("hexahedron", hexes)]
    if kind == "tetra":     # each hexahedron into 6 tetrahedra about its 0-6 diagonal
        split = [(0, 1, 2, 6), (0, 2, 3, 6), (0, 3, 7, 6), (0, 7, 4, 6), (0, 4, 5, 6), (0, 5, 1, 6)]
        cells = [("tetra", np.vstack([hexes[:, list(t)] for t in split]))]
    meshio.write(tmp_path / name, meshio.Mesh(P, cells))
    return read_target(tmp_path / name)


def test_nearest_is_the_containing_cell(source, tmp_path):
    """Every element takes the values of the source cell its centroid lies in: x as it is,
    y clamped into the strip, z relative to the part's thickness (4 mm onto the 3 mm gap)."""
    t = target(20, 3, 6, tmp_path)
    A, phi, smc = map_orientation(source, t, "nearest", 1e-3)
    c = t.points[t.cells[0].data].mean(axis=1) * 1e-3
    i = np.floor(c[:, 0] / (L / NX)).astype(int)
    k = np.floor(c[:, 2] / 4e-3 * NZ).astype(int)
    cell = i + NX * k
    assert np.allclose(A, source.cell_data["A"][0][cell], atol=1e-12)
    assert np.allclose(phi, source.cell_data["fiber_volume_fraction"][0][cell], rtol=1e-12)
    assert np.array_equal(smc, source.cell_data["alpha.smc"][0][cell])


def test_volume_average_exact_on_aligned_elements(source, tmp_path):
    """An element made of two whole cells along x takes their average: A weighted by the SMC
    fraction (the air cell does not count), the fiber fraction by volume."""
    t = target(NX // 2, 1, NZ, tmp_path, thickness=3.0)
    A, phi, _ = map_orientation(source, t, "volume", 1e-3)
    A_s, alpha = source.cell_data["A"][0], source.cell_data["alpha.smc"][0]
    phi_s = source.cell_data["fiber_volume_fraction"][0]
    for e in range(len(A)):
        i, k = e % (NX // 2), e // (NX // 2)
        pair = [2 * i + NX * k, 2 * i + 1 + NX * k]
        w = alpha[pair]
        assert np.allclose(A[e], np.einsum("c,cij->ij", w, A_s[pair]) / w.sum(), atol=1e-12)
        assert phi[e] == pytest.approx(phi_s[pair].mean(), rel=1e-12)


@pytest.mark.parametrize("method", ["nearest", "volume"])
def test_tetrahedra_keep_trace_and_positive_eigenvalues(source, tmp_path, method):
    """On tetrahedra across cell boundaries, from random trace-1 positive tensors: every
    mapped A is symmetric with trace 1 and eigenvalues >= 0; a uniform source maps exactly."""
    rng = np.random.default_rng(1)
    M = rng.normal(size=(len(source.cell_data["A"][0]), 3, 3))
    A = M @ np.swapaxes(M, 1, 2)
    source.cell_data["A"] = [A / np.trace(A, axis1=1, axis2=2)[:, None, None]]
    t = target(7, 2, 4, tmp_path, kind="tetra")
    A_m, _, _ = map_orientation(source, t, method, 1e-3)
    assert len(A_m) == 6 * 7 * 2 * 4
    assert np.allclose(A_m, np.swapaxes(A_m, 1, 2))
    assert np.allclose(np.trace(A_m, axis1=1, axis2=2), 1, atol=1e-12)
    assert np.linalg.eigvalsh(A_m).min() >= 0
    source.cell_data["A"] = [np.tile(planar(0.3, 0.7), (len(A), 1, 1))]
    assert np.allclose(map_orientation(source, t, method, 1e-3)[0], planar(0.3, 0.7), atol=1e-12)


def test_bad_meshes_are_refused(source, tmp_path):
    with pytest.raises(InputError, match="no such mesh file"):
        read_target(tmp_path / "missing.vtu")
    (tmp_path / "part.stl").write_text("solid x\nendsolid x\n")
    with pytest.raises(InputError, match=r"\.vtu or an Abaqus \.inp"):
        read_target(tmp_path / "part.stl")
    (tmp_path / "broken.inp").write_text("*NODE\n1, 0, 0\n*ELEMENT, TYPE=C3D8\n1, 1, 2\n")
    with pytest.raises(InputError, match="broken.inp"):
        read_target(tmp_path / "broken.inp")
    meshio.write(tmp_path / "shell.vtu", meshio.Mesh(np.eye(3), [("triangle", [[0, 1, 2]])]))
    with pytest.raises(InputError, match="no 3D elements .*triangle"):
        read_target(tmp_path / "shell.vtu")
    flat = target(2, 1, 1, tmp_path, name="flat.vtu")
    flat.points[:, 2] = 0.0
    with pytest.raises(InputError, match="flat in z"):
        map_orientation(source, flat, "nearest", 1e-3)
    with pytest.raises(InputError, match="mapping method"):
        map_orientation(source, target(2, 1, 1, tmp_path), "linear", 1e-3)
