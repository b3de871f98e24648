"""The initial bundle population (foamsmc.bundles.generation; model.md §5):
fiber volume, geometry, clipping at the stack edges, planar isotropy, sheets and tags,
reproducibility, and build-case's files."""

from pathlib import Path

import numpy as np
import pytest

from foamsmc.bundles import generate
from foamsmc.bundles.generation import z_order
from foamsmc.cli import main
from foamsmc.config.case import load_case
from foamsmc.errors import InputError

ROOT = Path(__file__).resolve().parent.parent
CASE = ROOT / "cases" / "press_rheometer_75.yaml"
CARD = dict(bundle_length=25e-3, segment_length=2.5e-3, area=0.03e-6, volume_fraction=0.23)
STACK = (0.2, 0.05, 4.5e-3)                       # x, y, z extent (m)


@pytest.fixture(scope="module")
def population():
    return generate(*STACK, **CARD, sheets=4, tagged=[2], seed=3)


def test_fiber_volume_and_geometry(population):
    b, (L, W, H) = population, STACK
    V = L * W * H
    seg = np.linalg.norm(b.segments(), axis=1)
    assert seg == pytest.approx(2.5e-3, rel=1e-12)                 # every segment 2.5 mm
    assert 0 <= b.fiber_volume() - 0.23 * V <= CARD["area"] * CARD["bundle_length"]
    m = b.midpoints()
    assert m[:, 0].min() >= 0 and m[:, 0].max() <= L and np.abs(m[:, 1]).max() <= W / 2
    R = np.sqrt(CARD["area"] / np.pi)
    assert b.nodes[:, 2].min() >= R and b.nodes[:, 2].max() <= H - R
    assert np.ptp(b.segments()[:, 2]) == 0                          # in the stack's plane


def test_short_bundles_only_at_the_edges(population):
    """Clipping keeps one straight piece; a bundle shorter than 25 mm ends within one segment
    of the stack's edge, full ones anywhere."""
    b, (L, W, _) = population, STACK
    lengths = b.lengths()
    assert lengths.max() == pytest.approx(25e-3) and lengths.min() >= 2.5e-3 - 1e-12
    short = np.flatnonzero(lengths < 25e-3 - 1e-9)
    assert 0 < len(short) < b.count
    ends = np.concatenate([b.nodes[b.start[short]], b.nodes[b.start[short + 1] - 1]])
    edge = np.minimum.reduce([ends[:, 0], L - ends[:, 0], W / 2 - np.abs(ends[:, 1])])
    # each short bundle has an end within one segment of an edge (or beyond it)
    per_bundle = np.minimum(edge[:len(short)], edge[len(short):])
    assert per_bundle.max() <= 2.5e-3 + 1e-12


def test_planar_isotropic_on_average():
    """The length-weighted orientation tensor of independent populations: A_xx = A_yy = 1/2,
    A_xy = 0 within four standard errors of the mean, A_zz = 0 exactly."""
    A = np.array([generate(*STACK, **CARD, seed=s).orientation_tensor() for s in range(8)])
    for (i, j), expect in (((0, 0), 0.5), ((1, 1), 0.5), ((0, 1), 0.0)):
        mean, err = A[:, i, j].mean(), A[:, i, j].std(ddof=1) / np.sqrt(len(A))
        assert abs(mean - expect) < 4 * err + 1e-4, (i, j, mean, err)
    assert np.abs(A[:, 2, :]).max() == 0


def test_sheets_tags_and_seed(population):
    b, H = population, STACK[2]
    z = b.nodes[b.start[:-1], 2]
    assert (b.sheet == np.floor(z / H * 4).astype(int) + 1).all()
    assert (b.tagged == (b.sheet == 2)).all() and 0.15 < b.tagged.mean() < 0.35
    again = generate(*STACK, **CARD, sheets=4, tagged=[2], seed=3)
    assert np.array_equal(again.nodes, b.nodes) and np.array_equal(again.start, b.start)
    other = generate(*STACK, **CARD, sheets=4, tagged=[2], seed=4)
    assert not np.array_equal(other.nodes[:10], b.nodes[:10])


def test_bundles_in_z_order(population):
    """A 4 x 4 grid in Morton order (x the lowest bit), and a population ordered so that
    bundles next in the list are neighbours: their centres a few segments apart, against
    ~70 mm for two bundles drawn at random in the 200 mm x 50 mm stack."""
    grid = np.array([(i, j) for j in range(4) for i in range(4)], dtype=float)
    order = z_order(grid, 1.0)
    assert list(order) == [0, 1, 4, 5, 2, 3, 6, 7, 8, 9, 12, 13, 10, 11, 14, 15]
    b = population
    centres = np.array([b.nodes[b.start[k]:b.start[k + 1]].mean(axis=0)
                        for k in range(b.count)])
    step = np.linalg.norm(np.diff(centres[:, :2], axis=0), axis=1)
    shuffled = np.linalg.norm(np.diff(np.random.default_rng(0).permutation(centres)[:, :2],
                                      axis=0), axis=1)
    print(f"\nnext bundle's centre: median {np.median(step) * 1e3:.2f} mm in z order, "
          f"{np.median(shuffled) * 1e3:.1f} mm at random")
    assert np.median(step) < 2 * CARD["segment_length"]
    assert np.median(shuffled) > 20 * np.median(step)


def test_full_population_of_the_75_percent_strip():
    """About 41 000 bundles (of full length) in the 50 mm strip of the 75 % trial."""
    b = generate(0.6, 0.05, 4.5e-3, **CARD, seed=1)
    full_equivalent = b.fiber_volume() / (CARD["area"] * CARD["bundle_length"])
    assert full_equivalent == pytest.approx(41400, rel=1e-3)
    assert b.count > full_equivalent                   # clipped ones at the strip's edges


def test_build_case_writes_the_bundles(tmp_path, capsys):
    import pyvista as pv

    sets = ["bundles.sheets=4", "bundles.tagged=[2, 3]", "bundles.seed=7",
            "geometry.stack_length=100 mm", "numerics.foam.cells_x=16", "numerics.foam.cells_z=4"]
    d = tmp_path / "case"
    assert main(["build-case", str(CASE), "-o", str(d), *[a for s in sets for a in ("--set", s)]]) == 0
    rows = np.loadtxt(d / "constant" / "bundles.csv", delimiter=",", skiprows=1)
    case = load_case(d / "case.yaml")
    assert case.bundles.seed == 7
    expect = generate(0.1, 0.05, 4.5e-3, **CARD, sheets=4, tagged=[2, 3], seed=7)
    assert rows[:, 2:5] == pytest.approx(expect.nodes, abs=1e-10)          # m, 10 digits
    grid = pv.read(d / "bundles.vtu")
    assert grid.n_cells == len(expect.segments()) and set(grid.cell_data["sheet"]) <= {1, 2, 3, 4}
    assert (d / "bundles_top.png").stat().st_size > 10000
    with pytest.raises(InputError, match="does not divide"):
        load_case(CASE, ["bundles.segment_length=3 mm"])
    assert main(["build-case", str(CASE), "-o", str(tmp_path / "no"), "--set",
                 "bundles.tagged=[5]"]) == 2
    assert "bundles" in capsys.readouterr().err and not (tmp_path / "no").exists()


def test_mesh_locates_its_own_cells():
    from foamsmc.foam.build import Mesh

    mesh = Mesh.from_case(load_case(CASE, ["numerics.foam.cells_x=16", "numerics.foam.cells_z=4"]))
    centres, _ = mesh.cells()
    assert (mesh.locate(centres) == np.arange(len(centres))).all()
    assert (mesh.locate(np.array([[-1e-3, 0, 1e-3], [0.1, 0, 5e-3], [0.1, 0.03, 1e-3]])) == -1).all()
    assert mesh.volumes().sum() == pytest.approx(0.8 * 0.05 * 4.5e-3)


def test_cell_fields_of_the_bundles():
    """One bundle along x in the bottom cells: A = e_x e_x there, the fiber volume fraction
    its volume over the cells'; a whole population: the fields add up to its volume and its
    length-weighted orientation tensor."""
    from foamsmc.bundles import Bundles
    from foamsmc.bundles.fields import cell_fields
    from foamsmc.foam.build import Mesh

    mesh = Mesh.from_case(load_case(CASE, ["numerics.foam.cells_x=16", "numerics.foam.cells_z=4"]))
    x = np.linspace(0.01, 0.035, 11)                                  # 10 segments of 2.5 mm
    one = Bundles(np.column_stack([x, np.zeros(11), np.full(11, 0.5e-3)]), np.array([0, 11]),
                  np.array([1]), np.array([False]), 0.03e-6)
    A, phi = cell_fields(one, mesh)
    cell = mesh.locate(np.array([[0.02, 0, 0.5e-3]]))[0]
    assert A[cell] == pytest.approx(np.diag([1.0, 0, 0]))
    assert phi[cell] == pytest.approx(0.03e-6 * 0.025 / mesh.volumes()[cell])
    assert np.count_nonzero(phi) == 1
    b = generate(0.6, 0.05, 4.5e-3, **CARD, seed=2)
    A, phi = cell_fields(b, mesh)
    assert (phi * mesh.volumes()).sum() == pytest.approx(b.fiber_volume(), rel=1e-12)
    w = phi * mesh.volumes()
    assert np.einsum("c,cij->ij", w, A) / w.sum() == pytest.approx(b.orientation_tensor(), abs=1e-12)
    stack = np.flatnonzero(phi > 0)
    assert phi[stack].mean() == pytest.approx(0.23, rel=0.05)         # uniform in the stack


def test_slender_body_drag_coefficients(tmp_path):
    """foamsmc.bundles.drag: model.md §5's coefficients, and build-case writes them (and the
    bundle radius) into constant/bundleProperties for the case's choice of aspect ratio."""
    import math
    from foamsmc.bundles import drag
    c_par, c_perp = drag.coefficients(127.9)
    assert c_par == pytest.approx(2 * math.pi / (math.log(255.8) - 0.807), rel=1e-12)
    assert c_perp == pytest.approx(4 * math.pi / (math.log(255.8) + 0.193), rel=1e-12)
    assert 1.3 < c_par < c_perp < 2.2                  # ~1.33 and ~2.19: across is stiffer
    with pytest.raises(ValueError, match="aspect ratio"):
        drag.coefficients(1.5)
    for choice in ("bundle", "segment"):
        d = tmp_path / choice
        assert main(["build-case", str(CASE), "-o", str(d), "--set", "bundles.seed=1",
                     "--set", f"bundles.drag_aspect_ratio={choice}"]) == 0
        case = load_case(d / "case.yaml")
        text = (d / "constant" / "bundleProperties").read_text()
        entry = {k: float(v) for k, v in (line.split(";")[0].split() for line in text.splitlines()
                 if line.startswith(("dragParallel", "dragNormal", "bundleRadius")))}
        expect = drag.coefficients(drag.aspect_ratio(case))
        assert (entry["dragParallel"], entry["dragNormal"]) == pytest.approx(expect, rel=1e-6)
        assert entry["bundleRadius"] == pytest.approx(case.material.fibers.radius, rel=1e-6)
    assert drag.aspect_ratio(case) == pytest.approx(2.5e-3 / (2 * case.material.fibers.radius))
