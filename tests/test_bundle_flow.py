"""Bundle kinematics in libsmc's bundleCloud, through the smcBundleFlow utility in
frozen linear flows on the tiny strip's mesh: a straight bundle in simple shear follows
cot(phi) = cot(phi0) + gamma_dot t (model.md §5), a planar-isotropic population in planar
elongation follows model.md §6.1, and every bundle keeps its length."""

import subprocess
from pathlib import Path

import numpy as np
import pytest

from foamsmc.config.case import load_case
from foamsmc.foam.build import Mesh, build_case
from foamsmc.foam.run import prepare_case, time_folders
from foamsmc.orientation.jeffery import planar_elongation_exact

ROOT = Path(__file__).resolve().parent.parent
CASE = ROOT / "tests" / "cases" / "tiny_strip.yaml"

pytestmark = pytest.mark.skipif(not (ROOT / "build" / "bin" / "smcBundleFlow").exists(),
                                reason="smcBundleFlow is not built (./Alltest builds it)")


def foam(command: list[str], **kwargs) -> subprocess.CompletedProcess:
    """Run an OpenFOAM command in the project's OpenFOAM environment (etc/openfoam.sh)."""
    return subprocess.run(["bash", "-c", f'source "{ROOT}/etc/openfoam.sh" && setup_openfoam '
                           '>/dev/null && exec "$@"', "foam", *command],
                          capture_output=True, text=True, **kwargs)


def flow_case(d: Path, velocity, nodes: np.ndarray, start: np.ndarray, dt: float, end: float,
              write: float, ranks: int = 1, contact: bool = False,
              settings: tuple[str, ...] = ()) -> Path:
    """The tiny strip's mesh with bundles (nodes (N, 3), bundle b = nodes[start[b]:start[b+1]])
    in the frozen velocity field velocity(centres) -> (n, 3); bundle-bundle contact only when
    ``contact`` (the kinematics alone otherwise); ``settings`` more of the case's key=value."""
    case = load_case(CASE, ["material.fibers.volume_fraction=1e-4", "bundles.seed=1",
                            f"numerics.foam.processors={ranks}", f"bundles.contact={contact}",
                            *settings])
    build_case(case, d)
    prepare_case(d)
    centres, _ = Mesh.from_case(case).cells()
    u = velocity(centres)
    text = (d / "0" / "U").read_text()
    values = "\n".join(f"({a:.12g} {b:.12g} {c:.12g})" for a, b, c in u)
    head, rest = text.split("internalField", 1)
    (d / "0" / "U").write_text(f"{head}internalField nonuniform List<vector> {len(u)}\n(\n{values}\n)"
                               f";{rest.split(';', 1)[1]}")
    counts = np.diff(start)
    rows = np.column_stack([np.repeat(np.arange(len(counts)), counts),
                            np.arange(len(nodes)) - np.repeat(start[:-1], counts), nodes,
                            np.ones(len(nodes)), np.zeros(len(nodes))])
    np.savetxt(d / "constant" / "bundles.csv", rows, delimiter=",", comments="",
               header="bundle,node,x,y,z,sheet,tagged",
               fmt=["%d", "%d", "%.12g", "%.12g", "%.12g", "%d", "%d"])
    control = d / "system" / "controlDict"
    text = control.read_text()
    for key, value in (("endTime", end), ("deltaT", dt), ("writeInterval", write)):
        head, rest = text.split(f"\n{key}", 1)
        text = f"{head}\n{key} {value:.12g};{rest.split(';', 1)[1]}"
    text = text.replace("adjustableRunTime", "runTime").replace("adjustTimeStep  yes", "adjustTimeStep no")
    control.write_text(text)
    command = ["smcBundleFlow", "-case", str(d)]
    if ranks > 1:
        foam(["decomposePar", "-case", str(d)], check=True)
        command = ["mpirun", "-np", str(ranks), *command, "-parallel"]
    proc = foam(command)
    assert proc.returncode == 0, proc.stdout[-3000:] + proc.stderr[-3000:]
    (d / "log.smcBundleFlow").write_text(proc.stdout)
    return d


def written(d: Path) -> list[tuple[float, np.ndarray]]:
    """(time, nodes) of every bundles.csv the run wrote."""
    out = []
    for folder in time_folders(d):
        f = folder / "bundles.csv"
        if f.exists() and float(folder.name) > 0:
            out.append((float(folder.name), np.loadtxt(f, delimiter=",", skiprows=1)[:, 2:5]))
    return out


SHEAR_RATE, PHI0, LINK = 1.0, np.radians(80.0), 0.5e-3


def bundle_in_shear(d: Path, centre: np.ndarray, end: float) -> tuple[np.ndarray, np.ndarray]:
    """A straight 4-segment bundle at PHI0 in the x-z plane around centre, in v_x = SHEAR_RATE z
    to t = end: per write time its exact angle cot(phi) = cot(phi0) + gamma_dot t (rad) and the
    largest angle error of its segments (deg); every segment keeps its length."""
    p = np.array([np.cos(PHI0), 0.0, np.sin(PHI0)])
    nodes = centre + np.outer(np.arange(5) - 2.0, LINK * p)
    flow_case(d, lambda c: np.column_stack([SHEAR_RATE * c[:, 2], 0 * c[:, 0], 0 * c[:, 0]]),
              nodes, np.array([0, 5]), dt=0.02, end=end, write=0.2)
    exact, errors = [], []
    for t, x in written(d):
        seg = np.diff(x, axis=0)
        assert np.linalg.norm(seg, axis=1) == pytest.approx(LINK, rel=1e-6)
        exact.append(np.arctan2(1.0, 1.0 / np.tan(PHI0) + SHEAR_RATE * t))
        errors.append(np.degrees(np.abs(np.arctan2(seg[:, 2], seg[:, 0]) - exact[-1])).max())
    return np.array(exact), np.array(errors)


def test_straight_bundle_in_simple_shear(tmp_path):
    """v_x = gamma_dot z: a 4-segment bundle at phi0 = 80 deg in the x-z plane; its angle stays
    within 1 deg of cot(phi) = cot(phi0) + gamma_dot t until it falls below 10 deg."""
    exact, errors = bundle_in_shear(tmp_path / "shear", np.array([0.05, 0.025, 2.25e-3]), 6.0)
    errors = errors[np.degrees(exact) >= 10.0]
    print(f"\nshear: {len(errors)} write times, max angle error {errors.max():.2e} deg")
    assert len(errors) >= 25
    assert errors.max() < 1.0


def test_bundle_in_the_air_takes_the_flow_beyond_its_reach(tmp_path):
    """The same bundle in the same shear 35 mm beyond the stack's end (x = 185 mm, the stack
    ends at 150 mm): no SMC within 30 mm of the centres its nodes are nearest to, whose fits
    widen their radius (7.5, 15, 30 mm) and then take every cell in 60 mm; the fit of a linear
    field is exact from any cells, so the bundle still follows cot(phi) = cot(phi0) +
    gamma_dot t within 1 deg. (The fits are made only at the centres nodes are nearest to: one
    missing there leaves the bundle at rest.)"""
    centre = np.array([0.185, 0.025, 2.25e-3])
    d = tmp_path / "air"
    exact, errors = bundle_in_shear(d, centre, 3.0)
    alpha = (d / "0" / "alpha.smc").read_text()
    centres, _ = Mesh.from_case(load_case(CASE)).cells()
    values = np.array(alpha.split("(", 1)[1].split(")", 1)[0].split(), dtype=float)
    near = np.linalg.norm((centres - centre)[:, [0, 2]], axis=1) < 30e-3 + 2 * LINK
    assert values.size == len(centres) and values[near].max() < 1e-6   # air all around
    print(f"\nshear in the air: {len(errors)} write times, max angle error {errors.max():.2e} "
          f"deg, angle {np.degrees(exact[-1]):.1f} deg at the end")
    assert len(errors) >= 14
    assert np.degrees(PHI0 - exact[-1]) > 50              # it turned a long way
    assert errors.max() < 1.0


@pytest.fixture(scope="module")
def elongation(tmp_path_factory):
    """A planar-isotropic population (569 bundles of 4 segments) in u = (eps x, 0, -eps z)."""
    from foamsmc.bundles import generate
    b = generate(0.03, 0.05, 4.5e-3, bundle_length=10e-3, segment_length=2.5e-3,
                 area=0.03e-6, volume_fraction=0.02, sheets=1, tagged=[], seed=2)
    nodes = b.nodes + np.array([0.01, 0.0, 0.0])

    def run(name, ranks=1):
        return flow_case(tmp_path_factory.mktemp("flow") / name, lambda c: np.column_stack(
            [c[:, 0], 0 * c[:, 0], -c[:, 2]]), nodes, b.start, dt=0.01, end=1.0, write=0.25,
            ranks=ranks)
    return b, nodes, run


def test_planar_elongation_population(elongation):
    """u = (eps x, 0, -eps z): straight bundles of a planar-isotropic population turn towards x;
    their length-weighted A_xx follows each bundle's exact rotation to 2e-4 and docs/model.md
    6.1, a/(a + 1) with a = exp(eps t), within 0.03; lengths within 1e-6."""
    b, nodes, run = elongation
    rate, d = 1.0, run("serial")
    ends = b.segment_nodes()
    seg0 = b.segments()
    for t, x in written(d):
        seg = x[ends[:, 1]] - x[ends[:, 0]]
        l = np.linalg.norm(seg, axis=1)
        assert l == pytest.approx(np.linalg.norm(seg0, axis=1), rel=1e-6)
        Axx = (seg[:, 0] ** 2 / l).sum() / l.sum()
        a = np.exp(rate * t)
        turned = seg0 * np.array([a, 1.0, 1.0 / a])           # each segment's exact direction
        lt = np.linalg.norm(turned, axis=1)
        weights = np.linalg.norm(seg0, axis=1)
        Axx_each = (weights * (turned[:, 0] / lt) ** 2).sum() / weights.sum()
        exact, _ = planar_elongation_exact(a)
        print(f"t {t:.2f}: A_xx {Axx:.4f}, per-bundle exact {Axx_each:.4f}, 6.1 {exact:.4f} "
              f"({b.count} bundles)")
        assert Axx == pytest.approx(Axx_each, abs=2e-4)
        assert Axx == pytest.approx(exact, abs=0.03)


def test_two_ranks_move_bundles_as_one(elongation):
    """Decomposed in two (the bundles cross the processor boundary as they stretch), the nodes
    end where the serial run puts them, within 1 % of a segment."""
    b, nodes, run = elongation
    serial, parallel = written(run("serial")), written(run("parallel", ranks=2))
    assert [t for t, _ in serial] == [t for t, _ in parallel] and len(serial) == 4
    xs, xp = serial[-1][1], parallel[-1][1]
    moved = np.linalg.norm(xs - nodes, axis=1).max()
    diff = np.linalg.norm(xs - xp, axis=1).max()
    print(f"\n2 ranks vs serial: nodes {diff:.2e} m apart (moved up to {moved:.2e} m)")
    assert moved > 0.01
    assert diff < 0.01 * 2.5e-3
