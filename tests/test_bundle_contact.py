"""Bundle-bundle contact in libsmc's bundleContact, through smcBundleFlow in frozen
linear flows on the tiny strip's mesh (matrix viscosity 1 Pa s): two single-segment bundles
that cross at right angles, one above the other.

Overdamped, a segment of drag resistance zeta = eta l [c_par p p + c_perp (I - p p)] pushed by
a contact force f moves by zeta^-1 f against the matrix, so the pair's steady states are exact:

* pressed together by u_z = -eps (z - z_c), a rigid contact stops the axes the contact
  thickness D apart (2R, or a tape's thickness); with zeta_a = 2 zeta_b across them the pair
  settles where both move at the same speed, centre z_c - D/6, and the contact force is
  eps D zeta_a zeta_b/(zeta_a + zeta_b);
* a gap g apart in shear u_x = gamma_dot (z - z_c), the lubrication film
  c = eta d_a^2/(|sin phi| g) (d_a = 2R, crossing at right angles) slows their relative slip
  from gamma_dot (2R + g) to that/(1 + c (1/zeta_a + 1/zeta_b)) along x;

and contact forces are internal: the two drags on the matrix cancel."""

import re
from pathlib import Path

import numpy as np
import pytest

from foamsmc.config.case import load_case
from test_bundle_flow import CASE, ROOT, flow_case, written

pytestmark = pytest.mark.skipif(not (ROOT / "build" / "bin" / "smcBundleFlow").exists(),
                                reason="smcBundleFlow is not built (./Alltest builds it)")

ZC = 2.25e-3                                  # mid-height of the tiny strip's stack (m)
CENTRE = np.array([0.05, 0.025, ZC])
LA, LB = 2.5e-3, 1.25e-3                      # the two segments' lengths (m)


def properties(d: Path) -> dict[str, float]:
    """The numbers of constant/bundleProperties."""
    text = (d / "constant" / "bundleProperties").read_text()
    return {k: float(v) for k, v in re.findall(r"^(\w+)\s+([-+0-9.eE]+);", text, re.M)}


def crossing(za: float, zb: float) -> tuple[np.ndarray, np.ndarray]:
    """Segment a along x at height za, segment b along y at zb, both centred over CENTRE."""
    a = CENTRE + np.array([[-LA / 2, 0, 0], [LA / 2, 0, 0]]) + [0, 0, za - ZC]
    b = CENTRE + np.array([[0, -LB / 2, 0], [0, LB / 2, 0]]) + [0, 0, zb - ZC]
    return np.vstack([a, b]), np.array([0, 2, 4])


def log_column(d: Path, name: str) -> np.ndarray:
    return np.array([float(v) for v in re.findall(rf"  {name} (\S+)",
                                                  (d / "log.smcBundleFlow").read_text())])


@pytest.mark.parametrize("thickness", [None, 0.05e-3], ids=["round 2R", "tape 0.05 mm"])
def test_rigid_contact_stops_the_pair_and_balances_the_drag(tmp_path, thickness):
    """Axes touch at the contact thickness D: 2R for the card's round bundles, the tape's
    thickness when the card gives fibers.bundle_thickness (about a quarter of 2R here)."""
    R = load_case(CASE).material.fibers.radius
    D = 2 * R if thickness is None else thickness
    eps = 1.0
    nodes, start = crossing(ZC + 0.5e-3, ZC - 0.5e-3)
    settings = () if thickness is None else (f"material.fibers.bundle_thickness={thickness} m",)
    d = flow_case(tmp_path / "press", lambda c: np.column_stack(
        [0 * c[:, 0], 0 * c[:, 0], -eps * (c[:, 2] - ZC)]), nodes, start, dt=0.01, end=9.5,
        write=0.5, contact=True, settings=settings)
    p = properties(d)
    assert p.get("contactThickness", 2 * R) == pytest.approx(D)
    zeta_a, zeta_b = LA * p["dragNormal"], LB * p["dragNormal"]        # eta = 1 Pa s
    gaps = []
    for t, x in written(d):
        gaps.append((x[0:2, 2].mean() - x[2:4, 2].mean()) / D)
    gaps = np.array(gaps)
    t_meet = np.log(1e-3 / D) / eps                                   # without contact
    z_mid = 0.5 * (x[0:2, 2].mean() + x[2:4, 2].mean()) - ZC
    force = log_column(d, "contact force")[-1]
    exact = eps * D * zeta_a * zeta_b / (zeta_a + zeta_b)
    drag = re.findall(r"drag \((\S+) (\S+) (\S+)\)", (d / "log.smcBundleFlow").read_text())[-1]
    print(f"\naxes apart / D: min {gaps.min():.8f}, last {gaps[-1]:.8f} (meeting at "
          f"t = {t_meet:.2f} s); pair centre {z_mid / D:+.5f} D (exact -1/6); contact force "
          f"{force:.6e} N, exact {exact:.6e} ({force / exact - 1:+.1e}); total drag z "
          f"{float(drag[2]):.1e} N")
    assert gaps.min() > 1 - 1e-6                                       # no penetration
    assert gaps[-1] == pytest.approx(1.0, abs=1e-6)                    # touching at the end
    assert z_mid / D == pytest.approx(-1 / 6, abs=0.005)
    assert force == pytest.approx(exact, rel=0.01)
    assert abs(float(drag[2])) < 1e-6 * exact                          # internal forces
    np.testing.assert_allclose(np.linalg.norm(x[1] - x[0]), LA, rtol=1e-9)


def test_penalty_contact_settles_where_its_force_balances_the_drag(tmp_path):
    """The pair of the rigid test with a penalty k (N/m): at rest relative to each other the
    flow closes the axes, d apart, at eps d, the force k (2R - d) parts them at
    k (2R - d) (1/zeta_a + 1/zeta_b); so d = 2R k/(k + eps zeta), zeta = zeta_a zeta_b/(zeta_a
    + zeta_b), and the force is k (2R - d).  Over a step the midpoint rule closes the axes
    at eps (1 - eps dt/2) d (the rigid test's -0.5 %; -5 % at eps dt = 0.1, the rate taken
    here), and the penalty is implicit: it needs no small k dt/zeta."""
    R = load_case(CASE).material.fibers.radius
    eps, k = 10.0, 2e-2
    nodes, start = crossing(ZC + 0.5e-3, ZC - 0.5e-3)
    d = flow_case(tmp_path / "press", lambda c: np.column_stack(
        [0 * c[:, 0], 0 * c[:, 0], -eps * (c[:, 2] - ZC)]), nodes, start, dt=0.01, end=3.0,
        write=0.5, contact=True, settings=(f"bundles.contact_stiffness={k} N/m",))
    p = properties(d)
    zeta_a, zeta_b = LA * p["dragNormal"], LB * p["dragNormal"]        # eta = 1 Pa s
    zeta = zeta_a * zeta_b / (zeta_a + zeta_b)
    _, x = written(d)[-1]
    apart = x[0:2, 2].mean() - x[2:4, 2].mean()
    dt = 0.01
    exact = 2 * R * k / (k + eps * (1 - eps * dt / 2) * zeta)
    force = log_column(d, "contact force")[-1]
    print(f"\naxes apart {apart / (2 * R):.6f} 2R, exact {exact / (2 * R):.6f} 2R "
          f"(rigid: 1); force {force:.6e} N, k (2R - d) {k * (2 * R - exact):.6e} N; "
          f"k dt/zeta = {k * dt / zeta:.2f}")
    assert 0.2 < exact / (2 * R) < 0.8                                 # a soft contact
    assert apart == pytest.approx(exact, rel=1e-3)
    assert force == pytest.approx(k * (2 * R - exact), rel=1e-3)


def test_lubrication_slows_the_relative_slip(tmp_path):
    R = load_case(CASE).material.fibers.radius
    rate, g, dt = 1.0, 0.5 * R, 0.01
    nodes, start = crossing(ZC + R + g / 2, ZC - R - g / 2)
    d = flow_case(tmp_path / "shear", lambda c: np.column_stack(
        [rate * (c[:, 2] - ZC), 0 * c[:, 0], 0 * c[:, 0]]), nodes, start, dt=dt, end=5 * dt,
        write=dt, contact=True)
    p = properties(d)
    zeta_a = LA * p["dragParallel"]                # a slides along its axis
    zeta_b = LB * p["dragNormal"]                  # b across it
    c = (2 * R) ** 2 / g                           # eta d_a^2/(|sin phi| g), eta = 1 Pa s
    exact = rate * (2 * R + g) / (1 + c * (1 / zeta_a + 1 / zeta_b))
    slips, last = [], nodes
    for t, x in written(d):
        slips.append(((x[0:2, 0].mean() - x[2:4, 0].mean())
                      - (last[0:2, 0].mean() - last[2:4, 0].mean())) / dt)
        last = x
    drag = re.findall(r"drag \((\S+) (\S+) (\S+)\)", (d / "log.smcBundleFlow").read_text())[-1]
    force = log_column(d, "lubrication force")[-1]
    print(f"\nslip {slips[0]:.6e} m/s per step .. {slips[-1]:.6e}, exact {exact:.6e} "
          f"(without the film {rate * (2 * R + g):.6e}); film force {force:.3e} N, "
          f"total drag x {float(drag[0]):.1e} N")
    assert len(slips) == 5
    np.testing.assert_allclose(slips, exact, rtol=2e-3)
    assert force == pytest.approx(c * exact, rel=2e-3)
    assert abs(float(drag[0])) < 1e-6 * force                          # internal forces
    gap = (x[0:2, 2].mean() - x[2:4, 2].mean()) - 2 * R
    assert gap == pytest.approx(g, rel=1e-6)                           # no normal motion


def test_without_contact_the_pair_interpenetrates(tmp_path):
    """The same press without contact: the axes come closer than 2R (the test above can fail)."""
    R = load_case(CASE).material.fibers.radius
    nodes, start = crossing(ZC + 0.5e-3, ZC - 0.5e-3)
    d = flow_case(tmp_path / "free", lambda c: np.column_stack(
        [0 * c[:, 0], 0 * c[:, 0], -(c[:, 2] - ZC)]), nodes, start, dt=0.01, end=4.0,
        write=1.0)
    t, x = written(d)[-1]
    gap = x[0:2, 2].mean() - x[2:4, 2].mean()
    assert gap == pytest.approx(1e-3 * np.exp(-t), rel=1e-3)
    assert gap < 2 * R


def test_dense_population_on_two_ranks_as_serial(tmp_path):
    """A dense planar-isotropic population (10 % fibers, 4-segment bundles) in planar
    elongation with contact, serial and on 2 ranks (each rank finds its share of the pairs,
    the lists joined in rank order, and sweeps its run of each phase's slabs, which share no
    node): nodes within 1e-6 of a segment length of each other (the sums of the drag's order
    aside, the same); the contact holds (no pair more than 10 % of 2R beyond what it started
    with) and lengths stay exact."""
    from foamsmc.bundles import generate
    b = generate(0.03, 0.05, 4.5e-3, bundle_length=10e-3, segment_length=2.5e-3,
                 area=0.03e-6, volume_fraction=0.10, sheets=1, tagged=[], seed=4)
    nodes = b.nodes + np.array([0.01, 0.0, 0.0])
    runs = {r: flow_case(tmp_path / f"ranks{r}", lambda c: np.column_stack(
        [0.5 * c[:, 0], 0 * c[:, 0], -0.5 * c[:, 2]]), nodes, b.start, dt=0.01, end=0.5,
        write=0.5, ranks=r, contact=True) for r in (1, 2)}
    (_, x1), (_, x2) = written(runs[1])[-1], written(runs[2])[-1]
    apart = np.abs(x1 - x2).max()
    contacts, deep = log_column(runs[1], "contacts"), log_column(runs[1], "deep")
    tolerated = log_column(runs[1], "tolerated")
    seg = b.segment_nodes()
    lengths = np.linalg.norm(x1[seg[:, 1]] - x1[seg[:, 0]], axis=1)
    lengths0 = np.linalg.norm(nodes[seg[:, 1]] - nodes[seg[:, 0]], axis=1)
    print(f"\n{b.count} bundles: {contacts[-1]:.0f} pairs touching ({tolerated[0]:.0f} -> "
          f"{tolerated[-1]:.0f} initial overlaps tolerated), at most {deep.max():.0f} beyond "
          f"them by > 10 % of 2R; 2 ranks vs serial {apart:.1e} m apart")
    assert contacts[-1] > 100
    assert deep.max() == 0
    assert apart < 1e-6 * 2.5e-3
    np.testing.assert_allclose(lengths, lengths0, rtol=1e-6)
