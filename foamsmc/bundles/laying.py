"""Laying a drawn bundle population without interpenetration (model.md §5; docs/bundles.md,
"Laying the stack without interpenetration").

The generator draws each bundle's height independently, so crossing bundles interpenetrate.
Here the nodes move in z only: the plan view is kept, hence the planar orientation, the fiber
volume fraction (to the length the slopes add, ~2e-4) and the short bundles at the edges.
Bundles are flat tapes of thickness t lying in the stack's plane, so two segments of different
bundles must stay t apart: at the closest points of their axes, |z_a(s) - z_b(u)| >=
sqrt(t^2 - d_xy^2), d_xy the distance of those points in plan (their distance is then t).

Which of the two lies on top is the drawn heights' order at the crossing, kept throughout: the
stack is laid as it is made, a sheet's bundles over those of the sheets below and, within a
sheet, a bundle over those deposited before it (drawn lower); no pair passes through the other.
The constraints are then linear in the heights and the laying is a convex feasibility problem,
solved by projected Gauss-Seidel: each violated pair's four nodes are moved, by the barycentric
weights of its closest points, to the least change that separates it (over-relaxed by
``omega``), with the pairs split into colours of pairs that share no node so that a colour's
projections are done at once and in place.  Nodes stay within [t/2, height - t/2]; a node at
a bound takes no share of a move beyond it.  A bundle over two crossings closer than a segment
drapes over them by tilting its segments.

Which pairs can touch: those within t in plan (the plan never changes) whose heights are
within (1 + SKIN) t, searched once on the drawn heights with a k-d tree in plan and scaled z.
A pair outside that list stays apart as long as neither of its segments has moved by more than
SKIN t / 2 since the search; segments that have are searched again (a Verlet list), so the list
is always complete.  Every round takes the pairs whose height ranges are within
(1 + MARGIN) t, their 3D closest points, and stops when none is deeper than ``tolerance`` t; the
pairs within MARGIN t of contact then take up to INNER Gauss-Seidel sweeps.
"""

from __future__ import annotations

import dataclasses

import numpy as np

#: thicknesses beyond contact within which pairs are listed (the Verlet skin), and within which
#: a round's sweeps take them; Gauss-Seidel sweeps per round; the over-relaxation
SKIN, MARGIN, INNER, OMEGA = 5.0, 0.25, 50, 1.5


@dataclasses.dataclass(frozen=True)
class Laying:
    """What the laying did (depths as fractions of the thickness t; an overlap is a pair of
    segments of different bundles closer than t).

    ``pairs``: pairs of segments that can touch (within t in plan and listed: within
    (1 + SKIN) t in height when last searched); ``overlapping`` and
    ``deepest``: the overlaps left; ``*_before``: of the population as given (its heights within
    [t/2, h - t/2]); ``sweeps`` and ``rounds`` taken; A_zz of the laid and the given population;
    ``length_change``: the laid bundles' total length over the given one's, minus 1 (the fiber
    volume's change); ``largest_move``: the largest change of a node's height, m; ``tolerance``
    the depth it was laid to."""
    pairs: int
    overlapping: int
    deepest: float
    overlapping_before: int
    deepest_before: float
    sweeps: int
    rounds: int
    A_zz: float
    A_zz_before: float
    length_change: float
    largest_move: float
    tolerance: float

    def __str__(self) -> str:
        return (f"{self.pairs} pairs that can touch: {self.overlapping_before} overlapping as "
                f"drawn (the deepest {self.deepest_before:.0%} of the thickness), "
                f"{self.overlapping} after {self.sweeps} sweeps in {self.rounds} rounds (the "
                f"deepest {self.deepest:.2%}); A_zz {self.A_zz_before:.2g} -> {self.A_zz:.2g}, "
                f"length {self.length_change:+.3%}, nodes moved {self.largest_move * 1e3:.3f} mm "
                "at most")


def closest_points(p0, p1, q0, q1):
    """Parameters s, t in [0, 1] of the closest points of the segments p0-p1 and q0-q1 (arrays
    (n, 2) or (n, 3)) and their distance (Ericson, Real-Time Collision Detection, 2005, 5.1.9)."""
    d1, d2, r = p1 - p0, q1 - q0, p0 - q0
    a, e, f = (d1 * d1).sum(1), (d2 * d2).sum(1), (d2 * r).sum(1)
    c, b = (d1 * r).sum(1), (d1 * d2).sum(1)
    den = a * e - b * b
    s = np.where(den > 1e-12 * a * e, np.clip((b * f - c * e) / np.where(den > 0, den, 1), 0, 1), 0)
    t = (b * s + f) / e
    s = np.where(t < 0, np.clip(-c / a, 0, 1), np.where(t > 1, np.clip((b - c) / a, 0, 1), s))
    t = np.clip(t, 0, 1)
    gap = p0 + d1 * s[:, None] - q0 - d2 * t[:, None]
    return s, t, np.sqrt((gap * gap).sum(1))


def _height_ranges(z, seg):
    """Lowest and highest height (S,) of every segment."""
    a, b = z[seg[:, 0]], z[seg[:, 1]]
    return np.minimum(a, b), np.maximum(a, b)


def _height_gap(low, high, i, j):
    """The vertical gap between the height ranges of segments i and j (0 if they overlap): a
    lower bound of their distance."""
    return np.maximum(0.0, np.maximum(low[i], low[j]) - np.minimum(high[i], high[j]))


def close_pairs(bundles, z, thickness: float, height_gap: float, among=None, chunk=2_000_000):
    """Segments (i, j), i < j, of different bundles within ``thickness`` in plan whose height
    ranges (with the nodes at heights ``z``) are less than ``height_gap`` apart; with ``among``
    (segment indices) only the pairs with a segment among them.  A k-d tree over the segments'
    midpoints, in plan and in z scaled so that a box reaches a segment length plus the thickness
    in plan and ``height_gap`` plus the segments' tilt in z; then the distance of each segment
    from the other's line in plan (a lower bound), then their closest points in plan."""
    from scipy.spatial import cKDTree

    seg, which = bundles.segment_nodes(), bundles.segment_bundle()
    P0, P1 = bundles.nodes[seg[:, 0], :2], bundles.nodes[seg[:, 1], :2]
    mid, length = 0.5 * (P0 + P1), np.linalg.norm(P1 - P0, axis=1)
    ux, uy = (P1 - P0).T / length
    low, high = _height_ranges(z, seg)
    reach = length.max() + thickness
    scale = reach / (height_gap + (high - low).max())
    X = np.column_stack([mid, 0.5 * (low + high) * scale])
    tree = cKDTree(X)
    if among is None:
        found = tree.query_pairs(reach, p=np.inf, output_type="ndarray")
        I, J = found[:, 0], found[:, 1]
    else:
        found = cKDTree(X[among]).sparse_distance_matrix(tree, reach, p=np.inf,
                                                         output_type="ndarray")
        I, J = among[found["i"]], found["j"]
        searched = np.zeros(len(seg), bool)
        searched[among] = True
        once = ~searched[J] | (I < J)             # a pair of two searched segments once
        I, J = np.minimum(I, J)[once], np.maximum(I, J)[once]
    out_i, out_j = [np.zeros(0, int)], [np.zeros(0, int)]
    for k in range(0, len(I), chunk):
        i, j = I[k:k + chunk], J[k:k + chunk]
        keep = (which[i] != which[j]) & (_height_gap(low, high, i, j) < height_gap)
        i, j = i[keep], j[keep]
        dx, dy = mid[j, 0] - mid[i, 0], mid[j, 1] - mid[i, 1]
        sin = np.abs(ux[i] * uy[j] - uy[i] * ux[j])
        keep = ((np.abs(ux[i] * dy - uy[i] * dx) - 0.5 * length[j] * sin < thickness)
                & (np.abs(ux[j] * dy - uy[j] * dx) - 0.5 * length[i] * sin < thickness))
        i, j = i[keep], j[keep]
        _, _, d = closest_points(P0[i], P1[i], P0[j], P1[j])
        out_i.append(i[d < thickness])
        out_j.append(j[d < thickness])
    return np.concatenate(out_i).astype(np.int32), np.concatenate(out_j).astype(np.int32)


def _colours(idx, nodes: int, rng) -> list[np.ndarray]:
    """The pairs (columns of ``idx``, their four nodes) split into colours, each a set of pairs
    of which no two share a node: in turn, the pairs that come first (random priorities) at
    each of their nodes among those left."""
    m = idx.shape[1]
    priority = rng.permutation(m)
    left, colours = np.arange(m), []
    first = np.empty(nodes, np.int64)
    while len(left):
        first.fill(m)
        np.minimum.at(first, idx[:, left].ravel(), np.tile(priority[left], 4))
        chosen = (first[idx[:, left]] == priority[left]).all(axis=0)
        colours.append(left[chosen])
        left = left[~chosen]
    return colours


def _sweeps(z, idx, w, need, lo, hi, sweeps: int, tolerance: float, omega: float, rng) -> int:
    """Projected Gauss-Seidel on the pairs w . z[idx] >= need (columns), colour by colour, in
    place, until no pair is short by more than ``tolerance`` (m) or ``sweeps`` are done;
    returns the sweeps done."""
    colours = [(idx[:, c], w[:, c], need[c]) for c in _colours(idx, len(z), rng)]
    for sweep in range(1, sweeps + 1):
        worst = 0.0
        for ic, wc, nc in colours:
            zc = np.take(z, ic)
            short = nc - np.einsum("kp,kp->p", wc, zc)
            v = np.flatnonzero(short > 0)
            if len(v) == 0:
                continue
            worst = max(worst, short[v].max())
            iv, wv, zv = ic[:, v], wc[:, v], zc[:, v]
            free = np.where(((wv > 0) & (zv >= hi)) | ((wv < 0) & (zv <= lo)), 0.0, wv)
            norm = np.einsum("kp,kp->p", free, free)
            z[iv] = np.clip(zv + free * (omega * short[v] / np.where(norm > 0, norm, 1.0)), lo, hi)
        if worst <= tolerance:
            break
    return sweep


def lay(bundles, height: float, thickness: float, *, tolerance: float = 0.01,
        rounds: int = 60, omega: float = OMEGA):
    """``bundles`` with their nodes' heights changed so that no two segments of different
    bundles are closer than ``thickness`` t (to ``tolerance`` t), within [t/2, height - t/2],
    the drawn order at every crossing kept (module docstring); and a :class:`Laying`.  The
    plan view is untouched.  Stops when no pair is deeper than the tolerance; or, not laid,
    after ``rounds`` or when ten rounds have not halved the deepest overlap (a stack too dense
    for its thickness jams: docs/bundles.md).  Pure: the population given is not changed; the
    same input lays the same."""
    t = thickness
    if not 0 < t < height:
        raise ValueError(f"the bundle thickness {t * 1e3:g} mm must be positive and below the "
                         f"stack height {height * 1e3:g} mm")
    rng = np.random.default_rng(0)                # the colours' priorities: reproducible
    seg, which = bundles.segment_nodes(), bundles.segment_bundle()
    lo, hi = t / 2, height - t / 2
    given = np.clip(bundles.nodes[:, 2], lo, hi)
    z = given.copy()
    x = bundles.nodes.copy()
    listed = (1 + SKIN) * t

    mean = np.add.reduceat(given, bundles.start[:-1]) / np.diff(bundles.start)
    longest = np.linalg.norm(bundles.segments()[:, :2], axis=1).max()

    def on_top(i, j):
        """+1 where segment i lies over j as given, else -1: at their crossing in plan; for
        bundles so nearly parallel that they stay within t over half a segment, by the bundles'
        mean heights, so that all their pairs take one order even if their heights as given
        cross along them (a population not flat)."""
        P0, P1, Q0, Q1 = x[seg[i, 0], :2], x[seg[i, 1], :2], x[seg[j, 0], :2], x[seg[j, 1], :2]
        s, u, _ = closest_points(P0, P1, Q0, Q1)
        d1, d2 = P1 - P0, Q1 - Q0
        sin = np.abs(d1[:, 0] * d2[:, 1] - d1[:, 1] * d2[:, 0]) / np.sqrt(
            (d1 * d1).sum(1) * (d2 * d2).sum(1))
        dz = np.where(sin < 2 * t / longest, mean[which[i]] - mean[which[j]],
                      (1 - s) * given[seg[i, 0]] + s * given[seg[i, 1]]
                      - (1 - u) * given[seg[j, 0]] - u * given[seg[j, 1]])
        return np.where(dz > 0, 1.0, np.where(dz < 0, -1.0, np.where(i < j, 1.0, -1.0)))

    i, j = close_pairs(bundles, given, t, listed)
    sign = on_top(i, j)
    searched = given.copy()                       # the heights the pairs were searched at
    sweeps, deepest = 0, []
    for done in range(rounds + 1):
        moved = np.abs(z - searched)
        far = np.flatnonzero(np.maximum(moved[seg[:, 0]], moved[seg[:, 1]]) > 0.5 * SKIN * t)
        if len(far):                              # their pairs searched again from here
            nodes = np.unique(seg[far])
            searched[nodes] = z[nodes]
            touched = np.zeros(len(z), bool)
            touched[nodes] = True
            among = np.flatnonzero(touched[seg[:, 0]] | touched[seg[:, 1]])
            ni, nj = close_pairs(bundles, searched, t, listed, among)
            old = ~(touched[seg[i, 0]] | touched[seg[i, 1]] | touched[seg[j, 0]]
                    | touched[seg[j, 1]])
            i, j = np.concatenate([i[old], ni]), np.concatenate([j[old], nj])
            sign = np.concatenate([sign[old], on_top(ni, nj)])
        x[:, 2] = z
        low, high = _height_ranges(z, seg)
        c = np.flatnonzero(_height_gap(low, high, i, j) < (1 + MARGIN) * t)
        ci, cj = i[c], j[c]
        idx = np.stack([seg[ci, 0], seg[ci, 1], seg[cj, 0], seg[cj, 1]])
        s, u, _ = closest_points(x[idx[0]], x[idx[1]], x[idx[2]], x[idx[3]])
        w = np.stack([1 - s, s, -(1 - u), -u])
        plan = np.einsum("kp,kpd->pd", w, x[idx][:, :, :2])
        need = np.sqrt(np.maximum(t * t - (plan * plan).sum(axis=1), 0.0))
        w *= sign[c]
        depth = need - np.einsum("kp,kp->p", w, z[idx])
        if done == 0:
            before = int(np.sum(depth > 0)), float(depth.max(initial=0) / t)
        deepest.append(depth.max(initial=0))
        if (deepest[-1] <= tolerance * t or done == rounds
                or done >= 10 and deepest[-1] > 0.5 * deepest[-11]):
            break
        a = np.flatnonzero(depth > -MARGIN * t)
        sweeps += _sweeps(z, idx[:, a], w[:, a], need[a] + 0.5 * tolerance * t, lo, hi, INNER,
                          0.1 * tolerance * t, omega, rng)
    laid = dataclasses.replace(bundles, nodes=x)
    start = dataclasses.replace(bundles, nodes=np.column_stack([bundles.nodes[:, :2], given]))
    return laid, Laying(
        pairs=len(i), overlapping=int(np.sum(depth > 0)), deepest=float(depth.max(initial=0) / t),
        overlapping_before=before[0], deepest_before=before[1], sweeps=sweeps, rounds=done,
        A_zz=float(laid.orientation_tensor()[2, 2]),
        A_zz_before=float(start.orientation_tensor()[2, 2]),
        length_change=float(laid.fiber_volume() / start.fiber_volume() - 1),
        largest_move=float(np.abs(z - bundles.nodes[:, 2]).max()), tolerance=tolerance)


def summary(drawn, laid, laying: Laying, thickness: float, stack_volume: float,
            seconds: float) -> str:
    """The laying in a few lines (build-case writes them next to constant/bundles.csv): the
    pairs, the overlaps and the deepest, the orientation tensor and the fiber volume fraction of
    the population as drawn and as laid."""
    A0, A1 = drawn.orientation_tensor(), laid.orientation_tensor()
    f0, f1 = drawn.fiber_volume() / stack_volume, laid.fiber_volume() / stack_volume
    rows = [("overlapping pairs", f"{laying.overlapping_before:d}", f"{laying.overlapping:d}"),
            ("deepest overlap (of t)", f"{laying.deepest_before:.2%}", f"{laying.deepest:.2%}")]
    rows += [(f"A_{name}", f"{A0[k]:.5f}", f"{A1[k]:.5f}")
             for name, k in (("xx", (0, 0)), ("yy", (1, 1)), ("xy", (0, 1)), ("zz", (2, 2)))]
    rows.append(("fiber volume fraction", f"{f0:.5f}", f"{f1:.5f}"))
    held = ("no pair deeper than" if laying.deepest <= laying.tolerance
            else "NOT laid: pairs are left deeper than")
    lines = [f"bundles laid {thickness * 1e3:g} mm apart (material.fibers.bundle_thickness; "
             "foamsmc.bundles.laying, docs/bundles.md)",
             f"{laid.count} bundles, {len(laid.segments())} segments, {laying.pairs} pairs of "
             "segments that can touch (within t in plan)",
             f"{'':24s}{'drawn':>12s}{'laid':>12s}"]
    lines += [f"{a:24s}{b:>12s}{c:>12s}" for a, b, c in rows]
    lines += [f"{held} {laying.tolerance:.0%} of t; {laying.sweeps} sweeps in {laying.rounds} "
              f"rounds, {seconds:.0f} s; nodes moved by {laying.largest_move * 1e3:.3f} mm at "
              f"most, length {laying.length_change:+.3%}"]
    return "\n".join(lines) + "\n"
