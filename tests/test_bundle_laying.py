"""A stack laid without interpenetration (foamsmc.bundles.laying; docs/bundles.md):
no two segments of different bundles closer than the bundle thickness t by more than 1 % of it,
checked by a distance computed here independently of the laying's; the plan view, the planar
orientation, the fiber volume fraction, the sheets and the stack height kept; the drawn order at
every crossing kept; build-case lays the population when the card has
fibers.bundle_thickness; bad thicknesses refused."""

from pathlib import Path

import numpy as np
import pytest
import yaml

from foamsmc.bundles import Bundles, generate
from foamsmc.bundles.laying import lay
from foamsmc.cli import main
from foamsmc.config.case import load_case
from foamsmc.config.material import CARDS, load_material
from foamsmc.errors import InputError

ROOT = Path(__file__).resolve().parent.parent
CASE = ROOT / "cases" / "press_rheometer_75.yaml"
CARD = dict(bundle_length=25e-3, segment_length=2.5e-3, area=0.03e-6, volume_fraction=0.23)
T, H = 0.05e-3, 4.5e-3                     # the tape's thickness, the stack's height (m)


def point_to_segment(X, A, B):
    """Distance (n,) of the points X from the segments A-B (arrays (n, 3))."""
    d = B - A
    u = np.clip(((X - A) * d).sum(1) / (d * d).sum(1), 0.0, 1.0)
    return np.linalg.norm(X - A - u[:, None] * d, axis=1)


def segment_distance(P0, P1, Q0, Q1):
    """The distance (n,) of the segments P0-P1 and Q0-Q1, not as the laying finds it: the
    squared distance is a convex quadratic in the two parameters over the unit square, so its
    minimum is the stationary point of the two lines when that lies inside, or else the least
    of the four distances of an end from the other segment."""
    d1, d2, r = P1 - P0, Q1 - Q0, P0 - Q0
    a, b, c = (d1 * d1).sum(1), (d1 * d2).sum(1), (d2 * d2).sum(1)
    e, f = (d1 * r).sum(1), (d2 * r).sum(1)
    den = a * c - b * b
    ok = den > 1e-9 * a * c                        # not parallel
    s = np.where(ok, (b * f - c * e) / np.where(ok, den, 1.0), -1.0)
    u = np.where(ok, (a * f - b * e) / np.where(ok, den, 1.0), -1.0)
    inside = (s >= 0) & (s <= 1) & (u >= 0) & (u <= 1)
    gap = P0 + s[:, None] * d1 - Q0 - u[:, None] * d2
    interior = np.where(inside, np.linalg.norm(gap, axis=1), np.inf)
    ends = np.min([point_to_segment(P0, Q0, Q1), point_to_segment(P1, Q0, Q1),
                   point_to_segment(Q0, P0, P1), point_to_segment(Q1, P0, P1)], axis=0)
    return np.minimum(interior, ends)


def closest_of_different_bundles(b):
    """The distance of every pair of segments of different bundles whose midpoints lie within a
    segment length and t of each other (any pair closer than t among them), by
    :func:`segment_distance`."""
    from scipy.spatial import cKDTree

    seg, which = b.segment_nodes(), b.segment_bundle()
    P0, P1 = b.nodes[seg[:, 0]], b.nodes[seg[:, 1]]
    reach = np.linalg.norm(P1 - P0, axis=1).max() + T
    pairs = cKDTree(0.5 * (P0 + P1)).query_pairs(reach, output_type="ndarray")
    pairs = pairs[which[pairs[:, 0]] != which[pairs[:, 1]]]
    i, j = pairs.T
    return segment_distance(P0[i], P1[i], P0[j], P1[j])


def test_the_independent_distance():
    """segment_distance on cases known by hand: crossing at a height, parallel side by side,
    an end nearest, and against the laying's own closest points on random segments."""
    from foamsmc.bundles.laying import closest_points

    P = lambda *rows: np.array(rows, dtype=float)
    assert segment_distance(P([-1, 0, 0]), P([1, 0, 0]), P([0, -1, 0.3]), P([0, 1, 0.3])) \
        == pytest.approx([0.3])
    assert segment_distance(P([0, 0, 0]), P([1, 0, 0]), P([0.5, 0.2, 0]), P([2, 0.2, 0])) \
        == pytest.approx([0.2])
    assert segment_distance(P([0, 0, 0]), P([1, 0, 0]), P([2, 1, 0]), P([3, 5, 0])) \
        == pytest.approx([np.sqrt(2)])
    rng = np.random.default_rng(0)
    X = rng.uniform(-1, 1, (4, 2000, 3))
    assert segment_distance(*X) == pytest.approx(closest_points(*X)[2], abs=1e-12)


@pytest.fixture(scope="module")
def patch():
    """A 30 x 12 mm patch of the card's stack, 4 sheets, the second tagged, as drawn and as
    laid with a 0.05 mm tape thickness."""
    drawn = generate(0.03, 0.012, H, **CARD, sheets=4, tagged=[2], seed=5)
    laid, report = lay(drawn, H, T)
    return drawn, laid, report


def test_a_laid_stack_has_no_interpenetration(patch):
    """By the independent distance: the drawn patch has over a thousand pairs closer than
    0.99 t, the laid one none (the laying's report agrees); the plan view, sheets and tags
    untouched, the heights within [t/2, h - t/2]."""
    drawn, laid, report = patch
    before, after = closest_of_different_bundles(drawn), closest_of_different_bundles(laid)
    print(f"\n{report}\nindependent: {np.sum(before < 0.99 * T)} pairs closer than 0.99 t as "
          f"drawn, {np.sum(after < 0.99 * T)} laid, the closest {after.min() / T:.4f} t")
    assert np.sum(before < 0.99 * T) > 1000
    assert after.min() >= 0.99 * T
    assert report.deepest <= 0.01 and report.overlapping_before > 1000
    assert np.array_equal(laid.nodes[:, :2], drawn.nodes[:, :2])
    assert np.array_equal(laid.start, drawn.start)
    assert np.array_equal(laid.sheet, drawn.sheet) and np.array_equal(laid.tagged, drawn.tagged)
    z = laid.nodes[:, 2]
    assert z.min() >= T / 2 and z.max() <= H - T / 2


def test_orientation_and_fiber_fraction_kept(patch):
    """The laid fibers stay planar (A_zz < 2e-3, as the paper's stays negligible); the in-plane
    components differ from the drawn population's by less than 1e-3, far inside their sampling
    noise (the standard error of A_xx over ~700 bundles is ~0.01), and both are within four
    standard errors of planar isotropy; the fiber volume grows by the slopes only (< 1e-3)."""
    drawn, laid, report = patch
    A0, A1 = drawn.orientation_tensor(), laid.orientation_tensor()
    assert A0[2, 2] == 0 and 0 < A1[2, 2] < 2e-3 and report.A_zz == pytest.approx(A1[2, 2])
    assert np.abs(A1[:2, :2] - A0[:2, :2]).max() < 1e-3
    noise = 0.5 / np.sqrt(2 * drawn.count)       # std of cos^2 phi over sqrt(bundles)
    for A in (A0, A1):
        assert abs(A[0, 0] - 0.5) < 4 * noise and abs(A[0, 1]) < 4 * noise
    change = laid.fiber_volume() / drawn.fiber_volume() - 1
    assert 0 <= change < 1e-3 and report.length_change == pytest.approx(change)


def test_the_drawn_order_is_kept_and_the_laying_is_pure(patch):
    """Every pair that overlapped as drawn and crosses in plan lies in the drawn order once laid
    (the one drawn higher on top where they cross: none passed through the other); laying the
    same population again gives the same heights, the one given unchanged."""
    drawn, laid, _ = patch
    seg, which = drawn.segment_nodes(), drawn.segment_bundle()
    P0, P1 = drawn.nodes[seg[:, 0]], drawn.nodes[seg[:, 1]]
    from scipy.spatial import cKDTree
    pairs = cKDTree(0.5 * (P0 + P1)).query_pairs(2.5e-3 + T, output_type="ndarray")
    i, j = pairs[which[pairs[:, 0]] != which[pairs[:, 1]]].T
    close = segment_distance(P0[i], P1[i], P0[j], P1[j]) < T
    i, j = i[close], j[close]
    # drawn bundles are flat: the drawn order is the order of the segments' heights
    above = drawn.nodes[seg[i, 0], 2] > drawn.nodes[seg[j, 0], 2]
    # where they cross in plan, i.e. along the crossing's vertical, the order is kept
    Q0, Q1 = laid.nodes[seg[:, 0]], laid.nodes[seg[:, 1]]
    d1, d2, r = (Q1 - Q0)[i, :2], (Q1 - Q0)[j, :2], (Q0[i] - Q0[j])[:, :2]
    den = d1[:, 0] * d2[:, 1] - d1[:, 1] * d2[:, 0]
    s = (d2[:, 0] * r[:, 1] - d2[:, 1] * r[:, 0]) / den
    u = (d1[:, 0] * r[:, 1] - d1[:, 1] * r[:, 0]) / den
    cross = (s >= 0) & (s <= 1) & (u >= 0) & (u <= 1)
    zi = Q0[i, 2] + s * (Q1 - Q0)[i, 2]
    zj = Q0[j, 2] + u * (Q1 - Q0)[j, 2]
    assert cross.sum() > 1000
    assert np.array_equal((zi > zj)[cross], above[cross])
    again, _ = lay(drawn, H, T)
    assert np.array_equal(again.nodes, laid.nodes)
    assert np.ptp(drawn.segments()[:, 2]) == 0       # the drawn population still flat


def test_crossings_by_hand():
    """Three straight bundles crossing over one point at nearly one height end t apart in the
    order drawn, without over-relaxation (with it, the default, a pair ends up to half its
    drawn overlap further apart); two crossing on the bottom: the lower rests at t/2, the upper
    on it."""
    def bundle(z, phi):
        x = np.linspace(-5e-3, 5e-3, 5)
        return np.column_stack([x * np.cos(phi), x * np.sin(phi), np.full(5, z)])

    three = Bundles(np.concatenate([bundle(2.2e-3, 0.0), bundle(2.21e-3, 1.0),
                                    bundle(2.205e-3, 2.0)]), np.array([0, 5, 10, 15]),
                    np.ones(3, int), np.zeros(3, bool), 0.03e-6)
    for omega, most in ((1.0, 1.01 * T), (1.5, 1.51 * T)):
        laid, report = lay(three, H, T, omega=omega)
        z = laid.nodes[[2, 7, 12], 2]                      # the three nodes at the crossing
        assert z[0] < z[2] < z[1]                           # the order drawn
        assert np.all((np.diff(np.sort(z)) >= T) & (np.diff(np.sort(z)) <= most)), z / T
        # the crossing is at a node: four pairs of segments for each pair of bundles
        assert report.overlapping == 0 and report.overlapping_before == 12
    floor = Bundles(np.concatenate([bundle(0.03e-3, 0.0), bundle(0.04e-3, 1.5)]),
                    np.array([0, 5, 10]), np.ones(2, int), np.zeros(2, bool), 0.03e-6)
    laid, _ = lay(floor, H, T, omega=1.0)
    assert laid.nodes[2, 2] == pytest.approx(T / 2, abs=1e-12)
    assert laid.nodes[7, 2] == pytest.approx(1.5 * T, rel=0.01)
    with pytest.raises(ValueError, match="below the stack height"):
        lay(floor, H, H)


def _case_with_card(tmp_path, thickness):
    """The 75 % case with a copy of the card holding fibers.bundle_thickness."""
    card = yaml.safe_load((CARDS / "UPPH-GF-SMC.yaml").read_text())
    card["fibers"]["bundle_thickness"] = thickness
    (tmp_path / "card.yaml").write_text(yaml.safe_dump(card, sort_keys=False))
    case = yaml.safe_load(CASE.read_text())
    case["material"] = "card.yaml"
    path = tmp_path / "case.yaml"
    path.write_text(yaml.safe_dump(case, sort_keys=False))
    return path


@pytest.mark.parametrize("value, expect", [
    ("0 mm", "greater than 0"), ("-0.05 mm", "greater than 0"), ("0.05", "unit is missing"),
    ("0.05 kg", "expected a length"), ("4.5 mm", "below the stack height"),
    ("5 mm", "below the stack height"), ("2 cm", "not a plausible value")])
def test_bad_bundle_thickness_is_refused(tmp_path, capsys, value, expect):
    """In the card or by --set: the file, the key (and the card's line) and what was expected;
    build-case writes nothing."""
    path = _case_with_card(tmp_path, value)
    with pytest.raises(InputError) as e:
        load_case(path)
    msg = str(e.value)
    assert msg.startswith(str(path)) and "key 'material.fibers.bundle_thickness'" in msg, msg
    assert expect in msg and "card.yaml, line" in msg, msg
    with pytest.raises(InputError, match=f"key 'material.fibers.bundle_thickness' \\(from --set"):
        load_case(CASE, [f"material.fibers.bundle_thickness={value}"])
    assert main(["build-case", str(path), "-o", str(tmp_path / "out"), "--set",
                 "bundles.seed=1"]) == 2
    assert expect in capsys.readouterr().err and not (tmp_path / "out").exists()
    if expect != "below the stack height":             # the card alone knows no stack
        card = tmp_path / "card.yaml"
        with pytest.raises(InputError, match=f"{card}: key 'fibers.bundle_thickness'"):
            load_material(card)


def test_the_card_reads_the_thickness_in_si():
    assert load_material().fibers.bundle_thickness is None          # the paper gives none
    m = load_material(overrides=["fibers.bundle_thickness=50 um"])
    assert m.fibers.bundle_thickness == pytest.approx(5e-5, rel=1e-12)


def test_build_case_lays_the_bundles(tmp_path, capsys):
    """With the card's bundle thickness build-case writes the laid population (the drawn plan
    view, no two segments closer than 0.99 t by the independent distance, where the drawn one
    has hundreds) and constant/bundles_laying.txt, whose figures it also prints; without it the
    population as drawn and no such file."""
    sets = ["bundles.seed=2", "bundles.sheets=4", "geometry.stack_length=20 mm",
            "numerics.foam.strip_width=10 mm", "numerics.foam.cells_x=16",
            "numerics.foam.cells_z=4"]
    args = [a for s in sets for a in ("--set", s)]
    out = tmp_path / "laid"
    assert main(["build-case", str(_case_with_card(tmp_path, "0.05 mm")), "-o", str(out),
                 *args]) == 0
    printed = capsys.readouterr().out
    rows = np.loadtxt(out / "constant" / "bundles.csv", delimiter=",", skiprows=1)
    drawn = generate(0.02, 0.01, H, **CARD, sheets=4, seed=2)
    assert rows[:, 2:4] == pytest.approx(drawn.nodes[:, :2], abs=1e-10)      # 10 digits
    laid = Bundles(rows[:, 2:5], drawn.start, drawn.sheet, drawn.tagged, drawn.area)
    assert np.sum(closest_of_different_bundles(drawn) < 0.99 * T) > 300
    assert closest_of_different_bundles(laid).min() >= 0.99 * T
    assert load_case(out / "case.yaml").material.fibers.bundle_thickness == pytest.approx(T)
    text = (out / "constant" / "bundles_laying.txt").read_text()
    assert "no pair deeper than 1% of t" in text and text.rstrip() in printed
    values = {line[:24].strip(): line[24:].split() for line in text.splitlines()}
    assert values["overlapping pairs"][1] == "0"
    fraction = [float(v) for v in values["fiber volume fraction"]]
    assert fraction[0] == pytest.approx(drawn.fiber_volume() / (0.02 * 0.01 * H), abs=1e-5)
    assert 0 <= fraction[1] - fraction[0] < 1e-3 * fraction[0] + 1e-5
    assert float(values["A_zz"][0]) == 0 and 0 < float(values["A_zz"][1]) < 2e-3
    plain = tmp_path / "drawn"
    assert main(["build-case", str(CASE), "-o", str(plain), *args]) == 0
    assert "not laid (the card has no fibers.bundle_thickness)" in capsys.readouterr().out
    rows = np.loadtxt(plain / "constant" / "bundles.csv", delimiter=",", skiprows=1)
    assert rows[:, 2:5] == pytest.approx(drawn.nodes, abs=1e-10)
    assert not (plain / "constant" / "bundles_laying.txt").exists()
